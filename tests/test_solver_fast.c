/* The fast recruitment path against Ipopt and against hand-derived solutions:
 * agreement on random problems shaped like hexi's, KKT residuals, p = 2 by hand, warm
 * starts, strength 0, untouched unknowns, reactions by least squares, determinism,
 * infeasibility, and the min/max criterion (GLPK against Ipopt and by hand). */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "solver/solver.h"

#define OBJ_REL_TOL 1e-6
#define ACT_TOL 1e-5
#define KKT_TOL 1e-8

typedef struct solved {
  solver_result res;
  double *f, *act, *lambda;
  int rows[8]; /* first infeasible rows */
} solved;

/* Solve with a fresh workspace through the frame policy (solver_solve_frame, as hexi's
 * commands do) and keep copies of the arrays. */
static solved solve_copy(const solver_problem *p, solver_method method) {
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(p, &err);
  assert_non_null(ws);
  solver_options opt = solver_options_default();
  opt.method = method;
  solved s;
  assert_int_equal(solver_solve_frame(p, &opt, ws, &s.res, NULL, &err), HEXI_OK);
  s.f = malloc(sizeof(double) * (size_t)p->n);
  s.act = malloc(sizeof(double) * (size_t)p->n);
  s.lambda = malloc(sizeof(double) * (size_t)p->m);
  memcpy(s.f, s.res.f, sizeof(double) * (size_t)p->n);
  memcpy(s.act, s.res.activation, sizeof(double) * (size_t)p->n);
  memcpy(s.lambda, s.res.multiplier, sizeof(double) * (size_t)p->m);
  s.res.f = s.f;
  s.res.activation = s.act;
  s.res.multiplier = s.lambda;
  for (int k = 0; k < s.res.ninfeasible_row && k < 8; k++) s.rows[k] = s.res.infeasible_row[k];
  s.res.infeasible_row = s.rows;
  solver_workspace_destroy(ws);
  return s;
}

static void solved_free(solved *s) {
  free(s->f);
  free(s->act);
  free(s->lambda);
}

/* p copied into a problem with extra_m more (empty) rows, extra_n more (empty, unilateral)
 * columns and room for extra_nnz more entries; the new columns start at p's end. */
static solver_problem *grown_copy(const solver_problem *p, int extra_m, int extra_n, int extra_nnz) {
  int n = p->n, nnz = p->col_start[n];
  solver_problem *q = solver_problem_create(p->m + extra_m, n + extra_n, nnz + extra_nnz);
  assert_non_null(q);
  memcpy(q->col_start, p->col_start, sizeof(int) * (size_t)(n + 1));
  for (int i = n + 1; i <= n + extra_n; i++) q->col_start[i] = nnz;
  memcpy(q->row, p->row, sizeof(int) * (size_t)nnz);
  memcpy(q->val, p->val, sizeof(double) * (size_t)nnz);
  memcpy(q->d, p->d, sizeof(double) * (size_t)p->m);
  memcpy(q->kind, p->kind, sizeof(int) * (size_t)n);
  memcpy(q->strength, p->strength, sizeof(double) * (size_t)n);
  memcpy(q->upper, p->upper, sizeof(double) * (size_t)n);
  return q;
}

static void assert_kkt(const solver_result *r) {
  if (r->kkt_primal > KKT_TOL || r->kkt_stationarity > KKT_TOL || r->kkt_complementarity > KKT_TOL)
    fail_msg("%s: KKT primal %.3g stationarity %.3g complementarity %.3g above %.0e", solver_method_name(r->method),
             r->kkt_primal, r->kkt_stationarity, r->kkt_complementarity, KKT_TOL);
}

/* Fast and Ipopt agree on p's objective (relative) and activations (absolute). */
static void assert_agree(const solver_problem *p) {
  solved a = solve_copy(p, SOLVER_FAST), b = solve_copy(p, SOLVER_IPOPT);
  assert_int_equal(a.res.status, SOLVER_OPTIMAL);
  assert_int_equal(b.res.status, SOLVER_OPTIMAL);
  assert_kkt(&a.res);
  assert_kkt(&b.res);
  double rel = fabs(a.res.objective - b.res.objective) / fmax(fabs(b.res.objective), 1e-300);
  if (rel > OBJ_REL_TOL) fail_msg("objective fast %.15g ipopt %.15g (rel %.3g)", a.res.objective, b.res.objective, rel);
  for (int i = 0; i < p->n; i++)
    if (fabs(a.act[i] - b.act[i]) > ACT_TOL)
      fail_msg("unknown %d (%s, N %g): activation fast %.10g ipopt %.10g", i, p->name[i] ? p->name[i] : "", p->strength[i],
               a.act[i], b.act[i]);
  solved_free(&a);
  solved_free(&b);
}

static void random_agree_impl(int m, int nmuscle, int ncontact, int nfree, double power, double smin, double smax,
                              unsigned long long seed) {
  solver_example_shape sh = {m, nmuscle, ncontact, nfree, smin, smax, 0.3};
  solver_problem *p = solver_example_random(&sh, seed);
  assert_non_null(p);
  p->criterion.power = power;
  assert_agree(p);
  solver_problem_destroy(p);
}

static void random_small(void **state) {
  random_agree_impl(6, 6, 2, 2, 3, 10, 1000, 1);
  random_agree_impl(12, 10, 10, 4, 3, 10, 1000, 2);
  random_agree_impl(36, 60, 140, 24, 3, 10, 5000, 3);
}

static void random_powers(void **state) {
  const double powers[] = {1.5, 2, 2.5, 4, 5};
  for (int k = 0; k < 5; k++) random_agree_impl(36, 50, 200, 24, powers[k], 10, 5000, 10 + k);
}

static void random_medium(void **state) {
  random_agree_impl(60, 150, 850, 40, 3, 10, 6000, 21);
  random_agree_impl(100, 300, 1200, 70, 3, 5, 6000, 22);
}

static void random_large(void **state) {
  random_agree_impl(120, 400, 4520, 80, 3, 10, 6000, 31);
}

/* As many unilateral unknowns as equations left after the reactions (30 for 30): the
 * fast path may stall here and falls back to Ipopt; either way the result is the optimum. */
static void square_reduced_problem(void **state) {
  random_agree_impl(100, 3, 27, 70, 3, 10, 6000, 20260102);
  random_agree_impl(36, 2, 10, 24, 3, 10, 6000, 7);
}

/* Strengths from 1e-3 N to 1e5 N in one problem: both paths meet KKT, agree on the objective,
 * and on the activations of every unknown whose activation matters (Ipopt's interior point
 * leaves ~sqrt(barrier) on elements that are almost exactly at their switching point). */
static void strength_range(void **state) {
  solver_example_shape sh = {36, 60, 300, 24, 1e-3, 1e5, 0.3};
  solver_problem *p = solver_example_random(&sh, 41);
  solved a = solve_copy(p, SOLVER_FAST), b = solve_copy(p, SOLVER_IPOPT);
  assert_int_equal(a.res.status, SOLVER_OPTIMAL);
  assert_int_equal(b.res.status, SOLVER_OPTIMAL);
  assert_kkt(&a.res);
  assert_kkt(&b.res);
  assert_true(fabs(a.res.objective - b.res.objective) <= OBJ_REL_TOL * b.res.objective);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) assert_true(fabs(a.act[i] - b.act[i]) <= 1e-4);
  solved_free(&a);
  solved_free(&b);
  solver_problem_destroy(p);
}

/* p = 2, by hand. Unknowns f1, f2 (N1 = 10 N, N2 = 20 N), reaction r:
 *   f1 + f2      = 10
 *   f2 - f1 + r  = 5
 * The reaction takes the second row whatever f is, so f minimises (f1/10)^2 + (f2/20)^2 on
 * f1 + f2 = 10: f_i = 10 N_i^2 / (N1^2 + N2^2) = (2, 8) N, r = 5 - 8 + 2 = -1 N, and the
 * multiplier of row 1 is d(objective)/d(d1) = 2 d1 / (N1^2 + N2^2) = 0.04 per N. */
static solver_problem *hand_problem(void) {
  solver_problem *p = solver_problem_create(2, 3, 5);
  int cs[] = {0, 2, 4, 5};
  int rows[] = {0, 1, 0, 1, 1};
  double vals[] = {1, -1, 1, 1, 1};
  memcpy(p->col_start, cs, sizeof cs);
  memcpy(p->row, rows, sizeof rows);
  memcpy(p->val, vals, sizeof vals);
  p->d[0] = 10;
  p->d[1] = 5;
  p->strength[0] = 10;
  p->strength[1] = 20;
  p->kind[2] = SOLVER_FREE;
  p->criterion.power = 2;
  return p;
}

static void quadratic_by_hand(void **state) {
  solver_problem *p = hand_problem();
  for (int method = 0; method < 2; method++) {
    solved s = solve_copy(p, (solver_method)method);
    assert_int_equal(s.res.status, SOLVER_OPTIMAL);
    assert_true(fabs(s.f[0] - 2) < 1e-8);
    assert_true(fabs(s.f[1] - 8) < 1e-8);
    assert_true(fabs(s.f[2] + 1) < 1e-8);
    assert_true(fabs(s.lambda[0] - 0.04) < 1e-9);
    assert_true(fabs(s.lambda[1]) < 1e-9);
    assert_true(fabs(s.res.objective - 0.2) < 1e-9);
    solved_free(&s);
  }
  /* An upper bound a1 <= 0.1 holds f1 at 1 N, f2 = 9 N. */
  p->upper[0] = 0.1;
  for (int method = 0; method < 2; method++) {
    solved s = solve_copy(p, (solver_method)method);
    assert_int_equal(s.res.status, SOLVER_OPTIMAL);
    assert_true(fabs(s.f[0] - 1) < 1e-8);
    assert_true(fabs(s.f[1] - 9) < 1e-8);
    solved_free(&s);
  }
  /* d1 = -3 cannot be pushed by f1 + f2 >= 0: infeasible in row 0 only (r balances row 1). */
  p->upper[0] = INFINITY;
  p->d[0] = -3;
  for (int method = 0; method < 2; method++) {
    solved s = solve_copy(p, (solver_method)method);
    assert_int_equal(s.res.status, SOLVER_INFEASIBLE);
    assert_int_equal(s.res.ninfeasible_row, 1);
    assert_int_equal(s.res.infeasible_row[0], 0);
    solved_free(&s);
  }
  solver_problem_destroy(p);
}

/* Warm starts: a sequence of slowly changing loads solved in one workspace gives the cold
 * result of each frame. */
static void warm_equals_cold(void **state) {
  solver_example_shape sh = {60, 150, 700, 40, 10, 6000, 0.3};
  solver_problem *p = solver_example_random(&sh, 51);
  double *d0 = malloc(sizeof(double) * (size_t)p->m);
  memcpy(d0, p->d, sizeof(double) * (size_t)p->m);
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(p, &err);
  solver_options opt = solver_options_default();
  for (int frame = 0; frame < 10; frame++) {
    for (int j = 0; j < p->m; j++) p->d[j] = d0[j] * (1 + 0.02 * sin(0.3 * frame + j));
    solver_result warm;
    assert_int_equal(solver_solve(p, &opt, ws, &warm, &err), HEXI_OK);
    assert_int_equal(warm.status, SOLVER_OPTIMAL);
    assert_kkt(&warm);
    solved cold = solve_copy(p, SOLVER_FAST);
    assert_true(fabs(warm.objective - cold.res.objective) <= 1e-9 * cold.res.objective);
    for (int i = 0; i < p->n; i++) assert_true(fabs(warm.activation[i] - cold.act[i]) <= 1e-8);
    solved_free(&cold);
  }
  solver_workspace_destroy(ws);
  free(d0);
  solver_problem_destroy(p);
}

/* Strength 0 switches an element off (force exactly 0); an unknown no equation touches gets
 * 0 (unilateral: its cost; free: least squares takes the minimal basic solution). */
static void strength_zero_and_untouched(void **state) {
  solver_example_shape sh = {36, 50, 200, 24, 10, 5000, 0.3};
  solver_problem *p = solver_example_random(&sh, 61);
  /* load from a feasible f0 that keeps the switched-off elements at 0 */
  for (int i = 0; i < p->n; i += 7)
    if (p->kind[i] == SOLVER_UNILATERAL) p->strength[i] = 0;
  for (int j = 0; j < p->m; j++) p->d[j] = 0;
  for (int i = 0; i < p->n; i++) {
    double f0 = p->kind[i] == SOLVER_FREE ? 20.0 * sin(i) : 0.2 * p->strength[i] * (1 + sin(3.0 * i)) / 2;
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) p->d[p->row[k]] += p->val[k] * f0;
  }
  /* empty the columns of unknowns 3 (a muscle) and the last (a reaction) */
  int drop[2] = {3, p->n - 1};
  for (int q = 0; q < 2; q++) {
    int i = drop[q], len = p->col_start[i + 1] - p->col_start[i];
    for (int k = p->col_start[i]; k + len < p->col_start[p->n]; k++) {
      p->row[k] = p->row[k + len];
      p->val[k] = p->val[k + len];
    }
    for (int c = i + 1; c <= p->n; c++) p->col_start[c] -= len;
  }
  assert_agree(p);
  solved s = solve_copy(p, SOLVER_FAST);
  for (int i = 0; i < p->n; i += 7)
    if (p->kind[i] == SOLVER_UNILATERAL) assert_true(s.f[i] == 0.0);
  assert_true(s.f[3] == 0.0);
  assert_true(s.f[p->n - 1] == 0.0);
  solved_free(&s);
  solver_problem_destroy(p);
}

/* Reactions by least squares: unique reactions equal Ipopt's; a duplicated reaction column
 * (redundant, as in a closed loop of rigid joints) leaves the total the same, C f = d still
 * holds, and the two take the minimum-norm split: half each; a column duplicated at twice the
 * size (x1 u + x2 (2 u) = t) takes 1/5 and 2/5 of it. */
static void reactions_least_squares(void **state) {
  solver_example_shape sh = {36, 60, 200, 20, 10, 5000, 0.3};
  solver_problem *p = solver_example_random(&sh, 71);
  solved a = solve_copy(p, SOLVER_FAST), b = solve_copy(p, SOLVER_IPOPT);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_FREE) assert_true(fabs(a.f[i] - b.f[i]) <= 1e-6 * fmax(1, fabs(b.f[i])));
  /* duplicate the last reaction column */
  int n = p->n, last = n - 1, len = p->col_start[n] - p->col_start[last];
  solver_problem *q = grown_copy(p, 0, 1, len);
  memcpy(q->row + p->col_start[n], p->row + p->col_start[last], sizeof(int) * (size_t)len);
  memcpy(q->val + p->col_start[n], p->val + p->col_start[last], sizeof(double) * (size_t)len);
  q->col_start[n + 1] = p->col_start[n] + len;
  q->kind[n] = SOLVER_FREE;
  solved c = solve_copy(q, SOLVER_FAST);
  assert_int_equal(c.res.status, SOLVER_OPTIMAL);
  assert_kkt(&c.res);
  assert_true(c.res.reaction_residual < 1e-8 * fmax(1, fabs(p->d[0])) + 1e-7);
  assert_true(fabs(c.f[last] + c.f[n] - a.f[last]) <= 1e-6 * fmax(1, fabs(a.f[last])));
  assert_true(fabs(c.res.objective - a.res.objective) <= 1e-9 * a.res.objective);
  assert_true(fabs(a.f[last]) > 1e-3); /* the reaction carries something to split */
  assert_true(fabs(c.f[last] - 0.5 * a.f[last]) <= 1e-6 * fmax(1, fabs(a.f[last])));
  assert_true(fabs(c.f[n] - 0.5 * a.f[last]) <= 1e-6 * fmax(1, fabs(a.f[last])));
  for (int e = 0; e < len; e++) q->val[p->col_start[n] + e] *= 2.0;
  solved d = solve_copy(q, SOLVER_FAST);
  assert_int_equal(d.res.status, SOLVER_OPTIMAL);
  assert_true(fabs(d.f[last] - 0.2 * a.f[last]) <= 1e-6 * fmax(1, fabs(a.f[last])));
  assert_true(fabs(d.f[n] - 0.4 * a.f[last]) <= 1e-6 * fmax(1, fabs(a.f[last])));
  solved_free(&d);
  solved_free(&a);
  solved_free(&b);
  solved_free(&c);
  solver_problem_destroy(q);
  solver_problem_destroy(p);
}

/* Same instance, same bits: twice in fresh workspaces, and once more warm after a reset. */
static void deterministic(void **state) {
  solver_example_shape sh = {60, 150, 800, 40, 10, 6000, 0.3};
  solver_problem *p = solver_example_random(&sh, 81);
  solver_problem *p2 = solver_example_random(&sh, 81);
  assert_memory_equal(p->val, p2->val, sizeof(double) * (size_t)p->col_start[p->n]);
  solved a = solve_copy(p, SOLVER_FAST), b = solve_copy(p2, SOLVER_FAST);
  assert_memory_equal(a.f, b.f, sizeof(double) * (size_t)p->n);
  assert_memory_equal(a.lambda, b.lambda, sizeof(double) * (size_t)p->m);
  assert_true(memcmp(&a.res.objective, &b.res.objective, sizeof(double)) == 0);
  /* a workspace that solved something else, then was reset, gives the same bits again */
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(p, &err);
  solver_options opt = solver_options_default();
  solver_result r;
  for (int j = 0; j < p2->m; j++) p2->d[j] *= 1.01;
  assert_int_equal(solver_solve(p2, &opt, ws, &r, &err), HEXI_OK);
  solver_workspace_reset(ws);
  assert_int_equal(solver_solve(p, &opt, ws, &r, &err), HEXI_OK);
  assert_memory_equal(r.f, a.f, sizeof(double) * (size_t)p->n);
  assert_memory_equal(r.multiplier, a.lambda, sizeof(double) * (size_t)p->m);
  solver_workspace_destroy(ws);
  solved_free(&a);
  solved_free(&b);
  solver_problem_destroy(p);
  solver_problem_destroy(p2);
}

/* Infeasible: two extra rows a feasible problem cannot balance — row m pushed only by
 * elements that pull the wrong way, row m+1 by one element whose upper bound is too low. */
static void infeasible_rows(void **state) {
  solver_example_shape sh = {36, 60, 200, 24, 10, 5000, 0.3};
  solver_problem *p = solver_example_random(&sh, 91);
  solver_problem *q = grown_copy(p, 2, 3, 3);
  int k = p->col_start[p->n];
  double vals[3] = {-1, -0.5, 1};
  int rows[3] = {p->m, p->m, p->m + 1};
  for (int c = 0; c < 3; c++) {
    q->row[k] = rows[c];
    q->val[k] = vals[c];
    k++;
    q->col_start[p->n + c + 1] = k;
    q->strength[p->n + c] = 100;
  }
  q->upper[p->n + 2] = 0.5; /* at most 50 N */
  q->d[p->m] = 20;
  q->d[p->m + 1] = 80;
  for (int method = 0; method < 2; method++) {
    solved s = solve_copy(q, (solver_method)method);
    assert_int_equal(s.res.status, SOLVER_INFEASIBLE);
    assert_int_equal(s.res.ninfeasible_row, 2);
    assert_int_equal(s.res.infeasible_row[0], p->m);
    assert_int_equal(s.res.infeasible_row[1], p->m + 1);
    assert_int_equal(s.res.method, (solver_method)method); /* the policy's diagnosis, not an Ipopt fallback */
    solved_free(&s);
  }
  /* the fast path alone does not diagnose: it stops short and says so */
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(q, &err);
  assert_non_null(ws);
  solver_result r;
  assert_int_equal(solver_solve(q, NULL, ws, &r, &err), HEXI_OK);
  assert_int_equal(r.status, SOLVER_MAX_ITER);
  assert_int_equal(r.method, SOLVER_FAST);
  assert_int_equal(r.ninfeasible_row, 0);
  solver_workspace_destroy(ws);
  solver_problem_destroy(q);
  solver_problem_destroy(p);
}

/* Rank-deficient C: a row repeated (with its load) changes nothing — the same forces, the
 * multipliers of the two copies sum to the original one. */
static void repeated_row(void **state) {
  solver_example_shape sh = {36, 50, 200, 24, 10, 5000, 0.3};
  solver_problem *p = solver_example_random(&sh, 111);
  int dup = 7, nnz = p->col_start[p->n], extra = 0;
  for (int k = 0; k < nnz; k++) extra += p->row[k] == dup;
  solver_problem *q = solver_problem_create(p->m + 1, p->n, nnz + extra);
  int k2 = 0;
  for (int i = 0; i < p->n; i++) {
    q->col_start[i] = k2;
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) {
      q->row[k2] = p->row[k];
      q->val[k2++] = p->val[k];
      if (p->row[k] == dup) {
        q->row[k2] = p->m;
        q->val[k2++] = p->val[k];
      }
    }
    q->kind[i] = p->kind[i];
    q->strength[i] = p->strength[i];
  }
  q->col_start[p->n] = k2;
  memcpy(q->d, p->d, sizeof(double) * (size_t)p->m);
  q->d[p->m] = p->d[dup];
  solved a = solve_copy(p, SOLVER_FAST), b = solve_copy(q, SOLVER_FAST);
  assert_int_equal(b.res.status, SOLVER_OPTIMAL);
  assert_kkt(&b.res);
  assert_true(fabs(a.res.objective - b.res.objective) <= 1e-9 * a.res.objective);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) assert_true(fabs(a.act[i] - b.act[i]) <= 1e-8);
  assert_true(fabs(b.lambda[dup] + b.lambda[p->m] - a.lambda[dup]) <= 1e-6 * fmax(1e-3, fabs(a.lambda[dup])));
  solved_free(&a);
  solved_free(&b);
  solver_problem_destroy(q);
  solver_problem_destroy(p);
}

/* The API refuses what JSON cannot even express: NaN strength, NaN coefficient, Inf load. */
static void check_refuses_nan(void **state) {
  solver_problem *p = hand_problem();
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_check(p, &err), HEXI_OK);
  p->strength[1] = NAN;
  assert_int_equal(solver_problem_check(p, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "strength"));
  p->strength[1] = 20;
  p->val[2] = NAN;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_check(p, &err), HEXI_EINPUT);
  p->val[2] = 1;
  p->d[1] = INFINITY;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_check(p, &err), HEXI_EINPUT);
  p->d[1] = 5;
  p->criterion.power = 1;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_check(p, &err), HEXI_EINPUT);
  solver_problem_destroy(p);
}

/* ---------------------------------------------------------------- min/max */

/* f1 + f2 + f3 = 10 with N = 10, 20, 30 N and a3 <= 0.1: the largest activation is least when
 * the unbounded two share it, 10 t + 20 t + 3 = 10, t = 7/30; f = (7/3, 14/3, 3) N. */
static void minmax_by_hand(void **state) {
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
    solved s = solve_copy(p, (solver_method)method);
    assert_int_equal(s.res.status, SOLVER_OPTIMAL);
    assert_true(fabs(s.res.objective - 7.0 / 30) < 1e-8);
    assert_true(fabs(s.f[0] - 7.0 / 3) < 1e-6);
    assert_true(fabs(s.f[1] - 14.0 / 3) < 1e-6);
    assert_true(fabs(s.f[2] - 3) < 1e-6);
    assert_true(s.res.kkt_primal < 1e-9);
    solved_free(&s);
  }
  solver_problem_destroy(p);
}

/* Random problems: the LP optimum from GLPK's simplex equals the one Ipopt finds with its
 * interior point, both balance C f = d, and no activation exceeds the optimum. The
 * polynomial optimum can only have a larger (or equal) largest activation. */
static void minmax_against_ipopt(void **state) {
  const int shapes[3][4] = {{12, 10, 20, 4}, {36, 60, 200, 24}, {60, 150, 600, 40}};
  for (int s = 0; s < 3; s++) {
    solver_example_shape sh = {shapes[s][0], shapes[s][1], shapes[s][2], shapes[s][3], 10, 5000, 0.3};
    solver_problem *p = solver_example_random(&sh, 100 + s);
    p->criterion.type = SOLVER_MINMAX;
    solved sa = solve_copy(p, SOLVER_FAST), sb = solve_copy(p, SOLVER_IPOPT);
    solver_result a = sa.res, b = sb.res;
    const double *f = sa.f;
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
    solved sc = solve_copy(p, SOLVER_FAST);
    solver_result c = sc.res;
    const double *fp = sc.f;
    double amax = 0;
    for (int i = 0; i < p->n; i++)
      if (p->kind[i] == SOLVER_UNILATERAL) amax = fmax(amax, fp[i] / p->strength[i]);
    assert_true(amax >= a.objective * (1 - 1e-9));
    assert_int_equal(c.status, SOLVER_OPTIMAL);
    solved_free(&sa);
    solved_free(&sb);
    solved_free(&sc);
    solver_problem_destroy(p);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(quadratic_by_hand),
      cmocka_unit_test(random_small),
      cmocka_unit_test(random_powers),
      cmocka_unit_test(random_medium),
      cmocka_unit_test(random_large),
      cmocka_unit_test(strength_range),
      cmocka_unit_test(square_reduced_problem),
      cmocka_unit_test(warm_equals_cold),
      cmocka_unit_test(strength_zero_and_untouched),
      cmocka_unit_test(reactions_least_squares),
      cmocka_unit_test(deterministic),
      cmocka_unit_test(infeasible_rows),
      cmocka_unit_test(repeated_row),
      cmocka_unit_test(check_refuses_nan),
      cmocka_unit_test(minmax_by_hand),
      cmocka_unit_test(minmax_against_ipopt),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
