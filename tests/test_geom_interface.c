/* geom: the interface pipeline as a library call (geom_interface_run on files,
 * geom_interface_sample on meshes in memory). Expected values come from the analytic
 * surfaces (a cylinder cuff, a flat seat, limbs as cones), not from hexi. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "geom/geom.h"
#include "reports/reports.h"

static const double R = 0.12, LEN = 0.20; /* cuff radius and length, m */
static const double G = 0.005;             /* radius difference of the coaxial limb, m */

/* An open cylinder r = R about -z from z = 0 to -LEN; 96 segments put vertices on
 * every 15 deg line, so the frames lie exactly on radius R. */
static hexi_mesh *cylinder_cuff(void) {
  geom_cuff_shape c = {R, R, 1, 360, LEN, 0, 0, 96, 4};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_cuff(&c, &m, &err), HEXI_OK);
  return m;
}

/* Cuff options with the axis given as (0,0,0) along -z (a non-unit direction, made
 * unit by the call) and a coaxial limb cone of radius R - G from z0 to z1. */
static geom_interface_options cuff_options(double z0, double z1) {
  geom_interface_options o;
  geom_interface_defaults(&o);
  o.name = "cyl";
  o.has_axis = 1;
  hexi_v3_set(o.axis.p, 0, 0, 0);
  hexi_v3_set(o.axis.d, 0, 0, -3);
  o.has_limb_cone = 1;
  hexi_v3_set(o.limb_cone.p_proximal, 0, 0, z0);
  hexi_v3_set(o.limb_cone.p_distal, 0, 0, z1);
  o.limb_cone.radius_proximal = o.limb_cone.radius_distal = R - G;
  o.nthread = 2;
  return o;
}

static void sample_ok(const hexi_mesh *mesh, const hexi_mesh *limb, const geom_interface_options *o,
                      geom_interface_result *res) {
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = geom_interface_sample(mesh, limb, o, res, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
}

/* 24 lines of 11 frames every 15 deg; the areas add up to 2 pi r L; every gap is the
 * radius difference. */
static void cuff_on_coaxial_cone_is_analytic(void **state) {
  hexi_mesh *m = cylinder_cuff();
  geom_interface_options o = cuff_options(0.05, -0.3);
  geom_interface_result res;
  sample_ok(m, NULL, &o, &res);
  assert_string_equal(res.name, "cyl");
  assert_string_equal(res.source, "parametric cuff");
  assert_int_equal(res.kind, GEOM_INTERFACE_CUFF);
  assert_int_equal(res.set.nframe, 24 * 11);
  assert_int_equal(res.stats.nline, 24);
  assert_int_equal(res.stats.nline_skipped, 0);
  assert_int_equal(res.stats.nmissed, 0);
  int per_line[24] = {0};
  for (int i = 0; i < res.set.nframe; i++) {
    assert_true(res.set.frame[i].line >= 0 && res.set.frame[i].line < 24);
    per_line[res.set.frame[i].line]++;
  }
  for (int l = 0; l < 24; l++) assert_int_equal(per_line[l], 11);
  /* the given axis, made unit; nothing fitted */
  assert_int_equal(res.axis_fitted, 0);
  assert_close(res.axis.d[0], 0, 0);
  assert_close(res.axis.d[1], 0, 0);
  assert_close(res.axis.d[2], -1, 1e-15);
  assert_true(isnan(res.fit_radius) && isnan(res.fit_rms));
  /* area: the tessellated cylinder is 2 pi r L times sin(pi/96)/(pi/96) = 0.99982 */
  double area = 2 * HEXI_PI * R * LEN;
  assert_close(res.stats.area, area, 1e-3 * area);
  assert_close(res.stats.area, hexi_frameset_area(&res.set), 1e-12);
  /* nodes */
  assert_int_equal(res.has_limb, 1);
  assert_true(res.set.has_nodes);
  assert_close(res.max_gap, GEOM_INTERFACE_MAX_GAP, 0);
  assert_int_equal(res.nlimb_missed, 0);
  assert_int_equal(res.nlimb_far, 0);
  assert_null(res.limb_missed_frame);
  assert_null(res.limb_far_frame);
  for (int i = 0; i < res.set.nframe; i++) {
    const hexi_frame *f = &res.set.frame[i];
    assert_close(hypot(f->o[0], f->o[1]), R, 1e-9);
    assert_close(f->gap, G, 1e-6);
    assert_close(hypot(f->h[0], f->h[1]), R - G, 1e-6);
  }
  assert_close(res.gap_min, G, 1e-6);
  assert_close(res.gap_max, G, 1e-6);
  assert_true(res.gap_min <= res.gap_max);
  geom_interface_result_free(&res);
  assert_int_equal(res.set.nframe, 0);
  assert_null(res.set.frame);
  geom_interface_result_free(&res); /* twice is harmless */
  geom_interface_result_free(NULL);
  hexi_mesh_free(m);
}

/* A limb that ends at z = -0.1 (the cuff reaches -0.2) and a largest gap below the
 * radius difference: the frames below -0.1 have no limb along n (their node is the
 * cone's distal rim, at the distance hypot(G, dz)), every other frame is too far. */
static void cuff_limb_reports_missed_and_far_frames(void **state) {
  hexi_mesh *m = cylinder_cuff();
  geom_interface_options o = cuff_options(0.05, -0.1);
  o.max_gap = 0.004;
  int warnings = hexi_warn_count();
  geom_interface_result res;
  sample_ok(m, NULL, &o, &res);
  assert_int_equal(hexi_warn_count(), warnings + 2); /* one warning each, naming the frames */
  int nbelow = 0;
  for (int i = 0; i < res.set.nframe; i++) nbelow += res.set.frame[i].o[2] < -0.1;
  assert_int_equal(nbelow, 24 * 5); /* z = -0.117 .. -0.189 */
  assert_int_equal(res.nlimb_missed, nbelow);
  assert_int_equal(res.nlimb_far, res.set.nframe - nbelow);
  assert_non_null(res.limb_missed_frame);
  assert_non_null(res.limb_far_frame);
  for (int k = 0; k < res.nlimb_missed; k++) {
    if (k) assert_true(res.limb_missed_frame[k] > res.limb_missed_frame[k - 1]);
    const hexi_frame *f = &res.set.frame[res.limb_missed_frame[k]];
    assert_true(f->o[2] < -0.1);
    assert_close(f->gap, hypot(G, f->o[2] + 0.1), 1e-9);
  }
  for (int k = 0; k < res.nlimb_far; k++) {
    if (k) assert_true(res.limb_far_frame[k] > res.limb_far_frame[k - 1]);
    const hexi_frame *f = &res.set.frame[res.limb_far_frame[k]];
    assert_true(f->o[2] > -0.1);
    assert_close(f->gap, G, 1e-6);
  }
  assert_close(res.gap_min, G, 1e-6);
  assert_close(res.gap_max, hypot(G, -0.189 + 0.1), 1e-6);
  geom_interface_result_free(&res);
  hexi_mesh_free(m);
}

/* Without an axis the call fits one: the cylinder's own axis and radius. */
static void fitted_axis_through_the_library(void **state) {
  hexi_mesh *m = cylinder_cuff();
  geom_interface_options o = cuff_options(0.05, -0.3);
  o.has_axis = 0;
  geom_interface_result res;
  sample_ok(m, NULL, &o, &res);
  assert_int_equal(res.axis_fitted, 1);
  double down[3] = {0, 0, -1};
  assert_true(test_angle(res.axis.d, down) < 1e-6);
  assert_close(hypot(res.axis.p[0], res.axis.p[1]), 0, 1e-6);
  assert_close(res.fit_radius, R, 0.5e-3);
  assert_true(res.fit_rms >= 0 && res.fit_rms < 0.1e-3);
  assert_int_equal(res.set.nframe, 24 * 11);
  for (int i = 0; i < res.set.nframe; i++) assert_close(res.set.frame[i].gap, G, 1e-5);
  geom_interface_result_free(&res);
  hexi_mesh_free(m);
}

/* A flat seat top (z = 0, 0.4 x 0.2 m) under a limb cone along x at z = 0.06 of radius
 * 0.05: frames with |y| < 0.05 meet it at gap 0.06 - sqrt(0.05^2 - y^2); the others miss
 * and get the cone's nearest section point, at sqrt(y^2 + 0.06^2) - 0.05. */
static void seat_under_a_horizontal_cone(void **state) {
  geom_seat_shape s = {0.4, 0.2, 0, 0, 0, 0.01, 40, 20};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(geom_shape_seat(&s, &m, &err), HEXI_OK);
  geom_interface_options o;
  geom_interface_defaults(&o);
  o.kind = GEOM_INTERFACE_SEAT;
  o.name = "plate";
  o.rows = 40;
  o.cols = 20;
  o.has_limb_cone = 1;
  const double zc = 0.06, rc = 0.05;
  hexi_v3_set(o.limb_cone.p_proximal, -0.3, 0, zc);
  hexi_v3_set(o.limb_cone.p_distal, 0.3, 0, zc);
  o.limb_cone.radius_proximal = o.limb_cone.radius_distal = rc;
  o.max_gap = 0.05;
  geom_interface_result res;
  sample_ok(m, NULL, &o, &res);
  assert_int_equal(res.kind, GEOM_INTERFACE_SEAT);
  assert_int_equal(res.set.nframe, 800);
  assert_int_equal(res.stats.nline, 40);
  assert_int_equal(res.stats.nmissed, 0);
  assert_close(res.stats.area, 0.08, 1e-6);
  assert_string_equal(res.set.frame[21].name, "plate_R1_C1");
  int nmiss = 0;
  for (int i = 0; i < res.set.nframe; i++) {
    const hexi_frame *f = &res.set.frame[i];
    double y = f->o[1];
    assert_close(f->o[2], 0, 1e-12);
    if (fabs(y) < rc) {
      assert_close(f->gap, zc - sqrt(rc * rc - y * y), 1e-9);
    } else {
      assert_close(f->gap, sqrt(y * y + zc * zc) - rc, 1e-9);
      nmiss++;
    }
  }
  assert_int_equal(nmiss, 400); /* 5 of the 10 columns on each side */
  assert_int_equal(res.nlimb_missed, nmiss);
  assert_int_equal(res.nlimb_far, 0);
  geom_interface_result_free(&res);
  hexi_mesh_free(m);
}

/* Everything two results say about their frames is the same bits. */
static void assert_same_result(const geom_interface_result *a, const geom_interface_result *b) {
  assert_string_equal(a->name, b->name);
  assert_int_equal(a->kind, b->kind);
  assert_int_equal(a->set.nframe, b->set.nframe);
  assert_int_equal(a->set.has_nodes, b->set.has_nodes);
  assert_int_equal(memcmp(&a->stats, &b->stats, sizeof a->stats), 0);
  assert_int_equal(a->axis_fitted, b->axis_fitted);
  assert_int_equal(memcmp(&a->axis, &b->axis, sizeof a->axis), 0);
  assert_true(a->fit_radius == b->fit_radius || (isnan(a->fit_radius) && isnan(b->fit_radius)));
  assert_true(a->fit_rms == b->fit_rms || (isnan(a->fit_rms) && isnan(b->fit_rms)));
  assert_true(a->gap_min == b->gap_min && a->gap_max == b->gap_max);
  assert_int_equal(a->nlimb_missed, b->nlimb_missed);
  assert_int_equal(a->nlimb_far, b->nlimb_far);
  for (int k = 0; k < a->nlimb_missed; k++) assert_int_equal(a->limb_missed_frame[k], b->limb_missed_frame[k]);
  for (int k = 0; k < a->nlimb_far; k++) assert_int_equal(a->limb_far_frame[k], b->limb_far_frame[k]);
  for (int i = 0; i < a->set.nframe; i++) {
    const hexi_frame *f = &a->set.frame[i], *g = &b->set.frame[i];
    assert_string_equal(f->name, g->name);
    assert_int_equal(f->line, g->line);
    assert_int_equal(f->node, g->node);
    assert_true(f->angle_deg == g->angle_deg || (isnan(f->angle_deg) && isnan(g->angle_deg)));
    assert_int_equal(memcmp(f->o, g->o, sizeof f->o), 0);
    assert_int_equal(memcmp(f->n, g->n, sizeof f->n), 0);
    assert_int_equal(memcmp(f->t, g->t, sizeof f->t), 0);
    assert_int_equal(memcmp(f->b, g->b, sizeof f->b), 0);
    assert_true(f->area == g->area);
    assert_int_equal(f->has_node, g->has_node);
    assert_int_equal(memcmp(f->h, g->h, sizeof f->h), 0);
    assert_true(f->gap == g->gap);
  }
}

static hexi_mesh *load_prepared(const char *path) {
  cadin_mesh_options mo = {"mm", NULL, 1};
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(cadin_mesh_load(path, &mo, &m, &err), HEXI_OK);
  assert_int_equal(geom_mesh_prepare(m, &err), HEXI_OK);
  return m;
}

/* The bundled shank cuff (axis fitted, limb mesh) and seat (pressure-mat grid, limb
 * mesh): meshes read by the caller give the frames of the file variant bit for bit, on
 * another thread count and with progress shown. */
static void mesh_variant_matches_file_variant(void **state) {
  static const struct {
    const char *mesh, *limb;
    int seat;
  } cases[] = {{"shank_cuff.stl", "shank_limb.stl", 0}, {"seat.stl", "seat_thigh.stl", 1}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    char mesh_path[4096], limb_path[4096], base[64];
    snprintf(mesh_path, sizeof mesh_path, "%s/examples/%s", HEXI_DATA_DIR, cases[c].mesh);
    snprintf(limb_path, sizeof limb_path, "%s/examples/%s", HEXI_DATA_DIR, cases[c].limb);
    snprintf(base, sizeof base, "%s", cases[c].mesh);
    *strrchr(base, '.') = '\0';
    geom_interface_options o;
    geom_interface_defaults(&o);
    if (cases[c].seat) {
      o.kind = GEOM_INTERFACE_SEAT;
      o.rows = 40;
      o.cols = 20;
      o.has_cell = 1;
      o.cell_w = o.cell_l = 0.0051;
      o.max_gap = 0.03;
    }
    o.nthread = 3;
    geom_interface_files files = {mesh_path, "mm", NULL, limb_path, "mm"};
    geom_interface_result from_files, from_meshes;
    hexi_error err;
    hexi_error_clear(&err);
    assert_int_equal(geom_interface_run(&files, &o, &from_files, &err), HEXI_OK);
    assert_string_equal(from_files.name, base); /* the file's base name */
    assert_string_equal(from_files.source, mesh_path);
    assert_true(from_files.set.nframe > 0);
    assert_int_equal(from_files.has_limb, 1);
    assert_int_equal(from_files.axis_fitted, !cases[c].seat);

    hexi_mesh *mesh = load_prepared(mesh_path), *limb = load_prepared(limb_path);
    o.name = base;
    o.nthread = 1;
    o.progress_min_triangles = 1;
    sample_ok(mesh, limb, &o, &from_meshes);
    assert_same_result(&from_files, &from_meshes);
    geom_interface_result_free(&from_meshes);
    /* the caller's meshes are not changed: sampling them again gives the same */
    sample_ok(mesh, limb, &o, &from_meshes);
    assert_same_result(&from_files, &from_meshes);
    geom_interface_result_free(&from_meshes);
    geom_interface_result_free(&from_files);
    hexi_mesh_free(mesh);
    hexi_mesh_free(limb);
  }
}

/* Each bad option gives HEXI_EINPUT, a message naming the quantity with its value and
 * unit, and an empty result; the file variant says so before reading any file. */
static void bad_options_name_the_quantity(void **state) {
  hexi_mesh *m = cylinder_cuff();
  geom_interface_files missing = {"/nonexistent/cuff.stl", NULL, NULL, NULL, NULL};
  enum { SPACING, EVERY, MAX_GAP, THREADS, ASPECT, CELL, AXIS, RADII, CENTRES, KIND, NCASE };
  static const char *expect[NCASE] = {
      "frame spacing 0 m must be positive",   "cuff line step -15 deg must be positive",
      "largest gap to the limb 0 m must be positive", "thread count 0 must be at least 1",
      "limb cone aspect ratio 0 must be positive", "seat cell 0 x 0.01 m: width and length must be positive",
      "cuff axis direction 0,0,0 is zero",    "limb cone radii 0 and 0.115 m must be positive",
      "limb cone: the proximal and distal centres 0,0,0.05 m are the same point", "interface kind 7"};
  for (int k = 0; k < NCASE; k++) {
    geom_interface_options o = cuff_options(0.05, -0.3);
    switch (k) {
    case SPACING: o.spacing = 0; break;
    case EVERY: o.every_deg = -15; break;
    case MAX_GAP: o.max_gap = 0; break;
    case THREADS: o.nthread = 0; break;
    case ASPECT: o.limb_cone.aspect = 0; break;
    case CELL:
      o.kind = GEOM_INTERFACE_SEAT;
      o.has_cell = 1;
      o.cell_w = 0;
      o.cell_l = 0.01;
      break;
    case AXIS: hexi_v3_set(o.axis.d, 0, 0, 0); break;
    case RADII: o.limb_cone.radius_proximal = 0; break;
    case CENTRES: hexi_v3_copy(o.limb_cone.p_distal, o.limb_cone.p_proximal); break;
    case KIND: o.kind = (geom_interface_kind)7; break;
    }
    for (int variant = 0; variant < 2; variant++) {
      geom_interface_result res;
      hexi_error err;
      hexi_error_clear(&err);
      hexi_status st = variant ? geom_interface_run(&missing, &o, &res, &err)
                               : geom_interface_sample(m, NULL, &o, &res, &err);
      if (st != HEXI_EINPUT || !strstr(err.msg, expect[k]))
        fprintf(stderr, "case %d variant %d: %d '%s'\n", k, variant, st, err.msg);
      assert_int_equal(st, HEXI_EINPUT);
      assert_non_null(strstr(err.msg, expect[k]));
      assert_int_equal(res.set.nframe, 0);
      assert_null(res.set.frame);
      geom_interface_result_free(&res);
    }
  }

  geom_interface_options o = cuff_options(0.05, -0.3);
  geom_interface_result res;
  hexi_error err;
  /* no name for meshes in memory */
  o.name = NULL;
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_sample(m, NULL, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "no name"));
  /* a limb mesh and a limb cone */
  o = cuff_options(0.05, -0.3);
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_sample(m, m, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "both as a mesh and as a cone"));
  geom_interface_files both = {"/nonexistent/cuff.stl", NULL, NULL, "/nonexistent/limb.stl", NULL};
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_run(&both, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "both as a mesh and as a cone"));
  /* what the sampler refuses, after the checks: a step above a full turn, an axis outside */
  o.every_deg = 400;
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_sample(m, NULL, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "more than a full turn"));
  o = cuff_options(0.05, -0.3);
  hexi_v3_set(o.axis.p, 0.3, 0, 0);
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_sample(m, NULL, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "outside the cuff"));
  assert_int_equal(res.set.nframe, 0);
  /* a limb no frame's ray meets (a cone beside the cuff): refused, the frames dropped */
  o = cuff_options(0.05, -0.3);
  hexi_v3_set(o.limb_cone.p_proximal, 1, 1, 0);
  hexi_v3_set(o.limb_cone.p_distal, 1, 1, -0.2);
  o.limb_cone.radius_proximal = o.limb_cone.radius_distal = 0.05;
  o.every_deg = 90; /* no line towards the cone */
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_sample(m, NULL, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "misses the limb"));
  assert_non_null(strstr(err.msg, "parametric cuff"));
  assert_int_equal(res.set.nframe, 0);
  assert_null(res.set.frame);
  assert_null(res.limb_missed_frame);
  /* a file that is not there: named */
  o = cuff_options(0.05, -0.3);
  hexi_error_clear(&err);
  assert_int_equal(geom_interface_run(&missing, &o, &res, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "/nonexistent/cuff.stl"));
  hexi_mesh_free(m);
}

/* The summary and the table of reports.h state the analytic cuff's numbers. */
static void summary_of_the_analytic_cuff(void **state) {
  hexi_mesh *m = cylinder_cuff();
  geom_interface_options o = cuff_options(0.05, -0.3);
  geom_interface_result res;
  sample_ok(m, NULL, &o, &res);
  FILE *fp = tmpfile();
  assert_non_null(fp);
  report_interface_summary(fp, &res);
  report_interface_table(fp, 1, &res);
  long size = ftell(fp);
  rewind(fp);
  char *text = calloc((size_t)size + 1, 1);
  assert_non_null(text);
  assert_int_equal(fread(text, 1, (size_t)size, fp), (size_t)size);
  fclose(fp);
  assert_non_null(strstr(text, "interface   cyl (parametric cuff)\n"));
  assert_non_null(strstr(text, "frames      264 on 24 lines (0 lines skipped: no surface; 0 frames missed)\n"));
  assert_non_null(strstr(text, "axis        given: point 0.0000 0.0000 0.0000 m, direction 0.0000 0.0000 -1.0000\n"));
  const char *area = strstr(text, "area        ");
  assert_non_null(area);
  assert_close(atof(area + 12), 1e4 * 2 * HEXI_PI * R * LEN, 1e-3 * 1e4 * 2 * HEXI_PI * R * LEN); /* cm^2 */
  assert_non_null(strstr(text, "limb        gap 5.00 .. 5.00 mm; 0 frames without limb along n, 0 beyond 20.0 mm\n"));
  const char *row = strstr(text, "\ncyl          cuff      264       24 lines   0 lines ");
  assert_non_null(row);
  assert_non_null(strstr(row, "cm^2  5.0 .. 5.0 mm\n"));
  assert_non_null(strstr(text, "\ntotal                  264"));
  free(text);
  geom_interface_result_free(&res);
  hexi_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cuff_on_coaxial_cone_is_analytic),
      cmocka_unit_test(cuff_limb_reports_missed_and_far_frames),
      cmocka_unit_test(fitted_axis_through_the_library),
      cmocka_unit_test(seat_under_a_horizontal_cone),
      cmocka_unit_test(mesh_variant_matches_file_variant),
      cmocka_unit_test(bad_options_name_the_quantity),
      cmocka_unit_test(summary_of_the_analytic_cuff),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
