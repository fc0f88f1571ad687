/* contact.h — the human–exoskeleton interface as contact elements (docs/contact.md; thesis
 * ch. 2.1.4, 3–5; ../shared/docs/METHODS.md).
 *
 * A contact node joins a point fixed in a human body (the node on the limb) to a contact frame
 * fixed in an exoskeleton segment or in the ground (o, n into the limb, t, b = n x t). It carries
 * CONTACT_NELEM unilateral force elements, unit actions along
 *     n,  n + mu t,  n - mu t,  n + mu b,  n - mu b
 * (AnyBody's convention: not normalised, so a friction element carrying f pushes f along n and
 * shears mu f; with friction_normalised each direction is divided by sqrt(1 + mu^2)). Each is one
 * extra column of the equations C f = d (body.h): the force acts on the human body at the node's
 * position, the equal and opposite force on the segment at the same point (moments about each
 * body's mass centre, as every column of C), and it enters the recruitment like a muscle with the
 * node's strength:
 *     strength = nominal x detection(gap) x speed(sliding speed)
 * where gap = (node - o) . n (m; negative: the limb pressed into the surface) and the sliding speed
 * is the tangential part of the node's velocity relative to the segment (m/s). Each factor is 1
 * inside its limit and ramps to 0 at it (linear or smooth cosine), so forces do not jump between
 * time frames. A node outside the window has strength 0: its elements carry nothing.
 *
 * Lifetimes: contact_model is compiled once for a study (frames sampled on the meshes at the
 * reference pose, nodes put into their bodies' frames, strength fields evaluated) and read-only
 * after; contact_data is one worker's per-frame state; contact_fill refills the extra columns of
 * a body_eq every frame without allocating.
 *
 * Units: SI; vectors in ground components unless said otherwise.
 */
#ifndef HEXI_CONTACT_H
#define HEXI_CONTACT_H

#include "core/core.h"
#include "cad_in/cad_in.h"
#include "body/body.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CONTACT_NELEM 5                  /* force elements per node: n, n + mu t, n - mu t, n + mu b, n - mu b */
/* Defaults (AnyBody AMMR 3.x compatible; METHODS.md) of what a study leaves unset. */
#define CONTACT_FRICTION 0.5             /* mu */
#define CONTACT_STRENGTH_N 200.0         /* nominal element strength at an interface, N */
#define CONTACT_GROUND_BW_FRACTION 0.4   /* ground zones: nominal strength = 0.4 x body weight */
#define CONTACT_DETECT_BELOW_M 0.10      /* detection window: from 0.10 m below (penetration) ... */
#define CONTACT_DETECT_ABOVE_M 0.04      /* ... to 0.04 m above the surface */
#define CONTACT_DETECT_RAMP_FROM 0.8     /* the ramp starts at 0.8 of the limit */
#define CONTACT_SPEED_LIMIT_MPS 0.8      /* sliding speed limit, m/s */
#define CONTACT_SPEED_RAMP_FROM 0.15     /* the ramp starts at 0.15 of the limit */
#define CONTACT_COP_MIN_N 10.0           /* a centre of pressure is given only when the normal force exceeds this, N */
#define CONTACT_LOADED_PA 100.0          /* a node with more pressure than this is in contact (contact area), Pa */
#define CONTACT_RESIDUAL_WARN_BW 0.05    /* residual forces above this fraction of body weight: the model did not balance */

/* What an interface of the compiled model is. */
typedef enum contact_kind {
  CONTACT_CUFF = 0,   /* cuff or strap: CoP as angle about the cuff axis and axial position */
  CONTACT_SEAT = 1,   /* seat: CoP along (from the front edge) and across the seat */
  CONTACT_PLANE = 2,  /* a plane of a segment: CoP in the plane's axes */
  CONTACT_GROUND = 3  /* a ground zone: nodes against the floor plane; CoP on the floor */
} contact_kind;

typedef enum contact_ramp_shape {
  CONTACT_RAMP_LINEAR = 0,
  CONTACT_RAMP_COSINE = 1
} contact_ramp_shape;

/* One factor of the strength: 1 for |x| <= start, ramping to 0 at |x| = limit (x >= 0 for speeds;
 * for the gap, below and above have their own limits). */
typedef struct contact_window {
  double below, above;  /* detection: limits below (penetration, > 0) and above the surface, m */
  double ramp_from;     /* the ramp starts at ramp_from x the limit */
  int shape;            /* contact_ramp_shape */
} contact_window;

/* The factor of window w at gap g (detection) or speed v >= 0 (speed: above = the limit). */
double contact_window_factor(const contact_window *w, double x);

/* The compiled interfaces of a study. Interface i owns nodes [iface_node[i], iface_node[i+1]). */
typedef struct contact_model {
  const body_model *model;     /* not owned */
  int ninterface;              /* interfaces, then ground zones */
  char **iface_name;           /* (ninterface) */
  int *iface_kind;             /* contact_kind (ninterface) */
  int *iface_segment;          /* body carrying the contact frames: an exoskeleton segment, BODY_GROUND (ninterface) */
  int *iface_body;             /* human body carrying the nodes (ninterface) */
  int *iface_node;             /* (ninterface + 1) */
  double *iface_friction;      /* mu (ninterface) */
  contact_window *iface_detect;/* (ninterface) */
  contact_window *iface_speed; /* above = the speed limit, m/s (ninterface) */
  /* the interface's reference frame, in the segment's frame (ground for ground zones): origin then
   * axes e1 (normal, into the body), e2 (seat: front -> rear; cuff: the axis proximal -> distal;
   * plane: its y), e3 = e1 x e2 (ninterface x 12: o[3], R[9] with columns e1 e2 e3) */
  double *iface_frame;
  double *iface_front;         /* cuff: the 0 deg direction of its CoP angles: the body's anterior direction (x of
                                  OpenSim's bodies) across the axis at the reference pose, or the sampling's 0 deg
                                  direction when the axis runs along x; unit, segment frame (ninterface x 3) */
  double *iface_lateral;       /* cuff: the lateral direction of the body's side ("_r": +z, "_l": -z of the
                                  body), body frame; zero when the side is not known (ninterface x 3) */
  double *iface_area;          /* sum of the node areas, m^2; NAN when the nodes have none (ninterface) */
  int *iface_rows, *iface_cols;/* seat grid (0 otherwise) (ninterface) */
  /* nodes */
  int nnode;
  char **node_name;            /* the contact frame's name (nnode) */
  int *node_iface;             /* (nnode) */
  int *node_row, *node_col;    /* seat row/column, cuff line/node; -1 for nodes without (nnode) */
  double *node_h;              /* the node in the human body's frame, m (nnode x 3) */
  double *node_frame;          /* the contact frame in its segment's frame: o, n, t, b (nnode x 12) */
  double *node_area;           /* area the frame stands for, m^2; NAN when not known (nnode) */
  double *node_gap0;           /* gap at the reference pose, m (nnode) */
  double *node_strength;       /* nominal element strength, N (nnode) */
  int friction_normalised;     /* 1: element directions of unit length */
  /* the extra columns of the equations: CONTACT_NELEM per node, node-major */
  int nextra;
  body_extra_column *extra;    /* (nextra) */
  hexi_arena *arena;           /* owns every array above */
} contact_model;

/* Compile the interfaces and ground zones of study spec (spec->interface, spec->ground) against
 * model at the reference pose kin0 (the study's first time frame, the exoskeleton placed):
 *   - cuffs, straps and seats: the mesh (in its segment's frame) sampled as hexi frames samples it
 *     (geom_interface_sample), or the frames file read; the nodes on the limb (mesh or cone, in the
 *     body's frame or the segment's), or at the frame origins without a limb;
 *   - planes and ground zones: the nodes given on the body, the frame the plane (or the floor);
 *   - nominal strengths from the field (constant, row gradient, fraction of body_weight_n, the
 *     pressure-mat mask), windows, friction, with the defaults above for what is unset;
 *   - the extra columns (body_a the human body, body_b the segment or the ground).
 * Errors (HEXI_EINPUT naming spec->source, the interface's line and what to change): a segment or
 * body the model lacks, a pressure map whose grid differs from the seat's, an empty node set, a
 * gradient on an interface without rows. On error *out is NULL. */
hexi_status contact_model_create(const body_model *model, const body_kin *kin0, const cadin_study *spec,
                                 double body_weight_n, contact_model **out, hexi_error *err);
void contact_model_destroy(contact_model *c); /* accepts NULL */

/* One worker's per-frame contact state, filled by contact_fill. */
typedef struct contact_data {
  double *p;        /* node position in ground, m (nnode x 3) */
  double *frame;    /* the contact frame in ground: o, n, t, b (nnode x 12) */
  double *gap;      /* signed gap along n, m (nnode) */
  double *speed;    /* sliding speed, m/s (nnode) */
  double *factor;   /* detection x speed factor (nnode) */
  double *dir;      /* element directions in ground (nnode x CONTACT_NELEM x 3) */
  hexi_arena *arena;
} contact_data;

contact_data *contact_data_create(const contact_model *c); /* NULL when out of memory */
void contact_data_destroy(contact_data *d);                /* accepts NULL */

/* Fill the contact columns (extra columns first_extra .. first_extra + c->nextra - 1 of eq) and
 * their strengths (eq->col_strength) for the frame (kin, dyn), after body_eq_fill. Allocates
 * nothing. */
void contact_fill(const contact_model *c, contact_data *d, body_eq *eq, const body_kin *kin, const body_dyn *dyn,
                  int first_extra);

/* What one frame's solution puts through the contact elements. */
typedef struct contact_node_result {
  double force[3];     /* on the human, ground, N */
  double normal;       /* force . n, N */
  double shear;        /* |tangential part|, N */
  double pressure;     /* normal / area, Pa; NAN without area */
  double activation;   /* largest element activation f / strength (0 when strength 0) */
  double gap;          /* signed gap along n, m */
  double speed;        /* sliding speed, m/s */
  double strength;     /* element strength this frame (nominal x windows), N */
} contact_node_result;

typedef struct contact_iface_result {
  double force_local[3];   /* resultant on the human in the interface frame (e1, e2, e3), N */
  double moment_local[3];  /* its moment about the frame's origin, interface axes, N·m */
  double force[3];         /* the same in ground, N */
  double cop[2];           /* seat: along from the front edge, across (m); plane, ground: (e2, e3) coordinates
                              on the plane (m); cuff: angle about the axis from the front (deg), axial position
                              along the axis from the frame origin (m); NAN below CONTACT_COP_MIN_N */
  double cop_ground[3];    /* seat, plane, ground: the CoP point in ground, m; NAN otherwise */
  double half_cop[4][2];   /* cuff: CoP (deg, m) of the anterior, posterior, medial, lateral halves; NAN when the
                              half carries less than CONTACT_COP_MIN_N or the side is unknown (medial, lateral) */
  double half_force[4];    /* cuff: normal force of each half, N */
  double normal;           /* sum of the nodes' normal forces, N */
  double peak_pressure;    /* largest node pressure, Pa; NAN without areas */
  double contact_area;     /* area of the nodes above CONTACT_LOADED_PA, m^2; NAN without areas */
  double max_activation;   /* largest element activation */
  int nloaded;             /* nodes above CONTACT_LOADED_PA (or, without areas, carrying > 0.01 N) */
} contact_iface_result;

/* Results of the frame whose columns contact_fill set (d, eq of that frame) for the solution f
 * (eq->n): per node (nnode) and per interface (ninterface; iface may be NULL). Allocates nothing. */
void contact_results(const contact_model *c, const contact_data *d, const body_eq *eq, const double *f,
                     int first_extra, const body_kin *kin, contact_node_result *node, contact_iface_result *iface);

#ifdef __cplusplus
}
#endif
#endif
