/* Mesh analysis and repair, closest points, normals, slicing and clipping: the
 * public functions of geom.h's CGAL section. The CGAL work is in cgal_shim.cpp;
 * here are the argument checks, the edge/fan bookkeeping of the triangle soup, and
 * the turning of repaired components outwards. */
#include "geom/cgal_shim.h"
#include "geom/geom.h"

#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ checks */

static const char *mesh_name(const hexi_mesh *m) { return m->source[0] ? m->source : "mesh"; }

/* Preconditions shared by every entry point: sizes, vertex ids in range, finite coordinates. */
static hexi_status check_mesh(const hexi_mesh *m, hexi_error *err) {
  if (!m) return hexi_fail(err, HEXI_EINPUT, "no mesh given");
  if (m->nvert < 0 || m->ntri < 0 || (m->nvert > 0 && !m->vert) || (m->ntri > 0 && (!m->tri || !m->tri_part)))
    return hexi_fail(err, HEXI_EINPUT, "%s: malformed mesh (negative sizes or missing arrays)", mesh_name(m));
  for (int v = 0; v < m->nvert; v++)
    for (int k = 0; k < 3; k++)
      if (!isfinite(m->vert[3 * v + k]))
        return hexi_fail(err, HEXI_EINPUT, "%s: vertex %d has a coordinate that is not a finite number (%g); fix the "
                         "export (NaN or infinite coordinates)", mesh_name(m), v, m->vert[3 * v + k]);
  for (int t = 0; t < 3 * m->ntri; t++)
    if (m->tri[t] < 0 || m->tri[t] >= m->nvert)
      return hexi_fail(err, HEXI_EINPUT, "%s: triangle %d uses vertex %d, but the mesh has %d vertices", mesh_name(m),
                       t / 3, m->tri[t], m->nvert);
  return HEXI_OK;
}

static hexi_status check_plane(const hexi_mesh *m, const double point[3], const double normal[3], hexi_error *err) {
  if (!point || !normal) return hexi_fail(err, HEXI_EINPUT, "%s: no plane given", mesh_name(m));
  for (int k = 0; k < 3; k++)
    if (!isfinite(point[k]) || !isfinite(normal[k]))
      return hexi_fail(err, HEXI_EINPUT, "%s: the plane's point or normal is not finite", mesh_name(m));
  if (hexi_v3_norm(normal) == 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: the plane's normal is zero; give a direction", mesh_name(m));
  return HEXI_OK;
}

/* ------------------------------------------------------------------ union-find */

static int uf_find(int *parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

static void uf_join(int *parent, int a, int b) {
  a = uf_find(parent, a);
  b = uf_find(parent, b);
  if (a < b) parent[b] = a;
  else if (b < a) parent[a] = b;
}

/* ------------------------------------------------------------------ topology of the soup */

/* One use of an edge by a triangle: vertex ids lo < hi, and whether the triangle
 * runs along it from lo to hi. */
typedef struct edge_use {
  int lo, hi, tri, forward;
} edge_use;

static int edge_use_cmp(const void *pa, const void *pb) {
  const edge_use *a = pa, *b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return a->tri < b->tri ? -1 : a->tri > b->tri;
}

static int int_pair_cmp(const void *pa, const void *pb) {
  const int *a = pa, *b = pb;
  if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
  return a[1] < b[1] ? -1 : a[1] > b[1];
}

/* Topology of a triangle soup, as given. */
typedef struct soup_topology {
  geom_mesh_stats stats;     /* every field but nself_intersection, ndegenerate_tri and area */
  int ninvalid_tri;          /* triangles using a vertex twice */
  int *tri_component;        /* component of each triangle, numbered in order of first triangle (ntri) */
  int *component_nborder;    /* border edges of each component (ncomponent) */
  double *component_volume;  /* signed enclosed volume of each component, m^3 (ncomponent) */
} soup_topology;

static void soup_topology_free(soup_topology *tp) {
  free(tp->tri_component);
  free(tp->component_nborder);
  free(tp->component_volume);
  memset(tp, 0, sizeof *tp);
}

/* Count the triangles whose corners around vertex v form more than one fan
 * (joined through edges v-w): fan holds (w, local index) pairs, parent scratch. */
static int vertex_is_pinched(const hexi_mesh *m, const int *vt, int nvt, int v, int *fan, int *parent) {
  for (int i = 0; i < nvt; i++) {
    const int *c = m->tri + 3 * vt[i];
    int k = 0;
    for (int j = 0; j < 3; j++)
      if (c[j] != v) {
        fan[2 * (2 * i + k)] = c[j];
        fan[2 * (2 * i + k) + 1] = i;
        if (k < 1) k++;
      }
    parent[i] = i;
  }
  qsort(fan, (size_t)(2 * nvt), 2 * sizeof(int), int_pair_cmp);
  for (int i = 1; i < 2 * nvt; i++)
    if (fan[2 * i] == fan[2 * (i - 1)]) uf_join(parent, fan[2 * i + 1], fan[2 * (i - 1) + 1]);
  int nroot = 0;
  for (int i = 0; i < nvt; i++) nroot += uf_find(parent, i) == i;
  return nroot > 1;
}

static int sorted_triple_cmp(const void *pa, const void *pb) {
  const int *a = pa, *b = pb;
  for (int k = 0; k < 3; k++)
    if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
  return 0;
}

static void sort3(int *c) {
  int t;
  if (c[0] > c[1]) { t = c[0]; c[0] = c[1]; c[1] = t; }
  if (c[1] > c[2]) { t = c[1]; c[1] = c[2]; c[2] = t; }
  if (c[0] > c[1]) { t = c[0]; c[0] = c[1]; c[1] = t; }
}

static hexi_status soup_topology_compute(const hexi_mesh *m, soup_topology *tp, hexi_error *err) {
  memset(tp, 0, sizeof *tp);
  geom_mesh_stats *s = &tp->stats;
  s->nvert = m->nvert;
  s->ntri = m->ntri;
  int nt = m->ntri, nv = m->nvert, ne = 3 * nt;
  edge_use *edges = malloc(sizeof *edges * (size_t)(ne ? ne : 1));
  int *tri_parent = malloc(sizeof(int) * (size_t)(nt ? nt : 1));
  int *vert_parent = malloc(sizeof(int) * (size_t)(nv ? nv : 1));
  int *on_border = calloc((size_t)(nv ? nv : 1), sizeof(int));
  int *vt_start = calloc((size_t)nv + 1, sizeof(int));
  int *vt = malloc(sizeof(int) * (size_t)(ne ? ne : 1));
  int *triples = malloc(sizeof(int) * 3 * (size_t)(nt ? nt : 1));
  tp->tri_component = malloc(sizeof(int) * (size_t)(nt ? nt : 1));
  int *fan = NULL, *fan_parent = NULL;
  hexi_status st = HEXI_OK;
  if (!edges || !tri_parent || !vert_parent || !on_border || !vt_start || !vt || !triples ||
      !tp->tri_component) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory analysing %d triangles", mesh_name(m), nt);
    goto done;
  }

  /* Triangles using a vertex twice take no part in the edge bookkeeping. */
  int n = 0;
  for (int t = 0; t < nt; t++) {
    tri_parent[t] = t;
    const int *c = m->tri + 3 * t;
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) {
      tp->ninvalid_tri++;
      continue;
    }
    for (int k = 0; k < 3; k++) {
      int a = c[k], b = c[(k + 1) % 3];
      edges[n].lo = a < b ? a : b;
      edges[n].hi = a < b ? b : a;
      edges[n].tri = t;
      edges[n].forward = a < b;
      n++;
    }
  }
  qsort(edges, (size_t)n, sizeof *edges, edge_use_cmp);
  for (int v = 0; v < nv; v++) vert_parent[v] = v;
  for (int i = 0; i < n;) {
    int j = i + 1;
    while (j < n && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) j++;
    int uses = j - i;
    if (uses == 1) {
      s->nborder_edge++;
      uf_join(vert_parent, edges[i].lo, edges[i].hi);
      on_border[edges[i].lo] = on_border[edges[i].hi] = 1;
    } else {
      if (uses == 2 && edges[i].forward == edges[i + 1].forward) s->ninconsistent_edge++;
      if (uses > 2) s->nnonmanifold_edge++;
      for (int k = i + 1; k < j; k++) uf_join(tri_parent, edges[i].tri, edges[k].tri);
    }
    i = j;
  }
  for (int v = 0; v < nv; v++) s->nborder_loop += on_border[v] && uf_find(vert_parent, v) == v;
  s->consistent = s->ninconsistent_edge == 0;
  s->closed = s->nborder_edge == 0 && s->nnonmanifold_edge == 0;

  /* Components, numbered by first triangle. */
  for (int t = 0; t < nt; t++) tp->tri_component[t] = -1;
  for (int t = 0; t < nt; t++) {
    int r = uf_find(tri_parent, t);
    if (tp->tri_component[r] < 0) tp->tri_component[r] = s->ncomponent++;
    tp->tri_component[t] = tp->tri_component[r];
  }
  tp->component_nborder = calloc((size_t)(s->ncomponent ? s->ncomponent : 1), sizeof(int));
  tp->component_volume = calloc((size_t)(s->ncomponent ? s->ncomponent : 1), sizeof(double));
  if (!tp->component_nborder || !tp->component_volume) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory analysing %d triangles", mesh_name(m), nt);
    goto done;
  }
  for (int i = 0; i < n;) {
    int j = i + 1;
    while (j < n && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) j++;
    if (j - i == 1) tp->component_nborder[tp->tri_component[edges[i].tri]]++;
    i = j;
  }
  /* Signed volumes about the centre of the bounds (less round-off than about 0). */
  double lo[3], hi[3], centre[3];
  hexi_mesh_bounds(m, lo, hi);
  for (int k = 0; k < 3; k++) centre[k] = nv ? 0.5 * (lo[k] + hi[k]) : 0;
  for (int t = 0; t < nt; t++) {
    double a[3], b[3], c[3], bc[3];
    hexi_v3_sub(a, m->vert + 3 * m->tri[3 * t], centre);
    hexi_v3_sub(b, m->vert + 3 * m->tri[3 * t + 1], centre);
    hexi_v3_sub(c, m->vert + 3 * m->tri[3 * t + 2], centre);
    hexi_v3_cross(bc, b, c);
    tp->component_volume[tp->tri_component[t]] += hexi_v3_dot(a, bc) / 6.0;
  }
  double volume = 0;
  for (int c = 0; c < s->ncomponent; c++) {
    volume += tp->component_volume[c];
    if (tp->component_nborder[c] == 0 && tp->component_volume[c] < 0) s->ninward_component++;
  }
  s->volume = s->closed && s->consistent ? volume : NAN;

  /* Pinched vertices: triangles around a vertex that fall into several fans. */
  for (int t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) vt_start[m->tri[3 * t + k] + 1]++;
  int maxdeg = 0;
  for (int v = 0; v < nv; v++) {
    if (vt_start[v + 1] > maxdeg) maxdeg = vt_start[v + 1];
    vt_start[v + 1] += vt_start[v];
  }
  for (int t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) vt[vt_start[m->tri[3 * t + k]]++] = t;
  for (int v = nv; v > 0; v--) vt_start[v] = vt_start[v - 1];
  vt_start[0] = 0;
  fan = malloc(sizeof(int) * 4 * (size_t)(maxdeg ? maxdeg : 1));
  fan_parent = malloc(sizeof(int) * (size_t)(maxdeg ? maxdeg : 1));
  if (!fan || !fan_parent) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory analysing %d triangles", mesh_name(m), nt);
    goto done;
  }
  for (int v = 0; v < nv; v++) {
    int nvt = vt_start[v + 1] - vt_start[v], valid = 0;
    for (int i = 0; i < nvt; i++) {
      const int *c = m->tri + 3 * vt[vt_start[v] + i];
      if (c[0] != c[1] && c[1] != c[2] && c[2] != c[0]) vt[vt_start[v] + valid++] = vt[vt_start[v] + i];
    }
    if (valid > 1) s->nnonmanifold_vertex += vertex_is_pinched(m, vt + vt_start[v], valid, v, fan, fan_parent);
  }

  /* Duplicate triangles (same three vertex ids in any order). */
  for (int t = 0; t < nt; t++) {
    memcpy(triples + 3 * t, m->tri + 3 * t, 3 * sizeof(int));
    sort3(triples + 3 * t);
  }
  qsort(triples, (size_t)nt, 3 * sizeof(int), sorted_triple_cmp);
  for (int t = 1; t < nt; t++) s->nduplicate_tri += sorted_triple_cmp(triples + 3 * t, triples + 3 * (t - 1)) == 0;

done:
  free(edges);
  free(tri_parent);
  free(vert_parent);
  free(on_border);
  free(vt_start);
  free(vt);
  free(triples);
  free(fan);
  free(fan_parent);
  if (st) soup_topology_free(tp);
  return st;
}

/* ------------------------------------------------------------------ analysis */

hexi_status geom_mesh_inspect(hexi_mesh *mesh, const char *label, int progress_min_triangles, geom_mesh_inspection *out,
                              hexi_error *err) {
  memset(out, 0, sizeof *out);
  /* stages: analysis (self-intersections take the time), repair */
  hexi_progress pr = {0};
  if (progress_min_triangles > 0 && mesh->ntri >= progress_min_triangles) {
    hexi_progress_begin(&pr, label, 2);
    hexi_progress_update(&pr, 0);
  }
  hexi_mesh_bounds(mesh, out->lo, out->hi);
  hexi_status st = geom_mesh_analyse(mesh, &out->stats, err);
  if (!st) {
    if (pr.label) hexi_progress_update(&pr, 1);
    st = geom_mesh_repair(mesh, &out->repair, err);
  }
  if (pr.label && !st) hexi_progress_end(&pr);
  if (pr.label && st && pr.tty && !hexi_log_quiet()) fputc('\n', stderr); /* end the bar */
  return st;
}

hexi_status geom_mesh_analyse(const hexi_mesh *mesh, geom_mesh_stats *stats, hexi_error *err) {
  memset(stats, 0, sizeof *stats);
  hexi_status st = check_mesh(mesh, err);
  if (st) return st;
  soup_topology tp;
  if ((st = soup_topology_compute(mesh, &tp, err))) return st;
  *stats = tp.stats;
  soup_topology_free(&tp);
  if ((st = cgal_self_intersections(mesh, &stats->nself_intersection, &stats->ndegenerate_tri, err))) return st;
  stats->area = hexi_mesh_area(mesh);
  return HEXI_OK;
}

/* ------------------------------------------------------------------ repair */

/* A new mesh from a shim soup, with src's parts, unit and source; each triangle
 * takes the part of its source triangle. NULL when out of memory. */
static hexi_mesh *mesh_from_soup(const hexi_mesh *src, const cgal_soup *soup) {
  hexi_mesh *m = hexi_mesh_alloc(soup->nvert, soup->ntri, src->part_name[0]);
  if (!m) return NULL;
  char **names = realloc(m->part_name, sizeof(char *) * (size_t)src->npart);
  if (!names) {
    hexi_mesh_free(m);
    return NULL;
  }
  m->part_name = names;
  for (int p = 1; p < src->npart; p++) {
    m->part_name[p] = strdup(src->part_name[p]);
    m->npart = p + 1;
    if (!m->part_name[p]) {
      m->npart = p;
      hexi_mesh_free(m);
      return NULL;
    }
  }
  memcpy(m->vert, soup->vert, sizeof(double) * 3 * (size_t)soup->nvert);
  memcpy(m->tri, soup->tri, sizeof(int) * 3 * (size_t)soup->ntri);
  for (int t = 0; t < soup->ntri; t++) m->tri_part[t] = src->tri_part[soup->tri_src[t]];
  memcpy(m->source, src->source, sizeof m->source);
  memcpy(m->unit, src->unit, sizeof m->unit);
  m->unit_scale = src->unit_scale;
  return m;
}

/* 1 when triangle t of a runs the other way round from triangle s of b, whose
 * corners are at the same positions. */
static int runs_reversed(const hexi_mesh *a, int t, const hexi_mesh *b, int s) {
  const double *p0 = a->vert + 3 * a->tri[3 * t], *p1 = a->vert + 3 * a->tri[3 * t + 1];
  for (int i = 0; i < 3; i++)
    if (!memcmp(p0, b->vert + 3 * b->tri[3 * s + i], 3 * sizeof(double)))
      return memcmp(p1, b->vert + 3 * b->tri[3 * s + (i + 1) % 3], 3 * sizeof(double)) != 0;
  return 0;
}

hexi_status geom_mesh_repair(hexi_mesh *mesh, geom_repair_report *report, hexi_error *err) {
  memset(report, 0, sizeof *report);
  hexi_status st = check_mesh(mesh, err);
  if (st) return st;
  soup_topology tp;
  if ((st = soup_topology_compute(mesh, &tp, err))) return st;
  const geom_mesh_stats *s = &tp.stats;
  int good = s->consistent && !s->nnonmanifold_edge && !s->nnonmanifold_vertex && !s->nduplicate_tri &&
             !tp.ninvalid_tri && !s->ninward_component;
  soup_topology_free(&tp);
  if (good) return HEXI_OK;

  cgal_soup soup;
  cgal_repair_counts counts;
  if ((st = cgal_soup_repair(mesh, &soup, &counts, err))) return st;
  hexi_mesh *fixed = mesh_from_soup(mesh, &soup);
  if (!fixed) {
    cgal_soup_free(&soup);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory repairing the mesh", mesh_name(mesh));
  }
  /* CGAL orients each component consistently but either way round: turn closed
   * components outwards (positive volume) and let open ones keep the orientation
   * most of their triangles had. */
  if ((st = soup_topology_compute(fixed, &tp, err))) {
    cgal_soup_free(&soup);
    hexi_mesh_free(fixed);
    return st;
  }
  int ncomp = tp.stats.ncomponent;
  int *comp_ntri = calloc((size_t)(ncomp ? ncomp : 1), sizeof(int));
  int *comp_nrev = calloc((size_t)(ncomp ? ncomp : 1), sizeof(int));
  char *reversed = malloc((size_t)(fixed->ntri ? fixed->ntri : 1));
  if (!comp_ntri || !comp_nrev || !reversed) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory repairing the mesh", mesh_name(mesh));
    goto done;
  }
  for (int t = 0; t < fixed->ntri; t++) {
    reversed[t] = (char)runs_reversed(fixed, t, mesh, soup.tri_src[t]);
    comp_ntri[tp.tri_component[t]]++;
    comp_nrev[tp.tri_component[t]] += reversed[t];
  }
  for (int t = 0; t < fixed->ntri; t++) {
    int c = tp.tri_component[t];
    int closed = tp.component_nborder[c] == 0;
    int turn = closed ? tp.component_volume[c] < 0 : 2 * comp_nrev[c] > comp_ntri[c];
    if (turn) {
      int *v = fixed->tri + 3 * t, x = v[1];
      v[1] = v[2];
      v[2] = x;
      reversed[t] = !reversed[t];
    }
    report->nflipped += reversed[t];
  }
  for (int c = 0; c < ncomp; c++) {
    int closed = tp.component_nborder[c] == 0;
    int nrev = tp.component_volume[c] < 0 ? comp_ntri[c] - comp_nrev[c] : comp_nrev[c];
    if (closed && 2 * nrev > comp_ntri[c]) report->ncomponent_reversed++;
  }
  report->nvertex_merged = counts.nvertex_merged;
  report->ninvalid_removed = counts.ninvalid_removed;
  report->nduplicate_removed = counts.nduplicate_removed;
  report->nvertex_removed = counts.nvertex_removed;
  report->nvertex_split = counts.nvertex_split;
  report->changed = 1;
  /* Swap the repaired contents into the caller's mesh; free the old ones. */
  hexi_mesh old = *mesh;
  *mesh = *fixed;
  *fixed = old;
done:
  free(comp_ntri);
  free(comp_nrev);
  free(reversed);
  soup_topology_free(&tp);
  cgal_soup_free(&soup);
  hexi_mesh_free(fixed);
  return st;
}

static void describe_item(char *buf, size_t size, size_t *at, int count, const char *one, const char *many) {
  if (!count || *at >= size) return;
  int w = snprintf(buf + *at, size - *at, "%s%d %s", *at ? ", " : "", count, count == 1 ? one : many);
  if (w > 0) *at += (size_t)w;
}

char *geom_repair_report_describe(const geom_repair_report *r, char *buf, size_t size) {
  size_t at = 0;
  if (!size) return buf;
  buf[0] = '\0';
  describe_item(buf, size, &at, r->nvertex_merged, "vertex at the position of another merged",
                "vertices at the positions of others merged");
  describe_item(buf, size, &at, r->ninvalid_removed, "triangle using a vertex twice removed",
                "triangles using a vertex twice removed");
  describe_item(buf, size, &at, r->nduplicate_removed, "duplicate triangle removed", "duplicate triangles removed");
  describe_item(buf, size, &at, r->nvertex_removed, "unused vertex removed", "unused vertices removed");
  describe_item(buf, size, &at, r->nvertex_split, "vertex duplicated to separate non-manifold triangles",
                "vertices duplicated to separate non-manifold triangles");
  describe_item(buf, size, &at, r->nflipped, "triangle reversed to make the orientation consistent",
                "triangles reversed to make the orientation consistent");
  describe_item(buf, size, &at, r->ncomponent_reversed, "inside-out closed component turned outwards",
                "inside-out closed components turned outwards");
  if (!at) snprintf(buf, size, "nothing");
  return buf;
}

/* ------------------------------------------------------------------ closest points */

struct geom_closest {
  cgal_closest *tree;
};

geom_closest *geom_closest_create(const hexi_mesh *mesh, hexi_error *err) {
  if (check_mesh(mesh, err)) return NULL;
  if (mesh->ntri == 0) {
    hexi_fail(err, HEXI_EINPUT, "%s: the mesh has no triangles to find closest points on", mesh_name(mesh));
    return NULL;
  }
  geom_closest *c = calloc(1, sizeof *c);
  if (!c) {
    hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for the closest-point tree", mesh_name(mesh));
    return NULL;
  }
  if (cgal_closest_create(mesh, &c->tree, err)) {
    free(c);
    return NULL;
  }
  return c;
}

double geom_closest_query(const geom_closest *c, const double p[3], double out[3], int *tri) {
  return cgal_closest_query(c->tree, p, out, tri);
}

void geom_closest_destroy(geom_closest *c) {
  if (!c) return;
  cgal_closest_destroy(c->tree);
  free(c);
}

/* ------------------------------------------------------------------ normals, slicing, clipping */

hexi_status geom_mesh_vertex_normals(const hexi_mesh *mesh, double *normals, hexi_error *err) {
  hexi_status st = check_mesh(mesh, err);
  if (st) return st;
  return cgal_vertex_normals(mesh, normals, err);
}

void geom_polylines_free(geom_polylines *lines) {
  if (!lines) return;
  free(lines->offset);
  free(lines->point);
  free(lines->closed);
  memset(lines, 0, sizeof *lines);
}

hexi_status geom_mesh_slice(const hexi_mesh *mesh, const double point[3], const double normal[3],
                            geom_polylines *lines, hexi_error *err) {
  memset(lines, 0, sizeof *lines);
  hexi_status st = check_mesh(mesh, err);
  if (st || (st = check_plane(mesh, point, normal, err))) return st;
  return cgal_slice(mesh, point, normal, lines, err);
}

hexi_status geom_mesh_clip(const hexi_mesh *mesh, const double point[3], const double normal[3], int close_cut,
                           hexi_mesh **out, hexi_error *err) {
  *out = NULL;
  hexi_status st = check_mesh(mesh, err);
  if (st || (st = check_plane(mesh, point, normal, err))) return st;
  cgal_soup soup;
  if ((st = cgal_clip(mesh, point, normal, close_cut, &soup, err))) return st;
  *out = mesh_from_soup(mesh, &soup);
  cgal_soup_free(&soup);
  if (!*out) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for the clipped mesh", mesh_name(mesh));
  return HEXI_OK;
}

hexi_status geom_mesh_prepare(hexi_mesh *mesh, hexi_error *err) {
  geom_repair_report report;
  if (geom_mesh_repair(mesh, &report, err)) return err->status;
  if (report.changed) {
    char what[512];
    hexi_warn("%s: repaired before use: %s (see 'hexi mesh-info' for the mesh as given)", mesh->source,
              geom_repair_report_describe(&report, what, sizeof what));
  }
  return HEXI_OK;
}
