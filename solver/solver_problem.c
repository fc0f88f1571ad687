/* Problem objects: create, destroy, check; criterion and method names; KKT residuals;
 * random example problems shaped like hexi's real ones. */
#include "solver/solver_internal.h"

#include <stdlib.h>
#include <string.h>

solver_problem *solver_problem_create(int m, int n, int nnz) {
  if (m < 0 || n < 0 || nnz < 0) return NULL;
  hexi_arena *a = hexi_arena_create(0);
  solver_problem *p = hexi_arena_alloc(a, 1, sizeof *p);
  if (!p) {
    hexi_arena_destroy(a);
    return NULL;
  }
  p->arena = a;
  p->m = m;
  p->n = n;
  p->nnz = nnz;
  p->col_start = hexi_arena_alloc(a, (size_t)n + 1, sizeof *p->col_start);
  p->row = hexi_arena_alloc(a, (size_t)nnz, sizeof *p->row);
  p->val = hexi_arena_alloc(a, (size_t)nnz, sizeof *p->val);
  p->d = hexi_arena_alloc(a, (size_t)m, sizeof *p->d);
  p->kind = hexi_arena_alloc(a, (size_t)n, sizeof *p->kind);
  p->strength = hexi_arena_alloc(a, (size_t)n, sizeof *p->strength);
  p->upper = hexi_arena_alloc(a, (size_t)n, sizeof *p->upper);
  p->name = hexi_arena_alloc(a, (size_t)n, sizeof *p->name);
  if (hexi_arena_failed(a)) {
    hexi_arena_destroy(a);
    return NULL;
  }
  for (int i = 0; i < n; i++) {
    p->kind[i] = SOLVER_UNILATERAL;
    p->strength[i] = 1.0;
    p->upper[i] = INFINITY;
  }
  p->criterion.type = SOLVER_POLYNOMIAL;
  p->criterion.power = SOLVER_POWER_DEFAULT;
  return p;
}

void solver_problem_destroy(solver_problem *p) {
  if (!p) return;
  for (int i = 0; i < p->n; i++) free(p->name[i]);
  hexi_arena_destroy(p->arena);
}

static const char *unknown_name(const solver_problem *p, int i) {
  return p->name && p->name[i] ? p->name[i] : "(unnamed)";
}

/* 1 when x is Inf or NaN (all exponent bits set), as integer operations that vectorise. */
static inline unsigned long long not_finite_bits(double x) {
  unsigned long long b;
  memcpy(&b, &x, sizeof b);
  return (~b & 0x7ff0000000000000ULL) == 0;
}

/* What a check looks at: the pattern (fixed for a workspace) and the values (every solve). */
enum { CHECK_PATTERN = 1, CHECK_VALUES = 2 };

/* Whether the entries of C are free of the errors check_arrays reports, in one pass of
 * integer operations without branches (the value part runs on every solve, so it must cost
 * little next to a dual evaluation); the message, when there is an error, comes from
 * check_arrays. */
SOLVER_VECTOR_CLONES static int entries_look_valid(const solver_problem *p, int what) {
  unsigned long long bad = 0;
  unsigned badrow = 0;
  int end = p->col_start[p->n];
  if (what & CHECK_VALUES)
    for (int k = 0; k < end; k++) bad |= not_finite_bits(p->val[k]);
  if (what & CHECK_PATTERN)
    for (int k = 0; k < end; k++) badrow |= (unsigned)p->row[k] >= (unsigned)p->m;
  return !bad && !badrow;
}

/* The checks of solver_problem_check on d and the columns that `what` asks for, first error
 * first. fast: the entries of C are known to be valid (entries_look_valid), only the columns
 * are checked. A check of the values alone assumes a valid pattern. */
static hexi_status check_arrays(const solver_problem *p, int what, int fast, hexi_error *err) {
  int pattern = what & CHECK_PATTERN, values = what & CHECK_VALUES;
  for (int j = 0; values && j < p->m; j++)
    if (!isfinite(p->d[j]))
      return hexi_fail(err, HEXI_EINPUT, "d[%d] is %g; every load must be a finite number (N or N·m)", j, p->d[j]);
  for (int i = 0; i < p->n; i++) {
    if (pattern && p->col_start[i + 1] < p->col_start[i])
      return hexi_fail(err, HEXI_EINPUT, "column pointers of unknown %d '%s' decrease", i, unknown_name(p, i));
    for (int k = p->col_start[i]; !fast && k < p->col_start[i + 1]; k++) {
      if (pattern && (p->row[k] < 0 || p->row[k] >= p->m))
        return hexi_fail(err, HEXI_EINPUT, "unknown %d '%s' has row %d out of range [0, %d)", i, unknown_name(p, i),
                         p->row[k], p->m);
      if (values && !isfinite(p->val[k]))
        return hexi_fail(err, HEXI_EINPUT, "unknown %d '%s' has coefficient %g in row %d; coefficients must be finite",
                         i, unknown_name(p, i), p->val[k], p->row[k]);
    }
    if (pattern && p->kind[i] != SOLVER_UNILATERAL && p->kind[i] != SOLVER_FREE)
      return hexi_fail(err, HEXI_EINPUT, "unknown %d '%s' has kind %d; use unilateral or free", i, unknown_name(p, i),
                       p->kind[i]);
    if (values && p->kind[i] == SOLVER_UNILATERAL) {
      if (!isfinite(p->strength[i]) || p->strength[i] < 0)
        return hexi_fail(err, HEXI_EINPUT, "unknown %d '%s' has strength %g; strengths must be finite and >= 0 N", i,
                         unknown_name(p, i), p->strength[i]);
      if (isnan(p->upper[i]) || p->upper[i] <= 0)
        return hexi_fail(err, HEXI_EINPUT,
                         "unknown %d '%s' has upper activation bound %g; it must be > 0 (omit it for none)", i,
                         unknown_name(p, i), p->upper[i]);
    }
  }
  return HEXI_OK;
}

static hexi_status check_sizes(const solver_problem *p, hexi_error *err) {
  if (!p) return hexi_fail(err, HEXI_EINPUT, "no problem given");
  if (p->m < 1 || p->n < 1)
    return hexi_fail(err, HEXI_EINPUT, "problem has m = %d equations and n = %d unknowns; both must be >= 1", p->m,
                     p->n);
  if (p->col_start[0] != 0 || p->col_start[p->n] > p->nnz)
    return hexi_fail(err, HEXI_EINPUT, "column pointers must start at 0 and end at most at nnz = %d (end %d)", p->nnz,
                     p->col_start[p->n]);
  return HEXI_OK;
}

static hexi_status check_criterion(const solver_problem *p, hexi_error *err) {
  if (p->criterion.type == SOLVER_POLYNOMIAL &&
      !(p->criterion.power > SOLVER_POWER_MIN && p->criterion.power <= SOLVER_POWER_MAX))
    return hexi_fail(err, HEXI_EINPUT, "criterion power p = %g is outside (1, 5]; use e.g. 2 or 3", p->criterion.power);
  if (p->criterion.type != SOLVER_POLYNOMIAL && p->criterion.type != SOLVER_MINMAX)
    return hexi_fail(err, HEXI_EINPUT, "unknown criterion type %d", (int)p->criterion.type);
  return HEXI_OK;
}

hexi_status solver_problem_check(const solver_problem *p, hexi_error *err) {
  int both = CHECK_PATTERN | CHECK_VALUES;
  hexi_status st = check_sizes(p, err);
  if (!st) st = check_arrays(p, both, entries_look_valid(p, both), err);
  if (!st) st = check_criterion(p, err);
  return st;
}

hexi_status solver_problem_check_pattern(const solver_problem *p, hexi_error *err) {
  hexi_status st = check_sizes(p, err);
  if (!st) st = check_arrays(p, CHECK_PATTERN, entries_look_valid(p, CHECK_PATTERN), err);
  return st;
}

hexi_status solver_problem_check_values(const solver_problem *p, hexi_error *err) {
  hexi_status st = check_arrays(p, CHECK_VALUES, entries_look_valid(p, CHECK_VALUES), err);
  if (!st) st = check_criterion(p, err);
  return st;
}

hexi_status solver_criterion_parse(const char *text, solver_criterion *crit, hexi_error *err) {
  if (!text) return hexi_fail(err, HEXI_EINPUT, "no criterion given; use poly:P or minmax");
  if (!strcmp(text, "minmax")) {
    crit->type = SOLVER_MINMAX;
    crit->power = SOLVER_POWER_DEFAULT;
    return HEXI_OK;
  }
  const char *num = NULL;
  if (!strcmp(text, "poly") || !strcmp(text, "polynomial")) {
    crit->type = SOLVER_POLYNOMIAL;
    crit->power = SOLVER_POWER_DEFAULT;
    return HEXI_OK;
  }
  if (!strncmp(text, "poly:", 5)) num = text + 5;
  else if (!strncmp(text, "polynomial:", 11)) num = text + 11;
  if (!num) return hexi_fail(err, HEXI_EINPUT, "criterion '%s' is not poly:P or minmax", text);
  char *end;
  double p = strtod(num, &end);
  if (end == num || *end || !(p > SOLVER_POWER_MIN && p <= SOLVER_POWER_MAX))
    return hexi_fail(err, HEXI_EINPUT, "criterion '%s': the power must be a number in (1, 5], e.g. poly:3", text);
  crit->type = SOLVER_POLYNOMIAL;
  crit->power = p;
  return HEXI_OK;
}

const char *solver_method_name(solver_method method) {
  switch (method) {
  case SOLVER_FAST: return "fast";
  case SOLVER_IPOPT: return "ipopt";
  }
  return NULL;
}

hexi_status solver_method_parse(const char *text, solver_method *method, hexi_error *err) {
  if (text && !strcmp(text, "fast")) *method = SOLVER_FAST;
  else if (text && !strcmp(text, "ipopt")) *method = SOLVER_IPOPT;
  else return hexi_fail(err, HEXI_EINPUT, "solver '%s' is not fast or ipopt", text ? text : "");
  return HEXI_OK;
}

const char *solver_status_name(solver_status status) {
  switch (status) {
  case SOLVER_OPTIMAL: return "optimal";
  case SOLVER_INFEASIBLE: return "infeasible";
  case SOLVER_MAX_ITER: return "max_iter";
  case SOLVER_ERROR: return "error";
  }
  return "error";
}

#define SOLVER_DEFAULT_MAX_ITER 200
#define SOLVER_DEFAULT_TOL 1e-11

solver_options solver_options_default(void) {
  solver_options o = {SOLVER_FAST, SOLVER_DEFAULT_MAX_ITER, SOLVER_DEFAULT_TOL, 1};
  return o;
}

#define SQRT_HALF 0.70710678118654752440 /* the nearest power of two switches here */

void solver_row_scales(const solver_problem *p, double *rscale) {
  for (int j = 0; j < p->m; j++) rscale[j] = 0;
  for (int i = 0; i < p->n; i++) {
    double s = p->kind[i] == SOLVER_UNILATERAL ? p->strength[i] : 1.0;
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) {
      double v = fabs(p->val[k]) * s;
      if (v > rscale[p->row[k]]) rscale[p->row[k]] = v;
    }
  }
  for (int j = 0; j < p->m; j++) rscale[j] = solver_row_scale_of(rscale[j]);
}

double solver_row_scale_of(double rowmax) {
  if (!(rowmax > 0)) return 1.0;
  int e;
  double mant = frexp(rowmax, &e); /* rowmax = mant 2^e, mant in [0.5, 1) */
  return ldexp(1.0, mant < SQRT_HALF ? 1 - e : -e);
}

/* ---------------------------------------------------------------- KKT */

#define KKT_AT_BOUND 1e-9 /* relative distance under which an activation counts as at its upper bound */

/* Residuals in activation units. For a unilateral unknown with strength N > 0 and
 * activation a, the activation-space gradient of the Lagrangian is
 *   g = dphi/da - N c^T lambda,
 * and the best bound multiplier of the right sign takes it: g >= 0 goes to the lower
 * bound (complementarity g a), g < 0 to the upper bound when there is one (complementarity
 * -g (upper - a)), else it is a stationarity violation. Each is relative to the size of
 * the terms, 1 + |dphi/da| + N |c|^T |lambda|. A free unknown must have c^T lambda = 0,
 * relative to 1 + |c|^T |lambda|. For min/max, dphi/da is not defined per unknown: an
 * unknown with N c^T lambda > 0 must sit at the largest activation and one with < 0 at 0
 * (complementarity), and sum over unknowns of (N c^T lambda)^+ must be 1 (stationarity). */
void solver_kkt(const solver_problem *p, const double *f, const double *lambda, double *objective, double *primal,
                double *stationarity, double *complementarity) {
  double r2 = 0, d2 = 0;
  int minmax = p->criterion.type == SOLVER_MINMAX;
  double pw = p->criterion.power;
  double amax = 0, obj = 0;
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_UNILATERAL && p->strength[i] > 0) {
      double a = f[i] / p->strength[i];
      if (a > amax) amax = a;
      obj += solver_act_pow(fabs(a), pw);
    }
  *objective = minmax ? amax : obj;
  double stat = 0, comp = 0, tsum = 0, tscale = 0;
  for (int j = 0; j < p->m; j++) d2 += p->d[j] * p->d[j];
  /* residual C f - d without allocation: rows in chunks of a stack buffer; the first chunk
   * is accumulated in the main pass over the columns below, further ones (m > CHUNK) here */
  enum { CHUNK = 256, NBUF = 2 };
  /* neighbouring columns share rows (contact elements between the same segments): their
   * products go to NBUF interleaved copies of the first chunk, summed at the end, so that an
   * update need not wait for the one before to the same row */
  double buf[NBUF][CHUNK];
  int r1 = p->m < CHUNK ? p->m : CHUNK;
  for (int j = 0; j < r1; j++) buf[0][j] = -p->d[j], buf[1][j] = 0;
  for (int r0 = CHUNK; r0 < p->m; r0 += CHUNK) {
    double more[CHUNK];
    int re = r0 + CHUNK < p->m ? r0 + CHUNK : p->m;
    for (int j = r0; j < re; j++) more[j - r0] = -p->d[j];
    for (int i = 0; i < p->n; i++)
      for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++)
        if (p->row[k] >= r0 && p->row[k] < re) more[p->row[k] - r0] += p->val[k] * f[i];
    for (int j = r0; j < re; j++) r2 += more[j - r0] * more[j - r0];
  }
  for (int i = 0; i < p->n; i++) {
    /* c^T lambda and |c|^T |lambda| in two partial sums each (even and odd entries): the
     * sums' latency, not their arithmetic, limits this pass */
    double ctl0 = 0, ctl1 = 0, actl0 = 0, actl1 = 0, fi = f[i], *bi = buf[i % NBUF];
    int k = p->col_start[i], kend = p->col_start[i + 1];
    for (; k + 1 < kend; k += 2) {
      int j0 = p->row[k], j1 = p->row[k + 1];
      double v0 = p->val[k] * lambda[j0], v1 = p->val[k + 1] * lambda[j1];
      if (j0 < r1) bi[j0] += p->val[k] * fi;
      if (j1 < r1) bi[j1] += p->val[k + 1] * fi;
      ctl0 += v0, ctl1 += v1;
      actl0 += fabs(v0), actl1 += fabs(v1);
    }
    if (k < kend) {
      int j0 = p->row[k];
      double v0 = p->val[k] * lambda[j0];
      if (j0 < r1) bi[j0] += p->val[k] * fi;
      ctl0 += v0, actl0 += fabs(v0);
    }
    double ctl = ctl0 + ctl1, actl = actl0 + actl1;
    if (p->kind[i] == SOLVER_FREE) {
      double v = fabs(ctl) / (1 + actl);
      if (v > stat) stat = v;
      continue;
    }
    double N = p->strength[i];
    if (!(N > 0)) continue;
    double a = f[i] / N, up = p->upper[i];
    if (minmax) {
      double t = N * ctl;
      /* an unknown held at its own upper bound below the maximum does not take part */
      if (t > 0 && !(up < amax && a >= up * (1 - KKT_AT_BOUND))) tsum += t;
      tscale += N * actl;
      /* t > 0: the unknown must be at the largest activation or at its own upper bound */
      double c = t > 0 ? t * (fmin(amax, up) - a) : -t * a;
      c = fabs(c) / (1 + N * actl);
      if (c > comp) comp = c;
      continue;
    }
    double dphi = solver_act_dpow(fabs(a), pw); /* 0 at a = 0, since p > 1 */
    double g = dphi - N * ctl, scale = 1 + dphi + N * actl;
    /* without branches on the sign of g (a coin toss across the unknowns): g >= 0 goes to
     * the lower bound, g < 0 to the upper one, or is a stationarity violation without one */
    double gpos = g > 0 ? g : 0, gneg = g < 0 ? -g : 0, c = gpos * fabs(a), s = 0;
    if (isfinite(up)) c += gneg * fabs(up - a);
    else s = gneg;
    /* the largest c / scale and s / scale (scale >= 1), dividing only for a candidate: a
     * division per unknown would be most of this pass */
    if (c > comp * scale && c / scale > comp) comp = c / scale;
    if (s > stat * scale && s / scale > stat) stat = s / scale;
  }
  for (int j = 0; j < r1; j++) {
    double v = buf[0][j] + buf[1][j];
    r2 += v * v;
  }
  if (minmax) {
    double v = fabs(tsum - 1) / (1 + tscale);
    if (v > stat) stat = v;
  }
  *primal = sqrt(r2) / fmax(1.0, sqrt(d2));
  *stationarity = stat;
  *complementarity = comp;
}

/* ---------------------------------------------------------------- examples */

/* splitmix64: a tiny, well-known generator with the same output everywhere. */
static unsigned long long rng_next(unsigned long long *s) {
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
static double rng_uniform(unsigned long long *s) { return (double)(rng_next(s) >> 11) * 0x1.0p-53; }
static double rng_range(unsigned long long *s, double lo, double hi) { return lo + (hi - lo) * rng_uniform(s); }
static void rng_unit(unsigned long long *s, double u[3]) {
  for (;;) {
    hexi_v3_set(u, rng_range(s, -1, 1), rng_range(s, -1, 1), rng_range(s, -1, 1));
    double l = hexi_v3_norm(u);
    if (l > 0.1 && l <= 1) { hexi_v3_scale(u, u, 1 / l); return; }
  }
}

/* Typical lever arm of a force about a segment's reference point, m. */
#define EXAMPLE_LEVER_MIN 0.02
#define EXAMPLE_LEVER_MAX 0.25

/* Append the 6 entries of a force of direction u (times sign) applied at a random point of
 * segment seg: force rows then moment rows r x u. Rows past m are dropped. */
static void put_wrench(solver_problem *p, int *k, int seg, const double u[3], double sign, unsigned long long *s) {
  double r[3], mom[3];
  rng_unit(s, r);
  hexi_v3_scale(r, r, rng_range(s, EXAMPLE_LEVER_MIN, EXAMPLE_LEVER_MAX));
  hexi_v3_cross(mom, r, u);
  double w[6] = {u[0], u[1], u[2], mom[0], mom[1], mom[2]};
  for (int c = 0; c < 6; c++) {
    int row = 6 * seg + c;
    if (row >= p->m) break;
    p->row[*k] = row;
    p->val[*k] = sign * w[c];
    (*k)++;
  }
}

solver_problem *solver_example_random(const solver_example_shape *sh, unsigned long long seed) {
  int nseg = sh->m / 6 > 1 ? sh->m / 6 : 1;
  int n = sh->nmuscle + sh->ncontact + sh->nfree;
  solver_problem *p = solver_problem_create(sh->m, n, 18 * n);
  if (!p) return NULL;
  double *f0 = calloc((size_t)n + 1, sizeof *f0);
  if (!f0) {
    solver_problem_destroy(p);
    return NULL;
  }
  unsigned long long s = seed * 0x2545F4914F6CDD1DULL + 1;
  int k = 0;
  double lmin = log(sh->strength_min), lmax = log(sh->strength_max);
  for (int i = 0; i < n; i++) {
    p->col_start[i] = k;
    double u[3];
    rng_unit(&s, u);
    int s1 = (int)(rng_uniform(&s) * nseg) % nseg;
    int s2 = nseg > 1 ? (s1 + 1 + (int)(rng_uniform(&s) * (nseg - 1)) % (nseg - 1)) % nseg : s1;
    char nm[48];
    if (i < sh->nmuscle) {
      /* a muscle spans two or three segments: origin, optional via segment, insertion */
      put_wrench(p, &k, s1, u, 1, &s);
      if (nseg > 2 && rng_uniform(&s) < 0.5) {
        int s3 = (s2 + 1) % nseg == s1 ? (s2 + 2) % nseg : (s2 + 1) % nseg;
        if (s3 != s1 && s3 != s2) {
          double v[3];
          rng_unit(&s, v);
          put_wrench(p, &k, s3, v, 0.5, &s);
        }
      }
      if (s2 != s1) put_wrench(p, &k, s2, u, -1, &s);
      snprintf(nm, sizeof nm, "muscle_%d", i);
      p->kind[i] = SOLVER_UNILATERAL;
    } else if (i < sh->nmuscle + sh->ncontact) {
      put_wrench(p, &k, s1, u, 1, &s);
      if (s2 != s1) put_wrench(p, &k, s2, u, -1, &s);
      snprintf(nm, sizeof nm, "contact_%d", i - sh->nmuscle);
      p->kind[i] = SOLVER_UNILATERAL;
    } else {
      put_wrench(p, &k, s1, u, 1, &s);
      if (s2 != s1) put_wrench(p, &k, s2, u, -1, &s);
      snprintf(nm, sizeof nm, "reaction_%d", i - sh->nmuscle - sh->ncontact);
      p->kind[i] = SOLVER_FREE;
    }
    p->name[i] = strdup(nm);
    if (p->kind[i] == SOLVER_UNILATERAL) {
      p->strength[i] = exp(rng_range(&s, lmin, lmax));
      f0[i] = p->strength[i] * sh->activation0 * rng_uniform(&s);
    } else {
      p->strength[i] = 0;
      f0[i] = rng_range(&s, -100, 100);
    }
  }
  p->col_start[n] = k;
  for (int i = 0; i < n; i++)
    for (int q = p->col_start[i]; q < p->col_start[i + 1]; q++) p->d[p->row[q]] += p->val[q] * f0[i];
  free(f0);
  return p;
}

/* ---------------------------------------------------------------- the seat example */

/* The seat's top, as `hexi shape seat` makes data/examples/seat.stl (geom/shapes.c):
 * z = curvature x^2 / 2 + concavity (2 y / width)^2. */
#define SEAT_CURVATURE 4.0    /* along its length, 1/m */
#define SEAT_CONCAVITY 0.012  /* depth of its concavity across, m */
#define SEAT_MUSCLE_MIN 100.0 /* hip muscle strengths, N */
#define SEAT_MUSCLE_MAX 2000.0
#define SEAT_RESIDUAL 10.0    /* pelvis residual strengths, N and N·m */
#define SEAT_MUSCLE_ACT0 0.1  /* largest activation of a muscle in f0 */
#define SEAT_FRICTION0 0.1    /* largest force of a friction element in f0, relative to its node's normal one */
#define SEAT_REACTION0 100.0  /* largest reaction in f0, N or N·m */
enum { SEAT_PELVIS = 0, SEAT_THIGH = 1, SEAT_SEAT = 2, SEAT_NSEG = 3 };
/* Reference points of the segments, m: the pelvis origin, the hip centre (the thigh's
 * origin; the thigh lies along +x from it, its axis 62 mm above the seat centre as in
 * data/examples/seat_thigh.stl), the seat's origin below its surface. */
static const double SEAT_REF[SEAT_NSEG][3] = {{-0.25, 0.085, 0.14}, {-0.20, 0, 0.062}, {0, 0, -0.03}};

solver_example_seat_shape solver_example_seat_default(void) {
  solver_example_seat_shape s = {40, 20, 0.205, 0.115, 0.5, 1.2, 40, 300};
  return s;
}

/* Append the 6 entries of segment seg (zeros kept) for sign times a force u at point x and a
 * moment mom (NULL: none): the force rows, then the moment rows about the segment's
 * reference point. */
static void put_block(solver_problem *p, int *k, int seg, const double x[3], const double u[3], const double mom[3],
                      double sign) {
  double r[3], mx[3];
  hexi_v3_sub(r, x, SEAT_REF[seg]);
  hexi_v3_cross(mx, r, u);
  if (mom) hexi_v3_add(mx, mx, mom);
  double w[6] = {u[0], u[1], u[2], mx[0], mx[1], mx[2]};
  for (int c = 0; c < 6; c++) {
    p->row[*k] = 6 * seg + c;
    p->val[*k] = sign * w[c];
    (*k)++;
  }
}

static void unit_axis(double e[3], int a) { hexi_v3_set(e, a == 0, a == 1, a == 2); }

solver_problem *solver_example_seat(const solver_example_seat_shape *sh, unsigned long long seed) {
  if (sh->nx < 1 || sh->ny < 1 || sh->nmuscle < 0) return NULL;
  int nnode = sh->nx * sh->ny, ncontact = 5 * nnode, nres = 12, nhip = 3, nweld = 6;
  int n = ncontact + sh->nmuscle + nres + nhip + nweld;
  int nnz = 12 * ncontact + 12 * sh->nmuscle + 6 * nres + 12 * nhip + 6 * nweld;
  solver_problem *p = solver_problem_create(6 * SEAT_NSEG, n, nnz);
  double *f0 = p ? calloc((size_t)n, sizeof *f0) : NULL;
  if (!f0) {
    solver_problem_destroy(p);
    return NULL;
  }
  unsigned long long s = seed * 0x2545F4914F6CDD1DULL + 1;
  double hx = sh->length / sh->nx, hy = sh->width / sh->ny, zero[3] = {0, 0, 0};
  /* the normal elements' share of the load: a smooth profile, largest at the seat's centre */
  double wsum = 0;
  for (int ix = 0; ix < sh->nx; ix++)
    for (int iy = 0; iy < sh->ny; iy++) {
      double sx = (2 * ix + 1.0) / sh->nx - 1, sy = (2 * iy + 1.0) / sh->ny - 1;
      wsum += (1 - 0.5 * sx * sx) * (1 - 0.5 * sy * sy);
    }
  int i = 0, k = 0;
  char nm[64];
  for (int ix = 0; ix < sh->nx; ix++)
    for (int iy = 0; iy < sh->ny; iy++) {
      double x = -0.5 * sh->length + (ix + 0.5) * hx, y = -0.5 * sh->width + (iy + 0.5) * hy;
      double hw = 0.5 * sh->width;
      double o[3] = {x, y, 0.5 * SEAT_CURVATURE * x * x + SEAT_CONCAVITY * (y / hw) * (y / hw)};
      double nv[3] = {-SEAT_CURVATURE * x, -2 * SEAT_CONCAVITY * y / (hw * hw), 1}, t[3], b[3];
      hexi_v3_normalize(nv);
      hexi_v3_set(t, -1 + nv[0] * nv[0], nv[0] * nv[1], nv[0] * nv[2]); /* -x, tangential: to the rear */
      hexi_v3_normalize(t);
      hexi_v3_cross(b, nv, t);
      double sx = (2 * ix + 1.0) / sh->nx - 1, sy = (2 * iy + 1.0) / sh->ny - 1;
      double fn = sh->load * (1 - 0.5 * sx * sx) * (1 - 0.5 * sy * sy) / wsum;
      static const char *const suffix[5] = {"n", "n+t", "n-t", "n+b", "n-b"};
      for (int e = 0; e < 5; e++, i++) {
        double u[3];
        hexi_v3_copy(u, nv);
        if (e) hexi_v3_axpy(u, u, (e % 2 ? 1 : -1) * sh->mu, e < 3 ? t : b);
        p->col_start[i] = k;
        put_block(p, &k, SEAT_THIGH, o, u, NULL, 1);
        put_block(p, &k, SEAT_SEAT, o, u, NULL, -1);
        p->strength[i] = sh->contact_strength;
        f0[i] = e ? SEAT_FRICTION0 * fn * rng_uniform(&s) : fn;
        snprintf(nm, sizeof nm, "seat_R%02d_C%02d_%s", ix, iy, suffix[e]);
        p->name[i] = strdup(nm);
      }
    }
  for (int q = 0; q < sh->nmuscle; q++, i++) {
    double org[3], ins[3], u[3];
    hexi_v3_set(org, SEAT_REF[SEAT_PELVIS][0] + rng_range(&s, -0.06, 0.06),
                SEAT_REF[SEAT_PELVIS][1] + rng_range(&s, -0.05, 0.05),
                SEAT_REF[SEAT_PELVIS][2] + rng_range(&s, -0.06, 0.06));
    hexi_v3_set(ins, SEAT_REF[SEAT_THIGH][0] + rng_range(&s, 0.02, 0.30), SEAT_REF[SEAT_THIGH][1] + rng_range(&s, -0.04, 0.04),
                SEAT_REF[SEAT_THIGH][2] + rng_range(&s, -0.04, 0.04));
    hexi_v3_sub(u, org, ins); /* on the thigh towards the origin, the opposite on the pelvis */
    hexi_v3_normalize(u);
    p->col_start[i] = k;
    put_block(p, &k, SEAT_PELVIS, org, u, NULL, -1);
    put_block(p, &k, SEAT_THIGH, ins, u, NULL, 1);
    p->strength[i] = rng_range(&s, SEAT_MUSCLE_MIN, SEAT_MUSCLE_MAX);
    f0[i] = p->strength[i] * SEAT_MUSCLE_ACT0 * rng_uniform(&s);
    snprintf(nm, sizeof nm, "hip_muscle_%02d", q);
    p->name[i] = strdup(nm);
  }
  static const char *const axis[6] = {"FX", "FY", "FZ", "MX", "MY", "MZ"};
  for (int q = 0; q < nres; q++, i++) {
    double e[3];
    unit_axis(e, q / 2 % 3);
    p->col_start[i] = k;
    put_block(p, &k, SEAT_PELVIS, SEAT_REF[SEAT_PELVIS], q < 6 ? e : zero, q < 6 ? NULL : e, q % 2 ? -1 : 1);
    p->strength[i] = SEAT_RESIDUAL;
    snprintf(nm, sizeof nm, "residual_pelvis_%s%s", axis[q / 2], q % 2 ? "-" : "+");
    p->name[i] = strdup(nm);
  }
  for (int q = 0; q < nhip + nweld; q++, i++) {
    double e[3];
    p->col_start[i] = k;
    p->kind[i] = SOLVER_FREE;
    p->strength[i] = 0;
    if (q < nhip) {
      unit_axis(e, q);
      put_block(p, &k, SEAT_THIGH, SEAT_REF[SEAT_THIGH], e, NULL, 1);
      put_block(p, &k, SEAT_PELVIS, SEAT_REF[SEAT_THIGH], e, NULL, -1);
      snprintf(nm, sizeof nm, "reaction_hip_r_%d", q);
    } else {
      unit_axis(e, (q - nhip) % 3);
      put_block(p, &k, SEAT_SEAT, SEAT_REF[SEAT_SEAT], q - nhip < 3 ? e : zero, q - nhip < 3 ? NULL : e, 1);
      snprintf(nm, sizeof nm, "reaction_seat_ground_%d", q - nhip);
    }
    f0[i] = rng_range(&s, -SEAT_REACTION0, SEAT_REACTION0);
    p->name[i] = strdup(nm);
  }
  p->col_start[n] = k;
  for (int c = 0; c < n; c++)
    for (int q = p->col_start[c]; q < p->col_start[c + 1]; q++) p->d[p->row[q]] += p->val[q] * f0[c];
  free(f0);
  return p;
}
