/* cgal_shim.h — private to geom: the plain C entry points of geom/cgal_shim.cpp,
 * hexi's one CGAL 5.5 translation unit (Epick kernel). Every entry point catches
 * every C++ exception and returns a status with a message in err; no C++ type
 * crosses this header. Callers (geom/mesh_cgal.c) check their arguments first.
 * Meshes are read through hexi_mesh (vert nvert x 3 in m, tri ntri x 3). */
#ifndef HEXI_GEOM_CGAL_SHIM_H
#define HEXI_GEOM_CGAL_SHIM_H

#include "geom/geom.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A triangle soup produced by the shim, malloc'd (free with cgal_soup_free).
 * tri_src[i] is the input triangle that output triangle i came from (same corner
 * positions, or for clipping the triangle it was cut from / lies nearest to). */
typedef struct cgal_soup {
  int nvert;     /* vertices */
  double *vert;  /* positions, m (nvert x 3) */
  int ntri;      /* triangles */
  int *tri;      /* vertex ids (ntri x 3) */
  int *tri_src;  /* input triangle id of each triangle (ntri) */
} cgal_soup;
void cgal_soup_free(cgal_soup *soup); /* frees the arrays and zeroes *soup; accepts NULL */

/* Count intersecting triangle pairs with CGAL's box intersection and exact
 * predicates, treating pairs that share an edge or a vertex as PMP::self_intersections
 * does; also count exactly collinear (degenerate) triangles, which take no part. */
hexi_status cgal_self_intersections(const hexi_mesh *mesh, long *npairs, int *ndegenerate, hexi_error *err);

/* Counts of what cgal_soup_repair changed (the first five fields of geom_repair_report). */
typedef struct cgal_repair_counts {
  int nvertex_merged, ninvalid_removed, nduplicate_removed, nvertex_removed, nvertex_split;
} cgal_repair_counts;

/* CGAL repair_polygon_soup steps (merge duplicate points, remove invalid and duplicate
 * polygons, remove isolated points) and orient_polygon_soup (consistent orientation,
 * non-manifold vertices duplicated) on a copy of the mesh; *out receives the result
 * with tri_src. Orientation per component is whatever CGAL chose. */
hexi_status cgal_soup_repair(const hexi_mesh *mesh, cgal_soup *out, cgal_repair_counts *counts, hexi_error *err);

/* AABB tree of the mesh's non-degenerate triangles for exact closest points. */
typedef struct cgal_closest cgal_closest;
hexi_status cgal_closest_create(const hexi_mesh *mesh, cgal_closest **tree, hexi_error *err);
/* Closest point to p; writes out and *tri (may be NULL); returns the distance, m.
 * NAN (and tri -1) when the tree holds no triangle (or CGAL threw). */
double cgal_closest_query(const cgal_closest *tree, const double p[3], double out[3], int *tri);
void cgal_closest_destroy(cgal_closest *tree); /* accepts NULL */

/* Vertex normals of a valid oriented manifold mesh (HEXI_EINPUT otherwise). */
hexi_status cgal_vertex_normals(const hexi_mesh *mesh, double *normals, hexi_error *err);

/* Polygon_mesh_slicer of a valid oriented manifold mesh by a plane (normal non-zero). */
hexi_status cgal_slice(const hexi_mesh *mesh, const double point[3], const double normal[3], geom_polylines *lines,
                       hexi_error *err);

/* PMP::clip keeping the half-space (x - point) . normal >= 0; close_cut caps a closed mesh. */
hexi_status cgal_clip(const hexi_mesh *mesh, const double point[3], const double normal[3], int close_cut,
                      cgal_soup *out, hexi_error *err);

#ifdef __cplusplus
}
#endif
#endif
