/* cad_in.h — everything hexi reads from the outside world: meshes exported from
 * CAD (through assimp), contact-frame CSV files, motions and external loads
 * (OpenSim .mot/.sto, ExternalLoads .xml), exoskeleton descriptions (URDF,
 * AnyExp4SOLIDWORKS .any, YAML). Converts to SI units on the way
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
 * file, unknown format, unreadable content, a face's vertex index out of range,
 * unknown part, no triangles, NaN or infinite coordinates, implausible extents when
 * refused; the mesh library crashing, aborting, or running past the time or memory
 * limit on the file. assimp runs in a child process (fork) with those limits
 * (HEXI_MESH_TIMEOUT_S, default 20 s; HEXI_MESH_MEMORY_MB, default 4096), which hands
 * back the same mesh and messages as reading here would; HEXI_MESH_IN_PROCESS=1 reads
 * in this process, for trusted files and debugging (docs/meshes.md, "Malformed files
 * and limits"). On failure *mesh is NULL. */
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
 * compiled into an immutable model by body_model_compile (body/body.h), which
 * resolves the names to ids. What is read and what is skipped: docs/model.md. */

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
  double scale;                /* MULTIPLIER: factor */
  cadin_osim_function *inner;  /* MULTIPLIER: the function multiplied (owned) */
};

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

/* ================================================================ motions
 * OpenSim motion and storage files (.mot/.sto): a header ending with the line
 * `endheader` (keys inDegrees=yes|no, nRows, nColumns, version are read; other
 * lines ignored), then a line of column names (tab or whitespace separated) with
 * a `time` column, then rows of numbers. Read as a specification: names and numbers,
 * times in s, values as in the file. See docs/motions.md. */

#define CADIN_LABEL_MAX 128 /* longest name (segment, joint, force, frame) + 1 */

/* A time series read from a .mot/.sto file. */
typedef struct cadin_motion {
  char source[4096];   /* file it came from */
  int in_degrees;      /* 1 when the header said inDegrees=yes: rotational columns are in degrees.
                          The reader cannot know which columns are rotational (the model does):
                          the caller converts with cadin_motion_to_radians. 0 for inDegrees=no
                          or when the key is absent (OpenSim's default is no). */
  int in_degrees_given; /* 1 when the header has an inDegrees line at all */
  int version;         /* header `version` key, 0 when absent */
  int nrow;            /* number of rows (>= 2) */
  int ncol;            /* number of data columns, time excluded */
  char **col_name;     /* column names (ncol), e.g. OpenSim coordinate names */
  double *time;        /* time of each row, s, strictly increasing (nrow) */
  double *value;       /* values, row-major (nrow x ncol): degrees or radians for rotational
                          coordinates (see in_degrees), m for translations, N, N·m in load files */
} cadin_motion;

/* Read a .mot/.sto file. Errors (HEXI_EINPUT, message naming the file and line):
 * missing file, no `endheader`, no `time` column (normally the first), a
 * column name used twice, a row
 * with the wrong number of columns, a value that is not a finite number (NaN,
 * inf), time not strictly increasing, fewer than 2 rows. nRows/nColumns keys
 * that disagree with the data give a warning. On failure *motion is NULL. */
hexi_status cadin_motion_read(const char *path, cadin_motion **motion, hexi_error *err);
void cadin_motion_free(cadin_motion *motion); /* accepts NULL */
/* Column index of name (exact match), -1 when absent. */
int cadin_motion_column(const cadin_motion *motion, const char *name);
/* Column of each of the nname names (col[i], nname entries), for a caller that
 * knows which coordinates it needs (the model's unlocked coordinates, say).
 * HEXI_EINPUT naming the file and the first missing name otherwise. */
hexi_status cadin_motion_columns(const cadin_motion *motion, int nname, const char *const *name, int *col,
                                 hexi_error *err);
/* When motion->in_degrees, multiply every column c with rotational[c] != 0 by
 * pi/180 and clear in_degrees; otherwise do nothing. rotational has ncol entries. */
void cadin_motion_to_radians(cadin_motion *motion, const int *rotational);

/* ================================================================ external loads
 * OpenSim ExternalLoads .xml: ExternalForce elements that map columns of a
 * force-plate .mot (named in <datafile>, relative to the xml) to bodies. */

/* One external force. Columns are resolved from the identifiers: identifier + "x",
 * "y", "z" (ground_force_v -> ground_force_vx, ground_force_vy, ground_force_vz). */
typedef struct cadin_external_force {
  char name[CADIN_LABEL_MAX];                    /* ExternalForce name attribute */
  char applied_to_body[CADIN_LABEL_MAX];         /* body the force acts on */
  char force_expressed_in_body[CADIN_LABEL_MAX]; /* frame of the force and torque columns ("ground") */
  char point_expressed_in_body[CADIN_LABEL_MAX]; /* frame of the point columns */
  char force_identifier[CADIN_LABEL_MAX];        /* column prefix of the force, N */
  char point_identifier[CADIN_LABEL_MAX];        /* column prefix of the point, m; "" = body origin */
  char torque_identifier[CADIN_LABEL_MAX];       /* column prefix of the torque, N·m; "" = none */
  char data_source_name[CADIN_LABEL_MAX];        /* as in the file (informative) */
  int col_force[3];   /* data columns of force x, y, z */
  int col_point[3];   /* data columns of the point, -1 when no point_identifier */
  int col_torque[3];  /* data columns of the torque, -1 when no torque_identifier */
  int line;           /* line of the element in the xml, for messages */
} cadin_external_force;

typedef struct cadin_external_loads {
  char source[4096];     /* the xml file */
  char datafile[4096];   /* the force-plate file, resolved against the xml's folder */
  int nforce;            /* enabled ExternalForce elements (disabled ones are skipped with a note) */
  cadin_external_force *force; /* (nforce) */
  cadin_motion *data;    /* the force-plate table: N, m, N·m as in OpenSim's files (in_degrees ignored) */
  double lowpass_hz;     /* <lowpass_cutoff_frequency_for_load_kinematics>, Hz; -1 when absent or off */
} cadin_external_loads;

/* Read an ExternalLoads xml and its data file. Errors (HEXI_EINPUT, naming the
 * file and line): not XML, no <ExternalLoads>, no or missing datafile, an
 * ExternalForce without applied_to_body or force_identifier, identifier columns
 * missing from the data file (named), errors of cadin_motion_read. */
hexi_status cadin_external_loads_read(const char *xml_path, cadin_external_loads **loads, hexi_error *err);
void cadin_external_loads_free(cadin_external_loads *loads); /* accepts NULL */
/* Check that every body a force names (applied_to_body, and the expressed-in
 * bodies other than "ground") is among the nbody names: HEXI_EINPUT naming the
 * xml file, line, force and body otherwise. */
hexi_status cadin_external_loads_check_bodies(const cadin_external_loads *loads, int nbody,
                                              const char *const *body_name, hexi_error *err);

/* ================================================================ exoskeleton
 * Exoskeleton descriptions exported from CAD, as a specification: segments
 * (rigid bodies) with mass properties and meshes, joints, named frames and
 * assistive cables, all in SI units (m, kg, kg·m^2, rad, N). Three readers fill
 * the same struct: URDF, AnyExp4SOLIDWORKS .any, and hexi's YAML
 * (docs/exoskeleton.md). Poses are (p, R): a point x given in the child frame is
 * p + R x in the parent frame; R is 3x3 row-major. */

/* A pose: position p (m) and rotation R (3x3 row-major, proper orthonormal). */
typedef struct cadin_pose {
  double p[3];
  double R[9];
} cadin_pose;

/* A mesh attached to a segment. */
typedef struct cadin_exo_mesh {
  char file[4096];    /* resolved path (the file exists) */
  char unit[16];      /* unit of the file's coordinates for cadin_mesh_load ("m", "mm", ...); "" = the format's own (YAML without unit) */
  double scale[3];    /* then multiply x, y, z by these (URDF scale, AnyExp ScaleXYZ) */
  cadin_pose pose;    /* mesh coordinates -> segment frame */
  int collision;      /* 1 for a URDF <collision> mesh, 0 for visual (and other formats) */
} cadin_exo_mesh;

typedef struct cadin_exo_segment {
  char name[CADIN_LABEL_MAX];
  double mass;        /* kg, > 0 */
  double com[3];      /* mass centre in the segment frame, m */
  double inertia[9];  /* inertia about the mass centre in segment-frame axes, kg·m^2 (3x3 row-major,
                         symmetric positive definite; products of inertia with the sign of the
                         tensor: I_xy = -sum m x y) */
  int has_pose0;      /* 1 when pose0 is given by the file (AnyExp r0/Axes0, YAML pose) */
  cadin_pose pose0;   /* initial pose in the exoskeleton's model frame (identity when not given) */
  int nmesh;
  cadin_exo_mesh *mesh; /* (nmesh) */
  int line;           /* line in the source file, for messages */
} cadin_exo_segment;

typedef enum cadin_joint_type {
  CADIN_JOINT_FIXED,
  CADIN_JOINT_REVOLUTE,   /* limited rotation about axis, rad */
  CADIN_JOINT_CONTINUOUS, /* unlimited rotation about axis (URDF) */
  CADIN_JOINT_PRISMATIC   /* translation along axis, m */
} cadin_joint_type;

typedef struct cadin_exo_joint {
  char name[CADIN_LABEL_MAX];
  cadin_joint_type type;
  char parent[CADIN_LABEL_MAX]; /* parent segment name */
  char child[CADIN_LABEL_MAX];  /* child segment name */
  int parent_id, child_id;     /* indices into segment (resolved by the reader) */
  cadin_pose origin;   /* child frame in the parent frame at value 0 */
  double axis[3];      /* unit axis in the child (joint) frame; (1,0,0) for fixed */
  int has_limits;      /* 1 when lower/upper are given */
  double lower, upper; /* limits, rad (revolute) or m (prismatic) */
  double effort;       /* URDF effort limit, N·m or N; 0 when not given */
  double velocity;     /* URDF velocity limit, rad/s or m/s; 0 when not given */
  int locked;          /* 1: the joint stays at value during a motion (adjustment rails) */
  double value;        /* the locked (or initial) value, rad or m */
  int line;
} cadin_exo_joint;

/* A named frame on a segment (AnyRefNode, YAML frame): where the exoskeleton is
 * tied to the human, or where loads act. */
typedef struct cadin_exo_frame {
  char name[CADIN_LABEL_MAX];   /* AnyExp: "<segment>.<node>" */
  char segment[CADIN_LABEL_MAX];
  int segment_id;
  cadin_pose pose;             /* frame in the segment frame */
  int line;
} cadin_exo_frame;

/* An assistive cable from a point on one segment through via points to a point
 * on another, pulling with a known tension. */
typedef struct cadin_exo_cable {
  char name[CADIN_LABEL_MAX];
  int npoint;                  /* points, origin first, insertion last (>= 2) */
  char (*point_segment)[CADIN_LABEL_MAX]; /* segment of each point (npoint) */
  int *point_segment_id;       /* (npoint) */
  double *point;               /* point in its segment's frame, m (npoint x 3) */
  int nsample;                 /* 0: constant tension; else samples of a time series */
  double tension;              /* constant tension, N (when nsample == 0) */
  double *time;                /* s, strictly increasing (nsample) */
  double *force;               /* tension, N, >= 0 (nsample) */
  char tension_file[4096];     /* CSV the series came from, "" for a constant */
  int line;
} cadin_exo_cable;

typedef struct cadin_exo {
  char source[4096];  /* file it came from */
  char format[16];    /* "URDF", "AnyExp", "YAML" */
  char name[CADIN_LABEL_MAX];
  int nsegment; cadin_exo_segment *segment; /* (nsegment) */
  int njoint;   cadin_exo_joint *joint;     /* (njoint) */
  int nframe;   cadin_exo_frame *frame;     /* (nframe) */
  int ncable;   cadin_exo_cable *cable;     /* (ncable) */
} cadin_exo;

/* Relative tolerance for an inertia to count as positive definite: its smallest
 * eigenvalue must exceed this times its largest. */
#define CADIN_INERTIA_RTOL 1e-12

/* Read an exoskeleton description; the reader is chosen by extension (.urdf,
 * .any, .yaml/.yml). Each checks what cadin_exo_validate checks. Errors
 * (HEXI_EINPUT, naming the file, line where known, and the part): see the
 * format readers. On failure *exo is NULL. */
hexi_status cadin_exo_read(const char *path, cadin_exo **exo, hexi_error *err);
/* URDF (libxml2): links with <inertial> (origin xyz rpy, mass, inertia ixx..izz),
 * <visual>/<collision> meshes (filename: package://, file:// or relative to the
 * URDF; scale), joints fixed/revolute/continuous/prismatic with origin, axis,
 * limit, parent, child. package://PKG/... resolves to an ancestor folder of the
 * URDF named PKG, or a folder PKG next to an ancestor, or PKG in a folder of
 * $ROS_PACKAGE_PATH. Errors: a missing mesh file (naming link and file), unknown
 * or unsupported joint type, dangling parent/child, non-positive mass, inertia
 * not positive definite (naming the link). */
hexi_status cadin_exo_read_urdf(const char *path, cadin_exo **exo, hexi_error *err);
/* AnyExp4SOLIDWORKS .any output, the subset: AnySeg (r0, Axes0, Mass, Jii, Jij,
 * sCoM, JaboutCoMOnOff), AnyRefNode (sRel, ARel; nested), AnyDrawSTL (FileName
 * relative to the .any, ScaleXYZ); other objects (joints, drivers, folders'
 * other members) are skipped. Metres and kg. Errors: a field above that is not
 * numbers (references, functions), wrong vector sizes, Axes0/ARel that are not
 * rotations, unclosed braces or strings, a missing STL file; with the line. */
hexi_status cadin_exo_read_any(const char *path, cadin_exo **exo, hexi_error *err);
/* hexi's YAML exoskeleton description (libfyaml), schema in docs/exoskeleton.md. */
hexi_status cadin_exo_read_yaml(const char *path, cadin_exo **exo, hexi_error *err);
void cadin_exo_free(cadin_exo *exo); /* accepts NULL */
/* Resolve joint parent/child, frame and cable segment names to ids and check:
 * unique segment, joint and frame names, mass > 0, inertia symmetric positive
 * definite, joints' parent and child exist and differ, no segment is the child
 * of two joints (a tree), revolute/prismatic axes non-zero
 * (normalised here), limits lower <= upper, locked values inside the limits,
 * cables with >= 2 points whose ends lie on different segments and tensions
 * >= 0. Messages name exo->source, the part and its line. */
hexi_status cadin_exo_validate(cadin_exo *exo, hexi_error *err);
/* Segment index by name, -1 when absent. */
int cadin_exo_segment_find(const cadin_exo *exo, const char *name);
/* Read a cable tension CSV: header "time,force" (s, N), then rows; time strictly
 * increasing, force finite and >= 0, >= 2 rows. *time and *force are malloc'd
 * (caller frees). Errors name the file and line. */
hexi_status cadin_tension_csv_read(const char *path, int *nsample, double **time, double **force, hexi_error *err);

/* ================================================================ study
 * A study file (YAML, libfyaml; docs/study.md): which human model and subject, the
 * posture or the motion, external and upper-body loads, the exoskeleton and how it is
 * placed on the human, and the recruitment settings. Read as a specification: names
 * and numbers, lengths in m. Values whose unit depends on the model (a coordinate is
 * rotational or translational, which only the model knows) are kept in both readings,
 * value_rad (the file's number read as degrees) and value_m (read in the study's
 * length_unit), and the consumer picks one. Paths are resolved against the study
 * file's folder. */

/* A value for a named coordinate (posture) or exoskeleton joint. */
typedef struct cadin_study_value {
  char name[CADIN_LABEL_MAX];
  double value_rad;  /* the file's number as degrees, converted to rad */
  double value_m;    /* the file's number in length_unit, converted to m */
  int line;
} cadin_study_value;

typedef enum cadin_study_load_type {
  CADIN_LOAD_POINT_MASS = 0, /* a mass fixed to a body at a point: gravity and its inertia, m (g - a) */
  CADIN_LOAD_FORCE = 1       /* a force at a point plus a free moment, constant over the frames */
} cadin_study_load_type;

/* A known load on a human body (upper-body loads on the torso: a tool held, a backpack,
 * arms the model lacks). */
typedef struct cadin_study_load {
  char name[CADIN_LABEL_MAX];
  char body[CADIN_LABEL_MAX]; /* body of the model it acts on */
  cadin_study_load_type type;
  double mass;                /* kg, > 0 (point mass) */
  double point[3];            /* point of application / of the mass, in the body frame, m */
  double force[3];            /* N (force) */
  double torque[3];           /* free moment, N·m (force) */
  int in_ground;              /* 1: force and torque in ground axes (default); 0: in body axes */
  int line;
} cadin_study_load;

/* An attachment: a kinematic constraint between an exoskeleton frame E (cadin_exo_frame)
 * and a frame H fixed in a human body (or the ground), on chosen directions. With a
 * misalignment offset O the constraint holds E at T = H O (pose composition: T in the
 * body frame is H.p + H.R O.p, H.R O.R). Directions are along T's axes: translations of
 * E's origin x, y, z, then small rotations about x, y, z. */
typedef struct cadin_exo_attach {
  char name[CADIN_LABEL_MAX];  /* as given, or "<frame>_to_<body>" */
  char frame[CADIN_LABEL_MAX]; /* exoskeleton frame name */
  char body[CADIN_LABEL_MAX];  /* human body name or "ground" */
  cadin_pose pose;             /* H in the body frame, m */
  cadin_pose offset;           /* O: misalignment of E from H; identity when aligned */
  int constrain[6];            /* 1 per constrained direction tx, ty, tz, rx, ry, rz; all 1: weld */
  int line;
} cadin_exo_attach;

typedef enum cadin_exo_placement {
  CADIN_EXO_ATTACHED = 0,   /* exoskeleton coordinates fitted to the attachments every frame */
  CADIN_EXO_PRESCRIBED = 1  /* exoskeleton coordinates from its own motion file; attachments only carry loads */
} cadin_exo_placement;

/* ---------------------------------------------------------------- contact (docs/contact.md)
 * The interfaces between exoskeleton and human, the ground zones and the interface models
 * (variants) a study runs. Unset numbers are NAN, unset ints -1, unset strings "": the study
 * applies the defaults (contact/contact.h). Lengths in m, angles in rad, speeds in m/s,
 * forces in N, pressures in Pa. */

typedef enum cadin_interface_kind {
  CADIN_INTERFACE_CUFF = 0,  /* wraps a limb: frames on lines about the cuff axis */
  CADIN_INTERFACE_SEAT = 1,  /* a seat under the thigh: a grid of rows (front -> rear) x columns */
  CADIN_INTERFACE_STRAP = 2, /* a strap over a limb (foot strap): sampled as a cuff */
  CADIN_INTERFACE_PLANE = 3  /* a plane of the segment (or the ground) with nodes given on the body */
} cadin_interface_kind;

typedef enum cadin_ramp {
  CADIN_RAMP_UNSET = -1,
  CADIN_RAMP_LINEAR = 0, /* strength factor falls linearly from 1 at the ramp start to 0 at the limit */
  CADIN_RAMP_COSINE = 1  /* falls as (1 + cos(pi s)) / 2, s from 0 at the ramp start to 1 at the limit */
} cadin_ramp;

/* The detection window on the signed gap g along n (node minus frame origin, m; negative: the
 * limb presses into the surface): full strength for -below*ramp_from <= g <= above*ramp_from,
 * ramping to 0 at g = -below and g = above. */
typedef struct cadin_detection {
  double below_m;   /* > 0, m; NAN unset */
  double above_m;   /* > 0, m; NAN unset */
  double ramp_from; /* fraction of the limit where the ramp starts, in [0, 1); NAN unset */
  int ramp;         /* cadin_ramp */
  int line;
} cadin_detection;

/* The sliding-speed factor: full strength below limit*ramp_from, 0 at the limit (m/s). */
typedef struct cadin_speed {
  double limit_mps; /* > 0, m/s; NAN unset */
  double ramp_from; /* in [0, 1); NAN unset */
  int ramp;         /* cadin_ramp */
  int line;
} cadin_speed;

typedef enum cadin_strength_kind {
  CADIN_STRENGTH_UNSET = -1,
  CADIN_STRENGTH_CONSTANT = 0,   /* every node s0 */
  CADIN_STRENGTH_GRADIENT = 1,   /* seat rows i = 1..rows from the rear: s0 (c1 + (i - 1)(c2 - c1)/(rows - 1)) (eq. 16) */
  CADIN_STRENGTH_BW_FRACTION = 2 /* every node bw_fraction x body weight */
} cadin_strength_kind;

/* Nominal strength of an interface's nodes (N per element). */
typedef struct cadin_strength {
  int kind;            /* cadin_strength_kind */
  double s0_n;         /* N (constant, gradient), > 0 */
  double c1, c2;       /* gradient factors, >= 0 (the reader stores 1 for one the file leaves out) */
  double bw_fraction;  /* > 0 */
  int line;
} cadin_strength;

/* A pressure-mat export: a CSV grid of pressures that switches a seat's frames on (cell above
 * threshold) or off (strength 0). Cell (r, c) of the file (r from its first data row, c from
 * its first column) is the seat frame R<r>_C<c> (rows from the front), or the mirrored one when
 * flip_rows / flip_columns. */
typedef struct cadin_pressure_map {
  char file[4096];        /* "" = none */
  double threshold_pa;    /* cells with pressure > threshold are in contact, Pa (the file's threshold times unit_pa);
                             NAN unset (0) */
  double unit_pa;         /* Pa per unit of the file's numbers (unit: Pa, kPa, mmHg, N/cm2, psi; cadin_pressure_unit),
                             resolved by the reader: 1000 (kPa) when the map gives no unit; NAN only without a map */
  int flip_rows;          /* 1: the file's first row is the seat's rear row */
  int flip_columns;       /* 1: the file's first column is the seat's last column */
  int line;
} cadin_pressure_map;

/* A pressure-mat grid as read (cadin_pressure_map_read): rows x cols numbers in Pa. */
typedef struct cadin_pressure_grid {
  char source[4096];
  int rows, cols;
  double *pa;             /* row-major (rows x cols), Pa */
} cadin_pressure_grid;

/* Nodes on a human body given directly (plane interfaces, ground zones): count points evenly
 * from `from` to `to` (a line), or a rows x cols grid over the box heel..toe of the given
 * width (ground zones: 5 x 5 under a foot), or an explicit list; in the body's frame, m. */
typedef struct cadin_node_set {
  int has_line;              /* line: from, to, count */
  double from[3], to[3];
  int count;
  int has_box;               /* box: heel, toe, width, rows, cols (the box is in the plane through heel and toe
                                perpendicular to `up`; the reader fills in rows = cols = 5 and up = (0, 1, 0) when
                                the file leaves them out) */
  double heel[3], toe[3], width_m, up[3];
  int rows, cols;
  int npoint;                /* explicit points (npoint x 3), m */
  double *point;
  int line;
} cadin_node_set;

/* One interface between an exoskeleton segment (or the ground) and a human body. */
typedef struct cadin_interface {
  char name[CADIN_LABEL_MAX];
  cadin_interface_kind kind;
  char segment[CADIN_LABEL_MAX]; /* exoskeleton segment carrying the surface, or "ground" */
  char body[CADIN_LABEL_MAX];    /* human body the nodes are on */
  /* the surface: a mesh in the segment's frame sampled with hexi frames' options, or a frames CSV of
   * hexi frames (in the segment's frame), or (plane) a plane of the segment */
  char mesh[4096];
  char mesh_unit[16];            /* "" = the format's own (STL: mm) */
  cadin_pose mesh_pose;          /* mesh coordinates -> segment frame (identity by default) */
  char frames_file[4096];
  cadin_pose plane;              /* plane: origin and axes in the segment frame: x = n (into the body), y = t, z = b */
  /* the limb the nodes are on: a mesh in the body's frame, a cone, or none (nodes at the frame origins) */
  char limb_mesh[4096];
  char limb_unit[16];
  cadin_pose limb_pose;          /* limb mesh coordinates -> body frame (or segment frame, limb_in_segment) */
  int limb_in_segment;           /* 1 (limb: {frame: segment}): the limb mesh or cone is given in the segment's frame
                                    at the reference pose (the first time frame), as when cuff and limb come from one
                                    CAD assembly; 0 (default): in the body's frame */
  int has_limb_cone;
  double cone_proximal[3], cone_distal[3]; /* in the body's frame, m */
  double cone_radius_proximal, cone_radius_distal, cone_aspect;
  cadin_node_set nodes;          /* plane: the nodes on the body */
  /* sampling (as hexi frames; NAN / 0 unset) */
  double every_deg, from_deg, to_deg, spacing_m, max_gap_m;
  int rows, cols;
  int has_axis; double axis_point[3], axis_dir[3]; /* cuff axis in the segment frame */
  int has_front; double front[3];                  /* 0 deg (cuff) / front (seat) direction, segment frame */
  int has_up; double up[3];                        /* seat: towards the thigh, segment frame */
  /* mechanics */
  double friction;               /* mu > 0; NAN unset */
  cadin_strength strength;
  cadin_detection detection;
  cadin_speed speed;
  cadin_pressure_map pressure_map;
  int line;
} cadin_interface;

/* A ground zone (GRF prediction): nodes on a human body (or an exoskeleton segment) against
 * the floor plane. */
typedef struct cadin_ground_zone {
  char name[CADIN_LABEL_MAX];
  char body[CADIN_LABEL_MAX];    /* human body or exoskeleton segment the nodes are on */
  cadin_node_set nodes;          /* box (25 under a foot) or line (11 under an exoskeleton leg) or points */
  double floor_point[3];         /* a point of the floor, ground, m; NAN unset (origin) */
  double floor_normal[3];        /* floor normal, up, ground; NAN unset (0, 1, 0: OpenSim's y up) */
  double friction;
  cadin_strength strength;
  cadin_detection detection;
  cadin_speed speed;
  int line;
} cadin_ground_zone;

/* How the exoskeleton's load reaches the human in one variant (thesis Table 5). */
typedef enum cadin_kinetics {
  CADIN_KINETICS_UNSET = -1,
  CADIN_KINETICS_CONTACT = 0, /* contact elements at every interface; attachments carry no load */
  CADIN_KINETICS_JOINTS = 1,  /* the attachments' constrained directions carry load, cost-free; no contact */
  CADIN_KINETICS_BOTH = 2     /* contact elements and the attachments' reactions (CMKJDS) */
} cadin_kinetics;

/* One interface model of a study: CM, KJ, DS combinations, IA, or a custom combination. */
typedef struct cadin_variant {
  char name[CADIN_LABEL_MAX];    /* output folder name */
  int kinetics;                  /* cadin_kinetics */
  int placement;                 /* -1: the study's; else cadin_exo_placement */
  int dummy_segments;            /* 1: dummy segments (DS) */
  int ideal;                     /* 1: ideal assistance (IA): no exoskeleton mass, its cable forces and loads
                                    straight on the human */
  int line;
} cadin_variant;

/* Parse a variant shorthand: CM, KJ, CMDS, KJDS, CMKJDS, IA (case-sensitive) into *v (name set).
 * Returns 0, or -1 when name is not one of them. */
int cadin_variant_shorthand(const char *name, cadin_variant *v);

/* An interface or a ground zone with every value unset, for the reader and for callers that build
 * one without a file: strings "", numbers NAN (friction, the strength's, detection's and speed's
 * numbers, sampling angles and lengths, cone, node-set coordinates and width, floor_point,
 * floor_normal), the strength kind and ramps -1, node-set count / rows / cols -1, sampling rows /
 * cols 0, flags 0, poses identity, interface kind CUFF (kind is required in a file), nothing
 * allocated. */
void cadin_interface_init(cadin_interface *f);
void cadin_ground_zone_init(cadin_ground_zone *g);

/* Pa per unit of a pressure-mat export: "Pa" 1, "kPa" 1000, "mmHg" 133.322387415 (conventional),
 * "N/cm2" 1e4, "psi" 6894.757293168; 0 for any other name (case-sensitive). */
double cadin_pressure_unit(const char *unit);
/* The names cadin_pressure_unit knows, as one line for messages. */
const char *cadin_pressure_units(void);

/* Read a pressure-mat CSV (numbers separated by semicolons, tabs, commas or spaces; a leading row
 * label dropped; lines that are not a row of numbers, such as headers, skipped and noted; one block
 * of rows, every row the same length, values finite and >= 0; rules in docs/study.md, "Pressure
 * maps") in unit_pa Pa per number. Errors (HEXI_EINPUT) name the file and line (and column). *grid
 * is freed with cadin_pressure_grid_free; on failure it holds nothing. */
hexi_status cadin_pressure_map_read(const char *path, double unit_pa, cadin_pressure_grid *grid, hexi_error *err);
void cadin_pressure_grid_free(cadin_pressure_grid *grid); /* accepts NULL and zeroed */

/* A named static case of a study (a sitting height, a posture): its own posture values on top of
 * the study's posture, and its own values of locked exoskeleton joints (rails). A study with cases
 * runs one static time frame per case, in order (no motion). */
typedef struct cadin_study_case {
  char name[CADIN_LABEL_MAX];
  int nposture; cadin_study_value *posture;  /* (nposture) */
  int nrail; cadin_study_value *rail;        /* locked exoskeleton joints: value_rad / value_m as for rails */
  int line;
} cadin_study_case;

typedef struct cadin_study {
  char source[4096];          /* the study file */
  char name[CADIN_LABEL_MAX]; /* study name (default: file name without extension) */
  char model[4096];           /* .osim path; "" = the bundled default model */
  int has_subject;            /* 1 when subject: is given (scale the model) */
  double height_m, mass_kg;   /* subject stature m, mass kg */
  double fat_fraction;        /* NAN: from BMI */
  int female;                 /* 0 male (default), 1 female */
  /* kinematics: a static posture (motion == "") or a motion */
  int nposture; cadin_study_value *posture; /* coordinate values; over a motion they fix coordinates it lacks */
  int ncase; cadin_study_case *cases;       /* static cases (cases:), each one time frame; none: one posture */
  int cases_line;
  char motion[4096];          /* .mot/.sto of the human coordinates, "" = static posture */
  char external_loads[4096];  /* ExternalLoads .xml, "" = none */
  double lowpass_hz;          /* coordinate filter cut-off, Hz (NAN: unset, the study applies the default; 0 = none) */
  double t_from, t_to;        /* analysed time window, s (-INFINITY / INFINITY = whole motion) */
  int nload; cadin_study_load *load; /* known loads on human bodies */
  /* exoskeleton */
  char exo_file[4096];        /* "" = no exoskeleton */
  cadin_exo *exo;             /* read with the study (rails applied: those joints locked at their values); NULL when none */
  cadin_exo_placement placement;
  char exo_motion[4096];      /* PRESCRIBED: .mot/.sto whose columns are exoskeleton coordinate names */
  int nattach; cadin_exo_attach *attach; /* (nattach) */
  /* recruitment: unset values ("" or NAN) take the defaults the study applies (docs/study.md) */
  char solver[16];            /* as written ("fast", "ipopt"), "" = unset; parsed by the study */
  char criterion[32];         /* as written ("poly:3", "poly:P", "minmax"), "" = unset; parsed by the study */
  double actuator_strength;   /* N·m, joint-torque actuators, > 0; NAN = unset */
  double residual_force;      /* N, >= 0 (0 with residual_moment 0: none); NAN = unset */
  double residual_moment;     /* N·m, >= 0; NAN = unset */
  char residual_body[CADIN_LABEL_MAX]; /* "" = automatic (the pelvis) */
  int allow_unbalanced;       /* 1 (recruitment: allow_unbalanced: true): a run whose residuals carry more than half
                                 the body weight warns instead of failing */
  /* contact (docs/contact.md): interfaces, ground zones, the variants to run (none given: [CM] when
   * there are interfaces or ground zones, else the study as it is, KJ) */
  int ninterface; cadin_interface *interface;   /* (ninterface) */
  int nground; cadin_ground_zone *ground;       /* (nground) */
  int nvariant; cadin_variant *variant;         /* (nvariant) */
  int friction_normalised;    /* 0 (default, AnyBody's): elements n +/- mu t carry |f| normal and mu|f| shear;
                                 1: unit directions */
  int interfaces_line, ground_line, variants_line;
  /* lines of the file, for messages of later checks against the model (0 when absent) */
  int model_line;             /* model: */
  int motion_line;            /* motion: */
  int exo_line;               /* exoskeleton: */
  int recruitment_line;       /* recruitment: (residual body) */
  int solver_line;            /* recruitment: solver: */
  int criterion_line;         /* recruitment: criterion: */
  double length_scale;        /* metres per length_unit of the file */
} cadin_study;

/* Read a study file and the exoskeleton description it names. Errors (HEXI_EINPUT,
 * "FILE:LINE: ..."): malformed YAML, unknown keys, wrong types, missing required
 * keys, both or neither of posture-only/motion where required, a file it names that
 * does not exist, a rail or attachment naming an exoskeleton joint or frame that the
 * exoskeleton lacks, a rail value outside the joint's limits, a non-positive mass;
 * for the contact keys (docs/study.md, "Interfaces" to "Contact options"): duplicate
 * interface, ground-zone, variant or case names, an interface segment the exoskeleton
 * lacks (or any segment but ground without an exoskeleton), numbers out of range, a
 * surface or node set given two ways or not at all, unknown variant shorthands and
 * pressure units, a pressure map on a non-seat, cases together with a motion.
 * Names of model bodies and coordinates, the solver and the criterion are checked later,
 * against the model and the solver (study/study.h). On failure *study is NULL. */
hexi_status cadin_study_read(const char *path, cadin_study **study, hexi_error *err);
void cadin_study_free(cadin_study *study); /* accepts NULL (frees the exo too) */
/* An empty study specification named after source (a file name or a description for
 * messages): every value unset (strings "", numbers NAN, the time window the whole motion,
 * placement attached), for callers that build a study without a file (hexi id --motion). */
void cadin_study_init(cadin_study *study, const char *source);

#ifdef __cplusplus
}
#endif
#endif
