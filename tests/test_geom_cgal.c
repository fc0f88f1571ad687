/* geom, CGAL side: analysis, repair, closest points, normals, slicing, clipping, on meshes
 * made here whose answers are known in closed form. (hexi mesh-info: test_cmd_mesh_info.c.) */
#include "support.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "geom/geom.h"

#define PI HEXI_PI
#define EXACT 1e-12 /* relative round-off allowed on sums of a few dozen exact terms */

/* ------------------------------------------------------------------ meshes made here */

/* Axis-aligned cube of edge a with its lowest corner at lo, triangles counter-
 * clockwise seen from outside; face f (0 -z, 1 +z, 2 -y, 3 +x, 4 +y, 5 -x) holds
 * triangles 2f and 2f+1 and is part f when parts is set. */
static hexi_mesh *make_cube(double a, const double lo[3], int parts) {
  static const int tri[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  hexi_mesh *m = hexi_mesh_alloc(8, 12, "face0");
  assert_non_null(m);
  for (int v = 0; v < 8; v++) {
    int x = (v == 1 || v == 2 || v == 5 || v == 6), y = (v == 2 || v == 3 || v == 6 || v == 7), z = v >= 4;
    hexi_v3_set(m->vert + 3 * v, lo[0] + a * x, lo[1] + a * y, lo[2] + a * z);
  }
  memcpy(m->tri, tri, sizeof tri);
  if (parts) {
    m->part_name = realloc(m->part_name, 6 * sizeof(char *));
    for (int f = 1; f < 6; f++) {
      char name[16];
      snprintf(name, sizeof name, "face%d", f);
      m->part_name[f] = strdup(name);
    }
    m->npart = 6;
    for (int t = 0; t < 12; t++) m->tri_part[t] = t / 2;
  }
  snprintf(m->source, sizeof m->source, "test cube");
  return m;
}

/* Two meshes in one (b's triangles after a's, b's parts numbered after a's). */
static hexi_mesh *concat(const hexi_mesh *a, const hexi_mesh *b) {
  hexi_mesh *m = hexi_mesh_alloc(a->nvert + b->nvert, a->ntri + b->ntri, "a");
  assert_non_null(m);
  memcpy(m->vert, a->vert, sizeof(double) * 3 * (size_t)a->nvert);
  memcpy(m->vert + 3 * a->nvert, b->vert, sizeof(double) * 3 * (size_t)b->nvert);
  for (int t = 0; t < a->ntri; t++)
    for (int k = 0; k < 3; k++) m->tri[3 * t + k] = a->tri[3 * t + k];
  for (int t = 0; t < b->ntri; t++)
    for (int k = 0; k < 3; k++) m->tri[3 * (a->ntri + t) + k] = a->nvert + b->tri[3 * t + k];
  return m;
}

/* Open cylinder about the z axis, radius r, from z = 0 to z = length, nseg
 * segments around and nring intervals along, triangles facing outwards. */
static hexi_mesh *make_cylinder(double r, double length, int nseg, int nring) {
  hexi_mesh *m = hexi_mesh_alloc(nseg * (nring + 1), 2 * nseg * nring, "cylinder");
  assert_non_null(m);
  for (int i = 0; i <= nring; i++)
    for (int j = 0; j < nseg; j++) {
      double phi = 2 * PI * j / nseg;
      hexi_v3_set(m->vert + 3 * (i * nseg + j), r * cos(phi), r * sin(phi), length * i / nring);
    }
  int t = 0;
  for (int i = 0; i < nring; i++)
    for (int j = 0; j < nseg; j++) {
      int a = i * nseg + j, b = i * nseg + (j + 1) % nseg, c = a + nseg, d = b + nseg;
      int *q = m->tri + 6 * t++;
      q[0] = a, q[1] = b, q[2] = d, q[3] = a, q[4] = d, q[5] = c;
    }
  return m;
}

/* UV sphere of radius r about the origin: nlat bands, nlon segments, outward. */
static hexi_mesh *make_sphere(double r, int nlat, int nlon) {
  int nv = 2 + (nlat - 1) * nlon, nt = 2 * nlon * (nlat - 1);
  hexi_mesh *m = hexi_mesh_alloc(nv, nt, "sphere");
  assert_non_null(m);
  hexi_v3_set(m->vert, 0, 0, -r);
  hexi_v3_set(m->vert + 3 * (nv - 1), 0, 0, r);
  for (int i = 1; i < nlat; i++)
    for (int j = 0; j < nlon; j++) {
      double th = PI * i / nlat - PI / 2, phi = 2 * PI * j / nlon;
      hexi_v3_set(m->vert + 3 * (1 + (i - 1) * nlon + j), r * cos(th) * cos(phi), r * cos(th) * sin(phi), r * sin(th));
    }
  int t = 0;
  for (int j = 0; j < nlon; j++) {
    int *q = m->tri + 3 * t++;
    q[0] = 0, q[1] = 1 + (j + 1) % nlon, q[2] = 1 + j;
    q = m->tri + 3 * t++;
    q[0] = nv - 1, q[1] = 1 + (nlat - 2) * nlon + j, q[2] = 1 + (nlat - 2) * nlon + (j + 1) % nlon;
  }
  for (int i = 1; i < nlat - 1; i++)
    for (int j = 0; j < nlon; j++) {
      int a = 1 + (i - 1) * nlon + j, b = 1 + (i - 1) * nlon + (j + 1) % nlon, c = a + nlon, d = b + nlon;
      int *q = m->tri + 3 * t;
      q[0] = a, q[1] = b, q[2] = d, q[3] = a, q[4] = d, q[5] = c;
      t += 2;
    }
  return m;
}

/* Reverse the orientation of triangle t. */
static void reverse_triangle(hexi_mesh *m, int t) {
  int *q = m->tri + 3 * t, x = q[1];
  q[1] = q[2];
  q[2] = x;
}

static geom_mesh_stats analyse(const hexi_mesh *m) {
  geom_mesh_stats s;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_mesh_analyse(m, &s, &err), HEXI_OK);
  return s;
}

static void tri_normal(const hexi_mesh *m, int t, double n[3]) {
  double u[3], v[3];
  hexi_v3_sub(u, m->vert + 3 * m->tri[3 * t + 1], m->vert + 3 * m->tri[3 * t]);
  hexi_v3_sub(v, m->vert + 3 * m->tri[3 * t + 2], m->vert + 3 * m->tri[3 * t]);
  hexi_v3_cross(n, u, v);
  hexi_v3_normalize(n);
}

/* The cube face a unit outward normal belongs to (see make_cube), -1 if none. */
static int cube_face(const double n[3]) {
  static const double face_n[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  for (int f = 0; f < 6; f++)
    if (hexi_v3_dot(n, face_n[f]) > 1 - 1e-12) return f;
  return -1;
}

static const double origin[3] = {0, 0, 0};

/* ------------------------------------------------------------------ analysis */

static void closed_cube(void **state) {
  const double a = 0.1;
  hexi_mesh *m = make_cube(a, origin, 0);
  geom_mesh_stats s = analyse(m);
  assert_int_equal(s.ntri, 12);
  assert_int_equal(s.nvert, 8);
  assert_int_equal(s.ncomponent, 1);
  assert_true(s.closed);
  assert_int_equal(s.nborder_edge, 0);
  assert_int_equal(s.nborder_loop, 0);
  assert_true(s.consistent);
  assert_int_equal(s.nnonmanifold_edge, 0);
  assert_int_equal(s.nnonmanifold_vertex, 0);
  assert_int_equal(s.nself_intersection, 0);
  assert_int_equal(s.ninward_component, 0);
  assert_true(fabs(s.area - 6 * a * a) <= EXACT * 6 * a * a);
  assert_true(fabs(s.volume - a * a * a) <= EXACT * a * a * a);
  hexi_mesh_free(m);
}

static void open_cylinder(void **state) {
  const double r = 0.12, length = 0.20;
  const int nseg = 48;
  hexi_mesh *m = make_cylinder(r, length, nseg, 10);
  geom_mesh_stats s = analyse(m);
  assert_int_equal(s.ncomponent, 1);
  assert_false(s.closed);
  assert_int_equal(s.nborder_loop, 2);
  assert_int_equal(s.nborder_edge, 2 * nseg);
  assert_true(s.consistent);
  assert_true(isnan(s.volume));
  /* The polygonal prism has area nseg * chord * length exactly; it falls short of
   * 2 pi r L by the tessellation error 2 pi r L (1 - sin(pi/n) / (pi/n)). */
  double exact = 2 * PI * r * length, prism = nseg * 2 * r * sin(PI / nseg) * length;
  double tessellation = exact - prism;
  assert_true(fabs(s.area - prism) <= EXACT * prism);
  assert_true(fabs(s.area - exact) <= tessellation * (1 + 1e-9));
  assert_true(tessellation < 1e-3 * exact);
  hexi_mesh_free(m);
}

static void two_cubes(void **state) {
  const double far[3] = {0.5, 0, 0};
  hexi_mesh *a = make_cube(0.1, origin, 0), *b = make_cube(0.2, far, 0), *m = concat(a, b);
  geom_mesh_stats s = analyse(m);
  assert_int_equal(s.ncomponent, 2);
  assert_true(s.closed);
  assert_int_equal(s.nself_intersection, 0);
  assert_true(fabs(s.volume - (0.001 + 0.008)) <= EXACT * 0.009);
  hexi_mesh_free(a);
  hexi_mesh_free(b);
  hexi_mesh_free(m);
}

static void self_intersections(void **state) {
  /* Two cubes overlapping by half an edge in x, y and z: each cube's three faces
   * near the overlap cut three faces of the other. */
  const double shift[3] = {0.05, 0.05, 0.05};
  hexi_mesh *a = make_cube(0.1, origin, 0), *b = make_cube(0.1, shift, 0), *m = concat(a, b);
  geom_mesh_stats s = analyse(m);
  assert_true(s.nself_intersection > 0);
  assert_int_equal(s.ncomponent, 2);
  hexi_mesh_free(m);
  /* Two triangles crossing each other: exactly one pair. */
  m = hexi_mesh_alloc(6, 2, "x");
  const double v[18] = {-1, 0, -1, 1, 0, -1, 0, 0, 1, 0, -1, 0, 0, 1, 0, 0, 0.5, 2};
  const int t[6] = {0, 1, 2, 3, 4, 5};
  memcpy(m->vert, v, sizeof v);
  memcpy(m->tri, t, sizeof t);
  s = analyse(m);
  assert_int_equal(s.nself_intersection, 1);
  assert_int_equal(s.ncomponent, 2);
  assert_int_equal(s.nborder_loop, 2);
  /* Moved apart they do not intersect. */
  for (int k = 3; k < 6; k++) m->vert[3 * k] += 3;
  s = analyse(m);
  assert_int_equal(s.nself_intersection, 0);
  hexi_mesh_free(a);
  hexi_mesh_free(b);
  hexi_mesh_free(m);
}

static void nonmanifold(void **state) {
  /* Two cubes touching at one corner, welded there: one pinched vertex. */
  const double corner[3] = {0.1, 0.1, 0.1};
  hexi_mesh *a = make_cube(0.1, origin, 0), *b = make_cube(0.1, corner, 0), *m = concat(a, b);
  for (int t = 0; t < 3 * m->ntri; t++)
    if (m->tri[t] == 8) m->tri[t] = 6; /* b's vertex 0 is a's vertex 6 */
  geom_mesh_stats s = analyse(m);
  assert_int_equal(s.nnonmanifold_vertex, 1);
  assert_int_equal(s.nnonmanifold_edge, 0);
  assert_int_equal(s.ncomponent, 2);
  hexi_error err;
  hexi_error_clear(&err);
  geom_repair_report r;
  assert_int_equal(geom_mesh_repair(m, &r, &err), HEXI_OK);
  assert_true(r.changed);
  assert_int_equal(r.nvertex_split, 1);
  assert_int_equal(r.nflipped, 0);
  s = analyse(m);
  assert_int_equal(s.nnonmanifold_vertex, 0);
  assert_true(s.closed && s.consistent);
  assert_int_equal(s.ntri, 24);
  /* Three triangles on one edge: a non-manifold edge. */
  hexi_mesh *fin = hexi_mesh_alloc(5, 3, "fins");
  const double v[15] = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, -1, 0, 0};
  const int t[9] = {0, 1, 2, 0, 1, 3, 0, 1, 4};
  memcpy(fin->vert, v, sizeof v);
  memcpy(fin->tri, t, sizeof t);
  s = analyse(fin);
  assert_int_equal(s.nnonmanifold_edge, 1);
  assert_false(s.closed);
  hexi_mesh_free(a);
  hexi_mesh_free(b);
  hexi_mesh_free(m);
  hexi_mesh_free(fin);
}

/* ------------------------------------------------------------------ repair */

static void repair_leaves_good_mesh(void **state) {
  hexi_mesh *m = make_sphere(0.1, 12, 24);
  int ntri = m->ntri, nvert = m->nvert;
  int *tri = malloc(sizeof(int) * 3 * (size_t)ntri);
  double *vert = malloc(sizeof(double) * 3 * (size_t)nvert);
  memcpy(tri, m->tri, sizeof(int) * 3 * (size_t)ntri);
  memcpy(vert, m->vert, sizeof(double) * 3 * (size_t)nvert);
  hexi_error err;
  hexi_error_clear(&err);
  geom_repair_report r;
  assert_int_equal(geom_mesh_repair(m, &r, &err), HEXI_OK);
  assert_false(r.changed);
  assert_int_equal(m->ntri, ntri);
  assert_int_equal(m->nvert, nvert);
  assert_memory_equal(m->tri, tri, sizeof(int) * 3 * (size_t)ntri);
  assert_memory_equal(m->vert, vert, sizeof(double) * 3 * (size_t)nvert);
  char text[256];
  assert_string_equal(geom_repair_report_describe(&r, text, sizeof text), "nothing");
  free(tri);
  free(vert);
  hexi_mesh_free(m);
}

static void repair_flipped_triangles(void **state) {
  const double a = 0.1;
  hexi_mesh *m = make_cube(a, origin, 1);
  const int flip[] = {0, 5, 9};
  for (int i = 0; i < 3; i++) reverse_triangle(m, flip[i]);
  geom_mesh_stats s = analyse(m);
  assert_false(s.consistent);
  assert_true(s.ninconsistent_edge > 0);
  hexi_error err;
  hexi_error_clear(&err);
  geom_repair_report r;
  assert_int_equal(geom_mesh_repair(m, &r, &err), HEXI_OK);
  assert_true(r.changed);
  assert_int_equal(r.nflipped, 3);
  assert_int_equal(r.ncomponent_reversed, 0);
  assert_int_equal(r.nduplicate_removed, 0);
  char text[256];
  geom_repair_report_describe(&r, text, sizeof text);
  assert_non_null(strstr(text, "3 triangles reversed"));
  s = analyse(m);
  assert_true(s.consistent && s.closed);
  assert_int_equal(s.ntri, 12);
  assert_true(fabs(s.volume - a * a * a) <= EXACT * a * a * a);
  /* Every triangle faces out and still belongs to its face's part. */
  assert_int_equal(m->npart, 6);
  for (int t = 0; t < 12; t++) {
    double n[3];
    tri_normal(m, t, n);
    int f = cube_face(n);
    assert_true(f >= 0);
    assert_int_equal(m->tri_part[t], f);
  }
  hexi_mesh_free(m);
}

static void repair_open_mesh(void **state) {
  /* An open cylinder with 5 of its 480 triangles reversed: repair turns back those
   * five (the orientation most triangles have wins) and keeps the parts. */
  hexi_mesh *m = make_cylinder(0.12, 0.2, 48, 5);
  m->part_name = realloc(m->part_name, 2 * sizeof(char *));
  m->part_name[1] = strdup("upper");
  m->npart = 2;
  for (int t = 0; t < m->ntri; t++) m->tri_part[t] = m->vert[3 * m->tri[3 * t] + 2] > 0.1 - 1e-9;
  const int flip[] = {3, 77, 150, 151, 400};
  for (int i = 0; i < 5; i++) reverse_triangle(m, flip[i]);
  assert_false(analyse(m).consistent);
  hexi_error err;
  hexi_error_clear(&err);
  geom_repair_report r;
  assert_int_equal(geom_mesh_repair(m, &r, &err), HEXI_OK);
  assert_int_equal(r.nflipped, 5);
  assert_int_equal(r.nvertex_split, 0);
  geom_mesh_stats s = analyse(m);
  assert_true(s.consistent);
  assert_int_equal(s.ntri, 480);
  assert_int_equal(s.nborder_loop, 2);
  for (int t = 0; t < m->ntri; t++) {
    double n[3], radial[3];
    tri_normal(m, t, n);
    const double *a = m->vert + 3 * m->tri[3 * t];
    hexi_v3_set(radial, a[0], a[1], 0);
    assert_true(hexi_v3_dot(n, radial) > 0); /* faces outwards, as before */
    double lowest = fmin(a[2], fmin(m->vert[3 * m->tri[3 * t + 1] + 2], m->vert[3 * m->tri[3 * t + 2] + 2]));
    assert_int_equal(m->tri_part[t], lowest > 0.1 - 1e-9);
  }
  hexi_mesh_free(m);
}

static void repair_inside_out_and_duplicates(void **state) {
  /* A cube with every triangle reversed, and one triangle given twice. */
  hexi_mesh *c = make_cube(0.1, origin, 1);
  hexi_mesh *m = hexi_mesh_alloc(8, 13, "x");
  memcpy(m->vert, c->vert, sizeof(double) * 24);
  for (int t = 0; t < 12; t++) {
    m->tri[3 * t] = c->tri[3 * t];
    m->tri[3 * t + 1] = c->tri[3 * t + 2];
    m->tri[3 * t + 2] = c->tri[3 * t + 1];
  }
  memcpy(m->tri + 36, m->tri + 12, 3 * sizeof(int));
  geom_mesh_stats s = analyse(m);
  assert_true(s.consistent);
  assert_int_equal(s.ninward_component, 1);
  assert_int_equal(s.nduplicate_tri, 1);
  assert_int_equal(s.nnonmanifold_edge, 3);
  hexi_error err;
  hexi_error_clear(&err);
  geom_repair_report r;
  assert_int_equal(geom_mesh_repair(m, &r, &err), HEXI_OK);
  assert_int_equal(r.nduplicate_removed, 1);
  assert_int_equal(r.nflipped, 12);
  assert_int_equal(r.ncomponent_reversed, 1);
  s = analyse(m);
  assert_int_equal(s.ntri, 12);
  assert_true(s.closed && s.consistent);
  assert_int_equal(s.ninward_component, 0);
  assert_true(s.volume > 0);
  hexi_mesh_free(c);
  hexi_mesh_free(m);
}

/* ------------------------------------------------------------------ closest points, normals */

static void closest_on_sphere(void **state) {
  const double r = 0.1;
  const int nlat = 64, nlon = 128;
  hexi_mesh *m = make_sphere(r, nlat, nlon);
  hexi_error err;
  hexi_error_clear(&err);
  geom_closest *c = geom_closest_create(m, &err);
  assert_non_null(c);
  /* The polyhedron lies inside the sphere and within sagitta r (1 - cos theta) of
   * it, theta the angular half-diagonal of the largest face. */
  double theta = 0.5 * hypot(PI / nlat, 2 * PI / nlon), sagitta = r * (1 - cos(theta));
  srand(11);
  for (int i = 0; i < 200; i++) {
    double d[3] = {rand() / (double)RAND_MAX - 0.5, rand() / (double)RAND_MAX - 0.5, rand() / (double)RAND_MAX - 0.5};
    if (hexi_v3_normalize(d) < 0.1) continue;
    double radius = (i % 2) ? 0.25 : 0.04, p[3], out[3];
    hexi_v3_scale(p, d, radius);
    int tri = -1;
    double dist = geom_closest_query(c, p, out, &tri);
    double analytic = fabs(radius - r);
    assert_true(tri >= 0 && tri < m->ntri);
    assert_true(fabs(dist - hexi_v3_norm((double[3]){p[0] - out[0], p[1] - out[1], p[2] - out[2]})) < 1e-15);
    assert_true(dist >= analytic - sagitta - 1e-15 && dist <= analytic + sagitta + 1e-15);
    assert_true(hexi_v3_norm(out) <= r + 1e-15 && hexi_v3_norm(out) >= r - sagitta);
    assert_true(test_angle(out, p) < 2 * theta);
  }
  geom_closest_destroy(c);
  geom_closest_destroy(NULL);
  hexi_mesh_free(m);
}

static void closest_on_plane(void **state) {
  /* Flat plate [-1,1]^2 at z = 0 of 20 x 20 squares. */
  const int n = 20;
  hexi_mesh *m = hexi_mesh_alloc((n + 1) * (n + 1), 2 * n * n, "plate");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) hexi_v3_set(m->vert + 3 * (i * (n + 1) + j), -1 + 2.0 * j / n, -1 + 2.0 * i / n, 0);
  for (int i = 0, t = 0; i < n; i++)
    for (int j = 0; j < n; j++, t += 2) {
      int a = i * (n + 1) + j, b = a + 1, c2 = a + n + 1, d = c2 + 1;
      int q[6] = {a, b, d, a, d, c2};
      memcpy(m->tri + 3 * t, q, sizeof q);
    }
  hexi_error err;
  hexi_error_clear(&err);
  geom_closest *c = geom_closest_create(m, &err);
  assert_non_null(c);
  double out[3];
  const double p[3] = {0.3141, -0.2718, 0.05}, q[3] = {2, 0.5, -1};
  assert_true(fabs(geom_closest_query(c, p, out, NULL) - 0.05) < 1e-15);
  assert_true(fabs(out[0] - p[0]) < 1e-15 && fabs(out[1] - p[1]) < 1e-15 && fabs(out[2]) < 1e-15);
  assert_true(fabs(geom_closest_query(c, q, out, NULL) - sqrt(2.0)) < 1e-14);
  assert_true(fabs(out[0] - 1) < 1e-15 && fabs(out[1] - 0.5) < 1e-15);
  geom_closest_destroy(c);
  hexi_mesh_free(m);
}

static void vertex_normals(void **state) {
  hexi_error err;
  hexi_error_clear(&err);
  hexi_mesh *m = make_cube(0.1, origin, 0);
  double normals[8 * 3], centre[3] = {0.05, 0.05, 0.05};
  assert_int_equal(geom_mesh_vertex_normals(m, normals, &err), HEXI_OK);
  for (int v = 0; v < 8; v++) {
    double out[3];
    hexi_v3_sub(out, m->vert + 3 * v, centre); /* corner normals point along the diagonal */
    assert_true(test_angle(normals + 3 * v, out) < 1e-9);
    assert_true(fabs(hexi_v3_norm(normals + 3 * v) - 1) < 1e-12);
  }
  hexi_mesh_free(m);
  m = make_sphere(0.1, 24, 48);
  double *sn = malloc(sizeof(double) * 3 * (size_t)m->nvert);
  assert_int_equal(geom_mesh_vertex_normals(m, sn, &err), HEXI_OK);
  for (int v = 0; v < m->nvert; v++) assert_true(test_angle(sn + 3 * v, m->vert + 3 * v) < PI / 24);
  free(sn);
  /* An inconsistent mesh is refused with a message saying what to do. */
  reverse_triangle(m, 0);
  sn = malloc(sizeof(double) * 3 * (size_t)m->nvert);
  assert_int_equal(geom_mesh_vertex_normals(m, sn, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "repair"));
  free(sn);
  hexi_mesh_free(m);
}

/* ------------------------------------------------------------------ slicing, clipping */

static void slice_cylinder(void **state) {
  const double r = 0.12, length = 0.2;
  const int nseg = 36;
  hexi_mesh *m = make_cylinder(r, length, nseg, 4);
  hexi_error err;
  hexi_error_clear(&err);
  geom_polylines lines;
  const double point[3] = {0, 0, 0.0625}, normal[3] = {0, 0, 2};
  assert_int_equal(geom_mesh_slice(m, point, normal, &lines, &err), HEXI_OK);
  assert_int_equal(lines.npolyline, 1);
  assert_true(lines.closed[0]);
  /* The plane cuts each of the nseg vertical edges (at radius r) and each diagonal
   * (between r cos(pi/n) and r). */
  assert_int_equal(lines.offset[1] - lines.offset[0], 2 * nseg);
  for (int i = 0; i < lines.npoint; i++) {
    const double *p = lines.point + 3 * i;
    double radius = hypot(p[0], p[1]);
    assert_true(fabs(p[2] - 0.0625) < 1e-15);
    assert_true(radius <= r * (1 + 1e-12) && radius >= r * cos(PI / nseg) * (1 - 1e-12));
  }
  geom_polylines_free(&lines);
  geom_polylines_free(NULL);
  /* A zero normal is bad input. */
  const double zero[3] = {0, 0, 0};
  assert_int_equal(geom_mesh_slice(m, point, zero, &lines, &err), HEXI_EINPUT);
  hexi_mesh_free(m);
}

static void clip_cube(void **state) {
  const double a = 0.1, point[3] = {0.05, 0.05, 0.05}, up[3] = {0, 0, 1};
  hexi_mesh *m = make_cube(a, origin, 1);
  hexi_error err;
  hexi_error_clear(&err);
  /* Surface clipping keeps the upper half of the surface: the top and half of each side. */
  hexi_mesh *top = NULL;
  assert_int_equal(geom_mesh_clip(m, point, up, 0, &top, &err), HEXI_OK);
  geom_mesh_stats s = analyse(top);
  assert_true(fabs(s.area - 3 * a * a) <= EXACT * 3 * a * a);
  assert_false(s.closed);
  assert_int_equal(s.nborder_loop, 1);
  assert_true(s.consistent);
  double lo[3], hi[3];
  hexi_mesh_bounds(top, lo, hi);
  assert_true(fabs(lo[2] - 0.05) < 1e-15 && fabs(hi[2] - a) < 1e-15);
  assert_int_equal(top->npart, 6);
  for (int t = 0; t < top->ntri; t++) {
    double n[3];
    tri_normal(top, t, n);
    assert_int_equal(top->tri_part[t], cube_face(n));
  }
  /* Volume clipping (capped) keeps half the volume, closed, area 4 a^2. */
  hexi_mesh *half = NULL;
  const double down[3] = {0, 0, -1};
  assert_int_equal(geom_mesh_clip(m, point, down, 1, &half, &err), HEXI_OK);
  s = analyse(half);
  assert_true(s.closed && s.consistent);
  assert_true(fabs(s.volume - a * a * a / 2) <= EXACT * a * a * a);
  assert_true(fabs(s.area - 4 * a * a) <= EXACT * 4 * a * a);
  hexi_mesh_bounds(half, lo, hi);
  assert_true(fabs(hi[2] - 0.05) < 1e-15 && fabs(lo[2]) < 1e-15);
  hexi_mesh_free(top);
  hexi_mesh_free(half);
  /* Two overlapping cubes intersect each other at the plane: refused as bad input. */
  const double shift[3] = {0.05, 0.05, 0.05};
  hexi_mesh *b = make_cube(a, shift, 0), *both = concat(m, b), *cut = NULL;
  const double mid[3] = {0, 0, 0.075};
  assert_int_equal(geom_mesh_clip(both, mid, up, 0, &cut, &err), HEXI_EINPUT);
  assert_null(cut);
  assert_non_null(strstr(err.msg, "intersects itself"));
  hexi_mesh_free(b);
  hexi_mesh_free(both);
  hexi_mesh_free(m);
}

static void bad_input(void **state) {
  hexi_mesh *m = make_cube(0.1, origin, 0);
  m->vert[4] = NAN;
  hexi_error err;
  hexi_error_clear(&err);
  geom_mesh_stats s;
  assert_int_equal(geom_mesh_analyse(m, &s, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "test cube"));
  assert_non_null(strstr(err.msg, "vertex 1"));
  geom_repair_report r;
  hexi_error_clear(&err);
  assert_int_equal(geom_mesh_repair(m, &r, &err), HEXI_EINPUT);
  hexi_error_clear(&err);
  assert_null(geom_closest_create(m, &err));
  assert_int_equal(err.status, HEXI_EINPUT);
  hexi_mesh_free(m);
}

/* ------------------------------------------------------------------ hexi mesh-info */



int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(closed_cube),
      cmocka_unit_test(open_cylinder),
      cmocka_unit_test(two_cubes),
      cmocka_unit_test(self_intersections),
      cmocka_unit_test(nonmanifold),
      cmocka_unit_test(repair_leaves_good_mesh),
      cmocka_unit_test(repair_flipped_triangles),
      cmocka_unit_test(repair_open_mesh),
      cmocka_unit_test(repair_inside_out_and_duplicates),
      cmocka_unit_test(closest_on_sphere),
      cmocka_unit_test(closest_on_plane),
      cmocka_unit_test(vertex_normals),
      cmocka_unit_test(slice_cylinder),
      cmocka_unit_test(clip_cube),
      cmocka_unit_test(bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
