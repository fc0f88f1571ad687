/* The contact model (contact.h, docs/contact.md): the windows' ramps, and a person standing on
 * ground zones — every node inside its friction pyramid, the floor and the residuals carrying
 * exactly the weight, C f = d solved with the contact columns — and the same floor moved out of
 * the detection window, where the residuals must carry everything and say so. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "contact/contact.h"
#include "study/study.h"

#define CONE_TOL 1e-9      /* N: shear <= mu normal, relative to the normal and absolute */
#define BALANCE_RTOL 1e-9  /* relative to the weight: external forces sum to the weight */
#define EQ_TOL 1e-6        /* N or N m: ||C f - d||_inf after a solve */

static void windows(void **state) {
  (void)state;
  contact_window w = {0.10, 0.04, 0.8, CONTACT_RAMP_LINEAR};
  assert_close(contact_window_factor(&w, 0.0), 1.0, 0);
  assert_close(contact_window_factor(&w, 0.8 * 0.04), 1.0, 0);
  assert_close(contact_window_factor(&w, 0.9 * 0.04), 0.5, 1e-12);
  assert_close(contact_window_factor(&w, -0.9 * 0.10), 0.5, 1e-12);
  assert_close(contact_window_factor(&w, 0.04), 0.0, 0);
  assert_close(contact_window_factor(&w, -0.2), 0.0, 0);
  w.shape = CONTACT_RAMP_COSINE;
  assert_close(contact_window_factor(&w, 0.9 * 0.04), 0.5, 1e-12);
  assert_close(contact_window_factor(&w, 0.85 * 0.04), 0.5 * (1 + cos(HEXI_PI / 4)), 1e-12);
  /* the ramp is continuous at both ends */
  assert_close(contact_window_factor(&w, 0.8 * 0.04 * (1 + 1e-9)), 1.0, 1e-9);
  assert_close(contact_window_factor(&w, 0.04 * (1 - 1e-9)), 0.0, 1e-9);
}

/* Height of the calcn_r origin in the model's default pose, m. */
static double heel_height(void) {
  cadin_study *spec = test_read_study("pose.yaml", "name: pose\n");
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(study_create(spec, STUDY_ID, GAIT2392, &s, &err), HEXI_OK);
  assert_int_equal(study_run(s, &err), HEXI_OK);
  int b = body_model_body(s->model, "calcn_r");
  double y = s->body_origin[3 * b + 1];
  study_destroy(s);
  cadin_study_free(spec);
  return y;
}

/* A standing person on two ground zones with the floor at floor_y. */
static study *standing_status(double floor_y, hexi_status expect, hexi_error *err) {
  char text[2048];
  snprintf(text, sizeof text,
           "name: standing\n"
           "ground:\n"
           "  - name: floor_r\n"
           "    body: calcn_r\n"
           "    nodes: {heel: [0.01, -0.01, 0], toe: [0.2, -0.01, 0], width: 0.08, rows: 5, cols: 5}\n"
           "    floor: {point: [0, %.17g, 0], normal: [0, 1, 0]}\n"
           "    friction: 0.5\n"
           "  - name: floor_l\n"
           "    body: calcn_l\n"
           "    nodes: {heel: [0.01, -0.01, 0], toe: [0.2, -0.01, 0], width: 0.08, rows: 5, cols: 5}\n"
           "    floor: {point: [0, %.17g, 0], normal: [0, 1, 0]}\n"
           "    friction: 0.5\n",
           floor_y, floor_y);
  cadin_study *spec = test_read_study("standing.yaml", text);
  study *s = NULL;
  hexi_error_clear(err);
  hexi_status st = study_create(spec, STUDY_RUN, GAIT2392, &s, err);
  cadin_study_free(spec);
  if (!st) st = study_run(s, err);
  if (st != expect) fprintf(stderr, "%s\n", err->msg);
  assert_int_equal(st, expect);
  return s;
}

static study *standing(double floor_y) {
  hexi_error err;
  return standing_status(floor_y, HEXI_OK, &err);
}

static void standing_on_ground_zones(void **state) {
  (void)state;
  double floor = heel_height() - 0.01;
  study *s = standing(floor);
  const contact_model *c = s->contact;
  assert_non_null(c);
  assert_int_equal(c->nnode, 50);
  assert_string_equal(s->variant.name, "CM");
  double W = s->body_weight_n, up_force = 0.0, mu = 0.5;
  assert_true(W > 500 && W < 1000);
  for (int k = 0; k < c->nnode; k++) {
    const contact_node_result *r = &s->node[k];
    assert_true(r->normal >= -CONE_TOL);
    assert_true(r->shear <= mu * r->normal * (1 + CONE_TOL) + CONE_TOL);
    assert_close(r->gap, 0.0, 1e-9); /* the nodes lie on the floor */
    up_force += r->force[1];
  }
  /* every external force on the person: floor + pelvis residuals = the weight (static) */
  const body_eq *eq = s->eq;
  double residual_up = 0.0;
  for (int i = eq->col_residual; i < eq->col_residual + eq->nresidual; i++)
    if (eq->col_ref[i] == 1) residual_up += eq->col_sign[i] * s->force[i];
  assert_true(s->eq_residual[0] < EQ_TOL);
  assert_close(up_force + residual_up, W, BALANCE_RTOL * W + s->eq_residual[0]);
  /* the floor carries the person, the residuals next to nothing */
  assert_true(s->residual_force[0] < 0.01 * W);
  assert_close(s->bw_share_exo[0], 0.0, 0.01);
  /* the two feet share the load (symmetric model) */
  assert_close(s->iface[0].normal, s->iface[1].normal, 0.02 * W);
  assert_true(s->max_contact_activation > 0 && s->max_contact_activation < 1);
  study_destroy(s);
}

static void floor_out_of_reach(void **state) {
  (void)state;
  /* 0.2 m below the nodes: beyond the 0.04 m detection window above the floor; the residuals carry the
   * weight, and the run says which supports were out of reach */
  hexi_error err;
  study *s = standing_status(heel_height() - 0.21, HEXI_ECOMPUTE, &err);
  assert_non_null(strstr(err.msg, "cannot balance"));
  assert_non_null(strstr(err.msg, "'floor_r': 25 of 25 nodes outside"));
  assert_non_null(strstr(err.msg, "'floor_l'"));
  const contact_model *c = s->contact;
  for (int k = 0; k < c->nnode; k++) {
    assert_close(s->node[k].strength, 0.0, 0);
    assert_close(s->node[k].normal, 0.0, 1e-12);
  }
  assert_close(s->bw_share_exo[0], 1.0, 1e-9);
  assert_true(s->residual_force[0] > 0.9 * s->body_weight_n);
  study_destroy(s);
}

/* The crouch of data/examples/studies/crouch_knee_exo.yaml with both cuffs as contact interfaces
 * (limbs coaxial with the cuffs, given in the segments' frames), both straps welded (a closed loop
 * human knee - cuffs - exoskeleton hinge) and the variants KJ and CM. */
static const char *CUFF_STUDY =
    "name: crouch_cuffs\n"
    "subject: {height: 1.75, mass: 70, sex: male}\n"
    "posture: {hip_flexion_r: 40, hip_flexion_l: 40, knee_angle_r: -60, knee_angle_l: -60, ankle_angle_r: 15,\n"
    "          ankle_angle_l: 15, pelvis_ty: 0.85, lumbar_extension: -10}\n"
    "loads:\n"
    "  - {name: floor_r, body: calcn_r, force: [0, 352.54906750, 0], point: [0.0054, 0, 0], frame: ground}\n"
    "  - {name: floor_l, body: calcn_l, force: [0, 352.54906750, 0], point: [0.0054, 0, 0], frame: ground}\n"
    "exoskeleton:\n"
    "  file: " HEXI_DATA_DIR "/examples/exo/knee_exo.yaml\n"
    "  rails: {shank_rail: 0.025}\n"
    "  attachments:\n"
    "    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}\n"
    "    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0]}\n"
    "interfaces:\n"
    "  - name: thigh\n"
    "    kind: cuff\n"
    "    segment: thigh_shell\n"
    "    body: femur_r\n"
    "    mesh: {file: " HEXI_DATA_DIR "/examples/thigh_cuff.stl, unit: mm}\n"
    "    limb: {mesh: " HEXI_DATA_DIR "/examples/thigh_limb.stl, unit: mm, frame: segment}\n"
    "  - name: shank\n"
    "    kind: cuff\n"
    "    segment: shank_shell\n"
    "    body: tibia_r\n"
    "    mesh: {file: " HEXI_DATA_DIR "/examples/shank_cuff.stl, unit: mm}\n"
    "    limb: {mesh: " HEXI_DATA_DIR "/examples/shank_limb.stl, unit: mm, frame: segment}\n"
    "variants: [KJ, CM, {name: CM_DS, kinetics: contact, dummy_segments: true}]\n";

static study *cuff_variant(int k) {
  cadin_study *spec = test_read_study("cuffs.yaml", CUFF_STUDY);
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = study_create_variant(spec, k, STUDY_RUN, GAIT2392, &s, &err);
  cadin_study_free(spec);
  if (!st) st = study_run(s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  return s;
}

/* Under CM the cuffs alone hold the exoskeleton: the contact forces on the human add up to the
 * exoskeleton's weight and the pull of its cables (which pull the two shells, so they cancel
 * over the exoskeleton) — static equilibrium of the exoskeleton; every node is inside its
 * pyramid; the closed loop carries no kilonewton squeeze. KJ has no contact columns at all. */
static void cuffs_hold_the_exoskeleton(void **state) {
  (void)state;
  study *kj = cuff_variant(0), *cm = cuff_variant(1), *ds = cuff_variant(2);
  assert_string_equal(kj->variant.name, "KJ");
  assert_null(kj->contact);
  assert_true(kj->extra_attach == 0);
  assert_string_equal(cm->variant.name, "CM");
  assert_non_null(cm->contact);
  assert_int_equal(cm->extra_attach, -1);
  const contact_model *c = cm->contact;
  assert_int_equal(c->ninterface, 2);
  assert_true(c->nnode > 100);
  study *both[2] = {cm, ds};
  for (int v = 0; v < 2; v++) {
    const study *s = both[v];
    double F[3] = {0, 0, 0}, mass = 0.0, mu = CONTACT_FRICTION;
    for (int k = 0; k < s->contact->nnode; k++) {
      const contact_node_result *r = &s->node[k];
      assert_true(r->shear <= mu * r->normal * (1 + CONE_TOL) + CONE_TOL);
      hexi_v3_add(F, F, r->force);
    }
    for (int b = 1; b < s->model->nbody; b++) mass += s->is_exo_body[b] ? s->model->body_mass[b] : 0.0;
    assert_true(mass > 1.5 && mass < 2.5);
    /* on the exoskeleton: its weight m g plus the human's reaction -F = 0, so F = m g */
    const double *g = s->model->gravity;
    for (int k = 0; k < 3; k++) assert_close(F[k], mass * g[k], 1e-6 * mass * 9.81 + s->eq_residual[0]);
    assert_true(s->eq_residual[0] < EQ_TOL);
  }
  /* bounded squeeze around the loop (the default 200 N elements; measured 167 N and 82 N of normal force
   * summed over the thigh and shank cuffs, against 23.9 kN through welded straps before contact) */
  for (int i = 0; i < c->ninterface; i++) assert_true(cm->iface[i].normal < 500.0);
  /* dummy segments bend the exoskeleton about the human knee: the cuffs carry about its weight and the
   * cables' pull, not a strut across the knee (measured 55 N and 17 N) */
  for (int i = 0; i < c->ninterface; i++) {
    assert_true(ds->iface[i].normal < 100.0);
    assert_true(ds->iface[i].normal < cm->iface[i].normal);
  }
  assert_true(ds->extra_link >= 0);
  study_destroy(kj);
  study_destroy(cm);
  study_destroy(ds);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(windows),
      cmocka_unit_test(standing_on_ground_zones),
      cmocka_unit_test(floor_out_of_reach),
      cmocka_unit_test(cuffs_hold_the_exoskeleton),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
