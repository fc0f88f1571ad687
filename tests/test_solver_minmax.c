/* The min/max criterion: GLPK (the fast path's LP) against Ipopt on the same LP, and a case
 * solved by hand. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "solver/solver.h"

static solver_result solve_once(const solver_problem *p, solver_method method, double *f_out) {
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(p, &err);
  assert_non_null(ws);
  solver_options opt = solver_options_default();
  opt.method = method;
  solver_result r;
  assert_int_equal(solver_solve(p, &opt, ws, &r, &err), HEXI_OK);
  if (f_out) memcpy(f_out, r.f, sizeof(double) * (size_t)p->n);
  r.f = r.activation = r.multiplier = NULL;
  r.infeasible_row = NULL;
  solver_workspace_destroy(ws);
  return r;
}

/* f1 + f2 + f3 = 10 with N = 10, 20, 30 N and a3 <= 0.1: the largest activation is least when
 * the unbounded two share it, 10 t + 20 t + 3 = 10, t = 7/30; f = (7/3, 14/3, 3) N. */
static void by_hand(void **state) {
  solver_problem *p = solver_problem_create(1, 3, 3);
  for (int i = 0; i < 3; i++) {
    p->col_start[i + 1] = i + 1;
    p->row[i] = 0;
    p->val[i] = 1;
    p->strength[i] = 10.0 * (i + 1);
  }
  p->upper[2] = 0.1;
  p->d[0] = 10;
  p->criterion.type = SOLVER_MINMAX;
  for (int method = 0; method < 2; method++) {
    double f[3];
    solver_result r = solve_once(p, (solver_method)method, f);
    assert_int_equal(r.status, SOLVER_OPTIMAL);
    assert_true(fabs(r.objective - 7.0 / 30) < 1e-8);
    assert_true(fabs(f[0] - 7.0 / 3) < 1e-6);
    assert_true(fabs(f[1] - 14.0 / 3) < 1e-6);
    assert_true(fabs(f[2] - 3) < 1e-6);
    assert_true(r.kkt_primal < 1e-9);
  }
  solver_problem_destroy(p);
}

/* Random problems: the LP optimum from GLPK's simplex equals the one Ipopt finds with its
 * interior point, both balance C f = d, and no activation exceeds the optimum. The
 * polynomial optimum can only have a larger (or equal) largest activation. */
static void random_against_ipopt(void **state) {
  const int shapes[3][4] = {{12, 10, 20, 4}, {36, 60, 200, 24}, {60, 150, 600, 40}};
  for (int s = 0; s < 3; s++) {
    solver_example_shape sh = {shapes[s][0], shapes[s][1], shapes[s][2], shapes[s][3], 10, 5000, 0.3};
    solver_problem *p = solver_example_random(&sh, 100 + s);
    p->criterion.type = SOLVER_MINMAX;
    double *f = malloc(sizeof(double) * (size_t)p->n);
    solver_result a = solve_once(p, SOLVER_FAST, f), b = solve_once(p, SOLVER_IPOPT, NULL);
    assert_int_equal(a.status, SOLVER_OPTIMAL);
    assert_int_equal(b.status, SOLVER_OPTIMAL);
    if (fabs(a.objective - b.objective) > 1e-6 * b.objective)
      fail_msg("min/max optimum GLPK %.12g Ipopt %.12g", a.objective, b.objective);
    assert_true(a.kkt_primal < 1e-9);
    assert_true(b.kkt_primal < 1e-8);
    assert_true(a.kkt_stationarity < 1e-8);
    assert_true(a.kkt_complementarity < 1e-8);
    for (int i = 0; i < p->n; i++)
      if (p->kind[i] == SOLVER_UNILATERAL) assert_true(f[i] / p->strength[i] <= a.objective * (1 + 1e-9));
    p->criterion.type = SOLVER_POLYNOMIAL;
    double *fp = malloc(sizeof(double) * (size_t)p->n);
    solver_result c = solve_once(p, SOLVER_FAST, fp);
    double amax = 0;
    for (int i = 0; i < p->n; i++)
      if (p->kind[i] == SOLVER_UNILATERAL) amax = fmax(amax, fp[i] / p->strength[i]);
    assert_true(amax >= a.objective * (1 - 1e-9));
    assert_int_equal(c.status, SOLVER_OPTIMAL);
    free(f);
    free(fp);
    solver_problem_destroy(p);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(by_hand),
      cmocka_unit_test(random_against_ipopt),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
