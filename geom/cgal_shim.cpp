// cgal_shim.cpp — hexi's one CGAL translation unit (CGAL 5.5, Epick kernel).
// Plain C entry points declared in geom/cgal_shim.h; every one catches every
// exception and turns it into a hexi_status with a message. Keep this file small
// and stable: it takes about a minute to compile.
#include "geom/cgal_shim.h"

// Boost Graph, used inside Polygon_mesh_slicer, trips GCC 12's -Wmaybe-uninitialized
// on edge descriptors it fills before use (a known false positive); keep the build quiet.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <stdexcept>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef K::Vector_3 Vector;
typedef K::Triangle_3 Triangle;
typedef K::Segment_3 Segment;
typedef K::Plane_3 Plane;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef std::array<std::size_t, 3> Polygon;
namespace PMP = CGAL::Polygon_mesh_processing;

Point vertex_point(const hexi_mesh *m, int v) {
  const double *x = m->vert + 3 * (size_t)v;
  return Point(x[0], x[1], x[2]);
}

Point corner(const hexi_mesh *m, int t, int k) { return vertex_point(m, m->tri[3 * (size_t)t + k]); }

bool is_degenerate(const hexi_mesh *m, int t) { return CGAL::collinear(corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)); }

// Run body; map every exception to a status and a message naming what failed.
template <class Body>
hexi_status guarded(hexi_error *err, const char *what, Body &&body) {
  try {
    return body();
  } catch (const std::bad_alloc &) {
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", what);
  } catch (const std::exception &e) {
    return hexi_fail(err, HEXI_ECOMPUTE, "%s failed inside CGAL (%s)", what, e.what());
  } catch (...) {
    return hexi_fail(err, HEXI_ECOMPUTE, "%s failed inside CGAL (unknown exception)", what);
  }
}

// Build a halfedge mesh whose vertex i is the mesh's vertex i. Returns false when a
// triangle cannot be added (a vertex used twice, non-manifold or inconsistently oriented input).
bool build_surface_mesh(const hexi_mesh *m, Mesh &sm) {
  sm.reserve((Mesh::size_type)m->nvert, (Mesh::size_type)(3 * (size_t)m->ntri / 2 + 3), (Mesh::size_type)m->ntri);
  for (int v = 0; v < m->nvert; v++) sm.add_vertex(vertex_point(m, v));
  for (int t = 0; t < m->ntri; t++) {
    const int *c = m->tri + 3 * (size_t)t;
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) return false;
    if (sm.add_face(Mesh::Vertex_index((Mesh::size_type)c[0]), Mesh::Vertex_index((Mesh::size_type)c[1]),
                    Mesh::Vertex_index((Mesh::size_type)c[2])) == Mesh::null_face())
      return false;
  }
  return true;
}

hexi_status not_a_manifold(hexi_error *err, const hexi_mesh *m, const char *what) {
  return hexi_fail(err, HEXI_EINPUT,
                   "%s: cannot %s: the mesh is not a consistently oriented manifold surface (an edge is shared by "
                   "more than two triangles, a vertex is pinched, or triangles face opposite ways); repair it "
                   "first (geom_mesh_repair) and check it with 'hexi mesh-info'",
                   m->source[0] ? m->source : "mesh", what);
}

// Key of a triangle by its corner positions, independent of vertex ids and of
// corner order, so that triangles can be followed through soup repair.
typedef std::array<double, 9> Corner_key;
Corner_key corner_key(const Point &a, const Point &b, const Point &c) {
  std::array<Point, 3> p = {a, b, c};
  std::sort(p.begin(), p.end(), [](const Point &x, const Point &y) { return CGAL::compare_xyz(x, y) == CGAL::SMALLER; });
  Corner_key k;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) k[3 * i + j] = p[i][j];
  return k;
}

// Copy points and triangles into a malloc'd soup (tri_src left for the caller).
void soup_alloc(cgal_soup *out, size_t nvert, size_t ntri) {
  std::memset(out, 0, sizeof *out);
  out->vert = (double *)std::malloc(sizeof(double) * 3 * (nvert ? nvert : 1));
  out->tri = (int *)std::malloc(sizeof(int) * 3 * (ntri ? ntri : 1));
  out->tri_src = (int *)std::malloc(sizeof(int) * (ntri ? ntri : 1));
  if (!out->vert || !out->tri || !out->tri_src) {
    cgal_soup_free(out);
    throw std::bad_alloc();
  }
  out->nvert = (int)nvert;
  out->ntri = (int)ntri;
}

}  // namespace

/* ------------------------------------------------------------------ soups */

extern "C" void cgal_soup_free(cgal_soup *soup) {
  if (!soup) return;
  std::free(soup->vert);
  std::free(soup->tri);
  std::free(soup->tri_src);
  std::memset(soup, 0, sizeof *soup);
}

/* ------------------------------------------------------------------ self-intersections */

// PMP::self_intersections needs a valid halfedge mesh, which an unrepaired soup
// (non-manifold, inconsistently oriented) is not; so the same test is run here on
// the soup: CGAL's box intersection finds candidate pairs, and pairs that share
// vertices are judged exactly as PMP's do_faces_intersect does.
extern "C" hexi_status cgal_self_intersections(const hexi_mesh *m, long *npairs, int *ndegenerate, hexi_error *err) {
  *npairs = 0;
  *ndegenerate = 0;
  return guarded(err, "self-intersection test", [&]() -> hexi_status {
    typedef CGAL::Box_intersection_d::Box_with_info_d<double, 3, int> Box;
    std::vector<Box> boxes;
    boxes.reserve((size_t)m->ntri);
    int degenerate = 0;
    for (int t = 0; t < m->ntri; t++) {
      if (is_degenerate(m, t)) {
        degenerate++;
        continue;
      }
      boxes.push_back(Box(corner(m, t, 0).bbox() + corner(m, t, 1).bbox() + corner(m, t, 2).bbox(), t));
    }
    long count = 0;
    auto judge = [&](const Box &ba, const Box &bb) {
      const int *a = m->tri + 3 * (size_t)ba.info(), *b = m->tri + 3 * (size_t)bb.info();
      int shared = 0, ia = -1, ib = -1;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
          if (a[i] == b[j]) {
            shared++;
            if (ia < 0) { ia = i; ib = j; }
          }
      if (shared == 3) return;  // the same triangle twice: counted as a duplicate, not here
      Point pa[3] = {vertex_point(m, a[0]), vertex_point(m, a[1]), vertex_point(m, a[2])};
      Point pb[3] = {vertex_point(m, b[0]), vertex_point(m, b[1]), vertex_point(m, b[2])};
      bool hit;
      if (shared == 2) {
        // shared edge p-q; r and s the corners opposite it: they overlap only when
        // coplanar with r and s on the same side of p-q
        int ra = -1, sb = -1;
        for (int i = 0; i < 3; i++) {
          if (a[i] != b[0] && a[i] != b[1] && a[i] != b[2]) ra = i;
          if (b[i] != a[0] && b[i] != a[1] && b[i] != a[2]) sb = i;
        }
        const Point &p = pa[(ra + 1) % 3], &q = pa[(ra + 2) % 3], &r = pa[ra], &s = pb[sb];
        hit = CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
      } else if (shared == 1) {
        // shared corner: they intersect when the edge opposite it in one triangle meets the other
        Triangle ta(pa[0], pa[1], pa[2]), tb(pb[0], pb[1], pb[2]);
        Segment sa(pa[(ia + 1) % 3], pa[(ia + 2) % 3]), sb(pb[(ib + 1) % 3], pb[(ib + 2) % 3]);
        hit = CGAL::do_intersect(ta, sb) || CGAL::do_intersect(tb, sa);
      } else {
        hit = CGAL::do_intersect(Triangle(pa[0], pa[1], pa[2]), Triangle(pb[0], pb[1], pb[2]));
      }
      if (hit) count++;
    };
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), judge);
    *npairs = count;
    *ndegenerate = degenerate;
    return HEXI_OK;
  });
}

/* ------------------------------------------------------------------ repair */

extern "C" hexi_status cgal_soup_repair(const hexi_mesh *m, cgal_soup *out, cgal_repair_counts *counts,
                                        hexi_error *err) {
  std::memset(out, 0, sizeof *out);
  std::memset(counts, 0, sizeof *counts);
  return guarded(err, "mesh repair", [&]() -> hexi_status {
    std::vector<Point> points((size_t)m->nvert);
    for (int v = 0; v < m->nvert; v++) points[(size_t)v] = vertex_point(m, v);
    std::vector<Polygon> polygons((size_t)m->ntri);
    std::map<Corner_key, int> source;  // first input triangle at each corner set
    for (int t = 0; t < m->ntri; t++) {
      for (int k = 0; k < 3; k++) polygons[(size_t)t][(size_t)k] = (size_t)m->tri[3 * (size_t)t + k];
      source.emplace(corner_key(corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)), t);
    }
    // The steps of PMP::repair_polygon_soup for triangle arrays, one by one for their counts.
    counts->nvertex_merged = (int)PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
    size_t before = polygons.size();
    polygons.erase(std::remove_if(polygons.begin(), polygons.end(),
                                  [](const Polygon &p) { return p[0] == p[1] || p[1] == p[2] || p[2] == p[0]; }),
                   polygons.end());
    counts->ninvalid_removed = (int)(before - polygons.size());
    counts->nduplicate_removed = (int)PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons);
    counts->nvertex_removed = (int)PMP::remove_isolated_points_in_polygon_soup(points, polygons);
    size_t npoint = points.size();
    PMP::orient_polygon_soup(points, polygons);
    counts->nvertex_split = (int)(points.size() - npoint);

    soup_alloc(out, points.size(), polygons.size());
    for (size_t v = 0; v < points.size(); v++)
      for (int k = 0; k < 3; k++) out->vert[3 * v + (size_t)k] = points[v][k];
    for (size_t t = 0; t < polygons.size(); t++) {
      const Polygon &p = polygons[t];
      for (int k = 0; k < 3; k++) out->tri[3 * t + (size_t)k] = (int)p[(size_t)k];
      auto it = source.find(corner_key(points[p[0]], points[p[1]], points[p[2]]));
      if (it == source.end()) {
        cgal_soup_free(out);
        return hexi_fail(err, HEXI_ECOMPUTE, "mesh repair lost track of a triangle (internal error)");
      }
      out->tri_src[t] = it->second;
    }
    return HEXI_OK;
  });
}

/* ------------------------------------------------------------------ closest points */

typedef std::vector<Triangle>::const_iterator Triangle_iterator;
typedef CGAL::AABB_triangle_primitive<K, Triangle_iterator> Aabb_primitive;
typedef CGAL::AABB_traits<K, Aabb_primitive> Aabb_traits;
typedef CGAL::AABB_tree<Aabb_traits> Aabb_tree;

struct cgal_closest {
  std::vector<Triangle> triangles;  // non-degenerate triangles of the mesh
  std::vector<int> triangle_id;     // mesh triangle id of each
  Aabb_tree tree;
};

extern "C" hexi_status cgal_closest_create(const hexi_mesh *m, cgal_closest **tree, hexi_error *err) {
  *tree = nullptr;
  return guarded(err, "closest-point tree", [&]() -> hexi_status {
    cgal_closest *c = new cgal_closest;
    try {
      c->triangles.reserve((size_t)m->ntri);
      c->triangle_id.reserve((size_t)m->ntri);
      for (int t = 0; t < m->ntri; t++) {
        if (is_degenerate(m, t)) continue;
        c->triangles.push_back(Triangle(corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)));
        c->triangle_id.push_back(t);
      }
      if (!c->triangles.empty()) {
        c->tree.insert(c->triangles.begin(), c->triangles.end());
        c->tree.build();
        c->tree.accelerate_distance_queries();
        // The distance-query search tree is built lazily by the first query; do it
        // now so that later queries only read and may run concurrently.
        c->tree.closest_point(c->triangles.front().vertex(0));
      }
    } catch (...) {
      delete c;
      throw;
    }
    *tree = c;
    return HEXI_OK;
  });
}

extern "C" double cgal_closest_query(const cgal_closest *c, const double p[3], double out[3], int *tri) {
  try {
    if (!c->triangles.empty()) {
      Point q(p[0], p[1], p[2]);
      auto hit = c->tree.closest_point_and_primitive(q);
      for (int k = 0; k < 3; k++) out[k] = hit.first[k];
      if (tri) *tri = c->triangle_id[(size_t)(hit.second - c->triangles.begin())];
      return std::sqrt(CGAL::squared_distance(q, hit.first));
    }
  } catch (...) {
    /* no exception crosses the C boundary: answered as "no closest point" below */
  }
  out[0] = out[1] = out[2] = NAN;
  if (tri) *tri = -1;
  return NAN;
}

extern "C" void cgal_closest_destroy(cgal_closest *c) { delete c; }

/* ------------------------------------------------------------------ normals */

extern "C" hexi_status cgal_vertex_normals(const hexi_mesh *m, double *normals, hexi_error *err) {
  return guarded(err, "vertex normals", [&]() -> hexi_status {
    Mesh sm;
    if (!build_surface_mesh(m, sm)) return not_a_manifold(err, m, "compute vertex normals");
    auto vn = sm.add_property_map<Mesh::Vertex_index, Vector>("v:hexi_normal", CGAL::NULL_VECTOR).first;
    PMP::compute_vertex_normals(sm, vn);
    for (int v = 0; v < m->nvert; v++) {
      const Vector &n = vn[Mesh::Vertex_index((Mesh::size_type)v)];
      for (int k = 0; k < 3; k++) normals[3 * (size_t)v + (size_t)k] = n[k];
    }
    return HEXI_OK;
  });
}

/* ------------------------------------------------------------------ slicing */

extern "C" hexi_status cgal_slice(const hexi_mesh *m, const double point[3], const double normal[3],
                                  geom_polylines *lines, hexi_error *err) {
  std::memset(lines, 0, sizeof *lines);
  return guarded(err, "slicing", [&]() -> hexi_status {
    Mesh sm;
    if (!build_surface_mesh(m, sm)) return not_a_manifold(err, m, "slice");
    CGAL::Polygon_mesh_slicer<Mesh, K> slicer(sm);
    std::vector<std::vector<Point>> cuts;
    slicer(Plane(Point(point[0], point[1], point[2]), Vector(normal[0], normal[1], normal[2])),
           std::back_inserter(cuts));
    size_t npoint = 0;
    std::vector<int> closed(cuts.size());
    for (size_t i = 0; i < cuts.size(); i++) {
      closed[i] = cuts[i].size() > 2 && cuts[i].front() == cuts[i].back();
      if (closed[i]) cuts[i].pop_back();
      npoint += cuts[i].size();
    }
    size_t nline = cuts.size();
    lines->offset = (int *)std::malloc(sizeof(int) * (nline + 1));
    lines->closed = (int *)std::malloc(sizeof(int) * (nline ? nline : 1));
    lines->point = (double *)std::malloc(sizeof(double) * 3 * (npoint ? npoint : 1));
    if (!lines->offset || !lines->closed || !lines->point) {
      geom_polylines_free(lines);
      throw std::bad_alloc();
    }
    lines->npolyline = (int)nline;
    lines->npoint = (int)npoint;
    size_t at = 0;
    for (size_t i = 0; i < nline; i++) {
      lines->offset[i] = (int)at;
      lines->closed[i] = closed[i];
      for (const Point &p : cuts[i]) {
        for (int k = 0; k < 3; k++) lines->point[3 * at + (size_t)k] = p[k];
        at++;
      }
    }
    lines->offset[nline] = (int)at;
    return HEXI_OK;
  });
}

/* ------------------------------------------------------------------ clipping */

extern "C" hexi_status cgal_clip(const hexi_mesh *m, const double point[3], const double normal[3], int close_cut,
                                 cgal_soup *out, hexi_error *err) {
  std::memset(out, 0, sizeof *out);
  return guarded(err, "clipping", [&]() -> hexi_status {
    Mesh sm;
    if (!build_surface_mesh(m, sm)) return not_a_manifold(err, m, "clip");
    // PMP::clip keeps the negative side of the plane, so the plane's normal is reversed.
    Plane plane(Point(point[0], point[1], point[2]), Vector(-normal[0], -normal[1], -normal[2]));
    bool manifold;
    try {
      manifold = PMP::clip(sm, plane, CGAL::parameters::clip_volume(close_cut != 0).throw_on_self_intersection(true));
    } catch (const PMP::Corefinement::Self_intersection_exception &) {
      return hexi_fail(err, HEXI_EINPUT,
                       "%s: cannot clip: the surface intersects itself near the cutting plane; fix the "
                       "self-intersections in CAD ('hexi mesh-info' counts them) and export again",
                       m->source[0] ? m->source : "mesh");
    }
    if (!manifold)
      return hexi_fail(err, HEXI_ECOMPUTE,
                       "%s: clipping by the plane would leave a non-manifold surface (the plane runs along an edge "
                       "or through a pinched vertex); move the plane slightly",
                       m->source[0] ? m->source : "mesh");
    sm.collect_garbage();
    soup_alloc(out, sm.number_of_vertices(), sm.number_of_faces());
    for (Mesh::Vertex_index v : sm.vertices())
      for (int k = 0; k < 3; k++) out->vert[3 * (size_t)v + (size_t)k] = sm.point(v)[k];
    // Each output triangle lies inside the input triangle it was cut from (cap
    // triangles next to the cut), so the input triangle nearest to its centroid is
    // its source.
    cgal_closest *near = nullptr;
    hexi_status st = cgal_closest_create(m, &near, err);
    if (st) {
      cgal_soup_free(out);
      return st;
    }
    size_t t = 0;
    for (Mesh::Face_index f : sm.faces()) {
      int k = 0;
      double centroid[3] = {0, 0, 0}, foot[3];
      for (Mesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
        if (k < 3) out->tri[3 * t + (size_t)k] = (int)(size_t)v;
        for (int j = 0; j < 3; j++) centroid[j] += sm.point(v)[j] / 3.0;
        k++;
      }
      int src = -1;
      cgal_closest_query(near, centroid, foot, &src);
      out->tri_src[t] = src < 0 ? 0 : src;
      t++;
    }
    cgal_closest_destroy(near);
    return HEXI_OK;
  });
}
