/* hexi shape and hexi frames from the command line: outputs, summaries, bad input. */
#include "support.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"

#define PI HEXI_PI

/* A scratch path that stays valid (test_tmp rotates through a few buffers). */
static const char *tmp_keep(char buf[4096], const char *name) {
  snprintf(buf, 4096, "%s", test_tmp(name));
  return buf;
}

static char *run_ok(const char *args) {
  const char *log = test_tmp("log.txt");
  int rc = test_run_hexi(args, log);
  char *text = test_read_file(log, NULL);
  if (rc != 0) fprintf(stderr, "hexi %s -> %d\n%s\n", args, rc, text ? text : "");
  assert_int_equal(rc, 0);
  return text;
}

/* 1 when the directory of out holds a scratch file ".<base>.tmp-<pid>" of it
 * (hexi_tmp_path_for), left by a run of hexi in another process. */
static int scratch_left(const char *out) {
  char dir[4096], prefix[4096];
  snprintf(dir, sizeof dir, "%s", out);
  char *slash = strrchr(dir, '/');
  const char *base = slash ? slash + 1 : out;
  snprintf(prefix, sizeof prefix, ".%s.tmp-", base);
  if (slash) *slash = '\0';
  else snprintf(dir, sizeof dir, ".");
  DIR *d = opendir(dir);
  assert_non_null(d);
  int found = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d))
    if (!strncmp(e->d_name, prefix, strlen(prefix))) found = 1;
  closedir(d);
  return found;
}

/* Run args expecting exit 2 with a message containing what, and no file (nor a
 * scratch file of it) at out. */
static void run_bad(const char *args, const char *what, const char *out) {
  const char *log = test_tmp("bad.txt");
  remove(out);
  int rc = test_run_hexi(args, log);
  char *text = test_read_file(log, NULL);
  if (rc != 2 || !text || !strstr(text, what) || test_file_exists(out)) fprintf(stderr, "hexi %s -> %d\n%s\n", args, rc, text ? text : "");
  assert_int_equal(rc, 2);
  assert_non_null(strstr(text, what));
  assert_false(test_file_exists(out));
  assert_false(scratch_left(out));
  free(text);
}

/* hexi shape SHAPE_ARGS -o stl, then hexi frames stl FRAMES_ARGS -o csv; returns the summary. */
static char *shape_then_frames(const char *shape_args, const char *stl, const char *frames_args, const char *csv) {
  char args[16384];
  snprintf(args, sizeof args, "shape %s -o '%s'", shape_args, stl);
  free(run_ok(args));
  snprintf(args, sizeof args, "frames '%s' %s -o '%s'", stl, frames_args, csv);
  return run_ok(args);
}

/* Read a frames CSV written by hexi frames into an initialised set. */
static void read_frames(const char *csv, hexi_frameset *set) {
  hexi_error err;
  hexi_error_clear(&err);
  hexi_frameset_init(set);
  assert_int_equal(cadin_frames_read_csv(csv, set, &err), HEXI_OK);
}

static void shape_and_cuff_frames(void **state) {
  char args[16384];
  char b1[4096], b2[4096];
  const char *stl = tmp_keep(b1, "cyl.stl"), *csv = tmp_keep(b2, "cyl.csv");
  char *out = shape_then_frames("cuff --radius 0.12 --length 0.2 --extent 360 --thickness 0", stl,
                                "--cuff --unit mm --axis 0,0,0,0,0,-1 --name shank", csv);
  assert_non_null(strstr(out, "264 on 24 lines"));
  assert_non_null(strstr(out, "cm^2"));
  free(out);
  hexi_frameset set;
  read_frames(csv, &set);
  assert_int_equal(set.nframe, 264);
  assert_string_equal(set.frame[0].name, "shank_L0_N0");
  for (int i = 0; i < set.nframe; i++) assert_true(fabs(hypot(set.frame[i].o[0], set.frame[i].o[1]) - 0.12) < 0.5e-3);
  assert_true(fabs(hexi_frameset_area(&set) - 2 * PI * 0.12 * 0.2) < 0.01 * 2 * PI * 0.12 * 0.2);
  assert_false(set.has_nodes);
  hexi_frameset_free(&set);
  /* fitted axis and a limb: the summary names the fit, the CSV gets the node columns */
  snprintf(args, sizeof args, "frames '%s' --cuff --name cyl --limb-cone 0,0,0.05,0,0,-0.3,0.115,0.115 -o '%s'", stl,
           csv);
  out = run_ok(args);
  assert_non_null(strstr(out, "fitted"));
  const char *rad = strstr(out, "radius ");
  assert_non_null(rad);
  assert_true(fabs(atof(rad + 7) - 120) < 0.5); /* mm */
  free(out);
  read_frames(csv, &set);
  assert_true(set.has_nodes);
  assert_int_equal(set.nframe, 264);
  assert_string_equal(set.frame[0].name, "cyl_L0_N0");
  for (int i = 0; i < set.nframe; i++) assert_true(fabs(set.frame[i].gap - 0.005) < 1e-5);
  hexi_frameset_free(&set);
}

/* An open cylinder (radius 120 mm, length 200 mm) as OBJ in mm with every fifth
 * triangle flipped: hexi frames repairs it, says what it repaired, and samples
 * the same 24 x 11 frames as on the clean cylinder. */
static void flipped_input_repaired_with_warning(void **state) {
  enum { NAROUND = 48, NALONG = 10 };
  char b1[4096], b2[4096], args[16384];
  const char *obj = tmp_keep(b1, "flipped.obj"), *csv = tmp_keep(b2, "flipped.csv");
  FILE *fp = fopen(obj, "w");
  assert_non_null(fp);
  for (int j = 0; j <= NALONG; j++)
    for (int i = 0; i < NAROUND; i++)
      fprintf(fp, "v %.17g %.17g %.17g\n", 120 * cos(2 * PI * i / NAROUND), 120 * sin(2 * PI * i / NAROUND),
              -200.0 * j / NALONG);
  int k = 0, nflipped = 0;
  for (int j = 0; j < NALONG; j++)
    for (int i = 0; i < NAROUND; i++) {
      int a = j * NAROUND + i + 1, b = j * NAROUND + (i + 1) % NAROUND + 1, c = a + NAROUND, d = b + NAROUND;
      int tri[2][3] = {{a, c, b}, {b, c, d}};
      for (int h = 0; h < 2; h++, k++) {
        int flip = k % 5 == 0;
        nflipped += flip;
        fprintf(fp, "f %d %d %d\n", tri[h][0], tri[h][flip ? 2 : 1], tri[h][flip ? 1 : 2]);
      }
    }
  fclose(fp);
  snprintf(args, sizeof args, "frames '%s' --cuff -o '%s'", obj, csv);
  char *text = run_ok(args);
  char want[128];
  snprintf(want, sizeof want, "flipped.obj: repaired before use: %d triangles reversed", nflipped);
  if (!strstr(text, want)) fprintf(stderr, "expected '%s' in:\n%s\n", want, text);
  assert_non_null(strstr(text, want));
  assert_non_null(strstr(text, "frames      264 on 24 lines"));
  free(text);
  hexi_frameset set;
  read_frames(csv, &set);
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    assert_true(fabs(hypot(f->o[0], f->o[1]) - 0.12) < 0.5e-3);
    assert_true(f->n[0] * f->o[0] + f->n[1] * f->o[1] < 0); /* towards the axis */
  }
  hexi_frameset_free(&set);
}

static void seat_frames(void **state) {
  char b1[4096], b2[4096];
  const char *stl = tmp_keep(b1, "plate.stl"), *csv = tmp_keep(b2, "plate.csv");
  char *out = shape_then_frames("seat --length 0.4 --width 0.2 --thickness 0.01", stl, "--seat --grid 40x20 --name plate",
                                csv);
  assert_non_null(strstr(out, "800 in 40 rows"));
  free(out);
  hexi_frameset set;
  read_frames(csv, &set);
  assert_int_equal(set.nframe, 800);
  assert_string_equal(set.frame[21].name, "plate_R1_C1");
  assert_true(isnan(set.frame[0].angle_deg));
  assert_true(fabs(hexi_frameset_area(&set) - 0.08) < 1e-6);
  hexi_frameset_free(&set);
}

static void bad_input(void **state) {
  char args[16384];
  char b1[4096], b2[4096], b3[4096], b4[4096];
  const char *csv = tmp_keep(b1, "bad.csv"), *stl = tmp_keep(b2, "cyl2.stl"), *plate = tmp_keep(b3, "plate2.stl");
  snprintf(args, sizeof args, "shape cuff --radius 0.12 --length 0.2 --extent 360 --thickness 0 -o '%s'", stl);
  free(run_ok(args));
  snprintf(args, sizeof args, "shape seat --thickness 0 -o '%s'", plate);
  free(run_ok(args));
  snprintf(args, sizeof args, "frames /nonexistent/cuff.stl --cuff -o '%s'", csv);
  run_bad(args, "/nonexistent/cuff.stl", csv);
  snprintf(args, sizeof args, "frames '%s' --seat --grid 0x5 -o '%s'", plate, csv);
  run_bad(args, "--grid '0x5'", csv);
  snprintf(args, sizeof args, "frames '%s' --cuff --seat -o '%s'", stl, csv);
  run_bad(args, "exactly one of --cuff and --seat", csv);
  snprintf(args, sizeof args, "frames '%s' --cuff --axis 0.3,0,0,0,0,-1 -o '%s'", stl, csv);
  run_bad(args, "outside the cuff", csv);
  /* a flat plate has no inner surface about an axis through it: its surface faces along the axis */
  snprintf(args, sizeof args, "frames '%s' --cuff --axis 0,0,0,0,0,-1 -o '%s'", plate, csv);
  run_bad(args, "runs across the cuff", csv);
  /* every line in the opening of a half cuff: all rays miss */
  char b5[4096];
  const char *half = tmp_keep(b5, "half2.stl");
  snprintf(args, sizeof args, "shape cuff --radius 0.12 --length 0.2 --extent 180 --thickness 0 -o '%s'", half);
  free(run_ok(args));
  snprintf(args, sizeof args, "frames '%s' --cuff --axis 0,0,-0.1,0,0,-1 --front -1,0,0 --from -60 --to 60 -o '%s'",
           half, csv);
  run_bad(args, "no ray from the axis meets the surface", csv);
  snprintf(args, sizeof args, "frames '%s' --cuff --axis 0,0,0,0,0,0 -o '%s'", stl, csv);
  run_bad(args, "direction", csv);
  snprintf(args, sizeof args, "frames '%s' --cuff --every 0 -o '%s'", stl, csv);
  run_bad(args, "--every 0 must be positive", csv);
  /* each option named alone, with its value */
  const char *positive[][2] = {{"--spacing -0.01", "--spacing -0.01 must be positive"},
                               {"--max-gap 0", "--max-gap 0 must be positive"},
                               {"--limb-aspect -2", "--limb-aspect -2 must be positive"},
                               {"--threads 0", "--threads 0 must be positive"},
                               {"--spacing nan", "--spacing"}};
  for (int k = 0; k < 5; k++) {
    snprintf(args, sizeof args, "frames '%s' --cuff %s -o '%s'", stl, positive[k][0], csv);
    run_bad(args, positive[k][1], csv);
  }
  snprintf(args, sizeof args, "frames '%s' --cuff --every 400 -o '%s'", stl, csv);
  run_bad(args, "more than a full turn", csv);
  /* NaN coordinates */
  const char *nan_stl = tmp_keep(b4, "nan.stl");
  test_write_text(nan_stl, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\nendloop\n"
                      "endfacet\nendsolid x\n");
  snprintf(args, sizeof args, "frames '%s' --seat -o '%s'", nan_stl, csv);
  run_bad(args, "nan.stl", csv);
  /* a millimetre cuff read as metres is 240 m across: refused with the unit that fits */
  snprintf(args, sizeof args, "frames '%s' --cuff --unit m -o '%s'", stl, csv);
  run_bad(args, "did you mean --unit mm?", csv);
  snprintf(args, sizeof args, "frames '%s' --cuff --limb '%s' --limb-unit m -o '%s'", stl, stl, csv);
  run_bad(args, "implausibly large", csv);
  /* a limb that no frame's ray meets (a plate beside the cuff, a cone far away) */
  snprintf(args, sizeof args, "frames '%s' --cuff --limb '%s' -o '%s'", stl, plate, csv);
  run_bad(args, "misses the limb", csv);
  snprintf(args, sizeof args, "frames '%s' --cuff --limb-cone 1,1,0,1,1,-0.2,0.05,0.05 --every 90 -o '%s'", stl, csv);
  run_bad(args, "misses the limb", csv);
  /* the output names a directory: bad usage, not a failed computation */
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", csv);
  *strrchr(dir, '/') = '\0';
  snprintf(args, sizeof args, "frames '%s' --cuff -o '%s'", stl, dir);
  assert_int_equal(test_run_hexi(args, test_tmp("bad.txt")), 2);
  snprintf(args, sizeof args, "frames '%s' --cuff -o '%s/'", stl, dir);
  run_bad(args, "is a directory, not an output file", csv);
  /* unknown format, empty mesh */
  const char *xyz = tmp_keep(b4, "cuff.xyz");
  test_write_text(xyz, "0 0 0\n");
  snprintf(args, sizeof args, "frames '%s' --cuff -o '%s'", xyz, csv);
  run_bad(args, "unknown mesh format '.xyz'", csv);
  const char *empty = tmp_keep(b4, "empty.stl");
  test_write_text(empty, "solid e\nendsolid e\n");
  snprintf(args, sizeof args, "frames '%s' --cuff -o '%s'", empty, csv);
  run_bad(args, "holds no triangles", csv);
  /* shape: unknown kind, bad sizes */
  snprintf(args, sizeof args, "shape sphere -o '%s'", csv);
  run_bad(args, "unknown shape", csv);
  snprintf(args, sizeof args, "shape cuff --extent 400 -o '%s'", csv);
  run_bad(args, "extent", csv);
  /* an output not named .stl: refused (it used to get an STL whatever its name) */
  char b6[4096];
  const char *obj = tmp_keep(b6, "s.obj");
  snprintf(args, sizeof args, "shape cuff -o '%s'", obj);
  run_bad(args, "hexi shape writes STL only; name the file .stl", obj);
  assert_int_equal(test_run_hexi("frames --help", NULL), 0);
  assert_int_equal(test_run_hexi("shape --help", NULL), 0);
  assert_int_equal(test_run_hexi("bench --help", NULL), 0);
  assert_int_equal(test_run_hexi("bench frames --help", NULL), 0);
  assert_int_equal(test_run_hexi("bench no-such-benchmark", NULL), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(shape_and_cuff_frames),
      cmocka_unit_test(seat_frames),
      cmocka_unit_test(flipped_input_repaired_with_warning),
      cmocka_unit_test(bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
