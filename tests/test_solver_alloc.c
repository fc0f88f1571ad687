/* The recruitment solver allocates nothing in the frame loop, on any path: a workspace is
 * created for a problem, a first frame solved, then the values (C, d, strengths) change
 * over NFRAME frames and every later frame must make no allocation of hexi's own — for the
 * fast polynomial path, Ipopt, the min/max LP, the frame policy's fallback to Ipopt (forced
 * with max_iter 1) and its infeasibility diagnosis (the phase-1 LP), through solver_solve and
 * solver_solve_frame. Allocations inside the bracketed calls into Ipopt and GLPK are the
 * libraries' working memory and are counted apart (alloc_count.h). Every result is checked
 * too: optimal with small KKT residuals, or infeasible with the same rows named. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "alloc_count.h"
#include "solver/solver.h"

#define NFRAME 20
#define KKT_TOL 1e-8
/* min/max: GLPK's duals of these degenerate LPs meet the stationarity condition
 * (sum of (N c^T lambda)^+ = 1) only to ~1e-8 on some frames */
#define KKT_TOL_MINMAX 1e-7
#define OBJ_REL_TOL 1e-6
#define FRAMES_DIR HEXI_DATA_DIR "/../tests/data/"

/* ---------------------------------------------------------------- frames */

/* A problem whose values move from frame to frame around the ones it was made with. */
typedef struct frames {
  solver_problem *p;
  double *val0, *d0, *s0; /* the values of frame 0 */
  int vary_strength;      /* strengths move too */
} frames;

static frames frames_of(solver_problem *p, int vary_strength) {
  frames F = {p, NULL, NULL, NULL, vary_strength};
  int nnz = p->col_start[p->n];
  F.val0 = malloc(sizeof(double) * (size_t)(nnz + 1));
  F.d0 = malloc(sizeof(double) * (size_t)p->m);
  F.s0 = malloc(sizeof(double) * (size_t)p->n);
  assert_non_null(F.val0);
  assert_non_null(F.d0);
  assert_non_null(F.s0);
  memcpy(F.val0, p->val, sizeof(double) * (size_t)nnz);
  memcpy(F.d0, p->d, sizeof(double) * (size_t)p->m);
  memcpy(F.s0, p->strength, sizeof(double) * (size_t)p->n);
  return F;
}

static solver_problem *random_problem(int m, int nmuscle, int ncontact, int nfree, unsigned long long seed) {
  solver_example_shape sh = {m, nmuscle, ncontact, nfree, 10, 5000, 0.3};
  solver_problem *p = solver_example_random(&sh, seed);
  assert_non_null(p);
  return p;
}

/* Frame k's values: coefficients within 1 %, loads within 2 %, strengths within 1 %. */
static void frame_values(frames *F, int k) {
  solver_problem *p = F->p;
  for (int e = 0; e < p->col_start[p->n]; e++) p->val[e] = F->val0[e] * (1 + 0.01 * sin(0.7 * k + e));
  for (int j = 0; j < p->m; j++) p->d[j] = F->d0[j] * (1 + 0.02 * sin(0.3 * k + j));
  if (F->vary_strength)
    for (int i = 0; i < p->n; i++) p->strength[i] = F->s0[i] * (1 + 0.01 * sin(0.9 * k + 2 * i));
}

static void frames_free(frames *F) {
  free(F->val0);
  free(F->d0);
  free(F->s0);
  solver_problem_destroy(F->p);
}

/* ---------------------------------------------------------------- the audit */

/* Whether allocations are seen in this build; in a normal build they must be (the counter
 * is checked on a malloc of its own), so only a build without any way to count can skip. */
static int audit_works(void) {
  if (alloc_count_available() == ALLOC_COUNT_NONE) return 0;
  assert_true(alloc_count_selftest());
  return 1;
}

/* At the end of a test whose solves ran but could not be counted. */
static void skip_unless_counted(int counted) {
  if (!counted) {
    print_message("allocation audit skipped: %s\n", alloc_count_why());
    skip();
  }
}

typedef enum via { VIA_SOLVE, VIA_FRAME } via;
static const char *const VIA_NAME[2] = {"solver_solve", "solver_solve_frame"};

typedef void (*result_check)(const solver_problem *p, const solver_result *r, void *ctx);

typedef struct loop_stats {
  long first_hexi, first_library; /* allocations of the first frame */
  long library;                   /* library allocations of the later frames */
  int fell_back;                  /* frames the policy handed to Ipopt */
} loop_stats;

/* Solve NFRAME frames of F in ws with opt through v; every frame's result goes to check;
 * every frame after the first must allocate nothing of hexi's own. next: the problem of
 * frame k when the frames are different problem objects of one pattern (NULL: F->p with
 * frame_values). */
static loop_stats run_frames(const char *what, frames *F, solver_problem *(*next)(int k), solver_workspace *ws,
                             const solver_options *opt, via v, result_check check, void *ctx, int counted) {
  loop_stats s = {0, 0, 0, 0};
  for (int k = 0; k < NFRAME; k++) {
    solver_problem *p = next ? next(k) : F->p;
    if (!next) frame_values(F, k);
    solver_result r;
    hexi_error err;
    hexi_error_clear(&err);
    int fell_back = 0;
    alloc_count_reset();
    hexi_status st = v == VIA_SOLVE ? solver_solve(p, opt, ws, &r, &err)
                                    : solver_solve_frame(p, opt, ws, &r, &fell_back, &err);
    long hexi = alloc_count_get(), library = alloc_count_library();
    if (st) fail_msg("%s via %s, frame %d: %s", what, VIA_NAME[v], k, err.msg);
    check(p, &r, ctx);
    s.fell_back += fell_back;
    if (k == 0) {
      s.first_hexi = hexi;
      s.first_library = library;
    } else {
      s.library += library;
      if (counted && hexi != 0)
        fail_msg("%s via %s: frame %d made %ld allocations of hexi's own (the first frame %ld)", what, VIA_NAME[v],
                 k, hexi, s.first_hexi);
    }
  }
  if (counted)
    print_message("%s via %s: first frame %ld hexi / %ld library allocations; later %d frames 0 hexi / %ld library\n",
                  what, VIA_NAME[v], s.first_hexi, s.first_library, NFRAME - 1, s.library);
  return s;
}

/* ---------------------------------------------------------------- result checks */

typedef struct expect {
  solver_method method;
  double kkt_tol;
} expect;

static void check_optimal(const solver_problem *p, const solver_result *r, void *ctx) {
  const expect *e = ctx;
  assert_int_equal(r->status, SOLVER_OPTIMAL);
  assert_int_equal(r->method, e->method);
  if (r->kkt_primal > e->kkt_tol || r->kkt_stationarity > e->kkt_tol || r->kkt_complementarity > e->kkt_tol)
    fail_msg("%s: KKT primal %.3g stationarity %.3g complementarity %.3g above %.0e", solver_method_name(r->method),
             r->kkt_primal, r->kkt_stationarity, r->kkt_complementarity, e->kkt_tol);
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) assert_true(r->f[i] >= 0);
}

/* Infeasible frames: the rows named in each frame, recorded by the first run over the
 * frames and compared by every later one (same loads, same LP, same rows). */
typedef struct expect_rows {
  solver_method method;
  int recorded; /* frames recorded */
  int frame;    /* frame of this run */
  int nrow[NFRAME];
  int row[NFRAME][64];
} expect_rows;

static void check_infeasible(const solver_problem *p, const solver_result *r, void *ctx) {
  expect_rows *e = ctx;
  assert_int_equal(r->status, SOLVER_INFEASIBLE);
  assert_int_equal(r->method, e->method);
  assert_true(r->ninfeasible_row > 0 && r->ninfeasible_row <= 64);
  int k = e->frame++ % NFRAME;
  if (e->recorded < NFRAME) {
    e->nrow[k] = r->ninfeasible_row;
    memcpy(e->row[k], r->infeasible_row, sizeof(int) * (size_t)r->ninfeasible_row);
    e->recorded++;
    return;
  }
  assert_int_equal(r->ninfeasible_row, e->nrow[k]);
  assert_memory_equal(r->infeasible_row, e->row[k], sizeof(int) * (size_t)e->nrow[k]);
}

static solver_workspace *workspace(const solver_problem *p) {
  hexi_error err;
  hexi_error_clear(&err);
  solver_workspace *ws = solver_workspace_create(p, &err);
  if (!ws) fail_msg("%s", err.msg);
  return ws;
}

/* ---------------------------------------------------------------- fast polynomial path */

static void fast_path(void **state) {
  (void)state;
  int counted = audit_works();
  frames F = frames_of(random_problem(60, 150, 700, 40, 501), 1);
  solver_options opt = solver_options_default();
  expect e = {SOLVER_FAST, KKT_TOL};
  for (int v = 0; v < 2; v++) {
    solver_workspace *ws = workspace(F.p);
    loop_stats s = run_frames("fast path", &F, NULL, ws, &opt, (via)v, check_optimal, &e, counted);
    assert_int_equal(s.fell_back, 0);
    if (counted) assert_int_equal(s.library, 0); /* no library is called on this path */
    solver_workspace_destroy(ws);
  }
  frames_free(&F);
  skip_unless_counted(counted);
}

/* Real frames: the squat frames of tests/test_solver_real.c (gait2392, 72 x 153, one pattern)
 * in turn, warm-started from each other in one workspace. */
enum { NREAL = 4 };
static solver_problem *real[NREAL];
static solver_problem *real_frame(int k) { return real[k % NREAL]; }

static void load_real(void) {
  static const char *const name[NREAL] = {"squat_frame001.json", "squat_frame004.json", "squat_frame172.json",
                                          "squat_balanced_frame160.json"};
  for (int k = 0; k < NREAL; k++) {
    char path[1024];
    snprintf(path, sizeof path, FRAMES_DIR "%s", name[k]);
    hexi_error err;
    hexi_error_clear(&err);
    if (solver_problem_read_json(path, &real[k], &err)) fail_msg("%s", err.msg);
  }
}

static void free_real(void) {
  for (int k = 0; k < NREAL; k++) solver_problem_destroy(real[k]), real[k] = NULL;
}

static void fast_path_real_frames(void **state) {
  (void)state;
  int counted = audit_works();
  load_real();
  solver_options opt = solver_options_default();
  expect e = {SOLVER_FAST, KKT_TOL};
  for (int v = 0; v < 2; v++) {
    solver_workspace *ws = workspace(real[0]);
    loop_stats s = run_frames("fast path, squat frames", NULL, real_frame, ws, &opt, (via)v, check_optimal, &e, counted);
    assert_int_equal(s.fell_back, 0);
    solver_workspace_destroy(ws);
  }
  free_real();
  skip_unless_counted(counted);
}

/* ---------------------------------------------------------------- Ipopt */

/* Ipopt's optimum equals the fast path's, solved in a workspace of its own (outside the
 * counted call). */
typedef struct against_fast {
  expect e;
  solver_workspace *fast_ws;
} against_fast;

static void check_against_fast(const solver_problem *p, const solver_result *r, void *ctx) {
  against_fast *a = ctx;
  check_optimal(p, r, &a->e);
  double obj = r->objective;
  solver_result rf;
  hexi_error err;
  hexi_error_clear(&err);
  solver_options opt = solver_options_default();
  assert_int_equal(solver_solve(p, &opt, a->fast_ws, &rf, &err), HEXI_OK);
  assert_int_equal(rf.status, SOLVER_OPTIMAL);
  if (fabs(rf.objective - obj) > OBJ_REL_TOL * fabs(obj))
    fail_msg("objective Ipopt %.15g fast %.15g", obj, rf.objective);
}

static void ipopt_path(void **state) {
  (void)state;
  int counted = audit_works();
  frames F = frames_of(random_problem(36, 10, 90, 24, 502), 1);
  solver_options opt = solver_options_default();
  opt.method = SOLVER_IPOPT;
  for (int v = 0; v < 2; v++) {
    solver_workspace *ws = workspace(F.p);
    against_fast a = {{SOLVER_IPOPT, KKT_TOL}, workspace(F.p)};
    loop_stats s = run_frames("Ipopt", &F, NULL, ws, &opt, (via)v, check_against_fast, &a, counted);
    if (counted) assert_true(s.library > 0); /* Ipopt ran, and its working memory was told apart */
    solver_workspace_destroy(a.fast_ws);
    solver_workspace_destroy(ws);
  }
  frames_free(&F);
  skip_unless_counted(counted);
}

/* A change of the activation bounds between frames: Ipopt's problem is created again
 * (Ipopt cannot change bounds), inside the library call; still nothing of hexi's. */
static void ipopt_upper_change(void **state) {
  (void)state;
  int counted = audit_works();
  frames F = frames_of(random_problem(36, 10, 90, 24, 503), 0);
  solver_options opt = solver_options_default();
  opt.method = SOLVER_IPOPT;
  solver_workspace *ws = workspace(F.p), *fast_ws = workspace(F.p);
  against_fast a = {{SOLVER_IPOPT, KKT_TOL}, fast_ws};
  for (int k = 0; k < 6; k++) {
    frame_values(&F, k);
    for (int i = 0; i < F.p->n; i += 5)
      if (F.p->kind[i] == SOLVER_UNILATERAL) F.p->upper[i] = k % 2 ? 0.25 : INFINITY;
    solver_result r;
    hexi_error err;
    hexi_error_clear(&err);
    alloc_count_reset();
    assert_int_equal(solver_solve_frame(F.p, &opt, ws, &r, NULL, &err), HEXI_OK);
    long hexi = alloc_count_get();
    if (counted && k > 0 && hexi) fail_msg("frame %d, upper bounds changed: %ld allocations of hexi's own", k, hexi);
    check_against_fast(F.p, &r, &a);
  }
  solver_workspace_destroy(fast_ws);
  solver_workspace_destroy(ws);
  frames_free(&F);
  skip_unless_counted(counted);
}

/* ---------------------------------------------------------------- min/max */

static void minmax_path(void **state) {
  (void)state;
  int counted = audit_works();
  frames F = frames_of(random_problem(36, 10, 90, 24, 504), 1);
  F.p->criterion.type = SOLVER_MINMAX;
  solver_options opt = solver_options_default();
  expect e = {SOLVER_FAST, KKT_TOL_MINMAX};
  for (int v = 0; v < 2; v++) {
    solver_workspace *ws = workspace(F.p);
    loop_stats s = run_frames("min/max LP", &F, NULL, ws, &opt, (via)v, check_optimal, &e, counted);
    assert_int_equal(s.fell_back, 0);
    if (counted) assert_true(s.first_library > 0); /* GLPK ran inside the brackets */
    solver_workspace_destroy(ws);
  }
  frames_free(&F);
  skip_unless_counted(counted);
}

static void minmax_real_frames(void **state) {
  (void)state;
  int counted = audit_works();
  load_real();
  for (int k = 0; k < NREAL; k++) real[k]->criterion.type = SOLVER_MINMAX;
  solver_options opt = solver_options_default();
  expect e = {SOLVER_FAST, KKT_TOL_MINMAX};
  solver_workspace *ws = workspace(real[0]);
  run_frames("min/max LP, squat frames", NULL, real_frame, ws, &opt, VIA_FRAME, check_optimal, &e, counted);
  solver_workspace_destroy(ws);
  free_real();
  skip_unless_counted(counted);
}

/* ---------------------------------------------------------------- the frame policy */

/* max_iter 1: the fast path stops short on every frame, the phase-1 LP finds the frame
 * feasible and Ipopt solves it; the fallback allocates nothing after its first use. */
static void fallback_to_ipopt(void **state) {
  (void)state;
  int counted = audit_works();
  frames F = frames_of(random_problem(36, 10, 90, 24, 505), 1);
  solver_options opt = solver_options_default();
  opt.max_iter = 1;
  solver_workspace *ws = workspace(F.p);
  against_fast a = {{SOLVER_IPOPT, KKT_TOL}, workspace(F.p)};
  loop_stats s = run_frames("fast -> phase-1 LP -> Ipopt", &F, NULL, ws, &opt, VIA_FRAME, check_against_fast, &a,
                            counted);
  assert_int_equal(s.fell_back, NFRAME);
  solver_workspace_destroy(a.fast_ws);
  solver_workspace_destroy(ws);
  frames_free(&F);
  skip_unless_counted(counted);
}

/* Activation bounds no admissible f can meet the loads with: the fast path stops short and
 * the phase-1 LP names the rows (polynomial); GLPK finds no feasible point and the phase-1
 * LP names the same rows (min/max). */
static void infeasible_diagnosis(void **state) {
  (void)state;
  int counted = audit_works();
  frames F = frames_of(random_problem(36, 10, 90, 24, 506), 0);
  for (int i = 0; i < F.p->n; i++)
    if (F.p->kind[i] == SOLVER_UNILATERAL) F.p->upper[i] = 1e-3;
  solver_options opt = solver_options_default();
  static expect_rows rows; /* the polynomial run records, the min/max runs compare */
  memset(&rows, 0, sizeof rows);
  rows.method = SOLVER_FAST;
  solver_workspace *ws = workspace(F.p);
  loop_stats s = run_frames("fast -> phase-1 LP, infeasible", &F, NULL, ws, &opt, VIA_FRAME, check_infeasible, &rows,
                            counted);
  assert_int_equal(s.fell_back, 0);
  F.p->criterion.type = SOLVER_MINMAX;
  for (int v = 0; v < 2; v++)
    run_frames("min/max LP -> phase-1 LP, infeasible", &F, NULL, ws, &opt, (via)v, check_infeasible, &rows, counted);
  assert_int_equal(rows.frame, 3 * NFRAME);
  solver_workspace_destroy(ws);
  frames_free(&F);
  skip_unless_counted(counted);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fast_path),
      cmocka_unit_test(fast_path_real_frames),
      cmocka_unit_test(ipopt_path),
      cmocka_unit_test(ipopt_upper_change),
      cmocka_unit_test(minmax_path),
      cmocka_unit_test(minmax_real_frames),
      cmocka_unit_test(fallback_to_ipopt),
      cmocka_unit_test(infeasible_diagnosis),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
