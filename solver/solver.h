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
#include "cad_in/cad_in.h"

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
/* Write a problem as JSON to fp (round-trips bit for bit). */
hexi_status solver_problem_write_json(const solver_problem *prob, FILE *fp, hexi_error *err);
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


/* ================================================================ musculoskeletal model
 *
 * An OpenSim model specification (cad_in.h, cadin_osim_read) compiled once into an
 * immutable model: sizes, id-indexed arrays, names resolved to ids. Kinematics for a
 * vector of coordinate values fill a solver_kin (one per worker, reused, no allocation).
 *
 * Frames and conventions (OpenSim's, docs/model.md):
 *   - body 0 is the ground; rotations are 3 x 3 row-major, R maps body components to
 *     ground components (v_ground = R v_body);
 *   - a joint connects its parent frame F (fixed in the parent body at joint_parent_p,
 *     joint_parent_R) to its child frame M (fixed in the child body at joint_child_p,
 *     joint_child_R); X_FM(q) is the SpatialTransform: R_FM = R(a1, f1) R(a2, f2) R(a3, f3),
 *     rotations in order about body-fixed axes (a1 in F, a2 in F turned by the first
 *     rotation, ...), then p_FM = sum over k of f_{3+k} a_{3+k} with the translation axes in F;
 *   - moment arm of a muscle about coordinate q: r = -dL/dq (L the muscle-tendon length), so
 *     a muscle that shortens when q grows has a positive moment arm (OpenSim's sign).
 */

#define SOLVER_GROUND 0 /* body id of the ground */

typedef struct solver_model {
  char source[4096];      /* file the model came from */
  char name[128];         /* model name */
  double gravity[3];      /* gravitational acceleration in ground, m/s^2 */

  /* bodies (segments); id 0 is the ground (mass 0) */
  int nbody;
  char **body_name;       /* (nbody) */
  double *body_mass;      /* kg (nbody) */
  double *body_com;       /* centre of mass in the body frame, m (nbody x 3) */
  double *body_inertia;   /* inertia about the centre of mass in body axes, kg m^2, symmetric (nbody x 9) */
  int *body_joint;        /* joint whose child the body is, -1 for the ground (nbody) */

  /* joints, in tree order: a joint's parent body is the ground or the child of an earlier joint */
  int njoint;
  char **joint_name;      /* (njoint) */
  char **joint_type;      /* OpenSim element name, "CustomJoint", ... (njoint) */
  int *joint_parent;      /* parent body id (njoint) */
  int *joint_child;       /* child body id (njoint) */
  double *joint_parent_p; /* origin of F in the parent body, m (njoint x 3) */
  double *joint_parent_R; /* orientation of F in the parent body (njoint x 9) */
  double *joint_child_p;  /* origin of M in the child body, m (njoint x 3) */
  double *joint_child_R;  /* orientation of M in the child body (njoint x 9) */
  double *joint_axis;     /* unit axes: rotation1..3, translation1..3 (njoint x 6 x 3) */
  int *joint_axis_coord;  /* coordinate id driving each axis, -1 for a constant (njoint x 6) */
  int *joint_axis_func;   /* function id of each axis: rad or m of the coordinate (njoint x 6) */

  /* coordinates (generalised coordinates q), in file order */
  int ncoord;
  char **coord_name;      /* (ncoord) */
  int *coord_joint;       /* joint id (ncoord) */
  int *coord_motion;      /* cadin_osim_motion: rotational (rad) or translational (m) (ncoord) */
  double *coord_default;  /* default value, rad or m (ncoord) */
  double *coord_range;    /* min, max, rad or m (ncoord x 2) */
  int *coord_locked;      /* 1 when locked at its default (ncoord) */
  int *coord_clamped;     /* 1 when clamped to its range (ncoord) */
  int *coord_coupler;     /* coupler id that sets it, -1 when independent (ncoord) */

  /* coordinate couplers: q[dependent] = function(q[independent]) */
  int ncoupler;
  char **coupler_name;    /* (ncoupler) */
  int *coupler_indep;     /* independent coordinate id (ncoupler) */
  int *coupler_dep;       /* dependent coordinate id (ncoupler) */
  int *coupler_func;      /* function id (ncoupler) */

  /* muscles */
  int nmuscle;
  char **muscle_name;     /* (nmuscle) */
  int *muscle_type;       /* cadin_osim_muscle_type (nmuscle) */
  double *muscle_max_isometric_force;   /* N (nmuscle) */
  double *muscle_optimal_fiber_length;  /* m (nmuscle) */
  double *muscle_tendon_slack_length;   /* m (nmuscle) */
  double *muscle_pennation;             /* pennation angle at optimal fibre length, rad (nmuscle) */
  int *muscle_point_start;              /* points of muscle i: [start[i], start[i+1]) (nmuscle + 1) */

  /* path points of all muscles, origin to insertion */
  int npoint;
  char **point_name;      /* (npoint) */
  int *point_muscle;      /* muscle id (npoint) */
  int *point_type;        /* cadin_osim_point_type (npoint) */
  int *point_body;        /* body id (npoint) */
  double *point_location; /* fixed location in the body, m (npoint x 3) */
  int *point_coord;       /* conditional: [0] the coordinate; moving: coordinate of x, y, z; -1 none (npoint x 3) */
  double *point_range;    /* conditional: active range of the coordinate, rad or m (npoint x 2) */
  int *point_func;        /* moving: function id of x, y, z location, m; -1 otherwise (npoint x 3) */

  /* functions of one coordinate (owned copies) */
  int nfunc;
  cadin_osim_function *func; /* (nfunc) */
} solver_model;

/* Compile a specification into a newly allocated immutable *model: bodies (with the
 * ground as id 0), the joint tree in order, coordinates, couplers, muscles and their path
 * points, names resolved to ids. Errors (HEXI_EINPUT, "FILE:LINE: ..."): a name that
 * refers to no body or coordinate, a body in two joints or in none, a loop, duplicate
 * names, a zero axis, an inertia that is not symmetric positive semi-definite... On
 * failure *model is NULL. The specification can be freed afterwards. */
hexi_status solver_model_compile(const cadin_osim_model *spec, solver_model **model, hexi_error *err);
/* Free a model. Accepts NULL. */
void solver_model_destroy(solver_model *model);
/* Sum of body masses, kg. */
double solver_model_total_mass(const solver_model *model);
/* Ids by name (exact); -1 when absent. Not for hot paths. */
int solver_model_body(const solver_model *model, const char *name);
int solver_model_joint(const solver_model *model, const char *name);
int solver_model_coord(const solver_model *model, const char *name);
int solver_model_muscle(const solver_model *model, const char *name);
/* Default coordinate values into q (ncoord), rad or m. */
void solver_model_default_q(const solver_model *model, double *q);

/* Kinematic state for one set of coordinate values: filled by solver_kinematics. */
typedef struct solver_kin {
  double *q;             /* coordinate values used, couplers applied, rad or m (ncoord) */
  double *body_R;        /* orientation of each body in ground (nbody x 9) */
  double *body_p;        /* origin of each body in ground, m (nbody x 3) */
  double *point_pos;     /* every path point in ground, m (npoint x 3) */
  int *point_active;     /* 1 when the point is in its muscle's path (conditional points in range) (npoint) */
  double *muscle_length; /* muscle-tendon length: sum of the straight pieces between active points, m (nmuscle) */
  /* joint geometry for derivatives (moment arms, later the equilibrium equations): */
  double *joint_origin;  /* origin of each joint's child frame M in ground, m (njoint x 3) */
  double *joint_axis_g;  /* each axis in ground: rotation k as turned by rotations 1..k-1, translations in F (njoint x 6 x 3) */
  double *joint_rate;    /* d(axis function)/d(its coordinate) at q: rad or m per unit of the coordinate (njoint x 6) */
  double *coupler_rate;  /* d q_dependent / d q_independent at q (ncoupler) */
} solver_kin;

/* Kinematic state sized for model; NULL when out of memory. Destroy accepts NULL. */
solver_kin *solver_kin_create(const solver_model *model);
void solver_kin_destroy(solver_kin *kin);
/* Poses of every body, path point positions and muscle-tendon lengths for coordinate
 * values q (ncoord, rad or m; dependent coordinates of couplers are overwritten from their
 * independent ones in kin->q). Locked coordinates take the given value (the caller sets
 * it). Allocates nothing. HEXI_EINPUT when a value is not finite. */
hexi_status solver_kinematics(const solver_model *model, const double *q, solver_kin *kin, hexi_error *err);
/* Moment arms r_i = -dL_i/dq of every muscle about coordinate coord (m for a rotational
 * coordinate, dimensionless for a translational one) into arm (nmuscle), analytically from
 * the joint axes (a coordinate that drives couplers moves their dependents too; moving path
 * points move with their coordinates; conditional points do not switch within a derivative).
 * kin must hold solver_kinematics of the same model. Allocates nothing. */
void solver_moment_arms(const solver_model *model, const solver_kin *kin, int coord, double *arm);


/* ================================================================ subject scaling
 *
 * The length–mass–fat law (Rasmussen et al. 2005, AnyBody's ScalingLengthMassFat; thesis
 * ch. 2), applied to an OpenSim specification before it is compiled (docs/scaling.md):
 *
 *     k_L = H / H_ref                       every length: joint frames, centres of mass, path
 *                                           points, translation functions, translational
 *                                           coordinates, optimal fibre and tendon slack lengths
 *     k_m = M / M_ref                       every body mass (M_ref = the model's total mass, so the
 *                                           scaled total is M)
 *     I'  = k_m k_L^2 I                     inertias
 *     k_S = [M (1 - F) / H] / [M_ref (1 - F_ref) / H_ref]
 *         = k_m (1 - F) / ((1 - F_ref) k_L) max isometric forces (strength ∝ PCSA = lean muscle
 *                                           volume / fibre length)
 *     F   = Frankenfield et al. 2001 of BMI = M / H^2 when not given:
 *           men   F = -0.09 + 0.0149 BMI - 0.00009  BMI^2
 *           women F = -0.08 + 0.0203 BMI - 0.000156 BMI^2
 *           (the men's as in AnyBody's AMMR; the women's from a secondary source, not checked
 *           against the paper: give the fat fraction when it matters, docs/scaling.md)
 *
 * The result is geometrically similar to the reference: every position and every
 * translational coordinate value is k_L times the reference's, angles are unchanged. */

typedef enum solver_sex { SOLVER_MALE = 0, SOLVER_FEMALE = 1 } solver_sex;

/* Default reference stature of the model, m: gait2392's (OpenSim describes the unscaled
 * gait2392 as a subject about 1.8 m tall and 75.16 kg; the model has no head segment to
 * measure stature from). Other models need their own reference height. */
#define SOLVER_SCALE_REF_HEIGHT_M 1.80
/* Fat fractions accepted: [0, SOLVER_SCALE_FAT_MAX). */
#define SOLVER_SCALE_FAT_MAX 0.7

/* The subject to scale to. */
typedef struct solver_subject {
  double height_m;     /* stature, m, > 0 */
  double mass_kg;      /* body mass, kg, > 0 */
  double fat_fraction; /* body fat / body mass in [0, 0.7); NAN: from BMI by Frankenfield et al. 2001 */
  solver_sex sex;      /* chooses the Frankenfield equation */
} solver_subject;

/* The reference subject the unscaled model stands for (its mass is always the model's
 * total mass). */
typedef struct solver_scale_reference {
  double height_m;     /* reference stature, m, > 0; default SOLVER_SCALE_REF_HEIGHT_M */
  double fat_fraction; /* reference fat in [0, 0.7); NAN (default): Frankenfield of the reference BMI */
  solver_sex sex;      /* for the reference's Frankenfield fat; default male */
} solver_scale_reference;

/* What scaling did. */
typedef struct solver_scale_report {
  double length_factor;     /* k_L, dimensionless */
  double mass_factor;       /* k_m, dimensionless */
  double inertia_factor;    /* k_m k_L^2, dimensionless */
  double strength_factor;   /* k_S, dimensionless */
  double bmi;               /* subject's BMI, kg/m^2 */
  double fat_fraction;      /* subject's fat used, fraction */
  int fat_from_bmi;         /* 1 when fat_fraction came from Frankenfield et al. 2001 */
  double ref_height_m;      /* H_ref, m */
  double ref_mass_kg;       /* M_ref: the unscaled model's total mass, kg */
  double ref_bmi;           /* reference BMI, kg/m^2 */
  double ref_fat_fraction;  /* F_ref used, fraction */
  int ref_fat_from_bmi;     /* 1 when F_ref came from Frankenfield et al. 2001 */
  double scaled_mass_kg;    /* total mass after scaling, kg (equals the subject's to rounding) */
} solver_scale_report;

/* Defaults: height SOLVER_SCALE_REF_HEIGHT_M, fat NAN (from BMI), male. */
solver_scale_reference solver_scale_reference_default(void);
/* Body fat fraction from BMI (kg/m^2) by Frankenfield et al. 2001 (see above). No range check. */
double solver_fat_from_bmi(double bmi, solver_sex sex);
/* The factors of the law for subject against ref (NULL: defaults) and a model of total mass
 * ref_mass_kg, into *report (everything but scaled_mass_kg). HEXI_EINPUT naming the value:
 * height or mass not positive and finite, a fat fraction (given or from BMI) outside
 * [0, 0.7), a reference mass not positive. */
hexi_status solver_scale_factors(const solver_subject *subject, const solver_scale_reference *ref,
                                 double ref_mass_kg, solver_scale_report *report, hexi_error *err);
/* Scale the specification spec in place to subject (ref NULL: defaults), before
 * solver_model_compile. report may be NULL. On error spec is unchanged. */
hexi_status solver_scale_subject(cadin_osim_model *spec, const solver_subject *subject,
                                 const solver_scale_reference *ref, solver_scale_report *report, hexi_error *err);

/* ================================================================ dynamics
 *
 * Velocities and accelerations of every body from q, qd, qdd through the joint tree
 * (solver_dynamics), net generalized forces and joint loads (solver_inverse_dynamics), and
 * the Newton–Euler equations C f = d of every segment (solver_eq_*). docs/inverse-dynamics.md.
 * All vectors in ground components, SI units. */

/* A known load on a body: a force acting at a point plus a free moment (force plates,
 * cable tensions, upper-body loads). */
typedef struct solver_load {
  int body;          /* body id it acts on (not the ground) */
  double force[3];   /* force in ground, N */
  double point[3];   /* point of application in ground, m */
  double torque[3];  /* free moment in ground, N·m */
} solver_load;

/* Motion state of one frame. Filled by solver_dynamics (velocities, accelerations) and
 * solver_inverse_dynamics (loads); one per worker, reused, no allocation per frame. */
typedef struct solver_dyn {
  double *qd;          /* coordinate speeds, couplers applied, rad/s or m/s (ncoord) */
  double *qdd;         /* coordinate accelerations, couplers applied, rad/s^2 or m/s^2 (ncoord) */
  double *axis_rate;   /* time derivative of each joint axis function, rad/s or m/s (njoint x 6) */
  double *axis_accel;  /* its second time derivative, rad/s^2 or m/s^2 (njoint x 6) */
  double *body_w;      /* angular velocity of each body, rad/s (nbody x 3) */
  double *body_alpha;  /* angular acceleration, rad/s^2 (nbody x 3) */
  double *body_v;      /* velocity of the body frame's origin, m/s (nbody x 3) */
  double *body_a;      /* acceleration of the body frame's origin, m/s^2 (nbody x 3) */
  double *com_pos;     /* mass centre, m (nbody x 3) */
  double *com_v;       /* mass-centre velocity, m/s (nbody x 3) */
  double *com_a;       /* mass-centre acceleration, m/s^2 (nbody x 3) */
  /* solver_inverse_dynamics (and solver_eq_fill for the first two): */
  double *body_force;  /* m a_com - m g - sum of known forces on the body, N (nbody x 3) */
  double *body_moment; /* I alpha + w x I w - known moments about the mass centre, N·m (nbody x 3) */
  double *tau;         /* net generalized force of each coordinate, N·m (rotational) or N (ncoord) */
  double *joint_force; /* force the parent exerts on the child through each joint, N (njoint x 3) */
  double *joint_moment;/* its moment about the joint's child-frame origin, N·m (njoint x 3) */
} solver_dyn;

/* Sized for model; NULL when out of memory. Destroy accepts NULL. */
solver_dyn *solver_dyn_create(const solver_model *model);
void solver_dyn_destroy(solver_dyn *dyn);

/* Angular velocity and acceleration of every body, velocity and acceleration of its origin
 * and mass centre, for speeds qd and accelerations qdd (ncoord each; dependent coordinates
 * of couplers are overwritten from their independent ones through the coupler function's
 * first and second derivatives). Coordinate-dependent joint axes (SimmSpline knee
 * translations) enter through f' and f'' of their functions. kin must hold
 * solver_kinematics of the same q. Allocates nothing. HEXI_EINPUT when a value is not finite. */
hexi_status solver_dynamics(const solver_model *model, const solver_kin *kin, const double *qd, const double *qdd,
                            solver_dyn *dyn, hexi_error *err);

/* Velocity and acceleration (m/s, m/s^2, ground) of a point fixed in body, at x (ground, m). */
void solver_point_motion(const solver_dyn *dyn, const solver_kin *kin, int body, const double x[3], double v[3],
                         double a[3]);

/* Inverse dynamics of one frame: body_force/body_moment from gravity, inertia (from dyn)
 * and the nload known loads; joint_force/joint_moment (the load each parent passes to its
 * child: everything the child's subtree needs, without muscles); tau_c = sum over the
 * joint axes a driven by coordinate c (or, through a coupler, by a dependent of c) of
 * d(axis function)/dq_c times (axis . joint moment) for rotations or (axis . joint force)
 * for translations — J^T (inertial - applied). Allocates nothing. */
void solver_inverse_dynamics(const solver_model *model, const solver_kin *kin, solver_dyn *dyn, int nload,
                             const solver_load *load);

/* Compression of joint j along a body-fixed axis: -(joint force on the child) . (R_body axis),
 * N; axis is a unit vector in body coordinates (the tibia's long axis y for the knee, whose
 * child is the tibia, and for the ankle, whose parent is the tibia). */
double solver_joint_compression(const solver_kin *kin, const solver_dyn *dyn, int joint, int body,
                                const double axis[3]);
/* The same for any force on a joint's child (a solved reaction, solver_eq_joint_reaction):
 * -force . (R_body axis), N. */
double solver_axial_compression(const solver_kin *kin, const double force[3], int body, const double axis[3]);


/* Bodies of each external force of loads (applied_to, force expressed in, point expressed
 * in; "ground" or empty = 0) into map (nforce x 3). HEXI_EINPUT naming the xml file, line and
 * body when the model lacks one. */
hexi_status solver_loads_map(const solver_model *model, const cadin_external_loads *loads, int *map,
                             hexi_error *err);
/* The external forces at time t (linear between the data rows, held beyond them) as loads
 * in ground, for the frame's kinematics kin (bodies the columns are expressed in); out has
 * loads->nforce entries. A force without a point acts at its body's origin. */
void solver_loads_at(const solver_model *model, const solver_kin *kin, const cadin_external_loads *loads,
                     const int *map, double t, solver_load *out);

/* ---------------------------------------------------------------- equilibrium C f = d
 *
 * Rows: six per body other than the ground, body b at rows 6(b-1)..6(b-1)+5: force in
 * ground x, y, z (N), then moment about the body's mass centre (N·m). Each column is the
 * load that a unit value of its unknown puts on the bodies; d is body_force/body_moment.
 * Columns, in this order:
 *   muscles       unit tension along each straight piece of the active path, pulling both
 *                 points of every piece whose ends are on different bodies; strength = max
 *                 isometric force; unilateral
 *   actuators     a +/- pair per coordinate that no muscle spans (lumbar), of unit
 *                 generalized force (N·m or N), strength actuator_strength; unilateral.
 *                 Joints from the ground with six mobilities (the pelvis) get none.
 *   residuals     +/- pairs of forces along ground x, y, z at the mass centre of the
 *                 residual body and moments about x, y, z; strengths residual_force N and
 *                 residual_moment N·m (a kind whose strength is 0 gets no columns); unilateral
 *   couplers      one free generalized force per coordinate coupler (its constraint)
 *   reactions     per joint the constrained directions: a basis of the wrenches (at the
 *                 child-frame origin) that do no work on the joint's mobilities (its unlocked
 *                 coordinates), 6 - k of them; free
 *   extra         columns a caller declares (contact elements, kinematic-joint reactions
 *                 between human and exoskeleton frames) and fills each frame with
 *                 solver_eq_set_extra; no change to the assembly needed.
 * The sparsity pattern (bodies of every column) is fixed by solver_eq_create; solver_eq_fill
 * refills numbers. Conditional path points that are inactive leave zeros in the pattern. */

#define SOLVER_ACTUATOR_STRENGTH 100.0 /* N·m (or N), joint-torque actuators, issue 4 */
#define SOLVER_RESIDUAL_FORCE 10.0     /* N, pelvis residual forces, METHODS.md */
#define SOLVER_RESIDUAL_MOMENT 10.0    /* N·m, pelvis residual moments, METHODS.md */

typedef enum solver_column_type {
  SOLVER_COL_MUSCLE = 0,
  SOLVER_COL_ACTUATOR = 1,
  SOLVER_COL_RESIDUAL = 2,
  SOLVER_COL_COUPLER = 3,
  SOLVER_COL_REACTION = 4,
  SOLVER_COL_EXTRA = 5
} solver_column_type;

/* A column added by later work: a unit action of its unknown on body_a, equal and opposite
 * on body_b (either may be the ground, SOLVER_GROUND, which has no equations). */
typedef struct solver_extra_column {
  const char *name;   /* copied */
  int body_a, body_b; /* body ids; body_b = -1 when the action has no opposite in the model */
  int kind;           /* solver_kind */
  double strength;    /* N (unilateral) */
  double upper;       /* activation bound, INFINITY when none */
} solver_extra_column;

typedef struct solver_eq_options {
  double actuator_strength; /* default SOLVER_ACTUATOR_STRENGTH */
  double residual_force;    /* default SOLVER_RESIDUAL_FORCE; 0: no residual force columns (both 0: none) */
  double residual_moment;   /* default SOLVER_RESIDUAL_MOMENT */
  int residual_body;        /* body id; -1 (default): the child of the first joint from the ground with mobilities */
  int nextra;               /* extra columns */
  const solver_extra_column *extra; /* (nextra) */
  const int *passive;       /* NULL, or per coordinate (ncoord): 1 = no actuator and no net force for it (the
                               exoskeleton's passive joints, solver_exo) */
  int net_forces;           /* 0 (default): muscles, actuators, residuals as above. 1: inverse dynamics through
                               the equations: no muscles and no residuals; one free column of unit generalized
                               force per independent unlocked non-passive coordinate (the pelvis's six too),
                               named "<coordinate>_moment" (rotational) or "<coordinate>_force", with the
                               reactions, couplers and extras as usual; solve it with solver_eq_net_forces */
} solver_eq_options;

solver_eq_options solver_eq_options_default(void);

typedef struct solver_eq {
  const solver_model *model; /* not owned; must outlive the equations */
  solver_problem *prob;      /* owned: m = 6 (nbody - 1), pattern fixed, values per frame */
  int col_muscle, col_actuator, col_residual, col_coupler, col_reaction, col_extra; /* first column of each group */
  int nmuscle, nactuator, nresidual, nreaction, nextra; /* column counts (couplers: ncoupler); nmuscle is
                                                             0 with net_forces */
  int net_forces;            /* the option it was created with; then the "actuator" columns are the free net
                                generalized forces, one per coordinate (col_sign +1) */
  int residual_body;         /* body of the residuals, -1 when none */
  int *col_type;             /* solver_column_type (n) */
  int *col_ref;              /* muscle, coordinate, residual direction 0..5, coupler, joint, or extra id (n) */
  int *col_sign;             /* actuators and residuals: +1 or -1; reactions: index within the joint (n) */
  int *block_body;           /* body of each 6-entry block of C: block k holds entries 6k..6k+5 (nnz / 6) */
  int *joint_nmobile;        /* unlocked coordinates of each joint (njoint) */
  int *joint_mobile;         /* their ids (njoint x 6) */
  double *joint_dual;        /* per frame: wrench (F, M at the child-frame origin) of unit generalized force of each mobile coordinate (njoint x 6 x 6) */
  double *joint_reaction;    /* per frame: reaction wrench basis (njoint x 6 x 6) */
  int *extra_body;           /* body_a, body_b of each extra column (nextra x 2) */
  int warnings;              /* frames where a joint's mobilities were degenerate */
  double *row_work;          /* scratch of solver_eq_residual (m) */
  double *net_work;          /* net_forces: dense C (m x n), right-hand side (max(m, n)), LAPACK work (net_lwork) */
  int *net_jpvt;             /* net_forces: column pivots of dgelsy (n) */
  int net_lwork;             /* net_forces: length of the LAPACK work part of net_work */
} solver_eq;

/* Compile the equations' structure for model. NULL with err filled when out of memory or an
 * extra column names a body out of range (HEXI_EINPUT). */
solver_eq *solver_eq_create(const solver_model *model, const solver_eq_options *opt, hexi_error *err);
void solver_eq_destroy(solver_eq *eq); /* accepts NULL */
/* Refill C and d for one frame: kin and dyn of the frame (solver_kinematics, solver_dynamics),
 * known loads. Extra columns are zeroed: set them afterwards. Allocates nothing. */
void solver_eq_fill(solver_eq *eq, const solver_kin *kin, solver_dyn *dyn, int nload, const solver_load *load);
/* Set extra column k (0-based among the extras) for this frame: a unit value of its unknown
 * puts force (N per unit) at point (ground, m) and moment (N·m per unit) on body_a, and the
 * opposite on body_b; dyn is the frame's (its mass centres are the moment points). Call after
 * solver_eq_fill. */
void solver_eq_set_extra(solver_eq *eq, const solver_dyn *dyn, int k, const double force[3], const double point[3],
                         const double moment[3]);
/* The constraint reaction of joint j in a solution f (n) of the equations filled last: the
 * force (N) and moment (N·m, about the joint's child-frame origin) that the parent exerts
 * on the child through the joint's reaction columns, ground axes. Muscles, actuators and
 * couplers are not included: this is the load on the joint's surfaces (with
 * solver_joint_compression's sign convention, -force . tibia axis is the compression). */
void solver_eq_joint_reaction(const solver_eq *eq, const double *f, int joint, double force[3], double moment[3]);
/* Solve equations created with net_forces = 1 (every unknown free): f (n) = the minimum-norm
 * least-squares solution of C f = d (LAPACK dgelsy: complete orthogonal factorisation with
 * column pivoting, rank cut at a relative condition of 1e-12), *residual = ||C f - d||_inf (N
 * or N·m; not zero when the loads cannot be balanced: a coordinate-free direction, e.g. an
 * exoskeleton held by too few attachment directions). tau (ncoord, may be NULL) gets the net
 * generalized force of every coordinate (0 for those without a column). Works in the dense
 * copy of C that solver_eq_create allocated: allocates nothing. */
hexi_status solver_eq_net_forces(const solver_eq *eq, double *f, double *tau, double *residual, hexi_error *err);
/* ||C f - d||_inf over all rows for unknowns f (n), N or N·m. */
double solver_eq_residual(const solver_eq *eq, const double *f);

/* ================================================================ exoskeleton in the model
 *
 * The exoskeleton specification (cadin_exo) is added to the human specification before it
 * is compiled (solver_exo_add), so one compiled model holds human and exoskeleton bodies in
 * one tree, and kinematics, dynamics and C f = d cover both (docs/exoskeleton.md):
 *   - every root segment of the exoskeleton (a segment that is no joint's child) hangs from
 *     the ground by a six-mobility joint "<segment>_root" with coordinates <segment>_tx, _ty,
 *     _tz (m, along ground x, y, z) and <segment>_rx, _ry, _rz (rad, body-fixed X-Y-Z
 *     rotations), measured from the segment's pose0; those joints have no reactions, no
 *     actuators: the exoskeleton is held only by its attachments;
 *   - each exoskeleton joint becomes a model joint of the same name; revolute, continuous and
 *     prismatic ones get one coordinate named after the joint (rad or m, range = the limits,
 *     default = the joint's value); fixed joints none; locked joints (adjustment rails) are
 *     locked coordinates at their value;
 *   - exoskeleton bodies, joints and coordinates keep their names; a name the human model
 *     already uses is an error. Exoskeleton coordinates get no joint-torque actuators and no
 *     net generalized forces: exoskeleton joints are passive (cables are known loads).
 * Placement, every frame (solver_exo_place): coordinates of the exoskeleton that the caller
 * does not prescribe (ATTACHED placement: all the unlocked ones) are fitted by damped
 * Gauss–Newton so that every attachment's exoskeleton frame E meets its target T on the
 * constrained directions (least squares: translations in m, rotations in rad weighted by
 * SOLVER_EXO_FIT_LENGTH_M); misfits that remain (misalignment offsets, more constraints than
 * exoskeleton mobilities) are reported. The first frame starts from a closed-form guess that
 * puts each root segment's first attachment exactly on its target; later frames start from
 * the previous frame.
 * Equilibrium: each constrained direction of an attachment is a free extra column of C f = d
 * named "<attachment>_<tx|ty|tz|rx|ry|rz>": a unit force along T's axis at E's origin (or a
 * unit moment about it) on the exoskeleton body, the opposite on the human body. Cables
 * (solver_exo_cable_loads) are known loads: tension T(t) along each straight piece between
 * consecutive cable points, pulling both ends. */

#define SOLVER_EXO_FIT_LENGTH_M 0.1   /* m: rotation misfit of 1 rad weighs like 0.1 m of translation */
#define SOLVER_EXO_FIT_TOL 1e-10      /* stop when the weighted step is below this, m */
#define SOLVER_EXO_FIT_MAX_ITER 50    /* Gauss–Newton iterations per frame */

/* Add exo's segments, root joints, joints and coordinates to the human specification spec,
 * in place, before solver_model_compile. HEXI_EINPUT naming exo->source and the part for a
 * name clash. On error spec is unchanged. */
hexi_status solver_exo_add(cadin_osim_model *spec, const cadin_exo *exo, hexi_error *err);

/* An exoskeleton compiled against the combined model: ids, attachments and cables. */
typedef struct solver_exo {
  const solver_model *model; /* not owned */
  int nsegment;
  int *segment_body;         /* body id of each exoskeleton segment (nsegment) */
  int ncoord;
  int *coord;                /* coordinate ids of the exoskeleton's coordinates, roots first (ncoord) */
  int *fitted;               /* per model coordinate: 1 when solver_exo_place sets it (model->ncoord) */
  int nattach;
  char **attach_name;        /* (nattach) */
  int *attach_exo_body;      /* body of E (nattach) */
  int *attach_human_body;    /* body of H, SOLVER_GROUND for the ground (nattach) */
  double *attach_E;          /* E in its segment frame: p (3) then R (9) (nattach x 12) */
  double *attach_T;          /* T = H O in the human body frame: p then R (nattach x 12) */
  int *attach_constrain;     /* (nattach x 6) */
  int nextra;                /* free columns of the attachments: sum of constrained directions */
  solver_extra_column *extra;/* for solver_eq_options.extra (nextra) */
  int *extra_attach;         /* attachment of each extra column (nextra) */
  int *extra_dir;            /* its direction 0..5 (nextra) */
  int ncable;
  const cadin_exo_cable *cable; /* not owned: the specification's cables (ncable) */
  int *cable_point_body;     /* body of every cable point, cables one after the other */
  int *cable_point_start;    /* points of cable c: [start[c], start[c+1]) (ncable + 1) */
  int nload;                 /* solver_load entries solver_exo_cable_loads writes */
  double *work;              /* fit workspace */
  int started;               /* 1 after the first placement (later frames start from the last one) */
} solver_exo;

/* Statistics of one placement. */
typedef struct solver_exo_fit {
  int iterations;            /* Gauss–Newton iterations */
  double max_translation_m;  /* largest remaining translation misfit of a constrained direction, m */
  double max_rotation_rad;   /* largest remaining rotation misfit, rad */
  int worst_attach;          /* attachment with the largest weighted misfit, -1 when none */
} solver_exo_fit;

/* Resolve exo (the one given to solver_exo_add) and its attachments against the compiled
 * model. Errors (HEXI_EINPUT, naming source, the line and the attachment): a frame the
 * exoskeleton lacks, a body the model lacks, an attachment with no constrained direction.
 * NULL in *out on error. */
hexi_status solver_exo_create(const solver_model *model, const cadin_exo *exo, int nattach,
                              const cadin_exo_attach *attach, const char *source, solver_exo **out, hexi_error *err);
void solver_exo_destroy(solver_exo *x); /* accepts NULL */
/* Forget the previous placement (the next starts from the closed-form guess). */
void solver_exo_reset(solver_exo *x);
/* Place the exoskeleton: with the human coordinates (and any prescribed exoskeleton ones)
 * set in q, fit the coordinates marked in x->fitted (skipping those with prescribed[c] = 1;
 * prescribed may be NULL), write them into q and leave kin at solver_kinematics of the final
 * q. fit may be NULL. Allocates nothing. HEXI_EINPUT when q is not finite; HEXI_ECOMPUTE
 * when the fit diverges. */
hexi_status solver_exo_place(solver_exo *x, const int *prescribed, double *q, solver_kin *kin, solver_exo_fit *fit,
                             hexi_error *err);
/* Fill the attachment columns (extra columns first_extra .. first_extra + nextra - 1 of eq,
 * 0-based among eq's extras) for the frame, after solver_eq_fill. */
void solver_exo_fill(const solver_exo *x, solver_eq *eq, const solver_kin *kin, const solver_dyn *dyn,
                     int first_extra);
/* The cable loads at time t (tension from the constant or the series, linear between
 * samples, held beyond them) into out (x->nload entries) for the frame's kinematics. */
void solver_exo_cable_loads(const solver_exo *x, const solver_kin *kin, double t, solver_load *out);
/* Reaction of attachment k in a solution f of eq (filled with solver_exo_fill at
 * first_extra): force (N) and moment (N·m, about E's origin) on the exoskeleton body,
 * ground axes; the human body gets the opposite. */
void solver_exo_reaction(const solver_exo *x, const solver_eq *eq, const double *f, int first_extra, int k,
                         double force[3], double moment[3]);


/* ================================================================ motions and joints, helpers
 * for the commands that read recorded motions (hexi id, hexi run). */

/* Map every coordinate c of model to its column of motion, col[c] (-1 when absent), and convert
 * the rotational columns (rotational and coupled coordinates) to radians when
 * motion->in_degrees. HEXI_EINPUT naming motion->source and the coordinate when an unlocked,
 * independent coordinate has no column and fixed[c] == 0 (fixed may be NULL: none is fixed
 * otherwise). */
hexi_status solver_motion_columns(const solver_model *model, cadin_motion *motion, const int *fixed, int *col,
                                  hexi_error *err);
/* Warn once per coordinate whose filtered values in frames (columns col, as from
 * solver_motion_columns) leave its range in the model, naming source, the values reached and
 * the range (deg or m). The numbers are still computed: the model may only be less valid there. */
void solver_motion_warn_ranges(const solver_model *model, const cadin_motion_frames *frames, const int *col,
                               const char *source);

/* The tibia's long axis in its body frame (OpenSim's gait models: body y, along the shank,
 * pointing up), for solver_joint_compression and solver_axial_compression. */
#define SOLVER_TIBIA_AXIS {0.0, 1.0, 0.0}
/* The tibia next to joint j (its child, or else its parent), by OpenSim's body names
 * "tibia*" (gait2392's knees and ankles); -1 when neither body is a tibia. */
int solver_joint_tibia(const solver_model *model, int joint);

/* ================================================================ studies
 *
 * A study file (cadin_study, docs/study.md) compiled against the model and run frame by frame
 * (solver/study_run.c): read the model (the study's or the default), scale it to the subject
 * (solver_scale_subject), compile it; build the frames — a static posture is one frame at
 * t = 0 s with zero speeds and accelerations, a motion gives its rows in [from, to], filtered
 * and differentiated by cadin_motion_frames_make (coordinates it lacks at the posture's value
 * or the model default); map the external loads and the study's loads to bodies; create the
 * equations once. Then every frame: coordinates -> kinematics -> velocities and accelerations
 * -> known loads (external, study loads: solver_study_loads) -> C f = d -> solve:
 *   - net generalized forces (always): the equations with net_forces = 1, solved by
 *     solver_eq_net_forces (minimum-norm least squares) — inverse dynamics through the same
 *     equations the recruitment solves;
 *   - SOLVER_STUDY_RUN also: the recruitment equations (muscles, actuators, residuals,
 *     reactions) solved by solver_solve with the study's solver and criterion; a frame the
 *     fast path does not finish (error or not optimal) is solved again by Ipopt (counted).
 * Results of every frame are kept in the study (arrays below) and written afterwards
 * (reports/report_study_*), so a run that fails at any frame writes nothing. Nothing is
 * allocated per frame except what solver_eq_net_forces, Ipopt and the min/max LP document.
 * With an exoskeleton (spec->exo) the model holds human and exoskeleton (solver_exo_add after
 * scaling the human, before compiling), the exoskeleton's coordinates are passive in both
 * equations and its attachments are their extra columns (first_extra 0), its cables known
 * loads. Placement: the exoskeleton coordinates are fitted (solver_exo_place) at the posture,
 * or, with a motion, at every raw row of the motion with the raw human coordinates (and the
 * prescribed ones of spec->exo_motion interpolated linearly to the row's time); the fitted
 * values become columns of the motion, filtered and differentiated with the human
 * coordinates (cadin_motion_frames_make), so the exoskeleton's velocities and accelerations
 * are consistent with the human's. The filtered exoskeleton coordinates meet the attachments
 * to the accuracy of a linear filter of a nonlinear constraint (docs/study.md). */

/* The body of every study load (load_body[i], spec->nload), by name. HEXI_EINPUT naming
 * spec->source, the load's line and the body when the model lacks it, or names the ground. */
hexi_status solver_study_loads_map(const solver_model *model, const cadin_study *spec, int *load_body,
                                   hexi_error *err);
/* The study's loads for this frame (kin and dyn of the frame) as solver_loads into out
 * (nload entries): a point mass m at point p of body b is the force m (g - a_p) at p (gravity
 * and the d'Alembert force of the mass moving with the body; a_p from solver_point_motion),
 * no moment (a point has no rotational inertia); a force load is its force at its point plus
 * its torque, turned into ground axes by the body's rotation when given in body axes. */
void solver_study_loads(const solver_model *model, const solver_kin *kin, const solver_dyn *dyn, int nload,
                        const cadin_study_load *load, const int *load_body, solver_load *out);

typedef enum solver_study_mode {
  SOLVER_STUDY_ID = 0, /* inverse dynamics only: net generalized forces (hexi id STUDY) */
  SOLVER_STUDY_RUN = 1 /* also the muscle recruitment and joint reactions (hexi run STUDY) */
} solver_study_mode;

/* A compiled study and, after solver_study_run, its results. Per-frame arrays are frame-major:
 * entry (f, i) of an (nframe x k) array is [f k + i]. */
typedef struct solver_study {
  const cadin_study *spec;      /* not owned; must outlive the study */
  solver_study_mode mode;
  char model_path[4096];        /* the .osim file read */
  solver_model *model;          /* owned: the (scaled) model */
  int scaled;                   /* 1 when scaled to spec's subject */
  solver_scale_report scale;    /* what scaling did (when scaled) */
  /* frames */
  int nframe;
  int static_posture;           /* 1: one frame from the posture (no motion) */
  double lowpass_hz;            /* coordinate filter cut-off used, Hz (0: none; static: 0) */
  double *time;                 /* frame times, s (nframe) */
  double *q, *qd, *qdd;         /* coordinates, rad or m, and their rates (nframe x ncoord) */
  /* known loads */
  cadin_external_loads *external; /* owned, NULL when none */
  int *external_map;            /* bodies of the external forces (nforce x 3) */
  int *load_body;               /* body of each study load (spec->nload) */
  int nload;                    /* external forces + study loads */
  solver_load *load;            /* this frame's known loads (nload) */
  /* equations and workers (owned) */
  solver_eq *eq_net;            /* net_forces = 1 */
  solver_eq *eq;                /* recruitment (SOLVER_STUDY_RUN), else NULL */
  solver_workspace *ws;         /* for eq */
  solver_options options;       /* recruitment solver options */
  solver_kin *kin;
  solver_dyn *dyn;
  /* exoskeleton (spec->exo; all NULL or 0 without one) */
  solver_exo *exo;              /* owned: attachments and cables against the model */
  int *passive;                 /* 1 for every exoskeleton coordinate (ncoord) */
  int *exo_prescribed;          /* 1 for the exoskeleton coordinates read from spec->exo_motion (ncoord) */
  int nplaced;                  /* placements done (raw motion rows, or 1 for a posture) */
  double fit_worst_weighted;    /* largest weighted misfit of one placement (m + SOLVER_EXO_FIT_LENGTH_M rad):
                                   fit.worst_attach is the worst attachment of that placement */
  solver_exo_fit fit;           /* worst over the placements: largest translation (m) and rotation (rad)
                                   misfit, most iterations, the attachment of the largest weighted misfit */
  double *attach_reaction;      /* RUN: reaction of every attachment in the recruitment, on the exoskeleton by
                                   the human: force N, moment N·m about E's origin, ground axes (nframe x nattach x 6) */
  double *f_net;                /* net-force solution of the current frame (eq_net->prob->n) */
  int *coord_net_col;           /* column of eq_net holding each coordinate's net force, -1 when none (ncoord) */
  /* results: inverse dynamics (both modes) */
  double *tau;                  /* net generalized force of every coordinate, N·m (rotational) or N (nframe x ncoord);
                                   coordinates without a net-force column (locked, dependent of a coupler,
                                   passive exoskeleton ones) get the load their joint transmits projected on
                                   their own axes (0 for a passive joint, the holding force of a locked rail) */
  double *net_residual;         /* ||C f - d||_inf of the net-force solution, N or N·m (nframe) */
  double *net_compression;      /* net tibia compression at each joint next to a tibia (the load the joint
                                   transmits, muscles not included), N; NAN elsewhere (nframe x njoint) */
  double worst_net_residual;    /* max of net_residual, N or N·m */
  /* results: recruitment (SOLVER_STUDY_RUN) */
  int n;                        /* unknowns of eq (0 in ID mode) */
  double *force;                /* every unknown, N or N·m (nframe x n) */
  double *activation;           /* force / strength, 0 for free unknowns (nframe x n) */
  int *status;                  /* solver_status (nframe) */
  int *method;                  /* solver_method that produced the frame (nframe) */
  int *fallback;                /* 1 when the fast path did not finish and Ipopt solved the frame (nframe) */
  int *iterations;              /* (nframe) */
  double *objective;            /* criterion value (nframe) */
  double *kkt;                  /* primal, stationarity, complementarity (solver_result) (nframe x 3) */
  double *eq_residual;          /* ||C f - d||_inf of the recruitment, N or N·m (nframe) */
  double *reaction;             /* reaction of every joint: force N, moment N·m about its child-frame origin,
                                   parent on child, ground axes (solver_eq_joint_reaction) (nframe x njoint x 6) */
  double *compression;          /* tibia compression of those reactions at joints next to a tibia, N; NAN
                                   elsewhere (nframe x njoint) */
  int nfallback;                /* frames solved by Ipopt after the fast path */
  int nnot_optimal;             /* frames whose final status is not optimal */
  double worst_eq_residual;     /* max of eq_residual, N or N·m */
  int worst_eq_frame;           /* its frame, -1 before a run */
} solver_study;

/* Compile spec for mode: model (spec->model, or default_model_path when spec->model is ""),
 * scaling, frames, loads, equations, workspaces. Errors (HEXI_EINPUT, naming the study file
 * and the line where it comes from the study): files that do not read, a posture coordinate
 * or a load or residual body the model lacks, a motion missing a coordinate that the posture
 * does not fix, a time window with no rows, a criterion outside (1, 5], the exoskeleton's
 * errors (solver_exo_add, solver_exo_create), a prescribed exoskeleton motion whose columns are
 * not exoskeleton coordinates. HEXI_ECOMPUTE when a placement diverges. On error *out is NULL. */
hexi_status solver_study_create(const cadin_study *spec, solver_study_mode mode, const char *default_model_path,
                                solver_study **out, hexi_error *err);
/* Run every frame (progress on stderr for a run). Stops at the first frame that fails hard
 * (HEXI_ECOMPUTE from a solver, a non-finite coordinate): the results are then incomplete and
 * must not be written. Frames that are merely not optimal are counted, not errors. */
hexi_status solver_study_run(solver_study *study, hexi_error *err);
void solver_study_destroy(solver_study *study); /* accepts NULL */

#ifdef __cplusplus
}
#endif
#endif
