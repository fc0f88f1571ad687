/* geom.h — meshes in memory and what hexi computes on them: acceleration
 * structures for ray casts and point queries, parametric interface shapes, and
 * contact frames on cuffs and seats with their matching nodes on the limb.
 *
 * Units: metres and radians inside; angles that people type (cuff lines) are in
 * degrees and named *_deg. No Embree or CGAL type appears in this header.
 * Lifetimes: a scene is built once per mesh (geom_scene_create), is read-only
 * after that and may be queried from several threads at once.
 */
#ifndef HEXI_GEOM_H
#define HEXI_GEOM_H

#include "core/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ================================================ Ray casting and point queries (Embree) */

/* An Embree scene over one mesh plus per-corner smoothed normals. Opaque. */
typedef struct geom_scene geom_scene;

/* Build the scene for mesh (which must outlive the scene; it is not copied).
 * Smoothed normals are averages of the face normals around a vertex weighted by
 * the faces' corner angles there, taken over faces within GEOM_CREASE_DEG of the
 * face itself, so sharp
 * edges (a cuff's rim) keep their faces' normals; neighbours facing the other
 * way (flipped triangles) are smoothed with turned round. Vertices at the same position
 * are treated as one for smoothing even when the mesh repeats them.
 * Errors: empty mesh, non-finite coordinates (HEXI_EINPUT, naming mesh->source). */
hexi_status geom_scene_create(const hexi_mesh *mesh, geom_scene **scene, hexi_error *err);
/* Free a scene. Accepts NULL. */
void geom_scene_destroy(geom_scene *scene);
/* The mesh the scene was built on. */
const hexi_mesh *geom_scene_mesh(const geom_scene *scene);

/* Dihedral angle above which faces are not smoothed together, deg. */
#define GEOM_CREASE_DEG 40.0

/* Where a ray or point query met the surface. */
typedef struct geom_hit {
  double dist;    /* ray parameter t (the direction is unit), m; point queries: distance */
  int tri;        /* triangle id */
  double u, v;    /* barycentrics: p = (1-u-v) a + u b + v c */
  double p[3];    /* point on the surface, m (recomputed in double precision) */
  double n[3];    /* unit smoothed normal, oriented as the triangle (CCW seen from its front) */
  double n_face[3]; /* unit face normal, same orientation */
} geom_hit;

/* First hit of the ray o + t d, t in (0, tmax], d need not be unit (it is
 * normalised; dist is in metres). Returns 1 and fills hit, or 0 on a miss.
 * Thread-safe. */
int geom_ray_first_hit(const geom_scene *scene, const double o[3], const double d[3], double tmax, geom_hit *hit);

/* Many rays at once on nthread threads (1 or more; output order does not
 * depend on it): ray i is orig[3i..], dir[3i..]; hit_flag[i] = 1 and hits[i]
 * set on a hit, 0 on a miss. */
hexi_status geom_ray_first_hits(const geom_scene *scene, int nray, const double *orig, const double *dir, double tmax,
                                int nthread, geom_hit *hits, int *hit_flag, hexi_error *err);

/* Up to GEOM_PACKET rays in one Embree packet (faster when they are coherent,
 * e.g. neighbouring frames); same results as geom_ray_first_hit ray by ray.
 * orig and dir are (n x 3). Thread-safe. */
#define GEOM_PACKET 16
void geom_ray_packet(const geom_scene *scene, int n, const double *orig, const double *dir, double tmax,
                     geom_hit *hits, int *hit_flag);

/* Closest point of the surface to q within max_dist (INFINITY: anywhere), via
 * rtcPointQuery. Returns 1 and fills hit (dist = |p - q|), 0 when nothing is
 * that close. Thread-safe. */
int geom_closest_point(const geom_scene *scene, const double q[3], double max_dist, geom_hit *hit);

/* Default thread count for sampling (the machine's cores, at most GEOM_MAX_THREADS). */
#define GEOM_MAX_THREADS 16
int geom_default_threads(void);

/* ================================================ Parametric shapes */
/* All shapes are built about the z axis with the proximal end at z = z0 and the
 * distal end at z = z0 - length (a limb hanging from a z-up body), so the axis
 * direction proximal->distal is -z. Triangles are counter-clockwise seen from
 * outside the solid; open surfaces face the axis (cuff) or +z (seat). */

/* Cuff shell: elliptic cylinder (or cone) section. The inner surface has semi-axes
 * radius_x (along x) and radius_y (along y) at the proximal end, scaled by
 * distal_scale at the distal end; the shell spans extent_deg about z, centred on
 * +x; thickness is added outwards along the surface normal (0: one open surface). */
typedef struct geom_cuff_shape {
  double radius_x;     /* inner semi-axis along x, proximal end, m */
  double radius_y;     /* inner semi-axis along y, proximal end, m (= radius_x: circular) */
  double distal_scale; /* distal radii / proximal radii (1: cylinder) */
  double extent_deg;   /* angular extent about the axis, deg, (0, 360] */
  double length;       /* along the axis, m */
  double thickness;    /* wall thickness, m (0: open surface) */
  double z0;           /* z of the proximal end, m */
  int nseg;            /* segments around the extent (>= 3) */
  int nring;           /* segments along the length (>= 1) */
} geom_cuff_shape;

/* Seat: a slab centred on the origin before inclination, length along x (front
 * at +x), width along y. The top (load-bearing) surface is
 *   z = curvature * x^2 / 2 + concavity * (2 y / width)^2
 * (curvature > 0 raises front and rear; concavity > 0 raises the sides); the
 * bottom is thickness below it. The seat is then rotated about y so the front
 * edge rises by inclination_deg. thickness 0: the top surface alone. */
typedef struct geom_seat_shape {
  double length;          /* front to rear, m */
  double width;           /* side to side, m */
  double curvature;       /* curvature along the length, 1/m */
  double concavity;       /* rise of the side edges above the centre line, m */
  double inclination_deg; /* front edge up, deg */
  double thickness;       /* m (0: open top surface) */
  int nlen, nwid;         /* segments along length and width (>= 1) */
} geom_seat_shape;

/* Limb: truncated elliptic cone along an axis. Cross-sections are ellipses with
 * semi-axis r along the reference direction u and aspect * r along w x u, where
 * r goes linearly from radius_proximal at p_proximal to radius_distal at p_distal. */
typedef struct geom_limb_cone {
  double p_proximal[3];   /* centre of the proximal section, m */
  double p_distal[3];     /* centre of the distal section, m */
  double radius_proximal; /* semi-axis along u at p_proximal, m */
  double radius_distal;   /* semi-axis along u at p_distal, m */
  double aspect;          /* (semi-axis along w x u) / (semi-axis along u); 1: circular */
  double u[3];            /* reference direction, perpendicular to the axis (made so) */
} geom_limb_cone;

/* Build the shapes as meshes (caller frees with hexi_mesh_free). Errors: non-
 * positive sizes, extent outside (0, 360], too few segments (HEXI_EINPUT). */
hexi_status geom_shape_cuff(const geom_cuff_shape *shape, hexi_mesh **mesh, hexi_error *err);
hexi_status geom_shape_seat(const geom_seat_shape *shape, hexi_mesh **mesh, hexi_error *err);
/* The limb's lateral surface with flat end caps (closed), nseg around, nring along. */
hexi_status geom_shape_limb(const geom_limb_cone *limb, int nseg, int nring, hexi_mesh **mesh, hexi_error *err);

/* ================================================ Contact frames */

/* A cuff axis: a point on it and the unit direction proximal->distal. */
typedef struct geom_axis {
  double p[3]; /* point on the axis, m */
  double d[3]; /* unit direction, proximal->distal */
} geom_axis;

/* Least-squares fit of the cuff's inner surface by a cylinder that may taper (a
 * cone; cuffs on thighs are conical): an initial axis from the face normals (the
 * axis is the direction most normals are perpendicular to) and a circle fit of
 * the vertices, then Gauss-Newton (LAPACK dgels) on the points where rays from
 * the axis first meet the surface, repeated until the axis settles. The point is
 * the axis point nearest the centroid of those points and radius the fitted
 * radius there. The direction is oriented towards -z (distal for a z-up body),
 * or towards -x/-y when perpendicular to z. rms is the radial residual, m. */
hexi_status geom_fit_axis(const geom_scene *scene, geom_axis *axis, double *radius, double *rms, hexi_error *err);

/* How to sample a cuff. */
typedef struct geom_cuff_options {
  const char *name;    /* interface name, prefix of frame names */
  geom_axis axis;      /* the cuff axis (given or fitted) */
  int has_front;       /* 1: front is the 0 deg direction */
  double front[3];     /* reference direction (projected onto the plane normal to the axis) */
  double every_deg;    /* angle between lines, deg (> 0) */
  double from_deg;     /* first line angle, deg */
  double to_deg;       /* last line angle (inclusive), deg; to - from in (0, 360] */
  double spacing;      /* frame spacing along a line, measured along the axis, m (> 0) */
  int nthread;         /* threads (>= 1) */
} geom_cuff_options;

/* What sampling found (for the summary and for warnings). */
typedef struct geom_sample_stats {
  int nline;            /* cuff lines tried (seat: rows) */
  int nline_skipped;    /* cuff lines whose rays all missed */
  int nmissed;          /* single frames dropped: ray missed inside a line, or outside the seat */
  double ref[3];        /* cuff: the 0 deg direction used */
  double area;          /* sum of frame areas, m^2 */
} geom_sample_stats;

/* Sample a cuff: lines every every_deg from from_deg to to_deg about the axis
 * (0 deg = front, else the middle of the cuff's largest angular opening, else
 * +x projected), frames every spacing along each line starting spacing/2 in from
 * the proximal edge; origin where the ray from the axis first meets the surface,
 * n towards the axis, t = axis direction projected on the tangent plane, b = n x t,
 * area = the patch between the midlines to the neighbouring frames (clipped at
 * the cuff's edges and at from/to). Appends to set (frames in line order).
 * Errors: no ray meets the surface; the axis outside the cuff (HEXI_EINPUT). */
hexi_status geom_cuff_frames(const geom_scene *scene, const geom_cuff_options *opt, hexi_frameset *set,
                             geom_sample_stats *stats, hexi_error *err);

/* How to sample a seat. */
typedef struct geom_seat_options {
  const char *name;    /* interface name */
  double up[3];        /* towards the thigh; rays are cast along -up */
  double front[3];     /* seat front (towards the knees); rows run front->rear */
  int rows, cols;      /* grid size; 0,0: from the cell size */
  double cell_w, cell_l; /* cell width (across) and length (along), m; 0: grid spread over the seat's extent */
  double max_tilt_deg; /* surfaces tilted more than this from up are not load-bearing, deg */
  int nthread;         /* threads (>= 1) */
} geom_seat_options;

/* Sample a seat's load-bearing surface (what rays cast down along -up first meet,
 * tilted less than max_tilt_deg from up) on a grid in the plane normal to up:
 * rows front->rear, columns along b; the grid is centred on the seat's extent.
 * n = surface normal towards up, t = rear direction projected on the tangent
 * plane, b = n x t; area = cell area / (n . up). Cells whose centre ray misses
 * the load-bearing surface are dropped and counted (stats->nmissed). */
hexi_status geom_seat_frames(const geom_scene *scene, const geom_seat_options *opt, hexi_frameset *set,
                             geom_sample_stats *stats, hexi_error *err);

/* A limb surface to project frames onto: a mesh scene or a parametric cone. */
typedef struct geom_limb {
  const geom_scene *scene;   /* limb mesh, or NULL */
  const geom_limb_cone *cone; /* analytic cone (used when scene is NULL) */
} geom_limb;

/* Give every frame in set[first..] its human node: where the ray from o along n
 * meets the limb (the ray starts max_gap behind o, so a limb up to max_gap inside
 * the shell is found), with gap = signed distance along n (negative: the limb
 * reaches through the shell); the closest point when the ray misses. Frames whose
 * ray missed (nmiss_out) or whose |gap| > max_gap (nfar_out) are listed in
 * report (ids into set, up to report_cap each, may be NULL). */
hexi_status geom_limb_nodes(const geom_limb *limb, double max_gap, int nthread, hexi_frameset *set, int first,
                            int *nmiss_out, int *nfar_out, int *miss_ids, int *far_ids, int report_cap,
                            hexi_error *err);

/* Ray o + t d (d unit) against the analytic cone's lateral surface, t > tmin:
 * returns 1 with the smallest such t and the point, 0 when it misses within the
 * cone's length. */
int geom_limb_cone_ray(const geom_limb_cone *cone, const double o[3], const double d[3], double tmin, double *t,
                       double p[3]);

#ifdef __cplusplus
}
#endif
#endif
