/* The exoskeleton in the model (body_exo_*): bodies, root joints and coordinates added to an
 * OpenSim specification; a weld attachment fitted exactly; the bundled knee exoskeleton on
 * gait2392 following knee flexion; a misalignment offset moving the exoskeleton by exactly the
 * offset; inverse dynamics of a standing human carrying the exoskeleton (vertical load = total
 * weight, attachment reactions = the exoskeleton's weight); cable loads internal and following
 * their tension series; bad input. Fixtures are written by the tests. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "body/body.h"

#define DEG HEXI_DEG
#define EXACT_M 1e-9      /* m: an attachment the exoskeleton can meet exactly */
#define EXACT_RAD 1e-9    /* rad */
#define MG_RTOL 1e-9      /* relative: vertical load against the total weight */
#define NE_TOL 1e-8       /* N or N m: ||C f - d|| of inverse dynamics */
#define LOAD_TOL 1e-9     /* N or N m: sums of internal cable loads */
#define KNEE_TOL (3 * DEG) /* rad: exoskeleton knee against the human knee angle up to 90 deg of flexion */
#define JUMP_ITER_MAX 12  /* Gauss–Newton iterations to recover from a 1.5 rad jump (exact fit) */
#define KNEE_MISFIT_MAX 0.01 /* m: gait2392's knee translations leave less than this */

/* One link on a pin about z at 1 m above the ground origin, gravity -y. */
static const char *LINK =
    "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
    "<OpenSimDocument Version=\"40000\"><Model name=\"link\"><gravity>0 -9.81 0</gravity>\n"
    "<BodySet name=\"bodyset\"><objects>\n"
    "<Body name=\"link1\"><mass>2</mass><mass_center>0.25 0 0</mass_center><inertia>0.01 0.05 0.05 0 0 0</inertia></Body>\n"
    "</objects></BodySet>\n"
    "<JointSet name=\"jointset\"><objects>\n"
    "<PinJoint name=\"shoulder\"><socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>/bodyset/link1</socket_child_frame>\n"
    "<coordinates><Coordinate name=\"q1\"><default_value>0</default_value><range>-3 3</range></Coordinate></coordinates>\n"
    "<frames><PhysicalOffsetFrame name=\"ground_offset\"><socket_parent>/ground</socket_parent><translation>0 1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></PinJoint>\n"
    "</objects></JointSet>\n"
    "</Model></OpenSimDocument>\n";

/* An exoskeleton of two parts: cuff (root, posed) - hinge - brace - locked rail - pad, with a strap
 * fixed to the brace, and a separate belt (a second root, posed); three frames,
 * a cable with a tension series and one with a constant tension. @CUFF@ and @HINGE@ stand for the
 * cuff's and the hinge's names, @CSV@ for the tension file. */
static const char *EXO_YAML =
    "name: test_exo\n"
    "segments:\n"
    "  - name: @CUFF@\n"
    "    mass: 0.8\n"
    "    com: [0.02, 0.01, -0.05]\n"
    "    inertia: {ixx: 3.0e-3, iyy: 2.5e-3, izz: 1.0e-3, ixy: 1.0e-4, ixz: -2.0e-4, iyz: 5.0e-5}\n"
    "    pose: {xyz: [0.1, 0.9, 0.05], rpy: [10, -20, 30]}\n"
    "  - name: brace\n"
    "    mass: 0.5\n"
    "    com: [0, 0, -0.1]\n"
    "    inertia: {ixx: 1.0e-3, iyy: 1.0e-3, izz: 2.0e-4}\n"
    "  - name: pad\n"
    "    mass: 0.3\n"
    "    com: [0.01, 0, -0.02]\n"
    "    inertia: {ixx: 4.0e-4, iyy: 5.0e-4, izz: 3.0e-4}\n"
    "  - name: strap\n"
    "    mass: 0.1\n"
    "    inertia: {ixx: 1.0e-4, iyy: 1.0e-4, izz: 1.0e-4}\n"
    "  - name: belt\n"
    "    mass: 0.7\n"
    "    com: [0, 0.05, 0]\n"
    "    inertia: {ixx: 5.0e-3, iyy: 6.0e-3, izz: 4.0e-3}\n"
    "    pose: {xyz: [-0.1, 1.1, 0.2], rpy: [90, 0, -40]}\n"
    "joints:\n"
    "  - {name: @HINGE@, type: revolute, parent: @CUFF@, child: brace, origin: {xyz: [0, 0, -0.3], rpy: [0, 0, 15]},\n"
    "     axis: [0, 1, 0], limits: [-10, 120]}\n"
    "  - {name: rail, type: prismatic, parent: brace, child: pad, origin: {xyz: [0, 0, -0.1]}, axis: [0, 0, -1],\n"
    "     limits: [0, 0.05], locked: true, value: 0.02}\n"
    "  - {name: strap_fix, type: fixed, parent: brace, child: strap, origin: {xyz: [0.03, 0, -0.2], rpy: [0, 90, 0]}}\n"
    "frames:\n"
    "  - {name: cuff_frame, segment: @CUFF@, origin: {xyz: [0.05, 0.02, -0.1], rpy: [5, 10, -15]}}\n"
    "  - {name: pad_frame, segment: pad, origin: {xyz: [0.04, 0, -0.03]}}\n"
    "  - {name: belt_frame, segment: belt, origin: {xyz: [0.1, 0, 0.02], rpy: [0, 0, 20]}}\n"
    "cables:\n"
    "  - name: assist\n"
    "    points:\n"
    "      - {segment: @CUFF@, at: [0.06, 0, -0.1]}\n"
    "      - {segment: @CUFF@, at: [0.07, 0.01, -0.28]}\n"
    "      - {segment: pad, at: [0.05, 0, -0.02]}\n"
    "    tension_file: @CSV@\n"
    "  - name: spring\n"
    "    points:\n"
    "      - {segment: @CUFF@, at: [-0.02, 0, -0.15]}\n"
    "      - {segment: brace, at: [-0.02, 0, -0.05]}\n"
    "    tension: 30\n";

static const char *TENSION_CSV = "time,force\n0.0,0\n0.2,20\n0.4,60\n0.6,60\n";

static const double IDENTITY[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

/* Write the test exoskeleton (segment "cuff", joint "hinge" unless renamed) and read it. */
static cadin_exo *test_exo(const char *cuff, const char *hinge) {
  const char *csv = test_tmp("tension.csv");
  test_write_text(csv, TENSION_CSV);
  char text[8192], path[4200];
  size_t n = 0;
  for (const char *s = EXO_YAML; *s && n + CADIN_LABEL_MAX < sizeof text;) {
    const char *with = NULL;
    size_t skip = 0;
    if (!strncmp(s, "@CUFF@", 6)) with = cuff, skip = 6;
    else if (!strncmp(s, "@HINGE@", 7)) with = hinge, skip = 7;
    else if (!strncmp(s, "@CSV@", 5)) with = strrchr(csv, '/') + 1, skip = 5;
    if (with) {
      n += (size_t)snprintf(text + n, sizeof text - n, "%s", with);
      s += skip;
    } else {
      text[n++] = *s++;
    }
  }
  text[n] = 0;
  snprintf(path, sizeof path, "%s", test_tmp("exo.yaml"));
  test_write_text(path, text);
  hexi_error err;
  hexi_error_clear(&err);
  cadin_exo *exo = NULL;
  if (cadin_exo_read(path, &exo, &err)) fail_msg("%s", err.msg);
  return exo;
}

static cadin_osim_model *read_spec(const char *path, const char *text) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *spec = NULL;
  hexi_status st = text ? cadin_osim_read_memory(text, strlen(text), path, &spec, &err) : cadin_osim_read(path, &spec, &err);
  if (st) fail_msg("%s", err.msg);
  return spec;
}

/* Human model plus exoskeleton, compiled. */
typedef struct rig {
  cadin_exo *exo;
  body_model *m;
  body_exo *x;
  body_exo_data *data;  /* the placement's state */
  body_kin *kin;
  body_dyn *dyn;
  double *q;
} rig;

static body_model *combined(const char *path, const char *text, const cadin_exo *exo) {
  cadin_osim_model *spec = read_spec(path, text);
  hexi_error err;
  hexi_error_clear(&err);
  body_model *m = NULL;
  hexi_status st = body_exo_add(spec, exo, &err);
  if (!st) st = body_model_compile(spec, &m, &err);
  cadin_osim_free(spec);
  if (st) fail_msg("%s", err.msg);
  return m;
}

static void rig_open(rig *r, const char *path, const char *text, cadin_exo *exo, int nattach,
                     const cadin_exo_attach *attach) {
  memset(r, 0, sizeof *r);
  r->exo = exo;
  r->m = combined(path, text, exo);
  hexi_error err;
  hexi_error_clear(&err);
  if (body_exo_create(r->m, exo, nattach, attach, "study.yaml", &r->x, &err)) fail_msg("%s", err.msg);
  r->data = body_exo_data_create(r->x);
  r->kin = body_kin_create(r->m);
  r->dyn = body_dyn_create(r->m);
  r->q = calloc((size_t)r->m->ncoord, sizeof *r->q);
  assert_true(r->data && r->kin && r->dyn && r->q);
  body_model_default_q(r->m, r->q);
}

static void rig_close(rig *r) {
  free(r->q);
  body_dyn_destroy(r->dyn);
  body_kin_destroy(r->kin);
  body_exo_data_destroy(r->data);
  body_exo_destroy(r->x);
  body_model_destroy(r->m);
  cadin_exo_free(r->exo);
}

static void place(rig *r, body_exo_fit *fit) {
  hexi_error err;
  hexi_error_clear(&err);
  if (body_exo_place(r->x, r->data, NULL, r->q, r->kin, fit, &err)) fail_msg("%s", err.msg);
}

/* A weld attachment of exoskeleton frame to body at pose (p, R). */
static cadin_exo_attach weld(const char *name, const char *frame, const char *body, const double p[3],
                             const double R[9]) {
  cadin_exo_attach a;
  memset(&a, 0, sizeof a);
  snprintf(a.name, sizeof a.name, "%s", name);
  snprintf(a.frame, sizeof a.frame, "%s", frame);
  snprintf(a.body, sizeof a.body, "%s", body);
  hexi_v3_copy(a.pose.p, p);
  memcpy(a.pose.R, R, sizeof a.pose.R);
  memcpy(a.offset.R, IDENTITY, sizeof a.offset.R);
  for (int d = 0; d < 6; d++) a.constrain[d] = 1;
  a.line = 7;
  return a;
}

static int coord_id(const body_model *m, const char *name) {
  int c = body_model_coord(m, name);
  if (c < 0) fail_msg("no coordinate '%s'", name);
  return c;
}

/* Frame f (p, R local to body b) in ground. */
static void frame_ground(const body_kin *k, int b, const double p[3], const double R[9], double pg[3], double Rg[9]) {
  const double *Rb = k->body_R + 9 * b;
  for (int i = 0; i < 3; i++) {
    pg[i] = k->body_p[3 * b + i];
    for (int j = 0; j < 3; j++) {
      pg[i] += Rb[3 * i + j] * p[j];
      double s = 0;
      for (int l = 0; l < 3; l++) s += Rb[3 * i + l] * R[3 * l + j];
      Rg[3 * i + j] = s;
    }
  }
}

/* ---------------------------------------------------------------- tests */

static void adds_bodies_joints_coordinates(void **state) {
  (void)state;
  cadin_osim_model *spec = read_spec("link.osim", LINK);
  int nb0 = spec->nbody, nj0 = spec->njoint, nc0 = spec->ncoordinate;
  cadin_exo *exo = test_exo("cuff", "hinge");
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_exo_add(spec, exo, &err), HEXI_OK);
  assert_int_equal(spec->nbody, nb0 + 5);
  assert_int_equal(spec->njoint, nj0 + 5);       /* cuff_root, belt_root, hinge, rail, strap_fix */
  assert_int_equal(spec->ncoordinate, nc0 + 14); /* six per root, hinge, rail; none for the fixed strap */
  body_model *m = NULL;
  assert_int_equal(body_model_compile(spec, &m, &err), HEXI_OK);
  cadin_osim_free(spec);
  static const char *const names[] = {"cuff_tx", "cuff_ty", "cuff_tz", "cuff_rx", "cuff_ry", "cuff_rz", "belt_tx",
                                      "belt_ty", "belt_tz", "belt_rx", "belt_ry", "belt_rz", "hinge", "rail"};
  for (int i = 0; i < 14; i++) assert_true(body_model_coord(m, names[i]) >= 0);
  assert_int_equal(m->joint_parent[body_model_joint(m, "cuff_root")], BODY_GROUND);
  assert_int_equal(m->joint_parent[body_model_joint(m, "belt_root")], BODY_GROUND);
  assert_int_equal(m->joint_child[body_model_joint(m, "strap_fix")], body_model_body(m, "strap"));
  assert_int_equal(body_model_coord(m, "strap_fix"), -1);
  int rail = coord_id(m, "rail"), hinge = coord_id(m, "hinge");
  assert_int_equal(m->coord_locked[rail], 1);
  assert_close(m->coord_default[rail], 0.02, 1e-15);
  assert_int_equal(m->coord_motion[rail], CADIN_OSIM_TRANSLATIONAL);
  assert_int_equal(m->coord_motion[hinge], CADIN_OSIM_ROTATIONAL);
  assert_close(m->coord_range[2 * hinge], -10 * DEG, 1e-12);
  assert_close(m->coord_range[2 * hinge + 1], 120 * DEG, 1e-12);
  assert_close(body_model_total_mass(m), 2.0 + 0.8 + 0.5 + 0.3 + 0.1 + 0.7, 1e-12);
  /* mass properties: the segment's inertia tensor about its mass centre, as given */
  int cuff = body_model_body(m, "cuff");
  for (int i = 0; i < 9; i++) assert_close(m->body_inertia[9 * cuff + i], exo->segment[0].inertia[i], 1e-15);
  for (int i = 0; i < 3; i++) assert_close(m->body_com[3 * cuff + i], exo->segment[0].com[i], 1e-15);
  /* at zero root coordinates each segment sits at its pose0 and the joints at their values */
  body_kin *k = body_kin_create(m);
  double *q = calloc((size_t)m->ncoord, sizeof *q);
  body_model_default_q(m, q);
  assert_int_equal(body_kinematics(m, q, k, &err), HEXI_OK);
  int belt = body_model_body(m, "belt");
  for (int i = 0; i < 3; i++) assert_close(k->body_p[3 * cuff + i], exo->segment[0].pose0.p[i], 1e-12);
  for (int i = 0; i < 9; i++) assert_close(k->body_R[9 * cuff + i], exo->segment[0].pose0.R[i], 1e-12);
  for (int i = 0; i < 3; i++) assert_close(k->body_p[3 * belt + i], exo->segment[4].pose0.p[i], 1e-12);
  for (int i = 0; i < 9; i++) assert_close(k->body_R[9 * belt + i], exo->segment[4].pose0.R[i], 1e-12);
  /* pad = cuff * hinge origin * brace-to-pad origin * 0.02 m along -z */
  const cadin_pose *P = &exo->segment[0].pose0, *H = &exo->joint[0].origin;
  double x[3] = {0, 0, -0.1 - 0.02}, y[3], z[3];
  for (int i = 0; i < 3; i++) y[i] = H->p[i] + H->R[3 * i] * x[0] + H->R[3 * i + 1] * x[1] + H->R[3 * i + 2] * x[2];
  for (int i = 0; i < 3; i++) z[i] = P->p[i] + P->R[3 * i] * y[0] + P->R[3 * i + 1] * y[1] + P->R[3 * i + 2] * y[2];
  int pad = body_model_body(m, "pad");
  for (int i = 0; i < 3; i++) assert_close(k->body_p[3 * pad + i], z[i], 1e-12);
  /* the strap's orientation (its fixed joint turned 90 deg about y: Euler angles at gimbal lock) */
  const double *S = exo->joint[2].origin.R;
  double PH[9], PHS[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      PH[3 * i + j] = 0;
      for (int l = 0; l < 3; l++) PH[3 * i + j] += P->R[3 * i + l] * H->R[3 * l + j];
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      PHS[3 * i + j] = 0;
      for (int l = 0; l < 3; l++) PHS[3 * i + j] += PH[3 * i + l] * S[3 * l + j];
    }
  int strap = body_model_body(m, "strap");
  for (int i = 0; i < 9; i++) assert_close(k->body_R[9 * strap + i], PHS[i], 1e-12);
  /* the compiled exoskeleton: roots first, fitted = unlocked */
  cadin_exo_attach a = weld("cuff_on_link", "cuff_frame", "link1", (double[3]){0.2, 0.05, 0}, IDENTITY);
  body_exo *xo = NULL;
  assert_int_equal(body_exo_create(m, exo, 1, &a, "study.yaml", &xo, &err), HEXI_OK);
  assert_int_equal(xo->ncoord, 14);
  assert_int_equal(xo->coord[0], coord_id(m, "cuff_tx"));
  assert_int_equal(xo->coord[5], coord_id(m, "cuff_rz"));
  assert_int_equal(xo->coord[6], coord_id(m, "belt_tx"));
  assert_int_equal(xo->coord[12], coord_id(m, "hinge"));
  assert_int_equal(xo->nsegment, 5);
  assert_int_equal(xo->segment_body[4], belt);
  assert_int_equal(xo->fitted[rail], 0);
  assert_int_equal(xo->fitted[hinge], 1);
  assert_int_equal(xo->fitted[coord_id(m, "q1")], 0);
  assert_int_equal(xo->nextra, 6);
  assert_string_equal(xo->extra[0].name, "cuff_on_link_tx");
  assert_string_equal(xo->extra[5].name, "cuff_on_link_rz");
  assert_int_equal(xo->extra[0].body_a, cuff);
  assert_int_equal(xo->extra[0].body_b, body_model_body(m, "link1"));
  assert_int_equal(xo->nload, 5);
  free(q);
  body_kin_destroy(k);
  body_exo_destroy(xo);
  body_model_destroy(m);
  cadin_exo_free(exo);
}

/* Rotation about the unit axis u by angle. */
static void axis_rot(const double u[3], double angle, double R[9]) {
  double c = cos(angle), s = sin(angle), t = 1 - c;
  double M[9] = {t * u[0] * u[0] + c,        t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1],
                 t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c,        t * u[1] * u[2] - s * u[0],
                 t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c};
  memcpy(R, M, sizeof M);
}

/* E of attachment a (frame f of the exoskeleton) and its target T in ground. */
static void attach_poses(const rig *r, const cadin_exo_attach *a, int f, double pE[3], double RE[9], double pT[3],
                         double RT[9]) {
  const cadin_exo_frame *fr = &r->exo->frame[f];
  frame_ground(r->kin, body_model_body(r->m, fr->segment), fr->pose.p, fr->pose.R, pE, RE);
  int h = strcmp(a->body, "ground") ? body_model_body(r->m, a->body) : BODY_GROUND;
  frame_ground(r->kin, h, a->pose.p, a->pose.R, pT, RT);
}

static void weld_fits_exactly(void **state) {
  (void)state;
  double u[3] = {0.3, -0.5, 0.8}, v[3] = {-0.2, 0.1, 0.9}, R[9], Rb[9];
  hexi_v3_normalize(u);
  hexi_v3_normalize(v);
  axis_rot(u, 2.2, R);
  axis_rot(v, -0.7, Rb);
  cadin_exo_attach a[2] = {weld("cuff_on_link", "cuff_frame", "link1", (double[3]){0.2, 0.05, -0.03}, R),
                           weld("belt_on_ground", "belt_frame", "ground", (double[3]){0.3, 1.2, -0.4}, Rb)};
  rig r;
  rig_open(&r, "link.osim", LINK, test_exo("cuff", "hinge"), 2, a);
  for (int frame = 0; frame < 3; frame++) {
    r.q[coord_id(r.m, "q1")] = 0.4 + 0.3 * frame;
    body_exo_fit fit;
    place(&r, &fit);
    assert_true(fit.max_translation_m < EXACT_M);
    assert_true(fit.max_rotation_rad < EXACT_RAD);
    /* E and T coincide in ground, for both roots */
    for (int k = 0; k < 2; k++) {
      double pE[3], RE[9], pT[3], RT[9];
      attach_poses(&r, &a[k], k == 0 ? 0 : 2, pE, RE, pT, RT);
      for (int i = 0; i < 3; i++) assert_close(pE[i], pT[i], EXACT_M);
      for (int i = 0; i < 9; i++) assert_close(RE[i], RT[i], EXACT_RAD);
    }
    /* the rail stayed at its value */
    assert_close(r.q[coord_id(r.m, "rail")], 0.02, 0);
  }
  /* a jump of the human by 1.5 rad from the last frame: Gauss–Newton from the previous values
   * through large rotation misfits, converging fast to the exact fit */
  {
    body_exo_fit jump;
    r.q[coord_id(r.m, "q1")] += 1.5;
    place(&r, &jump);
    fprintf(stderr, "jump of 1.5 rad: %d iterations, misfit %.3g m %.3g rad\n", jump.iterations,
            jump.max_translation_m, jump.max_rotation_rad);
    assert_true(jump.iterations <= JUMP_ITER_MAX);
    assert_true(jump.max_translation_m < EXACT_M);
    assert_true(jump.max_rotation_rad < EXACT_RAD);
  }
  /* a later frame starts from the previous one: nothing left to do even when q forgot it */
  body_exo_fit fit;
  int tx = coord_id(r.m, "cuff_tx");
  double kept = r.q[tx];
  r.q[tx] = 0.0;
  place(&r, &fit);
  assert_true(fit.iterations <= 1);
  assert_close(r.q[tx], kept, EXACT_M);
  /* every exoskeleton coordinate prescribed, the cuff moved 1 cm along ground x: the misfit
   * reported is that displacement in T's axes */
  int *prescribed = calloc((size_t)r.m->ncoord, sizeof *prescribed);
  for (int i = 0; i < r.x->ncoord; i++) prescribed[r.x->coord[i]] = 1;
  r.q[tx] = kept + 0.01;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_exo_place(r.x, r.data, prescribed, r.q, r.kin, &fit, &err), HEXI_OK);
  assert_close(r.q[tx], kept + 0.01, 0);
  assert_int_equal(fit.worst_attach, 0);
  assert_true(fit.max_rotation_rad < EXACT_RAD);
  double pE[3], RE[9], pT[3], RT[9];
  attach_poses(&r, &a[0], 0, pE, RE, pT, RT);
  double expect = 0.01 * fmax(fabs(RT[0]), fmax(fabs(RT[1]), fabs(RT[2]))); /* T's axes' x components */
  assert_close(fit.max_translation_m, expect, EXACT_M);
  free(prescribed);
  rig_close(&r);
}

/* Exoskeleton axes in gait2392's thigh and shank frames: exoskeleton x forward = x, its y
 * (left) = -z, its z (proximal) = y. Columns are the exoskeleton's axes. */
static const double ALIGN[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};

/* The tibia origin (knee centre) in the femur frame at gait2392's default posture. */
static void knee_centre(double knee[3]) {
  body_model *m = test_load_model(GAIT2392, NULL);
  body_kin *k = body_kin_create(m);
  double *q = calloc((size_t)m->ncoord, sizeof *q);
  body_model_default_q(m, q);
  q[body_model_coord(m, "knee_angle_r")] = 0.0;
  hexi_error err;
  assert_int_equal(body_kinematics(m, q, k, &err), HEXI_OK);
  int f = body_model_body(m, "femur_r"), t = body_model_body(m, "tibia_r");
  double d[3];
  hexi_v3_sub(d, k->body_p + 3 * t, k->body_p + 3 * f);
  const double *R = k->body_R + 9 * f;
  for (int i = 0; i < 3; i++) knee[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
  free(q);
  body_kin_destroy(k);
  body_model_destroy(m);
}

static cadin_exo *knee_exo(void) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_exo *exo = NULL;
  if (cadin_exo_read(KNEE_EXO, &exo, &err)) fail_msg("%s", err.msg);
  return exo;
}

/* Attachments of the bundled knee exoskeleton on gait2392's right leg, with the exoskeleton's
 * knee hinge on the knee centre at full extension: thigh cuff on femur_r, shank cuff on tibia_r. */
static void knee_attachments(cadin_exo_attach att[2]) {
  double knee_in_femur[3];
  knee_centre(knee_in_femur);
  /* cuff frames from the hinge: thigh (0.08, 0, 0.34), shank (0.065, 0, -0.185) in exo axes */
  double thigh[3] = {knee_in_femur[0] + 0.08, knee_in_femur[1] + 0.34, knee_in_femur[2]};
  double shank[3] = {0.065, -0.185, 0.0};
  att[0] = weld("thigh_cuff", "thigh_cuff_centre", "femur_r", thigh, ALIGN);
  att[1] = weld("shank_cuff", "shank_cuff_centre", "tibia_r", shank, ALIGN);
}

/* Weighted misfit of weld attachments (frame index f[k] of attachment k), computed here from
 * the poses: sum of |p_E - p_T|^2 + (L theta)^2, theta the angle between E and T. */
static double weld_cost(rig *r, const double *q, int nattach, const cadin_exo_attach *att, const int *f) {
  hexi_error err;
  assert_int_equal(body_kinematics(r->m, q, r->kin, &err), HEXI_OK);
  double cost = 0.0;
  for (int k = 0; k < nattach; k++) {
    double pE[3], RE[9], pT[3], RT[9], d[3], tr = 0.0;
    attach_poses(r, &att[k], f[k], pE, RE, pT, RT);
    hexi_v3_sub(d, pE, pT);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) tr += RT[3 * j + i] * RE[3 * j + i];
    double theta = acos(fmax(-1.0, fmin(1.0, 0.5 * (tr - 1.0))));
    cost += hexi_v3_dot(d, d) + pow(BODY_EXO_FIT_LENGTH_M * theta, 2);
  }
  return cost;
}

static void knee_exo_follows_flexion(void **state) {
  (void)state;
  cadin_exo_attach att[2];
  knee_attachments(att);
  rig r;
  rig_open(&r, GAIT2392, NULL, knee_exo(), 2, att);
  int human_knee = coord_id(r.m, "knee_angle_r"), exo_knee = coord_id(r.m, "knee");
  r.q[human_knee] = 0.0;
  for (int step = 0; step <= 6; step++) {
    double angle = -15.0 * step * DEG; /* gait2392 flexes with negative knee angles */
    r.q[human_knee] = angle;
    body_exo_fit fit;
    place(&r, &fit);
    double exo_angle = r.q[exo_knee];
    fprintf(stderr, "knee %6.1f deg: exo knee %8.4f deg, misfit %.3g m %.3g rad, %d iterations\n", angle / DEG,
            exo_angle / DEG, fit.max_translation_m, fit.max_rotation_rad, fit.iterations);
    /* the exoskeleton flexes positively about its y; its knee differs from the human's by at most
     * the two cuffs' rotation misfits */
    assert_true(fabs(exo_angle + angle) < KNEE_TOL);
    assert_true(fabs(exo_angle + angle) <= 2 * fit.max_rotation_rad + EXACT_RAD);
    assert_true(fit.max_translation_m < KNEE_MISFIT_MAX);
    if (step == 0) {
      assert_true(fit.max_translation_m < EXACT_M);
      assert_true(fit.max_rotation_rad < EXACT_RAD);
    } else {
      assert_true(fit.max_translation_m > 1e-5); /* the knee's translations are not a hinge's */
    }
    assert_close(r.q[coord_id(r.m, "shank_rail")], 0.025, 1e-15);
    /* a least-squares minimum: moving any fitted coordinate either way raises the misfit */
    static const int frame_of[2] = {0, 1}; /* thigh_cuff_centre, shank_cuff_centre */
    double best = weld_cost(&r, r.q, 2, att, frame_of);
    for (int i = 0; i < r.x->ncoord; i++) {
      int c = r.x->coord[i];
      if (!r.x->fitted[c]) continue;
      double v = r.q[c];
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        r.q[c] = v + sgn * 1e-4;
        assert_true(weld_cost(&r, r.q, 2, att, frame_of) >= best);
      }
      r.q[c] = v;
    }
  }
  /* the same posture again, exoskeleton coordinates forgotten in q: the fit starts from the last
   * frame and has nothing to do; after a reset it starts from the closed-form guess again */
  double kept[16];
  assert_true(r.x->ncoord <= 16);
  for (int i = 0; i < r.x->ncoord; i++) kept[i] = r.q[r.x->coord[i]], r.q[r.x->coord[i]] = 0.0;
  r.q[coord_id(r.m, "shank_rail")] = 0.025;
  body_exo_fit fit;
  place(&r, &fit);
  assert_true(fit.iterations <= 1);
  for (int i = 0; i < r.x->ncoord; i++) assert_close(r.q[r.x->coord[i]], kept[i], EXACT_M);
  body_exo_data_reset(r.data);
  place(&r, &fit);
  assert_true(fit.iterations > 1);
  for (int i = 0; i < r.x->ncoord; i++) assert_close(r.q[r.x->coord[i]], kept[i], 1e-7);
  rig_close(&r);
}

static void misalignment_offset_moves_the_exoskeleton(void **state) {
  (void)state;
  cadin_exo_attach att[2];
  knee_attachments(att);
  rig aligned, offset;
  rig_open(&aligned, GAIT2392, NULL, knee_exo(), 1, att);
  att[0].offset.p[0] = 0.02; /* e-knee 2 cm anterior */
  rig_open(&offset, GAIT2392, NULL, knee_exo(), 1, att);
  double hip = 25 * DEG;
  aligned.q[coord_id(aligned.m, "hip_flexion_r")] = offset.q[coord_id(offset.m, "hip_flexion_r")] = hip;
  body_exo_fit fit;
  place(&aligned, &fit);
  assert_true(fit.max_translation_m < EXACT_M);
  place(&offset, &fit);
  assert_true(fit.max_translation_m < EXACT_M);
  /* the offset along T's x, in ground: the femur's x axis (ALIGN keeps x) */
  int femur = body_model_body(aligned.m, "femur_r");
  const double *Rf = aligned.kin->body_R + 9 * femur;
  double shift[3] = {0.02 * Rf[0], 0.02 * Rf[3], 0.02 * Rf[6]};
  for (int s = 0; s < aligned.x->nsegment; s++) {
    int b = aligned.x->segment_body[s];
    double d[3];
    hexi_v3_sub(d, offset.kin->body_p + 3 * b, aligned.kin->body_p + 3 * b);
    for (int i = 0; i < 3; i++) assert_close(d[i], shift[i], EXACT_M);
    for (int i = 0; i < 9; i++) assert_close(offset.kin->body_R[9 * b + i], aligned.kin->body_R[9 * b + i], EXACT_RAD);
  }
  rig_close(&aligned);
  rig_close(&offset);
}

static void standing_with_exoskeleton_net_forces(void **state) {
  (void)state;
  cadin_exo_attach att[2];
  knee_attachments(att);
  rig r;
  rig_open(&r, GAIT2392, NULL, knee_exo(), 2, att);
  r.q[coord_id(r.m, "knee_angle_r")] = -20 * DEG;
  place(&r, NULL);
  hexi_error err;
  hexi_error_clear(&err);
  int nc = r.m->ncoord;
  int *passive = calloc((size_t)nc, sizeof *passive);
  double *zero = calloc((size_t)nc, sizeof *zero), *tau = calloc((size_t)nc, sizeof *tau);
  for (int i = 0; i < r.x->ncoord; i++) passive[r.x->coord[i]] = 1;
  body_eq_options opt = body_eq_options_default();
  opt.net_forces = 1;
  opt.passive = passive;
  opt.nextra = r.x->nextra;
  opt.extra = r.x->extra;
  body_eq *eq = body_eq_create(r.m, &opt, &err);
  assert_non_null(eq);
  assert_int_equal(body_dynamics(r.m, r.kin, zero, zero, r.dyn, &err), HEXI_OK);
  body_eq_fill(eq, r.kin, r.dyn, 0, NULL);
  body_exo_fill(r.x, eq, r.kin, r.dyn, 0);
  double *f = calloc((size_t)eq->n, sizeof *f), residual = -1;
  assert_int_equal(body_eq_net_forces(eq, f, tau, &residual, &err), HEXI_OK);
  assert_true(residual < NE_TOL);
  /* no net generalized force on an exoskeleton coordinate */
  for (int i = eq->col_actuator; i < eq->col_actuator + eq->nactuator; i++) assert_int_equal(passive[eq->col_ref[i]], 0);
  double g = -r.m->gravity[1], total = body_model_total_mass(r.m), exo_mass = 0;
  for (int s = 0; s < r.exo->nsegment; s++) exo_mass += r.exo->segment[s].mass;
  assert_close(exo_mass, 1.9, 1e-12);
  double ty = tau[coord_id(r.m, "pelvis_ty")];
  assert_close(ty / (total * g), 1.0, MG_RTOL);
  /* the attachments hold the exoskeleton's weight */
  double sum[3] = {0, 0, 0}, moment[3] = {0, 0, 0}, t[3];
  for (int a = 0; a < r.x->nattach; a++) {
    double F[3], M[3], pE[3], RE[9], pT[3], RT[9];
    body_exo_reaction(r.x, eq, f, 0, a, F, M);
    hexi_v3_add(sum, sum, F);
    attach_poses(&r, &att[a], a, pE, RE, pT, RT); /* frames 0, 1: the cuff centres */
    hexi_v3_cross(t, pE, F);
    hexi_v3_add(moment, moment, t);
    hexi_v3_add(moment, moment, M);
  }
  /* ... and its weight's moment about the ground origin */
  for (int s = 0; s < r.x->nsegment; s++) {
    int b = r.x->segment_body[s];
    double w[3];
    hexi_v3_scale(w, r.m->gravity, r.m->body_mass[b]);
    hexi_v3_cross(t, r.dyn->com_pos + 3 * b, w);
    hexi_v3_add(moment, moment, t);
  }
  for (int i = 0; i < 3; i++) assert_close(moment[i], 0.0, MG_RTOL * exo_mass * g);
  assert_close(sum[0], 0.0, MG_RTOL * exo_mass * g);
  assert_close(sum[1] / (exo_mass * g), 1.0, MG_RTOL);
  assert_close(sum[2], 0.0, MG_RTOL * exo_mass * g);
  /* the columns are named after the attachments */
  assert_string_equal(eq->col_name[eq->col_extra], "thigh_cuff_tx");
  assert_string_equal(eq->col_name[eq->col_extra + 11], "shank_cuff_rz");
  free(f);
  free(tau);
  free(zero);
  free(passive);
  body_eq_destroy(eq);
  rig_close(&r);
}

static void cable_loads_are_internal_and_follow_the_series(void **state) {
  (void)state;
  cadin_exo_attach a = weld("cuff_on_link", "cuff_frame", "link1", (double[3]){0.2, 0.05, 0}, IDENTITY);
  rig r;
  rig_open(&r, "link.osim", LINK, test_exo("cuff", "hinge"), 1, &a);
  r.q[coord_id(r.m, "hinge")] = 40 * DEG;
  place(&r, NULL);
  assert_int_equal(r.x->ncable, 2);
  body_load *load = calloc((size_t)r.x->nload, sizeof *load);
  static const double times[] = {-1.0, 0.0, 0.1, 0.3, 0.5, 0.7, 2.0};
  static const double tension[] = {0.0, 0.0, 10.0, 40.0, 60.0, 60.0, 60.0};
  for (int t = 0; t < 7; t++) {
    body_exo_cable_loads(r.x, r.kin, times[t], load);
    for (int c = 0; c < r.x->ncable; c++) {
      int s = r.x->cable_point_start[c], e = r.x->cable_point_start[c + 1];
      double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
      for (int p = s; p < e; p++) {
        double m[3];
        hexi_v3_add(F, F, load[p].force);
        hexi_v3_cross(m, load[p].point, load[p].force);
        hexi_v3_add(M, M, m);
        assert_int_equal(load[p].body, r.x->cable_point_body[p]);
      }
      for (int i = 0; i < 3; i++) {
        assert_close(F[i], 0.0, LOAD_TOL);
        assert_close(M[i], 0.0, LOAD_TOL);
      }
      double expect = c == 0 ? tension[t] : 30.0;
      assert_close(hexi_v3_norm(load[s].force), expect, 1e-12); /* the origin pulls along its one piece */
      /* the origin is pulled towards the next point */
      double d[3];
      hexi_v3_sub(d, load[s + 1].point, load[s].point);
      if (expect > 0) assert_close(hexi_v3_dot(d, load[s].force), hexi_v3_norm(d) * expect, 1e-10);
    }
  }
  free(load);
  rig_close(&r);
}

static void expect_error(hexi_status st, const hexi_error *err, const char *needle1, const char *needle2) {
  if (st != HEXI_EINPUT || !strstr(err->msg, needle1) || (needle2 && !strstr(err->msg, needle2)))
    fprintf(stderr, "status %d, message: %s\n", (int)st, err->msg);
  assert_int_equal(st, HEXI_EINPUT);
  assert_non_null(strstr(err->msg, needle1));
  if (needle2) assert_non_null(strstr(err->msg, needle2));
}

static void bad_input(void **state) {
  (void)state;
  hexi_error err;
  /* a segment named like a human body: error naming the exoskeleton file, spec unchanged */
  cadin_osim_model *spec = read_spec("link.osim", LINK);
  cadin_exo *exo = test_exo("link1", "hinge");
  hexi_error_clear(&err);
  expect_error(body_exo_add(spec, exo, &err), &err, "exo.yaml", "link1");
  assert_int_equal(spec->nbody, 1);
  assert_int_equal(spec->njoint, 1);
  assert_int_equal(spec->ncoordinate, 1);
  cadin_exo_free(exo);
  /* a joint named like a human joint, a coordinate like a human coordinate */
  exo = test_exo("cuff", "shoulder");
  hexi_error_clear(&err);
  expect_error(body_exo_add(spec, exo, &err), &err, "exo.yaml", "shoulder");
  cadin_exo_free(exo);
  exo = test_exo("cuff", "q1");
  hexi_error_clear(&err);
  expect_error(body_exo_add(spec, exo, &err), &err, "exo.yaml", "'q1'");
  cadin_exo_free(exo);
  assert_int_equal(spec->ncoordinate, 1);
  cadin_osim_free(spec);
  /* attachments: a frame the exoskeleton lacks, a body the model lacks, nothing constrained,
   * the exoskeleton's own segment */
  exo = test_exo("cuff", "hinge");
  body_model *m = combined("link.osim", LINK, exo);
  body_exo *x = (body_exo *)&err;
  cadin_exo_attach a = weld("cuff_on_link", "no_such_frame", "link1", (double[3]){0, 0, 0}, IDENTITY);
  hexi_error_clear(&err);
  expect_error(body_exo_create(m, exo, 1, &a, "study.yaml", &x, &err), &err, "study.yaml:7", "no_such_frame");
  assert_null(x);
  a = weld("cuff_on_link", "cuff_frame", "femur_r", (double[3]){0, 0, 0}, IDENTITY);
  hexi_error_clear(&err);
  expect_error(body_exo_create(m, exo, 1, &a, "study.yaml", &x, &err), &err, "study.yaml:7", "femur_r");
  assert_null(x);
  a = weld("cuff_on_link", "cuff_frame", "link1", (double[3]){0, 0, 0}, IDENTITY);
  memset(a.constrain, 0, sizeof a.constrain);
  hexi_error_clear(&err);
  expect_error(body_exo_create(m, exo, 1, &a, "study.yaml", &x, &err), &err, "cuff_on_link", "constrains no");
  a = weld("pad_on_brace", "pad_frame", "brace", (double[3]){0, 0, 0}, IDENTITY);
  hexi_error_clear(&err);
  expect_error(body_exo_create(m, exo, 1, &a, "study.yaml", &x, &err), &err, "pad_on_brace", "brace");
  /* a non-finite posture */
  a = weld("cuff_on_link", "cuff_frame", "link1", (double[3]){0, 0, 0}, IDENTITY);
  hexi_error_clear(&err);
  assert_int_equal(body_exo_create(m, exo, 1, &a, "study.yaml", &x, &err), HEXI_OK);
  body_kin *k = body_kin_create(m);
  body_exo_data *data = body_exo_data_create(x);
  double *q = calloc((size_t)m->ncoord, sizeof *q);
  q[body_model_coord(m, "q1")] = NAN;
  hexi_error_clear(&err);
  expect_error(body_exo_place(x, data, NULL, q, k, NULL, &err), &err, "q1", NULL);
  free(q);
  body_exo_data_destroy(data);
  body_kin_destroy(k);
  body_exo_destroy(x);
  body_model_destroy(m);
  cadin_exo_free(exo);
  body_exo_destroy(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(adds_bodies_joints_coordinates),
      cmocka_unit_test(weld_fits_exactly),
      cmocka_unit_test(knee_exo_follows_flexion),
      cmocka_unit_test(misalignment_offset_moves_the_exoskeleton),
      cmocka_unit_test(standing_with_exoskeleton_net_forces),
      cmocka_unit_test(cable_loads_are_internal_and_follow_the_series),
      cmocka_unit_test(bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
