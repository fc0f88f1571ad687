/* hexi demo: the default study writes every interface in every format, and the
 * summary it prints agrees with the files. */
#include "support.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cad_in/cad_in.h"

static const char *interfaces[] = {"thigh_cuff", "shank_cuff", "foot_strap", "seat"};
#define NIFACE 4

static void demo_writes_every_interface(void **state) {
  char dir[4096], args[8192];
  snprintf(dir, sizeof dir, "%s", test_tmp("demo-out"));
  snprintf(args, sizeof args, "demo -o '%s' --quiet", dir);
  const char *out = test_tmp("demo.txt");
  assert_int_equal(test_run_hexi_split(args, out, NULL), 0);
  char *summary = test_read_file(out, NULL);
  assert_non_null(summary);

  int total = 0;
  for (int i = 0; i < NIFACE; i++) {
    const char *ext[] = {"csv", "step", "igs", "any"};
    char path[8192 + 64];
    for (int k = 0; k < 4; k++) {
      snprintf(path, sizeof path, "%s/%s.%s", dir, interfaces[i], ext[k]);
      assert_true(test_file_exists(path));
    }
    /* Every frame has a human node, carries the interface's name and a positive area. */
    snprintf(path, sizeof path, "%s/%s.csv", dir, interfaces[i]);
    hexi_frameset set;
    hexi_frameset_init(&set);
    hexi_error err;
    hexi_error_clear(&err);
    assert_int_equal(cadin_frames_read_csv(path, &set, &err), HEXI_OK);
    assert_true(set.nframe > 0);
    assert_true(set.has_nodes);
    for (int f = 0; f < set.nframe; f++) {
      assert_int_equal(strncmp(set.frame[f].name, interfaces[i], strlen(interfaces[i])), 0);
      assert_true(set.frame[f].area > 0);
    }
    /* The summary line of this interface states its frame count and area. */
    const char *line = strstr(summary, interfaces[i]);
    assert_non_null(line);
    char kind[16];
    int nframe;
    assert_int_equal(sscanf(line + strlen(interfaces[i]), "%15s %d", kind, &nframe), 2);
    assert_int_equal(nframe, set.nframe);
    const char *area = strstr(line, " cm^2");
    assert_non_null(area);
    const char *p = area;
    while (p > line && p[-1] != ' ') p--;
    double area_cm2 = strtod(p, NULL);
    assert_true(fabs(area_cm2 - 1e4 * hexi_frameset_area(&set)) < 0.006);
    total += set.nframe;
    hexi_frameset_free(&set);
  }
  /* The seat is the 40 x 20 pressure-mat layout, fully on the seat surface. */
  assert_non_null(strstr(summary, "seat         seat      800"));
  const char *t = strstr(summary, "total");
  assert_non_null(t);
  int ntotal = 0;
  char word[16];
  assert_int_equal(sscanf(t, "%15s %d", word, &ntotal), 2);
  assert_int_equal(ntotal, total);
  free(summary);

  /* The two thesis studies, every variant in its folder with the interface outputs, and results.json
   * naming each variant; the summary table printed per study. */
  static const char *const studies[2][7] = {{"chairless_chair", "CM", "KJ", NULL},
                                            {"knee_exo", "CMDS", "KJ", "KJDS", "CMKJDS", "IA", NULL}};
  char *printed = test_read_file(out, NULL);
  assert_non_null(printed);
  for (int k = 0; k < 2; k++) {
    char path[8192 + 128];
    snprintf(path, sizeof path, "%s/%s/results.json", dir, studies[k][0]);
    char *results = test_read_file(path, NULL);
    assert_non_null(results);
    assert_non_null(strstr(printed, studies[k][0]));
    for (int v = 1; studies[k][v]; v++) {
      char key[64];
      snprintf(key, sizeof key, "\"%s\":", studies[k][v]);
      assert_non_null(strstr(results, key));
      snprintf(path, sizeof path, "%s/%s/%s/interfaces.csv", dir, studies[k][0], studies[k][v]);
      assert_true(test_file_exists(path));
      snprintf(path, sizeof path, "%s/%s/%s/contact_nodes.csv", dir, studies[k][0], studies[k][v]);
      assert_true(test_file_exists(path));
    }
    assert_non_null(strstr(results, "\"bw_share_exo\""));
    free(results);
  }
  assert_non_null(strstr(printed, "exo share of BW [%]"));
  free(printed);

  /* Nothing but the results is left in the directory (no temporaries). */
  DIR *d = opendir(dir);
  assert_non_null(d);
  int nfile = 0, ndir = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (e->d_name[0] == '.') {
      assert_true(!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."));
      continue;
    }
    char path[8192 + 300];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    assert_int_equal(stat(path, &st), 0);
    if (S_ISDIR(st.st_mode)) ndir++;
    else nfile++;
  }
  closedir(d);
  assert_int_equal(nfile, 4 * NIFACE);
  assert_int_equal(ndir, 2);
}

static void demo_bad_data_dir(void **state) {
  char args[8192];
  snprintf(args, sizeof args, "demo -o '%s' --data /nonexistent-hexi-data", test_tmp("demo-bad"));
  const char *out = test_tmp("demo-bad.txt");
  assert_int_equal(test_run_hexi(args, out), 2);
  char *text = test_read_file(out, NULL);
  assert_non_null(strstr(text, "/nonexistent-hexi-data/examples/"));
  free(text);
}

/* A data folder whose last interface (the seat) is broken: the demo stops with
 * exit 2 naming it and writes nothing, not even the output folder. */
static void demo_bad_interface_writes_nothing(void **state) {
  char data[4096], examples[4096 + 16], out[4096], src[8192], dst[8192], args[16384];
  snprintf(data, sizeof data, "%s", test_tmp("demo-data"));
  snprintf(examples, sizeof examples, "%s/examples", data);
  snprintf(out, sizeof out, "%s", test_tmp("demo-none"));
  mkdir(data, 0777);
  mkdir(examples, 0777);
  const char *files[] = {"thigh_cuff.stl", "thigh_limb.stl", "shank_cuff.stl", "shank_limb.stl", "foot_strap.stl",
                         "foot_limb.stl", "seat_thigh.stl"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    snprintf(src, sizeof src, "%s/examples/%s", HEXI_DATA_DIR, files[i]);
    snprintf(dst, sizeof dst, "%s/%s", examples, files[i]);
    remove(dst);
    assert_int_equal(symlink(src, dst), 0);
  }
  snprintf(dst, sizeof dst, "%s/seat.stl", examples);
  FILE *fp = fopen(dst, "w");
  assert_non_null(fp);
  fputs("solid seat\nendsolid seat\n", fp);
  fclose(fp);
  snprintf(args, sizeof args, "rm -rf '%s'", out);
  assert_int_equal(system(args), 0);
  snprintf(args, sizeof args, "demo -o '%s' --data '%s'", out, data);
  const char *log = test_tmp("demo-none.txt");
  assert_int_equal(test_run_hexi(args, log), 2);
  char *text = test_read_file(log, NULL);
  assert_non_null(strstr(text, "seat.stl: holds no triangles"));
  free(text);
  assert_false(test_file_exists(out));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(demo_writes_every_interface),
      cmocka_unit_test(demo_bad_data_dir),
      cmocka_unit_test(demo_bad_interface_writes_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
