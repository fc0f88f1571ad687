/* geom.h — hexi's geometry: what it does with the interface and limb meshes that
 * cad_in reads (hexi_mesh, metres).
 *
 * geom offers:
 *  - mesh analysis (connected components, open/closed, border loops, orientation,
 *    non-manifold elements, self-intersections, area, volume) and repair of the
 *    triangle soup (merge, remove duplicates, split non-manifold vertices, orient
 *    consistently and outward) that keeps each triangle's part;
 *  - exact closest-point queries on a mesh (a CGAL AABB tree built once per mesh);
 *  - vertex normals;
 *  - slicing a mesh with a plane into polylines, and clipping a mesh by a plane
 *    (for trimming cuffs).
 * Everything is in SI units (metres). No CGAL or Embree type appears here; the CGAL
 * work happens behind the private shim geom/cgal_shim.h.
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

#ifdef __cplusplus
}
#endif
#endif
