/* cad_in exoskeleton readers: URDF in the SolidWorks exporter's package layout,
 * the AnyExp4SOLIDWORKS .any subset, hexi's YAML (the bundled example and small
 * files), cable tension CSV, and every bad input giving HEXI_EINPUT with the
 * file (and line) in the message. Files are written by the tests. */
#include "support.h"

#include "cad_in/cad_in.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define PI HEXI_PI
#define TOL 1e-12

/* A tetrahedron as ASCII STL. */
static void write_stl(const char *path) {
  test_write_text(path,
             "solid t\n"
             "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
             "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
             "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
             "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
             "endsolid t\n");
}

/* Write a tetrahedron STL as the scratch file name; returns its base name (the
 * scratch files share one folder, so other scratch files can name it relatively). */
static const char *tmp_stl(const char *name) {
  static char base[256];
  const char *path = test_tmp(name);
  write_stl(path);
  snprintf(base, sizeof base, "%s", strrchr(path, '/') + 1);
  return base;
}

/* Write printf-formatted text as the scratch file name; returns its path. */
static const char *write_tmp(const char *name, const char *fmt, ...) {
  static char path[4200];
  char text[8192];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  snprintf(path, sizeof path, "%s", test_tmp(name));
  test_write_text(path, text);
  return path;
}

static cadin_exo *read_ok(const char *path) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_exo *exo = NULL;
  hexi_status st = cadin_exo_read(path, &exo, &err);
  if (st) fprintf(stderr, "unexpected error: %s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_non_null(exo);
  return exo;
}

/* Reading path must fail with HEXI_EINPUT, the message naming the file and
 * containing each needle (NULL-terminated). */
static void read_fails(const char *path, const char *needle1, const char *needle2) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_exo *exo = (cadin_exo *)&err;
  assert_int_equal(cadin_exo_read(path, &exo, &err), HEXI_EINPUT);
  assert_null(exo);
  const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
  if (!strstr(err.msg, base) || !strstr(err.msg, needle1) || (needle2 && !strstr(err.msg, needle2)))
    fprintf(stderr, "message: %s\n", err.msg);
  assert_non_null(strstr(err.msg, base));
  assert_non_null(strstr(err.msg, needle1));
  if (needle2) assert_non_null(strstr(err.msg, needle2));
}

static int near(double a, double b, double tol) { return fabs(a - b) <= tol; }

/* ---------------------------------------------------------------- URDF */

/* The SolidWorks URDF exporter writes <pkg>/urdf/<pkg>.urdf and
 * <pkg>/meshes/<link>.STL and names meshes package://<pkg>/meshes/<link>.STL. */
static const char *urdf_pkg(void) {
  static char dir[4096];
  snprintf(dir, sizeof dir, "%s", test_tmp("exo_pkg"));
  char sub[4200];
  mkdir(dir, 0755);
  snprintf(sub, sizeof sub, "%s/urdf", dir);
  mkdir(sub, 0755);
  snprintf(sub, sizeof sub, "%s/meshes", dir);
  mkdir(sub, 0755);
  snprintf(sub, sizeof sub, "%s/meshes/base_link.STL", dir);
  write_stl(sub);
  snprintf(sub, sizeof sub, "%s/meshes/shank_link.STL", dir);
  write_stl(sub);
  return dir;
}

static const char *urdf_fmt =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    "<!-- This URDF was automatically created by SolidWorks to URDF Exporter! -->\n"
    "<robot name=\"%s\">\n"
    "  <link name=\"base_link\">\n"
    "    <inertial>\n"
    "      <origin xyz=\"0.01 0.02 -0.1\" rpy=\"0 0 1.5707963267948966\" />\n"
    "      <mass value=\"%s\" />\n"
    "      <inertia ixx=\"%s\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.003\" />\n"
    "    </inertial>\n"
    "    <visual>\n"
    "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\" />\n"
    "      <geometry><mesh filename=\"package://%s/meshes/base_link.STL\" /></geometry>\n"
    "      <material name=\"\"><color rgba=\"0.79 0.82 0.93 1\" /></material>\n"
    "    </visual>\n"
    "    <collision>\n"
    "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\" />\n"
    "      <geometry><mesh filename=\"package://%s/meshes/base_link.STL\" scale=\"0.001 0.001 0.001\"/></geometry>\n"
    "    </collision>\n"
    "  </link>\n"
    "  <link name=\"shank_link\">\n"
    "    <inertial>\n"
    "      <origin xyz=\"0 0 -0.2\" rpy=\"0 0 0\" />\n"
    "      <mass value=\"0.5\" />\n"
    "      <inertia ixx=\"0.001\" ixy=\"0.0001\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.0005\" />\n"
    "    </inertial>\n"
    "    <visual>\n"
    "      <geometry><mesh filename=\"package://%s/meshes/%s\" /></geometry>\n"
    "    </visual>\n"
    "  </link>\n"
    "  <joint name=\"knee_joint\" type=\"%s\">\n"
    "    <origin xyz=\"0 0 -0.42\" rpy=\"0 0 0\" />\n"
    "    <parent link=\"base_link\" />\n"
    "    <child link=\"%s\" />\n"
    "    <axis xyz=\"0 2 0\" />\n"
    "    <limit lower=\"-0.1\" upper=\"2.0\" effort=\"30\" velocity=\"3\" />\n"
    "  </joint>\n"
    "</robot>\n";

/* Write <pkg>/urdf/<name> with the given mass, ixx, shank mesh, joint type and child. */
static const char *write_urdf(const char *name, const char *mass, const char *ixx, const char *mesh, const char *type,
                              const char *child) {
  const char *dir = urdf_pkg();
  const char *pkg = strrchr(dir, '/') + 1;
  static char path[4200];
  char text[8192];
  snprintf(path, sizeof path, "%s/urdf/%s", dir, name);
  snprintf(text, sizeof text, urdf_fmt, pkg, mass, ixx, pkg, pkg, pkg, mesh, type, child);
  test_write_text(path, text);
  return path;
}

static void test_urdf(void **state) {
  const char *path = write_urdf("exo.urdf", "1.2", "0.001", "shank_link.STL", "revolute", "shank_link");
  cadin_exo *exo = read_ok(path);
  assert_string_equal(exo->format, "URDF");
  assert_int_equal(exo->nsegment, 2);
  assert_int_equal(exo->njoint, 1);
  const cadin_exo_segment *b = &exo->segment[0];
  assert_string_equal(b->name, "base_link");
  assert_true(b->mass == 1.2);
  assert_true(near(b->com[0], 0.01, TOL) && near(b->com[1], 0.02, TOL) && near(b->com[2], -0.1, TOL));
  /* Inertial frame turned 90 deg about z: its x axis is the link's y axis, so
   * the link-frame Ixx is the given iyy and Iyy the given ixx. */
  assert_true(near(b->inertia[0], 0.002, TOL) && near(b->inertia[4], 0.001, TOL) && near(b->inertia[8], 0.003, TOL));
  assert_true(near(b->inertia[1], 0.0, TOL));
  assert_int_equal(b->nmesh, 2);
  assert_int_equal(b->mesh[0].collision, 0);
  assert_int_equal(b->mesh[1].collision, 1);
  assert_true(b->mesh[1].scale[2] == 0.001 && b->mesh[0].scale[0] == 1.0);
  assert_non_null(strstr(b->mesh[0].file, "exo_pkg/meshes/base_link.STL"));
  assert_true(test_file_exists(b->mesh[0].file));
  const cadin_exo_segment *s = &exo->segment[1];
  assert_true(near(s->inertia[1], 0.0001, TOL) && near(s->inertia[3], 0.0001, TOL));
  const cadin_exo_joint *j = &exo->joint[0];
  assert_int_equal(j->type, CADIN_JOINT_REVOLUTE);
  assert_int_equal(j->parent_id, 0);
  assert_int_equal(j->child_id, 1);
  assert_true(near(j->origin.p[2], -0.42, TOL));
  assert_true(near(j->axis[0], 0, TOL) && near(j->axis[1], 1, TOL)); /* normalised */
  assert_true(j->has_limits && j->lower == -0.1 && j->upper == 2.0 && j->effort == 30 && j->velocity == 3);
  /* The mesh loads through cadin_mesh_load in the unit the spec says. */
  hexi_mesh *mesh = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  cadin_mesh_options opt = {b->mesh[0].unit, NULL};
  assert_int_equal(cadin_mesh_load(b->mesh[0].file, &opt, &mesh, &err), HEXI_OK);
  assert_int_equal(mesh->ntri, 4);
  hexi_mesh_free(mesh);
  cadin_exo_free(exo);

  /* A continuous joint keeps no limits. */
  exo = read_ok(write_urdf("cont.urdf", "1.2", "0.001", "shank_link.STL", "continuous", "shank_link"));
  assert_int_equal(exo->joint[0].type, CADIN_JOINT_CONTINUOUS);
  assert_int_equal(exo->joint[0].has_limits, 0);
  cadin_exo_free(exo);
}

static void test_urdf_errors(void **state) {
  read_fails(write_urdf("nomesh.urdf", "1.2", "0.001", "thigh_link.STL", "revolute", "shank_link"), "shank_link",
             "thigh_link.STL");
  read_fails(write_urdf("mass.urdf", "0", "0.001", "shank_link.STL", "revolute", "shank_link"), "base_link", "mass");
  read_fails(write_urdf("negmass.urdf", "-1", "0.001", "shank_link.STL", "revolute", "shank_link"), "base_link", "mass");
  read_fails(write_urdf("inertia.urdf", "1.2", "-0.001", "shank_link.STL", "revolute", "shank_link"), "base_link",
             "positive definite");
  read_fails(write_urdf("type.urdf", "1.2", "0.001", "shank_link.STL", "floating", "shank_link"), "urdf:30:", "floating");
  read_fails(write_urdf("dangle.urdf", "1.2", "0.001", "shank_link.STL", "revolute", "foot_link"), "urdf:30:", "foot_link");
  read_fails(write_tmp("bad.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n"), "bad.urdf:", "XML");
  read_fails(write_tmp("notrobot.urdf", "<sdf/>\n"), "<robot>", NULL);
}

/* ---------------------------------------------------------------- AnyExp */

static const char *any_fmt =
    "// AnyExp4SOLIDWORKS output (subset)\n"
    "#include \"SomeLibrary.any\"\n"
    "AnyFolder KneeExo = {\n"
    "  AnyFolder Segments = {\n"
    "    AnySeg ThighShell = {\n"
    "      r0 = {0.1, 0.0, 0.9};\n"
    "      Axes0 = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};\n"
    "      Mass = %s;\n"
    "      Jii = {0.004, 0.005, 0.002};\n"
    "      Jij = {0.0001, 0.0002, 0.0003};\n"
    "      sCoM = {0.05, 0.0, -0.08};\n"
    "      /* nodes for joints and the\n"
    "         cuff */\n"
    "      AnyRefNode KneeNode = {\n"
    "        sRel = {0.0, 0.0, -0.42};\n"
    "        ARel = {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}};\n"
    "        AnyRefNode Sub = { sRel = {0, 0, 0.1}; };\n"
    "        AnyDrawSTL DrwSTL = {\n"
    "          FileName = \"%s\";\n"
    "          ScaleXYZ = {0.001, 0.001, 0.001};\n"
    "          RGB = {0.6, 0.6, 0.6};\n"
    "        };\n"
    "      };\n"
    "      AnyDrawSTL DrwSTL = { FileName = \"Thigh.stl\"; ScaleXYZ = {1/1000, 0.001, 2*0.0005}; };\n"
    "    };\n"
    "    AnySeg ShankShell = {\n"
    "      r0 = {0.1, 0.0, 0.48};\n"
    "      Axes0 = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};\n"
    "      Mass = 0.6;\n"
    "      Jii = {0.002, 0.002, 0.001};\n"
    "      Jij = {0, 0, 0};\n"
    "      JaboutCoMOnOff = On;\n"
    "      sCoM = {0.0, 0.0, -0.1};\n"
    "    };\n"
    "  };\n"
    "  AnyFolder Joints = {\n"
    "    AnyRevoluteJoint Knee = {\n"
    "      Axis = z;\n"
    "      AnyRefFrame &ref1 = ..Segments.ThighShell.KneeNode;\n"
    "      AnyRefFrame &ref2 = ..Segments.ShankShell;\n"
    "    };\n"
    "  };\n"
    "  AnyVar unused = 3;\n"
    "};\n";

static const char *write_any(const char *name, const char *mass, const char *stl) {
  return write_tmp(name, any_fmt, mass, stl);
}

static void test_any(void **state) {
  /* FileName relative to the .any: the scratch files share a folder. */
  const char *base = tmp_stl("Knee.stl");
  char thigh[4200];
  snprintf(thigh, sizeof thigh, "%s", test_tmp("Knee.stl"));
  snprintf(strrchr(thigh, '/') + 1, 64, "Thigh.stl");
  write_stl(thigh);
  cadin_exo *exo = read_ok(write_any("exo.any", "0.5 * 2", base));
  assert_string_equal(exo->format, "AnyExp");
  assert_int_equal(exo->nsegment, 2);
  assert_int_equal(exo->njoint, 0);
  const cadin_exo_segment *t = &exo->segment[0];
  assert_string_equal(t->name, "ThighShell");
  assert_true(t->has_pose0);
  assert_true(near(t->pose0.p[2], 0.9, TOL) && near(t->pose0.R[1], -1, TOL) && near(t->pose0.R[3], 1, TOL));
  assert_true(near(t->mass, 1.0, TOL));
  assert_true(near(t->inertia[0], 0.004, TOL) && near(t->inertia[4], 0.005, TOL) && near(t->inertia[8], 0.002, TOL));
  assert_true(near(t->inertia[1], 0.0001, TOL) && near(t->inertia[6], 0.0002, TOL) && near(t->inertia[5], 0.0003, TOL));
  assert_true(near(t->com[0], 0.05, TOL) && near(t->com[2], -0.08, TOL));
  /* Frames: Sub (inside KneeNode) first, then KneeNode. Sub's sRel (0,0,0.1)
   * is turned by KneeNode's ARel, which maps (0,0,1) to (0,-1,0). */
  assert_int_equal(exo->nframe, 2);
  assert_string_equal(exo->frame[0].name, "ThighShell.KneeNode.Sub");
  assert_string_equal(exo->frame[1].name, "ThighShell.KneeNode");
  assert_string_equal(exo->frame[1].segment, "ThighShell");
  assert_true(near(exo->frame[1].pose.p[2], -0.42, TOL) && near(exo->frame[1].pose.R[5], -1, TOL));
  const double *sp = exo->frame[0].pose.p;
  assert_true(near(sp[0], 0, TOL) && near(sp[1], -0.1, TOL) && near(sp[2], -0.42, TOL));
  /* Meshes: the one in KneeNode sits at the node's pose; ScaleXYZ in metres per STL unit. */
  assert_int_equal(t->nmesh, 2);
  assert_true(near(t->mesh[0].pose.p[2], -0.42, TOL) && near(t->mesh[0].pose.R[7], 1, TOL));
  assert_true(near(t->mesh[0].scale[0], 0.001, TOL));
  assert_true(near(t->mesh[1].scale[0], 0.001, TOL) && near(t->mesh[1].scale[2], 0.001, TOL));
  assert_true(near(t->mesh[1].pose.p[2], 0, TOL));
  assert_string_equal(t->mesh[0].unit, "m");
  /* JaboutCoMOnOff = On: the inertia is about the mass centre already. */
  const cadin_exo_segment *s = &exo->segment[1];
  assert_true(near(s->inertia[0], 0.002, TOL) && near(s->inertia[8], 0.001, TOL));
  cadin_exo_free(exo);
}

static void test_any_shift(void **state) {
  /* JaboutCoMOnOff = Off: the inertia is about the segment origin and is moved
   * to the mass centre by I_com = I_o - m (|r|^2 E - r r^T), r = (0, 0, 0.1). */
  const char *path = test_tmp("shift.any");
  test_write_text(path,
             "AnySeg S = { Mass = 2; sCoM = {0, 0, .1}; JaboutCoMOnOff = Off;\n"
             "  Jii = {0.03, 0.03, 0.01}; Jij = {0, 0, 0}; };\n");
  cadin_exo *exo = read_ok(path);
  const cadin_exo_segment *s = &exo->segment[0];
  assert_true(near(s->inertia[0], 0.03 - 2 * 0.01, 1e-15));
  assert_true(near(s->inertia[4], 0.03 - 2 * 0.01, 1e-15));
  assert_true(near(s->inertia[8], 0.01, 1e-15));
  assert_int_equal(s->has_pose0, 0);
  cadin_exo_free(exo);
}

static void test_any_errors(void **state) {
  const char *base = tmp_stl("Knee.stl");
  read_fails(write_any("func.any", "Mass0(1)", base), "func.any:8:", "Mass0");
  read_fails(write_any("nostl.any", "1", "Missing.stl"), "Missing.stl", "ThighShell");
  read_fails(write_any("mass.any", "-1", base), "ThighShell", "mass");
  read_fails(write_tmp("open.any", "AnySeg S = {\n  Mass = 1;\n"), "open.any", "'}'");
  read_fails(write_tmp("extra.any", "AnySeg S = { Mass = 1; Jii = {1, 1, 1}; };\n};\n"), "extra.any:2:", "'}'");
  read_fails(write_tmp("vec.any", "AnySeg S = {\n Mass = 1;\n Jii = {1, 1};\n};\n"), "vec.any:3:", "Jii");
  read_fails(write_tmp("axes.any", "AnySeg S = {\n Mass = 1; Jii = {1, 1, 1};\n Axes0 = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};\n};\n"),
             "axes.any:1:", "Axes0");
  read_fails(write_tmp("arel.any", "AnySeg S = { Mass = 1; Jii = {1, 1, 1};\n AnyRefNode N = { ARel = {{2, 0, 0}, {0, 1, 0}, {0, 0, 1}}; };\n};\n"),
             "arel.any:2:", "ARel");
  read_fails(write_tmp("pd.any", "AnySeg S = { Mass = 1; Jii = {1, 1, 1}; Jij = {2, 0, 0}; };\n"), "pd.any:1:", "positive definite");
}

/* ---------------------------------------------------------------- YAML */

static void test_yaml_example(void **state) {
  cadin_exo *exo = read_ok(HEXI_DATA_DIR "/examples/exo/knee_exo.yaml");
  assert_string_equal(exo->format, "YAML");
  assert_string_equal(exo->name, "knee_exo_example");
  assert_int_equal(exo->nsegment, 3);
  assert_int_equal(exo->njoint, 2);
  assert_int_equal(exo->nframe, 3);
  assert_int_equal(exo->ncable, 2);
  const cadin_exo_segment *t = &exo->segment[0];
  assert_true(near(t->mass, 0.9, TOL) && near(t->com[0], 0.060, TOL) && near(t->com[2], -0.080, TOL));
  assert_true(near(t->inertia[2], 2.0e-4, TOL) && near(t->inertia[6], 2.0e-4, TOL));
  assert_int_equal(t->nmesh, 1);
  assert_string_equal(t->mesh[0].unit, "mm");
  assert_true(test_file_exists(t->mesh[0].file));
  const cadin_exo_joint *knee = &exo->joint[0], *rail = &exo->joint[1];
  assert_int_equal(knee->type, CADIN_JOINT_REVOLUTE);
  assert_true(near(knee->origin.p[2], -0.42, TOL));
  assert_true(near(knee->lower, -5 * PI / 180, TOL) && near(knee->upper, 120 * PI / 180, TOL));
  assert_int_equal(rail->type, CADIN_JOINT_PRISMATIC);
  assert_true(rail->locked);
  assert_true(near(rail->value, 0.025, TOL) && near(rail->upper, 0.060, TOL));
  assert_int_equal(rail->parent_id, 1);
  assert_int_equal(rail->child_id, 2);
  assert_true(near(rail->axis[2], -1, TOL));
  assert_int_equal(exo->frame[2].segment_id, 0);
  const cadin_exo_cable *c = &exo->cable[0];
  assert_int_equal(c->npoint, 3);
  assert_int_equal(c->point_segment_id[0], 0);
  assert_int_equal(c->point_segment_id[2], 2);
  assert_true(near(c->point[3 * 1 + 2], -0.4, TOL));
  assert_int_equal(c->nsample, 6);
  assert_true(c->force[2] == 60 && c->time[5] == 1.0);
  assert_int_equal(exo->cable[1].nsample, 0);
  assert_true(exo->cable[1].tension == 30);
  /* The thigh shell's mesh loads in the unit the description gives: the bundled
   * thigh cuff is 160 mm long along z (data/examples/README.md). */
  hexi_mesh *mesh = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  cadin_mesh_options opt = {t->mesh[0].unit, NULL};
  assert_int_equal(cadin_mesh_load(t->mesh[0].file, &opt, &mesh, &err), HEXI_OK);
  double lo[3], hi[3];
  hexi_mesh_bounds(mesh, lo, hi);
  assert_true(near(hi[2] - lo[2], 0.160, 1e-9));
  hexi_mesh_free(mesh);
  cadin_exo_free(exo);
}

/* A minimal valid description; the error tests change one part of it. */
static const char *yaml_fmt =
    "name: t\n"
    "segments:\n"
    "  - name: a\n"
    "    mass: %s\n"
    "    inertia: {ixx: 0.01, iyy: 0.01, izz: %s}\n"
    "  - name: b\n"
    "    mass: 1\n"
    "    inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}\n"
    "    meshes:\n"
    "      - {file: %s, unit: mm}\n"
    "joints:\n"
    "  - {name: j, type: %s, parent: a, child: %s, axis: [0, 0, 1], limits: [-10, 10], locked: true, value: %s}\n"
    "cables:\n"
    "  - name: c\n"
    "    points:\n"
    "      - {segment: a, at: [0, 0, 0]}\n"
    "      - {segment: %s, at: [0, 0, 0.1]}\n"
    "    %s\n";

static const char *write_yaml(const char *name, const char *mass, const char *izz, const char *mesh, const char *type,
                              const char *child, const char *value, const char *cable_end, const char *tension) {
  return write_tmp(name, yaml_fmt, mass, izz, mesh, type, child, value, cable_end, tension);
}

static void test_yaml_errors(void **state) {
  const char *mesh = tmp_stl("tet.stl");
  cadin_exo *exo = read_ok(write_yaml("ok.yaml", "1", "0.01", mesh, "revolute", "b", "5", "b", "tension: 10"));
  assert_true(near(exo->joint[0].value, 5 * PI / 180, TOL));
  cadin_exo_free(exo);
  read_fails(write_yaml("mass.yaml", "0", "0.01", mesh, "revolute", "b", "5", "b", "tension: 10"), "mass.yaml:3:", "'a'");
  read_fails(write_yaml("pd.yaml", "1", "-0.01", mesh, "revolute", "b", "5", "b", "tension: 10"), "pd.yaml:3:",
             "positive definite");
  read_fails(write_yaml("tri.yaml", "1", "0.03", mesh, "revolute", "b", "5", "b", "tension: 10"), "tri.yaml:3:",
             "segment 'a': principal moments of inertia 0.01, 0.01, 0.03 kg*m^2 break the triangle inequality");
  /* one YAML document, not none */
  read_fails(write_tmp("twodoc.yaml", "name: t\nsegments: []\n---\nname: u\n"), "twodoc.yaml:3:",
             "a second YAML document starts here");
  read_fails(write_tmp("emptyexo.yaml", "# to do\n"), "emptyexo.yaml: empty: no YAML keys", NULL);
  /* a flat plate (0.02 = 0.01 + 0.01) is fine */
  cadin_exo_free(read_ok(write_yaml("plate.yaml", "1", "0.02", mesh, "revolute", "b", "5", "b", "tension: 10")));
  read_fails(write_yaml("mesh.yaml", "1", "0.01", "nothere.stl", "revolute", "b", "5", "b", "tension: 10"), "mesh.yaml:10:",
             "nothere.stl");
  read_fails(write_yaml("type.yaml", "1", "0.01", mesh, "ball", "b", "5", "b", "tension: 10"), "type.yaml:12:", "ball");
  read_fails(write_yaml("child.yaml", "1", "0.01", mesh, "revolute", "z", "5", "b", "tension: 10"), "child.yaml:12:", "'z'");
  read_fails(write_yaml("value.yaml", "1", "0.01", mesh, "revolute", "b", "20", "b", "tension: 10"), "value.yaml:12:",
             "outside its limits");
  read_fails(write_yaml("cable.yaml", "1", "0.01", mesh, "revolute", "b", "5", "a", "tension: 10"), "cable.yaml:14:",
             "two segments");
  read_fails(write_yaml("neg.yaml", "1", "0.01", mesh, "revolute", "b", "5", "b", "tension: -3"), "neg.yaml:14:", "pull");
  read_fails(write_yaml("key.yaml", "1", "0.01", mesh, "revolute", "b", "5", "b", "tensoin: 10"), "key.yaml:18:",
             "tensoin");
  read_fails(write_yaml("both.yaml", "1", "0.01", mesh, "revolute", "b", "5", "b", "tension: 1\n    tension_file: x.csv"),
             "both.yaml:14:", "exactly one");
  /* Two joints each other's parent: a closed loop, named at the exoskeleton file's line (it was blamed on
   * the human model's). */
  read_fails(write_tmp("loop.yaml",
                       "name: loop\nsegments:\n"
                       "  - {name: a, mass: 1, com: [0, 0, 0], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}\n"
                       "  - {name: b, mass: 1, com: [0, 0, 0], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}\n"
                       "joints:\n"
                       "  - {name: j1, type: revolute, parent: a, child: b, axis: [0, 1, 0]}\n"
                       "  - {name: j2, type: revolute, parent: b, child: a, axis: [0, 1, 0]}\n"),
             "loop.yaml:6:", "joint 'j1' is in a closed loop of joints");
  /* Two joints with the same child: not a tree. */
  read_fails(write_tmp("tree.yaml",
                       "segments:\n"
                       "  - {name: a, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 1}}\n"
                       "  - {name: b, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 1}}\n"
                       "  - {name: c, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 1}}\n"
                       "joints:\n"
                       "  - {name: j1, type: fixed, parent: a, child: c}\n"
                       "  - {name: j2, type: fixed, parent: b, child: c}\n"),
             "tree.yaml:7:", "tree");
  /* Degrees in rpy, length_unit in xyz. */
  exo = read_ok(write_tmp("rpy.yaml", "length_unit: cm\nsegments:\n  - {name: a, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 1}}\n"
                                      "frames:\n  - {name: f, segment: a, origin: {xyz: [1, 2, 3], rpy: [0, 0, 90]}}\n"));
  const cadin_exo_frame *f = &exo->frame[0];
  assert_true(near(f->pose.p[0], 0.01, TOL) && near(f->pose.p[2], 0.03, TOL));
  assert_true(near(f->pose.R[0], 0, TOL) && near(f->pose.R[1], -1, TOL) && near(f->pose.R[3], 1, TOL));
  cadin_exo_free(exo);
  /* Tension files: missing, bad header, negative, not increasing, one row. */
  read_fails(write_yaml("csv0.yaml", "1", "0.01", mesh, "revolute", "b", "5", "b", "tension_file: none.csv"), "csv0.yaml:18:",
             "none.csv");
  const char *csv = test_tmp("t.csv");
  const char *csvbase = strrchr(csv, '/') + 1;
  char line[600];
  snprintf(line, sizeof line, "tension_file: %s", csvbase);
  const char *ypath = write_yaml("csv.yaml", "1", "0.01", mesh, "revolute", "b", "5", "b", line);
  test_write_text(csv, "t,f\n0,1\n1,2\n");
  read_fails(ypath, "t.csv:1:", "time,force");
  test_write_text(csv, "time,force\n0,1\n1,-2\n");
  read_fails(ypath, "t.csv:3:", "negative");
  test_write_text(csv, "time,force\n0,1\n0,2\n");
  read_fails(ypath, "t.csv:3:", "increase");
  test_write_text(csv, "time,force\n0,1\n");
  read_fails(ypath, "t.csv", "at least 2");
  test_write_text(csv, "time,force\n0,1\n1,nan\n");
  read_fails(ypath, "t.csv:3:", "finite");
  test_write_text(csv, "time,force\n0,1\n0.5,3\n1,2\n");
  exo = read_ok(ypath);
  assert_int_equal(exo->cable[0].nsample, 3);
  cadin_exo_free(exo);
  /* Not YAML; unknown extension; missing file. */
  read_fails(write_tmp("bad.yaml", "segments:\n  - name: [a\n"), "bad.yaml", "YAML");
  read_fails(write_tmp("exo.sdf", "x\n"), "exo.sdf", ".urdf");
  read_fails(test_tmp("absent.yaml"), "absent.yaml", "not found");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_urdf),         cmocka_unit_test(test_urdf_errors),  cmocka_unit_test(test_any),
      cmocka_unit_test(test_any_shift),    cmocka_unit_test(test_any_errors),   cmocka_unit_test(test_yaml_example),
      cmocka_unit_test(test_yaml_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
