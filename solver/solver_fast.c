/* The fast path for the polynomial criterion: Newton on the concave dual in the space of
 * the equations, with the cost-free reactions eliminated.
 *
 * Scaled problem. Rows are scaled by rscale_j (largest |N_i C_ji| of the row becomes about 1,
 * by a power of two, see solver_row_scales) and
 * unilateral unknowns are written as activations a_i = f_i / N_i, so the columns are
 * b_i = rscale .* (N_i c_i) and the objective is sum a_i^p with 0 <= a_i <= U_i.
 *
 * Dual. For multipliers lambda (scaled rows) the Lagrangian separates per unknown; with
 * t_i = b_i^T lambda its minimiser is a_i(t) = min(U_i, (max(0, t_i)/p)^(1/(p-1))), and the
 * free reactions force A^T lambda = 0 (A = their scaled columns). So lambda = Z mu with Z an
 * orthonormal basis of null(A^T) from a pivoted QR of A, and the dual
 *     g(lambda) = lambda^T d - sum_i (t_i a_i - a_i^p)
 * is concave, C^1, with gradient d - B a(lambda) and Hessian -B W B^T, W = diag(da_i/dt_i).
 * Its maximiser gives the primal a; the reactions follow from A f_r = d - B a by least
 * squares with the same QR, and the least-squares residual is reported.
 *
 * Globalisation. da/dt = a^(2-p) / (p (p-1)) is unbounded as an element switches on (p > 2)
 * and zero while it is off, so the exact Hessian may be singular or arbitrarily large. Each
 * step solves (Z^T B W~ B^T Z + nu D) x = Z^T grad with W~ the curvature capped at a floor
 * activation (ACT_FLOOR_REL of the largest activation), D the largest diagonal, and nu a
 * Levenberg parameter that shrinks after near-full steps and grows after short ones; then a
 * line search on the concave phi(alpha) = g(lambda + alpha step) that asks for sufficient
 * increase (Armijo) and a halved slope (weak Wolfe), extending the step when the model was too
 * stiff (elements locked near their switching point) and taking safeguarded secant steps on
 * phi' when it was too soft (elements switching). With the capped, regularised matrices positive
 * definite and bounded, the directions are gradient-related, so every limit point of the
 * ascent is a maximiser of the concave dual (Bertsekas, Nonlinear Programming, Prop. 1.2.1).
 * Between Newton steps, chord steps reuse the last factorisation (kept across frames) while
 * they cut the residual tenfold. A dual that grows without bound along a ray means no
 * admissible f balances d: the iteration stops when lambda diverges. Whatever stopped it
 * short of convergence, the result is max_iter; the frame policy (solver_solve_frame in
 * solver_workspace.c) then lets the phase-1 LP name the rows or hands the frame to Ipopt. Where the
 * rounding of t = B^T lambda (large multipliers) keeps the residual above opt->tol, it is
 * accepted at its estimated floor and then polished in the primal (resid_floor, polish).
 *
 * Written by hand because no Debian library solves this dual structure: general NLP/QP
 * solvers work in the n-dimensional primal and are what this path is measured against. */
#include "solver/solver_internal.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

void dgeqp3_(const int *m, const int *n, double *a, const int *lda, int *jpvt, double *tau, double *work,
             const int *lwork, int *info);
void dtzrzf_(const int *m, const int *n, double *a, const int *lda, double *tau, double *work, const int *lwork,
             int *info);
void dormrz_(const char *side, const char *trans, const int *m, const int *n, const int *k, const int *l,
             const double *a, const int *lda, const double *tau, double *c, const int *ldc, double *work,
             const int *lwork, int *info);
void dorgqr_(const int *m, const int *n, const int *k, double *a, const int *lda, const double *tau, double *work,
             const int *lwork, int *info);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda, double *b,
             const int *ldb, int *info);
void dtrsv_(const char *uplo, const char *t, const char *diag, const int *n, const double *a, const int *lda,
            double *x, const int *incx);

#define RANK_TOL 1e-10        /* |R_kk| <= RANK_TOL |R_11|: reaction column k is redundant */
#define ACT_FLOOR_REL 1e-9    /* curvature of elements below this fraction of the largest activation is capped */
#define NU_INIT 1e-6          /* Levenberg parameter, relative to the largest diagonal of the reduced Hessian */
#define NU_MIN 1e-12
#define NU_MAX 1e6
#define ARMIJO 1e-4           /* sufficient increase fraction of the line search */
#define MAX_BACKTRACK 60      /* line-search evaluations before a step is declared failed */
#define LS_CURV 0.5           /* accept when |phi'(alpha)| <= LS_CURV phi'(0) */
#define LS_EXTEND 4.0         /* growth of alpha while phi still rises steeply */
#define LS_ALPHA_MAX 1e6      /* longest step tried, in Newton steps */
#define LS_SAFEGUARD 0.1      /* secant point kept this fraction away from the bracket ends */
#define LS_NEAR_FULL 0.25     /* a step at least this long counts as a good model: nu shrinks */
#define ROUNDOFF 1e-13        /* relative size of g below which increase is judged by the gradient norm */
#define CHORD_RATE 0.3        /* a chord step must cut the residual at least this much to be repeated */
#define STALL_WINDOW 25       /* every this many iterations the residual must have fallen ... */
#define STALL_FACTOR 0.5      /* ... below this fraction of its value a window earlier, */
#define STALL_GAIN 1e-6       /* ... or the dual have risen by this fraction of max(1, |g|) */
#define FLOOR_SAFETY 10.0     /* a residual within this factor of its roundoff floor (first-order estimate) ... */
#define FLOOR_CAP 3e-9        /* ... and below this counts as converged when the floor lies above opt->tol */
#define FLOOR_SLOW 0.1        /* the floor is looked at only after a step that cut the residual less than this */
#define FLOOR_PATIENCE 4      /* below FLOOR_CAP, this many steps in a row that together do not halve the residual
                                 mean the roundoff floor is reached even when its first-order estimate is lower */
#define POLISH_STEPS 3        /* primal corrections after convergence at the roundoff floor */
#define LAMBDA_DIVERGE 1e14   /* |scaled lambda| beyond this: the dual is unbounded (infeasible) */
#define GROUP_LEN_COMMON 12   /* rows of a contact element: its group block gets unrolled code */
#define ZT_STRIDE(kd) (((kd) + 3) / 4 * 4) /* row length of Zt and HZ: kd rounded up to whole 4-vectors */
#define CHOL_DOWNDATE_MIN 1e-12 /* a downdated pivot below this fraction of its square: the factor is lost */
#define BFGS_CURV_MIN 1e-10   /* y^T s below this times |y| |s|: no curvature along the step, no update */

/* x . y with four partial sums: the dependent chain of a plain loop (one add per entry)
 * is what limits a dual evaluation; the fixed order keeps results bit-reproducible. With GCC
 * or Clang the four sums are one vector (the same operations lane by lane, so the same
 * bits), which the compiler does not find by itself. */
#if defined(__GNUC__)
typedef double dot4_vec __attribute__((vector_size(4 * sizeof(double))));
/* 4-vectors are passed only to always-inlined helpers, so the ABI note GCC gives for the
 * baseline (non-AVX) clone does not apply. */
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
#endif
static inline double dot4(const double *x, const double *y, int len) {
  int e = 0;
#if defined(__GNUC__)
  dot4_vec acc = {0, 0, 0, 0};
  for (; e + 4 <= len; e += 4) {
    dot4_vec xv, yv;
    memcpy(&xv, x + e, sizeof xv);
    memcpy(&yv, y + e, sizeof yv);
    acc += xv * yv;
  }
  double s0 = acc[0], s1 = acc[1], s2 = acc[2], s3 = acc[3];
#else
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (; e + 4 <= len; e += 4) {
    s0 += x[e] * y[e];
    s1 += x[e + 1] * y[e + 1];
    s2 += x[e + 2] * y[e + 2];
    s3 += x[e + 3] * y[e + 3];
  }
#endif
  for (; e < len; e++) s0 += x[e] * y[e];
  return (s0 + s1) + (s2 + s3);
}

static int key_cmp(const void *a, const void *b) {
  const struct solver_colkey *x = a, *y = b;
  if (x->hash != y->hash) return x->hash < y->hash ? -1 : 1;
  return (x->col > y->col) - (x->col < y->col);
}

static int same_rows(const solver_problem *p, int i, int j) {
  int li = p->col_start[i + 1] - p->col_start[i], lj = p->col_start[j + 1] - p->col_start[j];
  return li == lj && !memcmp(p->row + p->col_start[i], p->row + p->col_start[j], sizeof(int) * (size_t)li);
}

/* Pattern analysis, once per workspace (solver_workspace_create): group the non-empty
 * unilateral columns by row pattern, say where each column's scaled entries live, list the
 * free columns with entries and the empty unilateral ones, and find the entries of B B^T
 * that some group touches. Deterministic: groups ordered by pattern hash, columns by id. */
void solver_fast_analyse(const solver_problem *p, solver_workspace *ws, struct solver_colkey *keys,
                         unsigned char *hmark) {
  int n = p->n;
  ws->nfree = ws->nempty_unil = 0;
  for (int i = 0; i < n; i++) {
    int empty = p->col_start[i + 1] == p->col_start[i];
    if (p->kind[i] == SOLVER_FREE && !empty) ws->free_col[ws->nfree++] = i;
    if (p->kind[i] == SOLVER_UNILATERAL && empty) ws->empty_unil[ws->nempty_unil++] = i;
  }
  int nk = 0;
  for (int i = 0; i < n; i++) {
    if (p->kind[i] != SOLVER_UNILATERAL || p->col_start[i + 1] == p->col_start[i]) continue;
    unsigned long long h = 1469598103934665603ULL; /* FNV-1a over the length and rows */
    h = (h ^ (unsigned long long)(p->col_start[i + 1] - p->col_start[i])) * 1099511628211ULL;
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) h = (h ^ (unsigned long long)p->row[k]) * 1099511628211ULL;
    keys[nk].hash = h;
    keys[nk].col = i;
    nk++;
  }
  qsort(keys, (size_t)nk, sizeof *keys, key_cmp);
  ws->ngroup = 0;
  for (int q = 0; q < nk; q++) {
    int c = keys[q].col;
    int first = ws->ngroup ? ws->group_col[ws->group_start[ws->ngroup - 1]] : -1;
    int len = p->col_start[c + 1] - p->col_start[c];
    if (first < 0 || len > SOLVER_GROUP_MAX_LEN || keys[q].hash != keys[q - 1].hash || !same_rows(p, c, first))
      ws->group_start[ws->ngroup++] = q;
    ws->group_col[q] = c;
  }
  ws->group_start[ws->ngroup] = nk;
  for (int gi = 0, off = 0; gi <= ws->ngroup; gi++) { /* where each group's transposed block starts */
    ws->bt_off[gi] = off;
    if (gi < ws->ngroup) {
      int c0 = ws->group_col[ws->group_start[gi]];
      off += (ws->group_start[gi + 1] - ws->group_start[gi]) * (p->col_start[c0 + 1] - p->col_start[c0]);
    }
  }
  /* where each column's scaled entries live (scaled_col), and the columns prepare scales one
   * by one: all but those of the 12-row groups, which it scales group by group */
  for (int i = 0; i < n; i++) ws->colpos[i] = -1;
#if defined(__GNUC__)
  for (int gi = 0; gi < ws->ngroup; gi++) {
    int c0 = ws->group_col[ws->group_start[gi]];
    if (p->col_start[c0 + 1] - p->col_start[c0] != GROUP_LEN_COMMON) continue;
    for (int q = ws->group_start[gi]; q < ws->group_start[gi + 1]; q++)
      ws->colpos[ws->group_col[q]] = ws->bt_off[gi] + GROUP_LEN_COMMON * (q - ws->group_start[gi]);
  }
#endif
  ws->nother = 0;
  for (int i = 0; i < n; i++)
    if (ws->colpos[i] < 0) ws->other_col[ws->nother++] = i;
  /* the entries of B B^T that some group touches, by column (symmetric, rows ascending) */
  int m = p->m;
  memset(hmark, 0, (size_t)m * m);
  for (int gi = 0; gi < ws->ngroup; gi++) {
    int c0 = ws->group_col[ws->group_start[gi]];
    for (int ka = p->col_start[c0]; ka < p->col_start[c0 + 1]; ka++)
      for (int kb = p->col_start[c0]; kb < p->col_start[c0 + 1]; kb++) hmark[(size_t)p->row[ka] * m + p->row[kb]] = 1;
  }
  int e = 0;
  for (int j = 0; j < m; j++) {
    ws->hpat_start[j] = e;
    for (int k = 0; k < m; k++)
      if (hmark[(size_t)j * m + k]) ws->hpat_row[e++] = k;
  }
  ws->hpat_start[m] = e;
}

#if defined(__GNUC__)
/* The four sums of the lanes of x, y, z, w: ((x0 + x1) + (x2 + x3), ...) for each. */
static SOLVER_ALWAYS_INLINE dot4_vec lane_sums4(dot4_vec x, dot4_vec y, dot4_vec z, dot4_vec w) {
#if defined(__clang__)
  dot4_vec r = {(x[0] + x[1]) + (x[2] + x[3]), (y[0] + y[1]) + (y[2] + y[3]), (z[0] + z[1]) + (z[2] + z[3]),
                (w[0] + w[1]) + (w[2] + w[3])};
  return r;
#else
  typedef long long idx4 __attribute__((vector_size(4 * sizeof(long long))));
  const idx4 ev = {0, 4, 2, 6}, od = {1, 5, 3, 7}, lo = {0, 1, 4, 5}, hi = {2, 3, 6, 7};
  dot4_vec xy = __builtin_shuffle(x, y, ev) + __builtin_shuffle(x, y, od); /* x0+x1, y0+y1, x2+x3, y2+y3 */
  dot4_vec zw = __builtin_shuffle(z, w, ev) + __builtin_shuffle(z, w, od);
  return __builtin_shuffle(xy, zw, lo) + __builtin_shuffle(xy, zw, hi);
#endif
}

/* dual_group for the 12-row groups (contact elements), read from the scaled columns
 * themselves (bval, contiguous per column) rather than from a transposed copy: a dual
 * evaluation is bound by memory traffic and the Newton matrix reads the same layout, so one
 * copy of the columns stays in the cache (at n = 4,500 they take 430 kB). Four columns at a
 * time: t = b . lam as three 4-vector products per column, their lanes summed for the four
 * columns at once; then the activations and their share of g as 4-vectors (lanes beyond the
 * group have t = 0 and bound 0, so a = 0). Then B_g a as contiguous updates of three
 * 4-vectors, alternating between two sets of sums so that each update does not wait for the
 * one before. */
/* Square roots of four lanes: written lane by lane, which GCC turns into one vsqrtpd on four
 * lanes in the AVX2 build (-fno-math-errno) and two on two lanes in the baseline one. */
static SOLVER_ALWAYS_INLINE dot4_vec sqrt4(dot4_vec v) {
  dot4_vec r = v;
  for (int l = 0; l < 4; l++) r[l] = sqrt(v[l]);
  return r;
}

static SOLVER_ALWAYS_INLINE double dual_group12(const solver_problem *p, solver_workspace *ws, const int *rows,
                                                int q0, int q1, const double *restrict bg, double pw,
                                                const double *lam, double *tval, double *act, double *grad) {
  typedef long long mask4 __attribute__((vector_size(4 * sizeof(long long))));
  int k = q1 - q0;
  const int *cols = ws->group_col + q0;
  double *restrict a = ws->ga;
  dot4_vec l0 = {lam[rows[0]], lam[rows[1]], lam[rows[2]], lam[rows[3]]};
  dot4_vec l1 = {lam[rows[4]], lam[rows[5]], lam[rows[6]], lam[rows[7]]};
  dot4_vec l2 = {lam[rows[8]], lam[rows[9]], lam[rows[10]], lam[rows[11]]};
  dot4_vec gs = {0, 0, 0, 0}, zero = {0, 0, 0, 0};
  for (int q = 0; q < k; q += 4) {
    int nq = k - q < 4 ? k - q : 4, i0 = cols[q], i1 = nq > 1 ? cols[q + 1] : i0, i2 = nq > 2 ? cols[q + 2] : i0,
        i3 = nq > 3 ? cols[q + 3] : i0;
    dot4_vec x[4], up = {p->upper[i0], p->upper[i1], p->upper[i2], p->upper[i3]};
    const double *b[4] = {bg + 12 * q, bg + 12 * (q + (nq > 1)), bg + 12 * (q + 2 * (nq > 2)),
                          bg + 12 * (q + 3 * (nq > 3))};
    for (int c = 0; c < 4; c++) {
      dot4_vec b0, b1, b2;
      memcpy(&b0, b[c], sizeof b0), memcpy(&b1, b[c] + 4, sizeof b1), memcpy(&b2, b[c] + 8, sizeof b2);
      x[c] = (b0 * l0 + b1 * l1) + b2 * l2;
    }
    dot4_vec t4 = lane_sums4(x[0], x[1], x[2], x[3]), a4, a4p;
    mask4 lanes = {0, nq > 1 ? -1 : 0, nq > 2 ? -1 : 0, nq > 3 ? -1 : 0};
    lanes[0] = -1;
    /* branch-free (the sign of t is a coin toss across a group): t <= 0 and lanes beyond
     * the group give a = 0 */
    dot4_vec tp = (dot4_vec)((mask4)t4 & (t4 > zero) & lanes);
    if (pw == 3.0) { /* sqrt(t / 3): one 4-lane square root in the AVX2 build, two 2-lane ones
                      * (SSE2) in the baseline build; correctly rounded either way, same bits */
      a4 = sqrt4(tp * (1.0 / 3.0));
    } else {
      a4 = tp;
      for (int l = 0; l < 4; l++) a4[l] = solver_act_of_t(tp[l], pw);
    }
    mask4 below = a4 < up;
    a4 = (dot4_vec)(((mask4)a4 & below) | ((mask4)up & ~below));
    a4 = (dot4_vec)((mask4)a4 & lanes);
    if (pw == 3.0) a4p = a4 * a4 * a4;
    else if (pw == 2.0) a4p = a4 * a4;
    else
      for (int l = 0; l < 4; l++) a4p[l] = solver_act_pow(a4[l], pw);
    gs += tp * a4 - a4p;
    /* without branches on nq (k mod 4 changes from group to group): all four lanes, a
     * lane beyond the group into the group's column q, and lane 0 last so that q ends with
     * its own values; ga has room for whole 4-vectors */
    memcpy(a + q, &a4, sizeof a4);
    const int ix[4] = {i0, i1, i2, i3};
    for (int c = 3; c >= 0; c--) {
      tval[ix[c]] = t4[c];
      act[ix[c]] = a4[c];
    }
  }
  dot4_vec s0 = {0, 0, 0, 0}, s1 = s0, s2 = s0, u0 = s0, u1 = s0, u2 = s0;
  int q = 0;
  for (; q + 2 <= k; q += 2) {
    const double *restrict b = bg + 12 * q, *restrict c = bg + 12 * (q + 1);
    dot4_vec b0, b1, b2, c0, c1, c2;
    memcpy(&b0, b, sizeof b0), memcpy(&b1, b + 4, sizeof b1), memcpy(&b2, b + 8, sizeof b2);
    memcpy(&c0, c, sizeof c0), memcpy(&c1, c + 4, sizeof c1), memcpy(&c2, c + 8, sizeof c2);
    s0 += a[q] * b0, s1 += a[q] * b1, s2 += a[q] * b2;
    u0 += a[q + 1] * c0, u1 += a[q + 1] * c1, u2 += a[q + 1] * c2;
  }
  if (q < k) {
    const double *restrict b = bg + 12 * q;
    dot4_vec b0, b1, b2;
    memcpy(&b0, b, sizeof b0), memcpy(&b1, b + 4, sizeof b1), memcpy(&b2, b + 8, sizeof b2);
    s0 += a[q] * b0, s1 += a[q] * b1, s2 += a[q] * b2;
  }
  s0 += u0, s1 += u1, s2 += u2;
  double sg[GROUP_LEN_COMMON];
  memcpy(sg, &s0, sizeof s0), memcpy(sg + 4, &s1, sizeof s1), memcpy(sg + 8, &s2, sizeof s2);
  for (int e = 0; e < GROUP_LEN_COMMON; e++) grad[rows[e]] -= sg[e];
  return (gs[0] + gs[1]) + (gs[2] + gs[3]);
}
#endif

/* The scaled entries of column i (rows p->row[col_start[i] ..]): in the group-ordered block
 * of its 12-row group, or in bval. */
static inline const double *scaled_col(const solver_problem *p, const solver_workspace *ws, int i) {
  return ws->colpos[i] >= 0 ? ws->bt + ws->colpos[i] : ws->bval + p->col_start[i];
}

/* One group of k columns with the same rows, stored transposed (bt: entry e of the group's
 * q-th column at bt[e k + q]): t = B_g^T lam summed over the len rows, four columns at a
 * time in a register, then per column the activation and its share of g, then the group's
 * contribution to the gradient — for 12-row groups as k updates of the 12 sums by the
 * contiguous columns, otherwise as len dot products of length k. Always inlined, so that a
 * constant power pw (p = 2, 3) turns into straight-line code. */
static SOLVER_ALWAYS_INLINE double dual_group(const solver_problem *p, solver_workspace *ws, const int *rows,
                                              int len, int q0, int q1, const double *restrict bt, double pw,
                                              const double *lam, double *tval, double *act, double *grad) {
  int k = q1 - q0;
  double *restrict t = ws->gt, *restrict a = ws->ga, gsum = 0;
  double lr[SOLVER_GROUP_MAX_LEN];
  for (int e = 0; e < len; e++) lr[e] = lam[rows[e]];
  int q = 0;
#if defined(__GNUC__)
  /* four columns at a time in a register, summed over e in the same order as the loop below */
  for (; q + 4 <= k; q += 4) {
    dot4_vec acc = {0, 0, 0, 0};
    for (int e = 0; e < len; e++) {
      dot4_vec bv;
      memcpy(&bv, bt + (size_t)e * k + q, sizeof bv);
      acc += lr[e] * bv;
    }
    memcpy(t + q, &acc, sizeof acc);
  }
#endif
  for (; q < k; q++) {
    double tq = 0;
    for (int e = 0; e < len; e++) tq += lr[e] * bt[(size_t)e * k + q];
    t[q] = tq;
  }
  for (int q = 0; q < k; q++) {
    int i = ws->group_col[q0 + q];
    /* branch-free (the sign of t is a coin toss across a group): t <= 0 gives a = 0 */
    double tq = t[q], tp = tq > 0 ? tq : 0, aq = solver_act_of_t(tp, pw), up = p->upper[i];
    aq = aq < up ? aq : up;
    tval[i] = tq;
    gsum += tp * aq - solver_act_pow(aq, pw);
    a[q] = act[i] = aq;
  }
  for (int e = 0; e < len; e++) grad[rows[e]] -= dot4(bt + (size_t)e * k, a, k);
  return gsum;
}

static SOLVER_ALWAYS_INLINE double dual_eval_pw(const solver_problem *p, solver_workspace *ws, double pw,
                                                const double *lam, double *tval, double *act, double *grad) {
  int m = p->m;
  double g = 0;
  for (int j = 0; j < m; j++) {
    grad[j] = ws->dsc[j];
    g += lam[j] * ws->dsc[j];
  }
  for (int gi = 0; gi < ws->ngroup; gi++) {
    int q0 = ws->group_start[gi], q1 = ws->group_start[gi + 1];
    int c0 = ws->group_col[q0], k00 = p->col_start[c0], len = p->col_start[c0 + 1] - k00;
    const int *rows = p->row + k00;
    if (len > SOLVER_GROUP_MAX_LEN || (q1 - q0 == 1 && len != GROUP_LEN_COMMON)) {
      /* a column of its own (a long one, in bval, or a muscle whose rows no other column
       * shares, contiguous in bt): entry by entry, without branches on the sign of t */
      const double *b = len > SOLVER_GROUP_MAX_LEN ? ws->bval + k00 : ws->bt + ws->bt_off[gi];
      double t = 0;
      for (int e = 0; e < len; e++) t += b[e] * lam[rows[e]];
      double tp = t > 0 ? t : 0, a = solver_act_of_t(tp, pw), up = p->upper[c0];
      a = a < up ? a : up;
      tval[c0] = t;
      act[c0] = a;
      g -= tp * a - solver_act_pow(a, pw);
      for (int e = 0; e < len; e++) grad[rows[e]] -= b[e] * a;
      continue;
    }
#if defined(__GNUC__)
    if (len == GROUP_LEN_COMMON) {
      g -= dual_group12(p, ws, rows, q0, q1, ws->bt + ws->bt_off[gi], pw, lam, tval, act, grad);
      continue;
    }
#endif
    g -= dual_group(p, ws, rows, len, q0, q1, ws->bt + ws->bt_off[gi], pw, lam, tval, act, grad);
  }
  return g;
}

/* Evaluate the dual at lam: t_i, activations act_i, gradient grad = d - B a, and g. Works
 * group by group (see dual_group); specialised for p = 3 and p = 2, whose closed forms need
 * a square root or nothing instead of pow(). */
SOLVER_VECTOR_CLONES static double dual_eval(const solver_problem *p, solver_workspace *ws, const double *lam, double *tval,
                        double *act, double *grad) {
  double pw = p->criterion.power;
  if (pw == 3.0) return dual_eval_pw(p, ws, 3.0, lam, tval, act, grad);
  if (pw == 2.0) return dual_eval_pw(p, ws, 2.0, lam, tval, act, grad);
  return dual_eval_pw(p, ws, pw, lam, tval, act, grad);
}

static double norm2(const double *v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += v[i] * v[i];
  return sqrt(s);
}

/* y = Z x (m), Z an m x kd column-major array: axpys over its columns. And y = Z^T v (kd):
 * dot products of length m. By hand rather than dgemv: the reference BLAS does not
 * vectorise these 100 x 30 products, and they run a few times per iteration. */
SOLVER_VECTOR_CLONES static void z_mul(const double *restrict Z, int m, int kd, const double *restrict x,
                                       double *restrict y) {
  for (int j = 0; j < m; j++) y[j] = 0;
  for (int c = 0; c < kd; c++) {
    double xc = x[c];
    const double *restrict z = Z + (size_t)c * m;
    for (int j = 0; j < m; j++) y[j] += xc * z[j];
  }
}
SOLVER_VECTOR_CLONES static void zt_mul(const double *restrict Z, int m, int kd, const double *restrict v,
                                        double *restrict y) {
  for (int c = 0; c < kd; c++) y[c] = dot4(Z + (size_t)c * m, v, m);
}

#if defined(__GNUC__)
/* Scale the columns of the 12-row groups into their blocks (column after column in group
 * order, see dual_group12): rscale[row] * (N_i C), as in prepare, and raise rmax (the first
 * copy) to the largest |N_i C_ji| of each row. Group by group with the rows' scales and maxima
 * in 4-vectors: the rows are the same for every column of a group. */
SOLVER_VECTOR_CLONES static void scale_groups12(const solver_problem *p, solver_workspace *ws, double *rmax) {
  typedef long long mask4 __attribute__((vector_size(4 * sizeof(long long))));
  const mask4 nosign = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  const double *rs = ws->rscale;
  for (int gi = 0; gi < ws->ngroup; gi++) {
    int q0 = ws->group_start[gi], q1 = ws->group_start[gi + 1], c0 = ws->group_col[q0];
    if (p->col_start[c0 + 1] - p->col_start[c0] != GROUP_LEN_COMMON) continue;
    const int *rows = p->row + p->col_start[c0];
    dot4_vec r0 = {rs[rows[0]], rs[rows[1]], rs[rows[2]], rs[rows[3]]};
    dot4_vec r1 = {rs[rows[4]], rs[rows[5]], rs[rows[6]], rs[rows[7]]};
    dot4_vec r2 = {rs[rows[8]], rs[rows[9]], rs[rows[10]], rs[rows[11]]};
    mask4 m0 = {0, 0, 0, 0}, m1 = m0, m2 = m0; /* |v| as bits: non-negative doubles order as integers */
    double *bt = ws->bt + ws->bt_off[gi];
    for (int q = q0; q < q1; q++, bt += GROUP_LEN_COMMON) {
      int i = ws->group_col[q];
      const double *v = p->val + p->col_start[i];
      double s = p->strength[i];
      dot4_vec v0, v1, v2;
      memcpy(&v0, v, sizeof v0), memcpy(&v1, v + 4, sizeof v1), memcpy(&v2, v + 8, sizeof v2);
      v0 *= s, v1 *= s, v2 *= s;
      dot4_vec b0 = r0 * v0, b1 = r1 * v1, b2 = r2 * v2;
      memcpy(bt, &b0, sizeof b0), memcpy(bt + 4, &b1, sizeof b1), memcpy(bt + 8, &b2, sizeof b2);
      mask4 a0 = (mask4)v0 & nosign, a1 = (mask4)v1 & nosign, a2 = (mask4)v2 & nosign;
      mask4 g0 = a0 > m0, g1 = a1 > m1, g2 = a2 > m2;
      m0 = (a0 & g0) | (m0 & ~g0), m1 = (a1 & g1) | (m1 & ~g1), m2 = (a2 & g2) | (m2 & ~g2);
    }
    double mx[GROUP_LEN_COMMON];
    dot4_vec d0 = (dot4_vec)m0, d1 = (dot4_vec)m1, d2 = (dot4_vec)m2;
    memcpy(mx, &d0, sizeof d0), memcpy(mx + 4, &d1, sizeof d1), memcpy(mx + 8, &d2, sizeof d2);
    for (int e = 0; e < GROUP_LEN_COMMON; e++)
      if (mx[e] > rmax[rows[e]]) rmax[rows[e]] = mx[e];
  }
}
#endif

/* Scale rows and columns into ws; build and (when changed) factor the reaction columns. */
static hexi_status prepare(const solver_problem *p, solver_workspace *ws, hexi_error *err) {
  int m = p->m;
  /* Row scales (solver_row_scales) and scaled columns in one pass over C: the columns are
   * scaled with the previous solve's row scales — powers of two, which rarely change from
   * frame to frame — while the new ones are found; a second pass only if one changed. The
   * 12-row groups go group by group into their block (scale_groups12), the other columns
   * one by one into bval. */
  double *rmax = ws->rowmax;
  for (int pass = 0; pass < 2; pass++) {
    for (int j = 0; j < SOLVER_ROWMAX_COPIES * m; j++) rmax[j] = 0;
#if defined(__GNUC__)
    scale_groups12(p, ws, rmax);
#endif
    for (int o = 0; o < ws->nother; o++) {
      int i = ws->other_col[o];
      double s = p->kind[i] == SOLVER_UNILATERAL ? p->strength[i] : 1.0, *rm = rmax + (size_t)(o % SOLVER_ROWMAX_COPIES) * m;
      for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) {
        int j = p->row[k];
        double v = s * p->val[k], av = fabs(v);
        ws->bval[k] = ws->rscale[j] * v;
        rm[j] = av > rm[j] ? av : rm[j]; /* not fmax: a library call here */
      }
    }
    int rescale = 0;
    for (int j = 0; j < m; j++) {
      double mx = rmax[j];
      for (int c = 1; c < SOLVER_ROWMAX_COPIES; c++) mx = rmax[(size_t)c * m + j] > mx ? rmax[(size_t)c * m + j] : mx;
      double sc = solver_row_scale_of(mx);
      rescale |= sc != ws->rscale[j];
      ws->rscale[j] = sc;
    }
    if (!rescale) break;
  }
  for (int j = 0; j < m; j++) ws->dsc[j] = ws->rscale[j] * p->d[j];
  for (int gi = 0; gi < ws->ngroup; gi++) { /* the grouped columns, transposed (see dual_group) */
    int q0 = ws->group_start[gi], k = ws->group_start[gi + 1] - q0, c0 = ws->group_col[q0];
    int len = p->col_start[c0 + 1] - p->col_start[c0];
    if (len > SOLVER_GROUP_MAX_LEN) continue;
#if defined(__GNUC__)
    if (len == GROUP_LEN_COMMON) continue; /* scaled in place by scale_groups12 */
#endif
    double *bt = ws->bt + ws->bt_off[gi];
    for (int q = 0; q < k; q++) {
      const double *b = ws->bval + p->col_start[ws->group_col[q0 + q]];
      for (int e = 0; e < len; e++) bt[(size_t)e * k + q] = b[e];
    }
  }
  for (int u = 0; u < ws->nempty_unil; u++) {
    int i = ws->empty_unil[u];
    ws->tval[i] = 0;
    ws->activation[i] = ws->act_try[i] = 0;
  }
  int nf = ws->nfree;
  size_t mf = (size_t)m * nf;
  if (nf == 0) {
    if (!ws->qr_valid || ws->rank != 0) {
      memset(ws->Q, 0, sizeof(double) * (size_t)m * m);
      for (int j = 0; j < m; j++) ws->Q[(size_t)j * m + j] = 1;
    }
    ws->rank = 0;
    ws->qr_valid = 1;
    return HEXI_OK;
  }
  /* Dense scaled reaction columns; refactor only when they differ from the last solve. */
  memset(ws->A, 0, sizeof(double) * mf);
  for (int c = 0; c < nf; c++) {
    int i = ws->free_col[c];
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) ws->A[(size_t)c * m + p->row[k]] += ws->bval[k];
  }
  if (ws->qr_valid && ws->nfree_qr == nf && !memcmp(ws->A, ws->A_prev, sizeof(double) * mf)) return HEXI_OK;
  memcpy(ws->A_prev, ws->A, sizeof(double) * mf);
  ws->chol_valid = 0;
  memcpy(ws->AR, ws->A, sizeof(double) * mf);
  ws->qr_valid = 0;
  int info = 0, kref = nf < m ? nf : m;
  for (int c = 0; c < nf; c++) ws->jpvt[c] = 0;
  dgeqp3_(&m, &nf, ws->AR, &m, ws->jpvt, ws->tau, ws->work, &ws->lwork, &info);
  if (info) return hexi_fail(err, HEXI_ECOMPUTE, "QR factorisation of the reaction columns failed (LAPACK info %d)", info);
  double r11 = fabs(ws->AR[0]);
  int rank = 0;
  while (rank < kref && fabs(ws->AR[(size_t)rank * m + rank]) > RANK_TOL * r11) rank++;
  /* Q (m x m) from the kref reflectors stored below the diagonal of AR. */
  memset(ws->Q, 0, sizeof(double) * (size_t)m * m);
  for (int c = 0; c < kref; c++)
    for (int j = c + 1; j < m; j++) ws->Q[(size_t)c * m + j] = ws->AR[(size_t)c * m + j];
  dorgqr_(&m, &m, &kref, ws->Q, &m, ws->tau, ws->work, &ws->lwork, &info);
  if (info) return hexi_fail(err, HEXI_ECOMPUTE, "forming Q of the reaction columns failed (LAPACK info %d)", info);
  /* Redundant reaction columns (a closed loop of rigid joints): [R11 R12] = [T 0] Z, so that
   * the reactions can be the minimum-norm ones (recover_reactions), which do not jump between
   * frames as the pivots change; R12 and the reflectors below the diagonal are no longer needed. */
  if (rank > 0 && rank < nf) {
    dtzrzf_(&rank, &nf, ws->AR, &m, ws->tau_z, ws->work, &ws->lwork, &info);
    if (info) return hexi_fail(err, HEXI_ECOMPUTE, "RZ factorisation of the reaction columns failed (LAPACK info %d)", info);
  }
  ws->rank = rank;
  ws->nfree_qr = nf;
  ws->qr_valid = 1;
  return HEXI_OK;
}

/* Reactions by least squares: A f_r = d - B a with the pivoted QR A P = Q R. With full column
 * rank that is the one solution; with redundant columns (rank < nfree: a loop of rigid joints,
 * whose internal forces the equations leave free) the minimum-norm one, y = Z^T [T^-1 c; 0]
 * with the RZ factors of [R11 R12] — continuous in the coefficients, where a basic solution
 * would hand the load to whichever columns the pivoting picks. */
static void recover_reactions(const solver_problem *p, solver_workspace *ws) {
  int m = p->m, nf = ws->nfree, r = ws->rank, one = 1;
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_FREE) ws->f[i] = 0;
  if (nf == 0 || r == 0) return;
  /* ws->grad = d - B a at the final activations: what the reactions must balance */
  zt_mul(ws->Q, m, r, ws->grad, ws->x);
  dtrsv_("U", "N", "N", &r, ws->AR, &m, ws->x, &one);
  if (r < nf) {
    int l = nf - r, info = 0;
    for (int c = r; c < nf; c++) ws->x[c] = 0.0;
    dormrz_("L", "T", &nf, &one, &r, &l, ws->AR, &m, ws->tau_z, ws->x, &nf, ws->work, &ws->lwork, &info);
  }
  for (int c = 0; c < (r < nf ? nf : r); c++) ws->f[ws->free_col[ws->jpvt[c] - 1]] = ws->x[c];
}

/* The curvature w~ of element i in the Newton matrix: da/dt at max(a, afloor), 0 when the
 * element is off or at its upper bound. */
static inline double newton_weight(const solver_problem *p, const double *act, int i, double afloor, double pw) {
  if (!(act[i] > 0) || act[i] >= p->upper[i]) return 0;
  return solver_act_curv(act[i] > afloor ? act[i] : afloor, pw);
}

/* Add a dense len x len block over rows[] into H (m x m, column-major, both triangles); a
 * row repeated within the pattern simply meets itself more than once. */
SOLVER_VECTOR_CLONES static void scatter_block(double *restrict H, int m, const int *rows, int len, const double *restrict G) {
  if (len == GROUP_LEN_COMMON && rows[5] == rows[0] + 5 && rows[11] == rows[6] + 5) {
    int runs = 1; /* the six rows of each segment consecutive (as six equations per segment give them) */
    for (int e = 1; e < 6; e++) runs &= (rows[e] == rows[0] + e) & (rows[6 + e] == rows[6] + e);
    if (runs) { /* two contiguous runs of six per row of G, which vectorise */
      for (int ea = 0; ea < GROUP_LEN_COMMON; ea++) {
        double *col = H + (size_t)rows[ea] * m, *c0 = col + rows[0], *c1 = col + rows[6];
        const double *Grow = G + (size_t)ea * GROUP_LEN_COMMON;
        for (int e = 0; e < 6; e++) c0[e] += Grow[e];
        for (int e = 0; e < 6; e++) c1[e] += Grow[6 + e];
      }
      return;
    }
  }
  for (int ea = 0; ea < len; ea++) {
    double *col = H + (size_t)rows[ea] * m;
    const double *Grow = G + (size_t)ea * len;
    for (int eb = 0; eb < len; eb++) col[rows[eb]] += Grow[eb];
  }
}

/* G (len x len, both triangles) = sum over the group's columns q0..q1-1 of w_i b_i b_i^T,
 * w_i the capped curvatures (newton_weight); columns with w_i = 0 are skipped. Returns how
 * many columns contributed. */
static SOLVER_ALWAYS_INLINE int group_block(const solver_problem *p, const solver_workspace *ws, const double *act,
                                             int q0, int q1, int len, double afloor, double pw, double *restrict G) {
  int used = 0;
  for (int e = 0; e < len * len; e++) G[e] = 0;
  for (int q = q0; q < q1; q++) {
    int i = ws->group_col[q];
    double w = newton_weight(p, act, i, afloor, pw);
    if (w == 0) continue;
    used++;
    const double *restrict b = ws->bval + p->col_start[i];
    for (int ea = 0; ea < len; ea++) {
      double wb = w * b[ea];
      double *restrict g = G + (size_t)ea * len;
      for (int eb = 0; eb < len; eb++) g[eb] += wb * b[eb];
    }
  }
  return used;
}

#if defined(__GNUC__)
/* group_block for len = GROUP_LEN_COMMON with G held in registers: three rows of G (up to
 * nine 4-vectors) at a time, each column's contribution broadcast into them, so that G is
 * written once instead of loaded and stored per column; only the 4-vectors that reach the
 * upper triangle (9 of 12 per column), then G is mirrored. Same products and the same order
 * of summation per entry as group_block. off, w: the nz columns with w > 0 (their offsets in
 * bval and their weights), compacted beforehand so that no branch depends on whether an
 * element is on (a coin toss across a group). */
/* Rows r0 .. r0 + 2 of the block, 4-vectors v0 .. 2 of each, summed in a (the registers). */
static SOLVER_ALWAYS_INLINE void band_sums(const double *restrict bval, const int *restrict off, int nz,
                                           const double *restrict w, int r0, int v0, dot4_vec a[3][3]) {
  for (int r = 0; r < 3; r++)
    for (int v = 0; v < 3; v++) a[r][v] = (dot4_vec){0, 0, 0, 0};
  for (int q = 0; q < nz; q++) {
    const double *restrict b = bval + off[q];
    dot4_vec bv[3];
    memcpy(&bv[0], b, sizeof bv[0]), memcpy(&bv[1], b + 4, sizeof bv[1]), memcpy(&bv[2], b + 8, sizeof bv[2]);
    double s0 = w[q] * b[r0], s1 = w[q] * b[r0 + 1], s2 = w[q] * b[r0 + 2];
    for (int v = v0; v < 3; v++) a[0][v] += s0 * bv[v], a[1][v] += s1 * bv[v], a[2][v] += s2 * bv[v];
  }
}
static SOLVER_ALWAYS_INLINE void block12_band(const double *restrict bval, const int *restrict off, int nz,
                                              const double *restrict w, double *restrict G, int r0, int v0) {
  enum { L = GROUP_LEN_COMMON };
  dot4_vec a[3][3];
  band_sums(bval, off, nz, w, r0, v0, a);
  for (int r = 0; r < 3; r++)
    for (int v = v0; v < 3; v++) memcpy(G + (size_t)(r0 + r) * L + 4 * v, &a[r][v], sizeof a[r][v]);
}
static SOLVER_ALWAYS_INLINE void group_block12(const double *restrict bval, const int *restrict off, int nz,
                                               const double *restrict w, double *restrict G) {
  enum { L = GROUP_LEN_COMMON };
  /* rows r0 .. r0 + 2 from the first 4-vector of columns that reaches the diagonal */
  block12_band(bval, off, nz, w, G, 0, 0);
  block12_band(bval, off, nz, w, G, 3, 0);
  block12_band(bval, off, nz, w, G, 6, 1);
  block12_band(bval, off, nz, w, G, 9, 2);
  for (int r = 0; r < L; r++) /* lower triangle from the upper */
    for (int c = 0; c < r; c++) G[(size_t)r * L + c] = G[(size_t)c * L + r];
}

/* x += v for the four (or two) doubles at x, unaligned. */
static SOLVER_ALWAYS_INLINE void add4(double *x, dot4_vec v) {
  dot4_vec h;
  memcpy(&h, x, sizeof h);
  h += v;
  memcpy(x, &h, sizeof h);
}
static SOLVER_ALWAYS_INLINE void add2(double *x, double a, double b) {
  x[0] += a;
  x[1] += b;
}

/* Three rows r0 .. r0 + 2 of a 12-row group's block, all twelve columns, added straight into
 * H (m x m, column-major) for a group whose rows are two runs of six consecutive ones (six
 * equations per segment): row e of the block is H's column rows[e], its entries go to two
 * contiguous runs of that column, added as 4-vectors (the middle one split at the seam).
 * Compared with the upper triangle into a block (block12_band), its mirror and scatter_block,
 * a third more products but no block in memory: the scatter read back the block's rows as
 * 4-vectors that straddle the 4-vectors (and the single entries of the mirror) just stored,
 * which the processor cannot forward and waits for. */
static SOLVER_ALWAYS_INLINE void block12_band_h(const double *restrict bval, const int *restrict off, int nz,
                                                const double *restrict w, double *restrict H, int m, const int *rows,
                                                int r0) {
  dot4_vec a[3][3];
  band_sums(bval, off, nz, w, r0, 0, a);
  for (int r = 0; r < 3; r++) {
    double *col = H + (size_t)rows[r0 + r] * m, *c0 = col + rows[0], *c1 = col + rows[6];
    add4(c0, a[r][0]);
    add2(c0 + 4, a[r][1][0], a[r][1][1]);
    add2(c1, a[r][1][2], a[r][1][3]);
    add4(c1 + 2, a[r][2]);
  }
}

/* Whether the 12 rows are two runs of six consecutive rows each (block12_band_h). */
static inline int rows_two_runs(const int *rows) {
  int runs = 1;
  for (int e = 1; e < 6; e++) runs &= (rows[e] == rows[0] + e) & (rows[6 + e] == rows[6] + e);
  return runs;
}
#endif

/* Hk (upper triangle, kd x kd) = Zt HZt^T, summed over the m rows in a fixed order. */
SOLVER_VECTOR_CLONES static void reduced_from_hz(solver_workspace *ws, int m, int kd) {
  double *Hk = ws->Hk;
  if (ws->nfree == 0) { /* Z = I: HZ holds H (upper triangle) */
    memcpy(Hk, ws->HZ, sizeof(double) * (size_t)kd * kd);
    return;
  }
  memset(Hk, 0, sizeof(double) * (size_t)kd * kd);
  for (int j = 0; j < m; j++) {
    const double *zj = ws->Zt + (size_t)j * ZT_STRIDE(kd), *hj = ws->HZ + (size_t)j * ZT_STRIDE(kd);
    for (int c2 = 0; c2 < kd; c2++) {
      double v = hj[c2];
      if (v == 0) continue;
      double *col = Hk + (size_t)c2 * kd;
      for (int c1 = 0; c1 <= c2; c1++) col[c1] += zj[c1] * v;
    }
  }
}

/* The reduced Newton matrix Z^T B W~ B^T Z (upper triangle in ws->Hk, kd x kd), W~ the capped
 * curvatures (newton_weight). H = B W~ B^T (both triangles) is accumulated per group on a
 * dense block and scattered once; then HZ = H Z only over the entries of H that some group can touch (the
 * pattern ws->hpat, built with the groups), stored transposed (HZt, kd x m, ws->HZ) so that
 * every update is a contiguous axpy of length kd; Hk = Z^T (H Z). Written by hand rather than
 * with dsymm/dgemm: the pattern skips the blocks of H that no element couples, the reference
 * BLAS does not vectorise products this small, and the fixed order keeps results
 * bit-reproducible on every machine. */
SOLVER_VECTOR_CLONES static void reduced_hessian(const solver_problem *p, solver_workspace *ws, const double *act, int kd) {
  int m = p->m, n = p->n;
  double pw = p->criterion.power, *restrict H = ws->H;
  memset(H, 0, sizeof(double) * (size_t)m * m);
  double amax = 0;
  for (int i = 0; i < n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL && act[i] > amax) amax = act[i];
  double afloor = ACT_FLOOR_REL * amax;
  double *G = ws->gbuf;
  int single = 0; /* some column went into H on and below its diagonal only */
  for (int gi = 0; gi < ws->ngroup; gi++) {
    int q0 = ws->group_start[gi], q1 = ws->group_start[gi + 1];
    int c0 = ws->group_col[q0], k00 = p->col_start[c0], len = p->col_start[c0 + 1] - k00;
    const int *rows = p->row + k00;
    if (q1 - q0 == 1) {
      /* a group of one column (a muscle, whose rows no other column shares, or a long column):
       * w b b^T straight into H, each pair of rows once, on and below the diagonal (a row
       * repeated in the column meets itself twice off the block's diagonal); the upper
       * triangle is mirrored from it below. Half the work of a block and its scatter. */
      double w = newton_weight(p, act, c0, afloor, pw);
      if (w == 0) continue;
      const double *b = scaled_col(p, ws, c0);
      for (int ea = 0; ea < len; ea++) {
        double wb = w * b[ea];
        int ra = rows[ea];
        H[(size_t)ra * m + ra] += wb * b[ea];
        for (int eb = ea + 1; eb < len; eb++) {
          int rb = rows[eb], lo = ra < rb ? ra : rb, hi = ra < rb ? rb : ra;
          double v = wb * b[eb];
          H[(size_t)lo * m + hi] += ra == rb ? v + v : v;
        }
      }
      single = 1;
      continue;
    }
    /* G = B_g W B_g^T as a sum of rank-1 updates w_q b_q b_q^T over the group's columns with
     * w_q > 0 (contiguous rows of length len, no reductions); len = 12, the common pattern
     * (contact elements), with G held in registers (group_block12). */
    int used;
#if defined(__GNUC__)
    if (len == GROUP_LEN_COMMON) {
      double *restrict w = ws->gt;
      int *restrict off = ws->gidx;
      used = 0;
      for (int q = 0; q < q1 - q0; q++) { /* compact the columns with w > 0, without branches */
        int i = ws->group_col[q0 + q];
        double a = act[i], wq = solver_act_curv(a > afloor ? a : afloor, pw);
        int on = (a > 0) & (a < p->upper[i]);
        w[used] = wq;
        off[used] = ws->bt_off[gi] + GROUP_LEN_COMMON * q;
        used += on;
      }
      if (used && rows_two_runs(rows)) {
        for (int r0 = 0; r0 < GROUP_LEN_COMMON; r0 += 3) block12_band_h(ws->bt, off, used, w, H, m, rows, r0);
        continue;
      }
      if (used) group_block12(ws->bt, off, used, w, G);
    } else
#endif
      used = group_block(p, ws, act, q0, q1, len, afloor, pw, G);
    if (used) scatter_block(H, m, rows, len, G);
  }
  if (single) /* H above its diagonal from below it: the blocks gave both triangles, the single columns only this one */
    for (int c = 1; c < m; c++)
      for (int r = 0; r < c; r++) H[(size_t)c * m + r] = H[(size_t)r * m + c];
  if (ws->nfree == 0) { /* no reactions, Z = I: the reduced matrix is H itself */
    memcpy(ws->HZ, H, sizeof(double) * (size_t)m * m);
    reduced_from_hz(ws, m, kd);
    return;
  }
  /* HZ row j = sum over the pattern of H_jk (row k of Z): sixteen entries at a time summed in
   * registers (Zt and HZ have rows of ZT_STRIDE(kd), zero-padded to whole 4-vectors), since
   * summing in memory would make every update wait for the one before */
  int kdp = ZT_STRIDE(kd);
  for (int j = 0; j < m; j++) {
    double *hz = ws->HZ + (size_t)j * kdp;
    for (int c0 = 0; c0 < kdp; c0 += 16) {
      int nv = (kdp - c0 < 16 ? kdp - c0 : 16) / 4;
      dot4_vec acc[4] = {{0}};
      for (int e = ws->hpat_start[j]; e < ws->hpat_start[j + 1]; e++) {
        int k = ws->hpat_row[e];
        double h = H[(size_t)j * m + k];
        const double *zk = ws->Zt + (size_t)k * kdp + c0;
        for (int v = 0; v < 4; v++) {
          if (v >= nv) break;
          dot4_vec z;
          memcpy(&z, zk + 4 * v, sizeof z);
          acc[v] += h * z;
        }
      }
      memcpy(hz + c0, acc, sizeof(double) * 4 * (size_t)nv);
    }
  }
  reduced_from_hz(ws, m, kd);
}

/* First-order estimate of the roundoff floor of the residual at lam (scaled units, not yet
 * divided by dnorm). t_i = b_i . lam is rounded by about eps sum_e |b_ie lam_e|, and the
 * activation moves by at most min(a'(t) dt, a(dt)) — a(t) = (t/p)^(1/(p-1)) is steep just
 * after an element switches on, so with large multipliers (weak residuals carrying what the
 * muscles cannot, activations >> 1) the floor can lie far above opt->tol. Returns
 * || sum_i |b_i| da_i ||; overwrites ws->rhs. */
static double resid_floor(const solver_problem *p, solver_workspace *ws, const double *lam, const double *act) {
  double pw = p->criterion.power;
  for (int j = 0; j < p->m; j++) ws->rhs[j] = 0;
  for (int i = 0; i < p->n; i++) {
    if (p->kind[i] != SOLVER_UNILATERAL || act[i] >= p->upper[i]) continue;
    const double *b = scaled_col(p, ws, i);
    const int *rows = p->row + p->col_start[i];
    int len = p->col_start[i + 1] - p->col_start[i];
    double t = 0, dt = 0;
    for (int e = 0; e < len; e++) {
      t += b[e] * lam[rows[e]];
      dt += fabs(b[e] * lam[rows[e]]);
    }
    dt *= DBL_EPSILON;
    if (!(dt > 0) || t < -dt) continue;
    double da = solver_act_of_t(dt, pw);
    if (act[i] > 0) da = fmin(da, solver_act_curv(act[i], pw) * dt);
    for (int e = 0; e < len; e++) ws->rhs[rows[e]] += fabs(b[e]) * da;
  }
  return norm2(ws->rhs, p->m);
}

/* Primal polish after convergence at the roundoff floor (resid above opt->tol): Newton
 * corrections applied to the activations directly, a += W~ B^T Z x with x from the kept
 * factor of the reduced Hessian, rather than through a(t(lambda)), whose rounding set the
 * floor. lam moves by Z x as well, so stationarity stays to second order. Each correction is
 * kept only if it lowers the residual. Updates lam, act, ws->grad, ws->zg and *resid. */
static void polish(const solver_problem *p, solver_workspace *ws, const double *Z, int kd, double dnorm,
                   double *resid) {
  int m = p->m, n = p->n, one = 1, info = 0;
  double pw = p->criterion.power, amax = 0;
  if (kd == 0 || !ws->chol_valid || ws->chol_kd != kd) return;
  for (int i = 0; i < n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) amax = fmax(amax, ws->activation[i]);
  double afloor = ACT_FLOOR_REL * amax;
  for (int s = 0; s < POLISH_STEPS; s++) {
    memcpy(ws->x, ws->zg, sizeof(double) * (size_t)kd);
    dpotrs_("U", &kd, &one, ws->Hk, &kd, ws->x, &kd, &info);
    if (info) return;
    z_mul(Z, m, kd, ws->x, ws->dlam);
    for (int j = 0; j < m; j++) ws->grad_try[j] = ws->dsc[j];
    for (int i = 0; i < n; i++) {
      if (p->kind[i] != SOLVER_UNILATERAL) continue;
      double a = ws->activation[i];
      const double *b = scaled_col(p, ws, i);
      const int *rows = p->row + p->col_start[i];
      int len = p->col_start[i + 1] - p->col_start[i];
      if (a > 0 && a < p->upper[i]) {
        double dt = 0;
        for (int e = 0; e < len; e++) dt += b[e] * ws->dlam[rows[e]];
        a = fmin(fmax(a + solver_act_curv(a > afloor ? a : afloor, pw) * dt, 0.0), p->upper[i]);
      }
      ws->act_try[i] = a;
      for (int e = 0; e < len; e++) ws->grad_try[rows[e]] -= b[e] * a;
    }
    zt_mul(Z, m, kd, ws->grad_try, ws->rhs);
    double r = norm2(ws->rhs, kd) / dnorm;
    if (!(r < *resid)) return;
    *resid = r;
    for (int j = 0; j < m; j++) ws->lam[j] += ws->dlam[j];
    memcpy(ws->activation, ws->act_try, sizeof(double) * (size_t)n);
    memcpy(ws->grad, ws->grad_try, sizeof(double) * (size_t)m);
    memcpy(ws->zg, ws->rhs, sizeof(double) * (size_t)kd);
  }
}

/* x = M^-1 x for M = R^T R, R the upper triangle of a kd x kd column-major array: the two
 * triangular solves, both along the columns of R (contiguous). By hand rather than dpotrs,
 * whose reference dtrsm costs more in its checks and calls than the kd^2 products of a
 * 30 x 30 solve, done once per iteration. */
static void chol_solve(const double *R, int kd, double *x) {
  for (int k = 0; k < kd; k++) { /* R^T y = x: row k of R^T is column k of R */
    const double *rk = R + (size_t)k * kd;
    double t = x[k];
    for (int j = 0; j < k; j++) t -= rk[j] * x[j];
    x[k] = t / rk[k];
  }
  for (int k = kd - 1; k >= 0; k--) { /* R x = y */
    const double *rk = R + (size_t)k * kd;
    double xk = x[k] / rk[k];
    x[k] = xk;
    for (int j = 0; j < k; j++) x[j] -= rk[j] * xk;
  }
}

/* R (upper triangle of a kd x kd column-major array, M = R^T R) becomes the Cholesky factor
 * of M + sign v v^T (sign +1 or -1), by the classical sequence of plane rotations
 * (LINPACK dchud/dchdd; LAPACK has no rank-1 update, and refactoring would cost kd^3/3).
 * v is overwritten. Returns 0, or -1 when a downdate would leave M not positive definite
 * (R is then partly modified and must be rebuilt). */
static int chol_rank1(double *R, int kd, double *v, double sign) {
  for (int k = 0; k < kd; k++) {
    double rkk = R[(size_t)k * kd + k], r2 = rkk * rkk + sign * v[k] * v[k];
    if (!(r2 > CHOL_DOWNDATE_MIN * rkk * rkk)) return -1;
    double r = sqrt(r2), c = r / rkk, sn = v[k] / rkk, rc = rkk / r, ssn = sign * sn;
    R[(size_t)k * kd + k] = r;
    for (int j = k + 1; j < kd; j++) {
      double *rkj = R + (size_t)j * kd + k;
      *rkj = (*rkj + ssn * v[j]) * rc;
      v[j] = c * v[j] - sn * *rkj;
    }
  }
  return 0;
}

/* BFGS correction of the kept factor after a step s (reduced coordinates) that changed the
 * reduced gradient by -y: M + y y^T / (y^T s) - (M s)(M s)^T / (s^T M s), so that the next
 * chord step sees the curvature measured along s (the dual's Hessian drifts as elements
 * switch on and off and their curvatures change; a secant pair is free, a Newton matrix is
 * not). Skipped when y^T s shows no curvature. u, v: scratch (kd). Returns 0, or -1 when
 * the factor was lost (roundoff in the downdate) and must be rebuilt. */
static int bfgs_update(double *R, int kd, const double *s, double *y, double *u, double *v) {
  double ys = 0, yy = 0, ss = 0;
  for (int c = 0; c < kd; c++) ys += y[c] * s[c], yy += y[c] * y[c], ss += s[c] * s[c];
  if (!(ys > BFGS_CURV_MIN * sqrt(yy * ss))) return 0;
  double sms = 0;
  for (int k = 0; k < kd; k++) { /* u = R s */
    double t = 0;
    for (int j = k; j < kd; j++) t += R[(size_t)j * kd + k] * s[j];
    u[k] = t;
    sms += t * t;
  }
  if (!(sms > 0)) return 0;
  for (int j = 0; j < kd; j++) { /* v = R^T u / |u| = M s / sqrt(s^T M s) */
    double t = 0;
    for (int k = 0; k <= j; k++) t += R[(size_t)j * kd + k] * u[k];
    v[j] = t / sqrt(sms);
  }
  double ry = 1 / sqrt(ys);
  for (int c = 0; c < kd; c++) y[c] *= ry;
  if (chol_rank1(R, kd, y, 1.0)) return -1;
  return chol_rank1(R, kd, v, -1.0);
}

hexi_status solver_fast_poly(const solver_problem *p, const solver_options *opt, solver_workspace *ws,
                             solver_result *res, hexi_error *err) {
  int m = p->m, n = p->n;
  double pw = p->criterion.power;
  hexi_status st = prepare(p, ws, err);
  if (st) return st;
  int r = ws->rank, kd = m - r;
  const double *Z = ws->Q + (size_t)r * m; /* m x kd, orthonormal columns spanning null(A^T) */
  for (int k = 0; k < m; k++) /* Zt = Z^T (kd x m, rows of Z zero-padded to ZT_STRIDE), for the Newton matrix */
    for (int c = 0; c < ZT_STRIDE(kd); c++) ws->Zt[(size_t)k * ZT_STRIDE(kd) + c] = c < kd ? Z[(size_t)c * m + k] : 0.0;
  double dnorm = fmax(1.0, norm2(ws->dsc, m));
  /* act and act_try trade places when a step is accepted (no copy per iteration); act is
   * copied back into ws->activation after the iteration if it ended in the other array */
  double *lam = ws->lam, *act = ws->activation, *act_try = ws->act_try;
  /* Start: warm from the previous multipliers projected onto range(Z) — or from their linear
   * extrapolation over the last two frames when that has the higher dual value — or cold
   * along Z Z^T d with the step that maximises the dual when no upper bound is active (closed
   * form, since a(alpha t) = alpha^(1/(p-1)) a(t)). */
  int warm = opt->warm_start && ws->have_prev;
  double g;
  if (kd > 0 && warm) {
    for (int j = 0; j < m; j++) {
      double l1 = ws->lambda_prev[j], v = l1;
      if (ws->have_prev2) v = 2 * l1 - ws->lambda_prev2[j];
      ws->rhs[j] = v / ws->rscale[j];
    }
    zt_mul(Z, m, kd, ws->rhs, ws->x);
    z_mul(Z, m, kd, ws->x, lam);
    g = dual_eval(p, ws, lam, ws->tval, act, ws->grad);
  } else if (kd > 0) {
    zt_mul(Z, m, kd, ws->dsc, ws->x);
    z_mul(Z, m, kd, ws->x, lam);
    dual_eval(p, ws, lam, ws->tval, act, ws->grad);
    double vd = 0, s = 0;
    int bounded = 0;
    for (int j = 0; j < m; j++) vd += lam[j] * ws->dsc[j];
    for (int i = 0; i < n; i++)
      if (p->kind[i] == SOLVER_UNILATERAL) {
        if (ws->tval[i] > 0) s += solver_act_of_t(ws->tval[i], pw) * ws->tval[i];
        bounded |= isfinite(p->upper[i]);
      }
    double c = s > 0 && vd > 0 ? vd / s : 1.0, alpha = pow(c, pw - 1);
    for (int j = 0; j < m; j++) lam[j] *= alpha;
    if (bounded) {
      g = dual_eval(p, ws, lam, ws->tval, act, ws->grad);
    } else { /* a(alpha t) = c a(t) exactly without upper bounds: the dual at alpha lam by scaling */
      double apow = 0;
      for (int i = 0; i < n; i++) {
        if (p->kind[i] != SOLVER_UNILATERAL) continue;
        apow += solver_act_pow(act[i], pw);
        act[i] *= c;
        ws->tval[i] *= alpha;
      }
      for (int j = 0; j < m; j++) ws->grad[j] = ws->dsc[j] - c * (ws->dsc[j] - ws->grad[j]);
      g = alpha * vd - alpha * c * s + solver_act_pow(c, pw) * apow;
    }
  } else {
    for (int j = 0; j < m; j++) lam[j] = 0;
    g = dual_eval(p, ws, lam, ws->tval, act, ws->grad);
  }
  double resid = 0;
  if (kd > 0) {
    zt_mul(Z, m, kd, ws->grad, ws->zg);
    resid = norm2(ws->zg, kd) / dnorm;
  }
  double nu = NU_INIT;
  int it = 0, converged = resid <= opt->tol;
  double resid_mark = resid, g_mark = g;
  int chord_ok = 1, flat = 0;
  double flat_ref = resid; /* residual where the current run of steps without halving began */
  while (!converged && it < opt->max_iter) {
    it++;
    if (it % STALL_WINDOW == 0) {
      /* Stalled only when neither measure moves: on large activations (weak residuals carrying
       * what the muscles cannot) the ascent climbs steadily while the residual, which is not
       * monotone along it, stays within a factor of two over a window. */
      if (resid > STALL_FACTOR * resid_mark && g - g_mark <= STALL_GAIN * fmax(1.0, fabs(g))) break;
      resid_mark = resid;
      g_mark = g;
    }
    /* Newton step with a fresh Hessian, or a chord step with the last factorisation
     * (from this solve or the previous frame) while those keep cutting the residual fast. */
    int chord = chord_ok && ws->chol_valid && ws->chol_kd == kd;
    if (!chord) {
      reduced_hessian(p, ws, act, kd);
      double dmax = 0;
      for (int c = 0; c < kd; c++) dmax = fmax(dmax, ws->Hk[(size_t)c * kd + c]);
      if (!(dmax > 0)) dmax = 1;
      /* Factor with Levenberg regularisation, more of it while not positive definite. */
      int info = 1;
      for (int tries = 0; info && tries < 8; tries++) {
        if (tries) {
          reduced_from_hz(ws, m, kd);
          nu = fmin(nu * 100, NU_MAX);
        }
        for (int c = 0; c < kd; c++) ws->Hk[(size_t)c * kd + c] += nu * dmax;
        dpotrf_("U", &kd, ws->Hk, &kd, &info);
      }
      ws->chol_valid = 0;
      if (info) break; /* not positive definite even regularised: let the LP judge */
      ws->chol_valid = 1;
      ws->chol_kd = kd;
    }
    double resid_before = resid;
    memcpy(ws->x, ws->zg, sizeof(double) * (size_t)kd);
    chol_solve(ws->Hk, kd, ws->x);
    double slope = 0;
    for (int c = 0; c < kd; c++) slope += ws->zg[c] * ws->x[c];
    z_mul(Z, m, kd, ws->x, ws->dlam);
    /* Line search on the concave phi(alpha) = g(lam + alpha dlam): sufficient increase
     * (Armijo) and a slope reduced to at most LS_CURV of the initial one (weak Wolfe), by
     * extension (model too stiff: elements locked near their switching point) or by a
     * safeguarded secant on phi' (model too soft: elements switching on or off). */
    double alpha = 1, g_try = g, resid_try = resid, lo = 0, hi = -1, dlo = slope, dhi = 0, best = -1;
    for (int ls = 0; ls < MAX_BACKTRACK; ls++) {
      for (int j = 0; j < m; j++) ws->lam_try[j] = lam[j] + alpha * ws->dlam[j];
      g_try = dual_eval(p, ws, ws->lam_try, ws->tval, act_try, ws->grad_try);
      double dphi = 0;
      for (int j = 0; j < m; j++) dphi += ws->grad_try[j] * ws->dlam[j];
      int armijo = g_try >= g + ARMIJO * alpha * slope;
      if (!armijo && alpha * slope <= ROUNDOFF * (1 + fabs(g))) {
        /* increase below roundoff: judge by the gradient norm */
        zt_mul(Z, m, kd, ws->grad_try, ws->rhs);
        armijo = norm2(ws->rhs, kd) / dnorm < resid;
      }
      if (armijo && fabs(dphi) <= LS_CURV * slope) {
        best = alpha;
        break;
      }
      if (armijo && dphi > 0) {
        lo = alpha;
        dlo = dphi;
        best = alpha;
        if (hi < 0) {
          if (alpha * LS_EXTEND > LS_ALPHA_MAX) break;
          alpha *= LS_EXTEND;
          continue;
        }
      } else {
        hi = alpha;
        dhi = dphi;
      }
      /* the maximiser is in (lo, hi): secant on phi', kept away from the ends */
      double a = hi > lo && dlo - dhi > 0 ? lo + (hi - lo) * dlo / (dlo - dhi) : 0.5 * (lo + hi);
      double margin = LS_SAFEGUARD * (hi - lo);
      if (!(a >= lo + margin)) a = lo + margin;
      if (!(a <= hi - margin)) a = hi - margin;
      alpha = a;
    }
    if (best < 0) {
      /* no ascent possible at roundoff level: converged at the floor when the residual is
       * already that small (a warm squat frame stopped at 1.07e-11 against a tolerance of
       * 1e-11), else let the LP judge */
      converged = resid <= FLOOR_CAP;
      break;
    }
    if (best != alpha) {
      alpha = best;
      for (int j = 0; j < m; j++) ws->lam_try[j] = lam[j] + alpha * ws->dlam[j];
      g_try = dual_eval(p, ws, ws->lam_try, ws->tval, act_try, ws->grad_try);
    }
    zt_mul(Z, m, kd, ws->grad_try, ws->rhs);
    resid_try = norm2(ws->rhs, kd) / dnorm;
    nu = alpha >= LS_NEAR_FULL ? fmax(nu * 0.1, NU_MIN) : fmin(nu * 10, NU_MAX);
    memcpy(lam, ws->lam_try, sizeof(double) * (size_t)m);
    double *swap = act;
    act = act_try;
    act_try = swap;
    memcpy(ws->grad, ws->grad_try, sizeof(double) * (size_t)m);
    if (ws->chol_valid) { /* the secant pair of this step corrects the kept factor (bfgs_update) */
      for (int c = 0; c < kd; c++) ws->lam_try[c] = ws->zg[c] - ws->rhs[c], ws->dlam[c] = alpha * ws->x[c];
      if (bfgs_update(ws->Hk, kd, ws->dlam, ws->lam_try, ws->x, ws->grad_try)) ws->chol_valid = 0;
    }
    memcpy(ws->zg, ws->rhs, sizeof(double) * (size_t)kd);
    g = g_try;
    resid = resid_try;
    chord_ok = chord ? resid <= CHORD_RATE * resid_before : 1;
    /* converged at opt->tol, or at the roundoff floor when that lies above it (the attainable
     * accuracy; the KKT residuals reported say what it was) — looked at only once the residual
     * stops falling fast, so a quadratically converging solve never pays for the estimate */
    converged = resid <= opt->tol || (resid <= FLOOR_CAP && resid > FLOOR_SLOW * resid_before &&
                                      resid * dnorm <= FLOOR_SAFETY * resid_floor(p, ws, lam, act));
    /* the estimate can be low on ill-conditioned reduced problems (strengths of 10 N beside
     * 3,000 N): steps that keep wandering at that level without progress also end the solve */
    if (resid <= FLOOR_CAP && resid > 0.5 * flat_ref) {
      flat++;
    } else {
      flat = 0;
      flat_ref = resid;
    }
    converged = converged || flat >= FLOOR_PATIENCE;
    double lmax = 0;
    for (int j = 0; j < m; j++) lmax = fmax(lmax, fabs(lam[j]));
    if (lmax > LAMBDA_DIVERGE) break; /* the dual is unbounded: infeasible */
  }
  if (act != ws->activation) {
    memcpy(ws->activation, act, sizeof(double) * (size_t)n);
    act = ws->activation;
  }
  if (converged && resid > opt->tol) polish(p, ws, Z, kd, dnorm, &resid);
  res->iterations = it;
  /* Primal: unilateral forces from activations, reactions by least squares, multipliers
   * back in original units. */
  for (int i = 0; i < n; i++) ws->f[i] = p->kind[i] == SOLVER_UNILATERAL ? act[i] * p->strength[i] : 0.0;
  recover_reactions(p, ws);
  for (int j = 0; j < m; j++) ws->lambda[j] = lam[j] * ws->rscale[j];
  /* Not converged (the iteration limit, a stall, no ascent, or multipliers diverging as on
   * an infeasible problem): the fast path cannot tell these apart by itself, and says
   * max_iter; solver_solve_frame decides what follows (the phase-1 LP, Ipopt). */
  res->status = converged ? SOLVER_OPTIMAL : SOLVER_MAX_ITER;
  return HEXI_OK;
}
