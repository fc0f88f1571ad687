/* hexi run STUDY.yaml and hexi id STUDY.yaml: hexi id STUDY against hexi id --model on the
 * squat, hexi run on the bundled crouch studies (optimal, balanced, knee compression with
 * muscles above the net one, parseable files, the exoskeleton's straps holding its weight),
 * and nothing written for a bad study. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#define STO_RTOL 1e-6   /* relative (of max(|value|, 1 N or N m)): study .sto against the --model form */
#define BALANCE_TOL 1e-6 /* N or N m: ||C f - d||_inf after a solve */
#define FIT_TOL 1e-9    /* m or rad: misfit of an exoskeleton that can meet its attachments */

/* The squat as a study gives hexi id --model's .sto, column by column. */
typedef struct sto {
  int ncol, nrow;
  char names[4096];
  double *v; /* (nrow x ncol) */
} sto;

static sto read_sto(const char *path) {
  size_t len;
  char *text = test_read_file(path, &len);
  assert_non_null(text);
  sto s = {0, 0, "", NULL};
  char *p = strstr(text, "endheader\n");
  assert_non_null(p);
  p += strlen("endheader\n");
  char *eol = strchr(p, '\n');
  assert_non_null(eol);
  snprintf(s.names, sizeof s.names, "%.*s", (int)(eol - p), p);
  s.ncol = 1;
  for (char *c = p; c < eol; c++) s.ncol += *c == '\t';
  s.v = malloc(len * sizeof *s.v);
  char *q = eol + 1, *end;
  size_t n = 0;
  for (double x = strtod(q, &end); end != q; x = strtod(q, &end)) {
    s.v[n++] = x;
    q = end;
  }
  s.nrow = (int)(n / (size_t)s.ncol);
  assert_int_equal((size_t)s.nrow * (size_t)s.ncol, n);
  free(text);
  return s;
}

static void id_study_matches_model_form(void **state) {
  (void)state;
  const char *study = test_tmp("squat_study.yaml"), *dir = test_tmp("squat_study_out"), *ref = test_tmp("squat_ref.sto"),
             *log = test_tmp("squat_study.log");
  char text[4096], args[8192], path[4200];
  snprintf(text, sizeof text, "motion:\n  file: %s\n  external_loads: %s\n  lowpass: 6\n", SQUAT, SQUAT_LOADS);
  test_write_text(study, text);
  snprintf(args, sizeof args, "id %s -o %s", study, dir);
  assert_int_equal(test_run_hexi(args, log), 0);
  snprintf(args, sizeof args, "id --model %s --motion %s --external-loads %s -o %s", GAIT2392, SQUAT, SQUAT_LOADS, ref);
  assert_int_equal(test_run_hexi(args, log), 0);
  snprintf(path, sizeof path, "%s/inverse_dynamics.sto", dir);
  sto a = read_sto(path), b = read_sto(ref);
  assert_string_equal(a.names, b.names);
  assert_int_equal(a.nrow, 401);
  assert_int_equal(a.nrow, b.nrow);
  double worst = 0.0;
  for (int i = 0; i < a.nrow * a.ncol; i++) worst = fmax(worst, fabs(a.v[i] - b.v[i]) / fmax(fabs(b.v[i]), 1.0));
  assert_true(worst <= STO_RTOL);
  free(a.v);
  free(b.v);
  /* the CSV has the same numbers with units in the names, plus the equation residual */
  snprintf(path, sizeof path, "%s/joint_moments.csv", dir);
  size_t len;
  char *csv = test_read_file(path, &len);
  assert_non_null(csv);
  assert_non_null(strstr(csv, "time_s,pelvis_tilt_moment_Nm,"));
  assert_non_null(strstr(csv, "pelvis_tx_force_N"));
  assert_non_null(strstr(csv, ",equation_residual_N_Nm\n"));
  free(csv);
}

static cJSON *read_json(const char *dir, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  size_t len;
  char *text = test_read_file(path, &len);
  assert_non_null(text);
  cJSON *j = cJSON_Parse(text);
  free(text);
  assert_non_null(j);
  return j;
}

/* Column `name` of the first data row of DIR/FILE; fails the test when absent. */
static double csv_value(const char *dir, const char *file, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  double v = test_csv_first(path, name);
  if (isnan(v)) fprintf(stderr, "%s: no column %s\n", path, name);
  assert_false(isnan(v));
  return v;
}

/* hexi run on a bundled crouch study: optimal, balanced, files present and parseable. */
static cJSON *run_crouch(const char *study, const char *dir, double mass_kg) {
  char args[8192];
  snprintf(args, sizeof args, "run %s/%s -o %s", STUDIES, study, dir);
  assert_int_equal(test_run_hexi(args, test_tmp("run.log")), 0);
  static const char *files[] = {"inverse_dynamics.sto", "joint_moments.csv", "muscles.csv", "reactions.csv"};
  char path[4200];
  for (int i = 0; i < 4; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, files[i]);
    assert_true(test_file_exists(path));
  }
  static const char *json[] = {"joint_moments.json", "muscles.json", "reactions.json"};
  for (int i = 0; i < 3; i++) {
    cJSON *j = read_json(dir, json[i]);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "frames")), 1);
    assert_non_null(cJSON_GetObjectItem(j, "units"));
    cJSON_Delete(j);
  }
  cJSON *sum = read_json(dir, "summary.json");
  cJSON *rec = cJSON_GetObjectItem(sum, "recruitment");
  assert_int_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(rec, "statuses"), "optimal")->valueint, 1);
  assert_true(cJSON_GetObjectItem(cJSON_GetObjectItem(rec, "worst_equation_residual"), "value")->valuedouble < BALANCE_TOL);
  assert_true(cJSON_GetObjectItem(cJSON_GetObjectItem(sum, "inverse_dynamics"), "worst_equation_residual")->valuedouble <
              BALANCE_TOL);
  assert_close(cJSON_GetObjectItem(cJSON_GetObjectItem(sum, "model"), "mass_kg")->valuedouble, mass_kg, 1e-9);
  /* muscles press the knee together harder than the net load alone does */
  for (int side = 0; side < 2; side++) {
    char with[64], net[64];
    snprintf(with, sizeof with, "knee_%c_tibia_compression_N", "rl"[side]);
    snprintf(net, sizeof net, "knee_%c_net_tibia_compression_N", "rl"[side]);
    double c_with = csv_value(dir, "reactions.csv", with), c_net = csv_value(dir, "reactions.csv", net);
    assert_true(c_net > 0);
    assert_true(c_with > c_net);
  }
  assert_true(fabs(csv_value(dir, "muscles.csv", "residual_pelvis_FY+_N")) < 1.0);
  return sum;
}

static void run_static_crouch(void **state) {
  (void)state;
  cJSON *sum = run_crouch("crouch.yaml", test_tmp("crouch_out"), 70.0);
  assert_true(cJSON_IsNull(cJSON_GetObjectItem(sum, "exoskeleton")));
  cJSON *scaling = cJSON_GetObjectItem(cJSON_GetObjectItem(sum, "subject"), "scaling");
  assert_close(cJSON_GetObjectItem(scaling, "length_factor")->valuedouble, 1.75 / 1.80, 1e-12);
  cJSON_Delete(sum);
}

/* The knee exoskeleton on the crouch: placed without misfit, held by its straps, and the
 * straps' vertical reactions on the exoskeleton carry its weight. */
static void run_crouch_with_exo(void **state) {
  (void)state;
  const char *dir = test_tmp("crouch_exo_out");
  cJSON *sum = run_crouch("crouch_knee_exo.yaml", dir, 70.0 + 1.9); /* subject and exoskeleton */
  cJSON *fit = cJSON_GetObjectItem(cJSON_GetObjectItem(sum, "exoskeleton"), "fit");
  assert_non_null(fit);
  assert_true(cJSON_GetObjectItem(fit, "max_translation_misfit_m")->valuedouble < FIT_TOL);
  assert_true(cJSON_GetObjectItem(fit, "max_rotation_misfit_rad")->valuedouble < FIT_TOL);
  cJSON_Delete(sum);
  double fy = csv_value(dir, "reactions.csv", "thigh_strap_fy_N") + csv_value(dir, "reactions.csv", "shank_strap_fy_N");
  /* 0.9 + 0.4 + 0.6 kg of exoskeleton, held still: its straps push it up by its weight */
  assert_close(fy, 1.9 * 9.80665, 1e-6);
}

/* A bad study: exit 2 naming the file and line, and no output folder. */
static void bad_study_writes_nothing(void **state) {
  (void)state;
  const char *study = test_tmp("bad_study.yaml"), *dir = test_tmp("bad_study_out"), *log = test_tmp("bad_study.log");
  char args[8192];
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  assert_int_equal(system(args), 0);
  test_write_text(study, "posture:\n  knee_angle_r: -60\n  elbow_flexion: 90\n");
  snprintf(args, sizeof args, "run %s -o %s", study, dir);
  assert_int_equal(test_run_hexi(args, log), 2);
  assert_false(test_file_exists(dir));
  size_t len;
  char *text = test_read_file(log, &len);
  char where[4200];
  snprintf(where, sizeof where, "%s:3:", study);
  assert_non_null(strstr(text, where));
  assert_non_null(strstr(text, "no coordinate 'elbow_flexion'"));
  free(text);
  test_write_text(study, "loads:\n  - {body: hand_r, mass: 2}\n");
  snprintf(args, sizeof args, "id %s -o %s", study, dir);
  assert_int_equal(test_run_hexi(args, log), 2);
  assert_false(test_file_exists(dir));
  text = test_read_file(log, &len);
  assert_non_null(strstr(text, "no body 'hand_r'"));
  free(text);
  /* an empty study, and one of comments only: a clear message, not libfyaml's internal one */
  const char *empty[] = {"", "# nothing yet\n\n"};
  for (int e = 0; e < 2; e++) {
    test_write_text(study, empty[e]);
    snprintf(args, sizeof args, "run %s -o %s", study, dir);
    assert_int_equal(test_run_hexi(args, log), 2);
    assert_false(test_file_exists(dir));
    text = test_read_file(log, &len);
    snprintf(where, sizeof where, "%s: empty: no YAML keys in the file", study);
    if (!strstr(text, where) || strstr(text, "fy_parse")) fail_msg("message '%s'", text);
    free(text);
  }
  /* a folder or a device given as the study */
  const char *notfile[][2] = {{HEXI_TEST_TMP, "study file is a directory, not a file"},
                              {"/dev/null", "/dev/null: study file is not a regular file"}};
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "run '%s' -o %s", notfile[k][0], dir);
    assert_int_equal(test_run_hexi(args, log), 2);
    assert_false(test_file_exists(dir));
    text = test_read_file(log, &len);
    if (!strstr(text, notfile[k][1])) fail_msg("message '%s'", text);
    free(text);
  }
  snprintf(args, sizeof args, "run %s -o %s", study, dir);
  /* a second document: the line where it starts */
  test_write_text(study, "name: a\nposture: {knee_angle_r: -60}\n---\nname: b\n");
  assert_int_equal(test_run_hexi(args, log), 2);
  assert_false(test_file_exists(dir));
  text = test_read_file(log, &len);
  snprintf(where, sizeof where, "%s:3: a second YAML document starts here", study);
  if (!strstr(text, where)) fail_msg("message '%s'", text);
  free(text);
}

/* A run whose frames cannot be balanced (no floor, no residuals): the results are written with each
 * frame's status, and the exit code is 1 — the computation ran but failed — with a message saying so. */
static void run_not_optimal_exits_1(void **state) {
  (void)state;
  const char *study = test_tmp("unbalanced.yaml"), *dir = test_tmp("unbalanced_out"), *log = test_tmp("unbalanced.log");
  char args[8192];
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  assert_int_equal(system(args), 0);
  test_write_text(study, "posture: {knee_angle_r: -30}\nrecruitment: {residuals: {force: 0, moment: 0}}\n");
  snprintf(args, sizeof args, "run %s -o %s", study, dir);
  assert_int_equal(test_run_hexi(args, log), 1);
  char *text = test_read_file(log, NULL);
  assert_non_null(strstr(text, "1 of 1 frames were not solved to optimality"));
  assert_non_null(strstr(text, "the results are written"));
  free(text);
  snprintf(args, sizeof args, "%s/muscles.csv", dir);
  assert_true(test_file_exists(args));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(id_study_matches_model_form),
      cmocka_unit_test(run_static_crouch),
      cmocka_unit_test(run_crouch_with_exo),
      cmocka_unit_test(bad_study_writes_nothing),
      cmocka_unit_test(run_not_optimal_exits_1),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
