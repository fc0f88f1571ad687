/* body.h — the compiled mechanical model of the human and the exoskeleton: an OpenSim
 * specification (cad_in) with the exoskeleton joined to it and the subject's scaling applied,
 * compiled once into an immutable model (names resolved to ids, every function the model
 * evaluates owned by it), then per time frame: kinematics, velocities and accelerations,
 * known loads (force plates, point masses, cables), the exoskeleton placed on the human, and
 * the Newton-Euler equations of every segment C f = d with an extra-column interface that
 * other modules (contact elements, kinematic joints) feed. Motions are filtered and
 * differentiated here too.
 *
 * Lifetimes (MuJoCo style): body_model, body_exo and body_external are compiled once and
 * read-only after that; body_kin, body_dyn, body_eq and body_exo_data are one worker's frame
 * data, created once and refilled every frame without allocating.
 *
 * Units: SI (m, kg, s, N, N m, rad); vectors in ground components unless said otherwise.
 */
#ifndef HEXI_BODY_H
#define HEXI_BODY_H

#include "core/core.h"
#include "cad_in/cad_in.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ================================================================ musculoskeletal model
 *
 * An OpenSim model specification (cad_in.h, cadin_osim_read) compiled once into an
 * immutable model: sizes, id-indexed arrays, names resolved to ids. Kinematics for a
 * vector of coordinate values fill a body_kin (one per worker, reused, no allocation).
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

#define BODY_GROUND 0 /* body id of the ground */

/* What a coordinate's value is (OpenSim's motion_type; the same values as cadin_osim_motion). */
typedef enum body_coord_motion {
  BODY_ROTATIONAL = 0,    /* rad */
  BODY_TRANSLATIONAL = 1, /* m */
  BODY_COUPLED = 2        /* drives both kinds of axis */
} body_coord_motion;

/* Kind of a muscle path point (OpenSim's; the same values as cadin_osim_point_type). */
typedef enum body_point_type {
  BODY_POINT_FIXED = 0,       /* PathPoint: fixed in its body */
  BODY_POINT_CONDITIONAL = 1, /* ConditionalPathPoint: in the path while its coordinate is in range */
  BODY_POINT_MOVING = 2       /* MovingPathPoint: location x, y, z as functions of coordinates */
} body_point_type;

/* Kind of a compiled function of one coordinate (body_func_eval). */
typedef enum body_func_type {
  BODY_FUNC_CONSTANT = 0, /* data: value */
  BODY_FUNC_LINEAR = 1,   /* data: slope, intercept */
  BODY_FUNC_SPLINE = 2    /* OpenSim's SimmSpline, data: x, y, b, c, d (func_npoint each): f = y_k + b_k t +
                             c_k t^2 + d_k t^3 with t = x - x_k, continued linearly beyond the knots */
} body_func_type;

typedef struct body_model {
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
  int *coord_motion;      /* body_coord_motion: rotational (rad) or translational (m) (ncoord) */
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
  int *muscle_type;       /* cadin_osim_muscle_type: the model it was read as (nmuscle) */
  double *muscle_max_isometric_force;   /* N (nmuscle) */
  double *muscle_optimal_fiber_length;  /* m (nmuscle) */
  double *muscle_tendon_slack_length;   /* m (nmuscle) */
  double *muscle_pennation;             /* pennation angle at optimal fibre length, rad (nmuscle) */
  int *muscle_point_start;              /* points of muscle i: [start[i], start[i+1]) (nmuscle + 1) */

  /* path points of all muscles, origin to insertion */
  int npoint;
  char **point_name;      /* (npoint) */
  int *point_muscle;      /* muscle id (npoint) */
  int *point_type;        /* body_point_type (npoint) */
  int *point_body;        /* body id (npoint) */
  double *point_location; /* fixed location in the body, m (npoint x 3) */
  int *point_coord;       /* conditional: [0] the coordinate; moving: coordinate of x, y, z; -1 none (npoint x 3) */
  double *point_range;    /* conditional: active range of the coordinate, rad or m (npoint x 2) */
  int *point_func;        /* moving: function id of x, y, z location, m; -1 otherwise (npoint x 3) */

  /* functions of one coordinate, compiled from the file's (a MultiplierFunction's factor folded
   * into func_scale, a SimmSpline's coefficients fitted here) */
  int nfunc;
  int *func_type;         /* body_func_type (nfunc) */
  double *func_scale;     /* factor applied to the value and both derivatives, 1 unless multiplied (nfunc) */
  int *func_npoint;       /* knots of a spline, else 0 (nfunc) */
  int *func_start;        /* func_data of function f: [func_start[f], func_start[f+1]) (nfunc + 1) */
  double *func_data;      /* their numbers, as body_func_type says (func_start[nfunc]) */

  hexi_arena *arena;      /* owns every array of the model */
} body_model;

/* f(x), f'(x), f''(x) of compiled function f into out[0..2]. Beyond the knots of a spline the
 * value continues linearly with the end slope (f'' = 0 there), as OpenSim's SimmSpline does.
 * Allocates nothing. */
void body_func_eval(const body_model *model, int f, double x, double out[3]);
/* Fit the coefficients b, c, d of OpenSim's SimmSpline through x, y (n >= 2 knots, x strictly
 * increasing): the routine SPLINE of Forsythe, Malcolm and Moler (body/function.c). */
void body_spline_fit(int n, const double *x, const double *y, double *b, double *c, double *d);
/* That spline's value and two derivatives at x0 into out[0..2], linear beyond the knots. */
void body_spline_eval(int n, const double *x, const double *y, const double *b, const double *c, const double *d,
                      double x0, double out[3]);

/* Compile a specification into a newly allocated immutable *model: bodies (with the
 * ground as id 0), the joint tree in order, coordinates, couplers, muscles and their path
 * points, names resolved to ids. Errors (HEXI_EINPUT, "FILE:LINE: ..."): a name that
 * refers to no body or coordinate, a body in two joints or in none, a loop, duplicate
 * names, a zero axis, an inertia that is not symmetric positive semi-definite... On
 * failure *model is NULL. The specification can be freed afterwards. */
hexi_status body_model_compile(const cadin_osim_model *spec, body_model **model, hexi_error *err);
/* Free a model. Accepts NULL. */
void body_model_destroy(body_model *model);
/* Sum of body masses, kg. */
double body_model_total_mass(const body_model *model);
/* Ids by name (exact); -1 when absent. Not for hot paths. */
int body_model_body(const body_model *model, const char *name);
int body_model_joint(const body_model *model, const char *name);
int body_model_coord(const body_model *model, const char *name);
int body_model_muscle(const body_model *model, const char *name);
/* Default coordinate values into q (ncoord), rad or m. */
void body_model_default_q(const body_model *model, double *q);

/* What body_model_build makes a model from. */
typedef struct body_model_recipe {
  const char *osim_path;                  /* the OpenSim model file */
  const struct body_subject *subject;     /* scale to this subject (body_scale_subject); NULL: unscaled */
  const struct body_scale_reference *ref; /* the reference the unscaled model stands for; NULL: the defaults */
  const cadin_exo *exo;                   /* join this exoskeleton to the human (body_exo_add); NULL: none */
  const char *subject_source;             /* named before a scaling error ("study.yaml: subject: ..."); NULL: none */
} body_model_recipe;

/* What body_model_build did. */
typedef struct body_model_built {
  int nskipped;                        /* elements of the file skipped (no effect on mechanics) */
  int scaled;                          /* 1 when scaled */
  struct body_scale_report *scale;     /* the caller's record of the scaling, filled when scaled; may be NULL */
} body_model_built;

/* Read the model file, scale it, join the exoskeleton, compile: the steps every command and
 * study takes, in that order. Errors as cadin_osim_read, body_scale_subject, body_exo_add and
 * body_model_compile give them. *model is NULL on error. */
hexi_status body_model_build(const body_model_recipe *recipe, body_model **model, body_model_built *built,
                             hexi_error *err);

/* Kinematic state for one set of coordinate values: filled by body_kinematics. */
typedef struct body_kin {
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
  hexi_arena *arena;     /* owns every array above */
} body_kin;

/* Kinematic state sized for model; NULL when out of memory. Destroy accepts NULL. */
body_kin *body_kin_create(const body_model *model);
void body_kin_destroy(body_kin *kin);
/* Poses of every body, path point positions and muscle-tendon lengths for coordinate
 * values q (ncoord, rad or m; dependent coordinates of couplers are overwritten from their
 * independent ones in kin->q). Locked coordinates take the given value (the caller sets
 * it). Allocates nothing. HEXI_EINPUT when a value is not finite. */
hexi_status body_kinematics(const body_model *model, const double *q, body_kin *kin, hexi_error *err);
/* body_kinematics at the model's default pose (every coordinate at its default value). */
hexi_status body_kinematics_default(const body_model *model, body_kin *kin, hexi_error *err);
/* Moment arms r_i = -dL_i/dq of every muscle about coordinate coord (m for a rotational
 * coordinate, dimensionless for a translational one) into arm (nmuscle), analytically from
 * the joint axes (a coordinate that drives couplers moves their dependents too; moving path
 * points move with their coordinates; conditional points do not switch within a derivative).
 * kin must hold body_kinematics of the same model. Allocates nothing. */
void body_moment_arms(const body_model *model, const body_kin *kin, int coord, double *arm);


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

typedef enum body_sex { BODY_MALE = 0, BODY_FEMALE = 1 } body_sex;

/* Default reference stature of the model, m: gait2392's (OpenSim describes the unscaled
 * gait2392 as a subject about 1.8 m tall and 75.16 kg; the model has no head segment to
 * measure stature from). Other models need their own reference height. */
#define BODY_SCALE_REF_HEIGHT_M 1.80
/* Statures and masses a subject may have: outside, the number is in the wrong unit (1800 mm typed as
 * m) and scaling refuses it. From small children to the tallest and heaviest adults recorded. */
#define BODY_SUBJECT_HEIGHT_MIN_M 0.5
#define BODY_SUBJECT_HEIGHT_MAX_M 2.6
#define BODY_SUBJECT_MASS_MIN_KG 10.0
#define BODY_SUBJECT_MASS_MAX_KG 350.0
/* Fat fractions accepted: [0, BODY_SCALE_FAT_MAX). */
#define BODY_SCALE_FAT_MAX 0.7

/* The subject to scale to. */
typedef struct body_subject {
  double height_m;     /* stature, m, > 0 */
  double mass_kg;      /* body mass, kg, > 0 */
  double fat_fraction; /* body fat / body mass in [0, 0.7); NAN: from BMI by Frankenfield et al. 2001 */
  body_sex sex;      /* chooses the Frankenfield equation */
} body_subject;

/* The reference subject the unscaled model stands for (its mass is always the model's
 * total mass). */
typedef struct body_scale_reference {
  double height_m;     /* reference stature, m, > 0; default BODY_SCALE_REF_HEIGHT_M */
  double fat_fraction; /* reference fat in [0, 0.7); NAN (default): Frankenfield of the reference BMI */
  body_sex sex;      /* for the reference's Frankenfield fat; default male */
} body_scale_reference;

/* What scaling did. */
typedef struct body_scale_report {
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
} body_scale_report;

/* Defaults: height BODY_SCALE_REF_HEIGHT_M, fat NAN (from BMI), male. */
body_scale_reference body_scale_reference_default(void);
/* Body fat fraction from BMI (kg/m^2) by Frankenfield et al. 2001 (see above). No range check. */
double body_fat_from_bmi(double bmi, body_sex sex);
/* The factors of the law for subject against ref (NULL: defaults) and a model of total mass
 * ref_mass_kg, into *report (everything but scaled_mass_kg). HEXI_EINPUT naming the value:
 * height or mass not positive and finite, a fat fraction (given or from BMI) outside
 * [0, 0.7), a reference mass not positive. */
hexi_status body_scale_factors(const body_subject *subject, const body_scale_reference *ref,
                                 double ref_mass_kg, body_scale_report *report, hexi_error *err);
/* Scale the specification spec in place to subject (ref NULL: defaults), before
 * body_model_compile. report may be NULL. On error spec is unchanged. */
hexi_status body_scale_subject(cadin_osim_model *spec, const body_subject *subject,
                                 const body_scale_reference *ref, body_scale_report *report, hexi_error *err);

/* ================================================================ dynamics
 *
 * Velocities and accelerations of every body from q, qd, qdd through the joint tree
 * (body_dynamics), the known loads of a frame, and the Newton–Euler equations C f = d of
 * every segment (body_eq_*), whose net-force form (body_eq_net_forces) is hexi's inverse
 * dynamics. docs/inverse-dynamics.md.
 * All vectors in ground components, SI units. */

/* A known load on a body: a force acting at a point plus a free moment (force plates,
 * cable tensions, upper-body loads). */
typedef struct body_load {
  int body;          /* body id it acts on (not the ground) */
  double force[3];   /* force in ground, N */
  double point[3];   /* point of application in ground, m */
  double torque[3];  /* free moment in ground, N·m */
} body_load;

/* Motion state of one frame. Filled by body_dynamics (velocities, accelerations) and
 * body_eq_fill (net loads); one per worker, reused, no allocation per frame. */
typedef struct body_dyn {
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
  /* body_eq_fill: */
  double *body_force;  /* m a_com - m g - sum of known forces on the body, N (nbody x 3) */
  double *body_moment; /* I alpha + w x I w - known moments about the mass centre, N·m (nbody x 3) */
  hexi_arena *arena;   /* owns every array above */
} body_dyn;

/* Sized for model; NULL when out of memory. Destroy accepts NULL. */
body_dyn *body_dyn_create(const body_model *model);
void body_dyn_destroy(body_dyn *dyn);

/* Angular velocity and acceleration of every body, velocity and acceleration of its origin
 * and mass centre, for speeds qd and accelerations qdd (ncoord each; dependent coordinates
 * of couplers are overwritten from their independent ones through the coupler function's
 * first and second derivatives). Coordinate-dependent joint axes (SimmSpline knee
 * translations) enter through f' and f'' of their functions. kin must hold
 * body_kinematics of the same q. Allocates nothing. HEXI_EINPUT when a value is not finite. */
hexi_status body_dynamics(const body_model *model, const body_kin *kin, const double *qd, const double *qdd,
                            body_dyn *dyn, hexi_error *err);

/* Velocity and acceleration (m/s, m/s^2, ground) of a point fixed in body, at x (ground, m). */
void body_point_motion(const body_dyn *dyn, const body_kin *kin, int body, const double x[3], double v[3],
                         double a[3]);

/* Compression along a body-fixed axis of a force on a joint's child (a solved reaction,
 * body_eq_joint_reaction, or the load a joint transmits): -force . (R_body axis), N; axis is a
 * unit vector in body coordinates (the tibia's long axis y for the knee, whose child is the
 * tibia, and for the ankle, whose parent is the tibia). */
double body_axial_compression(const body_kin *kin, const double force[3], int body, const double axis[3]);

/* ---------------------------------------------------------------- known loads
 *
 * Loads whose values the study knows before the recruitment: force plates (OpenSim's
 * ExternalLoads), and loads fixed to a body (point masses and constant forces: upper-body
 * loads, tools held); cables are the exoskeleton's (body_exo_cable_loads). Each is turned into
 * body_load entries of the frame. */

/* External forces compiled against a model: each force's bodies, and its columns of the data
 * table, copied (the ExternalLoads specification can be freed). */
typedef struct body_external {
  char source[4096];    /* the ExternalLoads xml file, for messages and reports */
  int nforce;           /* external forces */
  char **force_name;    /* (nforce) */
  int *body;            /* applied to, force expressed in, point expressed in; BODY_GROUND for ground (nforce x 3) */
  int *col;             /* data columns of force x y z, point x y z (-1: the body's origin), torque x y z (-1:
                           none) (nforce x 9) */
  int nrow, ncol;       /* the data table: rows and columns */
  double *time;         /* s, strictly increasing (nrow) */
  double *value;        /* N, m, N m as in OpenSim's files (nrow x ncol) */
  hexi_arena *arena;    /* owns everything above */
} body_external;

/* Compile loads against model. HEXI_EINPUT naming the xml file, line and body when the model
 * lacks a body a force names, or a force is applied to the ground. NULL in *out on error. */
hexi_status body_external_create(const body_model *model, const cadin_external_loads *loads, body_external **out,
                                 hexi_error *err);
void body_external_destroy(body_external *ext); /* accepts NULL */
/* The external forces at time t (linear between the data rows, held beyond them) as loads in
 * ground, for the frame's kinematics kin (bodies the columns are expressed in); out has
 * ext->nforce entries. A force without a point acts at its body's origin. Allocates nothing. */
void body_external_at(const body_external *ext, const body_kin *kin, double t, body_load *out);

/* A load fixed to a body: a point mass (gravity and its d'Alembert force m (g - a_p), no moment:
 * a point has no rotational inertia) or a constant force at a point plus a free moment. */
typedef struct body_fixed_load {
  int body;            /* body id (not the ground) */
  int point_mass;      /* 1: a point mass; 0: a force */
  double mass;         /* kg (point mass) */
  double point[3];     /* point of the mass or of application, in the body frame, m */
  double force[3];     /* N (force) */
  double torque[3];    /* free moment, N m (force) */
  int in_ground;       /* force and torque in ground axes (1) or in the body's axes (0) */
} body_fixed_load;

/* The fixed loads of this frame (kin and dyn of the frame) as n body_loads into out. */
void body_fixed_loads_at(const body_model *model, const body_kin *kin, const body_dyn *dyn, int n,
                         const body_fixed_load *load, body_load *out);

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
 *                 body_eq_set_extra; no change to the assembly needed.
 * The sparsity pattern (bodies of every column) is fixed by body_eq_create; body_eq_fill
 * refills numbers. Conditional path points that are inactive leave zeros in the pattern. */

#define BODY_ACTUATOR_STRENGTH 100.0 /* N·m (or N), joint-torque actuators, issue 4 */
#define BODY_RESIDUAL_FORCE 10.0     /* N, pelvis residual forces, METHODS.md */
#define BODY_RESIDUAL_MOMENT 10.0    /* N·m, pelvis residual moments, METHODS.md */

/* Kind of an unknown of the equations (the recruitment solver's: solver_kind has the same values). */
typedef enum body_unknown_kind {
  BODY_UNILATERAL = 0, /* 0 <= f (<= upper strength), costs (f / strength)^p in the recruitment */
  BODY_FREE = 1        /* any sign and no cost: reactions, couplers, net generalized forces */
} body_unknown_kind;

typedef enum body_column_type {
  BODY_COL_MUSCLE = 0,
  BODY_COL_ACTUATOR = 1,
  BODY_COL_RESIDUAL = 2,
  BODY_COL_COUPLER = 3,
  BODY_COL_REACTION = 4,
  BODY_COL_EXTRA = 5
} body_column_type;

/* A column added by later work: a unit action of its unknown on body_a, equal and opposite
 * on body_b (either may be the ground, BODY_GROUND, which has no equations). */
typedef struct body_extra_column {
  const char *name;   /* copied */
  int body_a, body_b; /* body ids; body_b = -1 when the action has no opposite in the model */
  int kind;           /* body_unknown_kind */
  double strength;    /* N (unilateral) */
  double upper;       /* activation bound, INFINITY when none */
} body_extra_column;

typedef struct body_eq_options {
  double actuator_strength; /* default BODY_ACTUATOR_STRENGTH */
  double residual_force;    /* default BODY_RESIDUAL_FORCE; 0: no residual force columns (both 0: none) */
  double residual_moment;   /* default BODY_RESIDUAL_MOMENT */
  int residual_body;        /* body id; -1 (default): the child of the first joint from the ground with mobilities */
  int nextra;               /* extra columns */
  const body_extra_column *extra; /* (nextra) */
  const int *passive;       /* NULL, or per coordinate (ncoord): 1 = no actuator and no net force for it (the
                               exoskeleton's passive joints, body_exo) */
  const int *no_reaction;   /* NULL, or per joint (njoint): 1 = the joint gets no reaction columns (dummy segments
                               and ideal assistance switch the exoskeleton's own joints off, contact/) */
  int net_forces;           /* 0 (default): muscles, actuators, residuals as above. 1: inverse dynamics through
                               the equations: no muscles and no residuals; one free column of unit generalized
                               force per independent unlocked non-passive coordinate (the pelvis's six too),
                               named "<coordinate>_moment" (rotational) or "<coordinate>_force", with the
                               reactions, couplers and extras as usual; solve it with body_eq_net_forces */
} body_eq_options;

body_eq_options body_eq_options_default(void);

/* The mobilities of joint j: its distinct unlocked coordinates into coord (in axis order), their
 * count returned (0 .. 6); the joint's reactions are the 6 - count constrained directions. */
int body_joint_mobilities(const body_model *model, int j, int coord[6]);

typedef struct body_eq {
  const body_model *model; /* not owned; must outlive the equations */
  /* C (m x n) by columns (CSC, as in CSparse): pattern fixed by body_eq_create, values per frame */
  int m;                     /* equations: 6 (nbody - 1) */
  int n;                     /* unknowns (columns) */
  int nnz;                   /* stored entries: 6 per body a column touches */
  int *col_start;            /* entries of column i are [col_start[i], col_start[i+1]) (n + 1) */
  int *row;                  /* row of each entry (nnz) */
  double *val;               /* per frame: coefficient of each entry (nnz) */
  double *d;                 /* per frame: known loads, N or N m per row (m) */
  int *col_kind;             /* body_unknown_kind of each unknown (n) */
  double *col_strength;      /* strength of each unilateral unknown, N or N m; 1 for free ones (n) */
  double *col_upper;         /* upper bound on its activation, INFINITY when none (n) */
  char **col_name;           /* name of each unknown (n) */
  /* the columns' meaning */
  int col_muscle, col_actuator, col_residual, col_coupler, col_reaction, col_extra; /* first column of each group */
  int nmuscle, nactuator, nresidual, nreaction, nextra; /* column counts (couplers: ncoupler); nmuscle is
                                                             0 with net_forces */
  int net_forces;            /* the option it was created with; then the "actuator" columns are the free net
                                generalized forces, one per coordinate (col_sign +1) */
  int residual_body;         /* body of the residuals, -1 when none */
  int *col_type;             /* body_column_type (n) */
  int *col_ref;              /* muscle, coordinate, residual direction 0..5, coupler, joint, or extra id (n) */
  int *col_sign;             /* actuators and residuals: +1 or -1; reactions: index within the joint (n) */
  int *block_body;           /* body of each 6-entry block of C: block k holds entries 6k..6k+5 (nnz / 6) */
  int *joint_nmobile;        /* unlocked coordinates of each joint (njoint) */
  int *joint_mobile;         /* their ids (njoint x 6) */
  double *joint_dual;        /* per frame: wrench (F, M at the child-frame origin) of unit generalized force of each mobile coordinate (njoint x 6 x 6) */
  double *joint_reaction;    /* per frame: reaction wrench basis (njoint x 6 x 6) */
  int *extra_body;           /* body_a, body_b of each extra column (nextra x 2) */
  int warnings;              /* frames where a joint's mobilities were degenerate */
  double *row_work;          /* scratch of body_eq_residual (m) */
  double *net_work;          /* net_forces: dense C (m x n), right-hand side (max(m, n)), LAPACK work (net_lwork) */
  int *net_jpvt;             /* net_forces: column pivots of dgelsy (n) */
  int net_lwork;             /* net_forces: length of the LAPACK work part of net_work */
  hexi_arena *arena;         /* owns every array above */
} body_eq;

/* Compile the equations' structure for model. NULL with err filled when out of memory or an
 * extra column names a body out of range (HEXI_EINPUT). */
body_eq *body_eq_create(const body_model *model, const body_eq_options *opt, hexi_error *err);
void body_eq_destroy(body_eq *eq); /* accepts NULL */
/* Refill C and d for one frame: kin and dyn of the frame (body_kinematics, body_dynamics),
 * known loads. Extra columns are zeroed: set them afterwards. Allocates nothing. */
void body_eq_fill(body_eq *eq, const body_kin *kin, body_dyn *dyn, int nload, const body_load *load);
/* Set extra column k (0-based among the extras) for this frame: a unit value of its unknown
 * puts force (N per unit) at point (ground, m) and moment (N·m per unit) on body_a, and the
 * opposite on body_b; dyn is the frame's (its mass centres are the moment points). Call after
 * body_eq_fill. */
void body_eq_set_extra(body_eq *eq, const body_dyn *dyn, int k, const double force[3], const double point[3],
                         const double moment[3]);
/* The constraint reaction of joint j in a solution f (n) of the equations filled last: the
 * force (N) and moment (N·m, about the joint's child-frame origin) that the parent exerts
 * on the child through the joint's reaction columns, ground axes. Muscles, actuators and
 * couplers are not included: this is the load on the joint's surfaces (with
 * body_axial_compression's sign convention, -force . tibia axis is the compression). */
void body_eq_joint_reaction(const body_eq *eq, const double *f, int joint, double force[3], double moment[3]);
/* Solve equations created with net_forces = 1 (every unknown free): f (n) = the minimum-norm
 * least-squares solution of C f = d (LAPACK dgelsy: complete orthogonal factorisation with
 * column pivoting, rank cut at a relative condition of 1e-12), *residual = ||C f - d||_inf (N
 * or N·m; not zero when the loads cannot be balanced: a coordinate-free direction, e.g. an
 * exoskeleton held by too few attachment directions). tau (ncoord, may be NULL) gets the net
 * generalized force of every coordinate (0 for those without a column). Works in the dense
 * copy of C that body_eq_create allocated: allocates nothing. */
hexi_status body_eq_net_forces(body_eq *eq, double *f, double *tau, double *residual, hexi_error *err);
/* ||C f - d||_inf over all rows for unknowns f (n), N or N·m. */
double body_eq_residual(body_eq *eq, const double *f);
/* The load joint j transmits from its parent to its child in a solution f of the equations
 * filled last (force N, moment N·m about the child-frame origin, ground axes, into W): its
 * reactions plus the generalized forces of its coordinates' actuator (or net-force) columns
 * and of the couplers acting on them. With the net-force equations of a tree this is the
 * joint load of inverse dynamics: everything the child's subtree needs. */
void body_eq_joint_load(const body_eq *eq, const body_kin *kin, const double *f, int joint, double W[6]);
/* Generalized force of coordinate c from the load W its joint transmits: the sum over the
 * joint's axes it drives of d(axis function)/dq times (axis . moment) for rotations or
 * (axis . force) for translations — J^T W, the projection of inverse dynamics
 * (docs/inverse-dynamics.md). */
double body_joint_load_project(const body_model *model, const body_kin *kin, int c, const double W[6]);

/* ================================================================ exoskeleton in the model
 *
 * The exoskeleton specification (cadin_exo) is added to the human specification before it
 * is compiled (body_exo_add), so one compiled model holds human and exoskeleton bodies in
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
 * Placement, every frame (body_exo_place): coordinates of the exoskeleton that the caller
 * does not prescribe (ATTACHED placement: all the unlocked ones) are fitted by damped
 * Gauss–Newton so that every attachment's exoskeleton frame E meets its target T on the
 * constrained directions (least squares: translations in m, rotations in rad weighted by
 * BODY_EXO_FIT_LENGTH_M); misfits that remain (misalignment offsets, more constraints than
 * exoskeleton mobilities) are reported. The first frame starts from a closed-form guess that
 * puts each root segment's first attachment exactly on its target; later frames start from
 * the previous frame.
 * Equilibrium: each constrained direction of an attachment is a free extra column of C f = d
 * named "<attachment>_<tx|ty|tz|rx|ry|rz>": a unit force along T's axis at E's origin (or a
 * unit moment about it) on the exoskeleton body, the opposite on the human body. Cables
 * (body_exo_cable_loads) are known loads: tension T(t) along each straight piece between
 * consecutive cable points, pulling both ends. */

#define BODY_EXO_FIT_LENGTH_M 0.1   /* m: rotation misfit of 1 rad weighs like 0.1 m of translation */
#define BODY_EXO_FIT_TOL 1e-10      /* stop when the weighted step is below this, m */
#define BODY_EXO_FIT_MAX_ITER 50    /* Gauss–Newton iterations per frame */

/* Add exo's segments, root joints, joints and coordinates to the human specification spec,
 * in place, before body_model_compile. HEXI_EINPUT naming exo->source and the part for a
 * name clash. On error spec is unchanged. */
hexi_status body_exo_add(cadin_osim_model *spec, const cadin_exo *exo, hexi_error *err);

/* An exoskeleton compiled against the combined model: ids, attachments and cables, owning
 * all it needs (the exoskeleton and study specifications can be freed). Read-only after
 * body_exo_create; the state of the placement lives in a body_exo_data. */
typedef struct body_exo {
  const body_model *model;   /* not owned; must outlive the exoskeleton */
  int nsegment;
  int *segment_body;         /* body id of each exoskeleton segment (nsegment) */
  int ncoord;
  int *coord;                /* coordinate ids of the exoskeleton's coordinates, roots first (ncoord) */
  int *coord_rot;            /* 1 when coordinate coord[i] is rotational (ncoord) */
  int *fitted;               /* per model coordinate: 1 when body_exo_place may set it (model->ncoord) */
  int nroot;
  int *root_joint;           /* model joint of each root segment (nroot) */
  int *root_attach;          /* first attachment on the root's subtree, -1 none (nroot) */
  int nattach;
  char **attach_name;        /* (nattach) */
  int *attach_exo_body;      /* body of E (nattach) */
  int *attach_human_body;    /* body of H, BODY_GROUND for the ground (nattach) */
  double *attach_E;          /* E in its segment frame: p (3) then R (9) (nattach x 12) */
  double *attach_T;          /* T = H O in the human body frame: p then R (nattach x 12) */
  int *attach_constrain;     /* (nattach x 6) */
  int nextra;                /* free columns of the attachments: sum of constrained directions */
  body_extra_column *extra;  /* for body_eq_options.extra (nextra) */
  int *extra_attach;         /* attachment of each extra column (nextra) */
  int *extra_dir;            /* its direction 0..5 (nextra) */
  /* cables: points one cable after the other */
  int ncable;
  char **cable_name;         /* (ncable) */
  int *cable_point_start;    /* points of cable c: [start[c], start[c+1]) (ncable + 1) */
  int *cable_point_body;     /* body of every point (nload) */
  double *cable_point;       /* every point in its body's frame, m (nload x 3) */
  double *cable_tension;     /* constant tension of each cable, N; NAN when it has a series (ncable) */
  int *cable_sample_start;   /* tension series of cable c: samples [start[c], start[c+1]) (ncable + 1) */
  double *cable_time;        /* sample times, s, increasing within a cable */
  double *cable_force;       /* tensions at those times, N */
  int nload;                 /* body_load entries body_exo_cable_loads writes: one per cable point */
  hexi_arena *arena;         /* owns every array above */
} body_exo;

/* The state of one worker's placements: the coordinates of the last one (later frames start
 * from it) and the Gauss-Newton workspace. Created once per worker; allocation-free after. */
typedef struct body_exo_data body_exo_data;

/* Statistics of one placement. */
typedef struct body_exo_fit {
  int iterations;            /* Gauss–Newton iterations */
  double max_translation_m;  /* largest remaining translation misfit of a constrained direction, m */
  double max_rotation_rad;   /* largest remaining rotation misfit, rad */
  int worst_attach;          /* attachment with the largest weighted misfit, -1 when none */
} body_exo_fit;

/* Resolve exo (the one given to body_exo_add) and its attachments against the compiled
 * model. Errors (HEXI_EINPUT, naming source, the line and the attachment): a frame the
 * exoskeleton lacks, a body the model lacks, an attachment with no constrained direction.
 * NULL in *out on error. */
hexi_status body_exo_create(const body_model *model, const cadin_exo *exo, int nattach,
                            const cadin_exo_attach *attach, const char *source, body_exo **out, hexi_error *err);
void body_exo_destroy(body_exo *x); /* accepts NULL */
/* Placement state for x; NULL when out of memory. Destroy accepts NULL. */
body_exo_data *body_exo_data_create(const body_exo *x);
void body_exo_data_destroy(body_exo_data *data);
/* Forget the previous placement (the next starts from the closed-form guess). */
void body_exo_data_reset(body_exo_data *data);
/* Place the exoskeleton: with the human coordinates (and any prescribed exoskeleton ones)
 * set in q, fit the coordinates marked in x->fitted (skipping those with prescribed[c] = 1;
 * prescribed may be NULL), write them into q and leave kin at body_kinematics of the final
 * q. fit may be NULL. Allocates nothing. HEXI_EINPUT when q is not finite; HEXI_ECOMPUTE
 * when the fit diverges. */
hexi_status body_exo_place(const body_exo *x, body_exo_data *data, const int *prescribed, double *q, body_kin *kin,
                           body_exo_fit *fit, hexi_error *err);
/* Step of the time derivatives of a placement, s (body_exo_place_motion). */
#define BODY_EXO_RATE_STEP_S 1e-3
/* body_exo_place at a moving frame: also the speeds and accelerations of the fitted
 * coordinates (into qd, qdd), as central differences of the placements at q(+h) and q(-h)
 * along the other coordinates' path q(t) = q + t qd + t^2/2 qdd, h = BODY_EXO_RATE_STEP_S:
 * exact to O(h^2) for the derivatives of the placement the fit defines (with misfit left, of
 * the least-squares fit), so the exoskeleton moves with the human as its attachments
 * prescribe. Leaves kin at the kinematics of the final q; fit describes the placement at q. */
hexi_status body_exo_place_motion(const body_exo *x, body_exo_data *data, const int *prescribed, double *q,
                                  double *qd, double *qdd, body_kin *kin, body_exo_fit *fit, hexi_error *err);
/* Fill the attachment columns (extra columns first_extra .. first_extra + nextra - 1 of eq,
 * 0-based among eq's extras) for the frame, after body_eq_fill. */
void body_exo_fill(const body_exo *x, body_eq *eq, const body_kin *kin, const body_dyn *dyn, int first_extra);
/* The cable loads at time t (tension from the constant or the series, linear between
 * samples, held beyond them) into out (x->nload entries) for the frame's kinematics. */
void body_exo_cable_loads(const body_exo *x, const body_kin *kin, double t, body_load *out);
/* Reaction of attachment k in a solution f of eq (filled with body_exo_fill at
 * first_extra): force (N) and moment (N·m, about E's origin) on the exoskeleton body,
 * ground axes; the human body gets the opposite. */
void body_exo_reaction(const body_exo *x, const body_eq *eq, const double *f, int first_extra, int k,
                       double force[3], double moment[3]);

/* ================================================================ motions: filtering and differentiation
 * A motion read by cadin_motion_read, turned into coordinates at analysis frames with their
 * velocities and accelerations (docs/motions.md). */

/* Default low-pass cut-off for coordinates before differentiation, Hz. */
#define BODY_MOTION_LOWPASS_HZ 6.0
/* Order of the Butterworth filter applied in each direction. */
#define BODY_MOTION_FILTER_ORDER 4
/* Time steps that differ from their mean by more than this fraction make the
 * series non-uniform; it is then resampled linearly onto a uniform grid. Files
 * print times with 5-8 digits, so jitter of 1e-6 relative is normal. */
#define BODY_MOTION_UNIFORM_RTOL 1e-3

/* Coordinates at analysis frames, with velocities and accelerations. */
typedef struct body_motion_frames {
  int nframe;     /* number of frames */
  int ncol;       /* columns, as in the motion */
  double *time;   /* frame times, s (nframe) */
  double *q;      /* filtered values (nframe x ncol), unit of the column */
  double *qd;     /* first time derivative (nframe x ncol), unit/s */
  double *qdd;    /* second time derivative (nframe x ncol), unit/s^2 */
  double lowpass_hz;   /* cut-off used, Hz; 0 when not filtered */
  double sample_hz;    /* sampling rate the filter ran at, Hz */
  int resampled;       /* 1 when the file's times were not uniform and were resampled first */
} body_motion_frames;

/* Filter and differentiate a motion, then sample it at nframe given times
 * (strictly increasing, inside [first, last] time of the motion):
 * 1. if the time steps are not uniform (BODY_MOTION_UNIFORM_RTOL), resample
 *    linearly onto nrow uniformly spaced times;
 * 2. when lowpass_hz > 0: zero-lag low-pass, a BODY_MOTION_FILTER_ORDER-order
 *    Butterworth (bilinear transform, pre-warped at the cut-off, two biquads)
 *    run forward and backward (filtfilt), with odd-reflection padding and
 *    steady-state initial conditions at both ends (docs/motions.md);
 *    lowpass_hz = 0: no filtering;
 * 3. velocities and accelerations by second-order central differences on the
 *    uniform grid (second-order one-sided at the ends);
 * 4. values at the frame times by cubic Hermite interpolation (q with qd, qd
 *    with qdd), qdd linearly.
 * Errors (HEXI_EINPUT): cut-off not below the Nyquist frequency, negative,
 * frame times outside the motion or not increasing. out is overwritten; free it
 * with body_motion_frames_free. */
hexi_status body_motion_frames_make(const cadin_motion *motion, const double *frame_time, int nframe,
                                     double lowpass_hz, body_motion_frames *out, hexi_error *err);
void body_motion_frames_free(body_motion_frames *frames); /* accepts NULL and zeroed */

/* Zero-lag low-pass of one uniformly sampled signal x (n samples at sample_hz)
 * into y (n; may equal x), as in step 2 above. Errors: cut-off <= 0 or not below
 * Nyquist, n < 1. Exposed for tests (force plates are used unfiltered, as OpenSim's ID). */
hexi_status body_lowpass_filtfilt(const double *x, int n, double sample_hz, double cutoff_hz, double *y,
                                   hexi_error *err);



/* ================================================================ motions and joints, helpers
 * for the commands that read recorded motions (hexi id, hexi run). */

/* Map every coordinate c of model to its column of motion, col[c] (-1 when absent), and convert
 * the rotational columns (rotational and coupled coordinates) to radians when
 * motion->in_degrees. HEXI_EINPUT naming motion->source and the coordinate when an unlocked,
 * independent coordinate has no column and fixed[c] == 0 (fixed may be NULL: none is fixed
 * otherwise). */
hexi_status body_motion_columns(const body_model *model, cadin_motion *motion, const int *fixed, int *col,
                                  hexi_error *err);
/* Warn once per coordinate whose filtered values in frames (columns col, as from
 * body_motion_columns) leave its range in the model, naming source, the values reached and
 * the range (deg or m). The numbers are still computed: the model may only be less valid there.
 * no_in_degrees: the motion's header had no inDegrees line (read as radians, OpenSim's default);
 * a rotational coordinate beyond 2 pi then gets a hint that the numbers look like degrees. */
void body_motion_warn_ranges(const body_model *model, const body_motion_frames *frames, const int *col,
                               const char *source, int no_in_degrees);

/* The tibia's long axis in its body frame (OpenSim's gait models: body y, along the shank,
 * pointing up), for body_axial_compression. */
#define BODY_TIBIA_AXIS {0.0, 1.0, 0.0}
/* The tibia next to joint j (its child, or else its parent), by OpenSim's body names
 * "tibia*" (gait2392's knees and ankles); -1 when neither body is a tibia. */
int body_joint_tibia(const body_model *model, int joint);


#ifdef __cplusplus
}
#endif
#endif
