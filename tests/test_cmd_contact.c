/* hexi run on studies with contact interfaces that are wrong (exit code 2, the message naming the study
 * file and the line, nothing written to -o DIR): an interface on a segment the exoskeleton lacks, on a
 * body the model lacks, a pressure map of another size than the seat grid, a friction <= 0, a negative
 * strength, a motion window reaching past the motion; and one that is right: a seat given as a frames
 * CSV of `hexi frames` without nodes, with a limb (the nodes come from the limb). */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "study/study.h"

static const char *SEAT_MESH = HEXI_DATA_DIR "/examples/seat.stl";

/* Run "hexi run STUDY -o DIR" (DIR removed first) on text; returns the exit code, stderr in *log
 * (malloc'd). */
static int run_study(const char *name, const char *text, const char **dir_out, char **log) {
  const char *study = test_tmp(name);
  char dirname[256], errname[256], args[8192];
  snprintf(dirname, sizeof dirname, "%s_out", name);
  snprintf(errname, sizeof errname, "%s.err", name);
  const char *dir = test_tmp(dirname), *err = test_tmp(errname);
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  assert_int_equal(system(args), 0);
  test_write_text(study, text);
  snprintf(args, sizeof args, "run '%s' -o '%s'", study, dir);
  int rc = test_run_hexi_split(args, NULL, err);
  size_t len;
  *log = test_read_file(err, &len);
  assert_non_null(*log);
  if (dir_out) *dir_out = dir;
  return rc;
}

/* text is refused: exit 2, "STUDY:LINE:" and what in the message, no output folder. */
static void refused(const char *name, const char *text, int line, const char *what) {
  const char *dir = NULL;
  char *log = NULL;
  int rc = run_study(name, text, &dir, &log);
  char where[4200];
  snprintf(where, sizeof where, "%s:%d:", test_tmp(name), line);
  if (rc != 2 || !strstr(log, where) || !strstr(log, what))
    fprintf(stderr, "expected exit 2, '%s' and '%s'; got exit %d:\n%s", where, what, rc, log);
  assert_int_equal(rc, 2);
  assert_non_null(strstr(log, where));
  assert_non_null(strstr(log, what));
  assert_false(test_file_exists(dir));
  free(log);
}

static void interface_segment_not_in_the_exoskeleton(void **state) {
  (void)state;
  char text[4096];
  snprintf(text, sizeof text,
           "exoskeleton:\n"
           "  file: %s\n"
           "  attachments:\n"
           "    - {frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}\n"
           "interfaces:\n"
           "  - name: thigh\n"
           "    kind: cuff\n"
           "    segment: thigh_plate\n" /* line 8 */
           "    body: femur_r\n"
           "    mesh: {file: %s/examples/thigh_cuff.stl, unit: mm}\n",
           KNEE_EXO, HEXI_DATA_DIR);
  refused("bad_segment.yaml", text, 8, "has no segment 'thigh_plate'; its segments: thigh_shell, shank_upper, shank_shell");
}

/* The body carrying the nodes (the limb's body) of an interface, and of a ground zone, not in the model:
 * the message is at the item's line. */
static void interface_body_not_in_the_model(void **state) {
  (void)state;
  char text[4096];
  snprintf(text, sizeof text,
           "interfaces:\n"
           "  - name: chair\n" /* line 2 */
           "    kind: seat\n"
           "    segment: ground\n"
           "    body: thigh_r\n"
           "    mesh: {file: %s, unit: mm}\n"
           "    limb: {mesh: %s/examples/seat_thigh.stl, unit: mm, frame: segment}\n"
           "    sampling: {grid: 10x5}\n",
           SEAT_MESH, HEXI_DATA_DIR);
  refused("bad_body.yaml", text, 2, "'chair': body 'thigh_r' is not a body of the model");
  refused("bad_zone_body.yaml",
          "ground:\n"
          "  - name: floor_r\n"
          "    body: calcn_r\n"
          "    nodes: {heel: [0, -0.02, 0], toe: [0.2, -0.02, 0], width: 0.09}\n"
          "  - name: floor_x\n" /* line 5 */
          "    body: foot_r\n"
          "    nodes: {heel: [0, -0.02, 0], toe: [0.2, -0.02, 0], width: 0.09}\n",
          5, "'floor_x': body 'foot_r' is not a body of the model");
}

/* An 8 x 5 mat under a 10 x 5 seat grid: the message gives both sizes and the pressure map's line. */
static void pressure_map_of_another_size(void **state) {
  (void)state;
  const char *mat = test_tmp("mat_8x5.csv");
  char text[4096] = "";
  for (int r = 0; r < 8; r++) strcat(text, "0,1.5,2.5,1.5,0\n");
  test_write_text(mat, text);
  snprintf(text, sizeof text,
           "interfaces:\n"
           "  - name: chair\n"
           "    kind: seat\n"
           "    segment: ground\n"
           "    body: femur_r\n"
           "    mesh: {file: %s, unit: mm}\n"
           "    sampling: {grid: 10x5}\n"
           "    pressure_map: {file: %s, threshold: 0.5}\n", /* line 8 */
           SEAT_MESH, mat);
  refused("bad_map.yaml", text, 8, "has 8 x 5 cells but the seat grid is 10 x 5");
}

/* mu = 0 and mu < 0, at an interface and at a ground zone; strengths below zero (a number, a gradient
 * factor, a fraction of body weight). */
static void friction_and_strength_out_of_range(void **state) {
  (void)state;
  static const char *zone = "ground:\n"
                            "  - name: floor_r\n"
                            "    body: calcn_r\n"
                            "    nodes: {heel: [0, -0.02, 0], toe: [0.2, -0.02, 0], width: 0.09}\n";
  char text[4096];
  snprintf(text, sizeof text, "%s    friction: 0\n", zone);
  refused("mu_zero.yaml", text, 5, "friction must be positive (a coefficient mu > 0), not 0");
  snprintf(text, sizeof text, "%s    friction: -0.3\n", zone);
  refused("mu_negative.yaml", text, 5, "friction must be positive (a coefficient mu > 0), not -0.3");
  snprintf(text, sizeof text, "%s    strength: -50\n", zone);
  refused("strength_negative.yaml", text, 5, "strength must be positive (N per element), not -50");
  snprintf(text, sizeof text, "%s    strength: {bw_fraction: -0.4}\n", zone);
  refused("bw_fraction_negative.yaml", text, 5, "bw_fraction must be positive");
  const char *seat = "interfaces:\n"
                     "  - name: chair\n"
                     "    kind: seat\n"
                     "    segment: ground\n"
                     "    body: femur_r\n"
                     "    mesh: {file: %s, unit: mm}\n"
                     "    %s\n"; /* line 7 */
  snprintf(text, sizeof text, seat, SEAT_MESH, "friction: 0");
  refused("seat_mu_zero.yaml", text, 7, "friction must be positive");
  snprintf(text, sizeof text, seat, SEAT_MESH, "strength: {s0: 9, c1: -0.5, c2: 1.2}");
  refused("seat_gradient_negative.yaml", text, 7, "strength factors c1 and c2 must be >= 0");
  snprintf(text, sizeof text, seat, SEAT_MESH, "strength: {s0: -9}");
  refused("seat_s0_negative.yaml", text, 7, "strength s0 must be positive (N per element)");
}

/* The bundled squat runs 0 .. 4 s: windows 5 .. 10 s and 3.9 .. 10 s reach past it and are refused,
 * naming the file, the motion's line and both ranges (a wrong file or a time in the wrong unit must not
 * shorten the analysis silently). */
static void motion_window_outside_the_motion(void **state) {
  (void)state;
  char text[4096];
  const char *motion = "name: window\nground:\n"
                       "  - {name: floor_r, body: calcn_r, nodes: {heel: [0, -0.02, 0], toe: [0.2, -0.02, 0], width: 0.09}}\n"
                       "  - {name: floor_l, body: calcn_l, nodes: {heel: [0, -0.02, 0], toe: [0.2, -0.02, 0], width: 0.09}}\n"
                       "motion: {file: %s, from: %g, to: 10}\n"; /* line 5 */
  snprintf(text, sizeof text, motion, SQUAT, 5.0);
  refused("window_empty.yaml", text, 5, "motion: the analysis window 5 .. 10 s reaches past the motion");
  snprintf(text, sizeof text, motion, SQUAT, 3.9);
  refused("window_partial.yaml", text, 5, "motion: the analysis window 3.9 .. 10 s reaches past the motion");
}

/* A seat given by `hexi frames --seat` (frames only, no nodes) with a limb: the nodes are put on the limb
 * (gaps of the thigh over the curved seat, -11 .. +14 mm), not at the frames' origins (gap 0). */
static void frames_without_nodes_and_a_limb(void **state) {
  (void)state;
  const char *frames = test_tmp("seat_frames.csv"), *log_frames = test_tmp("seat_frames.log");
  char args[8192];
  snprintf(args, sizeof args, "frames '%s' --seat --grid 40x20 -o '%s'", SEAT_MESH, frames);
  assert_int_equal(test_run_hexi(args, log_frames), 0);
  size_t len;
  char *csv = test_read_file(frames, &len);
  assert_non_null(csv);
  assert_null(strstr(csv, "hx")); /* no node columns */
  free(csv);
  char text[4096];
  snprintf(text, sizeof text,
           "name: seat_frames\n"
           "posture: {hip_flexion_r: 90, knee_angle_r: -90}\n"
           "interfaces:\n"
           "  - name: chair\n"
           "    kind: seat\n"
           "    segment: ground\n"
           "    body: femur_r\n"
           "    frames: %s\n"
           "    limb: {mesh: %s/examples/seat_thigh.stl, unit: mm, frame: segment}\n",
           frames, HEXI_DATA_DIR);
  /* compiled, not run: a seat in the world without a floor cannot balance the person, which is beside
   * the point here (the nodes are) */
  cadin_study *spec = test_read_study("seat_frames.yaml", text);
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = study_create(spec, STUDY_RUN, GAIT2392, &s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  cadin_study_free(spec);
  const contact_model *c = s->contact;
  assert_int_equal(c->nnode, 800);
  double gmin = INFINITY, gmax = -INFINITY;
  for (int k = 0; k < c->nnode; k++) {
    gmin = fmin(gmin, c->node_gap0[k]);
    gmax = fmax(gmax, c->node_gap0[k]);
  }
  study_destroy(s);
  assert_true(gmin < -0.005 && gmin > -0.02); /* the thigh sinks into the seat's ends */
  assert_true(gmax > 0.005 && gmax < 0.02);   /* and stands off its middle */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(interface_segment_not_in_the_exoskeleton),
      cmocka_unit_test(interface_body_not_in_the_model),
      cmocka_unit_test(pressure_map_of_another_size),
      cmocka_unit_test(friction_and_strength_out_of_range),
      cmocka_unit_test(motion_window_outside_the_motion),
      cmocka_unit_test(frames_without_nodes_and_a_limb),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
