/* Dynamics of compiled OpenSim models: body velocities and accelerations against finite
 * differences of positions (gait2392 with its knee splines, a coupled slider), closed-form
 * statics of a two-segment pendulum, a free-falling chain with no internal moments, a
 * standing gait2392 whose vertical load is m g, Newton–Euler equations C f = d solved by the
 * recruitment solver (residual, muscle moment = net moment), moment arms by virtual work
 * against the moments of the muscle columns, and inverse dynamics through the equations
 * against the recursion over the joint tree. (hexi id itself: test_cmd_id.c.) */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cad_in/cad_in.h"
#include "body/body.h"

#define DEG HEXI_DEG
#define FD_STEP 1e-4     /* s, central differences of positions along a quadratic coordinate path */
#define FD_VEL_TOL 1e-7  /* m/s or rad/s */
#define FD_ACC_TOL 2e-5  /* m/s^2 or rad/s^2: h^2 truncation plus eps/h^2 rounding */
#define STATICS_TOL 1e-10 /* N m, closed-form statics */
#define MG_RTOL 1e-9     /* relative, vertical load against m g */
#define ARM_STEP 1e-6    /* rad, virtual work derivatives */
#define ARM_TOL 1e-6     /* m, moment arm by virtual work against the muscle column */
#define NE_TOL 1e-6      /* N or N m, ||C f - d|| after a solve */

/* Two links on pins about z, horizontal at q = 0, gravity -y; link 2 hangs on link 1 at
 * 0.5 m; one muscle across the elbow above the links. */
static const char *PENDULUM =
    "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
    "<OpenSimDocument Version=\"40000\"><Model name=\"pendulum\"><gravity>0 -9.81 0</gravity>\n"
    "<BodySet name=\"bodyset\"><objects>\n"
    "<Body name=\"link1\"><mass>2</mass><mass_center>0.25 0 0</mass_center><inertia>0.01 0.05 0.05 0 0 0</inertia></Body>\n"
    "<Body name=\"link2\"><mass>1.5</mass><mass_center>0.2 0 0</mass_center><inertia>0.01 0.03 0.03 0 0 0</inertia></Body>\n"
    "</objects></BodySet>\n"
    "<JointSet name=\"jointset\"><objects>\n"
    "<%s name=\"shoulder\"><socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>/bodyset/link1</socket_child_frame>\n"
    "<coordinates>%s</coordinates>\n"
    "<frames><PhysicalOffsetFrame name=\"ground_offset\"><socket_parent>/ground</socket_parent><translation>0 1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></%s>\n"
    "<PinJoint name=\"elbow\"><socket_parent_frame>link1_offset</socket_parent_frame><socket_child_frame>/bodyset/link2</socket_child_frame>\n"
    "<coordinates><Coordinate name=\"q2\"><default_value>0</default_value><range>-3 3</range></Coordinate></coordinates>\n"
    "<frames><PhysicalOffsetFrame name=\"link1_offset\"><socket_parent>/bodyset/link1</socket_parent><translation>0.5 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></PinJoint>\n"
    "</objects></JointSet>\n"
    "<ForceSet name=\"forceset\"><objects><Thelen2003Muscle name=\"elbow_flexor\"><GeometryPath name=\"path\"><PathPointSet><objects>\n"
    "<PathPoint name=\"p1\"><socket_parent_frame>/bodyset/link1</socket_parent_frame><location>0.3 0.05 0</location></PathPoint>\n"
    "<PathPoint name=\"p2\"><socket_parent_frame>/bodyset/link2</socket_parent_frame><location>0.1 0.03 0</location></PathPoint>\n"
    "</objects></PathPointSet></GeometryPath><max_isometric_force>800</max_isometric_force><optimal_fiber_length>0.1</optimal_fiber_length>"
    "<tendon_slack_length>0.1</tendon_slack_length></Thelen2003Muscle></objects></ForceSet>\n"
    "</Model></OpenSimDocument>\n";
#define PIN_COORD "<Coordinate name=\"q1\"><default_value>0</default_value><range>-3 3</range></Coordinate>"
#define FREE_COORDS                                                                                                  \
  "<Coordinate name=\"rx\"/><Coordinate name=\"ry\"/><Coordinate name=\"rz\"/><Coordinate name=\"tx\"/>"             \
  "<Coordinate name=\"ty\"/><Coordinate name=\"tz\"/>"

typedef struct fixture {
  body_model *m;
  body_kin *k;
  body_dyn *d;
  double *q, *qd, *qdd;
  double *tau, *jf, *jm; /* the tree's inverse dynamics (tree_id): generalized forces, joint forces and moments */
} fixture;

static fixture load(const char *path, const char *text) {
  fixture f = {0};
  f.m = test_load_model(path, text);
  f.k = body_kin_create(f.m);
  f.d = body_dyn_create(f.m);
  f.q = calloc((size_t)f.m->ncoord, sizeof *f.q);
  f.qd = calloc((size_t)f.m->ncoord, sizeof *f.qd);
  f.qdd = calloc((size_t)f.m->ncoord, sizeof *f.qdd);
  f.tau = calloc((size_t)f.m->ncoord, sizeof *f.tau);
  f.jf = calloc(3 * (size_t)f.m->njoint, sizeof *f.jf);
  f.jm = calloc(3 * (size_t)f.m->njoint, sizeof *f.jm);
  assert_true(f.k && f.d && f.q && f.qd && f.qdd && f.tau && f.jf && f.jm);
  return f;
}

static fixture load_pendulum(int free_base) {
  static char text[8192];
  const char *type = free_base ? "FreeJoint" : "PinJoint";
  snprintf(text, sizeof text, PENDULUM, type, free_base ? FREE_COORDS : PIN_COORD, type);
  return load("pendulum.osim", text);
}

static void unload(fixture *f) {
  free(f->tau);
  free(f->jf);
  free(f->jm);
  free(f->q);
  free(f->qd);
  free(f->qdd);
  body_dyn_destroy(f->d);
  body_kin_destroy(f->k);
  body_model_destroy(f->m);
}

static void run(fixture *f) {
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(f->m, f->q, f->k, &err), HEXI_OK);
  assert_int_equal(body_dynamics(f->m, f->k, f->qd, f->qdd, f->d, &err), HEXI_OK);
}

/* The tree's inverse dynamics of the frame in f with nload known loads. */
static void tree_id(fixture *f, int nload, const body_load *load) {
  test_tree_inverse_dynamics(f->m, f->k, f->d, nload, load, f->tau, f->jf, f->jm);
}

static int coord(const fixture *f, const char *name) {
  int c = body_model_coord(f->m, name);
  assert_true(c >= 0);
  return c;
}

/* Kinematics along q(t) = q0 + qd t + qdd t^2 / 2 at time t; mass centres into com
 * (nbody x 3), rotations into R (nbody x 9), angular velocities into w (nbody x 3), body
 * origins into org (nbody x 3). */
static void state_at(fixture *f, const double *q0, const double *qd0, double t, double *com, double *R, double *w,
                     double *org) {
  int n = f->m->ncoord;
  double *qs = malloc(n * sizeof *qs), *qds = malloc(n * sizeof *qds);
  for (int c = 0; c < n; c++) {
    qs[c] = q0[c] + qd0[c] * t + 0.5 * f->qdd[c] * t * t;
    qds[c] = qd0[c] + f->qdd[c] * t;
  }
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(f->m, qs, f->k, &err), HEXI_OK);
  assert_int_equal(body_dynamics(f->m, f->k, qds, f->qdd, f->d, &err), HEXI_OK);
  memcpy(com, f->d->com_pos, 3 * f->m->nbody * sizeof *com);
  memcpy(R, f->k->body_R, 9 * f->m->nbody * sizeof *R);
  memcpy(w, f->d->body_w, 3 * f->m->nbody * sizeof *w);
  memcpy(org, f->k->body_p, 3 * f->m->nbody * sizeof *org);
  free(qs);
  free(qds);
}

/* Rate of turning from rotations Rp and Rm a step h after and before R0: the axial vector
 * of (Rp - Rm) / (2h) R0^T = [w]x. */
static void rotation_rate(const double Rp[9], const double Rm[9], const double R0[9], double h, double w[3]) {
  double W[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++) s += (Rp[3 * i + k] - Rm[3 * i + k]) / (2 * h) * R0[3 * j + k];
      W[3 * i + j] = s;
    }
  hexi_v3_set(w, W[7], W[2], W[3]);
}

/* Every body's mass-centre velocity and acceleration, angular velocity and acceleration
 * against central differences of positions and rotations along a quadratic path. */
static void check_fd(fixture *f) {
  int nb = f->m->nbody, n = f->m->ncoord;
  double *q0 = malloc(n * sizeof *q0), *qd0 = malloc(n * sizeof *qd0);
  memcpy(q0, f->q, n * sizeof *q0);
  memcpy(qd0, f->qd, n * sizeof *qd0);
  double *c0 = malloc(3 * nb * sizeof *c0), *cp = malloc(3 * nb * sizeof *cp), *cm = malloc(3 * nb * sizeof *cm);
  double *R0 = malloc(9 * nb * sizeof *R0), *Rp = malloc(9 * nb * sizeof *Rp), *Rm = malloc(9 * nb * sizeof *Rm);
  double *w0 = malloc(3 * nb * sizeof *w0), *wp = malloc(3 * nb * sizeof *wp), *wm = malloc(3 * nb * sizeof *wm);
  double *op = malloc(3 * nb * sizeof *op), *om = malloc(3 * nb * sizeof *om), *o0 = malloc(3 * nb * sizeof *o0);
  state_at(f, q0, qd0, FD_STEP, cp, Rp, wp, op);
  state_at(f, q0, qd0, -FD_STEP, cm, Rm, wm, om);
  state_at(f, q0, qd0, 0.0, c0, R0, w0, o0);
  for (int b = 1; b < nb; b++) {
    for (int i = 0; i < 3; i++) {
      double v = (cp[3 * b + i] - cm[3 * b + i]) / (2 * FD_STEP);
      double a = (cp[3 * b + i] - 2 * c0[3 * b + i] + cm[3 * b + i]) / (FD_STEP * FD_STEP);
      assert_close(f->d->com_v[3 * b + i], v, FD_VEL_TOL);
      assert_close(f->d->com_a[3 * b + i], a, FD_ACC_TOL);
      assert_close(f->d->body_alpha[3 * b + i], (wp[3 * b + i] - wm[3 * b + i]) / (2 * FD_STEP), FD_ACC_TOL);
    }
    double w[3];
    rotation_rate(Rp + 9 * b, Rm + 9 * b, R0 + 9 * b, FD_STEP, w);
    for (int i = 0; i < 3; i++) assert_close(f->d->body_w[3 * b + i], w[i], FD_VEL_TOL);
    /* a point fixed in the body, away from its origin and mass centre */
    static const double r[3] = {0.05, -0.1, 0.02};
    double xp[3], xm[3], x0[3], v[3], a[3];
    for (int i = 0; i < 3; i++) {
      const double *Pp = Rp + 9 * b + 3 * i, *Pm = Rm + 9 * b + 3 * i, *P0 = R0 + 9 * b + 3 * i;
      xp[i] = op[3 * b + i] + Pp[0] * r[0] + Pp[1] * r[1] + Pp[2] * r[2];
      xm[i] = om[3 * b + i] + Pm[0] * r[0] + Pm[1] * r[1] + Pm[2] * r[2];
      x0[i] = o0[3 * b + i] + P0[0] * r[0] + P0[1] * r[1] + P0[2] * r[2];
    }
    body_point_motion(f->d, f->k, b, x0, v, a);
    for (int i = 0; i < 3; i++) {
      assert_close(v[i], (xp[i] - xm[i]) / (2 * FD_STEP), FD_VEL_TOL);
      assert_close(a[i], (xp[i] - 2 * x0[i] + xm[i]) / (FD_STEP * FD_STEP), FD_ACC_TOL);
    }
  }
  free(op); free(om); free(o0);
  free(q0); free(qd0); free(c0); free(cp); free(cm); free(R0); free(Rp); free(Rm); free(w0); free(wp); free(wm);
}

static void gait_accelerations_fd(void **state) {
  fixture f = load(GAIT2392, NULL);
  /* a posture away from the range ends, every coordinate moving and accelerating */
  for (int c = 0; c < f.m->ncoord; c++) {
    double lo = f.m->coord_range[2 * c], hi = f.m->coord_range[2 * c + 1];
    f.q[c] = lo + (hi - lo) * (0.3 + 0.4 * ((c * 7) % 11) / 11.0);
    f.qd[c] = 0.8 * sin(1.0 + c);
    f.qdd[c] = 3.0 * cos(2.0 + c);
  }
  f.q[coord(&f, "knee_angle_r")] = -60 * DEG; /* on the knee's translation splines */
  f.q[coord(&f, "knee_angle_l")] = -100 * DEG;
  check_fd(&f);
  unload(&f);
}

static void coupler_accelerations_fd(void **state) {
  fixture f = load(PIN_SLIDER, NULL);
  f.q[coord(&f, "flex")] = 0.4;
  f.qd[coord(&f, "flex")] = 1.3;
  f.qdd[coord(&f, "flex")] = -2.1;
  check_fd(&f);
  /* the dependent slide follows through the coupler: slide = 0.5 flex */
  assert_close(f.d->qd[coord(&f, "slide")], 0.65, 1e-15);
  assert_close(f.d->qdd[coord(&f, "slide")], -1.05, 1e-15);
  unload(&f);
}

/* tau1 = g (m1 0.25 cos q1 + m2 (0.5 cos q1 + 0.2 cos(q1 + q2))), tau2 = g m2 0.2 cos(q1 + q2). */
static void pendulum_statics(void **state) {
  fixture f = load_pendulum(0);
  const double g = 9.81, m1 = 2.0, m2 = 1.5, q1 = 30 * DEG, q2 = -50 * DEG;
  f.q[coord(&f, "q1")] = q1;
  f.q[coord(&f, "q2")] = q2;
  run(&f);
  tree_id(&f, 0, NULL);
  double tau1 = g * (m1 * 0.25 * cos(q1) + m2 * (0.5 * cos(q1) + 0.2 * cos(q1 + q2))), tau2 = g * m2 * 0.2 * cos(q1 + q2);
  assert_close(f.tau[coord(&f, "q1")], tau1, STATICS_TOL);
  assert_close(f.tau[coord(&f, "q2")], tau2, STATICS_TOL);
  /* the shoulder carries the whole weight */
  int shoulder = body_model_joint(f.m, "shoulder");
  assert_close(f.jf[3 * shoulder + 1], (m1 + m2) * g, STATICS_TOL);
  /* a known load: 10 N down at the tip of link 2 (0.4 m beyond the elbow) adds 10 * 0.4 cos(q1+q2) to tau2 */
  body_load tip = {body_model_body(f.m, "link2"), {0, -10, 0}, {0, 0, 0}, {0, 0, 0}};
  const double *R = f.k->body_R + 9 * tip.body, *p = f.k->body_p + 3 * tip.body;
  for (int i = 0; i < 3; i++) tip.point[i] = p[i] + R[3 * i] * 0.4;
  tree_id(&f, 1, &tip);
  assert_close(f.tau[coord(&f, "q2")], tau2 + 10 * 0.4 * cos(q1 + q2), STATICS_TOL);
  unload(&f);
}

/* Dynamic pendulum: tau = M(q) qdd + c(q, qd) - g(q) for the two-link chain in closed form. */
static void pendulum_dynamics(void **state) {
  fixture f = load_pendulum(0);
  const double g = 9.81, m1 = 2.0, m2 = 1.5, l1 = 0.5, c1 = 0.25, c2 = 0.2, I1 = 0.05, I2 = 0.03;
  const double q1 = 0.3, q2 = 0.7, u1 = 1.1, u2 = -0.6, a1 = 2.0, a2 = -1.5;
  f.q[0] = q1; f.q[1] = q2; f.qd[0] = u1; f.qd[1] = u2; f.qdd[0] = a1; f.qdd[1] = a2;
  run(&f);
  tree_id(&f, 0, NULL);
  double M11 = I1 + I2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * cos(q2));
  double M12 = I2 + m2 * (c2 * c2 + l1 * c2 * cos(q2)), M22 = I2 + m2 * c2 * c2, h = m2 * l1 * c2 * sin(q2);
  double G1 = g * (m1 * c1 * cos(q1) + m2 * (l1 * cos(q1) + c2 * cos(q1 + q2))), G2 = g * m2 * c2 * cos(q1 + q2);
  double tau1 = M11 * a1 + M12 * a2 - h * (2 * u1 * u2 + u2 * u2) + G1;
  double tau2 = M12 * a1 + M22 * a2 + h * u1 * u1 + G2;
  assert_close(f.tau[0], tau1, STATICS_TOL);
  assert_close(f.tau[1], tau2, STATICS_TOL);
  unload(&f);
}

/* A chain on a free joint falling with gravity, not turning: no generalized force anywhere. */
static void free_fall(void **state) {
  fixture f = load_pendulum(1);
  f.q[coord(&f, "rx")] = 0.4;
  f.q[coord(&f, "ry")] = -0.3;
  f.q[coord(&f, "rz")] = 1.0;
  f.q[coord(&f, "q2")] = 0.8;
  f.qd[coord(&f, "tx")] = 1.0;
  f.qd[coord(&f, "ty")] = 2.0;
  f.qdd[coord(&f, "ty")] = -9.81;
  run(&f);
  tree_id(&f, 0, NULL);
  for (int c = 0; c < f.m->ncoord; c++) assert_close(f.tau[c], 0.0, STATICS_TOL);
  int elbow = body_model_joint(f.m, "elbow");
  for (int i = 0; i < 3; i++) {
    assert_close(f.jf[3 * elbow + i], 0.0, STATICS_TOL);
    assert_close(f.jm[3 * elbow + i], 0.0, STATICS_TOL);
  }
  unload(&f);
}

/* The pendulum's equations solved: the muscle alone holds the elbow (tension x moment arm
 * = net elbow moment), the shoulder actuator pair gives the net shoulder moment, C f = d. */
static void pendulum_equilibrium(void **state) {
  fixture f = load_pendulum(0);
  f.q[0] = 20 * DEG;
  f.q[1] = 40 * DEG;
  f.qd[0] = 0.5;
  f.qdd[1] = 1.0;
  run(&f);
  tree_id(&f, 0, NULL);
  body_eq_options opt = body_eq_options_default();
  opt.residual_force = opt.residual_moment = 0.0;
  hexi_error err;
  hexi_error_clear(&err);
  body_eq *eq = body_eq_create(f.m, &opt, &err);
  assert_non_null(eq);
  assert_int_equal(eq->m, 12);
  assert_int_equal(eq->nactuator, 2); /* the shoulder: no muscle spans it */
  assert_int_equal(eq->nresidual, 0);
  assert_int_equal(eq->nreaction, 10); /* 5 per pin */
  body_eq_fill(eq, f.k, f.d, 0, NULL);
  solver_problem *prob = NULL;
  solver_workspace *ws = NULL;
  solver_result res = test_solve_eq(eq, &prob, &ws);
  assert_true(body_eq_residual(eq, res.f) < NE_TOL);
  double arm;
  body_moment_arms(f.m, f.k, 1, &arm);
  assert_close(res.f[0] * arm, f.tau[1], 1e-6 * fabs(f.tau[1]));
  assert_close(res.f[eq->col_actuator] - res.f[eq->col_actuator + 1], f.tau[0], 1e-6 * fabs(f.tau[0]));
  solver_workspace_destroy(ws);
  solver_problem_destroy(prob);
  body_eq_destroy(eq);
  unload(&f);
}

/* The coupled slider: the coupler's free column passes the slide's generalized force to flex;
 * solved muscle forces times their moment arms about flex (which include the coupled slide)
 * give the net flex moment of inverse dynamics, and C f = d. */
static void coupler_equilibrium(void **state) {
  fixture f = load(PIN_SLIDER, NULL);
  int flex = coord(&f, "flex");
  f.q[flex] = -0.6;
  f.qd[flex] = 0.3;
  run(&f);
  tree_id(&f, 0, NULL);
  hexi_error err;
  hexi_error_clear(&err);
  body_eq *eq = body_eq_create(f.m, NULL, &err);
  assert_non_null(eq);
  assert_int_equal(eq->nactuator, 0);
  assert_int_equal(eq->nresidual, 0);
  assert_int_equal(eq->nreaction, 6 + 5 + 5);
  body_eq_fill(eq, f.k, f.d, 0, NULL);
  solver_problem *prob = NULL;
  solver_workspace *ws = NULL;
  solver_result res = test_solve_eq(eq, &prob, &ws);
  assert_true(body_eq_residual(eq, res.f) < NE_TOL);
  double arm[2];
  body_moment_arms(f.m, f.k, flex, arm);
  double moment = res.f[0] * arm[0] + res.f[1] * arm[1];
  assert_close(moment, f.tau[flex], 1e-6 * fabs(f.tau[flex]));
  solver_workspace_destroy(ws);
  solver_problem_destroy(prob);
  body_eq_destroy(eq);
  unload(&f);
}

/* Generalized force of coordinate c from the loads in column col of C: sum over bodies of
 * F . d(com)/dq + M . d(theta)/dq by central differences of the kinematics. */
static double column_generalized_force(fixture *f, const body_eq *eq, int col, int c) {
  const body_eq *p = eq;
  int nb = f->m->nbody;
  double *cp = malloc(3 * nb * sizeof *cp), *cm = malloc(3 * nb * sizeof *cm), *Rp = malloc(9 * nb * sizeof *Rp),
         *Rm = malloc(9 * nb * sizeof *Rm), *R0 = malloc(9 * nb * sizeof *R0);
  double q0 = f->q[c];
  memcpy(R0, f->k->body_R, 9 * nb * sizeof *R0);
  for (int s = -1; s <= 1; s += 2) {
    f->q[c] = q0 + s * ARM_STEP;
    run(f);
    memcpy(s > 0 ? cp : cm, f->d->com_pos, 3 * nb * sizeof *cp);
    memcpy(s > 0 ? Rp : Rm, f->k->body_R, 9 * nb * sizeof *Rp);
  }
  f->q[c] = q0;
  run(f);
  double gf = 0.0;
  for (int e = p->col_start[col]; e < p->col_start[col + 1]; e += 6) {
    int b = eq->block_body[e / 6];
    double dtheta[3];
    rotation_rate(Rp + 9 * b, Rm + 9 * b, R0 + 9 * b, ARM_STEP, dtheta);
    for (int i = 0; i < 3; i++)
      gf += p->val[e + i] * (cp[3 * b + i] - cm[3 * b + i]) / (2 * ARM_STEP) + p->val[e + 3 + i] * dtheta[i];
  }
  free(cp); free(cm); free(Rp); free(Rm); free(R0);
  return gf;
}

/* Moment arms of gait2392 muscles by virtual work (r = -dL/dq by finite differences) against
 * the generalized force of their unit-tension columns in C. */
static void gait_muscle_columns(void **state) {
  fixture f = load(GAIT2392, NULL);
  f.q[coord(&f, "pelvis_ty")] = 0.9;
  f.q[coord(&f, "hip_flexion_r")] = 35 * DEG;
  f.q[coord(&f, "knee_angle_r")] = -50 * DEG;
  f.q[coord(&f, "ankle_angle_r")] = 10 * DEG;
  run(&f);
  hexi_error err;
  hexi_error_clear(&err);
  body_eq *eq = body_eq_create(f.m, NULL, &err);
  assert_non_null(eq);
  body_eq_fill(eq, f.k, f.d, 0, NULL);
  const char *muscles[] = {"vas_int_r", "rect_fem_r", "bifemlh_r", "med_gas_r", "soleus_r", "tib_ant_r", "glut_max1_r"};
  const char *coords[] = {"knee_angle_r", "hip_flexion_r", "ankle_angle_r"};
  double *arm = malloc(f.m->nmuscle * sizeof *arm);
  int checked = 0;
  for (size_t ci = 0; ci < sizeof coords / sizeof coords[0]; ci++) {
    int c = coord(&f, coords[ci]);
    body_moment_arms(f.m, f.k, c, arm);
    for (size_t mi = 0; mi < sizeof muscles / sizeof muscles[0]; mi++) {
      int mu = body_model_muscle(f.m, muscles[mi]);
      assert_true(mu >= 0);
      double q0 = f.q[c];
      f.q[c] = q0 + ARM_STEP;
      run(&f);
      double lp = f.k->muscle_length[mu];
      f.q[c] = q0 - ARM_STEP;
      run(&f);
      double lm = f.k->muscle_length[mu];
      f.q[c] = q0;
      run(&f);
      double fd_arm = -(lp - lm) / (2 * ARM_STEP);
      assert_close(arm[mu], fd_arm, ARM_TOL);
      assert_close(column_generalized_force(&f, eq, eq->col_muscle + mu, c), fd_arm, ARM_TOL);
      checked += fabs(fd_arm) > 0.01;
    }
  }
  assert_true(checked >= 10); /* most pairs have real moment arms, not zeros */
  free(arm);
  body_eq_destroy(eq);
  unload(&f);
}

/* gait2392's equations for the frame in f, with six free columns: forces along ground x, y, z
 * from the ground on each heel (calcn[0], calcn[1]) at the calcaneus origin, filled. */
static body_eq *heel_equations(fixture *f, const int calcn[2]) {
  char names[6][32]; /* copied by body_eq_create */
  body_extra_column extra[6];
  for (int i = 0; i < 6; i++) {
    snprintf(names[i], sizeof names[i], "heel_%c_%c", i < 3 ? 'r' : 'l', "xyz"[i % 3]);
    extra[i] = (body_extra_column){names[i], calcn[i / 3], BODY_GROUND, BODY_FREE, 0.0, INFINITY};
  }
  body_eq_options opt = body_eq_options_default();
  opt.nextra = 6;
  opt.extra = extra;
  hexi_error err;
  hexi_error_clear(&err);
  body_eq *eq = body_eq_create(f->m, &opt, &err);
  assert_non_null(eq);
  body_eq_fill(eq, f->k, f->d, 0, NULL);
  static const double zero[3] = {0, 0, 0};
  for (int i = 0; i < 6; i++) {
    double force[3] = {0, 0, 0};
    force[i % 3] = 1.0;
    body_eq_set_extra(eq, f->d, i, force, f->k->body_p + 3 * calcn[i / 3], zero);
  }
  return eq;
}

/* Standing gait2392, pelvis free: the net vertical force needed at the pelvis is m g; with
 * free forces under the heels as extra columns, the solved vertical load (feet plus pelvis
 * residuals) is m g too, and C f = d. */
static void gait_standing_mg(void **state) {
  fixture f = load(GAIT2392, NULL);
  body_model_default_q(f.m, f.q);
  run(&f);
  tree_id(&f, 0, NULL);
  double mg = body_model_total_mass(f.m) * -f.m->gravity[1];
  assert_true(fabs(f.tau[coord(&f, "pelvis_ty")] - mg) <= MG_RTOL * mg);
  int calcn[2] = {body_model_body(f.m, "calcn_r"), body_model_body(f.m, "calcn_l")};
  body_eq *eq = heel_equations(&f, calcn);
  assert_int_equal(eq->m, 6 * 12);
  assert_int_equal(eq->nactuator, 0); /* gait2392's erector spinae and obliques span the lumbar joint */
  assert_int_equal(eq->nresidual, 12);
  assert_int_equal(eq->residual_body, body_model_body(f.m, "pelvis"));
  solver_problem *prob = NULL;
  solver_workspace *ws = NULL;
  solver_result res = test_solve_eq(eq, &prob, &ws);
  assert_true(body_eq_residual(eq, res.f) < NE_TOL);
  double vertical = res.f[eq->col_extra + 1] + res.f[eq->col_extra + 4] + res.f[eq->col_residual + 2] -
                    res.f[eq->col_residual + 3];
  assert_true(fabs(vertical - mg) <= MG_RTOL * mg);
  /* the heels carry it, not the 10 N residuals */
  assert_true(res.f[eq->col_extra + 1] + res.f[eq->col_extra + 4] > mg - 2 * BODY_RESIDUAL_FORCE);
  solver_workspace_destroy(ws);
  solver_problem_destroy(prob);
  body_eq_destroy(eq);
  unload(&f);
}

static double mg_of(const fixture *f) { return body_model_total_mass(f->m) * hexi_v3_norm(f->m->gravity); }

/* A crouched gait2392 standing on free heel forces, recruited: at every leg and back
 * coordinate the solved muscle forces times their moment arms give the net moment that
 * inverse dynamics finds with the solved heel forces as known loads (through the knee's
 * spline translations and the vasti's moving path points). */
static void gait_recruited_moments(void **state) {
  fixture f = load(GAIT2392, NULL);
  body_model_default_q(f.m, f.q);
  f.q[coord(&f, "hip_flexion_r")] = f.q[coord(&f, "hip_flexion_l")] = 40 * DEG;
  f.q[coord(&f, "knee_angle_r")] = f.q[coord(&f, "knee_angle_l")] = -60 * DEG;
  f.q[coord(&f, "ankle_angle_r")] = f.q[coord(&f, "ankle_angle_l")] = 20 * DEG;
  f.q[coord(&f, "lumbar_extension")] = -10 * DEG;
  run(&f);
  int calcn[2] = {body_model_body(f.m, "calcn_r"), body_model_body(f.m, "calcn_l")};
  body_eq *eq = heel_equations(&f, calcn);
  solver_problem *prob = NULL;
  solver_workspace *ws = NULL;
  solver_result res = test_solve_eq(eq, &prob, &ws);
  assert_true(body_eq_residual(eq, res.f) < NE_TOL);
  body_load heel[2];
  for (int s = 0; s < 2; s++) {
    heel[s] = (body_load){calcn[s], {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int i = 0; i < 3; i++) heel[s].force[i] = res.f[eq->col_extra + 3 * s + i];
    hexi_v3_copy(heel[s].point, f.k->body_p + 3 * calcn[s]);
  }
  tree_id(&f, 2, heel);
  const char *coords[] = {"hip_flexion_r", "hip_adduction_r", "knee_angle_r", "ankle_angle_r", "knee_angle_l",
                          "lumbar_extension"};
  double *arm = malloc(f.m->nmuscle * sizeof *arm);
  for (size_t ci = 0; ci < sizeof coords / sizeof coords[0]; ci++) {
    int c = coord(&f, coords[ci]);
    body_moment_arms(f.m, f.k, c, arm);
    double moment = 0.0;
    for (int i = 0; i < f.m->nmuscle; i++) moment += res.f[eq->col_muscle + i] * arm[i];
    assert_close(moment, f.tau[c], 1e-6 * (1.0 + fabs(f.tau[c])));
  }
  assert_true(fabs(f.tau[coord(&f, "knee_angle_r")]) > 20.0); /* a real knee moment in a crouch, N m */
  /* the knee's reaction plus the muscle forces on the shank and foot = the net knee force;
   * the muscles press the joint: its compression exceeds the net one */
  int knee = body_model_joint(f.m, "knee_r"), tibia = body_model_body(f.m, "tibia_r");
  double react[3], react_m[3], sum[3];
  body_eq_joint_reaction(eq, res.f, knee, react, react_m);
  hexi_v3_copy(sum, react);
  const body_eq *p = eq;
  for (int i = eq->col_muscle; i < eq->col_muscle + f.m->nmuscle; i++)
    for (int e = p->col_start[i]; e < p->col_start[i + 1]; e += 6) {
      int b = eq->block_body[e / 6], below = 0;
      for (int j = f.m->body_joint[b]; j >= 0; j = f.m->body_joint[f.m->joint_parent[j]]) below |= j == knee;
      if (below)
        for (int k = 0; k < 3; k++) sum[k] += res.f[i] * p->val[e + k];
    }
  for (int k = 0; k < 3; k++) assert_close(sum[k], f.jf[3 * knee + k], 1e-6 * (1.0 + mg_of(&f)));
  static const double y[3] = {0, 1, 0};
  double net = body_axial_compression(f.k, f.jf + 3 * (knee), tibia, y);
  double with_muscles = body_axial_compression(f.k, react, tibia, y);
  assert_true(with_muscles > net + 100.0);
  free(arm);
  solver_workspace_destroy(ws);
  solver_problem_destroy(prob);
  body_eq_destroy(eq);
  unload(&f);
}

/* Knee compression along the tibia in quiet standing carries the weight above it. */
static void gait_knee_compression(void **state) {
  fixture f = load(GAIT2392, NULL);
  body_model_default_q(f.m, f.q);
  run(&f);
  int calcn = body_model_body(f.m, "calcn_r"), tibia = body_model_body(f.m, "tibia_r");
  double half = 0.5 * body_model_total_mass(f.m) * 9.80665;
  body_load grf = {calcn, {0, half, 0}, {0, 0, 0}, {0, 0, 0}};
  hexi_v3_copy(grf.point, f.k->body_p + 3 * calcn);
  tree_id(&f, 1, &grf);
  static const double y[3] = {0, 1, 0};
  double knee = body_axial_compression(f.k, f.jf + 3 * body_model_joint(f.m, "knee_r"), tibia, y);
  double ankle = body_axial_compression(f.k, f.jf + 3 * body_model_joint(f.m, "ankle_r"), tibia, y);
  /* a vertical tibia: the ankle pushes up the ground force less the foot's weight, the knee that less the shank's */
  double g = -f.m->gravity[1];
  double foot = g * (f.m->body_mass[body_model_body(f.m, "talus_r")] + f.m->body_mass[calcn] +
                     f.m->body_mass[body_model_body(f.m, "toes_r")]);
  assert_close(ankle, half - foot, 1e-9);
  assert_close(knee, half - foot - g * f.m->body_mass[tibia], 1e-9);
  unload(&f);
}





/* Inverse dynamics through the equations (net_forces): on a moving gait2392 with a known
 * load on the torso, the least-squares solution of C f = d with one free net force per
 * coordinate reproduces the tree's inverse dynamics at every coordinate and balances every
 * equation; passive coordinates get no column. */
static void gait_net_forces(void **state) {
  fixture f = load(GAIT2392, NULL);
  for (int c = 0; c < f.m->ncoord; c++) {
    double lo = f.m->coord_range[2 * c], hi = f.m->coord_range[2 * c + 1];
    f.q[c] = lo + (hi - lo) * (0.3 + 0.4 * ((c * 5) % 7) / 7.0);
    f.qd[c] = 0.5 * sin(2.0 + c);
    f.qdd[c] = 2.0 * cos(1.0 + c);
  }
  run(&f);
  int torso = body_model_body(f.m, "torso");
  body_load load = {torso, {30, -80, 10}, {0, 0, 0}, {2, 0, -3}};
  hexi_v3_add(load.point, f.k->body_p + 3 * torso, (double[3]){0.1, 0.4, 0.05});
  tree_id(&f, 1, &load);
  double *tau_id = malloc(f.m->ncoord * sizeof *tau_id), *tau = malloc(f.m->ncoord * sizeof *tau);
  memcpy(tau_id, f.tau, f.m->ncoord * sizeof *tau_id);
  body_eq_options opt = body_eq_options_default();
  opt.net_forces = 1;
  hexi_error err;
  hexi_error_clear(&err);
  body_eq *eq = body_eq_create(f.m, &opt, &err);
  assert_non_null(eq);
  assert_int_equal(eq->nmuscle, 0);
  assert_int_equal(eq->nresidual, 0);
  int nfree = 0;
  for (int c = 0; c < f.m->ncoord; c++) nfree += !f.m->coord_locked[c] && f.m->coord_coupler[c] < 0;
  assert_int_equal(eq->nactuator, nfree);
  body_eq_fill(eq, f.k, f.d, 1, &load);
  double *x = malloc(eq->n * sizeof *x), residual = 1.0;
  assert_int_equal(body_eq_net_forces(eq, x, tau, &residual, &err), HEXI_OK);
  assert_true(residual < NE_TOL);
  for (int c = 0; c < f.m->ncoord; c++)
    if (!f.m->coord_locked[c] && f.m->coord_coupler[c] < 0)
      assert_close(tau[c], tau_id[c], 1e-8 * (1.0 + fabs(tau_id[c])));
  body_eq_destroy(eq);
  /* the knee made passive: no column for it, and the rest cannot balance the shank */
  int *passive = calloc(f.m->ncoord, sizeof *passive);
  passive[coord(&f, "knee_angle_r")] = 1;
  opt.passive = passive;
  eq = body_eq_create(f.m, &opt, &err);
  assert_int_equal(eq->nactuator, nfree - 1);
  body_eq_fill(eq, f.k, f.d, 1, &load);
  assert_int_equal(body_eq_net_forces(eq, x, tau, &residual, &err), HEXI_OK);
  assert_true(residual > 1.0);
  assert_true(tau[coord(&f, "knee_angle_r")] == 0.0);
  body_eq_destroy(eq);
  free(passive);
  free(x);
  free(tau);
  free(tau_id);
  unload(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gait_accelerations_fd), cmocka_unit_test(coupler_accelerations_fd),
      cmocka_unit_test(pendulum_statics),      cmocka_unit_test(pendulum_dynamics),
      cmocka_unit_test(free_fall),             cmocka_unit_test(pendulum_equilibrium),
      cmocka_unit_test(gait_muscle_columns),   cmocka_unit_test(gait_standing_mg),
      cmocka_unit_test(gait_knee_compression),
      cmocka_unit_test(coupler_equilibrium),      cmocka_unit_test(gait_recruited_moments),
      cmocka_unit_test(gait_net_forces),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
