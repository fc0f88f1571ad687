/* cad_in.h — everything hexi reads from the outside world: meshes exported from
 * CAD (through assimp), contact-frame CSV files. Converts to SI units on the way
 * in and never later. Produces plain data (core.h types); no physics here.
 */
#ifndef HEXI_CAD_IN_H
#define HEXI_CAD_IN_H

#include "core/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mesh files hexi reads (through assimp), by file extension:
 *   STL .stl (ASCII and binary), OBJ .obj, PLY .ply, OFF .off — no unit in the file;
 *   3MF .3mf — <model unit="..."> (default millimeter); glTF .gltf/.glb — metres;
 *   COLLADA .dae — <asset><unit meter="..."> (default 1 m).
 * Node transforms are applied (COLLADA's up_axis is not: coordinates stay those
 * of the CAD model). See docs/meshes.md. */

/* How to read a mesh file. Zero-initialised means: the format's own unit (mm for
 * STL/OBJ/PLY/OFF, which carry none), all parts merged. New fields go at the end
 * (callers initialise the first two positionally). */
typedef struct cadin_mesh_options {
  const char *unit; /* "mm", "cm", "m" or "in" to override the file's unit; NULL: the format's own */
  const char *part; /* name of the one part to keep (exact, else case-insensitive); NULL: merge all parts (with a note) */
  int refuse_implausible; /* 1: implausible extents (see CADIN_EXTENT_MIN/MAX) are bad input (HEXI_EINPUT) instead of
                           * a warning; for commands that would sample a mis-scaled mesh */
} cadin_mesh_options;

/* A body interface (cuff, strap, seat, shell) measures between these across its
 * largest bounding-box extent; outside, the unit is probably wrong and the loader
 * warns with the unit that would fit. 3 m is more than any part worn on a body
 * (a whole-leg shell is about 1 m); 5 mm is less than any strap or pad. */
#define CADIN_EXTENT_MIN 0.005 /* m */
#define CADIN_EXTENT_MAX 3.0   /* m */
/* Size the suggested unit aims at: a typical cuff or seat, m. */
#define CADIN_EXTENT_TYPICAL 0.25

/* What the loader did with a file, for mesh-info and tests. */
typedef struct cadin_mesh_report {
  char format[16];        /* "STL", "OBJ", "PLY", "OFF", "3MF", "glTF" or "COLLADA" */
  char unit_from[16];     /* where the unit came from: "option", "file" or "default" */
  int npart_file;         /* parts in the file, before --part selects one */
  int ncorner;            /* triangle corners read (3 per triangle), before welding */
  int nrepeated;          /* triangles dropped because a vertex repeats after welding */
  int nzero_area;         /* triangles dropped because their area is numerically zero */
  int nskipped;           /* points and line segments in the file, skipped */
  double extent_max;      /* largest bounding-box extent of the result, m */
  int implausible;        /* 1 when extent_max is outside [CADIN_EXTENT_MIN, CADIN_EXTENT_MAX] (a warning was printed) */
  char suggest_unit[16];  /* when implausible: the --unit that would make it plausible, "" when none does */
} cadin_mesh_report;

/* Metres per unit for "mm", "cm", "m", "in"; returns 0 for an unknown name. */
double cadin_unit_scale(const char *unit);

/* The formats cadin_mesh_load reads, as one line for messages and --help. */
const char *cadin_mesh_formats(void);

/* Read a mesh file into *mesh: metres (converted once, here), node transforms
 * applied, vertices welded by exact position (facet normals do not matter),
 * triangles with a repeated vertex or zero area dropped (with a note), named parts
 * in mesh->part_name / tri_part (or only opt->part), mesh->unit and unit_scale
 * set to the unit the coordinates were read in. opt may be NULL. Warns when the
 * extents are implausible for a body interface (fails when opt->refuse_implausible).
 * Errors (HEXI_EINPUT, message naming the file and part): missing or unreadable
 * file, unknown format, unreadable content, unknown part, no triangles, NaN or
 * infinite coordinates, implausible extents when refused. On failure *mesh is NULL. */
hexi_status cadin_mesh_load(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh, hexi_error *err);

/* cadin_mesh_load that also says what it did in *report (may be NULL). */
hexi_status cadin_mesh_load_report(const char *path, const cadin_mesh_options *opt, hexi_mesh **mesh,
                                   cadin_mesh_report *report, hexi_error *err);

/* Read a frames CSV as written by `hexi frames` (header name,line,node,angle_deg,
 * ox..bz,area_m2 and optionally hx,hy,hz,gap_m; extra columns are ignored) into
 * an initialised set. Errors name the file, line and column. */
hexi_status cadin_frames_read_csv(const char *path, hexi_frameset *set, hexi_error *err);


/* ---------------------------------------------------------------- OpenSim models (.osim) */

/* An OpenSim 4 model as read from its .osim file: a specification (plain data,
 * names as in the file, SI units, line numbers for messages), no physics. It is
 * compiled into an immutable model by solver_model_compile (solver.h), which
 * resolves the names to ids. What is read and what is skipped: docs/models.md. */

#define CADIN_OSIM_NAME 128 /* longest name kept, including the NUL */

/* Functions of one coordinate, as OpenSim's Function classes. */
typedef enum cadin_osim_function_type {
  CADIN_OSIM_CONSTANT = 0,  /* f(x) = value */
  CADIN_OSIM_LINEAR = 1,    /* f(x) = slope x + intercept (LinearFunction coefficients "slope intercept") */
  CADIN_OSIM_SIMMSPLINE = 2,/* OpenSim's SimmSpline: cubic spline of Forsythe, Malcolm and Moler, linear beyond its ends */
  CADIN_OSIM_MULTIPLIER = 3 /* MultiplierFunction: f(x) = scale * inner(x) */
} cadin_osim_function_type;

typedef struct cadin_osim_function cadin_osim_function;
struct cadin_osim_function {
  cadin_osim_function_type type;
  int line;                    /* line of the function element in the file */
  double value;                /* CONSTANT: the value, unit of the driven quantity */
  double slope, intercept;     /* LINEAR: coefficients (unit per unit of x; unit) */
  int npoint;                  /* SIMMSPLINE: number of knots, >= 2, x strictly increasing */
  double *x, *y;               /* SIMMSPLINE: knots and values (npoint) */
  double *b, *c, *d;           /* SIMMSPLINE: FMM coefficients, f = y_k + b_k t + c_k t^2 + d_k t^3, t = x - x_k (npoint) */
  double scale;                /* MULTIPLIER: factor */
  cadin_osim_function *inner;  /* MULTIPLIER: the function multiplied (owned) */
};

/* f(x), f'(x), f''(x) into out[0..2]. Beyond the knots of a SimmSpline the value
 * continues linearly with the end slope (f'' = 0 there), as OpenSim's does. */
void cadin_osim_function_eval(const cadin_osim_function *f, double x, double out[3]);
/* Fit the FMM spline coefficients b, c, d of a SimmSpline from x, y (npoint >= 2).
 * Called by the reader; exposed for tests and for splines built in code. */
void cadin_osim_spline_fit(int npoint, const double *x, const double *y, double *b, double *c, double *d);
/* Deep copy of src into *dst (dst's old content is not freed). HEXI_ECOMPUTE when out of memory. */
hexi_status cadin_osim_function_copy(cadin_osim_function *dst, const cadin_osim_function *src, hexi_error *err);
/* Free what a function owns (not f itself). Accepts NULL. */
void cadin_osim_function_clear(cadin_osim_function *f);

typedef struct cadin_osim_body {
  char name[CADIN_OSIM_NAME];
  int line;              /* line of <Body> */
  double mass;           /* kg */
  double mass_center[3]; /* centre of mass in the body frame, m */
  double inertia[6];     /* about the centre of mass, body axes: Ixx Iyy Izz Ixy Ixz Iyz, kg m^2 (OpenSim's order) */
} cadin_osim_body;

/* A joint's parent or child frame: a body (or "ground") and an offset from it
 * (OpenSim 4 PhysicalOffsetFrame; identity when the joint names the body itself). */
typedef struct cadin_osim_frame {
  char body[CADIN_OSIM_NAME]; /* body name (last part of the socket path), "ground" for the ground */
  double translation[3];      /* origin of the frame in the body, m */
  double orientation[3];      /* body-fixed X-Y-Z Euler angles of the frame in the body, rad */
  int line;                   /* line of the socket naming it */
} cadin_osim_frame;

typedef enum cadin_osim_joint_type {
  CADIN_OSIM_CUSTOM = 0, CADIN_OSIM_WELD, CADIN_OSIM_PIN, CADIN_OSIM_SLIDER, CADIN_OSIM_UNIVERSAL,
  CADIN_OSIM_BALL, CADIN_OSIM_GIMBAL, CADIN_OSIM_PLANAR, CADIN_OSIM_FREE
} cadin_osim_joint_type;

/* One axis of a SpatialTransform: the joint turns about (rotation axes 0..2) or
 * slides along (translation axes 3..5) axis by f(coordinate). Joints other than
 * CustomJoint are written as the equivalent SpatialTransform by the reader. */
typedef struct cadin_osim_axis {
  double axis[3];                    /* direction (as in the file; normalised by the compiler) */
  char coordinate[CADIN_OSIM_NAME];  /* driving coordinate, "" when none (then f is a constant) */
  cadin_osim_function function;      /* rad (rotations) or m (translations) as a function of the coordinate */
} cadin_osim_axis;

typedef struct cadin_osim_joint {
  char name[CADIN_OSIM_NAME];
  char type_name[32];         /* element name: "CustomJoint", "PinJoint", ... */
  cadin_osim_joint_type type;
  int line;                   /* line of the joint element */
  cadin_osim_frame parent, child;
  cadin_osim_axis axis[6];    /* rotation1..3, translation1..3 */
} cadin_osim_joint;

typedef enum cadin_osim_motion {
  CADIN_OSIM_ROTATIONAL = 0,   /* rad */
  CADIN_OSIM_TRANSLATIONAL = 1,/* m */
  CADIN_OSIM_COUPLED = 2       /* drives both kinds of axis (unit of its value as given) */
} cadin_osim_motion;

typedef struct cadin_osim_coordinate {
  char name[CADIN_OSIM_NAME];
  char joint[CADIN_OSIM_NAME]; /* joint it belongs to */
  int line;
  cadin_osim_motion motion;    /* from <motion_type> if present, else rotational when it turns an axis, translational when it only slides */
  double default_value;        /* rad or m */
  double range[2];             /* min, max; rad or m */
  int locked, clamped;         /* 1 when <locked>/<clamped> is true */
} cadin_osim_coordinate;

/* CoordinateCouplerConstraint: dependent = function(independent). */
typedef struct cadin_osim_coupler {
  char name[CADIN_OSIM_NAME];
  int line;
  char independent[CADIN_OSIM_NAME]; /* the one independent coordinate */
  char dependent[CADIN_OSIM_NAME];
  cadin_osim_function function;
} cadin_osim_coupler;

typedef enum cadin_osim_point_type {
  CADIN_OSIM_POINT = 0,       /* PathPoint: fixed in its body */
  CADIN_OSIM_CONDITIONAL = 1, /* ConditionalPathPoint: in the path only while range[0] <= coordinate <= range[1] */
  CADIN_OSIM_MOVING = 2       /* MovingPathPoint: location[k] = function[k](coordinate[k]) */
} cadin_osim_point_type;

typedef struct cadin_osim_path_point {
  char name[CADIN_OSIM_NAME];
  int line;
  cadin_osim_point_type type;
  char body[CADIN_OSIM_NAME];        /* body it is fixed in */
  double location[3];                /* in the body frame, m (POINT, CONDITIONAL) */
  char coordinate[3][CADIN_OSIM_NAME];/* CONDITIONAL: [0] the coordinate; MOVING: the coordinate of x, y, z */
  double range[2];                   /* CONDITIONAL: active range of the coordinate, rad or m */
  cadin_osim_function function[3];   /* MOVING: x, y, z location in the body, m, of their coordinates */
} cadin_osim_path_point;

typedef enum cadin_osim_muscle_type { CADIN_OSIM_THELEN2003 = 0, CADIN_OSIM_MILLARD2012 = 1 } cadin_osim_muscle_type;

typedef struct cadin_osim_muscle {
  char name[CADIN_OSIM_NAME];
  int line;
  cadin_osim_muscle_type type;
  double max_isometric_force;       /* N */
  double optimal_fiber_length;      /* m */
  double tendon_slack_length;       /* m */
  double pennation_angle_at_optimal;/* rad */
  int npoint;
  cadin_osim_path_point *point;     /* GeometryPath points, origin first (npoint) */
} cadin_osim_muscle;

typedef struct cadin_osim_model {
  char source[4096];           /* file read */
  char name[CADIN_OSIM_NAME];  /* <Model name> */
  double gravity[3];           /* m/s^2 in ground */
  int nbody;        cadin_osim_body *body;             /* bodies, ground excluded (nbody) */
  int njoint;       cadin_osim_joint *joint;           /* (njoint) */
  int ncoordinate;  cadin_osim_coordinate *coordinate; /* in file order (ncoordinate) */
  int ncoupler;     cadin_osim_coupler *coupler;       /* (ncoupler) */
  int nmuscle;      cadin_osim_muscle *muscle;         /* (nmuscle) */
  int nskipped;                /* elements skipped because they do not affect mechanics */
} cadin_osim_model;

/* Read an OpenSim 4 .osim file into a newly allocated *model. Errors (HEXI_EINPUT,
 * message "FILE:LINE: ..."): unreadable or malformed XML, an element that affects
 * mechanics but is not supported (named), a function type not supported, a missing
 * or non-numeric property, units other than metres and newtons. On failure *model is NULL. */
hexi_status cadin_osim_read(const char *path, cadin_osim_model **model, hexi_error *err);
/* The same from XML text in memory; name stands for the file in messages. */
hexi_status cadin_osim_read_memory(const char *text, size_t len, const char *name, cadin_osim_model **model,
                                   hexi_error *err);
/* Free a model and everything it owns. Accepts NULL. */
void cadin_osim_free(cadin_osim_model *model);
/* Sum of body masses, kg. */
double cadin_osim_total_mass(const cadin_osim_model *model);

#ifdef __cplusplus
}
#endif
#endif
