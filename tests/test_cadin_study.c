/* The study file reader (cadin_study_read): every key with its unit conversion, what is left
 * unset, bad input with its file and line. (The study compiled and run: test_study.c; the
 * commands: test_cmd_study.c.) */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"

#define DEG HEXI_DEG
#define EXACT 1e-12     /* relative: numbers that are only converted */

/* Read text as a study and expect HEXI_EINPUT with "<file>:<line>:" and want in the message. */
static void read_bad(const char *text, int line, const char *want) {
  const char *path = test_tmp("bad.yaml");
  test_write_text(path, text);
  cadin_study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(cadin_study_read(path, &s, &err), HEXI_EINPUT);
  assert_null(s);
  char where[4200];
  snprintf(where, sizeof where, "%s:%d:", path, line);
  if (!strstr(err.msg, where) || !strstr(err.msg, want)) fprintf(stderr, "message: %s\nwanted %s ... %s\n", err.msg, where, want);
  assert_non_null(strstr(err.msg, where));
  assert_non_null(strstr(err.msg, want));
}

/* Every key, in millimetres: values converted once, rails applied, attachments resolved. */
static void reader_every_key(void **state) {
  (void)state;
  const char *exo_motion = test_tmp("exo.mot");
  test_write_text(exo_motion, "exo\nendheader\ntime\tknee\n0\t0\n1\t10\n");
  char text[8192];
  snprintf(text, sizeof text,
           "name: every_key\n"
           "length_unit: mm\n"
           "model: %s\n"
           "subject: {height: 1.62, mass: 58.5, fat: 0.31, sex: female}\n"
           "posture: {hip_flexion_r: 30, pelvis_ty: 900}\n"
           "motion:\n"
           "  file: %s\n"
           "  external_loads: %s\n"
           "  lowpass: 8\n"
           "  from: 0.5\n"
           "  to: 1.5\n"
           "loads:\n"
           "  - {name: toolbox, body: torso, mass: 5, point: [100, 300, 0]}\n"
           "  - {body: torso, force: [20, 0, -5], torque: [0, 1, 0], point: [0, 400, 0], frame: body}\n"
           "exoskeleton:\n"
           "  file: %s\n"
           "  placement: prescribed\n"
           "  motion: %s\n"
           "  rails: {shank_rail: 20}\n"
           "  attachments:\n"
           "    - frame: thigh_cuff_centre\n"
           "      body: femur_r\n"
           "      xyz: [50, -200, 0]\n"
           "      rpy: [-90, 0, 0]\n"
           "      misalignment: {xyz: [20, 0, 0], rpy: [0, 0, 5]}\n"
           "      constrain: [tx, rz]\n"
           "recruitment:\n"
           "  solver: ipopt\n"
           "  criterion: minmax\n"
           "  actuator_strength: 250\n"
           "  residuals: {force: 5, moment: 7, body: torso}\n",
           GAIT2392, SQUAT, SQUAT_LOADS, KNEE_EXO, exo_motion);
  cadin_study *s = test_read_study("every.yaml", text);
  assert_string_equal(s->name, "every_key");
  assert_string_equal(s->model, GAIT2392);
  assert_true(s->has_subject && s->female);
  assert_close(s->height_m, 1.62, 0);
  assert_close(s->mass_kg, 58.5, 0);
  assert_close(s->fat_fraction, 0.31, 0);
  assert_close(s->length_scale, 1e-3, 0);
  assert_int_equal(s->nposture, 2);
  assert_string_equal(s->posture[0].name, "hip_flexion_r");
  assert_close(s->posture[0].value_rad, 30 * DEG, EXACT);
  assert_close(s->posture[1].value_m, 0.9, EXACT);
  assert_int_equal(s->posture[1].line, 5);
  assert_string_equal(s->motion, SQUAT);
  assert_string_equal(s->external_loads, SQUAT_LOADS);
  assert_close(s->lowpass_hz, 8, 0);
  assert_close(s->t_from, 0.5, 0);
  assert_close(s->t_to, 1.5, 0);
  assert_int_equal(s->nload, 2);
  const cadin_study_load *l = s->load;
  assert_string_equal(l[0].name, "toolbox");
  assert_int_equal(l[0].type, CADIN_LOAD_POINT_MASS);
  assert_close(l[0].mass, 5, 0);
  assert_close(l[0].point[0], 0.1, EXACT);
  assert_close(l[0].point[1], 0.3, EXACT);
  assert_int_equal(l[0].line, 13);
  assert_string_equal(l[1].name, "load2");
  assert_int_equal(l[1].type, CADIN_LOAD_FORCE);
  assert_int_equal(l[1].in_ground, 0);
  assert_close(l[1].force[0], 20, 0);
  assert_close(l[1].force[2], -5, 0);
  assert_close(l[1].torque[1], 1, 0);
  assert_close(l[1].point[1], 0.4, EXACT);
  assert_non_null(s->exo);
  assert_string_equal(s->exo_file, KNEE_EXO);
  assert_int_equal(s->placement, CADIN_EXO_PRESCRIBED);
  assert_string_equal(s->exo_motion, exo_motion);
  int rail = -1;
  for (int j = 0; j < s->exo->njoint; j++)
    if (!strcmp(s->exo->joint[j].name, "shank_rail")) rail = j;
  assert_true(rail >= 0 && s->exo->joint[rail].locked);
  assert_close(s->exo->joint[rail].value, 0.020, EXACT);
  assert_int_equal(s->nattach, 1);
  const cadin_exo_attach *a = s->attach;
  assert_string_equal(a->name, "thigh_cuff_centre_to_femur_r");
  assert_string_equal(a->frame, "thigh_cuff_centre");
  assert_string_equal(a->body, "femur_r");
  assert_close(a->pose.p[0], 0.05, EXACT);
  assert_close(a->pose.p[1], -0.2, EXACT);
  /* rpy [-90, 0, 0]: H's y is the body's -z, H's z the body's y */
  assert_close(a->pose.R[5], 1.0, EXACT);
  assert_close(a->pose.R[7], -1.0, EXACT);
  assert_close(a->offset.p[0], 0.02, EXACT);
  assert_close(a->offset.R[3], sin(5 * DEG), EXACT);
  int want[6] = {1, 0, 0, 0, 0, 1};
  for (int d = 0; d < 6; d++) assert_int_equal(a->constrain[d], want[d]);
  assert_string_equal(s->solver, "ipopt");
  assert_string_equal(s->criterion, "minmax");
  assert_close(s->actuator_strength, 250, 0);
  assert_close(s->residual_force, 5, 0);
  assert_close(s->residual_moment, 7, 0);
  assert_string_equal(s->residual_body, "torso");
  cadin_study_free(s);
}

/* An empty map: every value unset (the study applies the defaults: test_study.c). */
static void reader_defaults(void **state) {
  (void)state;
  cadin_study *s = test_read_study("my_study.yml", "{}\n");
  assert_string_equal(s->name, "test_cadin_study-my_study");
  assert_string_equal(s->model, "");
  assert_false(s->has_subject);
  assert_true(isnan(s->fat_fraction));
  assert_int_equal(s->female, 0);
  assert_int_equal(s->nposture, 0);
  assert_string_equal(s->motion, "");
  assert_string_equal(s->external_loads, "");
  assert_true(isnan(s->lowpass_hz));
  assert_true(isinf(s->t_from) && s->t_from < 0);
  assert_true(isinf(s->t_to) && s->t_to > 0);
  assert_int_equal(s->nload, 0);
  assert_null(s->exo);
  assert_int_equal(s->placement, CADIN_EXO_ATTACHED);
  assert_string_equal(s->solver, "");
  assert_string_equal(s->criterion, "");
  assert_true(isnan(s->actuator_strength));
  assert_true(isnan(s->residual_force));
  assert_true(isnan(s->residual_moment));
  assert_string_equal(s->residual_body, "");
  assert_close(s->length_scale, 1, 0);
  cadin_study_free(s);
  /* an attachment with no constrain list constrains all six directions; load frame ground */
  char text[4096];
  snprintf(text, sizeof text,
           "loads:\n  - {body: torso, force: [0, -10, 0]}\n"
           "exoskeleton:\n  file: %s\n  attachments:\n    - {name: a, frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  s = test_read_study("attach_defaults.yaml", text);
  assert_int_equal(s->load[0].in_ground, 1);
  for (int d = 0; d < 6; d++) assert_int_equal(s->attach[0].constrain[d], 1);
  assert_close(s->attach[0].pose.R[0], 1.0, 0);
  assert_close(s->attach[0].offset.p[0], 0.0, 0);
  cadin_study_free(s);
}

/* Bad input: the message names the study file and the line, and says what is wrong. */
static void reader_errors(void **state) {
  (void)state;
  char text[4096];
  read_bad("name: x\nposture: {knee_angle_r: 10}\nlodas: []\n", 3, "unknown key 'lodas'");
  read_bad("motion:\n  file: no_such_motion.mot\n", 2, "not found");
  read_bad("motion:\n  file: " SQUAT "\n  lowpas: 6\n", 3, "unknown key 'lowpas'");
  read_bad("subject: {height: 1.7, mass: 70,\n          sex: unknown}\n", 2, "sex 'unknown' is not male or female");
  read_bad("loads:\n  - {body: torso, mass: 1}\n  - {body: torso, mass: 2, force: [0, 1, 0]}\n", 3, "not both");
  read_bad("loads:\n  - {body: torso}\n", 2, "not neither");
  read_bad("loads:\n  - {body: torso, mass: -2}\n", 2, "mass must be positive");
  read_bad("posture: {knee_angle_r: fast}\n", 1, "needs a finite number");
  read_bad("length_unit: furlong\n", 1, "length_unit 'furlong'");
  snprintf(text, sizeof text,
           "exoskeleton:\n  file: %s\n  rails:\n    shank_rail: 100\n  attachments:\n"
           "    - {frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  read_bad(text, 4, "outside the joint's limits");
  snprintf(text, sizeof text,
           "length_unit: mm\nexoskeleton:\n  file: %s\n  rails: {ankle_rail: 10}\n  attachments:\n"
           "    - {frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  read_bad(text, 4, "no joint 'ankle_rail'");
  snprintf(text, sizeof text, "exoskeleton:\n  file: %s\n  attachments:\n    - {frame: elbow, body: femur_r}\n", KNEE_EXO);
  read_bad(text, 4, "no frame 'elbow'");
  snprintf(text, sizeof text,
           "exoskeleton:\n  file: %s\n  attachments:\n    - frame: knee_axis\n      body: femur_r\n"
           "      constrain: [tx, twist]\n",
           KNEE_EXO);
  read_bad(text, 6, "'twist' is not one of");
  read_bad("exoskeleton:\n  file: missing_exo.urdf\n", 2, "exoskeleton file: file 'missing_exo.urdf' not found");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(reader_every_key),
      cmocka_unit_test(reader_defaults),
      cmocka_unit_test(reader_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
