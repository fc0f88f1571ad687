/* hexi export: frames back to CAD. Every format is read back independently —
 * STEP and IGES with OpenCASCADE, PLY/glTF with assimp's importer, AnyScript
 * and CSV with parsers here — and compared with the frames that went in. */
#include "support.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include <assimp/cimport.h>
#include <assimp/scene.h>

#include "cad_in/cad_in.h"
#include "occt/step_read.h"
#include "reports/reports.h"

/* Tolerances of the round trip through CAD formats (the issue's). */
#define POS_TOL 1e-6 /* m */
#define ANG_TOL 1e-6 /* rad */

/* A deterministic set of frames in general orientation: rotations from unit
 * quaternions, x = t, y = b, z = n, so b = n x t holds by construction. Origins
 * on a cuff-sized cylinder, human nodes 3 mm further along n. */
static void make_frames(hexi_frameset *set, int nframe, int with_nodes) {
  hexi_frameset_init(set);
  hexi_error err;
  hexi_error_clear(&err);
  srand(11);
  for (int i = 0; i < nframe; i++) {
    double q[4];
    for (int k = 0; k < 4; k++) q[k] = (double)rand() / RAND_MAX - 0.5;
    double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; k++) q[k] /= len;
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    hexi_frame f;
    memset(&f, 0, sizeof f);
    f.line = i / 5;
    f.node = i % 5;
    f.angle_deg = (i % 7 == 3) ? NAN : 15.0 * f.line;
    if (isfinite(f.angle_deg))
      snprintf(f.name, sizeof f.name, "thigh_L%d_N%d", f.line, f.node);
    else
      snprintf(f.name, sizeof f.name, "seat_R%d_C%d", f.line, f.node);
    for (int k = 0; k < 3; k++) {
      f.t[k] = R[k][0];
      f.b[k] = R[k][1];
      f.n[k] = R[k][2];
    }
    double a = 0.2618 * i;
    hexi_v3_set(f.o, 0.12 * cos(a), 0.12 * sin(a), 0.018 * i - 0.1);
    f.area = 5.65e-4 + 1e-7 * i;
    if (with_nodes) {
      f.has_node = 1;
      hexi_v3_axpy(f.h, f.o, 0.003, f.n);
      f.gap = 0.003;
    }
    assert_int_equal(hexi_frameset_push(set, &f, &err), HEXI_OK);
  }
  set->has_nodes = with_nodes;
}

static double dist3(const double a[3], const double b[3]) {
  double d[3];
  hexi_v3_sub(d, a, b);
  return hexi_v3_norm(d);
}

static void step_reads_back_as_named_frames(void **state) {
  hexi_frameset set;
  make_frames(&set, 37, 1);
  strcpy(set.frame[5].name, "cuff's_L1_N0"); /* a quote, doubled in the file */
  const char *path = test_tmp("frames.step");
  hexi_error err;
  hexi_error_clear(&err);
  report_export_options opt = {0.004, 0, "cuff_frames"};
  assert_int_equal(report_frames_step(&set, &opt, path, &err), HEXI_OK);
  occt_component *comp = NULL;
  int ncomp = 0;
  char root[128], msg[512];
  int rc = occt_step_components(path, &comp, &ncomp, root, msg, sizeof msg);
  if (rc) fail_msg("%s", msg);
  assert_string_equal(root, "cuff_frames");
  assert_int_equal(ncomp, 2 * set.nframe);
  double worst_pos = 0, worst_ang = 0;
  for (int i = 0; i < ncomp; i++) {
    const hexi_frame *f = &set.frame[i % set.nframe];
    char want[128];
    snprintf(want, sizeof want, "%s%s", f->name, i < set.nframe ? "" : "_h");
    assert_string_equal(comp[i].name, want);
    assert_string_equal(comp[i].instance, want);
    assert_int_equal(comp[i].nedges, 3);
    double o[3], x[3], y[3], z[3];
    for (int k = 0; k < 3; k++) {
      o[k] = comp[i].loc[k][3];
      x[k] = comp[i].loc[k][0];
      y[k] = comp[i].loc[k][1];
      z[k] = comp[i].loc[k][2];
    }
    worst_pos = fmax(worst_pos, dist3(o, i < set.nframe ? f->o : f->h));
    worst_ang = fmax(worst_ang, fmax(test_angle(x, f->t), fmax(test_angle(y, f->b), test_angle(z, f->n))));
  }
  print_message("STEP round trip: worst position error %.3g m, worst axis error %.3g rad\n", worst_pos, worst_ang);
  assert_true(worst_pos < POS_TOL);
  assert_true(worst_ang < ANG_TOL);
  free(comp);
  hexi_frameset_free(&set);
}


static void step_frames_only_leaves_out_nodes(void **state) {
  hexi_frameset set;
  make_frames(&set, 6, 1);
  const char *path = test_tmp("frames-only.step");
  hexi_error err;
  hexi_error_clear(&err);
  report_export_options opt = {0, 1, NULL};
  assert_int_equal(report_frames_step(&set, &opt, path, &err), HEXI_OK);
  occt_component *comp = NULL;
  int ncomp = 0;
  char root[128], msg[512];
  if (occt_step_components(path, &comp, &ncomp, root, msg, sizeof msg)) fail_msg("%s", msg);
  assert_string_equal(root, "hexi_frames");
  assert_int_equal(ncomp, set.nframe);
  free(comp);
  hexi_frameset_free(&set);
}

/* Every line of a fixed-format IGES file is 80 columns, its section letter in
 * column 73 and sequence numbers counting from 1 in each section; the
 * Terminate line counts the others. */
static void check_iges_layout(const char *path) {
  char *text = test_read_file(path, NULL);
  assert_non_null(text);
  int count[5] = {0}; /* S G D P T */
  const char *letters = "SGDPT";
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    assert_int_equal(strlen(line), 80);
    const char *sec = strchr(letters, line[72]);
    assert_non_null(sec);
    int k = (int)(sec - letters);
    assert_int_equal(atoi(line + 73), ++count[k]);
    if (k == 4) {
      char want[80];
      snprintf(want, sizeof want, "S%7dG%7dD%7dP%7d", count[0], count[1], count[2], count[3]);
      assert_memory_equal(line, want, 32);
    }
  }
  assert_int_equal(count[4], 1);
  assert_int_equal(count[2] % 2, 0);
  free(text);
}

static void iges_reads_back_as_points_and_lines(void **state) {
  hexi_frameset set;
  make_frames(&set, 23, 1);
  const char *path = test_tmp("frames.igs");
  hexi_error err;
  hexi_error_clear(&err);
  const double glyph = 0.006;
  report_export_options opt = {glyph, 0, "cuff"};
  assert_int_equal(report_frames_iges(&set, &opt, path, &err), HEXI_OK);
  check_iges_layout(path);
  occt_iges_entity *ent = NULL;
  int nent = 0, unit_flag = 0;
  char msg[512];
  if (occt_iges_entities(path, &ent, &nent, &unit_flag, msg, sizeof msg)) fail_msg("%s", msg);
  assert_int_equal(unit_flag, 2); /* millimetres */
  assert_int_equal(nent, 5 * set.nframe);
  static const char *labels[4] = {"ORIGIN", "NORMAL", "TANGENT", "BINORMAL"};
  static const char *suffix[4] = {"", "_n", "_t", "_b"};
  double worst = 0;
  for (int i = 0; i < set.nframe; i++) {
    const hexi_frame *f = &set.frame[i];
    const double *axis[4] = {NULL, f->n, f->t, f->b};
    for (int k = 0; k < 5; k++) {
      const occt_iges_entity *e = &ent[5 * i + k];
      char want[128];
      assert_int_equal(e->subscript, i + 1);
      if (k == 4) {
        assert_int_equal(e->type, 116);
        assert_string_equal(e->label, "HUMAN");
        snprintf(want, sizeof want, "%s_h", f->name);
        assert_string_equal(e->name, want);
        worst = fmax(worst, dist3(e->p, f->h));
        continue;
      }
      assert_int_equal(e->type, k == 0 ? 116 : 110);
      assert_string_equal(e->label, labels[k]);
      snprintf(want, sizeof want, "%s%s", f->name, suffix[k]);
      assert_string_equal(e->name, want);
      worst = fmax(worst, dist3(e->p, f->o));
      if (k > 0) {
        double tip[3];
        hexi_v3_axpy(tip, f->o, glyph, axis[k]);
        worst = fmax(worst, dist3(e->p + 3, tip));
      }
    }
  }
  print_message("IGES round trip: worst point error %.3g m\n", worst);
  assert_true(worst < POS_TOL);
  free(ent);
  hexi_frameset_free(&set);
}

/* ---------------------------------------------------------------- AnyScript */

/* A parser for the AnyScript subset the writer uses, strict enough to reject
 * unbalanced braces, missing semicolons or malformed numbers:
 *   file   := { "AnyRefNode" ID "=" "{" body "}" ";" }
 *   body   := { member }       member := node | ID "=" value ";"
 *   value  := NUMBER | "{" value { "," value } "}"
 * Comments "//" run to the end of the line. Nodes are collected with their
 * dotted path, sRel and ARel (row-major). */
typedef struct any_node {
  char path[256];
  double srel[3], arel[9];
  int has_srel, has_arel;
} any_node;

typedef struct any_parser {
  const char *p;
  any_node *node;
  int nnode, cap;
} any_parser;

static void any_skip(any_parser *ps) {
  for (;;) {
    while (*ps->p == ' ' || *ps->p == '\n' || *ps->p == '\t' || *ps->p == '\r') ps->p++;
    if (ps->p[0] == '/' && ps->p[1] == '/') {
      while (*ps->p && *ps->p != '\n') ps->p++;
      continue;
    }
    return;
  }
}

static void any_expect(any_parser *ps, char c) {
  any_skip(ps);
  if (*ps->p != c) fail_msg("AnyScript: expected '%c' at '%.40s'", c, ps->p);
  ps->p++;
}

static void any_ident(any_parser *ps, char *out, size_t size) {
  any_skip(ps);
  size_t k = 0;
  if (!(isalpha((unsigned char)*ps->p) || *ps->p == '_')) fail_msg("AnyScript: expected a name at '%.40s'", ps->p);
  while (isalnum((unsigned char)*ps->p) || *ps->p == '_') {
    assert_true(k + 1 < size);
    out[k++] = *ps->p++;
  }
  out[k] = '\0';
}

/* A value: numbers flattened into x (at most max); returns how many. */
static int any_value(any_parser *ps, double *x, int max) {
  any_skip(ps);
  if (*ps->p == '{') {
    ps->p++;
    int n = 0;
    for (;;) {
      n += any_value(ps, x + n, max - n);
      any_skip(ps);
      if (*ps->p == ',') { ps->p++; continue; }
      any_expect(ps, '}');
      return n;
    }
  }
  char *end;
  double v = strtod(ps->p, &end);
  if (end == ps->p) fail_msg("AnyScript: expected a number at '%.40s'", ps->p);
  /* AnyScript reads a number without '.' or exponent as an integer. */
  int is_float = 0;
  for (const char *q = ps->p; q < end; q++) is_float |= (*q == '.' || *q == 'e' || *q == 'E');
  if (!is_float) fail_msg("AnyScript: '%.*s' would be an integer", (int)(end - ps->p), ps->p);
  ps->p = end;
  assert_true(max > 0);
  x[0] = v;
  return 1;
}

static void any_node_body(any_parser *ps, const char *path);

static void any_member(any_parser *ps, const char *path) {
  char id[128];
  any_ident(ps, id, sizeof id);
  if (!strcmp(id, "AnyRefNode")) {
    char name[128], sub[256];
    any_ident(ps, name, sizeof name);
    snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", name);
    any_expect(ps, '=');
    any_expect(ps, '{');
    any_node_body(ps, sub);
    any_expect(ps, '}');
    any_expect(ps, ';');
    return;
  }
  any_expect(ps, '=');
  double x[9];
  int n = any_value(ps, x, 9);
  any_expect(ps, ';');
  assert_true(ps->nnode > 0);
  any_node *nd = &ps->node[ps->nnode - 1];
  assert_string_equal(nd->path, path); /* members belong to the innermost open node */
  if (!strcmp(id, "sRel")) {
    assert_int_equal(n, 3);
    memcpy(nd->srel, x, sizeof nd->srel);
    nd->has_srel = 1;
  } else if (!strcmp(id, "ARel")) {
    assert_int_equal(n, 9);
    memcpy(nd->arel, x, sizeof nd->arel);
    nd->has_arel = 1;
  } else {
    fail_msg("AnyScript: unexpected member '%s'", id);
  }
}

static void any_node_body(any_parser *ps, const char *path) {
  if (ps->nnode == ps->cap) {
    ps->cap = ps->cap ? 2 * ps->cap : 64;
    ps->node = realloc(ps->node, (size_t)ps->cap * sizeof *ps->node);
  }
  any_node *nd = &ps->node[ps->nnode++];
  memset(nd, 0, sizeof *nd);
  snprintf(nd->path, sizeof nd->path, "%s", path);
  int self = ps->nnode - 1;
  for (;;) {
    any_skip(ps);
    if (*ps->p == '}') return;
    /* members after a child node belong to this node again: move it last */
    if (ps->nnode - 1 != self) {
      any_node keep = ps->node[self];
      memmove(&ps->node[self], &ps->node[self + 1], (size_t)(ps->nnode - 1 - self) * sizeof keep);
      ps->node[ps->nnode - 1] = keep;
      self = ps->nnode - 1;
    }
    any_member(ps, path);
  }
}

static const any_node *any_find(const any_parser *ps, const char *path) {
  for (int i = 0; i < ps->nnode; i++)
    if (!strcmp(ps->node[i].path, path)) return &ps->node[i];
  return NULL;
}

static void anyscript_parses_as_the_frames(void **state) {
  hexi_frameset set;
  make_frames(&set, 29, 1);
  strcpy(set.frame[3].name, "3rd-frame.x"); /* not an identifier: becomes _3rd_frame_x */
  const char *path = test_tmp("frames.any");
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(report_frames_anyscript(&set, NULL, path, &err), HEXI_OK);
  char *text = test_read_file(path, NULL);
  assert_non_null(text);
  any_parser ps = {text, NULL, 0, 0};
  for (;;) {
    any_skip(&ps);
    if (!*ps.p) break;
    any_member(&ps, "");
  }
  assert_int_equal(ps.nnode, 2 * (set.nframe + 1));
  for (int side = 0; side < 2; side++) {
    const char *block = side ? "HexiHumanNodes" : "HexiFrames";
    const any_node *top = any_find(&ps, block);
    assert_non_null(top);
    assert_true(top->has_srel && top->has_arel);
    for (int k = 0; k < 3; k++) assert_true(top->srel[k] == 0.0);
    for (int k = 0; k < 9; k++) assert_true(top->arel[k] == (k % 4 == 0 ? 1.0 : 0.0));
    for (int i = 0; i < set.nframe; i++) {
      const hexi_frame *f = &set.frame[i];
      char p[256];
      snprintf(p, sizeof p, "%s.%s", block, i == 3 ? "_3rd_frame_x" : f->name);
      const any_node *nd = any_find(&ps, p);
      if (!nd) fail_msg("node %s missing", p);
      assert_true(nd->has_srel && nd->has_arel);
      /* bit-exact: sRel = o (or h), ARel rows r = (t[r], b[r], n[r]) */
      assert_memory_equal(nd->srel, side ? f->h : f->o, sizeof nd->srel);
      for (int r = 0; r < 3; r++) {
        assert_true(nd->arel[3 * r + 0] == f->t[r]);
        assert_true(nd->arel[3 * r + 1] == f->b[r]);
        assert_true(nd->arel[3 * r + 2] == f->n[r]);
      }
    }
  }
  free(ps.node);
  free(text);
  hexi_frameset_free(&set);
}

/* ---------------------------------------------------------------- CSV */

static void write_csv(const hexi_frameset *set, const char *path) {
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(report_frames_csv(set, path, &err), HEXI_OK);
}

static void assert_sets_bit_identical(const hexi_frameset *a, const hexi_frameset *b) {
  assert_int_equal(a->nframe, b->nframe);
  assert_int_equal(a->has_nodes, b->has_nodes);
  for (int i = 0; i < a->nframe; i++) {
    const hexi_frame *x = &a->frame[i], *y = &b->frame[i];
    assert_string_equal(x->name, y->name);
    assert_int_equal(x->line, y->line);
    assert_int_equal(x->node, y->node);
    if (isnan(x->angle_deg))
      assert_true(isnan(y->angle_deg));
    else
      assert_memory_equal(&x->angle_deg, &y->angle_deg, sizeof(double));
    assert_memory_equal(x->o, y->o, sizeof x->o);
    assert_memory_equal(x->n, y->n, sizeof x->n);
    assert_memory_equal(x->t, y->t, sizeof x->t);
    assert_memory_equal(x->b, y->b, sizeof x->b);
    assert_memory_equal(&x->area, &y->area, sizeof(double));
    if (a->has_nodes) {
      assert_memory_equal(x->h, y->h, sizeof x->h);
      assert_memory_equal(&x->gap, &y->gap, sizeof(double));
    }
  }
}

static void csv_round_trip_is_bit_exact(void **state) {
  for (int nodes = 0; nodes < 2; nodes++) {
    hexi_frameset set, first, second;
    make_frames(&set, 41, nodes);
    const char *a = test_tmp("rt-a.csv"), *b = test_tmp("rt-b.csv");
    write_csv(&set, a);
    hexi_error err;
    hexi_error_clear(&err);
    hexi_frameset_init(&first);
    assert_int_equal(cadin_frames_read_csv(a, &first, &err), HEXI_OK);
    assert_sets_bit_identical(&set, &first);
    char args[1024];
    snprintf(args, sizeof args, "export --quiet %s -o %s", a, b);
    assert_int_equal(test_run_hexi(args, NULL), 0);
    hexi_frameset_init(&second);
    assert_int_equal(cadin_frames_read_csv(b, &second, &err), HEXI_OK);
    assert_sets_bit_identical(&first, &second);
    size_t la, lb;
    char *ta = test_read_file(a, &la), *tb = test_read_file(b, &lb);
    assert_non_null(ta);
    assert_non_null(tb);
    assert_int_equal(la, lb);
    assert_memory_equal(ta, tb, la);
    free(ta);
    free(tb);
    hexi_frameset_free(&set);
    hexi_frameset_free(&first);
    hexi_frameset_free(&second);
  }
}

/* ---------------------------------------------------------------- PLY / glTF */

/* A 40 x 30 mm plate in z = 0 (two triangles), as the surface to show. */
static hexi_mesh *plate(void) {
  hexi_mesh *m = hexi_mesh_alloc(4, 2, "plate");
  assert_non_null(m);
  const double v[12] = {0, 0, 0, 0.04, 0, 0, 0.04, 0.03, 0, 0, 0.03, 0};
  const int t[6] = {0, 1, 2, 0, 2, 3};
  memcpy(m->vert, v, sizeof v);
  memcpy(m->tri, t, sizeof t);
  snprintf(m->source, sizeof m->source, "test plate");
  return m;
}

/* The three corners of each glyph triangle expected for frame f, axis k (0 n, 1 t, 2 b). */
static void glyph_corners(const hexi_frame *f, int k, double glyph, double c[3][3]) {
  const double *axis = k == 0 ? f->n : k == 1 ? f->t : f->b;
  const double *across = k == 1 ? f->b : f->t;
  hexi_v3_axpy(c[0], f->o, -0.1 * glyph, across);
  hexi_v3_axpy(c[1], f->o, 0.1 * glyph, across);
  hexi_v3_axpy(c[2], f->o, glyph, axis);
}

static double face_error(const struct aiMesh *m, unsigned face, double c[3][3], double scale) {
  double worst = 0;
  assert_int_equal(m->mFaces[face].mNumIndices, 3);
  for (int v = 0; v < 3; v++) {
    const struct aiVector3D *p = &m->mVertices[m->mFaces[face].mIndices[v]];
    double q[3] = {p->x / scale, p->y / scale, p->z / scale};
    worst = fmax(worst, dist3(q, c[v]));
  }
  return worst;
}

/* No scratch files (".<name>.tmp-<pid>") left next to the outputs. */
static void assert_no_scratch_left(const char *out) {
  char tmp[4096];
  hexi_tmp_path_for(out, tmp, sizeof tmp);
  assert_false(test_file_exists(tmp));
}

/* Write set (and surface) as format_id to the scratch file name, check that no
 * scratch is left, and import it back with assimp (no post-processing). */
static const struct aiScene *export_and_import(const hexi_frameset *set, const hexi_mesh *surface,
                                               const char *format_id, double glyph, const char *name) {
  report_export_options opt = {glyph, 0, NULL};
  const char *path = test_tmp(name);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(report_frames_view(set, surface, format_id, &opt, path, &err), HEXI_OK);
  assert_no_scratch_left(path);
  const struct aiScene *sc = aiImportFile(path, 0);
  if (!sc) fail_msg("assimp: %s", aiGetErrorString());
  return sc;
}

static void ply_reimports_with_surface_and_glyphs(void **state) {
  hexi_frameset set;
  make_frames(&set, 17, 1);
  hexi_mesh *surface = plate();
  const double glyph = 0.004;
  const char *fmt[2] = {"ply", "plyb"}, *name[2] = {"view.ply", "view-bin.ply"};
  for (int f = 0; f < 2; f++) {
    const struct aiScene *sc = export_and_import(&set, surface, fmt[f], glyph, name[f]);
    assert_int_equal(sc->mNumMeshes, 1); /* PLY holds one mesh: surface, then the n, t, b glyphs */
    const struct aiMesh *m = sc->mMeshes[0];
    assert_int_equal(m->mNumFaces, 2 + 3 * set.nframe);
    assert_int_equal(m->mNumVertices, 4 + 9 * set.nframe);
    double worst = 0, c[3][3];
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < set.nframe; i++) {
        glyph_corners(&set.frame[i], k, glyph, c);
        worst = fmax(worst, face_error(m, (unsigned)(2 + k * set.nframe + i), c, 1000.0)); /* PLY in mm */
      }
    if (f == 0) {
      /* ASCII PLY keeps the axis colours: n red, t green, b blue */
      assert_non_null(m->mColors[0]);
      const struct aiColor4D *red = &m->mColors[0][m->mFaces[2].mIndices[0]];
      const struct aiColor4D *blue = &m->mColors[0][m->mFaces[2 + 2 * set.nframe].mIndices[0]];
      assert_true(red->r > 0.5f && red->g < 0.5f && red->b < 0.5f);
      assert_true(blue->b > 0.5f && blue->r < 0.5f && blue->g < 0.5f);
    }
    print_message("%s glyph corners: worst error %.3g m\n", fmt[f], worst);
    assert_true(worst < POS_TOL);
    aiReleaseImport(sc);
  }
  hexi_mesh_free(surface);
  hexi_frameset_free(&set);
}

static void gltf_reimports_with_named_meshes(void **state) {
  hexi_frameset set;
  make_frames(&set, 13, 0);
  hexi_mesh *surface = plate();
  const double glyph = 0.003;
  const char *fmt[2] = {"glb2", "gltf2"}, *name[2] = {"view.glb", "view.gltf"};
  for (int f = 0; f < 2; f++) {
    remove(test_tmp("view.bin"));
    const struct aiScene *sc = export_and_import(&set, surface, fmt[f], glyph, name[f]);
    assert_int_equal(test_file_exists(test_tmp("view.bin")), f == 1); /* the .gltf's buffer, beside it */
    assert_int_equal(sc->mNumMeshes, 4);
    static const char *mesh_names[4] = {"surface", "frames_n", "frames_t", "frames_b"};
    double worst = 0, c[3][3];
    for (int k = 0; k < 4; k++) {
      const struct aiMesh *m = NULL;
      for (unsigned i = 0; i < sc->mNumMeshes; i++)
        if (!strcmp(sc->mMeshes[i]->mName.data, mesh_names[k])) m = sc->mMeshes[i];
      if (!m) fail_msg("%s: no mesh named %s", name[f], mesh_names[k]);
      if (k == 0) {
        assert_int_equal(m->mNumFaces, 2);
        assert_int_equal(m->mNumVertices, 4);
        continue;
      }
      assert_int_equal(m->mNumFaces, set.nframe);
      for (int i = 0; i < set.nframe; i++) {
        glyph_corners(&set.frame[i], k - 1, glyph, c);
        worst = fmax(worst, face_error(m, (unsigned)i, c, 1.0)); /* glTF in m */
      }
    }
    print_message("%s glyph corners: worst error %.3g m\n", fmt[f], worst);
    assert_true(worst < POS_TOL);
    aiReleaseImport(sc);
  }
  hexi_mesh_free(surface);
  hexi_frameset_free(&set);
}

/* ---------------------------------------------------------------- command line */

static int run_export(const char *args, const char *log) {
  char cmd[16384];
  snprintf(cmd, sizeof cmd, "export %s", args);
  return test_run_hexi(cmd, log);
}

static void command_writes_every_format(void **state) {
  hexi_frameset set;
  make_frames(&set, 10, 1);
  char csv[4096]; /* test_tmp's buffers rotate */
  snprintf(csv, sizeof csv, "%s", test_tmp("cli.csv"));
  write_csv(&set, csv);
  const char *outs[] = {"cli.step", "cli.stp", "cli.iges", "cli.igs", "cli.any", "cli-out.csv", "cli.ply", "cli.glb",
                        "cli.gltf"};
  for (size_t i = 0; i < sizeof outs / sizeof outs[0]; i++) {
    const char *out = test_tmp(outs[i]);
    remove(out);
    char args[12288];
    snprintf(args, sizeof args, "%s %s %s", csv, i % 2 ? "--output" : "-o", out);
    assert_int_equal(run_export(args, NULL), 0);
    assert_true(test_file_exists(out));
  }
  /* --format wins over the extension; --name selects by prefix; --frames-only drops the nodes */
  const char *out = test_tmp("cli-any.txt");
  char args[12288];
  snprintf(args, sizeof args, "%s -o %s --format anyscript --name seat_ --frames-only", csv, out);
  assert_int_equal(run_export(args, NULL), 0);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, "AnyRefNode seat_R0_C3"));
  assert_null(strstr(text, "thigh_"));
  assert_null(strstr(text, "HexiHumanNodes"));
  free(text);
  /* --mesh: an STL in millimetres comes out in metres in glTF */
  hexi_mesh *surface = plate();
  char stl[4096];
  snprintf(stl, sizeof stl, "%s", test_tmp("plate.stl"));
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(report_mesh_stl(surface, stl, "mm", &err), HEXI_OK);
  const char *glb = test_tmp("cli-mesh.glb");
  snprintf(args, sizeof args, "%s -o %s --mesh %s --unit mm --glyph 0.002", csv, glb, stl);
  assert_int_equal(run_export(args, NULL), 0);
  const struct aiScene *sc = aiImportFile(glb, 0);
  assert_non_null(sc);
  assert_int_equal(sc->mNumMeshes, 4);
  double hi = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; i++)
    if (!strcmp(sc->mMeshes[i]->mName.data, "surface"))
      for (unsigned v = 0; v < sc->mMeshes[i]->mNumVertices; v++) hi = fmax(hi, sc->mMeshes[i]->mVertices[v].x);
  assert_true(fabs(hi - 0.04) < POS_TOL);
  aiReleaseImport(sc);
  hexi_mesh_free(surface);
  const char *help = test_tmp("help.txt");
  assert_int_equal(run_export("--help", help), 0);
  text = test_read_file(help, NULL);
  assert_non_null(strstr(text, "-o, --output FILE"));
  assert_non_null(strstr(text, "--glyph M"));
  assert_non_null(strstr(text, "[m] (default: 0.005)"));
  free(text);
  hexi_frameset_free(&set);
}

static void bad_input_exits_2_and_leaves_nothing(void **state) {
  const char *out = test_tmp("bad.step"), *log = test_tmp("bad.log");
  char args[12288];
  remove(out);
  /* missing CSV */
  snprintf(args, sizeof args, "/nonexistent/frames.csv -o %s", out);
  assert_int_equal(run_export(args, log), 2);
  assert_false(test_file_exists(out));
  char *msg = test_read_file(log, NULL);
  assert_non_null(strstr(msg, "/nonexistent/frames.csv: cannot open the frames CSV"));
  assert_non_null(strstr(msg, "check the path"));
  free(msg);
  /* a directory is not a CSV (not "an empty file") */
  snprintf(args, sizeof args, "/tmp -o %s", out);
  assert_int_equal(run_export(args, log), 2);
  assert_false(test_file_exists(out));
  msg = test_read_file(log, NULL);
  assert_non_null(strstr(msg, "/tmp: is a directory"));
  free(msg);
  /* malformed number: line and column named */
  hexi_frameset set;
  make_frames(&set, 4, 0);
  const char *csv = test_tmp("bad.csv");
  write_csv(&set, csv);
  char *text = test_read_file(csv, NULL);
  char *line3 = strchr(strchr(text, '\n') + 1, '\n') + 1; /* second frame */
  char *comma = line3;
  for (int k = 0; k < 5; k++) comma = strchr(comma, ',') + 1; /* start of oy */
  comma[0] = 'x';
  FILE *fp = fopen(csv, "w");
  fputs(text, fp);
  fclose(fp);
  free(text);
  snprintf(args, sizeof args, "%s -o %s", csv, out);
  assert_int_equal(run_export(args, log), 2);
  assert_false(test_file_exists(out));
  text = test_read_file(log, NULL);
  assert_non_null(strstr(text, ":3:"));
  assert_non_null(strstr(text, "'oy'"));
  free(text);
  /* a frame that is not orthonormal */
  set.frame[2].n[0] += 1e-3;
  write_csv(&set, csv);
  assert_int_equal(run_export(args, log), 2);
  assert_false(test_file_exists(out));
  text = test_read_file(log, NULL);
  assert_non_null(strstr(text, set.frame[2].name));
  free(text);
  set.frame[2].n[0] -= 1e-3;
  write_csv(&set, csv);
  /* a column twice (the last would win), a row with a field too many or too few: the header's
   * positions or the row's line named; a UTF-8 byte order mark is skipped */
  text = test_read_file(csv, NULL);
  const char *bad_csv = test_tmp("bad-fields.csv");
  char *edited = malloc(strlen(text) + 16);
  snprintf(args, sizeof args, "%s -o %s", bad_csv, out);
  for (int e = 0; e < 4; e++) {
    strcpy(edited, text);
    char *eol = edited;
    for (int k = 0; k < e; k++) eol = strchr(eol, '\n') + 1;
    eol = strchr(eol, '\n');
    if (e == 0) memcpy(strstr(edited, ",oz,"), ",ox,", 4);
    if (e == 2) memmove(eol + 2, eol, strlen(eol) + 1), memcpy(eol, ",1", 2);
    if (e == 3) *strrchr(edited, ',') = '\0'; /* the last row (line 5) loses its last field */
    if (e == 1) memmove(edited + 3, edited, strlen(edited) + 1), memcpy(edited, "\xef\xbb\xbf", 3);
    test_write_text(bad_csv, edited);
    remove(out);
    int rc = run_export(args, log);
    msg = test_read_file(log, NULL);
    const char *needle[] = {"bad-fields.csv:1: column 'ox' appears twice in the header (columns 5 and 7)", NULL,
                            "bad-fields.csv:3: 18 fields where the header has 17",
                            "bad-fields.csv:5: 16 fields where the header has 17"};
    if (e == 1) {
      if (rc != 0) fail_msg("a CSV with a byte order mark: exit %d: %s", rc, msg);
      assert_true(test_file_exists(out));
      remove(out);
    } else {
      if (rc != 2 || !strstr(msg, needle[e])) fail_msg("exit %d, message '%s', expected '%s'", rc, msg, needle[e]);
      assert_false(test_file_exists(out));
    }
    free(msg);
  }
  free(edited);
  free(text);
  /* unknown format, unknown extension, bad glyph, no -o, a mesh that does not exist */
  snprintf(args, sizeof args, "%s -o %s --format dwg", csv, out);
  assert_int_equal(run_export(args, NULL), 2);
  snprintf(args, sizeof args, "%s -o %s.dwg", csv, out);
  assert_int_equal(run_export(args, NULL), 2);
  snprintf(args, sizeof args, "%s -o %s --glyph -1", csv, out);
  assert_int_equal(run_export(args, NULL), 2);
  snprintf(args, sizeof args, "%s", csv);
  assert_int_equal(run_export(args, NULL), 2);
  snprintf(args, sizeof args, "%s -o %s --name nothing_", csv, out);
  assert_int_equal(run_export(args, NULL), 2);
  assert_false(test_file_exists(out));
  const char *ply = test_tmp("bad.ply");
  snprintf(args, sizeof args, "%s -o %s --mesh /nonexistent.stl", csv, ply);
  assert_int_equal(run_export(args, NULL), 2);
  assert_false(test_file_exists(ply));
  /* the output directory does not exist */
  snprintf(args, sizeof args, "%s -o /nonexistent-dir/x.step", csv);
  assert_int_equal(run_export(args, NULL), 2);
  snprintf(args, sizeof args, "%s -o /nonexistent-dir/x.glb", csv);
  assert_int_equal(run_export(args, NULL), 2);
  /* the output names a directory (exit 2, not 1) */
  snprintf(args, sizeof args, "%s -o /tmp --format step", csv);
  assert_int_equal(run_export(args, NULL), 2);
  snprintf(args, sizeof args, "%s -o /tmp/ --format glb", csv);
  assert_int_equal(run_export(args, NULL), 2);
  hexi_frameset_free(&set);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(step_reads_back_as_named_frames),
      cmocka_unit_test(step_frames_only_leaves_out_nodes),
      cmocka_unit_test(iges_reads_back_as_points_and_lines),
      cmocka_unit_test(anyscript_parses_as_the_frames),
      cmocka_unit_test(csv_round_trip_is_bit_exact),
      cmocka_unit_test(ply_reimports_with_surface_and_glyphs),
      cmocka_unit_test(gltf_reimports_with_named_meshes),
      cmocka_unit_test(command_writes_every_format),
      cmocka_unit_test(bad_input_exits_2_and_leaves_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
