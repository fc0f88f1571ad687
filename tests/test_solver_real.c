/* The recruitment solver on real frames: gait2392 during the example squat as bundled
 * before its ground reaction was made consistent with the model (hexi id on the old
 * data/examples/motion/squat.mot, whose centre of pressure stayed at x = 0), 72 equations,
 * 153 unknowns (92 muscles, 12 pelvis residual actuators of strength 10 N, 49 free joint
 * reactions). In these frames the muscles cannot
 * carry the load at strength and the weak residuals carry the rest, with activations of 7
 * to 18. The fast path used to stall on them, and GLPK's scaled LPs called them infeasible or
 * failed; they are kept as problem JSON under tests/data/ (dumped with
 * solver_problem_write_json). Checks: fast == Ipopt and both optimal, cold and warm; cut
 * off, the fast path alone says max_iter and the frame policy's phase-1 LP finds them
 * feasible; the min/max LP meets the equations and is no larger than
 * the largest activation of any admissible point, and Ipopt finds the same min/max optimum.
 * A fourth frame comes from the balanced squat bundled now (t = 1.6 s, every activation
 * below 0.42): the fast path used to reach a scaled residual of 2e-11, just above its
 * tolerance, and wander there until it fell back to Ipopt after 136 steps. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "solver/solver.h"

#define FRAMES_DIR HEXI_DATA_DIR "/../tests/data/"
#define OBJ_REL_TOL 1e-6
#define ACT_TOL 1e-5
#define KKT_TOL 1e-8
#define NFRAME 4
#define NOVERLOADED 3 /* the first frames: residuals far beyond strength */
/* iterations after which the fast path is cut off so that the phase-1 LP must judge */
#define CUT_OFF_ITER 3

static const char *const FRAME[NFRAME] = {"squat_frame001.json", "squat_frame004.json", "squat_frame172.json",
                                          "squat_balanced_frame160.json"};

static solver_problem *load(int k) {
  char path[1024];
  snprintf(path, sizeof path, FRAMES_DIR "%s", FRAME[k]);
  solver_problem *p = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_read_json(path, &p, &err), HEXI_OK);
  return p;
}

static solver_workspace *workspace(const solver_problem *p) {
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(p, &err);
  assert_non_null(ws);
  return ws;
}

static void assert_kkt(const solver_result *r) {
  assert_int_equal(r->status, SOLVER_OPTIMAL);
  assert_true(r->kkt_primal <= KKT_TOL);
  assert_true(r->kkt_stationarity <= KKT_TOL);
  assert_true(r->kkt_complementarity <= KKT_TOL);
}

/* Solve p with method in ws through the frame policy (solver_solve_frame, as hexi id and
 * studies do); copy activations into act (n) and return the result. */
static solver_result solve(const solver_problem *p, solver_workspace *ws, solver_method method, int max_iter,
                           double *act) {
  solver_options opt = solver_options_default();
  opt.method = method;
  if (max_iter > 0) opt.max_iter = max_iter;
  solver_result r;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_solve_frame(p, &opt, ws, &r, NULL, &err), HEXI_OK);
  if (act) memcpy(act, r.activation, sizeof(double) * (size_t)p->n);
  return r;
}

/* Every frame, cold and then warm from the frame before (the order of hexi id): the fast
 * path itself (no Ipopt fallback) reaches the optimum Ipopt finds. */
static void fast_equals_ipopt(void **state) {
  (void)state;
  solver_problem *p[NFRAME];
  for (int k = 0; k < NFRAME; k++) p[k] = load(k);
  solver_workspace *warm = workspace(p[0]);
  int n = p[0]->n;
  double *aref = malloc(sizeof(double) * (size_t)n), *afast = malloc(sizeof(double) * (size_t)n);
  for (int k = 0; k < NFRAME; k++) {
    solver_workspace *ws = workspace(p[k]);
    solver_result ref = solve(p[k], ws, SOLVER_IPOPT, 0, aref);
    assert_kkt(&ref);
    double amax = 0;
    for (int i = 0; i < n; i++) amax = fmax(amax, aref[i]);
    if (k < NOVERLOADED) assert_true(amax > 5); /* the regime these frames stand for */
    else assert_true(amax < 1);                /* every element within its strength */
    for (int pass = 0; pass < 2; pass++) {
      solver_workspace_reset(ws);
      solver_result r = solve(p[k], pass ? warm : ws, SOLVER_FAST, 0, afast);
      assert_kkt(&r);
      assert_int_equal(r.method, SOLVER_FAST);
      assert_true(fabs(r.objective - ref.objective) <= OBJ_REL_TOL * fabs(ref.objective));
      for (int i = 0; i < n; i++) assert_true(fabs(afast[i] - aref[i]) <= ACT_TOL);
    }
    solver_workspace_destroy(ws);
  }
  free(aref);
  free(afast);
  solver_workspace_destroy(warm);
  for (int k = 0; k < NFRAME; k++) solver_problem_destroy(p[k]);
}

/* With the fast path cut off after a few iterations the phase-1 LP must find the frames
 * feasible (they are: Ipopt solves them) and hand them to Ipopt, not call them infeasible
 * and not fail. */
static void phase1_finds_feasible(void **state) {
  (void)state;
  for (int k = 0; k < NFRAME; k++) {
    solver_problem *p = load(k);
    solver_workspace *ws = workspace(p);
    /* the fast path alone stops short and says so */
    solver_options opt = solver_options_default();
    opt.max_iter = CUT_OFF_ITER;
    solver_result r;
    hexi_error err;
    hexi_error_clear(&err);
    assert_int_equal(solver_solve(p, &opt, ws, &r, &err), HEXI_OK);
    assert_int_equal(r.status, SOLVER_MAX_ITER);
    assert_int_equal(r.method, SOLVER_FAST);
    assert_int_equal(r.iterations, CUT_OFF_ITER);
    /* the policy, from the same cold start: the phase-1 LP finds the frame feasible, Ipopt
     * solves it, and the iterations add both counts */
    solver_workspace_reset(ws);
    int fell_back = 0;
    assert_int_equal(solver_solve_frame(p, &opt, ws, &r, &fell_back, &err), HEXI_OK);
    assert_int_equal(fell_back, 1);
    assert_int_equal(r.status, SOLVER_OPTIMAL);
    assert_int_equal(r.method, SOLVER_IPOPT);
    assert_true(r.iterations > CUT_OFF_ITER);
    assert_int_equal(r.ninfeasible_row, 0);
    assert_true(r.kkt_primal <= KKT_TOL);
    solver_workspace_destroy(ws);
    solver_problem_destroy(p);
  }
}

/* The min/max LP (GLPK) meets the equations, and its optimum is at most the largest
 * activation of the polynomial optimum (an admissible point) and equal to the largest
 * activation of its own forces. */
static void minmax_meets_equations(void **state) {
  (void)state;
  for (int k = 0; k < NFRAME; k++) {
    solver_problem *p = load(k);
    solver_workspace *ws = workspace(p);
    double *act = malloc(sizeof(double) * (size_t)p->n);
    solve(p, ws, SOLVER_IPOPT, 0, act);
    double apoly = 0;
    for (int i = 0; i < p->n; i++) apoly = fmax(apoly, act[i]);
    p->criterion.type = SOLVER_MINMAX;
    solver_result r = solve(p, ws, SOLVER_FAST, 0, act);
    assert_int_equal(r.status, SOLVER_OPTIMAL);
    assert_true(r.kkt_primal <= KKT_TOL);
    double amm = 0;
    for (int i = 0; i < p->n; i++) amm = fmax(amm, act[i]);
    assert_true(r.objective <= apoly * (1 + 1e-9));
    assert_true(fabs(amm - r.objective) <= 1e-9 * (1 + r.objective));
    /* the reference path solves the same LP (it used to stop at max_iter on these frames) */
    solver_result ri = solve(p, ws, SOLVER_IPOPT, 0, NULL);
    assert_kkt(&ri);
    assert_true(fabs(ri.objective - r.objective) <= OBJ_REL_TOL * r.objective);
    free(act);
    solver_workspace_destroy(ws);
    solver_problem_destroy(p);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fast_equals_ipopt),
      cmocka_unit_test(phase1_finds_feasible),
      cmocka_unit_test(minmax_meets_equations),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
