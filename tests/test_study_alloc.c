/* A study's frame loop allocates nothing, on any path: compiled once (study_create), its
 * first time frame run, then every later frame (study_run_frame) must make no allocation of
 * hexi's own — kinematics, dynamics, known loads, both equations, the net forces' least
 * squares, the exoskeleton's placement with its rates, and the recruitment on the fast path,
 * by Ipopt, by the min/max LP and through the frame policy's fallback (forced with an
 * iteration limit of 1), and with contact elements and dummy segments. Allocations inside the bracketed calls into Ipopt and GLPK are the
 * libraries' working memory and are counted apart (alloc_count.h). Every run is checked too:
 * every frame optimal, the equations balanced. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "alloc_count.h"
#include "cad_in/cad_in.h"
#include "study/study.h"

/* N or N m: ||C f - d||_inf of the recruitment and the net forces; the fast path may stop at its
 * roundoff floor (docs/solver.md), 1.75e-5 N on the exoskeleton's frames, 2e-8 of body weight */
#define BALANCE_TOL 1e-4

static const char *EXO =
    "exoskeleton:\n  file: " KNEE_EXO "\n  attachments:\n"
    "    - {name: thigh_strap, frame: thigh_cuff_centre, body: femur_r, xyz: [0.08, -0.05, 0], rpy: [-90, 0, 0]}\n"
    "    - {name: shank_strap, frame: shank_cuff_centre, body: tibia_r, xyz: [0.065, -0.185, 0], rpy: [-90, 0, 0],\n"
    "       constrain: [tx, ty]}\n";

/* The squat from `from` to `to` s (a static crouch when from > to), with extra study text,
 * compiled for mode; max_iter > 0 overrides the recruitment's iteration limit (1 forces the
 * fallback every frame). Runs it frame by frame, counting hexi's allocations after the first
 * frame; returns the study. */
static study *audit(const char *name, const char *extra, double from, double to, study_mode mode, int max_iter,
                    long *after_first, long *library) {
  char text[4096];
  if (from <= to)
    snprintf(text, sizeof text, "motion: {file: %s, external_loads: %s, from: %g, to: %g}\n%s", SQUAT, SQUAT_LOADS,
             from, to, extra);
  else
    snprintf(text, sizeof text, "posture: {knee_angle_r: -60, hip_flexion_r: 40, pelvis_ty: 0.85}\n%s", extra);
  const char *path = test_tmp(name);
  test_write_text(path, text);
  cadin_study *spec = NULL;
  study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_study_read(path, &spec, &err);
  if (!st) st = study_create(spec, mode, GAIT2392, &s, &err);
  cadin_study_free(spec);
  if (st) fail_msg("%s", err.msg);
  if (max_iter > 0) s->options.max_iter = max_iter;
  study_run_begin(s);
  if (study_run_frame(s, 0, &err)) fail_msg("%s", err.msg);
  alloc_count_reset();
  for (int f = 1; f < s->nframe; f++)
    if (study_run_frame(s, f, &err)) fail_msg("%s", err.msg);
  *after_first = alloc_count_get();
  *library = alloc_count_library();
  printf("%-22s %3d frames: %ld allocations of hexi's after the first frame, %ld inside Ipopt and GLPK\n", name,
         s->nframe, *after_first, *library);
  assert_true(s->nframe > 2 || s->static_posture);
  if (from <= to) assert_true(s->worst_net_residual < BALANCE_TOL);
  if (mode == STUDY_RUN) {
    assert_int_equal(s->nnot_optimal, 0);
    assert_true(s->worst_eq_residual < BALANCE_TOL);
  }
  return s;
}

static void skip_unless_counting(void) {
  if (!alloc_count_available()) {
    fprintf(stderr, "%s\n", alloc_count_why());
    skip();
  }
  assert_true(alloc_count_selftest());
}

static void fast_path(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("fast.yaml", "", 1.0, 1.2, STUDY_RUN, 0, &n, &lib);
  assert_int_equal(n, 0);
  assert_int_equal(s->nfallback, 0);
  assert_int_equal(s->method[s->nframe - 1], SOLVER_FAST);
  study_destroy(s);
}

static void inverse_dynamics_only(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("id.yaml", "", 1.0, 1.2, STUDY_ID, 0, &n, &lib);
  assert_int_equal(n, 0);
  assert_int_equal(lib, 0); /* no solver library on this path */
  study_destroy(s);
}

static void exoskeleton_placed(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("exo.yaml", EXO, 1.0, 1.1, STUDY_RUN, 0, &n, &lib);
  assert_int_equal(n, 0);
  assert_int_equal(s->nplaced, s->nframe);
  assert_true(s->fit.max_translation_m < 1e-9);
  study_destroy(s);
}

/* The contact model on the squat: both cuffs as interfaces (their frames compiled once), the
 * exoskeleton joined by dummy segments; every later frame refills the contact columns, their
 * windows and strengths, the links and the interface results without allocating. */
static void contact_elements(void **state) {
  skip_unless_counting();
  long n, lib;
  char extra[4096];
  snprintf(extra, sizeof extra,
           "%sinterfaces:\n"
           "  - {name: thigh, kind: cuff, segment: thigh_shell, body: femur_r,\n"
           "     mesh: {file: %s/examples/thigh_cuff.stl, unit: mm}, limb: {mesh: %s/examples/thigh_limb.stl, unit: mm, frame: segment}}\n"
           "  - {name: shank, kind: cuff, segment: shank_shell, body: tibia_r,\n"
           "     mesh: {file: %s/examples/shank_cuff.stl, unit: mm}, limb: {mesh: %s/examples/shank_limb.stl, unit: mm, frame: segment}}\n"
           "variants: [{name: CM_DS, kinetics: contact, dummy_segments: true}]\n",
           EXO, HEXI_DATA_DIR, HEXI_DATA_DIR, HEXI_DATA_DIR, HEXI_DATA_DIR);
  study *s = audit("contact.yaml", extra, 1.0, 1.1, STUDY_RUN, 0, &n, &lib);
  assert_int_equal(n, 0);
  assert_non_null(s->contact);
  assert_true(s->contact->nnode > 100);
  assert_true(s->extra_link >= 0);
  study_destroy(s);
}

/* A static posture with the exoskeleton, inverse dynamics only: one frame, run again after the
 * first run's frame (the frame loop of a second run allocates nothing either). The crouch has
 * no floor under it here: its net forces are what the pelvis must carry, not balanced. */
static void static_exoskeleton(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("static_exo.yaml", EXO, 1, 0, STUDY_ID, 0, &n, &lib);
  assert_int_equal(s->nframe, 1);
  hexi_error err;
  hexi_error_clear(&err);
  alloc_count_reset();
  study_run_begin(s);
  assert_int_equal(study_run_frame(s, 0, &err), HEXI_OK);
  assert_int_equal(alloc_count_get(), 0);
  assert_int_equal(s->nplaced, 1);
  study_destroy(s);
}

static void ipopt(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("ipopt.yaml", "recruitment: {solver: ipopt}\n", 1.0, 1.03, STUDY_RUN, 0, &n, &lib);
  assert_int_equal(n, 0);
  assert_true(lib > 0); /* Ipopt's own working memory, inside its calls */
  assert_int_equal(s->method[s->nframe - 1], SOLVER_IPOPT);
  study_destroy(s);
}

static void minmax(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("minmax.yaml", "recruitment: {criterion: minmax}\n", 1.0, 1.05, STUDY_RUN, 0, &n, &lib);
  assert_int_equal(n, 0);
  assert_int_equal(s->criterion.type, SOLVER_MINMAX);
  study_destroy(s);
}

static void fallback(void **state) {
  skip_unless_counting();
  long n, lib;
  study *s = audit("fallback.yaml", "", 1.0, 1.03, STUDY_RUN, 1, &n, &lib);
  assert_int_equal(n, 0);
  assert_int_equal(s->nfallback, s->nframe); /* one iteration never finishes: every frame goes to Ipopt */
  study_destroy(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fast_path), cmocka_unit_test(inverse_dynamics_only), cmocka_unit_test(exoskeleton_placed),
      cmocka_unit_test(static_exoskeleton), cmocka_unit_test(ipopt), cmocka_unit_test(minmax),
      cmocka_unit_test(fallback),        cmocka_unit_test(contact_elements),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
