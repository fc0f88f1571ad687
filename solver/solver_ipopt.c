/* The reference path: Ipopt 3.11 through its C interface on the primal problem, in
 * activations a_i = f_i / N_i for unilateral unknowns (rows scaled as in the fast path).
 * Polynomial: minimise sum a_i^p. Min/max: minimise t subject to a_i - t <= 0.
 *
 * Built once. Ipopt's C interface copies the variable and constraint bounds when the problem
 * is created and cannot change them, so the formulation keeps them independent of the frame:
 * - the equality rows are g_j(x) = rscale_j ((C f)_j - d_j) = 0, d read in ev_g, not bounds;
 * - every unilateral unknown is a variable, also of strength 0 (its column is scaled by
 *   N_i = 0, so the objective drives its activation to 0 and f = N a = 0), and every free
 *   unknown with entries: the sizes and the Jacobian's pattern follow from the workspace's
 *   pattern alone;
 * - the activation bounds [0, upper_i] are bounds: hexi fixes upper per study (body_eq_create
 *   sets it when the columns are made), so a change of upper is rare, and then the problem
 *   is created again (bounds compared per Ipopt solve, n numbers; docs/solver.md).
 * One IpoptProblem per criterion type (their sizes and options differ), created at the first
 * solve with that criterion and reused by IpoptSolve for every later one; the arrays Ipopt
 * reads and fills (x, multipliers, bounds, scales, var_col) come with the workspace. Ipopt
 * allocates inside every call (its algorithm objects, MUMPS): those calls are bracketed by
 * hexi_library_call_begin/end. */
#include "solver/solver_internal.h"

#include <coin/IpStdCInterface.h>
#include <stdlib.h>
#include <string.h>

#define IPOPT_TOL 1e-16      /* Ipopt's tol, constr_viol_tol, dual_inf_tol and compl_inf_tol */
#define IPOPT_TOL_MINMAX 1e-12 /* the same for min/max: on these degenerate LPs Ipopt creeps for thousands of
                                 iterations below this (and stops short of 1e-16); our KKT check judges */
#define IPOPT_MIN_ITER 3000  /* Ipopt iteration limit at least this */
#define IPOPT_START_ACT 0.1  /* starting activation (or half the upper bound when smaller) */
#define IPOPT_MU_MIN 1e-20  /* let the barrier go far below the default for exact complementarity */
#define IPOPT_ACCEPT_KKT 1e-9 /* KKT residuals (solver_kkt) that make any Ipopt stop an optimum */
#define IPOPT_ACCEPTABLE_TOL 1e-12 /* Ipopt's acceptable_tol (its default 1e-6 is too loose for a reference) */
#define IPOPT_INF 2e19       /* Ipopt's infinity */

/* What the callbacks read: set before every IpoptSolve. */
typedef struct ipopt_data {
  const solver_problem *p;
  const double *rscale;
  int nvar, nu;          /* variables except t; the first nu are activations of unilateral unknowns */
  int minmax;            /* 1: variable nvar is t */
  const int *var_col;    /* unknown of each variable except t (nvar) */
  const double *scale;   /* column scale of each variable: N_i (unilateral) or 1, this solve (nvar) */
  int iterations;
} ipopt_data;

/* One Ipopt problem (polynomial or min/max). */
typedef struct ipopt_run {
  IpoptProblem ip; /* NULL until the first solve with this criterion type */
  double *upper;   /* the activation bounds ip was created with (nu) */
  int max_iter;    /* the max_iter option it was last given */
} ipopt_run;

struct solver_ipopt_state {
  int m, nu, nvar, nnz;   /* equations; variables as in ipopt_data; Jacobian entries of the equality rows */
  int *var_col;           /* (nvar) */
  double *scale;          /* (nvar) */
  double *x, *xl, *xu;    /* start and solution, bounds (nvar + 1) */
  double *gl, *gu, *mult; /* constraint bounds and multipliers (m + nu) */
  ipopt_data D;
  ipopt_run run[2];       /* [SOLVER_POLYNOMIAL], [SOLVER_MINMAX] */
};

static Bool ev_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud) {
  ipopt_data *D = ud;
  if (D->minmax) {
    *obj = x[n - 1];
    return TRUE;
  }
  double s = 0, pw = D->p->criterion.power;
  for (int v = 0; v < D->nu; v++) s += pow(fabs(x[v]), pw);
  *obj = s;
  return TRUE;
}

static Bool ev_grad_f(Index n, Number *x, Bool new_x, Number *g, UserDataPtr ud) {
  ipopt_data *D = ud;
  memset(g, 0, sizeof(double) * (size_t)n);
  if (D->minmax) {
    g[n - 1] = 1;
    return TRUE;
  }
  double pw = D->p->criterion.power;
  for (int v = 0; v < D->nu; v++) g[v] = pw * pow(fabs(x[v]), pw - 1);
  return TRUE;
}

static Bool ev_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud) {
  ipopt_data *D = ud;
  const solver_problem *p = D->p;
  memset(g, 0, sizeof(double) * (size_t)m);
  for (int v = 0; v < D->nvar; v++) {
    int i = D->var_col[v];
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++)
      g[p->row[k]] += D->rscale[p->row[k]] * D->scale[v] * p->val[k] * x[v];
  }
  for (int j = 0; j < p->m; j++) g[j] -= D->rscale[j] * p->d[j]; /* the bounds are 0: d changes per frame */
  if (D->minmax)
    for (int v = 0; v < D->nu; v++) g[p->m + v] = x[v] - x[n - 1];
  return TRUE;
}

static Bool ev_jac_g(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow, Index *jCol, Number *values,
                     UserDataPtr ud) {
  ipopt_data *D = ud;
  const solver_problem *p = D->p;
  int e = 0;
  for (int v = 0; v < D->nvar; v++) {
    int i = D->var_col[v];
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++, e++) {
      if (values) values[e] = D->rscale[p->row[k]] * D->scale[v] * p->val[k];
      else {
        iRow[e] = p->row[k];
        jCol[e] = v;
      }
    }
  }
  if (D->minmax)
    for (int v = 0; v < D->nu; v++, e += 2) {
      if (values) {
        values[e] = 1;
        values[e + 1] = -1;
      } else {
        iRow[e] = iRow[e + 1] = p->m + v;
        jCol[e] = v;
        jCol[e + 1] = n - 1;
      }
    }
  return TRUE;
}

static Bool ev_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda, Bool new_lambda,
                 Index nele, Index *iRow, Index *jCol, Number *values, UserDataPtr ud) {
  ipopt_data *D = ud;
  if (D->minmax) return TRUE;
  double pw = D->p->criterion.power;
  for (int v = 0; v < D->nu; v++) {
    if (values) values[v] = obj_factor * pw * (pw - 1) * pow(fabs(x[v]), pw - 2);
    else iRow[v] = jCol[v] = v;
  }
  return TRUE;
}

static Bool ev_iter(Index alg_mod, Index iter_count, Number obj_value, Number inf_pr, Number inf_du, Number mu,
                    Number d_norm, Number regularization_size, Number alpha_du, Number alpha_pr, Index ls_trials,
                    UserDataPtr ud) {
  ((ipopt_data *)ud)->iterations = iter_count;
  return TRUE;
}

struct solver_ipopt_state *solver_ipopt_state_create(hexi_arena *arena, const solver_problem *p) {
  int m = p->m, n = p->n, nu = 0, nvar = 0, nnz = 0;
  for (int i = 0; i < n; i++) {
    int len = p->col_start[i + 1] - p->col_start[i];
    nu += p->kind[i] == SOLVER_UNILATERAL;
    nvar += p->kind[i] == SOLVER_UNILATERAL || len > 0;
    nnz += p->kind[i] == SOLVER_UNILATERAL || len > 0 ? len : 0;
  }
  struct solver_ipopt_state *s = hexi_arena_alloc(arena, 1, sizeof *s);
  if (!s) return NULL;
  s->m = m;
  s->nu = nu;
  s->nvar = nvar;
  s->nnz = nnz;
  s->var_col = hexi_arena_alloc(arena, (size_t)nvar + 1, sizeof *s->var_col);
  s->scale = hexi_arena_alloc(arena, (size_t)nvar + 1, sizeof *s->scale);
  s->x = hexi_arena_alloc(arena, (size_t)nvar + 1, sizeof *s->x);
  s->xl = hexi_arena_alloc(arena, (size_t)nvar + 1, sizeof *s->xl);
  s->xu = hexi_arena_alloc(arena, (size_t)nvar + 1, sizeof *s->xu);
  s->gl = hexi_arena_alloc(arena, (size_t)(m + nu), sizeof *s->gl);
  s->gu = hexi_arena_alloc(arena, (size_t)(m + nu), sizeof *s->gu);
  s->mult = hexi_arena_alloc(arena, (size_t)(m + nu), sizeof *s->mult);
  for (int r = 0; r < 2; r++) s->run[r].upper = hexi_arena_alloc(arena, (size_t)nu + 1, sizeof(double));
  if (hexi_arena_failed(arena)) return NULL;
  /* the unilateral unknowns first (the activations the objective sums), then the free ones
   * with entries (a free unknown no equation touches is 0 and not a variable) */
  int v = 0;
  for (int i = 0; i < n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL) s->var_col[v++] = i;
  for (int i = 0; i < n; i++)
    if (p->kind[i] == SOLVER_FREE && p->col_start[i + 1] > p->col_start[i]) s->var_col[v++] = i;
  return s;
}

void solver_ipopt_state_destroy(struct solver_ipopt_state *s) {
  if (!s) return;
  hexi_library_call_begin();
  for (int r = 0; r < 2; r++)
    if (s->run[r].ip) FreeIpoptProblem(s->run[r].ip);
  hexi_library_call_end();
  s->run[0].ip = s->run[1].ip = NULL;
}

/* The Ipopt problem for this solve's criterion: created at its first use, and again when the
 * activation bounds changed since it was created (Ipopt cannot change bounds); its max_iter
 * option follows opt. */
static IpoptProblem ipopt_problem(struct solver_ipopt_state *s, const solver_problem *p, int minmax, int max_iter) {
  ipopt_run *run = &s->run[minmax];
  int nu = s->nu, same = run->ip != NULL;
  for (int v = 0; same && v < nu; v++) same = run->upper[v] == p->upper[s->var_col[v]];
  if (!same) {
    for (int v = 0; v < s->nvar; v++) {
      int i = s->var_col[v];
      s->xl[v] = v < nu ? 0 : -IPOPT_INF;
      s->xu[v] = v < nu && isfinite(p->upper[i]) ? p->upper[i] : IPOPT_INF;
      if (v < nu) run->upper[v] = p->upper[i];
    }
    s->xl[s->nvar] = 0; /* t */
    s->xu[s->nvar] = IPOPT_INF;
    for (int j = 0; j < s->m; j++) s->gl[j] = s->gu[j] = 0; /* g = rscale (C f - d) */
    for (int v = 0; v < nu; v++) {
      s->gl[s->m + v] = -IPOPT_INF;
      s->gu[s->m + v] = 0;
    }
    int nvar = s->nvar + minmax, ncon = s->m + (minmax ? nu : 0);
    int nele_jac = s->nnz + (minmax ? 2 * nu : 0), nele_hess = minmax ? 0 : nu;
    double tol = minmax ? IPOPT_TOL_MINMAX : IPOPT_TOL;
    hexi_library_call_begin();
    if (run->ip) FreeIpoptProblem(run->ip);
    IpoptProblem ip =
        CreateIpoptProblem(nvar, s->xl, s->xu, ncon, s->gl, s->gu, nele_jac, nele_hess, 0, ev_f, ev_g, ev_grad_f, ev_jac_g, ev_h);
    if (ip) {
      AddIpoptIntOption(ip, "print_level", 0);
      AddIpoptStrOption(ip, "sb", "yes");
      AddIpoptNumOption(ip, "tol", tol);
      AddIpoptNumOption(ip, "constr_viol_tol", tol);
      AddIpoptNumOption(ip, "dual_inf_tol", tol);
      AddIpoptNumOption(ip, "compl_inf_tol", tol);
      AddIpoptNumOption(ip, "acceptable_tol", IPOPT_ACCEPTABLE_TOL);
      AddIpoptNumOption(ip, "bound_relax_factor", 0.0);
      AddIpoptNumOption(ip, "mu_min", IPOPT_MU_MIN);
      AddIpoptIntOption(ip, "max_iter", max_iter);
      AddIpoptStrOption(ip, "mu_strategy", "adaptive");
      AddIpoptStrOption(ip, "jac_c_constant", "yes");
      if (minmax) {
        AddIpoptStrOption(ip, "jac_d_constant", "yes");
        AddIpoptStrOption(ip, "hessian_constant", "yes");
      }
      SetIntermediateCallback(ip, ev_iter);
    }
    hexi_library_call_end();
    run->ip = ip;
    run->max_iter = max_iter;
  } else if (run->max_iter != max_iter) {
    hexi_library_call_begin();
    AddIpoptIntOption(run->ip, "max_iter", max_iter);
    hexi_library_call_end();
    run->max_iter = max_iter;
  }
  return run->ip;
}

hexi_status solver_ipopt_solve(const solver_problem *p, const solver_options *opt, solver_workspace *ws,
                               int diagnose, solver_result *res, hexi_error *err) {
  struct solver_ipopt_state *s = ws->ipopt;
  int minmax = p->criterion.type == SOLVER_MINMAX, nu = s->nu;
  IpoptProblem ip = ipopt_problem(s, p, minmax, opt->max_iter > IPOPT_MIN_ITER ? opt->max_iter : IPOPT_MIN_ITER);
  if (!ip) return hexi_fail(err, HEXI_ECOMPUTE, "Ipopt could not set up the problem of %d unknowns", p->n);
  solver_row_scales(p, ws->rscale); /* as in the fast path */
  for (int v = 0; v < s->nvar; v++) {
    int i = s->var_col[v];
    s->scale[v] = v < nu ? p->strength[i] : 1.0;
    s->x[v] = v < nu ? fmin(IPOPT_START_ACT, 0.5 * p->upper[i]) : 0.0;
  }
  s->x[s->nvar] = 2 * IPOPT_START_ACT; /* t */
  int ncon = p->m + (minmax ? nu : 0);
  for (int r = 0; r < ncon; r++) s->mult[r] = 0;
  ipopt_data *D = &s->D;
  *D = (ipopt_data){p, ws->rscale, s->nvar, nu, minmax, s->var_col, s->scale, 0};
  double obj = 0;
  hexi_library_call_begin();
  enum ApplicationReturnStatus rs = IpoptSolve(ip, s->x, NULL, &obj, s->mult, NULL, NULL, D);
  hexi_library_call_end();
  res->iterations = D->iterations;
  for (int i = 0; i < p->n; i++) ws->f[i] = 0;
  for (int v = 0; v < s->nvar; v++) {
    double val = s->x[v] * s->scale[v];
    if (v < nu && val < 0) val = 0;
    ws->f[s->var_col[v]] = val;
  }
  for (int j = 0; j < p->m; j++) ws->lambda[j] = -s->mult[j] * ws->rscale[j];
  double kkt_obj, kkt_p, kkt_s, kkt_c;
  solver_kkt(p, ws->f, ws->lambda, &kkt_obj, &kkt_p, &kkt_s, &kkt_c);
  int kkt_met = kkt_p <= IPOPT_ACCEPT_KKT && kkt_s <= IPOPT_ACCEPT_KKT && kkt_c <= IPOPT_ACCEPT_KKT;
  if (rs == Solve_Succeeded || rs == Solved_To_Acceptable_Level || kkt_met) {
    /* tol is set beyond what double precision always reaches: Ipopt may stop short of it
     * (search direction too small, restoration) at a point that meets the KKT conditions */
    res->status = kkt_met || rs == Solve_Succeeded ? SOLVER_OPTIMAL : SOLVER_MAX_ITER;
    return HEXI_OK;
  }
  if (rs == Maximum_Iterations_Exceeded || rs == Infeasible_Problem_Detected || rs == Diverging_Iterates ||
      rs == Restoration_Failed || rs == Search_Direction_Becomes_Too_Small) {
    int feasible = 1;
    hexi_status st = diagnose ? solver_lp_phase1(p, ws, res, &feasible, err) : HEXI_OK;
    res->status = feasible ? SOLVER_MAX_ITER : SOLVER_INFEASIBLE;
    return st;
  }
  return hexi_fail(err, HEXI_ECOMPUTE, "Ipopt failed with return status %d", (int)rs);
}
