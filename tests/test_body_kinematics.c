/* Kinematics of compiled OpenSim models: gait2392's segments where its joint offsets
 * and knee splines put them, rotations of a PinJoint and of a two-axis CustomJoint
 * (body-fixed order, offset-frame Euler angles) against hand-computed matrices, a
 * coupled slider, moving and conditional path points, and muscle-tendon lengths whose
 * derivative gives the documented moment-arm sign (r = -dL/dq): a closed-form pin
 * muscle, and gait2392's knee and hip flexors and extensors; the compiled functions: the
 * SimmSpline against hand-computed values and reproducing cubics, parabolas and lines,
 * nested MultiplierFunctions folded into one factor. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "body/body.h"

#define FIXTURE PIN_SLIDER
#define PI HEXI_PI
#define DEG HEXI_DEG
#define EXACT 1e-12
#define FD_STEP 1e-6 /* rad, central differences */
#define FD_TOL 1e-8  /* m, central-difference error of a smooth length at FD_STEP */

typedef struct fixture {
  body_model *m;
  body_kin *k;
  double *q;
} fixture;

static fixture load(const char *path, const char *text) {
  fixture f = {0};
  f.m = test_load_model(path, text);
  f.k = body_kin_create(f.m);
  f.q = calloc((size_t)f.m->ncoord, sizeof *f.q);
  assert_non_null(f.k);
  assert_non_null(f.q);
  return f;
}

static void unload(fixture *f) {
  free(f->q);
  body_kin_destroy(f->k);
  body_model_destroy(f->m);
}

static void run(fixture *f) {
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(f->m, f->q, f->k, &err), HEXI_OK);
}

static void set(fixture *f, const char *coord, double value) {
  int c = body_model_coord(f->m, coord);
  assert_true(c >= 0);
  f->q[c] = value;
}

/* Position of body b's origin, or of point x (ground), in the frame of body a. */
static void in_body(const fixture *f, int a, const double x[3], double out[3]) {
  const double *R = f->k->body_R + 9 * a;
  double d[3];
  hexi_v3_sub(d, x, f->k->body_p + 3 * a);
  for (int i = 0; i < 3; i++) out[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
}

static void assert_v3(const double a[3], double x, double y, double z, double tol) {
  assert_close(a[0], x, tol);
  assert_close(a[1], y, tol);
  assert_close(a[2], z, tol);
}

static void assert_m3(const double *R, const double expected[9], double tol) {
  for (int i = 0; i < 9; i++) assert_close(R[i], expected[i], tol);
}

static double length(fixture *f, int muscle) {
  run(f);
  return f->k->muscle_length[muscle];
}

/* r = -dL/dq by central differences, m. */
static double moment_arm(fixture *f, int muscle, const char *coord) {
  int c = body_model_coord(f->m, coord);
  double q0 = f->q[c];
  f->q[c] = q0 + FD_STEP;
  double lp = length(f, muscle);
  f->q[c] = q0 - FD_STEP;
  double lm = length(f, muscle);
  f->q[c] = q0;
  return -(lp - lm) / (2 * FD_STEP);
}

static void gait_offsets(void **state) {
  fixture f = load(GAIT2392, NULL);
  assert_int_equal(f.m->nbody, 13);
  assert_close(body_model_total_mass(f.m), 75.1646, 1e-9);
  int pelvis = body_model_body(f.m, "pelvis"), femur = body_model_body(f.m, "femur_r"),
      tibia = body_model_body(f.m, "tibia_r"), talus = body_model_body(f.m, "talus_r");
  /* All coordinates 0: the pelvis at the ground origin, the femur at the pelvis offset of hip_r. */
  run(&f);
  assert_v3(f.k->body_p + 3 * pelvis, 0, 0, 0, EXACT);
  assert_v3(f.k->body_p + 3 * femur, -0.0707, -0.0661, 0.0835, EXACT);
  /* Any posture: the tibia in the femur frame follows knee_r's translation splines; at the
   * knot -0.174533 rad both splines take their tabulated values (-0.0031, -0.3966) m. */
  set(&f, "pelvis_tilt", 10 * DEG);
  set(&f, "pelvis_ty", 0.95);
  set(&f, "hip_flexion_r", 30 * DEG);
  set(&f, "hip_adduction_r", -5 * DEG);
  set(&f, "knee_angle_r", -0.174533);
  run(&f);
  double rel[3];
  in_body(&f, femur, f.k->body_p + 3 * tibia, rel);
  assert_v3(rel, -0.0031, -0.3966, 0, 1e-12);
  assert_true(hexi_v3_norm(rel) > 0.39 && hexi_v3_norm(rel) < 0.41); /* thigh length about 0.4 m */
  set(&f, "knee_angle_r", -2.0944);
  run(&f);
  in_body(&f, femur, f.k->body_p + 3 * tibia, rel);
  assert_v3(rel, -0.0032, -0.4226, 0, 1e-12);
  /* The tibia turns about the femur's z axis by the knee angle. */
  const double *Rf = f.k->body_R + 9 * femur, *Rt = f.k->body_R + 9 * tibia;
  double cosang = Rf[0] * Rt[0] + Rf[3] * Rt[3] + Rf[6] * Rt[6];
  assert_close(cosang, cos(-2.0944), 1e-12);
  /* The ankle is 0.43 m down the tibia whatever the knee does. */
  in_body(&f, tibia, f.k->body_p + 3 * talus, rel);
  assert_v3(rel, 0, -0.43, 0, 1e-12);
  unload(&f);
}

static void gait_hip_flexion(void **state) {
  fixture f = load(GAIT2392, NULL);
  int femur = body_model_body(f.m, "femur_r"), tibia = body_model_body(f.m, "tibia_r");
  set(&f, "hip_flexion_r", 90 * DEG);
  run(&f);
  const double Rz90[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  assert_m3(f.k->body_R + 9 * femur, Rz90, 1e-15);
  /* Flexed 90 deg the thigh points forward (+x): the knee is about 0.4 m ahead of the hip. */
  double d[3];
  hexi_v3_sub(d, f.k->body_p + 3 * tibia, f.k->body_p + 3 * femur);
  assert_true(d[0] > 0.39 && d[0] < 0.41);
  assert_true(fabs(d[1]) < 0.01);
  unload(&f);
}

static void pin_and_slider(void **state) {
  fixture f = load(FIXTURE, NULL);
  int lower = body_model_body(f.m, "lower"), slider = body_model_body(f.m, "slider");
  int slide = body_model_coord(f.m, "slide");
  assert_int_equal(f.m->coord_coupler[slide], 0);
  assert_close(f.m->coord_default[body_model_coord(f.m, "flex")], 0.1, 0);
  set(&f, "flex", 90 * DEG);
  f.q[slide] = 123.0; /* overwritten by the coupler */
  run(&f);
  const double Rz90[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  assert_m3(f.k->body_R + 9 * lower, Rz90, 1e-15);
  assert_v3(f.k->body_p + 3 * lower, 0, 1, 0, EXACT);
  assert_close(f.k->q[slide], 0.5 * 90 * DEG, EXACT);
  /* The slider moves along the lower segment's x axis, which now points along ground y. */
  assert_v3(f.k->body_p + 3 * slider, 0, 1 + PI / 4, 0, 1e-15);
  f.q[0] = NAN;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(f.m, f.q, f.k, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "flex"));
  unload(&f);
}

/* A CustomJoint turning about z (coordinate a) then about the turned x (coordinate b),
 * sliding along the parent frame's x (coordinate c); the parent frame is turned by
 * body-fixed X-Y-Z Euler angles (first two given, third 0) and the child frame sits 0.1 m below the child origin. */
static const char *CUSTOM =
    "<?xml version=\"1.0\"?>\n"
    "<OpenSimDocument Version=\"40000\"><Model name=\"custom\">\n"
    "<BodySet><objects><Body name=\"b\"><mass>1</mass></Body></objects></BodySet>\n"
    "<JointSet><objects><CustomJoint name=\"j\">\n"
    "<socket_parent_frame>g_off</socket_parent_frame><socket_child_frame>b_off</socket_child_frame>\n"
    "<coordinates><Coordinate name=\"a\"/><Coordinate name=\"b\"/><Coordinate name=\"c\"/></coordinates>\n"
    "<frames><PhysicalOffsetFrame name=\"g_off\"><socket_parent>/ground</socket_parent>\n"
    "<translation>0 0 0</translation><orientation>%.17g %.17g 0</orientation></PhysicalOffsetFrame>\n"
    "<PhysicalOffsetFrame name=\"b_off\"><socket_parent>/bodyset/b</socket_parent>\n"
    "<translation>0 -0.1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>\n"
    "<SpatialTransform>\n"
    "<TransformAxis name=\"rotation1\"><coordinates>a</coordinates><axis>0 0 1</axis>"
    "<LinearFunction name=\"function\"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>\n"
    "<TransformAxis name=\"rotation2\"><coordinates>b</coordinates><axis>1 0 0</axis>"
    "<LinearFunction name=\"function\"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>\n"
    "<TransformAxis name=\"rotation3\"><coordinates></coordinates><axis>0 1 0</axis>"
    "<Constant name=\"function\"><value>0</value></Constant></TransformAxis>\n"
    "<TransformAxis name=\"translation1\"><coordinates>c</coordinates><axis>2 0 0</axis>"
    "<MultiplierFunction name=\"function\"><function><MultiplierFunction><function><LinearFunction>"
    "<coefficients>-2 0</coefficients></LinearFunction></function><scale>0.25</scale></MultiplierFunction></function>"
    "<scale>-2</scale></MultiplierFunction></TransformAxis>\n"
    "</SpatialTransform></CustomJoint></objects></JointSet>\n"
    "</Model></OpenSimDocument>\n";

static void custom_joint_order(void **state) {
  char text[8192];
  snprintf(text, sizeof text, CUSTOM, 0.0, 0.0);
  fixture f = load("custom.osim", text);
  set(&f, "a", 90 * DEG);
  set(&f, "b", 90 * DEG);
  set(&f, "c", 0.25);
  run(&f);
  /* Body-fixed: R = Rz(90) Rx(90) (by hand); a space-fixed order would give Rx(90) Rz(90). */
  const double R[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
  assert_m3(f.k->body_R + 9, R, 1e-15);
  /* M's origin slides -2 x 0.25 x (-2 c) = c = 0.25 m along F's x (nested MultiplierFunctions
   * of a LinearFunction; the axis is normalised); the body origin is 0.1 m above M along the
   * body's y, which R maps to ground z. */
  assert_v3(f.k->body_p + 3, 0.25, 0, 0.1, 1e-15);
  unload(&f);
  /* Offset frame orientation (0, 90 deg, 0): R = Ry(90) Rz(90) for a = 90 deg, b = 0. */
  snprintf(text, sizeof text, CUSTOM, 0.0, PI / 2);
  f = load("custom.osim", text);
  set(&f, "a", 90 * DEG);
  run(&f);
  const double Ry90Rz90[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
  assert_m3(f.k->body_R + 9, Ry90Rz90, 1e-15);
  unload(&f);
  /* Orientation (90, 90, 0) deg alone: R = Rx(90) Ry(90) = [0 0 1; 1 0 0; 0 1 0] (by hand),
   * where Ry(90) Rx(90) would be [0 1 0; 0 0 -1; -1 0 0]. */
  snprintf(text, sizeof text, CUSTOM, PI / 2, PI / 2);
  f = load("custom.osim", text);
  run(&f);
  const double RxRy[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
  assert_m3(f.k->body_R + 9, RxRy, 1e-15);
  unload(&f);
}

/* The spline through (0,0) (1,1) (2,0) (3,1): with four knots FMM's end conditions
 * make it the one cubic through them, p(x) = 2/3 x^3 - 3 x^2 + 10/3 x (by hand). */
static void spline_hand(void **state) {
  double x[4] = {0, 1, 2, 3}, y[4] = {0, 1, 0, 1}, b[4], c[4], d[4];
  body_spline_fit(4, x, y, b, c, d);
  double v[3];
  body_spline_eval(4, x, y, b, c, d, 0.5, v);
  assert_close(v[0], 1.0, 1e-12);        /* 2/3/8 - 3/4 + 5/3 */
  assert_close(v[1], 0.5 + 10.0 / 3 - 3, 1e-12); /* 2 x^2 - 6 x + 10/3 at 0.5 */
  assert_close(v[2], 2.0 - 6, 1e-12);    /* 4 x - 6 */
  body_spline_eval(4, x, y, b, c, d, 1.5, v);
  assert_close(v[0], 0.5, 1e-12);
  body_spline_eval(4, x, y, b, c, d, 3.0, v);
  assert_close(v[0], 1.0, 1e-12);
  /* Linear beyond the ends with the end slopes p'(0) = 10/3, p'(3) = 10/3. */
  body_spline_eval(4, x, y, b, c, d, -1.0, v);
  assert_close(v[0], -10.0 / 3, 1e-12);
  assert_close(v[1], 10.0 / 3, 1e-12);
  assert_close(v[2], 0.0, 0);
  body_spline_eval(4, x, y, b, c, d, 4.0, v);
  assert_close(v[0], 1.0 + 10.0 / 3, 1e-12);
}

/* On unevenly spaced knots the spline reproduces any cubic (end conditions from the
 * cubic through the end knots), three knots give the parabola, two the line. */
static void spline_reproduces(void **state) {
  double x[7] = {-2.0, -1.3, -0.2, 0.1, 0.9, 1.7, 3.0}, y[7], b[7], c[7], d[7];
  for (int i = 0; i < 7; i++) y[i] = 0.3 * x[i] * x[i] * x[i] - x[i] * x[i] + 0.5 * x[i] - 2;
  body_spline_fit(7, x, y, b, c, d);
  for (double t = -2.0; t <= 3.0; t += 0.123) {
    double v[3];
    body_spline_eval(7, x, y, b, c, d, t, v);
    assert_close(v[0], 0.3 * t * t * t - t * t + 0.5 * t - 2, 1e-12);
    assert_close(v[1], 0.9 * t * t - 2 * t + 0.5, 1e-11);
    assert_close(v[2], 1.8 * t - 2, 1e-10);
  }
  double x3[3] = {0, 0.5, 2}, y3[3], b3[3], c3[3], d3[3], v[3];
  for (int i = 0; i < 3; i++) y3[i] = 1 - 2 * x3[i] + 3 * x3[i] * x3[i];
  body_spline_fit(3, x3, y3, b3, c3, d3);
  body_spline_eval(3, x3, y3, b3, c3, d3, 1.2, v);
  assert_close(v[0], 1 - 2.4 + 3 * 1.44, 1e-12);
  double x2[2] = {-1, 1}, y2[2] = {2, 3}, b2[2], c2[2], d2[2];
  body_spline_fit(2, x2, y2, b2, c2, d2);
  body_spline_eval(2, x2, y2, b2, c2, d2, 5.0, v);
  assert_close(v[0], 3 + 4 * 0.5, 1e-12);
}

static void gait_path_points(void **state) {
  fixture f = load(GAIT2392, NULL);
  int tibia = body_model_body(f.m, "tibia_r"), rf = body_model_muscle(f.m, "rect_fem_r");
  int p0 = f.m->muscle_point_start[rf];
  /* Moving point rect_fem_r-P3 at the knot -1.0472 rad: the tabulated location in the tibia. */
  set(&f, "knee_angle_r", -1.0472);
  run(&f);
  double rel[3];
  in_body(&f, tibia, f.k->point_pos + 3 * (p0 + 2), rel);
  assert_v3(rel, 0.0365695, 0.0249184, 0.0014, 1e-12);
  /* Conditional point rect_fem_r-P2 is in the path for knee angles in [-2.61799, -1.45997] rad. */
  assert_int_equal(f.k->point_active[p0 + 1], 0);
  double d[3];
  hexi_v3_sub(d, f.k->point_pos + 3 * (p0 + 2), f.k->point_pos + 3 * p0);
  assert_close(f.k->muscle_length[rf], hexi_v3_norm(d), 1e-15);
  set(&f, "knee_angle_r", -1.6);
  run(&f);
  assert_int_equal(f.k->point_active[p0 + 1], 1);
  double a[3], b[3];
  hexi_v3_sub(a, f.k->point_pos + 3 * (p0 + 1), f.k->point_pos + 3 * p0);
  hexi_v3_sub(b, f.k->point_pos + 3 * (p0 + 2), f.k->point_pos + 3 * (p0 + 1));
  assert_close(f.k->muscle_length[rf], hexi_v3_norm(a) + hexi_v3_norm(b), 1e-15);
  set(&f, "knee_angle_r", -1.45997 + 1e-9);
  run(&f);
  assert_int_equal(f.k->point_active[p0 + 1], 0);
  unload(&f);
}

/* The fixture's muscle runs from P = (0, h, 0) on the upper segment to C = (d, -l, 0) on
 * the lower one, which turns about z at the upper origin: L^2 = (d c + l s)^2 + (d s - l c - h)^2,
 * so r = -dL/dq = h (d cos q + l sin q) / L (by hand), positive: it shortens as q grows. */
static void pin_moment_arm(void **state) {
  fixture f = load(FIXTURE, NULL);
  const double h = 0.3, d = 0.05, l = 0.2;
  for (double q = -0.9; q < 0.95; q += 0.3) {
    set(&f, "flex", q);
    double len = length(&f, 0);
    double x = d * cos(q) + l * sin(q), y = d * sin(q) - l * cos(q) - h;
    assert_close(len, sqrt(x * x + y * y), 1e-15);
    assert_close(moment_arm(&f, 0, "flex"), h * x / len, FD_TOL);
  }
  /* Past flex = 1 rad the conditional via point (0.1, 0.1, 0) on the upper segment joins the path. */
  set(&f, "flex", 1.5);
  double x = d * cos(1.5) + l * sin(1.5), y = d * sin(1.5) - l * cos(1.5);
  double expected = sqrt(0.1 * 0.1 + 0.2 * 0.2) + sqrt((x - 0.1) * (x - 0.1) + (y - 0.1) * (y - 0.1));
  assert_close(length(&f, 0), expected, 1e-15);
  unload(&f);
}

/* Sign convention on gait2392 (knee_angle_r < 0 is flexion, hip_flexion_r > 0 flexion):
 * knee extensors have r > 0, knee flexors r < 0, hip flexors r > 0, hip extensors r < 0. */
static void gait_moment_arms(void **state) {
  fixture f = load(GAIT2392, NULL);
  set(&f, "knee_angle_r", -0.5);
  set(&f, "hip_flexion_r", 0.3);
  double vas = moment_arm(&f, body_model_muscle(f.m, "vas_int_r"), "knee_angle_r");
  double semimem = moment_arm(&f, body_model_muscle(f.m, "semimem_r"), "knee_angle_r");
  double bifemsh = moment_arm(&f, body_model_muscle(f.m, "bifemsh_r"), "knee_angle_r");
  double rf_hip = moment_arm(&f, body_model_muscle(f.m, "rect_fem_r"), "hip_flexion_r");
  double gmax = moment_arm(&f, body_model_muscle(f.m, "glut_max1_r"), "hip_flexion_r");
  double vas_hip = moment_arm(&f, body_model_muscle(f.m, "vas_int_r"), "hip_flexion_r");
  print_message("moment arms at knee -0.5 rad, hip 0.3 rad: vas_int %.4f, semimem %.4f, bifemsh %.4f m (knee); rect_fem %.4f, glut_max1 %.4f m (hip)\n", vas, semimem, bifemsh, rf_hip, gmax);
  /* Literature knee moment arms are a few centimetres: vasti 3-6 cm, hamstrings 2-5 cm. */
  assert_true(vas > 0.02 && vas < 0.07);
  assert_true(semimem < -0.01 && semimem > -0.07);
  assert_true(bifemsh < -0.01 && bifemsh > -0.07);
  assert_true(rf_hip > 0.01 && rf_hip < 0.07);
  assert_true(gmax < -0.01 && gmax > -0.12);
  assert_close(vas_hip, 0.0, FD_TOL); /* the vasti do not cross the hip */
  unload(&f);
}

/* Analytic moment arms (joint axes, moving points) against central differences of the
 * lengths, every muscle about every coordinate, in a posture where no conditional point
 * is near its switch; and the fixture's closed form. */
static void analytic_moment_arms(void **state) {
  fixture f = load(GAIT2392, NULL);
  static const struct { const char *name; double value; } posture[] = {
      {"pelvis_tilt", 0.1}, {"pelvis_list", 0.05}, {"pelvis_rotation", -0.1}, {"pelvis_ty", 0.93},
      {"hip_flexion_r", 0.4}, {"hip_adduction_r", -0.1}, {"hip_rotation_r", 0.2}, {"knee_angle_r", -0.7},
      {"ankle_angle_r", 0.1}, {"subtalar_angle_r", 0.05}, {"mtp_angle_r", -0.1}, {"hip_flexion_l", -0.2},
      {"hip_adduction_l", 0.05}, {"knee_angle_l", -0.3}, {"ankle_angle_l", -0.15}, {"lumbar_extension", -0.1},
      {"lumbar_bending", 0.05}, {"lumbar_rotation", 0.1}};
  for (size_t i = 0; i < sizeof posture / sizeof posture[0]; i++) set(&f, posture[i].name, posture[i].value);
  double *arm = calloc((size_t)f.m->nmuscle, sizeof *arm);
  assert_non_null(arm);
  double worst = 0;
  for (int c = 0; c < f.m->ncoord; c++) {
    run(&f);
    body_moment_arms(f.m, f.k, c, arm);
    for (int i = 0; i < f.m->nmuscle; i++) {
      double fd = moment_arm(&f, i, f.m->coord_name[c]);
      if (fabs(arm[i] - fd) > worst) worst = fabs(arm[i] - fd);
      if (fabs(arm[i] - fd) > FD_TOL)
        fail_msg("%s about %s: analytic %.12g m, finite differences %.12g m", f.m->muscle_name[i], f.m->coord_name[c],
                 arm[i], fd);
    }
  }
  print_message("analytic vs finite-difference moment arms, 92 muscles x 23 coordinates: max difference %.2g m\n",
                worst);
  free(arm);
  unload(&f);
  f = load(FIXTURE, NULL);
  set(&f, "flex", 0.4);
  run(&f);
  double x = 0.05 * cos(0.4) + 0.2 * sin(0.4), y = 0.05 * sin(0.4) - 0.2 * cos(0.4) - 0.3;
  double arms[2];
  body_moment_arms(f.m, f.k, body_model_coord(f.m, "flex"), arms);
  assert_close(arms[0], 0.3 * x / sqrt(x * x + y * y), 1e-15);
  /* The cord ends on the slider, which the coupler moves with flex (slide = 0.5 flex). */
  assert_close(arms[1], moment_arm(&f, 1, "flex"), FD_TOL);
  assert_true(fabs(arms[1]) > 0.01);
  unload(&f);
}

static void compile_errors(void **state) {
  const char *two_parents =
      "<?xml version=\"1.0\"?>\n"
      "<OpenSimDocument Version=\"40000\"><Model name=\"m\">\n"
      "<BodySet><objects><Body name=\"b\"><mass>1</mass><inertia>1 1 1 2 0 0</inertia></Body></objects></BodySet>\n"
      "<JointSet><objects><WeldJoint name=\"w\"><socket_parent_frame>/ground</socket_parent_frame>"
      "<socket_child_frame>/bodyset/b</socket_child_frame></WeldJoint></objects></JointSet>\n"
      "</Model></OpenSimDocument>\n";
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *spec = NULL;
  body_model *m = NULL;
  assert_int_equal(cadin_osim_read_memory(two_parents, strlen(two_parents), "inertia.osim", &spec, &err), HEXI_OK);
  assert_int_equal(body_model_compile(spec, &m, &err), HEXI_EINPUT);
  assert_null(m);
  assert_non_null(strstr(err.msg, "inertia.osim:3:"));
  assert_non_null(strstr(err.msg, "positive semi-definite"));
  cadin_osim_free(spec);
  spec = NULL;
  /* positive definite, but 5 > 1 + 1: the triangle inequality of the principal moments */
  char tri[2048];
  snprintf(tri, sizeof tri, "%s", two_parents);
  memcpy(strstr(tri, "1 1 1 2 0 0"), "1 1 5 0 0 0", 11);
  hexi_error_clear(&err);
  assert_int_equal(cadin_osim_read_memory(tri, strlen(tri), "inertia.osim", &spec, &err), HEXI_OK);
  assert_int_equal(body_model_compile(spec, &m, &err), HEXI_EINPUT);
  assert_null(m);
  assert_non_null(strstr(err.msg, "inertia.osim:3:"));
  assert_non_null(strstr(err.msg, "body 'b': inertia 1 1 5 0 0 0 kg m^2 breaks the triangle inequality"));
  cadin_osim_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gait_offsets),     cmocka_unit_test(gait_hip_flexion), cmocka_unit_test(pin_and_slider),
      cmocka_unit_test(custom_joint_order), cmocka_unit_test(gait_path_points), cmocka_unit_test(pin_moment_arm),
      cmocka_unit_test(gait_moment_arms), cmocka_unit_test(analytic_moment_arms), cmocka_unit_test(compile_errors),
      cmocka_unit_test(spline_hand),      cmocka_unit_test(spline_reproduces),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
