/* solver_internal.h — private to solver/: the workspace layout and the entry points of
 * the individual methods. Not part of the public API. */
#ifndef HEXI_SOLVER_INTERNAL_H
#define HEXI_SOLVER_INTERNAL_H

#include "solver/solver.h"

/* The workspace: everything one worker needs to solve the problems of one pattern, built
 * once by solver_workspace_create (every array below comes from ws->arena) and then only
 * written into. What depends on the pattern (m, n, col_start, row, kind) — the groups of
 * columns, the free-column list, the pattern of B B^T, the layout of the Ipopt and GLPK
 * problems — is computed there and never re-checked per solve (solver.h states the
 * contract); what depends on the values is refilled by every solve.
 * Invariants between solves: have_prev says lambda_prev holds the multipliers of the last
 * optimal solve (original units); qr_valid says A_prev holds the scaled dense reaction
 * columns whose pivoted QR is in AR/tau/jpvt/Q; chol_valid says Hk holds a Cholesky factor
 * of a reduced Newton matrix of size chol_kd. */
struct solver_workspace {
  hexi_arena *arena;   /* owns every array of the workspace */
  /* the pattern it was built for */
  int m, n, nnz;       /* equations, unknowns, entries of C (col_start[n]) */
  int *pat_col_start, *pat_row, *pat_kind; /* a copy, compared with the problem's in debug builds only
                                            * (n+1), (nnz), (n) */
  /* results (what solver_result points to) */
  double *f;           /* N (n) */
  double *activation;  /* (n) */
  double *lambda;      /* objective per N (m) */
  int *infeasible_row; /* (m) */
  /* scaled problem: rows scaled by rscale, unilateral columns by their strength */
  double *rscale;      /* 1 / largest |N_i C_ji| (or |C_jr|) of row j (m) */
  double *rowmax;      /* scratch: largest |N_i C_ji| of each row, in ROWMAX_COPIES interleaved copies (copies x m) */
  double *dsc;         /* rscale .* d (m) */
  double *bval;        /* scaled entries: rscale[row] * N_i * C (unilateral), rscale[row] * C (free), at
                        * the positions of C; not kept for the columns of 12-row groups, which are
                        * scaled into bt (see colpos) (nnz) */
  int *free_col;       /* ids of the free unknowns with at least one entry, ascending (nfree) */
  int nfree;           /* how many (fixed by the pattern) */
  int *empty_unil;     /* ids of the unilateral unknowns without entries (nempty_unil of n) */
  int nempty_unil;
  /* dual Newton iteration, scaled units */
  double *lam, *lam_try, *dlam, *grad, *grad_try, *zg, *x, *rhs; /* (m; x: max(m, nfree_max)) */
  double *tval, *act_try;                                       /* (n) */
  double *H, *Hk, *HZ;  /* Hessian of the dual in row space (H), reduced (Hk, kd x kd), and (H Z)^T
                         * (HZ, kd x m with rows padded to whole 4-vectors; H itself when there are no
                         * reactions) (m x m each, HZ m x (m + SOLVER_PAD4)) */
  /* reactions: A = dense scaled reaction columns (m x nfree), pivoted QR A P = Q R */
  double *A, *A_prev;  /* this solve's and the factored solve's dense columns (m x nfree), column-major */
  double *AR;          /* dgeqp3 output for A_prev: R above the diagonal, reflectors below (m x nfree) */
  int nfree_qr;        /* number of columns of A_prev */
  double *tau;         /* Householder scalars (m) */
  double *tau_z;       /* when rank < nfree: scalars of the RZ factorisation [R11 R12] = [T 0] Z that dtzrzf
                        * leaves in the top rank rows of AR, for the minimum-norm reactions (m) */
  int *jpvt;           /* column pivots, 1-based as LAPACK returns them (nfree) */
  double *Q;           /* orthogonal factor, m x m column-major; columns rank..m-1 span null(A^T) */
  double *work;        /* LAPACK work (lwork) */
  int lwork;
  int qr_valid, rank;
  /* unilateral columns grouped by identical row pattern (contact elements between the same two
   * segments share one), so the dual and its Hessian work on small dense blocks; built by
   * solver_fast_analyse */
  int ngroup;
  int *group_start;    /* group g is group_col[group_start[g] .. group_start[g+1]) (n+1) */
  int *group_col;      /* column ids, grouped (n) */
  double *bt;          /* the scaled entries of the grouped columns, group by group: group g of k
                        * columns and len rows at bt_off[g], transposed (entry e of its q-th column at
                        * [e k + q]), or for 12-row groups column after column ([q len + e]) (nnz) */
  int *bt_off;         /* (n+1) */
  double *gt, *ga;     /* per-column scratch of one group (n, n + SOLVER_PAD4) */
  int *gidx;           /* per-column scratch of one group (n) */
  int *colpos;         /* where column i's scaled entries are in bt (its 12-row group's block), or -1:
                        * in bval (n) */
  int *other_col;      /* the columns not in a 12-row group, ascending (nother of n) */
  int nother;
  double *gbuf;        /* dense block of one group (GROUP_MAX_LEN^2 + 2 GROUP_MAX_LEN) */
  int *hpat_start, *hpat_row; /* the entries of B B^T that some group touches, by column: column j has
                               * rows hpat_row[hpat_start[j] .. hpat_start[j+1]) ascending (m+1), (m x m) */
  double *Zt;          /* Z^T, row k of Z contiguous and zero-padded to whole 4-vectors (solver_fast.c,
                         * ZT_STRIDE) (m x (m + SOLVER_PAD4)) */
  int chol_valid, chol_kd; /* Hk holds the Cholesky factor of the last regularised reduced Hessian (kd x kd) */
  int have_prev;
  double *lambda_prev; /* multipliers of the last solve, original units (m) */
  int have_prev2;
  double *lambda_prev2; /* multipliers of the solve before, original units (m) */
  /* the other methods' problems, laid out for the pattern with the workspace and built in
   * their library at their first use (solver_ipopt.c, solver_lp.c) */
  struct solver_ipopt_state *ipopt;
  struct solver_lp_state *lp;
};

/* Powers of the polynomial criterion without pow() for the common integer p (pow is most
 * of the cost of a dual evaluation otherwise). act_of_t: the minimiser (t/p)^(1/(p-1)) of
 * a^p - t a for t > 0; act_pow: a^p; act_curv: da/dt = a^(2-p) / (p (p-1)). */
static inline double solver_act_of_t(double t, double p) {
  if (p == 2.0) return 0.5 * t;
  if (p == 3.0) return sqrt(t * (1.0 / 3.0));
  if (p == 4.0) return cbrt(0.25 * t);
  if (p == 5.0) return sqrt(sqrt(0.2 * t));
  return pow(t / p, 1.0 / (p - 1.0));
}
static inline double solver_act_pow(double a, double p) {
  if (p == 2.0) return a * a;
  if (p == 3.0) return a * a * a;
  if (p == 4.0) return (a * a) * (a * a);
  if (p == 5.0) return (a * a) * (a * a) * a;
  return pow(a, p);
}
/* p a^(p-1), the derivative of a^p (a >= 0). */
static inline double solver_act_dpow(double a, double p) {
  if (p == 2.0) return 2.0 * a;
  if (p == 3.0) return 3.0 * (a * a);
  if (p == 4.0) return 4.0 * (a * a * a);
  if (p == 5.0) return 5.0 * ((a * a) * (a * a));
  return p * pow(a, p - 1.0);
}
static inline double solver_act_curv(double a, double p) {
  if (p == 2.0) return 0.5;
  if (p == 3.0) return 1.0 / (6.0 * a);
  if (p == 4.0) return 1.0 / (12.0 * a * a);
  if (p == 5.0) return 1.0 / (20.0 * a * a * a);
  return pow(a, 2.0 - p) / (p * (p - 1.0));
}

/* Copies of the row maxima that consecutive columns update in turn (prepare in solver_fast.c):
 * columns next to each other share rows, and one copy would make each update wait for the last. */
#define SOLVER_ROWMAX_COPIES 4

/* Room for padding rows of length <= m to whole 4-vectors. */
#define SOLVER_PAD4 4

/* Longest column handled as a dense block; longer columns are treated entry by entry. */
#define SOLVER_GROUP_MAX_LEN 48

/* The hot loops of the fast path are built twice, for AVX2 and for baseline x86-64, and the
 * loader picks one for the machine. Only element-wise loops vectorise (no FMA contraction
 * and no reassociation under -std=c11), so both builds give the same bits. */
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define SOLVER_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SOLVER_VECTOR_CLONES
#endif

/* Inlined even when large, so that a constant power specialises the body. */
#if defined(__GNUC__)
#define SOLVER_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SOLVER_ALWAYS_INLINE inline
#endif

/* Row scales: rscale[j] is the power of two nearest to 1 / (largest |N_i C_ji| of row j, with
 * N = 1 for free unknowns), 1 for an empty row. Powers of two scale exactly and do not move
 * when the coefficients change a little from frame to frame. */
void solver_row_scales(const solver_problem *p, double *rscale);
/* The scale of one row from its largest |N_i C_ji| (the rule above). */
double solver_row_scale_of(double rowmax);

/* The checks of solver_problem_check split by what they look at: the pattern (sizes,
 * column pointers, rows in range, kinds), checked once when a workspace is created, and the
 * values (finite C and d, strengths finite and >= 0, upper bounds > 0, the criterion),
 * checked by every solve. Same messages as solver_problem_check. */
hexi_status solver_problem_check_pattern(const solver_problem *prob, hexi_error *err);
hexi_status solver_problem_check_values(const solver_problem *prob, hexi_error *err);

/* Pattern analysis of the fast path (solver_fast.c), at workspace creation: groups of
 * columns with the same rows, where each column's scaled entries live, the pattern of
 * B B^T. keys (n) and hmark (m x m bytes) are scratch of the caller. */
struct solver_colkey {
  unsigned long long hash; /* of the column's length and rows */
  int col;
};
void solver_fast_analyse(const solver_problem *prob, solver_workspace *ws, struct solver_colkey *keys,
                         unsigned char *hmark);

/* Fast polynomial path (solver_fast.c): the dual Newton alone. Fills ws->f, activation,
 * lambda and res->status (SOLVER_OPTIMAL when converged, else SOLVER_MAX_ITER: it never
 * diagnoses infeasibility nor hands the frame to another method) and res->iterations. */
hexi_status solver_fast_poly(const solver_problem *prob, const solver_options *opt, solver_workspace *ws,
                             solver_result *res, hexi_error *err);

/* Ipopt path (solver_ipopt.c), polynomial and min/max. The state is laid out with the
 * workspace (solver_ipopt_state_create, from its arena) and holds one IpoptProblem per
 * criterion type, created at its first solve and reused; destroy frees those. diagnose: 1
 * to run the phase-1 LP when Ipopt fails (INFEASIBLE with rows named, or MAX_ITER), 0 when
 * the caller knows the problem is feasible (MAX_ITER). */
struct solver_ipopt_state *solver_ipopt_state_create(hexi_arena *arena, const solver_problem *prob);
void solver_ipopt_state_destroy(struct solver_ipopt_state *state);
hexi_status solver_ipopt_solve(const solver_problem *prob, const solver_options *opt, solver_workspace *ws,
                               int diagnose, solver_result *res, hexi_error *err);

/* LP paths (solver_lp.c, GLPK): min/max, and the phase-1 LP that names the rows that
 * cannot be balanced (fills ws->infeasible_row, res->ninfeasible_row and, as the closest
 * admissible forces, ws->f; adds its simplex iterations to res->iterations). *feasible = 1
 * when C f = d can be met. Both LPs are laid out with the workspace (index arrays from its
 * arena), created in GLPK at their first use and refilled by every later solve. */
struct solver_lp_state *solver_lp_state_create(hexi_arena *arena, const solver_problem *prob);
void solver_lp_state_destroy(struct solver_lp_state *state);
hexi_status solver_lp_minmax(const solver_problem *prob, solver_workspace *ws, solver_result *res, hexi_error *err);
hexi_status solver_lp_phase1(const solver_problem *prob, solver_workspace *ws, solver_result *res, int *feasible,
                             hexi_error *err);

/* Tolerance of the phase-1 LP: a row is unbalanced when its scaled residual exceeds this
 * times max(1, |scaled d_j|). */
#define SOLVER_INFEASIBLE_TOL 1e-7

#endif
