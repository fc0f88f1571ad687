/* solver.h — the inner muscle-recruitment problem of hexi, and its solvers.
 *
 * At every time frame:
 *
 *     minimise    sum over unilateral i of (f_i / N_i)^p      (polynomial, 1 < p <= 5, default 3)
 *           or    max over unilateral i of  f_i / N_i         (min/max)
 *     subject to  C f = d
 *                 0 <= f_i <= upper_i * N_i                   unilateral unknowns (muscles, contact
 *                                                             elements, residuals) of strength N_i
 *                 f_j free and without cost                   joint and kinematic-joint reactions
 *
 * C is m x n, stored by columns (CSC, as in CSparse), m is small (tens to ~150 equations),
 * n large (up to ~10,000 unknowns). Units: forces in N (moments in N·m for rotational
 * unknowns), strengths in the unit of their force, activations f_i/N_i dimensionless.
 *
 * Lifetime (MuJoCo style): fill a solver_problem (create it with its sizes, then write the
 * pattern and the values), create one solver_workspace for it once — it analyses the pattern
 * and lays out everything every method needs — and call solver_solve_frame (or solver_solve)
 * frame after frame with the same workspace, changing only values. No path allocates per
 * frame: the Ipopt and GLPK problems are built once per workspace and refilled. Every
 * _destroy accepts NULL. Two methods:
 *   SOLVER_FAST  — Newton on the concave dual in the space of the equations, with the
 *                  cost-free reactions eliminated; warm-starts from the previous frame.
 *                  Min/max goes to an LP (GLPK). See docs/solver.md.
 *   SOLVER_IPOPT — Ipopt through its C interface on the primal problem: the reference.
 * solver_solve runs the method asked for; solver_solve_frame adds the fallback policy (what
 * follows when the fast path does not finish), the one place that decides it.
 */
#ifndef HEXI_SOLVER_H
#define HEXI_SOLVER_H

#include "core/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- problem */

/* Kind of an unknown. */
typedef enum solver_kind {
  SOLVER_UNILATERAL = 0, /* 0 <= f_i (<= upper_i N_i), costs (f_i/N_i)^p; strength 0 forces f_i = 0 */
  SOLVER_FREE = 1        /* any sign, no cost, no strength (reactions) */
} solver_kind;

typedef enum solver_criterion_type {
  SOLVER_POLYNOMIAL = 0, /* sum (f_i/N_i)^power */
  SOLVER_MINMAX = 1      /* max f_i/N_i */
} solver_criterion_type;

#define SOLVER_POWER_DEFAULT 3.0
#define SOLVER_POWER_MIN 1.0 /* exclusive: p must be > 1 */
#define SOLVER_POWER_MAX 5.0 /* inclusive */

typedef struct solver_criterion {
  solver_criterion_type type;
  double power; /* p of the polynomial criterion, 1 < p <= 5; ignored for min/max */
} solver_criterion;

/* A recruitment problem. All arrays are owned by the problem (allocated by
 * solver_problem_create with the sizes given there) and written by the caller. */
typedef struct solver_problem {
  int m;             /* number of equations (rows of C) */
  int n;             /* number of unknowns (columns of C) */
  int nnz;           /* number of stored entries of C (capacity given at create) */
  int *col_start;    /* column pointers: entries of column i are [col_start[i], col_start[i+1]) (n+1) */
  int *row;          /* row index of each entry, 0-based, in [0, m) (nnz) */
  double *val;       /* value of each entry: equation coefficient of the unknown (nnz) */
  double *d;         /* right-hand side: known loads, N or N·m per equation (m) */
  int *kind;         /* solver_kind of each unknown (n) */
  double *strength;  /* N_i >= 0, unit of the unknown's force; ignored for free unknowns (n) */
  double *upper;     /* upper bound on activation f_i/N_i, INFINITY when none; ignored for free (n) */
  char **name;       /* name of each unknown, malloc'd by the caller or NULL (n); freed by destroy */
  solver_criterion criterion; /* default polynomial, p = 3 */
  hexi_arena *arena;         /* owns the arrays above (not the names) */
} solver_problem;

/* A problem with m equations, n unknowns and room for nnz entries; every array zeroed
 * (col_start all 0, i.e. empty columns), kinds unilateral, strengths 1, no upper bounds,
 * criterion polynomial p = 3. NULL when out of memory or sizes negative. */
solver_problem *solver_problem_create(int m, int n, int nnz);
/* Free a problem and its arrays and names. Accepts NULL. */
void solver_problem_destroy(solver_problem *prob);
/* Check a problem: sizes, column pointers, rows in range, finite values, strengths finite
 * and >= 0, upper bounds > 0 or INFINITY, power in (1, 5]. Names the unknown (and its name)
 * at fault. HEXI_EINPUT on bad input. */
hexi_status solver_problem_check(const solver_problem *prob, hexi_error *err);
/* Parse "poly:P", "polynomial:P", "poly" (p = 3) or "minmax" into crit. HEXI_EINPUT if not. */
hexi_status solver_criterion_parse(const char *text, solver_criterion *crit, hexi_error *err);

/* ---------------------------------------------------------------- solve */

typedef enum solver_method {
  SOLVER_FAST = 0, /* dual Newton (polynomial) / GLPK LP (min/max) */
  SOLVER_IPOPT = 1 /* Ipopt on the primal: the reference */
} solver_method;

/* "fast" or "ipopt"; NULL for an unknown value. */
const char *solver_method_name(solver_method method);
hexi_status solver_method_parse(const char *text, solver_method *method, hexi_error *err);

typedef struct solver_options {
  solver_method method; /* default SOLVER_FAST */
  int max_iter;         /* iteration limit; default 200 (fast) — Ipopt uses max(max_iter, 3000) */
  double tol;           /* target scaled primal residual ||Cf-d||/max(1,||d||); default 1e-11 */
  int warm_start;       /* 1: start from the workspace's previous multipliers (fast path), default 1 */
} solver_options;

/* Defaults as documented above. */
solver_options solver_options_default(void);

typedef enum solver_status {
  SOLVER_OPTIMAL = 0,    /* KKT conditions met to the tolerance */
  SOLVER_INFEASIBLE = 1, /* no admissible f balances d: see infeasible_row */
  SOLVER_MAX_ITER = 2,   /* iteration limit reached before convergence */
  SOLVER_ERROR = 3       /* numerical failure (message in the hexi_error) */
} solver_status;

/* "optimal", "infeasible", "max_iter", "error". */
const char *solver_status_name(solver_status status);

/* Solution of one solve. The arrays belong to the workspace and stay valid until its
 * next solve or its destruction. */
typedef struct solver_result {
  solver_status status;
  solver_method method;      /* which method produced it (SOLVER_IPOPT when solver_solve_frame handed the frame to it) */
  int n, m;                  /* sizes of the arrays below */
  double *f;                 /* unknowns, N (n) */
  double *activation;        /* f_i/N_i for unilateral unknowns, 0 for free ones and strength 0 (n) */
  double *multiplier;        /* lambda of C f = d: d(objective)/d(d_j), objective per N (m) */
  double objective;          /* criterion value at f (sum a^p, or max a) */
  double kkt_primal;         /* ||C f - d||_2 / max(1, ||d||_2) */
  double kkt_stationarity;   /* max relative violation of grad objective - C^T lambda - z = 0 (see docs) */
  double kkt_complementarity;/* max over unilateral of bound multiplier x distance to the bound, activations */
  double reaction_residual;  /* fast method: ||least-squares residual|| of the reaction recovery, N; Ipopt: 0 */
  int iterations;            /* Newton and chord steps (fast), Ipopt or simplex iterations (a fallback to Ipopt
                              * adds the fast path's; an infeasible diagnosis adds the phase-1 LP's) */
  int ninfeasible_row;       /* when INFEASIBLE: how many rows cannot be balanced */
  int *infeasible_row;       /* their indices, 0-based, ascending (ninfeasible_row) */
  double solve_ms;           /* wall time of the solve alone, ms (for reports, never for tests) */
} solver_result;

/* Workspace for repeated solves of the problems of one pattern. Contract: every problem
 * solved with a workspace has the pattern — m, n, col_start, row, kind — of the problem it
 * was created for; the values — val, d, strength, upper, criterion — may change every frame.
 * Creation checks the pattern (solver_problem_check's checks of sizes, column pointers, rows
 * and kinds) and analyses it once: the groups of columns with the same rows, the free
 * columns, the pattern of the Newton matrix, the layout of the Ipopt and GLPK problems and
 * every array they read or fill; those are not re-checked per solve. A solve checks the
 * values (finite, strengths >= 0, upper bounds > 0) and, as a guard, m, n and the number of
 * entries (debug builds compare the whole pattern). The workspace keeps the last
 * multipliers for warm starts, the factorisation of the reaction columns while they do not
 * change, and the Ipopt and GLPK problems, which are created in their library at their first
 * use and refilled by every later solve (Ipopt's is created again only when upper changes:
 * docs/solver.md). One workspace per worker. NULL with err filled: HEXI_EINPUT for a bad
 * pattern, HEXI_ECOMPUTE when out of memory. */
typedef struct solver_workspace solver_workspace;
solver_workspace *solver_workspace_create(const solver_problem *prob, hexi_error *err);
/* Free a workspace. Accepts NULL. */
void solver_workspace_destroy(solver_workspace *ws);
/* Forget the previous multipliers and the kept factorisation (the next fast solve starts cold). */
void solver_workspace_reset(solver_workspace *ws);

/* Solve prob with opt (NULL: defaults) in ws by exactly the method asked for; fills *res
 * (arrays owned by ws). Its status is that method's own:
 *   fast, polynomial — OPTIMAL, or MAX_ITER whenever the dual Newton stops short (the
 *     iteration limit, a stall, or multipliers diverging as on an infeasible problem: it
 *     cannot tell these apart, and it never diagnoses infeasibility nor calls another method);
 *   fast, min/max (GLPK LP) — OPTIMAL, or INFEASIBLE with the rows the phase-1 LP cannot
 *     balance when GLPK finds no feasible point;
 *   Ipopt — OPTIMAL; when Ipopt fails, the phase-1 LP says INFEASIBLE (rows named) or MAX_ITER.
 * Returns HEXI_OK whenever res is filled — also for INFEASIBLE and MAX_ITER, which the
 * caller reads from res->status; HEXI_EINPUT when prob's values fail the checks of
 * solver_problem_check or prob does not have ws's pattern; HEXI_ECOMPUTE (and status
 * SOLVER_ERROR) on a numerical or library failure. Allocates nothing (calls into Ipopt and
 * GLPK allocate their own working memory inside the call, bracketed by
 * hexi_library_call_begin/end; the first Ipopt or LP solve of a workspace creates that
 * library's problem). Deterministic: same input, same workspace history, same bits. */
hexi_status solver_solve(const solver_problem *prob, const solver_options *opt, solver_workspace *ws,
                         solver_result *res, hexi_error *err);

/* The frame policy, for a sequence of frames and for single problems alike (hexi solve,
 * hexi id, studies): solver_solve's method, then, when opt asks for the fast path and it does
 * not finish,
 *   - polynomial, MAX_ITER: the phase-1 LP decides: rows it cannot balance make the result
 *     INFEASIBLE (rows named in res->infeasible_row, forces the LP's closest admissible ones,
 *     iterations the fast path's plus the LP's, method fast); a feasible frame is solved by
 *     Ipopt;
 *   - a numerical failure (of the fast path, the phase-1 LP or the min/max LP): Ipopt;
 *   - the min/max LP's INFEASIBLE stands.
 * A frame solved by Ipopt says method ipopt and its iterations add the fast path's;
 * *fell_back (may be NULL) is 1 exactly then. After any frame the fast path did not finish
 * the warm start is forgotten (the next frame starts cold). With opt->method SOLVER_IPOPT it
 * is solver_solve. Returns as solver_solve; allocates nothing either. */
hexi_status solver_solve_frame(const solver_problem *prob, const solver_options *opt, solver_workspace *ws,
                               solver_result *res, int *fell_back, hexi_error *err);

/* KKT residuals of (f, lambda) for prob, as defined for solver_result (objective too). */
void solver_kkt(const solver_problem *prob, const double *f, const double *lambda, double *objective,
                double *primal, double *stationarity, double *complementarity);

/* ---------------------------------------------------------------- JSON */

/* Read a problem in the JSON format of docs/solver.md. Malformed JSON is reported with
 * line and column; every bad value names the column (index and name). HEXI_EINPUT. */
hexi_status solver_problem_read_json(const char *path, solver_problem **prob, hexi_error *err);
/* Same, from a NUL-terminated text; source names it in messages. */
hexi_status solver_problem_parse_json(const char *text, const char *source, solver_problem **prob, hexi_error *err);
/* Write a problem as JSON to path, atomically (a temporary file in the same directory,
 * renamed into place when complete: an interrupted write leaves no partial file); for
 * dumping a frame's problem. What solver_problem_read_json gives back is the problem bit for
 * bit in everything a solver reads: m, n, the entries (col_start, row, val; nnz becomes
 * col_start[n]), d, kind, strength and upper of unilateral unknowns, names (NULL stays
 * NULL), the criterion and a polynomial's power. Not stored, since no solver reads them:
 * the strength and upper bound of free unknowns (read back as 0 and INFINITY) and the power
 * of a min/max criterion (read back as SOLVER_POWER_DEFAULT). HEXI_EINPUT (message naming
 * path) when path cannot be created, HEXI_ECOMPUTE when writing fails. */
hexi_status solver_problem_write_json(const solver_problem *prob, const char *path, hexi_error *err);
/* The same text to an open stream fp (not atomic; HEXI_ECOMPUTE on a write error). */
hexi_status solver_problem_print_json(const solver_problem *prob, FILE *fp, hexi_error *err);
/* Write a solution as JSON to fp: status, objective, f, activation, multipliers, kkt,
 * iterations, solver, time_ms (and infeasible_rows when infeasible). */
hexi_status solver_result_write_json(const solver_result *res, FILE *fp, hexi_error *err);

/* ---------------------------------------------------------------- examples */

/* Shape of a random problem like hexi's real ones: nmuscle muscle columns touching 12–18
 * equations, ncontact contact elements touching 12 (6 on a limb segment, 6 on the
 * exoskeleton or the ground), nfree reaction columns touching 12 (two segments), m
 * equations in segments of 6. Strengths log-uniform in [strength_min, strength_max] N.
 * d is C f0 for a random admissible f0, so the problem is feasible. */
typedef struct solver_example_shape {
  int m;             /* equations (multiple of 6 is natural; any m >= 6 works) */
  int nmuscle;       /* muscle columns */
  int ncontact;      /* contact element columns */
  int nfree;         /* reaction columns */
  double strength_min, strength_max; /* N */
  double activation0; /* typical activation of the generating f0 */
} solver_example_shape;

/* A random feasible problem of the given shape from seed (deterministic: same seed, same
 * bits on every machine with IEEE doubles). NULL when out of memory. */
solver_problem *solver_example_random(const solver_example_shape *shape, unsigned long long seed);

/* A seat-like contact problem: a thigh resting on an exoskeleton's seat, as hexi assembles
 * it (docs/inverse-dynamics.md, "Adding columns"), with three segments of six equations
 * (forces then moments about the segment's reference point, ground axes): pelvis (rows
 * 0-5), thigh (6-11) and seat (12-17), m = 18. Unknowns, in this order:
 *   - nx x ny contact nodes on a length x width grid (cell centres) on the seat surface,
 *     curved along its length (curvature 4 /m) and 12 mm concave across (the top of
 *     data/examples/seat.stl), each with the five
 *     elements of a friction pyramid, directions n, n + mu t, n - mu t, n + mu b, n - mu b
 *     (n the surface normal into the thigh, t towards the rear, b = n x t), the force on the
 *     thigh and its opposite on the seat; strength contact_strength each;
 *   - nmuscle hip muscles from a point of the pelvis to one of the thigh, strengths uniform
 *     in [100, 2000] N;
 *   - 12 pelvis residuals (+ and - along and about x, y, z), strength 10 N and 10 N·m;
 *   - free: the hip reaction (3 forces at the hip centre, thigh and pelvis) and the seat's
 *     weld to the ground (3 forces and 3 moments on the seat).
 * Every column has the full 6 entries of each segment it touches (zeros kept), as hexi's
 * assembly stores them. d = C f0 for an admissible f0 (normal elements carrying load N
 * between them in a smooth profile, friction elements a tenth of that at most, muscles at
 * up to 0.1 activation, residuals 0), so the problem is feasible. Criterion sum a^3. */
typedef struct solver_example_seat_shape {
  int nx, ny;              /* contact nodes along the seat (x, front at +x) and across it (y) */
  double length, width;    /* extent of the grid along x and y, m */
  double mu;               /* friction coefficient of the pyramid */
  double contact_strength; /* strength of every contact element, N */
  int nmuscle;             /* hip muscles */
  double load;             /* total normal force of the generating f0, N */
} solver_example_seat_shape;

/* The seat of data/examples/seat.stl sampled like `hexi frames --seat --grid 40x20`: 800
 * nodes on 0.205 x 0.115 m, mu = 0.5, contact elements of 1.2 N (about 40 kPa on a node's
 * 0.29 cm^2), 40 muscles, 300 N on the seat: n = 4,061 unknowns (4,000 contact elements),
 * m = 18. data/solver/seat_contact_4000.json is solver_example_seat of it with seed 1. */
solver_example_seat_shape solver_example_seat_default(void);

/* The seat problem of the given shape from seed (deterministic, and without library
 * functions but sqrt: the same bits on every machine with IEEE doubles). NULL when out of
 * memory or a count is < 1. */
solver_problem *solver_example_seat(const solver_example_seat_shape *shape, unsigned long long seed);


#ifdef __cplusplus
}
#endif
#endif
