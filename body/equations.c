/* equations.c — the Newton–Euler equations C f = d of every segment (thesis eq. 6–8), by
 * columns as the recruitment solver takes them: structure compiled once (body_eq_create),
 * numbers refilled per frame (body_eq_fill). Columns and rows as documented in body.h
 * and docs/inverse-dynamics.md. */
#include "body/body_internal.h"

#include <stdlib.h>
#include <string.h>

/* LAPACK: minimum-norm least squares by a complete orthogonal factorisation. */
void dgelsy_(const int *m, const int *n, const int *nrhs, double *a, const int *lda, double *b, const int *ldb,
             int *jpvt, const double *rcond, int *rank, double *work, const int *lwork, int *info);

#define NET_RCOND 1e-12     /* a leading triangle whose condition estimate exceeds 1/this is cut (dgelsy) */
#define MOBILITY_RTOL 1e-10 /* a joint's mobility vectors are dependent below this relative pivot */
#define MAX_COLUMN_BODIES 64 /* bodies one column may touch (a muscle's path) */

body_eq_options body_eq_options_default(void) {
  body_eq_options o = {BODY_ACTUATOR_STRENGTH, BODY_RESIDUAL_FORCE, BODY_RESIDUAL_MOMENT, -1, 0, NULL, NULL, NULL, 0};
  return o;
}

void body_eq_destroy(body_eq *eq) {
  if (eq) hexi_arena_destroy(eq->arena);
}

/* 1 when body b lies in the subtree of joint j (below its child). */
static int in_subtree(const body_model *m, int b, int j) {
  for (int jj = m->body_joint[b]; jj >= 0; jj = m->body_joint[m->joint_parent[jj]])
    if (jj == j) return 1;
  return 0;
}

/* Add body b to the list (nb entries) unless it is the ground or there already. */
static void add_body(int *list, int *nb, int b) {
  if (b <= BODY_GROUND) return;
  for (int i = 0; i < *nb; i++)
    if (list[i] == b) return;
  if (*nb < MAX_COLUMN_BODIES) list[(*nb)++] = b;
}

/* Bodies touched by column i of the layout being built. */
static int column_bodies(const body_model *m, const body_eq *eq, const body_extra_column *extra, int type,
                         int ref, int *list) {
  int nb = 0;
  switch (type) {
  case BODY_COL_MUSCLE:
    for (int p = m->muscle_point_start[ref]; p < m->muscle_point_start[ref + 1]; p++) {
      add_body(list, &nb, m->point_body[p]);
      for (int k = 0; m->point_type[p] == BODY_POINT_MOVING && k < 3; k++) {
        int c = m->point_coord[3 * p + k];
        if (c < 0) continue;
        add_body(list, &nb, m->joint_child[m->coord_joint[c]]);
        add_body(list, &nb, m->joint_parent[m->coord_joint[c]]);
      }
    }
    break;
  case BODY_COL_ACTUATOR: {
    int j = m->coord_joint[ref];
    add_body(list, &nb, m->joint_child[j]);
    add_body(list, &nb, m->joint_parent[j]);
  } break;
  case BODY_COL_RESIDUAL: add_body(list, &nb, eq->residual_body); break;
  case BODY_COL_COUPLER: {
    int jd = m->coord_joint[m->coupler_dep[ref]], ji = m->coord_joint[m->coupler_indep[ref]];
    add_body(list, &nb, m->joint_child[jd]);
    add_body(list, &nb, m->joint_parent[jd]);
    add_body(list, &nb, m->joint_child[ji]);
    add_body(list, &nb, m->joint_parent[ji]);
  } break;
  case BODY_COL_REACTION:
    add_body(list, &nb, m->joint_child[ref]);
    add_body(list, &nb, m->joint_parent[ref]);
    break;
  default:
    add_body(list, &nb, extra[ref].body_a);
    if (extra[ref].body_b >= 0) add_body(list, &nb, extra[ref].body_b);
  }
  return nb;
}

static char *name_of(hexi_arena *arena, const char *fmt, const char *a, const char *b) {
  size_t len = strlen(fmt) + strlen(a) + strlen(b) + 1;
  char *s = hexi_arena_alloc(arena, len, 1);
  if (s) snprintf(s, len, fmt, a, b);
  return s;
}

/* Mobile (unlocked) coordinates of each joint: the coordinates of its axes. */
int body_joint_mobilities(const body_model *m, int j, int coord[6]) {
  int n = 0;
  for (int a = 0; a < 6; a++) {
    int c = m->joint_axis_coord[6 * j + a], seen = 0;
    if (c < 0 || m->coord_locked[c]) continue;
    for (int i = 0; i < n; i++) seen |= coord[i] == c;
    if (!seen) coord[n++] = c;
  }
  return n;
}

static void joint_mobilities(const body_model *m, body_eq *eq) {
  for (int j = 0; j < m->njoint; j++) eq->joint_nmobile[j] = body_joint_mobilities(m, j, eq->joint_mobile + 6 * j);
}

/* Reaction columns of joint j: its constrained directions, none when the options switch it off. */
static int reaction_count(const body_eq *eq, const body_eq_options *opt, int j) {
  return opt->no_reaction && opt->no_reaction[j] ? 0 : 6 - eq->joint_nmobile[j];
}

/* Coordinates that get joint-torque actuators: independent, unlocked, not passive, not spanned
 * by any muscle, and not of a joint from the ground with six mobilities (balanced by
 * residuals). With net_forces: every independent, unlocked, non-passive mobile coordinate. */
static int needs_actuator(const body_model *m, const body_eq *eq, const body_eq_options *opt, int c) {
  int j = m->coord_joint[c];
  if (m->coord_locked[c] || m->coord_coupler[c] >= 0 || (opt->passive && opt->passive[c])) return 0;
  int mobile = 0;
  for (int i = 0; i < eq->joint_nmobile[j]; i++) mobile |= eq->joint_mobile[6 * j + i] == c;
  if (!mobile) return 0;
  if (opt->net_forces) return 1;
  if (m->joint_parent[j] == BODY_GROUND && eq->joint_nmobile[j] == 6) return 0;
  for (int i = 0; i < m->nmuscle; i++) {
    int inside = 0, outside = 0;
    for (int p = m->muscle_point_start[i]; p < m->muscle_point_start[i + 1]; p++) {
      if (in_subtree(m, m->point_body[p], j)) inside = 1;
      else outside = 1;
    }
    if (inside && outside) return 0;
  }
  return 1;
}

static int auto_residual_body(const body_model *m, const body_eq *eq) {
  for (int j = 0; j < m->njoint; j++)
    if (m->joint_parent[j] == BODY_GROUND && eq->joint_nmobile[j] > 0) return m->joint_child[j];
  return -1;
}

body_eq *body_eq_create(const body_model *m, const body_eq_options *opt_in, hexi_error *err) {
  body_eq_options opt = opt_in ? *opt_in : body_eq_options_default();
  for (int i = 0; i < opt.nextra; i++) {
    const body_extra_column *x = &opt.extra[i];
    if (x->body_a < 0 || x->body_a >= m->nbody || x->body_b < -1 || x->body_b >= m->nbody) {
      hexi_fail(err, HEXI_EINPUT, "extra column %d ('%s') names body %d or %d; bodies are 0..%d", i,
                x->name ? x->name : "", x->body_a, x->body_b, m->nbody - 1);
      return NULL;
    }
  }
  hexi_arena *arena = hexi_arena_create(0);
  body_eq *eq = hexi_arena_alloc(arena, 1, sizeof *eq);
  if (!eq) {
    hexi_arena_destroy(arena);
    hexi_fail(err, HEXI_ECOMPUTE, "out of memory compiling the equilibrium equations of model '%s'", m->name);
    return NULL;
  }
  eq->arena = arena;
  eq->model = m;
  size_t nj = (size_t)m->njoint;
  eq->joint_nmobile = hexi_arena_alloc(arena, nj, sizeof *eq->joint_nmobile);
  eq->joint_mobile = hexi_arena_alloc(arena, 6 * nj, sizeof *eq->joint_mobile);
  eq->joint_dual = hexi_arena_alloc(arena, 36 * nj, sizeof *eq->joint_dual);
  eq->joint_reaction = hexi_arena_alloc(arena, 36 * nj, sizeof *eq->joint_reaction);
  if (hexi_arena_failed(arena)) goto oom;
  joint_mobilities(m, eq);
  eq->net_forces = opt.net_forces != 0;
  eq->residual_body = !eq->net_forces && (opt.residual_force > 0 || opt.residual_moment > 0)
                          ? (opt.residual_body >= 0 ? opt.residual_body : auto_residual_body(m, eq))
                          : -1;
  int nact = 0;
  for (int c = 0; c < m->ncoord; c++) nact += needs_actuator(m, eq, &opt, c);
  eq->nmuscle = eq->net_forces ? 0 : m->nmuscle;
  eq->nactuator = eq->net_forces ? nact : 2 * nact;
  /* a +/- pair per direction whose strength is positive (a strength-0 residual would be an
   * unknown fixed at 0) */
  eq->nresidual = eq->residual_body > 0 ? 6 * (opt.residual_force > 0) + 6 * (opt.residual_moment > 0) : 0;
  eq->nreaction = 0;
  for (int j = 0; j < m->njoint; j++) eq->nreaction += reaction_count(eq, &opt, j);
  eq->nextra = opt.nextra;
  eq->col_muscle = 0;
  eq->col_actuator = eq->nmuscle;
  eq->col_residual = eq->col_actuator + eq->nactuator;
  eq->col_coupler = eq->col_residual + eq->nresidual;
  eq->col_reaction = eq->col_coupler + m->ncoupler;
  eq->col_extra = eq->col_reaction + eq->nreaction;
  int n = eq->col_extra + eq->nextra;
  eq->col_type = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_type);
  eq->col_ref = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_ref);
  eq->col_sign = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_sign);
  eq->extra_body = hexi_arena_alloc(arena, 2 * (size_t)eq->nextra, sizeof *eq->extra_body);
  if (hexi_arena_failed(arena)) goto oom;
  for (int x = 0; x < eq->nextra; x++) {
    eq->extra_body[2 * x] = opt.extra[x].body_a;
    eq->extra_body[2 * x + 1] = opt.extra[x].body_b;
  }
  int i = 0;
  for (int mu = 0; mu < eq->nmuscle; mu++, i++) {
    eq->col_type[i] = BODY_COL_MUSCLE;
    eq->col_ref[i] = mu;
  }
  for (int c = 0; c < m->ncoord; c++)
    if (needs_actuator(m, eq, &opt, c))
      for (int s = 1; s >= (eq->net_forces ? 1 : -1); s -= 2, i++) {
        eq->col_type[i] = BODY_COL_ACTUATOR;
        eq->col_ref[i] = c;
        eq->col_sign[i] = s;
      }
  for (int r = 0; r < eq->nresidual; r++, i++) {
    eq->col_type[i] = BODY_COL_RESIDUAL;
    eq->col_ref[i] = r / 2 + (opt.residual_force > 0 ? 0 : 3); /* direction 0..5: forces, then moments */
    eq->col_sign[i] = r % 2 ? -1 : 1;
  }
  for (int c = 0; c < m->ncoupler; c++, i++) {
    eq->col_type[i] = BODY_COL_COUPLER;
    eq->col_ref[i] = c;
  }
  for (int j = 0; j < m->njoint; j++)
    for (int r = 0; r < reaction_count(eq, &opt, j); r++, i++) {
      eq->col_type[i] = BODY_COL_REACTION;
      eq->col_ref[i] = j;
      eq->col_sign[i] = r;
    }
  for (int x = 0; x < eq->nextra; x++, i++) {
    eq->col_type[i] = BODY_COL_EXTRA;
    eq->col_ref[i] = x;
  }
  /* pattern: six rows per touched body, bodies in list order */
  int list[MAX_COLUMN_BODIES], nblock = 0;
  for (i = 0; i < n; i++) nblock += column_bodies(m, eq, opt.extra, eq->col_type[i], eq->col_ref[i], list);
  eq->m = 6 * (m->nbody - 1);
  eq->n = n;
  eq->nnz = 6 * nblock;
  eq->col_start = hexi_arena_alloc(arena, (size_t)n + 1, sizeof *eq->col_start);
  eq->row = hexi_arena_alloc(arena, (size_t)eq->nnz, sizeof *eq->row);
  eq->val = hexi_arena_alloc(arena, (size_t)eq->nnz, sizeof *eq->val);
  eq->d = hexi_arena_alloc(arena, (size_t)eq->m, sizeof *eq->d);
  eq->col_kind = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_kind);
  eq->col_strength = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_strength);
  eq->col_upper = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_upper);
  eq->col_name = hexi_arena_alloc(arena, (size_t)n, sizeof *eq->col_name);
  eq->block_body = hexi_arena_alloc(arena, (size_t)nblock, sizeof *eq->block_body);
  if (hexi_arena_failed(arena)) goto oom;
  for (i = 0; i < n; i++) {
    eq->col_kind[i] = BODY_UNILATERAL;
    eq->col_strength[i] = 1.0;
    eq->col_upper[i] = INFINITY;
  }
  int blk = 0;
  for (i = 0; i < n; i++) {
    eq->col_start[i] = 6 * blk;
    int nb = column_bodies(m, eq, opt.extra, eq->col_type[i], eq->col_ref[i], list);
    for (int k = 0; k < nb; k++, blk++) {
      eq->block_body[blk] = list[k];
      for (int r = 0; r < 6; r++) eq->row[6 * blk + r] = 6 * (list[k] - 1) + r;
    }
    int type = eq->col_type[i], ref = eq->col_ref[i], sign = eq->col_sign[i];
    static const char *axis_name[] = {"FX", "FY", "FZ", "MX", "MY", "MZ"};
    char buf[32];
    switch (type) {
    case BODY_COL_MUSCLE:
      eq->col_strength[i] = m->muscle_max_isometric_force[ref];
      eq->col_name[i] = name_of(eq->arena, "%s%s", m->muscle_name[ref], "");
      break;
    case BODY_COL_ACTUATOR:
      if (eq->net_forces) {
        eq->col_kind[i] = BODY_FREE;
        eq->col_name[i] = name_of(eq->arena, "%s_%s", m->coord_name[ref],
                             m->coord_motion[ref] == BODY_TRANSLATIONAL ? "force" : "moment");
        break;
      }
      eq->col_strength[i] = opt.actuator_strength;
      eq->col_name[i] = name_of(eq->arena, "%s_actuator%s", m->coord_name[ref], sign > 0 ? "+" : "-");
      break;
    case BODY_COL_RESIDUAL:
      eq->col_strength[i] = ref < 3 ? opt.residual_force : opt.residual_moment;
      snprintf(buf, sizeof buf, "%s%s", axis_name[ref], sign > 0 ? "+" : "-");
      eq->col_name[i] = name_of(eq->arena, "residual_%s_%s", m->body_name[eq->residual_body], buf);
      break;
    case BODY_COL_COUPLER:
      eq->col_kind[i] = BODY_FREE;
      eq->col_name[i] = name_of(eq->arena, "coupler_%s%s", m->coupler_name[ref], "");
      break;
    case BODY_COL_REACTION:
      eq->col_kind[i] = BODY_FREE;
      snprintf(buf, sizeof buf, "%d", sign);
      eq->col_name[i] = name_of(eq->arena, "reaction_%s_%s", m->joint_name[ref], buf);
      break;
    default: {
      const body_extra_column *x = &opt.extra[ref];
      eq->col_kind[i] = x->kind;
      eq->col_strength[i] = x->strength;
      eq->col_upper[i] = x->upper;
      eq->col_name[i] = name_of(eq->arena, "%s%s", x->name ? x->name : "extra", "");
    }
    }
    if (!eq->col_name[i]) goto oom;
  }
  eq->col_start[n] = 6 * blk;
  eq->row_work = hexi_arena_alloc(arena, (size_t)eq->m, sizeof *eq->row_work);
  if (hexi_arena_failed(arena)) goto oom;
  if (eq->net_forces) {
    /* dense C, the right-hand side and dgelsy's work, sized once by a workspace query */
    int rows = eq->m, cols = eq->n, lda = rows > 1 ? rows : 1, ldb = rows > cols ? rows : cols, nrhs = 1, rank = 0,
        info = 0, query = -1;
    ldb = ldb > 1 ? ldb : 1;
    double size = 0.0, rcond = NET_RCOND;
    eq->net_jpvt = hexi_arena_alloc(arena, (size_t)cols, sizeof *eq->net_jpvt);
    if (hexi_arena_failed(arena)) goto oom;
    dgelsy_(&rows, &cols, &nrhs, NULL, &lda, NULL, &ldb, eq->net_jpvt, &rcond, &rank, &size, &query, &info);
    eq->net_lwork = info == 0 && size >= 1 ? (int)size : 1;
    size_t dense = (size_t)rows * (size_t)cols + (size_t)ldb;
    eq->net_work = hexi_arena_alloc(arena, dense + (size_t)eq->net_lwork, sizeof *eq->net_work);
    if (hexi_arena_failed(arena)) goto oom;
  }
  return eq;
oom:
  body_eq_destroy(eq);
  hexi_fail(err, HEXI_ECOMPUTE, "out of memory compiling the equilibrium equations of model '%s'", m->name);
  return NULL;
}

/* Add to column col the load force F at point x plus moment M on body b (ground skipped). */
static void add_load(body_eq *eq, const body_dyn *d, int col, int b, const double F[3], const double x[3],
                     const double M[3]) {
  if (b <= BODY_GROUND) return;
  for (int e = eq->col_start[col]; e < eq->col_start[col + 1]; e += 6) {
    if (eq->block_body[e / 6] != b) continue;
    double r[3], t[3];
    hexi_v3_sub(r, x, d->com_pos + 3 * b);
    hexi_v3_cross(t, r, F);
    for (int k = 0; k < 3; k++) {
      eq->val[e + k] += F[k];
      eq->val[e + 3 + k] += t[k] + M[k];
    }
    return;
  }
}

/* Wrench W = (F, M at the origin of joint j's child frame), times s, on the child and its
 * opposite on the parent. */
static void add_joint_wrench(body_eq *eq, const body_kin *k, const body_dyn *d, int col, int j,
                             const double W[6], double s) {
  const body_model *m = eq->model;
  double F[3], M[3], Fn[3], Mn[3];
  hexi_v3_scale(F, W, s);
  hexi_v3_scale(M, W + 3, s);
  hexi_v3_scale(Fn, F, -1.0);
  hexi_v3_scale(Mn, M, -1.0);
  add_load(eq, d, col, m->joint_child[j], F, k->joint_origin + 3 * j, M);
  add_load(eq, d, col, m->joint_parent[j], Fn, k->joint_origin + 3 * j, Mn);
}

/* Solve the n x n system G X = I in place (X into inv) by Gauss–Jordan with partial
 * pivoting; 0 when a pivot is below MOBILITY_RTOL of the largest diagonal. */
static int small_inverse(int n, double *G, double *inv) {
  double scale = 0.0;
  for (int i = 0; i < n; i++) scale = fmax(scale, fabs(G[i * n + i]));
  for (int i = 0; i < n * n; i++) inv[i] = (i / n == i % n);
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(G[r * n + c]) > fabs(G[piv * n + c])) piv = r;
    if (!(fabs(G[piv * n + c]) > MOBILITY_RTOL * scale)) return 0;
    for (int k = 0; k < n; k++) {
      double t = G[c * n + k]; G[c * n + k] = G[piv * n + k]; G[piv * n + k] = t;
      t = inv[c * n + k]; inv[c * n + k] = inv[piv * n + k]; inv[piv * n + k] = t;
    }
    double dinv = 1.0 / G[c * n + c];
    for (int k = 0; k < n; k++) {
      G[c * n + k] *= dinv;
      inv[c * n + k] *= dinv;
    }
    for (int r = 0; r < n; r++) {
      if (r == c) continue;
      double f = G[r * n + c];
      if (f == 0.0) continue;
      for (int k = 0; k < n; k++) {
        G[r * n + k] -= f * G[c * n + k];
        inv[r * n + k] -= f * inv[c * n + k];
      }
    }
  }
  return 1;
}

/* Per joint: mobility twists S_c = (v of the child-frame origin, w) per unit speed of each
 * mobile coordinate; their dual wrenches (W_c . S_l = delta_cl), and an orthonormal basis
 * of the wrenches that do no work on any S_c (the reactions). Returns 0 when the
 * mobilities were degenerate at this pose. */
static int joint_frames(body_eq *eq, const body_kin *k, int j) {
  const body_model *m = eq->model;
  int nmob = eq->joint_nmobile[j], ok = 1;
  double S[36] = {0}, G[36], Ginv[36], Q[36];
  for (int i = 0; i < nmob; i++) {
    int c = eq->joint_mobile[6 * j + i];
    for (int a = 0; a < 6; a++) {
      if (m->joint_axis_coord[6 * j + a] != c) continue;
      const double *u = k->joint_axis_g + 18 * j + 3 * a;
      double s = k->joint_rate[6 * j + a];
      double *dst = S + 6 * i + (a < 3 ? 3 : 0);
      hexi_v3_axpy(dst, dst, s, u);
    }
  }
  for (int r = 0; r < nmob; r++)
    for (int c = 0; c < nmob; c++) {
      double g = 0.0;
      for (int e = 0; e < 6; e++) g += S[6 * r + e] * S[6 * c + e];
      G[r * nmob + c] = g;
    }
  double *dual = eq->joint_dual + 36 * j;
  memset(dual, 0, 36 * sizeof *dual);
  if (nmob > 0 && small_inverse(nmob, G, Ginv)) {
    for (int i = 0; i < nmob; i++)
      for (int l = 0; l < nmob; l++)
        for (int e = 0; e < 6; e++) dual[6 * i + e] += Ginv[i * nmob + l] * S[6 * l + e];
  } else if (nmob > 0) {
    ok = 0;
  }
  /* orthonormal basis of the mobilities, then complete it greedily from the unit vectors */
  int nq = 0;
  for (int i = 0; i < nmob; i++) {
    double v[6];
    memcpy(v, S + 6 * i, sizeof v);
    for (int q = 0; q < nq; q++) {
      double dot = 0.0;
      for (int e = 0; e < 6; e++) dot += v[e] * Q[6 * q + e];
      for (int e = 0; e < 6; e++) v[e] -= dot * Q[6 * q + e];
    }
    double norm = 0.0;
    for (int e = 0; e < 6; e++) norm += v[e] * v[e];
    norm = sqrt(norm);
    if (norm > MOBILITY_RTOL) {
      for (int e = 0; e < 6; e++) Q[6 * nq + e] = v[e] / norm;
      nq++;
    }
  }
  double *react = eq->joint_reaction + 36 * j;
  for (int r = 0; r < 6 - nmob; r++) {
    double best[6] = {0}, best_norm = -1.0;
    for (int u = 0; u < 6; u++) {
      double v[6] = {0};
      v[u] = 1.0;
      for (int q = 0; q < nq; q++)
        for (int e = 0; e < 6; e++) v[e] -= Q[6 * q + u] * Q[6 * q + e];
      double norm = 0.0;
      for (int e = 0; e < 6; e++) norm += v[e] * v[e];
      if (norm > best_norm + MOBILITY_RTOL) {
        best_norm = norm;
        memcpy(best, v, sizeof v);
      }
    }
    best_norm = sqrt(best_norm);
    if (nq >= 6 || !(best_norm > MOBILITY_RTOL)) {
      ok = 0;
      memset(react + 6 * r, 0, 6 * sizeof *react);
      continue;
    }
    for (int e = 0; e < 6; e++) Q[6 * nq + e] = react[6 * r + e] = best[e] / best_norm;
    nq++;
  }
  return ok;
}

/* Position of coordinate c among the mobilities of its joint, -1 when not mobile. */
static int mobile_index(const body_eq *eq, int j, int c) {
  for (int i = 0; i < eq->joint_nmobile[j]; i++)
    if (eq->joint_mobile[6 * j + i] == c) return i;
  return -1;
}

/* Muscle column col (muscle mu): a unit tension along each straight piece between active
 * points on different bodies pulls both ends towards each other. A MovingPathPoint also
 * slides in its body as its coordinates change: the tension then does work on those
 * coordinates, tension . R (d location / d q_c), put in as that generalized force through
 * the dual wrench of q_c at its joint (as OpenSim's GeometryPath does). */
static void fill_muscle(body_eq *eq, const body_kin *k, const body_dyn *d, int col, int mu) {
  const body_model *m = eq->model;
  static const double zero[3] = {0, 0, 0};
  int prev = -1;
  for (int q = m->muscle_point_start[mu]; q < m->muscle_point_start[mu + 1]; q++) {
    if (!k->point_active[q]) continue;
    double e[3];
    if (prev >= 0 && m->point_body[prev] != m->point_body[q]) {
      hexi_v3_sub(e, k->point_pos + 3 * q, k->point_pos + 3 * prev);
      if (hexi_v3_normalize(e) > 0) {
        double en[3];
        hexi_v3_scale(en, e, -1.0);
        add_load(eq, d, col, m->point_body[prev], e, k->point_pos + 3 * prev, zero);
        add_load(eq, d, col, m->point_body[q], en, k->point_pos + 3 * q, zero);
      }
    }
    prev = q;
  }
  /* moving points: force on point q = (unit towards next) - (unit from previous) */
  prev = -1;
  for (int q = m->muscle_point_start[mu]; q < m->muscle_point_start[mu + 1]; q++) {
    if (!k->point_active[q]) continue;
    if (m->point_type[q] == BODY_POINT_MOVING) {
      double F[3] = {0, 0, 0}, e[3];
      if (prev >= 0) {
        hexi_v3_sub(e, k->point_pos + 3 * prev, k->point_pos + 3 * q);
        if (hexi_v3_normalize(e) > 0) hexi_v3_add(F, F, e);
      }
      for (int nx = q + 1; nx < m->muscle_point_start[mu + 1]; nx++) {
        if (!k->point_active[nx]) continue;
        hexi_v3_sub(e, k->point_pos + 3 * nx, k->point_pos + 3 * q);
        if (hexi_v3_normalize(e) > 0) hexi_v3_add(F, F, e);
        break;
      }
      const double *R = k->body_R + 9 * m->point_body[q];
      for (int c3 = 0; c3 < 3; c3++) {
        int c = m->point_coord[3 * q + c3];
        if (c < 0) continue;
        int j = m->coord_joint[c], at = mobile_index(eq, j, c);
        if (at < 0) continue;
        double v[3];
        body_func_eval(m, m->point_func[3 * q + c3], k->q[c], v);
        double gen = v[1] * (F[0] * R[c3] + F[1] * R[3 + c3] + F[2] * R[6 + c3]);
        add_joint_wrench(eq, k, d, col, j, eq->joint_dual + 36 * j + 6 * at, gen);
      }
    }
    prev = q;
  }
}

void body_eq_fill(body_eq *eq, const body_kin *k, body_dyn *d, int nload, const body_load *load) {
  const body_model *m = eq->model;
  body_net_loads(m, k, d, nload, load);
  for (int b = 1; b < m->nbody; b++)
    for (int r = 0; r < 3; r++) {
      eq->d[6 * (b - 1) + r] = d->body_force[3 * b + r];
      eq->d[6 * (b - 1) + 3 + r] = d->body_moment[3 * b + r];
    }
  memset(eq->val, 0, (size_t)eq->col_start[eq->n] * sizeof *eq->val);
  int degenerate = 0;
  for (int j = 0; j < m->njoint; j++) degenerate |= !joint_frames(eq, k, j);
  eq->warnings += degenerate;
  static const double zero[3] = {0, 0, 0};
  for (int i = 0; i < eq->col_extra; i++) {
    int ref = eq->col_ref[i], sign = eq->col_sign[i];
    switch (eq->col_type[i]) {
    case BODY_COL_MUSCLE: fill_muscle(eq, k, d, i, ref); break;
    case BODY_COL_ACTUATOR: {
      int j = m->coord_joint[ref];
      add_joint_wrench(eq, k, d, i, j, eq->joint_dual + 36 * j + 6 * mobile_index(eq, j, ref), sign);
    } break;
    case BODY_COL_RESIDUAL: {
      double v[3] = {0, 0, 0};
      v[ref % 3] = sign;
      int b = eq->residual_body;
      add_load(eq, d, i, b, ref < 3 ? v : zero, d->com_pos + 3 * b, ref < 3 ? zero : v);
    } break;
    case BODY_COL_COUPLER: {
      int dep = m->coupler_dep[ref], ind = m->coupler_indep[ref];
      int jd = m->coord_joint[dep], ji = m->coord_joint[ind], id = mobile_index(eq, jd, dep),
          ii = mobile_index(eq, ji, ind);
      if (id >= 0) add_joint_wrench(eq, k, d, i, jd, eq->joint_dual + 36 * jd + 6 * id, 1.0);
      if (ii >= 0) add_joint_wrench(eq, k, d, i, ji, eq->joint_dual + 36 * ji + 6 * ii, -k->coupler_rate[ref]);
    } break;
    default: /* BODY_COL_REACTION */
      add_joint_wrench(eq, k, d, i, ref, eq->joint_reaction + 36 * ref + 6 * sign, 1.0);
    }
  }
}

void body_eq_set_extra(body_eq *eq, const body_dyn *d, int x, const double force[3], const double point[3],
                         const double moment[3]) {
  int col = eq->col_extra + x;
  memset(eq->val + eq->col_start[col], 0, (size_t)(eq->col_start[col + 1] - eq->col_start[col]) * sizeof *eq->val);
  double Fn[3], Mn[3];
  hexi_v3_scale(Fn, force, -1.0);
  hexi_v3_scale(Mn, moment, -1.0);
  add_load(eq, d, col, eq->extra_body[2 * x], force, point, moment);
  if (eq->extra_body[2 * x + 1] >= 0) add_load(eq, d, col, eq->extra_body[2 * x + 1], Fn, point, Mn);
}

void body_eq_joint_reaction(const body_eq *eq, const double *f, int joint, double force[3], double moment[3]) {
  hexi_v3_set(force, 0, 0, 0);
  hexi_v3_set(moment, 0, 0, 0);
  for (int i = eq->col_reaction; i < eq->col_extra; i++) {
    if (eq->col_ref[i] != joint) continue;
    const double *W = eq->joint_reaction + 36 * joint + 6 * eq->col_sign[i];
    hexi_v3_axpy(force, force, f[i], W);
    hexi_v3_axpy(moment, moment, f[i], W + 3);
  }
}

double body_eq_residual(body_eq *eq, const double *f) {
  double *r = eq->row_work, worst = 0.0;
  for (int j = 0; j < eq->m; j++) r[j] = -eq->d[j];
  for (int i = 0; i < eq->n; i++)
    for (int e = eq->col_start[i]; e < eq->col_start[i + 1]; e++) r[eq->row[e]] += eq->val[e] * f[i];
  for (int j = 0; j < eq->m; j++) worst = fmax(worst, fabs(r[j]));
  return worst;
}

hexi_status body_eq_net_forces(body_eq *eq, double *f, double *tau, double *residual, hexi_error *err) {
  const body_model *m = eq->model;
  if (!eq->net_forces)
    return hexi_fail(err, HEXI_EINPUT, "body_eq_net_forces: the equations of model '%s' were not created with "
                     "net_forces = 1", m->name);
  for (int i = 0; i < eq->n; i++)
    if (eq->col_kind[i] != BODY_FREE)
      return hexi_fail(err, HEXI_EINPUT, "body_eq_net_forces: unknown %d ('%s') is not free; inverse dynamics "
                       "through the equations takes free unknowns only", i, eq->col_name[i] ? eq->col_name[i] : "");
  int rows = eq->m, cols = eq->n, lda = rows > 1 ? rows : 1, ldb = rows > cols ? rows : cols, nrhs = 1, rank = 0,
      info = 0;
  ldb = ldb > 1 ? ldb : 1;
  double rcond = NET_RCOND, *A = eq->net_work, *b = A + (size_t)rows * (size_t)cols, *work = b + ldb;
  memset(A, 0, (size_t)rows * (size_t)cols * sizeof *A);
  for (int i = 0; i < cols; i++)
    for (int e = eq->col_start[i]; e < eq->col_start[i + 1]; e++) A[(size_t)i * rows + eq->row[e]] += eq->val[e];
  memset(b, 0, (size_t)ldb * sizeof *b);
  memcpy(b, eq->d, (size_t)rows * sizeof *b);
  memset(eq->net_jpvt, 0, (size_t)cols * sizeof *eq->net_jpvt);
  if (rows > 0 && cols > 0)
    dgelsy_(&rows, &cols, &nrhs, A, &lda, b, &ldb, eq->net_jpvt, &rcond, &rank, work, &eq->net_lwork, &info);
  if (info)
    return hexi_fail(err, HEXI_ECOMPUTE, "the least-squares solve of the equations of model '%s' failed (dgelsy info %d)",
                     m->name, info);
  memcpy(f, b, (size_t)cols * sizeof *f);
  if (tau) {
    memset(tau, 0, (size_t)m->ncoord * sizeof *tau);
    for (int i = eq->col_actuator; i < eq->col_actuator + eq->nactuator; i++) tau[eq->col_ref[i]] = f[i];
  }
  if (residual) *residual = body_eq_residual(eq, f);
  return HEXI_OK;
}

static void add_wrench(double W[6], double s, const double *V) {
  for (int e = 0; e < 6; e++) W[e] += s * V[e];
}

void body_eq_joint_load(const body_eq *eq, const body_kin *kin, const double *f, int j, double W[6]) {
  const body_model *m = eq->model;
  body_eq_joint_reaction(eq, f, j, W, W + 3);
  const double *dual = eq->joint_dual + 36 * j;
  for (int i = eq->col_actuator; i < eq->col_actuator + eq->nactuator; i++) {
    int c = eq->col_ref[i], k = m->coord_joint[c] == j ? mobile_index(eq, j, c) : -1;
    if (k >= 0) add_wrench(W, f[i] * eq->col_sign[i], dual + 6 * k);
  }
  for (int i = eq->col_coupler; i < eq->col_coupler + m->ncoupler; i++) {
    int cp = eq->col_ref[i], dep = m->coupler_dep[cp], ind = m->coupler_indep[cp];
    int kd = m->coord_joint[dep] == j ? mobile_index(eq, j, dep) : -1;
    int ki = m->coord_joint[ind] == j ? mobile_index(eq, j, ind) : -1;
    if (kd >= 0) add_wrench(W, f[i], dual + 6 * kd);
    if (ki >= 0) add_wrench(W, -f[i] * kin->coupler_rate[cp], dual + 6 * ki);
  }
}

double body_joint_load_project(const body_model *m, const body_kin *kin, int c, const double W[6]) {
  int j = m->coord_joint[c];
  double tau = 0.0;
  for (int a = 0; a < 6; a++)
    if (m->joint_axis_coord[6 * j + a] == c)
      tau += kin->joint_rate[6 * j + a] * hexi_v3_dot(kin->joint_axis_g + 18 * j + 3 * a, a < 3 ? W + 3 : W);
  return tau;
}
