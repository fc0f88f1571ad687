/* geom: contact frames on analytic cuffs and seats, nodes on the limb, axis fit.
 * Every expected value comes from the analytic surface, not from hexi. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "geom/geom.h"
#include "reports/reports.h"

#define PI HEXI_PI
#define DEG HEXI_DEG

static const double R = 0.12, LEN = 0.20;

/* An open cylinder r = 0.12 m, length 0.2 m about -z from z = 0; 96 segments
 * put vertices on every 15 deg line. */
static hexi_mesh *open_cylinder(double radius, double length, double extent, double thickness, int nseg) {
  geom_cuff_shape c = {radius, radius, 1, extent, length, thickness, 0, nseg, 4};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_cuff(&c, &m, &err), HEXI_OK);
  return m;
}

static geom_cuff_options cuff_opts(const char *name) {
  geom_cuff_options o = {name, {{0, 0, 0}, {0, 0, -1}}, 0, {0, 0, 0}, 15, 0, 360, 0.018, 2};
  return o;
}

static void sample_cuff(const hexi_mesh *m, const geom_cuff_options *o, hexi_frameset *set, geom_sample_stats *st) {
  geom_scene *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_scene_create(m, &s, &err), HEXI_OK);
  hexi_frameset_init(set);
  int rc = geom_cuff_frames(s, o, set, st, &err);
  if (rc) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(rc, HEXI_OK);
  geom_scene_destroy(s);
}

static void assert_orthonormal(const hexi_frame *f) {
  double c[3];
  assert_true(fabs(hexi_v3_norm(f->n) - 1) < 1e-9);
  assert_true(fabs(hexi_v3_norm(f->t) - 1) < 1e-9);
  assert_true(fabs(hexi_v3_norm(f->b) - 1) < 1e-9);
  assert_true(fabs(hexi_v3_dot(f->n, f->t)) < 1e-9);
  assert_true(fabs(hexi_v3_dot(f->n, f->b)) < 1e-9);
  assert_true(fabs(hexi_v3_dot(f->t, f->b)) < 1e-9);
  hexi_v3_cross(c, f->n, f->t);
  for (int k = 0; k < 3; k++) assert_true(fabs(c[k] - f->b[k]) < 1e-9);
}

/* Direction from o perpendicular onto the z axis. */
static void towards_z_axis(const double o[3], double d[3]) {
  hexi_v3_set(d, -o[0], -o[1], 0);
  hexi_v3_normalize(d);
}

static void check_open_cylinder(const hexi_frameset *set) {
  assert_int_equal(set->nframe, 24 * 11);
  double total = 0, cell = R * (15 * DEG) * 0.018; /* 5.65 cm^2 */
  for (int i = 0; i < set->nframe; i++) {
    const hexi_frame *f = &set->frame[i];
    assert_int_equal(f->line, i / 11);
    assert_int_equal(f->node, i % 11);
    assert_true(fabs(f->angle_deg - 15 * f->line) < 1e-12);
    assert_true(fabs(hypot(f->o[0], f->o[1]) - R) < 0.5e-3);
    double to_axis[3], down[3] = {0, 0, -1};
    towards_z_axis(f->o, to_axis);
    assert_true(test_angle(f->n, to_axis) < 0.5 * DEG);
    assert_true(test_angle(f->t, down) < 0.5 * DEG);
    assert_orthonormal(f);
    if (f->node > 0 && f->node < 10) assert_true(fabs(f->area - cell) < 0.02 * cell);
    total += f->area;
  }
  assert_true(fabs(total - 2 * PI * R * LEN) < 0.01 * 2 * PI * R * LEN);
  char name[96];
  snprintf(name, sizeof name, "cyl_L%d_N%d", 3, 7);
  assert_string_equal(set->frame[3 * 11 + 7].name, name);
}

static void open_cylinder_given_axis(void **state) {
  hexi_mesh *m = open_cylinder(R, LEN, 360, 0, 96);
  geom_cuff_options o = cuff_opts("cyl");
  hexi_frameset set;
  geom_sample_stats st;
  sample_cuff(m, &o, &set, &st);
  assert_int_equal(st.nline, 24);
  assert_int_equal(st.nline_skipped, 0);
  assert_int_equal(st.nmissed, 0);
  check_open_cylinder(&set);
  /* the thread count does not change the result */
  hexi_frameset one;
  o.nthread = 1;
  sample_cuff(m, &o, &one, &st);
  assert_int_equal(one.nframe, set.nframe);
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *a = &one.frame[i], *b = &set.frame[i];
    assert_string_equal(a->name, b->name);
    assert_memory_equal(a->o, b->o, sizeof a->o);
    assert_memory_equal(a->n, b->n, sizeof a->n);
    assert_memory_equal(a->t, b->t, sizeof a->t);
    assert_true(a->area == b->area);
  }
  hexi_frameset_free(&one);
  hexi_frameset_free(&set);
  hexi_mesh_free(m);
}

/* Triangles flipped at random change no frame: normals are turned towards the
 * axis and smoothing turns flipped neighbours round. */
static void flipped_triangles(void **state) {
  hexi_mesh *m = open_cylinder(R, LEN, 360, 0, 96);
  geom_cuff_options o = cuff_opts("cyl");
  hexi_frameset a, b;
  geom_sample_stats st;
  sample_cuff(m, &o, &a, &st);
  srand(3);
  for (int f = 0; f < m->ntri; f++)
    if (rand() % 2) {
      int t = m->tri[3 * f + 1];
      m->tri[3 * f + 1] = m->tri[3 * f + 2];
      m->tri[3 * f + 2] = t;
    }
  sample_cuff(m, &o, &b, &st);
  check_open_cylinder(&b);
  assert_int_equal(a.nframe, b.nframe);
  for (int i = 0; i < a.nframe; i++) {
    assert_true(test_angle(a.frame[i].n, b.frame[i].n) < 1e-6);
    for (int k = 0; k < 3; k++) assert_true(fabs(a.frame[i].o[k] - b.frame[i].o[k]) < 1e-12);
  }
  hexi_frameset_free(&a);
  hexi_frameset_free(&b);
  hexi_mesh_free(m);
}

/* The same cylinder written in millimetres and read back with --unit mm gives
 * the same frames in metres. */
static void open_cylinder_in_millimetres(void **state) {
  hexi_mesh *m = open_cylinder(R, LEN, 360, 0, 96);
  hexi_error err;
  hexi_error_clear(&err);
  const char *path = test_tmp("cyl-mm.stl");
  assert_int_equal(report_mesh_stl(m, path, "mm", &err), HEXI_OK);
  cadin_mesh_options mo = {"mm", NULL};
  hexi_mesh *mm = NULL;
  assert_int_equal(cadin_mesh_load(path, &mo, &mm, &err), HEXI_OK);
  geom_cuff_options o = cuff_opts("cyl");
  hexi_frameset a, b;
  geom_sample_stats st;
  sample_cuff(m, &o, &a, &st);
  sample_cuff(mm, &o, &b, &st);
  check_open_cylinder(&b);
  assert_int_equal(a.nframe, b.nframe);
  for (int i = 0; i < a.nframe; i++) {
    assert_string_equal(a.frame[i].name, b.frame[i].name);
    for (int k = 0; k < 3; k++) {
      assert_true(fabs(a.frame[i].o[k] - b.frame[i].o[k]) < 1e-6); /* float STL: ~1e-8 m */
      assert_true(fabs(a.frame[i].n[k] - b.frame[i].n[k]) < 1e-6);
    }
    assert_true(fabs(a.frame[i].area - b.frame[i].area) < 1e-6 * a.frame[i].area + 1e-12);
  }
  hexi_frameset_free(&a);
  hexi_frameset_free(&b);
  hexi_mesh_free(mm);
  hexi_mesh_free(m);
}

/* A half cuff (180 deg, 4 mm thick): 13 lines, the two edge lines included,
 * area pi r L. */
static void half_cuff(void **state) {
  hexi_mesh *m = open_cylinder(R, LEN, 180, 0.004, 48);
  geom_cuff_options o = cuff_opts("half");
  hexi_frameset set;
  geom_sample_stats st;
  sample_cuff(m, &o, &set, &st);
  assert_int_equal(st.nline, 24);
  assert_int_equal(st.nline - st.nline_skipped, 13);
  /* 0 deg points into the opening, at -x */
  assert_true(st.ref[0] < -0.999999);
  assert_int_equal(set.nframe, 13 * 11);
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    assert_true(f->o[0] > -1e-6); /* on the shell: x >= 0 */
    assert_true(fabs(hypot(f->o[0], f->o[1]) - R) < 0.5e-3);
    assert_orthonormal(f);
  }
  double total = hexi_frameset_area(&set);
  assert_true(fabs(total - PI * R * LEN) < 0.01 * PI * R * LEN);
  /* --front +y: 0 deg on the shell's edge, lines 0..180 deg on the shell */
  hexi_frameset fr;
  o.has_front = 1;
  hexi_v3_set(o.front, 0, 1, 0);
  sample_cuff(m, &o, &fr, &st);
  assert_int_equal(fr.nframe, 13 * 11);
  assert_int_equal(fr.frame[0].line, 0);
  assert_true(fabs(fr.frame[0].o[0]) < 0.5e-3 && fabs(fr.frame[0].o[1] - R) < 0.5e-3);
  assert_int_equal(fr.frame[fr.nframe - 1].line, 12);
  assert_true(fabs(fr.frame[fr.nframe - 1].o[1] + R) < 0.5e-3);
  hexi_frameset_free(&fr);
  o.has_front = 0;
  /* --from/--to: a quarter of the half cuff */
  hexi_frameset q;
  o.from_deg = 90;
  o.to_deg = 180;
  sample_cuff(m, &o, &q, &st);
  assert_int_equal(st.nline, 7);
  assert_true(fabs(hexi_frameset_area(&q) - 0.5 * PI * R * LEN) < 0.01 * 0.5 * PI * R * LEN);
  hexi_frameset_free(&q);
  hexi_frameset_free(&set);
  hexi_mesh_free(m);
}

/* A conical cuff, r 0.12 m -> 0.10 m over 0.2 m. */
static void cone_cuff(void **state) {
  const double r0 = 0.12, r1 = 0.10;
  geom_cuff_shape c = {r0, r0, r1 / r0, 360, LEN, 0, 0, 96, 1};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_cuff(&c, &m, &err), HEXI_OK);
  geom_cuff_options o = cuff_opts("cone");
  hexi_frameset set;
  geom_sample_stats st;
  sample_cuff(m, &o, &set, &st);
  assert_int_equal(set.nframe, 24 * 11);
  double slope = (r1 - r0) / LEN; /* dr/ds along -z */
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    double s = -f->o[2], rho = hypot(f->o[0], f->o[1]);
    assert_true(fabs(rho - (r0 + slope * s)) < 0.5e-3);
    double er[3] = {f->o[0] / rho, f->o[1] / rho, 0}, n[3], gen[3];
    /* outward normal of rho = r(s) is e_r - r'(s) e_s with e_s = -z */
    hexi_v3_set(n, -er[0], -er[1], -slope);
    hexi_v3_normalize(n);
    hexi_v3_set(gen, slope * er[0], slope * er[1], -1); /* the generator, proximal->distal */
    hexi_v3_normalize(gen);
    assert_true(test_angle(f->n, n) < 0.5 * DEG);
    assert_true(test_angle(f->t, gen) < 0.5 * DEG);
    assert_orthonormal(f);
  }
  double slant = hypot(LEN, r0 - r1), area = PI * (r0 + r1) * slant;
  assert_true(fabs(hexi_frameset_area(&set) - area) < 0.01 * area);
  hexi_frameset_free(&set);
  hexi_mesh_free(m);
}

/* Ellipse perimeter (Ramanujan's second approximation, relative error ~1e-10 here). */
static double ellipse_perimeter(double a, double b) {
  double h = (a - b) * (a - b) / ((a + b) * (a + b));
  return PI * (a + b) * (1 + 3 * h / (10 + sqrt(4 - 3 * h)));
}

static void elliptic_cuff(void **state) {
  const double a = 0.08, b = 0.06, len = 0.1;
  geom_cuff_shape c = {a, b, 1, 360, len, 0, 0, 240, 1};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_cuff(&c, &m, &err), HEXI_OK);
  geom_cuff_options o = cuff_opts("ell");
  o.every_deg = 10;
  o.spacing = 0.01;
  hexi_frameset set;
  geom_sample_stats st;
  sample_cuff(m, &o, &set, &st);
  assert_int_equal(set.nframe, 36 * 10);
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    double x = f->o[0], y = f->o[1];
    /* on the ellipse: its implicit value within 0.5 mm of radial distance */
    assert_true(fabs(sqrt(x * x / (a * a) + y * y / (b * b)) - 1) < 0.5e-3 / a);
    /* the line's direction: angles turn right-handed about the axis (-z), from +x */
    double th = f->angle_deg * DEG, dir[3] = {cos(th), -sin(th), 0}, at[3] = {x, y, 0};
    assert_true(test_angle(at, dir) < 1e-6);
    double n[3] = {-x / (a * a), -y / (b * b), 0};
    hexi_v3_normalize(n);
    assert_true(test_angle(f->n, n) < 0.5 * DEG);
    assert_orthonormal(f);
  }
  double area = ellipse_perimeter(a, b) * len;
  assert_true(fabs(hexi_frameset_area(&set) - area) < 0.01 * area);
  hexi_frameset_free(&set);
  hexi_mesh_free(m);
}

/* Rotate x about the x axis by ax, then about z by az, then translate. */
static void place(double x[3], double ax, double az, const double shift[3]) {
  double y = x[1] * cos(ax) - x[2] * sin(ax), z = x[1] * sin(ax) + x[2] * cos(ax);
  double x1 = x[0] * cos(az) - y * sin(az), y1 = x[0] * sin(az) + y * cos(az);
  hexi_v3_set(x, x1 + shift[0], y1 + shift[1], z + shift[2]);
}

static void fitted_axis_of_tilted_cylinder(void **state) {
  const double radius = 0.1, ax = 25 * DEG, az = 10 * DEG, shift[3] = {0.03, -0.02, 0.5};
  geom_cuff_shape c = {radius, radius, 1, 200, 0.15, 0.004, 0, 96, 4};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_cuff(&c, &m, &err), HEXI_OK);
  for (int i = 0; i < m->nvert; i++) place(m->vert + 3 * i, ax, az, shift);
  double p_true[3] = {0, 0, 0}, d_true[3] = {0, 0, -1}, origin[3] = {0, 0, 0};
  place(p_true, ax, az, shift);
  place(d_true, ax, az, origin);
  geom_scene *s = NULL;
  assert_int_equal(geom_scene_create(m, &s, &err), HEXI_OK);
  geom_axis fit;
  double r = 0, rms = 0;
  assert_int_equal(geom_fit_axis(s, &fit, &r, &rms, &err), HEXI_OK);
  assert_true(test_angle(fit.d, d_true) < 0.2 * DEG);
  assert_true(fabs(r - radius) < 0.5e-3);
  double q[3], x[3];
  hexi_v3_sub(q, fit.p, p_true);
  hexi_v3_cross(x, q, d_true);
  assert_true(hexi_v3_norm(x) < 0.5e-3);
  geom_scene_destroy(s);
  hexi_mesh_free(m);
}

/* A conical partial cuff (a thigh cuff) tilted in space: the fitted axis is the
 * cone's, and sampling from it covers the whole inner surface. */
static void fitted_axis_of_tilted_cone(void **state) {
  const double r0 = 0.08, r1 = 0.072, len = 0.16, ext = 150, ax = -15 * DEG, az = 40 * DEG,
               shift[3] = {-0.1, 0.2, 0.9};
  geom_cuff_shape c = {r0, r0, r1 / r0, ext, len, 0.004, 0, 80, 16};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_cuff(&c, &m, &err), HEXI_OK);
  for (int i = 0; i < m->nvert; i++) place(m->vert + 3 * i, ax, az, shift);
  double d_true[3] = {0, 0, -1}, origin[3] = {0, 0, 0};
  place(d_true, ax, az, origin);
  geom_scene *s = NULL;
  assert_int_equal(geom_scene_create(m, &s, &err), HEXI_OK);
  geom_cuff_options o = cuff_opts("thigh");
  double r = 0, rms = 0;
  assert_int_equal(geom_fit_axis(s, &o.axis, &r, &rms, &err), HEXI_OK);
  assert_true(test_angle(o.axis.d, d_true) < 0.2 * DEG);
  assert_true(rms < 0.1e-3);
  hexi_frameset set;
  hexi_frameset_init(&set);
  geom_sample_stats st;
  assert_int_equal(geom_cuff_frames(s, &o, &set, &st, &err), HEXI_OK);
  double area = ext / 360 * PI * (r0 + r1) * hypot(len, r0 - r1);
  assert_true(fabs(hexi_frameset_area(&set) - area) < 0.01 * area);
  hexi_frameset_free(&set);
  geom_scene_destroy(s);
  hexi_mesh_free(m);
}

/* Build a seat shape and its scene (caller frees both). */
static geom_scene *seat_scene(const geom_seat_shape *sh, hexi_mesh **m) {
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_seat(sh, m, &err), HEXI_OK);
  geom_scene *s = NULL;
  assert_int_equal(geom_scene_create(*m, &s, &err), HEXI_OK);
  return s;
}

static void sample_seat(const geom_scene *s, const geom_seat_options *o, hexi_frameset *set, geom_sample_stats *st) {
  hexi_error err;
  hexi_error_clear(&err);
  hexi_frameset_init(set);
  assert_int_equal(geom_seat_frames(s, o, set, st, &err), HEXI_OK);
}

static void seat_flat_plate(void **state) {
  geom_seat_shape sh = {0.4, 0.2, 0, 0, 0, 0.01, 4, 2};
  hexi_mesh *m = NULL;
  geom_scene *s = seat_scene(&sh, &m);
  geom_seat_options o = {"plate", {0, 0, 1}, {1, 0, 0}, 40, 20, 0, 0, 60, 2};
  hexi_frameset set;
  geom_sample_stats st;
  sample_seat(s, &o, &set, &st);
  assert_int_equal(set.nframe, 800);
  assert_int_equal(st.nmissed, 0);
  double up[3] = {0, 0, 1}, rear[3] = {-1, 0, 0}, right[3] = {0, -1, 0};
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    int row = i / 20, col = i % 20;
    assert_int_equal(f->line, row);
    assert_int_equal(f->node, col);
    assert_true(isnan(f->angle_deg));
    assert_true(fabs(f->o[0] - (0.2 - 0.005 - 0.01 * row)) < 1e-12); /* row 0 at the front */
    assert_true(fabs(f->o[1] - (0.1 - 0.005 - 0.01 * col)) < 1e-12); /* columns along b */
    assert_true(fabs(f->o[2]) < 1e-12);
    assert_true(test_angle(f->n, up) < 1e-9);
    assert_true(test_angle(f->t, rear) < 1e-9);
    assert_true(test_angle(f->b, right) < 1e-9);
    assert_true(fabs(f->area - 1e-4) < 1e-12);
  }
  assert_string_equal(set.frame[20 * 3 + 5].name, "plate_R3_C5");
  assert_true(fabs(hexi_frameset_area(&set) - 0.08) < 1e-9);
  /* mat-sized cells centred on the seat: 10 x 5 cells of 2 cm */
  hexi_frameset cells;
  geom_seat_options oc = {"plate", {0, 0, 1}, {1, 0, 0}, 10, 5, 0.02, 0.02, 60, 2};
  sample_seat(s, &oc, &cells, &st);
  assert_int_equal(cells.nframe, 50);
  assert_true(fabs(cells.frame[0].o[0] - 0.09) < 1e-12 && fabs(cells.frame[0].o[1] - 0.04) < 1e-12);
  /* a grid larger than the seat drops (and counts) the cells beside it */
  geom_seat_options big = {"plate", {0, 0, 1}, {1, 0, 0}, 10, 10, 0.05, 0.05, 60, 2};
  hexi_frameset_free(&cells);
  sample_seat(s, &big, &cells, &st);
  assert_int_equal(cells.nframe, 8 * 4);
  assert_int_equal(st.nmissed, 100 - 32);
  hexi_frameset_free(&cells);
  hexi_frameset_free(&set);
  geom_scene_destroy(s);
  hexi_mesh_free(m);
}

/* Curved, concave, inclined seat: every frame lies on the analytic top surface
 * and is tangent to it; on the level open seat the areas add up to the surface area. */
static void seat_curved(void **state) {
  const double len = 0.205, wid = 0.115, kappa = 4, conc = 0.01, incl = 10 * DEG;
  geom_seat_shape sh = {len, wid, kappa, conc, 10, 0.01, 82, 46};
  hexi_mesh *m = NULL;
  geom_scene *s = seat_scene(&sh, &m);
  geom_seat_options o = {"seat", {0, 0, 1}, {1, 0, 0}, 40, 20, 0, 0, 60, 2};
  hexi_frameset set;
  geom_sample_stats st;
  sample_seat(s, &o, &set, &st);
  assert_true(set.nframe > 700);
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    /* back to the seat's own coordinates (undo the inclination) */
    double x = f->o[0] * cos(incl) + f->o[2] * sin(incl), y = f->o[1], z = -f->o[0] * sin(incl) + f->o[2] * cos(incl);
    double q = 2 * y / wid;
    assert_true(fabs(z - (0.5 * kappa * x * x + conc * q * q)) < 1e-5);
    double nl[3] = {-kappa * x, -conc * 8 * y / (wid * wid), 1}, n[3];
    hexi_v3_normalize(nl);
    hexi_v3_set(n, nl[0] * cos(incl) - nl[2] * sin(incl), nl[1], nl[0] * sin(incl) + nl[2] * cos(incl));
    assert_true(test_angle(f->n, n) < 0.5 * DEG);
    assert_true(f->t[0] < 0); /* towards the rear */
    assert_orthonormal(f);
  }
  hexi_frameset_free(&set);
  geom_scene_destroy(s);
  hexi_mesh_free(m);
  /* level open top surface: the grid covers it exactly */
  geom_seat_shape top = {len, wid, kappa, conc, 0, 0, 82, 46};
  s = seat_scene(&top, &m);
  sample_seat(s, &o, &set, &st);
  assert_int_equal(set.nframe, 800);
  double area = 0; /* integral of sqrt(1 + zx^2 + zy^2), midpoint rule on a fine grid */
  const int nq = 1000;
  for (int i = 0; i < nq; i++)
    for (int j = 0; j < nq; j++) {
      double x = -len / 2 + len * (i + 0.5) / nq, y = -wid / 2 + wid * (j + 0.5) / nq;
      double zx = kappa * x, zy = conc * 8 * y / (wid * wid);
      area += sqrt(1 + zx * zx + zy * zy) * (len / nq) * (wid / nq);
    }
  assert_true(fabs(hexi_frameset_area(&set) - area) < 0.005 * area);
  hexi_frameset_free(&set);
  geom_scene_destroy(s);
  hexi_mesh_free(m);
}

/* Projection onto a coaxial limb cylinder of radius r - g: every gap is g. */
static void limb_gap_on_coaxial_cylinder(void **state) {
  const double g = 0.005;
  hexi_mesh *m = open_cylinder(R, LEN, 360, 0, 96);
  geom_cuff_options o = cuff_opts("cyl");
  hexi_frameset set;
  geom_sample_stats st;
  sample_cuff(m, &o, &set, &st);
  hexi_error err;
  hexi_error_clear(&err);
  geom_limb_cone cone = {{0, 0, 0.05}, {0, 0, -0.3}, R - g, R - g, 1, {1, 0, 0}};
  /* analytic limb */
  geom_limb limb = {NULL, &cone};
  int nmiss, nfar, far_ids[4];
  assert_int_equal(geom_limb_nodes(&limb, 0.02, 2, &set, 0, &nmiss, &nfar, NULL, far_ids, 4, &err), HEXI_OK);
  assert_int_equal(nmiss, 0);
  assert_int_equal(nfar, 0);
  assert_true(set.has_nodes);
  for (int i = 0; i < set.nframe; i++) {
    assert_true(fabs(set.frame[i].gap - g) < 1e-6);
    assert_true(fabs(hypot(set.frame[i].h[0], set.frame[i].h[1]) - (R - g)) < 1e-6);
  }
  /* limb mesh with vertices on the same lines */
  hexi_mesh *lm = NULL;
  assert_int_equal(geom_shape_limb(&cone, 96, 1, &lm, &err), HEXI_OK);
  geom_scene *ls = NULL;
  assert_int_equal(geom_scene_create(lm, &ls, &err), HEXI_OK);
  geom_limb mesh_limb = {ls, NULL};
  assert_int_equal(geom_limb_nodes(&mesh_limb, 0.02, 2, &set, 0, &nmiss, &nfar, NULL, NULL, 0, &err), HEXI_OK);
  assert_int_equal(nmiss + nfar, 0);
  for (int i = 0; i < set.nframe; i++) assert_true(fabs(set.frame[i].gap - g) < 1e-6);
  /* a tighter limit reports every frame */
  assert_int_equal(geom_limb_nodes(&mesh_limb, 0.004, 2, &set, 0, &nmiss, &nfar, NULL, far_ids, 4, &err), HEXI_OK);
  assert_int_equal(nfar, set.nframe);
  assert_int_equal(far_ids[0], 0);
  geom_scene_destroy(ls);
  hexi_mesh_free(lm);
  /* a limb that ends half way: the frames beyond it miss, get the closest point */
  geom_limb_cone short_cone = {{0, 0, 0.05}, {0, 0, -0.1}, R - g, R - g, 1, {1, 0, 0}};
  assert_int_equal(geom_shape_limb(&short_cone, 96, 1, &lm, &err), HEXI_OK);
  assert_int_equal(geom_scene_create(lm, &ls, &err), HEXI_OK);
  geom_limb half = {ls, NULL};
  int miss_ids[300];
  assert_int_equal(geom_limb_nodes(&half, 0.02, 2, &set, 0, &nmiss, &nfar, miss_ids, NULL, 300, &err), HEXI_OK);
  int expect = 0;
  for (int i = 0; i < set.nframe; i++) expect += set.frame[i].o[2] < -0.1;
  assert_int_equal(nmiss, expect);
  for (int k = 0; k < nmiss; k++) {
    const hexi_frame *f = &set.frame[miss_ids[k]];
    assert_true(f->o[2] < -0.1);
    assert_true(fabs(f->h[2] - -0.1) < 1e-9); /* on the distal cap's rim or face */
  }
  geom_scene_destroy(ls);
  hexi_mesh_free(lm);
  hexi_frameset_free(&set);
  hexi_mesh_free(m);
}

/* Closest point queries against the analytic distance to a cylinder. */
static void closest_point_on_cylinder(void **state) {
  geom_limb_cone cone = {{0, 0, 0}, {0, 0, -0.4}, 0.06, 0.06, 1, {1, 0, 0}};
  hexi_mesh *lm = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_limb(&cone, 96, 8, &lm, &err), HEXI_OK);
  geom_scene *s = NULL;
  assert_int_equal(geom_scene_create(lm, &s, &err), HEXI_OK);
  for (int i = 0; i < 24; i++) {
    double th = 15 * DEG * i, q[3] = {0.09 * cos(th), 0.09 * sin(th), -0.2};
    geom_hit h;
    assert_int_equal(geom_closest_point(s, q, INFINITY, &h), 1);
    assert_true(fabs(h.dist - 0.03) < 1e-9);
    assert_true(fabs(hypot(h.p[0], h.p[1]) - 0.06) < 1e-9);
    assert_int_equal(geom_closest_point(s, q, 0.02, &h), 0);
  }
  geom_scene_destroy(s);
  hexi_mesh_free(lm);
}

static void bad_meshes(void **state) {
  hexi_mesh *m = hexi_mesh_alloc(3, 1, "x");
  hexi_v3_set(m->vert, 0, 0, 0);
  hexi_v3_set(m->vert + 3, NAN, 0, 0);
  hexi_v3_set(m->vert + 6, 0, 1, 0);
  m->tri[0] = 0;
  m->tri[1] = 1;
  m->tri[2] = 2;
  snprintf(m->source, sizeof m->source, "nan.stl");
  geom_scene *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_scene_create(m, &s, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "nan.stl"));
  assert_null(s);
  hexi_mesh_free(m);
  /* an axis outside the cuff */
  hexi_mesh *cyl = open_cylinder(R, LEN, 360, 0, 96);
  assert_int_equal(geom_scene_create(cyl, &s, &err), HEXI_OK);
  geom_cuff_options o = cuff_opts("cyl");
  hexi_v3_set(o.axis.p, 0.3, 0, 0);
  hexi_frameset set;
  hexi_frameset_init(&set);
  geom_sample_stats st;
  hexi_error_clear(&err);
  assert_int_equal(geom_cuff_frames(s, &o, &set, &st, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "outside the cuff"));
  assert_int_equal(set.nframe, 0);
  /* an axis through the cuff's centre but across it */
  hexi_v3_set(o.axis.p, 0, 0, -0.5 * LEN);
  hexi_v3_set(o.axis.d, 1, 0, 0);
  hexi_error_clear(&err);
  assert_int_equal(geom_cuff_frames(s, &o, &set, &st, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "runs across the cuff"));
  assert_int_equal(set.nframe, 0);
  /* a spacing in the wrong unit (1e-9 m): refused before any frame is made, saying how many it would be */
  hexi_v3_set(o.axis.d, 0, 0, -1);
  o.spacing = 1e-9;
  hexi_error_clear(&err);
  assert_int_equal(geom_cuff_frames(s, &o, &set, &st, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "a frame spacing of 1e-09 m on 24 lines gives"));
  assert_non_null(strstr(err.msg, "more than 10000000"));
  assert_int_equal(set.nframe, 0);
  hexi_frameset_free(&set);
  geom_scene_destroy(s);
  hexi_mesh_free(cyl);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(open_cylinder_given_axis),
      cmocka_unit_test(open_cylinder_in_millimetres),
      cmocka_unit_test(flipped_triangles),
      cmocka_unit_test(half_cuff),
      cmocka_unit_test(cone_cuff),
      cmocka_unit_test(elliptic_cuff),
      cmocka_unit_test(fitted_axis_of_tilted_cylinder),
      cmocka_unit_test(fitted_axis_of_tilted_cone),
      cmocka_unit_test(seat_flat_plate),
      cmocka_unit_test(seat_curved),
      cmocka_unit_test(limb_gap_on_coaxial_cylinder),
      cmocka_unit_test(closest_point_on_cylinder),
      cmocka_unit_test(bad_meshes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
