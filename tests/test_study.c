/* The study compiled once and run (study_create, study_run): the defaults it applies to
 * what the file leaves unset, solver and criterion errors at their lines, an upper-body point
 * mass on the torso in a static posture (m g more at the pelvis), a force in body axes, and
 * the exoskeleton placed on a motion frame by frame with the rates of its placement. The
 * specification is freed right after compiling: the study owns what it needs. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "reports/reports.h"
#include "study/study.h"

#define DEG HEXI_DEG
#define MG_RTOL 1e-9    /* relative: the point mass's weight at the pelvis */
#define BALANCE_TOL 1e-6 /* N or N m: ||C f - d||_inf after a solve */
#define FIT_TOL 1e-9    /* m or rad: misfit of an exoskeleton that can meet its attachments */
#define PATH_STEP_S 4e-3   /* s: along the frame's path q + t qd + t^2/2 qdd (not the placement's own step) */
#define PATH_GAP_TOL_M 1e-8 /* m: the rates keep the weld shut to third order in t (t^3 = 6.4e-8 s^3; measured 1.8e-9 m) */

/* The study given as text, compiled for mode and run; the specification is freed at once
 * (the study owns what it needs). */
static study *run_mode(const char *name, const char *text, study_mode mode) {
  cadin_study *spec = test_read_study(name, text);
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = study_create(spec, mode, GAIT2392, &s, &err);
  cadin_study_free(spec);
  if (!st) st = study_run(s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  return s;
}

/* A static posture, the net forces of inverse dynamics of a study given as text. */
static study *run_id(const char *name, const char *text) { return run_mode(name, text, STUDY_ID); }

static void free_study(study *s) { study_destroy(s); }

/* A point mass of m kg on the torso of a static crouch raises the pelvis's vertical net
 * force by exactly m g; a force load given in body axes acts turned by the body. */
static void point_mass_mg(void **state) {
  (void)state;
  static const char *POSTURE = "posture: {hip_flexion_r: 40, knee_angle_r: -60, lumbar_extension: -20, pelvis_tilt: 10}\n";
  const double mass = 7.25;
  char text[2048];
  study *a = run_id("no_mass.yaml", POSTURE);
  snprintf(text, sizeof text, "%sloads:\n  - {name: box, body: torso, mass: %g, point: [0.3, 0.25, 0.1]}\n", POSTURE, mass);
  study *b = run_id("mass.yaml", text);
  const body_model *m = a->model;
  int ty = body_model_coord(m, "pelvis_ty"), tx = body_model_coord(m, "pelvis_tx");
  double g = -m->gravity[1];
  assert_int_equal(a->nframe, 1);
  assert_true(a->static_posture);
  assert_close(b->tau[ty] - a->tau[ty], mass * g, MG_RTOL * mass * g);
  assert_close(b->tau[tx] - a->tau[tx], 0.0, MG_RTOL * mass * g);
  assert_true(b->worst_net_residual < BALANCE_TOL);
  /* the mass in front of the lumbar joint needs more lumbar extension moment (positive) */
  int lumbar = body_model_coord(m, "lumbar_extension");
  assert_true(b->tau[lumbar] > a->tau[lumbar]);
  free_study(b);
  /* 10 N along the torso's own y axis: the pelvis's net force grows by the turned force */
  snprintf(text, sizeof text, "%sloads:\n  - {body: torso, force: [0, 10, 0], frame: body}\n", POSTURE);
  b = run_id("body_force.yaml", text);
  int torso = body_model_body(m, "torso");
  body_kin *kin = body_kin_create(m);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(m, a->q, kin, &err), HEXI_OK);
  const double *R = kin->body_R + 9 * torso;
  assert_close(b->tau[tx] - a->tau[tx], -10.0 * R[1], 1e-9);
  assert_close(b->tau[ty] - a->tau[ty], -10.0 * R[4], 1e-9);
  body_kin_destroy(kin);
  free_study(b);
  free_study(a);
}

/* Translation misfit of attachment k at the kinematics in kin: E's origin from T, ground axes. */
static void attach_gap(const body_exo *x, const body_kin *kin, int k, double gap[3]) {
  const double *E = x->attach_E + 12 * k, *T = x->attach_T + 12 * k;
  int be = x->attach_exo_body[k], bh = x->attach_human_body[k];
  double pE[3], pT[3];
  hexi_m3_vec(pE, kin->body_R + 9 * be, E);
  hexi_v3_add(pE, pE, kin->body_p + 3 * be);
  hexi_m3_vec(pT, kin->body_R + 9 * bh, T);
  hexi_v3_add(pT, pT, kin->body_p + 3 * bh);
  hexi_v3_sub(gap, pE, pT);
}

/* The exoskeleton on a motion: placed at every frame on the filtered human, it meets its
 * attachments exactly; its speeds and accelerations are those of the placement: moving all
 * coordinates along q + t qd + t^2/2 qdd, the welded thigh strap stays shut to third order
 * in t (with the exoskeleton's rates left out it would open by about its speed times t);
 * net forces balance (the attachments hold it: the equations' residual is small). Prescribed: the knee comes from
 * the exoskeleton motion, and the misfit that leaves is reported. */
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
  study *s = run_id("squat_exo.yaml", text);
  const body_model *m = s->model;
  int exo_knee = body_model_coord(m, "knee"), nc = m->ncoord;
  assert_true(exo_knee >= 0);
  assert_int_equal(s->nframe, 11);
  assert_int_equal(s->nplaced, 11); /* one placement per frame */
  assert_true(s->fit.max_translation_m < FIT_TOL && s->fit.max_rotation_rad < FIT_TOL);
  assert_true(s->worst_net_residual < BALANCE_TOL);
  double *q = malloc(nc * sizeof *q), worst = 0.0, naive = 0.0;
  body_kin *kin = body_kin_create(m);
  hexi_error err;
  hexi_error_clear(&err);
  int thigh = 0;
  assert_string_equal(s->exo->attach_name[thigh], "thigh_strap");
  for (int f = 0; f < s->nframe; f++) {
    const double *q0 = s->q + f * nc, *qd = s->qd + f * nc, *qdd = s->qdd + f * nc;
    assert_true(fabs(qd[exo_knee]) > 0.1); /* the squat moves the exoskeleton's hinge */
    for (int side = -1; side <= 1; side += 2) {
      double t = side * PATH_STEP_S, gap[3];
      for (int c = 0; c < nc; c++) q[c] = q0[c] + t * qd[c] + 0.5 * t * t * qdd[c];
      assert_int_equal(body_kinematics(m, q, kin, &err), HEXI_OK);
      attach_gap(s->exo, kin, thigh, gap);
      worst = fmax(worst, hexi_v3_norm(gap));
      for (int i = 0; i < s->exo->ncoord; i++) {
        int c = s->exo->coord[i];
        q[c] = q0[c]; /* the exoskeleton held still */
      }
      assert_int_equal(body_kinematics(m, q, kin, &err), HEXI_OK);
      attach_gap(s->exo, kin, thigh, gap);
      naive = fmax(naive, hexi_v3_norm(gap));
    }
  }
  printf("thigh strap opening along the path: %.3g m with the exoskeleton's rates, %.3g m without\n", worst, naive);
  assert_true(worst < PATH_GAP_TOL_M);
  assert_true(naive > 100 * PATH_GAP_TOL_M);
  body_kin_destroy(kin);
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


/* What a study leaves unset takes the defaults, applied by the study; a solver or criterion
 * it names is checked with the solver's own rules, at its line. */
static void study_defaults(void **state) {
  (void)state;
  /* compiled only: without a floor the crouch cannot balance (unbalanced_run_fails) */
  cadin_study *dspec = test_read_study("defaults.yaml", "posture: {knee_angle_r: -30}\n");
  study *s = NULL;
  hexi_error derr;
  hexi_error_clear(&derr);
  assert_int_equal(study_create(dspec, STUDY_RUN, GAIT2392, &s, &derr), HEXI_OK);
  cadin_study_free(dspec);
  assert_int_equal(s->in.allow_unbalanced, 0);
  assert_string_equal(s->in.solver, STUDY_DEFAULT_SOLVER);
  assert_string_equal(s->in.criterion, STUDY_DEFAULT_CRITERION);
  assert_int_equal(s->options.method, SOLVER_FAST);
  assert_int_equal(s->criterion.type, SOLVER_POLYNOMIAL);
  assert_close(s->criterion.power, SOLVER_POWER_DEFAULT, 0);
  assert_close(s->in.actuator_strength, BODY_ACTUATOR_STRENGTH, 0);
  assert_close(s->in.residual_force, BODY_RESIDUAL_FORCE, 0);
  assert_close(s->in.residual_moment, BODY_RESIDUAL_MOMENT, 0);
  /* the residual columns have the default strengths */
  const body_eq *eq = s->eq;
  assert_true(eq->nresidual == 12);
  assert_close(eq->col_strength[eq->col_residual], BODY_RESIDUAL_FORCE, 0);
  assert_close(eq->col_strength[eq->col_residual + 11], BODY_RESIDUAL_MOMENT, 0);
  free_study(s);
  s = run_mode("lowpass.yaml", "motion: {file: " SQUAT ", to: 0.5}\n", STUDY_ID);
  assert_close(s->lowpass_hz, BODY_MOTION_LOWPASS_HZ, 0);
  free_study(s);
  static const struct {
    const char *text;
    int line;
    const char *want;
  } bad[] = {
      {"posture: {knee_angle_r: -30}\nrecruitment:\n  solver: quick\n", 3, "quick"},
      {"posture: {knee_angle_r: -30}\nrecruitment:\n  solver: fast\n  criterion: poly:7\n", 4, "poly:7"},
      {"posture: {knee_angle_r: -30}\nrecruitment:\n  criterion: maxmin\n", 3, "maxmin"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cadin_study *spec = test_read_study("bad_recruitment.yaml", bad[i].text);
    study *t = NULL;
    hexi_error err;
    hexi_error_clear(&err);
    assert_int_equal(study_create(spec, STUDY_RUN, GAIT2392, &t, &err), HEXI_EINPUT);
    assert_null(t);
    char where[4200];
    snprintf(where, sizeof where, "%s:%d:", spec->source, bad[i].line);
    if (!strstr(err.msg, where) || !strstr(err.msg, bad[i].want)) fprintf(stderr, "message: %s\n", err.msg);
    assert_non_null(strstr(err.msg, where));
    assert_non_null(strstr(err.msg, bad[i].want));
    cadin_study_free(spec);
  }
}

/* A study run twice gives the same bits: its compiled frames are not changed by a run (the
 * exoskeleton's placement writes the run's own coordinates), and each run starts the placement
 * and the solver afresh. */
static void run_twice_same_bits(void **state) {
  (void)state;
  char text[4096];
  snprintf(text, sizeof text,
           "motion: {file: %s, external_loads: %s, from: 1.0, to: 1.1}\nexoskeleton:\n  file: %s\n  attachments:\n"
           "    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}\n"
           "    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0],\n"
           "       constrain: [tx, ty]}\n",
           SQUAT, SQUAT_LOADS, KNEE_EXO);
  study *s = run_mode("twice.yaml", text, STUDY_RUN);
  size_t nq = (size_t)s->nframe * (size_t)s->model->ncoord, nf = (size_t)s->nframe * (size_t)s->neq_unknown;
  double *tau = malloc(nq * sizeof *tau), *q = malloc(nq * sizeof *q), *force = malloc(nf * sizeof *force);
  assert_true(tau && q && force);
  memcpy(tau, s->tau, nq * sizeof *tau);
  memcpy(q, s->q, nq * sizeof *q);
  memcpy(force, s->force, nf * sizeof *force);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(study_run(s, &err), HEXI_OK);
  assert_memory_equal(tau, s->tau, nq * sizeof *tau);
  assert_memory_equal(q, s->q, nq * sizeof *q);
  assert_memory_equal(force, s->force, nf * sizeof *force);
  free(tau);
  free(q);
  free(force);
  free_study(s);
}

/* The study given as text, compiled and run for mode, must stop with status want and a message holding
 * needle1 and needle2 (NULL: not checked). */
static void run_fails(const char *name, const char *text, study_mode mode, hexi_status want, const char *needle1,
                      const char *needle2) {
  cadin_study *spec = test_read_study(name, text);
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = study_create(spec, mode, GAIT2392, &s, &err);
  if (!st) st = study_run(s, &err);
  cadin_study_free(spec);
  study_destroy(s);
  if (st != want || !strstr(err.msg, needle1) || (needle2 && !strstr(err.msg, needle2)))
    fprintf(stderr, "%s: status %d: %s\n", name, (int)st, err.msg);
  assert_int_equal(st, want);
  assert_non_null(strstr(err.msg, needle1));
  if (needle2) assert_non_null(strstr(err.msg, needle2));
}

/* A crouch without a floor: the pelvis residuals carry the whole weight; the run fails (exit 1) saying
 * the model cannot balance and that a support is missing, unless the study allows it (then it warns and
 * the residuals' share of body weight is in the results). */
static void unbalanced_run_fails(void **state) {
  (void)state;
  run_fails("no_floor.yaml", "posture: {knee_angle_r: -30}\n", STUDY_RUN, HEXI_ECOMPUTE,
            "the model cannot balance at t = 0 s", "a support is missing");
  study *s = run_mode("no_floor_allowed.yaml", "posture: {knee_angle_r: -30}\nrecruitment: {allow_unbalanced: true}\n",
               STUDY_RUN);
  assert_true(s->in.allow_unbalanced);
  assert_close(s->bw_share_residual[0], 1.0, 1e-6); /* the residuals hold up the whole weight */
  free_study(s);
}

/* coordinates.mot holds every coordinate as run — the exoskeleton's as placed — in OpenSim's layout:
 * read back it gives the run's numbers (10 significant digits), and as the exoskeleton's own
 * motion (placement: prescribed) it puts the exoskeleton where the attachments put it. */
static void coordinates_read_back(void **state) {
  (void)state;
  static const char *ATTACH =
      "  attachments:\n"
      "    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}\n"
      "    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0],\n"
      "       constrain: [tx, ty]}\n";
  char text[8192];
  /* unfiltered (lowpass 0): the second run filters the exoskeleton's columns with the human's */
  snprintf(text, sizeof text, "motion: {file: %s, lowpass: 0}\nexoskeleton:\n  file: %s\n%s", SQUAT, KNEE_EXO, ATTACH);
  study *s = run_id("coords.yaml", text);
  const body_model *m = s->model;
  const char *path = test_tmp("coordinates.mot");
  report_study_output what = REPORT_COORDINATES_MOT;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(report_study_outputs(s, 1, &what, &path, &err), HEXI_OK);
  cadin_motion *mo = NULL;
  assert_int_equal(cadin_motion_read(path, &mo, &err), HEXI_OK);
  assert_int_equal(mo->nrow, s->nframe);
  assert_true(mo->in_degrees);
  for (int c = 0; c < m->ncoord; c++) {
    int col = cadin_motion_column(mo, m->coord_name[c]);
    assert_true(col >= 0);
    double unit = m->coord_motion[c] == BODY_TRANSLATIONAL ? 1.0 : DEG;
    for (int f = 0; f < s->nframe; f++) {
      double q = s->q[(size_t)f * (size_t)m->ncoord + (size_t)c];
      assert_close(mo->value[(size_t)f * (size_t)mo->ncol + (size_t)col] * unit, q, 1e-9 * fmax(1.0, fabs(q)));
    }
  }
  cadin_motion_free(mo);
  free_study(s);
  /* the exoskeleton on its own motion: the attachments met to the file's precision */
  snprintf(text, sizeof text,
           "motion: {file: %s, lowpass: 0}\nexoskeleton:\n  file: %s\n  placement: prescribed\n  motion: %s\n%s",
           SQUAT, KNEE_EXO, path, ATTACH);
  s = run_id("coords_prescribed.yaml", text);
  assert_true(s->fit.max_translation_m < 1e-9 && s->fit.max_rotation_rad < 1e-9); /* measured 7.2e-11 m, 1.4e-12 rad */
  free_study(s);
}

/* An attachment position typed in cm in a study in m puts the strap 8 m from the thigh: the
 * placement cannot reach it, and the study says so (it ran on and reported a 1 MN knee compression). */
static void attachment_in_the_wrong_unit(void **state) {
  (void)state;
  char text[4096];
  snprintf(text, sizeof text,
           "posture: {knee_angle_r: -60, hip_flexion_r: 40}\nexoskeleton:\n  file: %s\n  attachments:\n"
           "    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [8, -5, 0], rpy: [-90, 0, 0]}\n"
           "    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0],\n"
           "       constrain: [tx, ty]}\n",
           KNEE_EXO);
  run_fails("cm_strap.yaml", text, STUDY_ID, HEXI_EINPUT, "cannot be placed on its attachments", "length_unit");
}

/* A copy of the squat's force plates with every time + dt s and every point column (*_p[xyz])
 * times pscale, and an ExternalLoads file naming it; returns the xml's path. */
static const char *plates_copy(const char *name, double dt, double pscale) {
  size_t len = 0;
  char *grf = test_read_file(HEXI_DATA_DIR "/examples/motion/squat_grf.mot", &len);
  char *xml = test_read_file(SQUAT_LOADS, NULL);
  assert_non_null(grf);
  assert_non_null(xml);
  char *names = strstr(grf, "endheader\n");
  assert_non_null(names);
  names += strlen("endheader\n");
  char *body = strchr(names, '\n') + 1;
  /* which columns are points */
  int point[64] = {0}, ncol = 0;
  for (char *c = names; c < body - 1 && ncol < 64; ncol++) {
    char *e = c + strcspn(c, "\t\n");
    point[ncol] = e - c >= 2 && e[-2] == 'p' && (e[-1] == 'x' || e[-1] == 'y' || e[-1] == 'z');
    c = *e == '\t' ? e + 1 : e;
  }
  char *out = malloc(3 * len + 1), *o = out;
  memcpy(o, grf, (size_t)(body - grf));
  o += body - grf;
  for (char *line = body; *line;) {
    char *end = strchr(line, '\n'), *p = line;
    for (int k = 0; k < ncol; k++) {
      double x = strtod(p, &p);
      o += sprintf(o, "%s%.10g", k ? "\t" : "", k == 0 ? x + dt : point[k] ? x * pscale : x);
    }
    *o++ = '\n';
    line = end ? end + 1 : line + strlen(line);
  }
  *o = 0;
  char grf_name[256], xml_name[256];
  snprintf(grf_name, sizeof grf_name, "%s.mot", name);
  snprintf(xml_name, sizeof xml_name, "%s.xml", name);
  const char *grf_path = test_tmp(grf_name);
  char grf_keep[4096];
  snprintf(grf_keep, sizeof grf_keep, "%s", grf_path);
  test_write_text(grf_keep, out);
  char *dat = strstr(xml, "squat_grf.mot");
  assert_non_null(dat);
  char xml2[8192];
  snprintf(xml2, sizeof xml2, "%.*s%s%s", (int)(dat - xml), xml, grf_keep, dat + strlen("squat_grf.mot"));
  const char *xml_path = test_tmp(xml_name);
  test_write_text(xml_path, xml2);
  free(out);
  free(grf);
  free(xml);
  return xml_path;
}

/* Force plates that do not cover the analysed window (the squat's own plate data shifted to
 * 10 .. 14 s) are refused, naming both ranges: held constant, they would load the motion with a
 * force that was never measured with it. */
static void plates_outside_the_motion(void **state) {
  (void)state;
  char text[8192];
  snprintf(text, sizeof text, "motion:\n  file: %s\n  external_loads: %s\n", SQUAT, plates_copy("plates_late", 10, 1));
  run_fails("late_plates.yaml", text, STUDY_ID, HEXI_EINPUT, "late_plates.yaml:2: external loads: the force data of",
            "run 10 .. 14 s but the motion is analysed over 0 .. 4 s");
}

/* Plate positions in mm (the squat's points x 1000): the point of the loaded plate lies metres from
 * the foot and the net hip moments reach thousands of N m — both found and warned; the same plates
 * in m give neither. */
static void plates_in_millimetres(void **state) {
  (void)state;
  char text[8192];
  snprintf(text, sizeof text, "motion:\n  file: %s\n  external_loads: %s\n", SQUAT, plates_copy("plates_mm", 0, 1000));
  study *mm = run_id("plates_mm.yaml", text);
  snprintf(text, sizeof text, "motion:\n  file: %s\n  external_loads: %s\n", SQUAT, SQUAT_LOADS);
  study *m = run_id("plates_m.yaml", text);
  assert_true(mm->plate_far_m > 50.0); /* ~0.1 m from the heel becomes ~100 m */
  assert_true(mm->moment_worst_nm > STUDY_MOMENT_MAX_NM);
  assert_true(m->plate_far_m < STUDY_PLATE_FAR_M);
  assert_true(m->moment_worst_nm < STUDY_MOMENT_MAX_NM);
  free_study(mm);
  free_study(m);
}

/* An analysis window that reaches past the motion (4 s here) is refused at the line of motion:, naming
 * both ranges: a wrong file or a time in the wrong unit must not shorten the analysis silently. */
static void window_past_the_motion(void **state) {
  (void)state;
  run_fails("window.yaml", "motion:\n  file: " HEXI_DATA_DIR "/examples/motion/squat.mot\n  from: 1\n  to: 10\n", STUDY_ID,
            HEXI_EINPUT, "window.yaml:2: motion: the analysis window 1 .. 10 s reaches past", "runs 0 .. 4 s");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(study_defaults),
      cmocka_unit_test(point_mass_mg),
      cmocka_unit_test(exo_placement_in_study),
      cmocka_unit_test(run_twice_same_bits),
      cmocka_unit_test(window_past_the_motion),
      cmocka_unit_test(coordinates_read_back),
      cmocka_unit_test(unbalanced_run_fails),
      cmocka_unit_test(plates_outside_the_motion),
      cmocka_unit_test(plates_in_millimetres),
      cmocka_unit_test(attachment_in_the_wrong_unit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
