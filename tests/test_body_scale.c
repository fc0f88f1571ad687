/* Subject scaling by the length–mass–fat law (body_scale_subject, docs/scaling.md):
 * gait2392 scaled to the thesis' subject (1.63 m, 73.8 kg) has exactly the subject's mass,
 * every body where the reference puts it times the height ratio (also with the knee flexed,
 * which moves the tibia along the knee splines), inertias times m L^2 and muscle strengths
 * times the hand-computed factor; Frankenfield's fat for hand-computed BMIs; a subject of the
 * model's own size leaves it unchanged; bad subjects are HEXI_EINPUT and change nothing.
 * (hexi model-info --height --mass: test_cmd_model_info.c.) */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "body/body.h"

#define EXACT 1e-12 /* relative: a product of a few doubles */
#define SUBJECT_HEIGHT 1.63 /* m, the thesis' subject */
#define SUBJECT_MASS 73.8   /* kg */
#define KNEE_FLEXED (-1.0)  /* rad, knee_angle_r (flexion is negative in gait2392) */

static cadin_osim_model *read_gait(void) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *spec = NULL;
  if (cadin_osim_read(GAIT2392, &spec, &err)) fail_msg("%s", err.msg);
  return spec;
}

static body_model *compile(const cadin_osim_model *spec) {
  hexi_error err;
  hexi_error_clear(&err);
  body_model *m = NULL;
  if (body_model_compile(spec, &m, &err)) fail_msg("%s", err.msg);
  return m;
}

static body_subject subject(double height, double mass, double fat) {
  body_subject s = {height, mass, fat, BODY_MALE};
  return s;
}

static void assert_rel(double a, double b, double rtol) { assert_close(a, b, rtol * fmax(fabs(a), fabs(b))); }

/* Reference model, scaled model (thesis subject) and the report. */
typedef struct pair {
  body_model *ref, *scaled;
  body_scale_report rep;
} pair;

static pair make_pair(void) {
  pair p;
  cadin_osim_model *spec = read_gait();
  p.ref = compile(spec);
  hexi_error err;
  hexi_error_clear(&err);
  body_subject s = subject(SUBJECT_HEIGHT, SUBJECT_MASS, NAN);
  assert_int_equal(body_scale_subject(spec, &s, NULL, &p.rep, &err), HEXI_OK);
  p.scaled = compile(spec);
  cadin_osim_free(spec);
  return p;
}

static void free_pair(pair *p) {
  body_model_destroy(p->ref);
  body_model_destroy(p->scaled);
}

static void test_total_mass(void **state) {
  (void)state;
  pair p = make_pair();
  assert_rel(body_model_total_mass(p.scaled), SUBJECT_MASS, EXACT);
  assert_rel(p.rep.scaled_mass_kg, SUBJECT_MASS, EXACT);
  assert_rel(p.rep.ref_mass_kg, body_model_total_mass(p.ref), EXACT);
  for (int b = 1; b < p.ref->nbody; b++)
    assert_rel(p.scaled->body_mass[b], p.ref->body_mass[b] * SUBJECT_MASS / body_model_total_mass(p.ref), EXACT);
  free_pair(&p);
}

/* Distance between the origins of two bodies at q. */
static double origin_distance(const body_model *m, const double *q, const char *a, const char *b) {
  body_kin *k = body_kin_create(m);
  assert_non_null(k);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(m, q, k, &err), HEXI_OK);
  int ia = body_model_body(m, a), ib = body_model_body(m, b);
  assert_true(ia > 0 && ib > 0);
  double d[3];
  hexi_v3_sub(d, k->body_p + 3 * ia, k->body_p + 3 * ib);
  body_kin_destroy(k);
  return hexi_v3_norm(d);
}

static void test_lengths(void **state) {
  (void)state;
  pair p = make_pair();
  double kl = SUBJECT_HEIGHT / BODY_SCALE_REF_HEIGHT_M;
  assert_rel(p.rep.length_factor, kl, EXACT);
  double *q = calloc((size_t)p.ref->ncoord, sizeof *q), *qs = calloc((size_t)p.ref->ncoord, sizeof *qs);
  assert_non_null(q);
  assert_non_null(qs);
  body_model_default_q(p.ref, q);
  body_model_default_q(p.scaled, qs);
  /* hip (femur origin) to knee (tibia origin), at the default pose and flexed */
  double thigh = origin_distance(p.ref, q, "femur_r", "tibia_r");
  assert_true(thigh > 0.3 && thigh < 0.5);
  assert_rel(origin_distance(p.scaled, qs, "femur_r", "tibia_r"), kl * thigh, EXACT);
  int knee = body_model_coord(p.ref, "knee_angle_r");
  q[knee] = qs[knee] = KNEE_FLEXED;
  double flexed = origin_distance(p.ref, q, "femur_r", "tibia_r");
  assert_true(fabs(flexed - thigh) > 1e-3); /* the splines did move the tibia */
  assert_rel(origin_distance(p.scaled, qs, "femur_r", "tibia_r"), kl * flexed, EXACT);
  /* translational coordinates are lengths too (the pelvis height above the ground) */
  int ty = body_model_coord(p.ref, "pelvis_ty");
  assert_rel(p.scaled->coord_default[ty], kl * p.ref->coord_default[ty], EXACT);
  /* every muscle-tendon length at the flexed pose, and the fibre and tendon lengths */
  body_kin *k = body_kin_create(p.ref), *ks = body_kin_create(p.scaled);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_kinematics(p.ref, q, k, &err), HEXI_OK);
  assert_int_equal(body_kinematics(p.scaled, qs, ks, &err), HEXI_OK);
  for (int i = 0; i < p.ref->nmuscle; i++) {
    assert_rel(ks->muscle_length[i], kl * k->muscle_length[i], EXACT);
    assert_rel(p.scaled->muscle_optimal_fiber_length[i], kl * p.ref->muscle_optimal_fiber_length[i], EXACT);
    assert_rel(p.scaled->muscle_tendon_slack_length[i], kl * p.ref->muscle_tendon_slack_length[i], EXACT);
    assert_close(p.scaled->muscle_pennation[i], p.ref->muscle_pennation[i], 0);
  }
  body_kin_destroy(k);
  body_kin_destroy(ks);
  free(q);
  free(qs);
  free_pair(&p);
}

static void test_inertia(void **state) {
  (void)state;
  pair p = make_pair();
  double kl = SUBJECT_HEIGHT / BODY_SCALE_REF_HEIGHT_M, km = SUBJECT_MASS / body_model_total_mass(p.ref);
  for (int b = 1; b < p.ref->nbody; b++) {
    for (int e = 0; e < 9; e++)
      assert_close(p.scaled->body_inertia[9 * b + e], km * kl * kl * p.ref->body_inertia[9 * b + e],
                   EXACT * fabs(p.ref->body_inertia[9 * b + e]));
    for (int e = 0; e < 3; e++)
      assert_close(p.scaled->body_com[3 * b + e], kl * p.ref->body_com[3 * b + e], EXACT * fabs(p.ref->body_com[3 * b + e]));
  }
  free_pair(&p);
}

static void test_strength(void **state) {
  (void)state;
  /* By hand: [73.8 kg (1 - 0.25) / 1.63 m] / [75 kg (1 - 0.2) / 1.80 m] = 33.957055 / 33.333333
   * = 1.0187116564417176. */
  body_subject s = subject(SUBJECT_HEIGHT, SUBJECT_MASS, 0.25);
  body_scale_reference ref = {1.80, 0.2, BODY_MALE};
  body_scale_report rep;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_scale_factors(&s, &ref, 75.0, &rep, &err), HEXI_OK);
  assert_rel(rep.strength_factor, 1.0187116564417176, EXACT);
  assert_int_equal(rep.fat_from_bmi, 0);
  assert_int_equal(rep.ref_fat_from_bmi, 0);
  /* and the scaled gait2392 muscles carry the report's factor */
  pair p = make_pair();
  double expected = p.rep.mass_factor * (1 - p.rep.fat_fraction) / ((1 - p.rep.ref_fat_fraction) * p.rep.length_factor);
  assert_rel(p.rep.strength_factor, expected, EXACT);
  for (int i = 0; i < p.ref->nmuscle; i++)
    assert_rel(p.scaled->muscle_max_isometric_force[i], expected * p.ref->muscle_max_isometric_force[i], EXACT);
  free_pair(&p);
}

static void test_frankenfield(void **state) {
  (void)state;
  /* BMI 25 by hand: men -0.09 + 0.0149*25 - 0.00009*625 = 0.22625;
   * women -0.08 + 0.0203*25 - 0.000156*625 = 0.33. */
  assert_rel(body_fat_from_bmi(25.0, BODY_MALE), 0.22625, EXACT);
  assert_rel(body_fat_from_bmi(25.0, BODY_FEMALE), 0.33, EXACT);
  /* the thesis' subject: BMI 73.8 / 1.63^2 = 27.776732 kg/m^2, fat 0.2544341 (by hand) */
  body_subject s = subject(SUBJECT_HEIGHT, SUBJECT_MASS, NAN);
  body_scale_report rep;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_scale_factors(&s, NULL, 75.0, &rep, &err), HEXI_OK);
  assert_rel(rep.bmi, 27.776732281982763, EXACT);
  assert_rel(rep.fat_fraction, 0.2544340939376982, EXACT);
  assert_int_equal(rep.fat_from_bmi, 1);
  assert_int_equal(rep.ref_fat_from_bmi, 1);
  assert_rel(rep.ref_fat_fraction, body_fat_from_bmi(75.0 / (1.80 * 1.80), BODY_MALE), EXACT);
}

static void test_own_size(void **state) {
  (void)state;
  cadin_osim_model *spec = read_gait();
  body_model *ref = compile(spec);
  body_subject s = subject(BODY_SCALE_REF_HEIGHT_M, cadin_osim_total_mass(spec), NAN);
  body_scale_report rep;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_scale_subject(spec, &s, NULL, &rep, &err), HEXI_OK);
  body_model *same = compile(spec);
  assert_close(rep.length_factor, 1, 0);
  assert_close(rep.mass_factor, 1, 0);
  assert_close(rep.strength_factor, 1, 0);
  for (int b = 0; b < ref->nbody; b++) {
    assert_close(same->body_mass[b], ref->body_mass[b], 0);
    for (int e = 0; e < 9; e++) assert_close(same->body_inertia[9 * b + e], ref->body_inertia[9 * b + e], 0);
  }
  for (int i = 0; i < ref->nmuscle; i++)
    assert_close(same->muscle_max_isometric_force[i], ref->muscle_max_isometric_force[i], 0);
  for (int p = 0; p < 3 * ref->npoint; p++) assert_close(same->point_location[p], ref->point_location[p], 0);
  body_model_destroy(ref);
  body_model_destroy(same);
  cadin_osim_free(spec);
}

static void expect_bad(cadin_osim_model *spec, body_subject s, const char *word) {
  hexi_error err;
  hexi_error_clear(&err);
  double mass = cadin_osim_total_mass(spec), force = spec->muscle[0].max_isometric_force;
  assert_int_equal(body_scale_subject(spec, &s, NULL, NULL, &err), HEXI_EINPUT);
  if (!strstr(err.msg, word)) fail_msg("message '%s' does not name '%s'", err.msg, word);
  assert_close(cadin_osim_total_mass(spec), mass, 0); /* nothing changed */
  assert_close(spec->muscle[0].max_isometric_force, force, 0);
}

static void test_bad_input(void **state) {
  (void)state;
  cadin_osim_model *spec = read_gait();
  expect_bad(spec, subject(0, SUBJECT_MASS, NAN), "height");
  expect_bad(spec, subject(-1.7, SUBJECT_MASS, NAN), "height");
  expect_bad(spec, subject(NAN, SUBJECT_MASS, NAN), "height");
  expect_bad(spec, subject(SUBJECT_HEIGHT, 0, NAN), "mass");
  expect_bad(spec, subject(SUBJECT_HEIGHT, -70, NAN), "mass");
  expect_bad(spec, subject(SUBJECT_HEIGHT, SUBJECT_MASS, -0.01), "fat");
  expect_bad(spec, subject(SUBJECT_HEIGHT, SUBJECT_MASS, 0.7), "fat");
  expect_bad(spec, subject(SUBJECT_HEIGHT, 10.0, NAN), "Frankenfield"); /* BMI 3.8: negative fat */
  /* a person's numbers in the wrong unit: refused, saying which unit they look like */
  expect_bad(spec, subject(1800, SUBJECT_MASS, NAN), "looks like millimetres");
  expect_bad(spec, subject(175, SUBJECT_MASS, NAN), "looks like centimetres");
  expect_bad(spec, subject(0.3, SUBJECT_MASS, NAN), "not a person's stature");
  expect_bad(spec, subject(SUBJECT_HEIGHT, 75000, NAN), "looks like grams");
  expect_bad(spec, subject(SUBJECT_HEIGHT, 5, NAN), "not a person's body mass");
  body_subject s = subject(SUBJECT_HEIGHT, SUBJECT_MASS, NAN);
  body_scale_reference ref = {0, NAN, BODY_MALE};
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_scale_subject(spec, &s, &ref, NULL, &err), HEXI_EINPUT);
  cadin_osim_free(spec);
}


int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_total_mass), cmocka_unit_test(test_lengths),  cmocka_unit_test(test_inertia),
      cmocka_unit_test(test_strength),   cmocka_unit_test(test_frankenfield), cmocka_unit_test(test_own_size),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
