/* Reading OpenSim models: gait2392's counts and numbers as in the file, the test
 * fixture (Pin/Slider/Weld joints, coupler, conditional point, skipped markers), bad
 * input naming the element and its line. (hexi model-info: test_cmd_model_info.c.) */
#include "support.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "body/body.h"
#include "cad_in/cad_in.h"

#define FIXTURE PIN_SLIDER
#define EXACT 1e-12
#define DEG HEXI_DEG

static cadin_osim_model *read_ok(const char *path) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *m = NULL;
  hexi_status st = cadin_osim_read(path, &m, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_non_null(m);
  return m;
}

static const cadin_osim_muscle *muscle(const cadin_osim_model *m, const char *name) {
  for (int i = 0; i < m->nmuscle; i++)
    if (!strcmp(m->muscle[i].name, name)) return &m->muscle[i];
  fail_msg("muscle %s missing", name);
  return NULL;
}

static void gait2392_counts(void **state) {
  cadin_osim_model *m = read_ok(GAIT2392);
  assert_int_equal(m->nbody, 12); /* ground not counted */
  assert_int_equal(m->njoint, 12);
  assert_int_equal(m->ncoordinate, 23);
  assert_int_equal(m->nmuscle, 92);
  assert_int_equal(m->ncoupler, 0);
  /* pelvis 11.777, 2 x (femur 9.3014 + tibia 3.7075 + talus 0.1 + calcn 1.25 + toes 0.2166), torso 34.2366 */
  assert_close(cadin_osim_total_mass(m), 75.1646, 1e-9);
  int ncond = 0, nmov = 0, npoint = 0;
  for (int i = 0; i < m->nmuscle; i++)
    for (int p = 0; p < m->muscle[i].npoint; p++) {
      npoint++;
      ncond += m->muscle[i].point[p].type == CADIN_OSIM_CONDITIONAL;
      nmov += m->muscle[i].point[p].type == CADIN_OSIM_MOVING;
    }
  assert_int_equal(ncond, 26);
  assert_int_equal(nmov, 8);
  assert_int_equal(npoint, 288 + 26 + 8);
  assert_string_equal(m->body[1].name, "femur_r");
  assert_close(m->body[1].mass_center[1], -0.17, EXACT);
  assert_close(m->body[1].inertia[2], 0.1412, EXACT);
  assert_close(m->gravity[1], -9.80665, EXACT);
  const cadin_osim_joint *hip = &m->joint[1];
  assert_string_equal(hip->name, "hip_r");
  assert_string_equal(hip->parent.body, "pelvis");
  assert_string_equal(hip->child.body, "femur_r");
  assert_close(hip->parent.translation[0], -0.0707, EXACT);
  assert_close(hip->parent.translation[2], 0.0835, EXACT);
  assert_string_equal(hip->axis[0].coordinate, "hip_flexion_r");
  assert_int_equal(hip->axis[0].function.type, CADIN_OSIM_LINEAR);
  const cadin_osim_joint *knee = &m->joint[2];
  assert_int_equal(knee->axis[4].function.type, CADIN_OSIM_SIMMSPLINE);
  assert_int_equal(knee->axis[4].function.npoint, 7);
  assert_close(knee->axis[4].function.y[0], -0.4226, EXACT);
  for (int c = 0; c < m->ncoordinate; c++) {
    const cadin_osim_coordinate *k = &m->coordinate[c];
    int trans = !strcmp(k->name, "pelvis_tx") || !strcmp(k->name, "pelvis_ty") || !strcmp(k->name, "pelvis_tz");
    assert_int_equal(k->motion, trans ? CADIN_OSIM_TRANSLATIONAL : CADIN_OSIM_ROTATIONAL);
    if (!strcmp(k->name, "knee_angle_r")) {
      assert_close(k->range[0], -120 * DEG, 1e-7);
      assert_close(k->range[1], 10 * DEG, 1e-7);
      assert_string_equal(k->joint, "knee_r");
    }
    if (!strcmp(k->name, "pelvis_ty")) assert_close(k->default_value, 0.95, EXACT);
  }
  const cadin_osim_muscle *rf = muscle(m, "rect_fem_r");
  assert_int_equal(rf->type, CADIN_OSIM_THELEN2003);
  assert_close(rf->max_isometric_force, 1169, EXACT);
  assert_close(rf->optimal_fiber_length, 0.114, EXACT);
  assert_close(rf->tendon_slack_length, 0.31, EXACT);
  assert_close(rf->pennation_angle_at_optimal, 0.08726646, EXACT);
  assert_int_equal(rf->npoint, 3);
  assert_int_equal(rf->point[1].type, CADIN_OSIM_CONDITIONAL);
  assert_string_equal(rf->point[1].coordinate[0], "knee_angle_r");
  assert_close(rf->point[1].range[1], -1.45997, EXACT);
  assert_int_equal(rf->point[2].type, CADIN_OSIM_MOVING);
  assert_string_equal(rf->point[2].body, "tibia_r");
  assert_int_equal(rf->point[2].function[0].npoint, 17);
  assert_int_equal(rf->point[2].function[2].npoint, 2);
  cadin_osim_free(m);
}

static void fixture_read(void **state) {
  cadin_osim_model *m = read_ok(FIXTURE);
  assert_int_equal(m->nbody, 3);
  assert_int_equal(m->njoint, 3);
  assert_int_equal(m->ncoordinate, 2);
  assert_int_equal(m->ncoupler, 1);
  assert_int_equal(m->nskipped, 1); /* the marker */
  assert_int_equal(m->joint[0].type, CADIN_OSIM_WELD);
  assert_close(m->joint[0].parent.translation[1], 1.0, EXACT);
  assert_string_equal(m->joint[0].parent.body, "ground");
  assert_int_equal(m->joint[1].type, CADIN_OSIM_PIN);
  assert_string_equal(m->joint[1].axis[0].coordinate, "flex");
  assert_close(m->joint[1].axis[0].axis[2], 1.0, EXACT); /* PinJoint turns about Z */
  assert_int_equal(m->joint[2].type, CADIN_OSIM_SLIDER);
  assert_string_equal(m->joint[2].axis[3].coordinate, "slide");
  assert_int_equal(m->coordinate[0].clamped, 1);
  assert_close(m->coordinate[0].default_value, 0.1, EXACT);
  assert_int_equal(m->coordinate[1].motion, CADIN_OSIM_TRANSLATIONAL);
  assert_string_equal(m->coupler[0].independent, "flex");
  assert_string_equal(m->coupler[0].dependent, "slide");
  assert_close(m->coupler[0].function.slope, 0.5, EXACT);
  assert_int_equal(m->muscle[0].type, CADIN_OSIM_MILLARD2012);
  assert_close(m->muscle[0].max_isometric_force, 500, EXACT);
  cadin_osim_free(m);
}

/* A small model; JOINT goes on line 9 and FORCE on line 11. */
static const char *TEMPLATE =
    "<?xml version=\"1.0\"?>\n"
    "<OpenSimDocument Version=\"40000\"><Model name=\"bad\">\n"
    "<BodySet><objects><Body name=\"b\"><mass>1</mass></Body></objects></BodySet>\n"
    "<JointSet><objects><PinJoint name=\"j\">\n"
    "<socket_parent_frame>/ground</socket_parent_frame>\n"
    "<socket_child_frame>/bodyset/b</socket_child_frame>\n"
    "<coordinates><Coordinate name=\"q\"/></coordinates>\n"
    "</PinJoint>\n"
    "%s\n"
    "</objects></JointSet>\n"
    "<ForceSet><objects>%s</objects></ForceSet>\n"
    "</Model></OpenSimDocument>\n";

/* Read (and compile) the template with joint and force filled in; returns the status
 * and leaves the message in err. */
static hexi_status read_variant(const char *joint, const char *force, hexi_error *err) {
  char text[8192];
  snprintf(text, sizeof text, TEMPLATE, joint, force);
  hexi_error_clear(err);
  cadin_osim_model *spec = NULL;
  body_model *model = NULL;
  hexi_status st = cadin_osim_read_memory(text, strlen(text), "bad.osim", &spec, err);
  if (st) assert_null(spec);
  else st = body_model_compile(spec, &model, err);
  body_model_destroy(model);
  cadin_osim_free(spec);
  return st;
}

static void expect_error(const char *joint, const char *force, const char *where, const char *what) {
  hexi_error err;
  assert_int_equal(read_variant(joint, force, &err), HEXI_EINPUT);
  if (!strstr(err.msg, where) || !strstr(err.msg, what)) fail_msg("message '%s' lacks '%s' or '%s'", err.msg, where, what);
}

static void bad_input(void **state) {
  hexi_error err;
  assert_int_equal(read_variant("", "", &err), HEXI_OK);
  expect_error("<CustomJoint name=\"c\"><socket_parent_frame>/bodyset/b</socket_parent_frame>"
               "<socket_child_frame>/bodyset/b</socket_child_frame><SpatialTransform><TransformAxis name=\"rotation1\">"
               "<coordinates>q</coordinates><axis>0 0 1</axis><NaturalCubicSpline name=\"function\"><x>0 1</x><y>0 1</y>"
               "</NaturalCubicSpline></TransformAxis></SpatialTransform></CustomJoint>",
               "", "bad.osim:9:", "NaturalCubicSpline");
  expect_error("<WeldJoint name=\"w\"><socket_parent_frame>/bodyset/b</socket_parent_frame>"
               "<socket_child_frame>/bodyset/nobody</socket_child_frame></WeldJoint>",
               "", "bad.osim:9:", "'nobody'");
  expect_error("", "<Thelen2003Muscle name=\"m\"><max_isometric_force>1</max_isometric_force></Thelen2003Musclx>",
               "bad.osim:11:", "not well-formed XML");
  expect_error("", "<CoordinateActuator name=\"act\"/>", "bad.osim:11:", "CoordinateActuator");
  expect_error("<EllipsoidJoint name=\"e\"/>", "", "bad.osim:9:", "EllipsoidJoint");
  expect_error("", "<Thelen2003Muscle name=\"m\"><max_isometric_force>1</max_isometric_force>"
               "<optimal_fiber_length>0.1</optimal_fiber_length><tendon_slack_length>0.2</tendon_slack_length>"
               "<GeometryPath><PathWrapSet><objects><PathWrap name=\"w\"/></objects></PathWrapSet></GeometryPath>"
               "</Thelen2003Muscle>",
               "bad.osim:11:", "wrapping");
  expect_error("", "<Thelen2003Muscle name=\"m\"><max_isometric_force>1</max_isometric_force>"
               "<optimal_fiber_length>0.1</optimal_fiber_length><tendon_slack_length>0.2</tendon_slack_length>"
               "<GeometryPath><PathPointSet><objects>"
               "<PathPoint name=\"p1\"><socket_parent_frame>/bodyset/b</socket_parent_frame><location>0 0 0</location></PathPoint>"
               "<PathPoint name=\"p2\"><socket_parent_frame>/bodyset/femur</socket_parent_frame><location>0 1 0</location></PathPoint>"
               "</objects></PathPointSet></GeometryPath></Thelen2003Muscle>",
               "bad.osim:11:", "'femur'");
  expect_error("", "<Thelen2003Muscle name=\"m\"><max_isometric_force>lots</max_isometric_force></Thelen2003Muscle>",
               "bad.osim:11:", "not a finite number");
  /* The OpenSim 3 format is refused with what to do. */
  const char *v3 = "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"30000\"><Model/></OpenSimDocument>\n";
  cadin_osim_model *spec = NULL;
  hexi_error_clear(&err);
  assert_int_equal(cadin_osim_read_memory(v3, strlen(v3), "old.osim", &spec, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "OpenSim 4"));
  hexi_error_clear(&err);
  assert_int_equal(cadin_osim_read("/nonexistent/model.osim", &spec, &err), HEXI_EINPUT);
  assert_null(spec);
}


int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gait2392_counts), cmocka_unit_test(fixture_read), cmocka_unit_test(bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
