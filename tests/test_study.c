/* Study files and the commands that run them: the reader (every key, defaults, unit
 * conversion, bad input with its line), hexi id STUDY against hexi id --model on the squat,
 * an upper-body point mass on the torso in a static posture (m g more at the pelvis),
 * hexi run on the bundled crouch studies (optimal, balanced, knee compression with muscles
 * above the net one, parseable files), and nothing written for a bad study. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cad_in/cad_in.h"
#include "solver/solver.h"

#define GAIT2392 HEXI_DATA_DIR "/models/gait2392_thelen2003muscle.osim"
#define SQUAT HEXI_DATA_DIR "/examples/motion/squat.mot"
#define SQUAT_LOADS HEXI_DATA_DIR "/examples/motion/squat_external_loads.xml"
#define KNEE_EXO HEXI_DATA_DIR "/examples/exo/knee_exo.yaml"
#define STUDIES HEXI_DATA_DIR "/examples/studies"
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define EXACT 1e-12     /* relative: numbers that are only converted */
#define STO_RTOL 1e-6   /* relative (of max(|value|, 1 N or N m)): study .sto against the --model form */
#define MG_RTOL 1e-9    /* relative: the point mass's weight at the pelvis */
#define BALANCE_TOL 1e-6 /* N or N m: ||C f - d||_inf after a solve */
#define FIT_TOL 1e-9    /* m or rad: misfit of an exoskeleton that can meet its attachments */
#define FILTER_FIT_TOL 1e-5 /* rad: filtered exoskeleton coordinates against a placement on the filtered human */

static cadin_study *read_ok(const char *name, const char *text) {
  const char *path = test_tmp(name);
  test_write_text(path, text);
  cadin_study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_study_read(path, &s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_non_null(s);
  return s;
}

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
  cadin_study *s = read_ok("every.yaml", text);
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

/* An empty map: every default of docs/study.md. */
static void reader_defaults(void **state) {
  (void)state;
  cadin_study *s = read_ok("my_study.yml", "{}\n");
  assert_string_equal(s->name, "test_study-my_study");
  assert_string_equal(s->model, "");
  assert_false(s->has_subject);
  assert_true(isnan(s->fat_fraction));
  assert_int_equal(s->female, 0);
  assert_int_equal(s->nposture, 0);
  assert_string_equal(s->motion, "");
  assert_string_equal(s->external_loads, "");
  assert_close(s->lowpass_hz, 6, 0);
  assert_true(isinf(s->t_from) && s->t_from < 0);
  assert_true(isinf(s->t_to) && s->t_to > 0);
  assert_int_equal(s->nload, 0);
  assert_null(s->exo);
  assert_int_equal(s->placement, CADIN_EXO_ATTACHED);
  assert_string_equal(s->solver, "fast");
  assert_string_equal(s->criterion, "poly:3");
  /* the reader's defaults are the solver's (cad_in cannot include solver.h) */
  assert_close(s->actuator_strength, SOLVER_ACTUATOR_STRENGTH, 0);
  assert_close(s->residual_force, SOLVER_RESIDUAL_FORCE, 0);
  assert_close(s->residual_moment, SOLVER_RESIDUAL_MOMENT, 0);
  assert_string_equal(s->residual_body, "");
  assert_close(s->length_scale, 1, 0);
  cadin_study_free(s);
  /* an attachment with no constrain list constrains all six directions; load frame ground */
  char text[4096];
  snprintf(text, sizeof text,
           "loads:\n  - {body: torso, force: [0, -10, 0]}\n"
           "exoskeleton:\n  file: %s\n  attachments:\n    - {name: a, frame: knee_axis, body: femur_r}\n",
           KNEE_EXO);
  s = read_ok("attach_defaults.yaml", text);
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
  read_bad("recruitment:\n  solver: quick\n", 2, "fast or ipopt");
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

/* A static posture, the net forces of inverse dynamics of a study given as text. */
static solver_study *run_id(const char *name, const char *text) {
  cadin_study *spec = read_ok(name, text);
  solver_study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = solver_study_create(spec, SOLVER_STUDY_ID, GAIT2392, &s, &err);
  if (!st) st = solver_study_run(s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  return s;
}

static void free_study(solver_study *s) {
  cadin_study *spec = (cadin_study *)s->spec;
  solver_study_destroy(s);
  cadin_study_free(spec);
}

/* A point mass of m kg on the torso of a static crouch raises the pelvis's vertical net
 * force by exactly m g; a force load given in body axes acts turned by the body. */
static void point_mass_mg(void **state) {
  (void)state;
  static const char *POSTURE = "posture: {hip_flexion_r: 40, knee_angle_r: -60, lumbar_extension: -20, pelvis_tilt: 10}\n";
  const double mass = 7.25;
  char text[2048];
  solver_study *a = run_id("no_mass.yaml", POSTURE);
  snprintf(text, sizeof text, "%sloads:\n  - {name: box, body: torso, mass: %g, point: [0.3, 0.25, 0.1]}\n", POSTURE, mass);
  solver_study *b = run_id("mass.yaml", text);
  const solver_model *m = a->model;
  int ty = solver_model_coord(m, "pelvis_ty"), tx = solver_model_coord(m, "pelvis_tx");
  double g = -m->gravity[1];
  assert_int_equal(a->nframe, 1);
  assert_true(a->static_posture);
  assert_close(b->tau[ty] - a->tau[ty], mass * g, MG_RTOL * mass * g);
  assert_close(b->tau[tx] - a->tau[tx], 0.0, MG_RTOL * mass * g);
  assert_true(b->worst_net_residual < BALANCE_TOL);
  /* the mass in front of the lumbar joint needs more lumbar extension moment (positive) */
  int lumbar = solver_model_coord(m, "lumbar_extension");
  assert_true(b->tau[lumbar] > a->tau[lumbar]);
  free_study(b);
  /* 10 N along the torso's own y axis: the pelvis's net force grows by the turned force */
  snprintf(text, sizeof text, "%sloads:\n  - {body: torso, force: [0, 10, 0], frame: body}\n", POSTURE);
  b = run_id("body_force.yaml", text);
  int torso = solver_model_body(m, "torso");
  solver_kin *kin = solver_kin_create(m);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_kinematics(m, a->q, kin, &err), HEXI_OK);
  const double *R = kin->body_R + 9 * torso;
  assert_close(b->tau[tx] - a->tau[tx], -10.0 * R[1], 1e-9);
  assert_close(b->tau[ty] - a->tau[ty], -10.0 * R[4], 1e-9);
  solver_kin_destroy(kin);
  free_study(b);
  free_study(a);
}

/* The exoskeleton on a motion: placed at every raw row of the squat, its fitted coordinates
 * filtered with the human's, so that at every frame they match a placement on the filtered
 * human coordinates; net forces balance and its passive hinge carries nothing. Prescribed: the knee comes from the exoskeleton motion, and the misfit that
 * leaves is reported. */
static void exo_placement_in_study(void **state) {
  (void)state;
  static const char *ATTACH =
      "  attachments:\n"
      "    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}\n"
      "    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0],\n"
      "       constrain: [tx, ty]}\n";
  char text[4096];
  snprintf(text, sizeof text,
           "motion: {file: %s, external_loads: %s, from: 1.0, to: 1.1}\nexoskeleton:\n  file: %s\n%s", SQUAT,
           SQUAT_LOADS, KNEE_EXO, ATTACH);
  solver_study *s = run_id("squat_exo.yaml", text);
  const solver_model *m = s->model;
  int exo_knee = solver_model_coord(m, "knee"), nc = m->ncoord;
  assert_true(exo_knee >= 0);
  assert_int_equal(s->nframe, 11);
  assert_int_equal(s->nplaced, 401); /* every raw row, not only those analysed */
  assert_true(s->fit.max_translation_m < FIT_TOL && s->fit.max_rotation_rad < FIT_TOL);
  assert_true(s->worst_net_residual < BALANCE_TOL);
  /* placed again on the filtered human coordinates of each frame, the exoskeleton lands where
   * its own filtered coordinates put it, to the accuracy of filtering a nonlinear constraint */
  double *q = malloc(nc * sizeof *q), worst = 0.0;
  solver_kin *kin = solver_kin_create(m);
  hexi_error err;
  hexi_error_clear(&err);
  for (int f = 0; f < s->nframe; f++) {
    memcpy(q, s->q + f * nc, nc * sizeof *q);
    assert_int_equal(solver_exo_place(s->exo, NULL, q, kin, NULL, &err), HEXI_OK);
    worst = fmax(worst, fabs(q[exo_knee] - s->q[f * nc + exo_knee]));
    assert_close(s->tau[f * nc + exo_knee], 0.0, 1e-9);
  }
  printf("exoskeleton knee, filtered against placed on the filtered human: %.3g rad\n", worst);
  assert_true(worst < FILTER_FIT_TOL);
  solver_kin_destroy(kin);
  free(q);
  free_study(s);
  const char *exo_motion = test_tmp("exo_knee.mot");
  test_write_text(exo_motion, "exo\ninDegrees=yes\nendheader\ntime\tknee\n0\t50\n2\t70\n");
  snprintf(text, sizeof text,
           "posture: {knee_angle_r: -60}\nexoskeleton:\n  file: %s\n  placement: prescribed\n  motion: %s\n%s", KNEE_EXO,
           exo_motion, ATTACH);
  s = run_id("crouch_prescribed.yaml", text);
  assert_true(s->exo_prescribed[exo_knee]);
  assert_close(s->q[exo_knee], 50 * DEG, 1e-12); /* the static frame is t = 0 */
  assert_true(s->fit.max_rotation_rad > 1e-3);    /* 10 deg off the human knee: the straps cannot both fit */
  free_study(s);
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
  /* its passive hinge carries no net moment; the rail holds the shank cuff */
  assert_close(csv_value(dir, "joint_moments.csv", "knee_moment_Nm"), 0.0, 1e-9);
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
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(reader_every_key),     cmocka_unit_test(reader_defaults),
      cmocka_unit_test(reader_errors),        cmocka_unit_test(id_study_matches_model_form),
      cmocka_unit_test(point_mass_mg),        cmocka_unit_test(run_static_crouch),
      cmocka_unit_test(run_crouch_with_exo),  cmocka_unit_test(exo_placement_in_study),
      cmocka_unit_test(bad_study_writes_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
