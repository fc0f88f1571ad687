/* geom.h — hexi's geometry: what it computes on the interface and limb meshes
 * that cad_in reads (hexi_mesh, metres).
 *
 * geom offers:
 *  - mesh analysis (connected components, open/closed, border loops, orientation,
 *    non-manifold elements, self-intersections, area, volume) and repair of the
 *    triangle soup (merge, remove duplicates, split non-manifold vertices, orient
 *    consistently and outward) that keeps each triangle's part;
 *  - exact closest-point queries (a CGAL AABB tree built once per mesh), vertex
 *    normals, slicing by a plane into polylines, clipping by a plane;
 *  - ray casts and fast point queries (an Embree scene built once per mesh);
 *  - parametric interface shapes (cuff shells, seats, limbs as truncated
 *    elliptic cones);
 *  - contact frames on cuffs and seats, with their matching nodes on the limb;
 *  - the whole pipeline for one interface (mesh files or meshes in, frames with
 *    their limb nodes out): geom_interface_run / geom_interface_sample.
 *
 * Units: metres and radians inside; angles that people type (cuff lines) are in
 * degrees and named *_deg. No CGAL or Embree type appears in this header; the
 * CGAL work happens behind the private shim geom/cgal_shim.h.
 * Lifetimes: scenes and closest-point trees are built once per mesh, are
 * read-only after that and may be queried from several threads at once.
 */
#ifndef HEXI_GEOM_H
#define HEXI_GEOM_H

#include "core/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ======================================================================
 * Mesh repair, analysis, closest points, slicing (CGAL)
 * ====================================================================== */

/* What geom_mesh_analyse finds, on the triangles exactly as given (no repair).
 * Edges are pairs of vertex ids; a "border" edge is used by one triangle, a
 * manifold edge by two, a non-manifold edge by three or more. */
typedef struct geom_mesh_stats {
  int nvert;                 /* vertices */
  int ntri;                  /* triangles */
  int ncomponent;            /* connected components (triangles joined through shared edges) */
  int closed;                /* 1 when there is no border edge and no non-manifold edge */
  int nborder_edge;          /* edges used by exactly one triangle */
  int nborder_loop;          /* border loops (openings): connected chains of border edges */
  int consistent;            /* 1 when no edge is used twice in the same direction */
  int ninconsistent_edge;    /* edges used by two triangles in the same direction (one of them is flipped) */
  int nnonmanifold_edge;     /* edges used by three or more triangles */
  int nnonmanifold_vertex;   /* vertices whose triangles form more than one fan (pinched, e.g. two cones tip to tip) */
  int nduplicate_tri;        /* triangles using the same three vertices as an earlier triangle */
  int ndegenerate_tri;       /* triangles whose three corners are exactly collinear (zero area) */
  long nself_intersection;   /* pairs of triangles that intersect other than along a shared edge or vertex */
  int ninward_component;     /* closed components whose triangles face inwards (negative enclosed volume) */
  double area;               /* surface area, m^2 */
  double volume;             /* enclosed volume, m^3 (sum over components of signed volumes) when closed and
                                consistent; NAN otherwise */
} geom_mesh_stats;

/* Analyse a mesh as given. Fails (HEXI_ECOMPUTE) only when out of memory or when
 * CGAL fails; the message says so. */
hexi_status geom_mesh_analyse(const hexi_mesh *mesh, geom_mesh_stats *stats, hexi_error *err);

/* What geom_mesh_repair changed. All zero (changed == 0) when the mesh was good. */
typedef struct geom_repair_report {
  int changed;               /* 1 when the mesh was modified in any way */
  int nvertex_merged;        /* vertices at identical positions merged into one */
  int ninvalid_removed;      /* triangles using one vertex twice, removed */
  int nduplicate_removed;    /* triangles using the same three vertices as another, removed */
  int nvertex_removed;       /* vertices no triangle used any more, removed */
  int nvertex_split;         /* vertices duplicated to cut non-manifold vertices and edges apart */
  int nflipped;              /* triangles whose orientation was reversed (relative to the input) */
  int ncomponent_reversed;   /* connected components turned around as a whole (closed parts facing inwards) */
} geom_repair_report;

/* Repair and orient a mesh in place: merge vertices at identical positions, drop
 * triangles that use a vertex twice and duplicate triangles, remove unused
 * vertices, duplicate non-manifold vertices (CGAL orient_polygon_soup), orient each
 * connected component consistently; then every closed component faces outwards
 * (positive enclosed volume) and every open one keeps the orientation most of its
 * triangles had. tri_part follows each triangle. A mesh that is already good
 * (consistent, manifold, no duplicates, closed parts outward) is left exactly as it
 * was (same triangles in the same order) and the report is all zero. Vertices
 * split apart keep their position (the repaired mesh then has coincident vertices
 * that are not joined, by design). Degenerate
 * (zero-area) triangles and self-intersections are not repaired; geom_mesh_analyse
 * counts them. On failure the mesh is unchanged. */
hexi_status geom_mesh_repair(hexi_mesh *mesh, geom_repair_report *report, hexi_error *err);

/* Describe a repair report in one line for a warning, e.g. "reversed 3 triangles,
 * removed 1 duplicate triangle"; "nothing" when nothing changed. Returns buf. */
char *geom_repair_report_describe(const geom_repair_report *report, char *buf, size_t buf_size);

/* What geom_mesh_inspect finds: the mesh as given, and what its repair changed. */
typedef struct geom_mesh_inspection {
  geom_mesh_stats stats;      /* geom_mesh_analyse of the mesh as given */
  geom_repair_report repair;  /* what geom_mesh_repair changed */
  double lo[3], hi[3];        /* bounds of the mesh as given, m */
} geom_mesh_inspection;

/* Analyse a mesh as given (bounds, geom_mesh_analyse), then repair it in place
 * (geom_mesh_repair: the mesh is changed, its parts and unit excepted) and say what the
 * repair did: what hexi mesh-info shows. A mesh of at least progress_min_triangles triangles
 * (0: never) shows stage progress on stderr under label. */
hexi_status geom_mesh_inspect(hexi_mesh *mesh, const char *label, int progress_min_triangles, geom_mesh_inspection *out,
                              hexi_error *err);

/* Make a mesh fit for sampling: geom_mesh_repair, and when anything was changed
 * one warning naming the mesh's source and saying what was repaired. Every
 * command that samples a mesh calls this once after loading it. */
hexi_status geom_mesh_prepare(hexi_mesh *mesh, hexi_error *err);

/* Exact closest-point queries on one mesh (a CGAL AABB tree over its triangles,
 * built once by geom_closest_create; queries are read-only and may run from many
 * threads). The tree copies the triangles: the mesh may be freed afterwards.
 * Degenerate (zero-area) triangles are left out. */
typedef struct geom_closest geom_closest;
geom_closest *geom_closest_create(const hexi_mesh *mesh, hexi_error *err);
/* Closest point on the mesh to p (m): writes it to out (m) and, when tri is not
 * NULL, the id of the triangle it lies on; returns the distance |p - out| in m
 * (NAN, out NAN and tri -1 when every triangle of the mesh was degenerate). */
double geom_closest_query(const geom_closest *closest, const double p[3], double out[3], int *tri);
void geom_closest_destroy(geom_closest *closest); /* accepts NULL */

/* Unit vertex normals (nvert x 3) of a consistently oriented, manifold mesh (run
 * geom_mesh_repair first), pointing to the side the triangles face
 * (counter-clockwise seen from that side). CGAL's compute_vertex_normals: the
 * direction most visible from all triangles around the vertex, else the
 * angle(sine)-weighted sum of their normals. Vertices used by no triangle get 0.
 * Fails with HEXI_EINPUT when the mesh is not a valid oriented manifold mesh. */
hexi_status geom_mesh_vertex_normals(const hexi_mesh *mesh, double *normals, hexi_error *err);

/* Polylines (cuts of a mesh by a plane), all points in one array. */
typedef struct geom_polylines {
  int npolyline;             /* number of polylines */
  int *offset;               /* polyline i has points offset[i] .. offset[i+1]-1 (npolyline + 1) */
  int npoint;                /* number of points */
  double *point;             /* points, m (npoint x 3) */
  int *closed;               /* 1 when polyline i is a closed loop (its last point joins its first,
                                which is not repeated) (npolyline) */
} geom_polylines;
void geom_polylines_free(geom_polylines *lines); /* frees the arrays and zeroes *lines; accepts NULL */

/* Intersect a manifold, consistently oriented mesh with the plane through point
 * with the given normal (any length > 0) (CGAL Polygon_mesh_slicer). On success
 * *lines holds the polylines (free with geom_polylines_free). */
hexi_status geom_mesh_slice(const hexi_mesh *mesh, const double point[3], const double normal[3],
                            geom_polylines *lines, hexi_error *err);

/* Clip a manifold, consistently oriented mesh without self-intersections by the
 * plane through point: keep the part on the side the normal points to (the
 * half-space (x - point) . normal >= 0) (CGAL PMP::clip). When close_cut is 1 and
 * the mesh is closed, the cut is capped so that the result stays closed (volume
 * clipping); otherwise the result is the clipped surface, open along the cut.
 * *out is a new mesh (free with hexi_mesh_free) with the input's parts, unit and
 * source; each triangle keeps the part of the triangle it came from (cap triangles
 * take the part of the nearest input triangle). The result may be empty. A mesh
 * that intersects itself near the plane is refused (HEXI_EINPUT). */
hexi_status geom_mesh_clip(const hexi_mesh *mesh, const double point[3], const double normal[3], int close_cut,
                           hexi_mesh **out, hexi_error *err);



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

/* ================================================ Interfaces: the sampling pipeline */
/* One interface (a cuff or a seat) sampled into contact frames and, with a limb, each
 * frame given its human node: what `hexi frames` and `hexi demo` run, and what the
 * outer loop runs per design evaluation. geom_interface_run reads the meshes from
 * files; geom_interface_sample takes meshes already in memory (a reshaped or trimmed
 * mesh resampled without reading files). Both run the same stages, so the same meshes
 * give the same frames bit for bit: build the scene, fit the cuff axis (unless
 * given), sample (geom_cuff_frames / geom_seat_frames), then the nodes on the limb
 * (geom_limb_nodes). Frames without limb along their normal, and frames farther than
 * max_gap from it, are counted, listed in the result and named in one warning each
 * (hexi_warn). */

typedef enum geom_interface_kind {
  GEOM_INTERFACE_CUFF = 0, /* lines about an axis (geom_cuff_frames) */
  GEOM_INTERFACE_SEAT = 1  /* a grid over the load-bearing surface (geom_seat_frames) */
} geom_interface_kind;

/* Defaults filled in by geom_interface_defaults. */
#define GEOM_INTERFACE_EVERY_DEG 15.0    /* cuff line step, deg */
#define GEOM_INTERFACE_SPACING 0.018     /* cuff frame spacing along a line; seat square cell, m */
#define GEOM_INTERFACE_MAX_TILT_DEG 60.0 /* steepest load-bearing seat surface, deg */
#define GEOM_INTERFACE_MAX_GAP 0.02      /* largest gap to the limb before a frame is reported, m */
/* Sampling that would make more frames than GEOM_MAX_FRAMES is refused (a spacing or grid typed in
 * the wrong unit: 1e-9 m); above GEOM_WARN_FRAMES it is warned with the memory it takes. */
#define GEOM_MAX_FRAMES 10000000
#define GEOM_WARN_FRAMES 1000000
/* Frames named in one warning before "... and N more". */
#define GEOM_INTERFACE_WARN_NAMES 20

/* How to sample one interface. geom_interface_defaults fills every field with its
 * default (noted per field); set what differs. Fields of the other kind (seat fields
 * for a cuff) are not read, except that spacing, every_deg, limb_cone.aspect,
 * max_gap and nthread are always checked. */
typedef struct geom_interface_options {
  geom_interface_kind kind;  /* cuff or seat; default cuff */
  const char *name;          /* interface name, prefix of the frame names (at most 95 characters are kept);
                                NULL (default): geom_interface_run takes the mesh file's base name without
                                extension, geom_interface_sample refuses it */
  /* cuff */
  int has_axis;              /* 1: axis given; 0 (default): fitted (geom_fit_axis) */
  geom_axis axis;            /* when has_axis: a point inside the cuff, m, and the direction proximal->distal
                                (any non-zero length: it is made unit) */
  int has_front;             /* 1: front given; 0 (default): cuff: the middle of the largest opening, else +x;
                                seat: +x */
  double front[3];           /* cuff: the 0 deg direction; seat: the seat's front (towards the knees); any
                                non-zero length, projected across the axis / up */
  double every_deg;          /* cuff: angle between lines, deg, in (0, 360]; default 15 */
  double from_deg;           /* cuff: angle of the first line, deg; default 0 */
  double to_deg;             /* cuff: largest line angle (inclusive), deg; default 360 */
  double spacing;            /* cuff: frame spacing along a line, measured along the axis, m; seat: square cell
                                size when neither rows/cols nor the cell are given; > 0; default 0.018 */
  /* seat */
  int rows, cols;            /* grid of rows (front->rear) x columns, > 0; 0, 0 (default): from the cell size */
  int has_cell;              /* 1: cell_w and cell_l given; 0 (default): the seat's extent divided by the grid,
                                or spacing without a grid */
  double cell_w, cell_l;     /* cell width (across) and length (along the seat), m, > 0 */
  double up[3];              /* direction towards the thigh, any non-zero length; default 0,0,1 */
  double max_tilt_deg;       /* surfaces tilted more than this from up bear no load, deg; default 60 */
  /* limb: a mesh (the limb argument of the run functions) or this cone, not both, or none */
  int has_limb_cone;         /* 1: the frames get their nodes on limb_cone; default 0 */
  geom_limb_cone limb_cone;  /* when has_limb_cone: proximal and distal centres (distinct), m, radii (> 0), m,
                                and aspect (> 0; default 1); u is not read: the sections are oriented by front
                                when given, else by the cuff's 0 deg direction (seat: +x) */
  double max_gap;            /* frames farther than this from the limb are reported, and limb rays start this
                                far behind each frame, m, > 0; default 0.02 */
  int nthread;               /* sampling threads, >= 1 (the frames do not depend on it); default
                                geom_default_threads() */
  int progress_min_triangles; /* an interface mesh of at least this many triangles shows stage progress on
                                 stderr (hexi_progress; silenced by hexi_log_set_quiet); 0 (default): never */
} geom_interface_options;

/* Fill *opt with the defaults noted in geom_interface_options. */
void geom_interface_defaults(geom_interface_options *opt);

/* The mesh files geom_interface_run reads (cadin_mesh_load, implausible extents
 * refused, then geom_mesh_prepare). */
typedef struct geom_interface_files {
  const char *mesh_path;     /* interface mesh file (any format cadin_mesh_load reads) */
  const char *unit;          /* its unit ("mm", "cm", "m", "in"); NULL: the format's own */
  const char *part;          /* the one part of it to sample; NULL: all parts merged */
  const char *limb_path;     /* limb mesh file; NULL: no limb mesh (a limb cone in the options, or no limb) */
  const char *limb_unit;     /* its unit; NULL: the format's own */
} geom_interface_files;

/* What sampling one interface gave. Filled by geom_interface_run and
 * geom_interface_sample; free with geom_interface_result_free. */
typedef struct geom_interface_result {
  char name[96];             /* interface name used, prefix of the frame names */
  char source[4096];         /* the interface mesh: its file (geom_interface_run) or its source
                                (geom_interface_sample), for messages and summaries */
  geom_interface_kind kind;  /* as in the options */
  hexi_frameset set;         /* the contact frames (cuff: in line order; seat: row by row), owned */
  geom_sample_stats stats;   /* lines (seat: rows) tried and skipped, frames dropped, area (m^2), 0 deg direction */
  int axis_fitted;           /* cuff: 1 when the axis was fitted, 0 when given; seat: 0 */
  geom_axis axis;            /* cuff: the axis used (point, m; unit direction proximal->distal); seat: zero */
  double fit_radius;         /* fitted radius at axis.p, m; NAN when the axis was not fitted */
  double fit_rms;            /* radial rms residual of the fit, m; NAN when the axis was not fitted */
  double max_gap;            /* the largest gap that was not reported (the option), m */
  int has_limb;              /* 1 when every frame has its human node (set.has_nodes) */
  double gap_min, gap_max;   /* smallest and largest gap of the frames, m; NAN without a limb */
  int nlimb_missed;          /* frames whose ray along n missed the limb (their node is its closest point) */
  int *limb_missed_frame;    /* their ids into set.frame, increasing (nlimb_missed); NULL when none */
  int nlimb_far;             /* frames whose ray met the limb at |gap| > max_gap */
  int *limb_far_frame;       /* their ids into set.frame, increasing (nlimb_far); NULL when none */
} geom_interface_result;

/* Sample one interface from mesh files: read and prepare the interface mesh, sample
 * it, then read and prepare the limb mesh (files->limb_path, if any) and give every
 * frame its node on it or on opt->limb_cone. The options are checked before any file
 * is read. Errors (HEXI_EINPUT, the message names the quantity with its value and
 * unit, or the file): an option out of range (e.g. "frame spacing 0 m must be
 * positive"), a limb mesh and a limb cone both given, a mesh cadin_mesh_load refuses,
 * whatever the samplers refuse (an axis outside the cuff, no surface met), a limb that
 * the ray along n of no frame meets. On failure *res is empty (freeing it is harmless). */
hexi_status geom_interface_run(const geom_interface_files *files, const geom_interface_options *opt,
                               geom_interface_result *res, hexi_error *err);

/* geom_interface_run on meshes the caller owns and has prepared (geom_mesh_prepare;
 * they are used as given and not modified): mesh is the interface, limb_mesh the limb
 * or NULL (then opt->limb_cone, or no limb). opt->name is required. Progress, when
 * shown, is labelled with mesh->source. Same errors as geom_interface_run, except for
 * reading files. */
hexi_status geom_interface_sample(const hexi_mesh *mesh, const hexi_mesh *limb_mesh,
                                  const geom_interface_options *opt, geom_interface_result *res, hexi_error *err);

/* Free what a result owns and empty it. Accepts NULL and results of failed runs. */
void geom_interface_result_free(geom_interface_result *res);

#ifdef __cplusplus
}
#endif
#endif
