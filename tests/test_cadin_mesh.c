/* cad_in mesh import: every format, welding, degenerate triangles, units, parts,
 * node transforms, validation. Each test writes its own small file (a cube or a
 * tetrahedron) and checks counts and coordinates that follow from the file. */
#include "support.h"

#include "cad_in/cad_in.h"

#include <assimp/cexport.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <errno.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <zip.h>

#ifndef HEXI_SHARED_DIR
#define HEXI_SHARED_DIR HEXI_DATA_DIR "/../../shared"
#endif

/* ---------------------------------------------------------------- helpers */

static void write_file(const char *path, const void *data, size_t len) {
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  assert_int_equal(fwrite(data, 1, len, fp), len);
  fclose(fp);
}


static hexi_mesh *load_ok(const char *path, const char *unit, const char *part, cadin_mesh_report *rep) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_mesh_options opt = {unit, part};
  hexi_mesh *m = NULL;
  hexi_status st = cadin_mesh_load_report(path, &opt, &m, rep, &err);
  if (st) fprintf(stderr, "unexpected error: %s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_non_null(m);
  return m;
}

/* Load a file that must fail with HEXI_EINPUT and a message naming it and saying
 * what (needle). */
static void load_fails(const char *path, const char *unit, const char *part, const char *needle) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_mesh_options opt = {unit, part};
  hexi_mesh *m = (hexi_mesh *)&err; /* must be reset to NULL */
  assert_int_equal(cadin_mesh_load(path, &opt, &m, &err), HEXI_EINPUT);
  assert_null(m);
  if (!strstr(err.msg, path) || !strstr(err.msg, needle)) fprintf(stderr, "message: %s\n", err.msg);
  assert_non_null(strstr(err.msg, path));
  assert_non_null(strstr(err.msg, needle));
}

/* The importer read the file as format, in unit, decided by from ("file", "default", "option"). */
static void check_unit(const hexi_mesh *m, const cadin_mesh_report *rep, const char *format, const char *unit, const char *from) {
  assert_string_equal(rep->format, format);
  assert_string_equal(m->unit, unit);
  assert_string_equal(rep->unit_from, from);
  assert_true(fabs(m->unit_scale - cadin_unit_scale(unit)) <= 1e-15);
}

/* The mesh has npart parts, ntri triangles and nvert vertices. */
static void check_counts(const hexi_mesh *m, int npart, int ntri, int nvert) {
  assert_int_equal(m->npart, npart);
  assert_int_equal(m->ntri, ntri);
  assert_int_equal(m->nvert, nvert);
}

/* 1 when the mesh has a vertex within tol of p. */
static int has_vertex(const hexi_mesh *m, double x, double y, double z, double tol) {
  for (int i = 0; i < m->nvert; i++) {
    const double *v = m->vert + 3 * i;
    if (fabs(v[0] - x) <= tol && fabs(v[1] - y) <= tol && fabs(v[2] - z) <= tol) return 1;
  }
  return 0;
}

/* Signed volume (divergence theorem), m^3: positive for a closed surface wound
 * counter-clockwise seen from outside. */
static double signed_volume(const hexi_mesh *m) {
  double vol = 0;
  for (int t = 0; t < m->ntri; t++) {
    const double *a = m->vert + 3 * m->tri[3 * t], *b = m->vert + 3 * m->tri[3 * t + 1], *c = m->vert + 3 * m->tri[3 * t + 2];
    double bc[3];
    hexi_v3_cross(bc, b, c);
    vol += hexi_v3_dot(a, bc) / 6;
  }
  return vol;
}

/* Triangles of part name in m. */
static int part_triangles(const hexi_mesh *m, const char *name) {
  int id = -1, n = 0;
  for (int i = 0; i < m->npart; i++)
    if (!strcmp(m->part_name[i], name)) id = i;
  assert_true(id >= 0);
  for (int t = 0; t < m->ntri; t++) n += m->tri_part[t] == id;
  return n;
}

/* Axis-aligned cube [0,side]^3 as 12 outward triangles (corner ids 0..7 with
 * bit 0 = x, bit 1 = y, bit 2 = z). */
static const int cube_tri[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
static void cube_corner(int id, double side, float p[3]) {
  for (int k = 0; k < 3; k++) p[k] = (float)((id >> k & 1) * side);
}

/* ASCII STL of the cube as CAD writes it: one facet per triangle with its own
 * facet normal, every corner repeated, %e numbers. */
static void write_cube_stl_ascii(const char *path, double side) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fprintf(fp, "solid Part1\n");
  for (int t = 0; t < 12; t++) {
    float p[3][3];
    for (int k = 0; k < 3; k++) cube_corner(cube_tri[t][k], side, p[k]);
    double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]}, n[3];
    hexi_v3_cross(n, u, v);
    hexi_v3_normalize(n);
    fprintf(fp, "  facet normal %e %e %e\n    outer loop\n", n[0], n[1], n[2]);
    for (int k = 0; k < 3; k++) fprintf(fp, "      vertex %e %e %e\n", p[k][0], p[k][1], p[k][2]);
    fprintf(fp, "    endloop\n  endfacet\n");
  }
  fprintf(fp, "endsolid Part1\n");
  fclose(fp);
}

/* Binary STL of the cube; when bad is not 0, one coordinate of triangle 6 is bad. */
static void write_cube_stl_binary(const char *path, double side, float bad) {
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  char header[80] = "solid binary cube written by test_cadin_mesh";
  fwrite(header, 1, 80, fp);
  uint32_t n = 12;
  fwrite(&n, 4, 1, fp);
  for (int t = 0; t < 12; t++) {
    float rec[12] = {0};
    for (int k = 0; k < 3; k++) cube_corner(cube_tri[t][k], side, rec + 3 + 3 * k);
    if (t == 5 && bad != 0) rec[4] = bad;
    uint16_t attr = 0;
    fwrite(rec, sizeof rec, 1, fp);
    fwrite(&attr, 2, 1, fp);
  }
  fclose(fp);
}

/* ---------------------------------------------------------------- STL */

static void stl_ascii_cad_normals_weld_to_8(void **state) {
  const char *path = test_tmp("cube.stl");
  write_cube_stl_ascii(path, 100); /* mm */
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  assert_int_equal(m->nvert, 8);
  assert_int_equal(m->ntri, 12);
  assert_int_equal(rep.ncorner, 36);
  check_unit(m, &rep, "STL", "mm", "default");
  assert_int_equal(m->npart, 1);
  assert_string_equal(m->part_name[0], "Part1");
  assert_true(fabs(hexi_mesh_area(m) - 6 * 0.1 * 0.1) < 1e-12);
  assert_true(fabs(signed_volume(m) - 1e-3) < 1e-12);
  assert_true(has_vertex(m, 0.1, 0.1, 0.1, 1e-12));
  assert_false(rep.implausible);
  /* every edge is shared by exactly two triangles: a closed welded surface */
  int edges = 0;
  for (int t = 0; t < m->ntri; t++)
    for (int k = 0; k < 3; k++) {
      int a = m->tri[3 * t + k], b = m->tri[3 * t + (k + 1) % 3], twins = 0;
      for (int s = 0; s < m->ntri; s++)
        for (int j = 0; j < 3; j++) twins += m->tri[3 * s + j] == b && m->tri[3 * s + (j + 1) % 3] == a;
      assert_int_equal(twins, 1);
      edges++;
    }
  assert_int_equal(edges, 36);
  hexi_mesh_free(m);
}

static void stl_binary_and_units(void **state) {
  const char *mm = test_tmp("cube-mm-bin.stl"), *metres = test_tmp("cube-m.stl");
  write_cube_stl_binary(mm, 120, 0);
  write_cube_stl_ascii(metres, 0.12);
  hexi_mesh *a = load_ok(mm, NULL, NULL, NULL);
  hexi_mesh *b = load_ok(metres, "m", NULL, NULL);
  assert_int_equal(a->nvert, 8);
  assert_int_equal(b->nvert, 8);
  assert_string_equal(b->unit, "m");
  /* the same cube in mm and in m gives the same metres (float digits aside) */
  for (int i = 0; i < 8; i++)
    assert_true(has_vertex(b, a->vert[3 * i], a->vert[3 * i + 1], a->vert[3 * i + 2], 1e-8));
  assert_true(fabs(hexi_mesh_area(a) - 6 * 0.12 * 0.12) < 1e-9);
  hexi_mesh_free(a);
  hexi_mesh_free(b);
  hexi_mesh *c = load_ok(mm, "in", NULL, NULL); /* the same numbers in inches */
  assert_string_equal(c->unit, "in");
  assert_true(has_vertex(c, 120 * 0.0254, 120 * 0.0254, 120 * 0.0254, 1e-9));
  hexi_mesh_free(c);
  load_fails(mm, "furlong", NULL, "unknown unit");
}

static void nan_and_inf_rejected(void **state) {
  const char *path = test_tmp("nan.stl");
  write_cube_stl_binary(path, 100, NAN);
  load_fails(path, NULL, NULL, "non-finite");
  write_cube_stl_binary(path, 100, INFINITY);
  load_fails(path, NULL, NULL, "non-finite");
  const char *ascii = test_tmp("nan-ascii.stl");
  test_write_text(ascii, "solid bad\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 10 0 0\nvertex 0 nan 0\n"
                    "endloop\nendfacet\nendsolid bad\n");
  load_fails(ascii, NULL, NULL, "part 'bad'");
  /* and from the command line: exit code 2, the file named */
  char args[8192];
  const char *out = test_tmp("nan.out");
  snprintf(args, sizeof args, "mesh-info '%s'", path);
  assert_int_equal(test_run_hexi(args, out), 2);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, path));
  free(text);
}

/* ---------------------------------------------------------------- OBJ, PLY, OFF */

static const char *obj_box_and_lid =
    "# box without its top, and a lid over it (mm)\n"
    "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\n"
    "v 0 0 100\nv 100 0 100\nv 100 100 100\nv 0 100 100\n"
    "g box\n"
    "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
    "g lid\n"
    "f 5 6 7 8\n";

static void obj_groups_are_parts(void **state) {
  const char *path = test_tmp("box.obj");
  test_write_text(path, obj_box_and_lid);
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  assert_int_equal(m->npart, 2);
  assert_int_equal(rep.npart_file, 2);
  assert_int_equal(m->ntri, 12);
  assert_int_equal(m->nvert, 8); /* the lid shares the box's rim vertices */
  assert_int_equal(part_triangles(m, "box"), 10);
  assert_int_equal(part_triangles(m, "lid"), 2);
  assert_true(fabs(signed_volume(m) - 1e-3) < 1e-12);
  hexi_mesh_free(m);

  m = load_ok(path, NULL, "lid", &rep);
  assert_int_equal(m->npart, 1);
  assert_string_equal(m->part_name[0], "lid");
  assert_non_null(strstr(m->source, "box.obj (part 'lid')")); /* later messages name the part */
  check_counts(m, m->npart, 2, 4);
  for (int i = 0; i < m->nvert; i++) assert_true(fabs(m->vert[3 * i + 2] - 0.1) < 1e-15);
  for (int t = 0; t < m->ntri; t++) assert_int_equal(m->tri_part[t], 0);
  assert_int_equal(rep.npart_file, 2);
  hexi_mesh_free(m);

  const char *lines = test_tmp("lines.obj");
  test_write_text(lines, "v 0 0 0\nv 100 0 0\nv 0 100 0\nf 1 2 3\nl 1 2\nl 2 3\n");
  m = load_ok(lines, NULL, NULL, &rep);
  assert_int_equal(m->ntri, 1);
  assert_int_equal(rep.nskipped, 2); /* line segments are not surface */
  hexi_mesh_free(m);

  m = load_ok(path, NULL, "LID", NULL); /* case-insensitive when unambiguous */
  assert_string_equal(m->part_name[0], "lid");
  hexi_mesh_free(m);
  load_fails(path, NULL, "cuff", "'box', 'lid'");
}

static void ply_tetrahedron(void **state) {
  const char *path = test_tmp("tet.ply");
  test_write_text(path,
             "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0\n50 0 0\n0 50 0\n0 0 50\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, "cm", NULL, &rep);
  assert_string_equal(rep.format, "PLY");
  assert_int_equal(m->nvert, 4);
  assert_int_equal(m->ntri, 4);
  assert_true(has_vertex(m, 0.5, 0, 0, 1e-12));
  assert_true(fabs(signed_volume(m) - 0.5 * 0.5 * 0.5 / 6) < 1e-12);
  assert_string_equal(m->part_name[0], "test_cadin_mesh-tet"); /* unnamed: after the file */
  hexi_mesh_free(m);
}

static void off_degenerate_faces_dropped(void **state) {
  const char *path = test_tmp("tet-degenerate.off");
  /* a tetrahedron, a face with a repeated vertex, a face on three collinear points,
   * and a quad that is split into two triangles */
  test_write_text(path, "OFF\n6 7 0\n0 0 0\n50 0 0\n0 50 0\n0 0 50\n100 0 0\n0 -50 -50\n"
                   "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 0 1 1\n3 0 1 4\n4 0 1 5 5\n");
  int notes_before = hexi_warn_count();
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  assert_string_equal(rep.format, "OFF");
  assert_int_equal(rep.nrepeated, 1 + 1); /* "0 1 1" and one half of the quad "0 1 5 5" */
  assert_int_equal(rep.nzero_area, 1);    /* "0 1 4" */
  assert_int_equal(m->ntri, 4 + 1);       /* the tetrahedron and the quad's good half */
  assert_int_equal(m->nvert, 5);          /* vertex 4 (100,0,0) was only in the collinear face */
  assert_false(has_vertex(m, 0.1, 0, 0, 1e-12));
  for (int t = 0; t < m->ntri; t++)
    for (int k = 0; k < 3; k++) assert_true(m->tri[3 * t + k] >= 0 && m->tri[3 * t + k] < m->nvert);
  assert_int_equal(hexi_warn_count(), notes_before); /* a note, not a warning */
  hexi_mesh_free(m);
}

/* ---------------------------------------------------------------- glTF, GLB */

/* Tetrahedron (outward winding) in one buffer: 4 float3 positions, 12 uint16 indices. */
static const float tet_pos[12] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0, 0, 0, 0.1f};
static const uint16_t tet_idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

/* glTF JSON for the tetrahedron placed three times: "shell" translated by
 * (0.5, 0.2, 0.3) m; "frame" translated by (0, 0, 1) with child "pad" turned 90 deg about
 * z; and "mirror", scaled by (-1, 1, 1). */
static const char *gltf_json_fmt =
    "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1,3]}],"
    "\"nodes\":[{\"name\":\"shell\",\"mesh\":0,\"translation\":[0.5,0.2,0.3]},"
    "{\"name\":\"frame\",\"translation\":[0,0,1],\"children\":[2]},"
    "{\"name\":\"pad\",\"mesh\":0,\"rotation\":[0,0,0.7071067811865476,0.7071067811865476]},"
    "{\"name\":\"mirror\",\"mesh\":0,\"scale\":[-1,1,1]}],"
    "\"meshes\":[{\"name\":\"tet\",\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,\"mode\":4}]}],"
    "\"buffers\":[{%s\"byteLength\":72}],"
    "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":48,\"byteLength\":24}],"
    "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[0.1,0.1,0.1]},"
    "{\"bufferView\":1,\"componentType\":5123,\"count\":12,\"type\":\"SCALAR\"}]}";

static void gltf_node_transforms(void **state) {
  const char *bin = test_tmp("tets.bin"), *path = test_tmp("tets.gltf");
  unsigned char buf[72];
  memcpy(buf, tet_pos, 48);
  memcpy(buf + 48, tet_idx, 24);
  write_file(bin, buf, sizeof buf);
  const char *slash = strrchr(bin, '/');
  char uri[600], json[4096];
  snprintf(uri, sizeof uri, "\"uri\":\"%s\",", slash + 1);
  snprintf(json, sizeof json, gltf_json_fmt, uri);
  test_write_text(path, json);

  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  check_unit(m, &rep, "glTF", "m", "file");
  check_counts(m, 3, 12, 12); /* 3 placements x 4 corners, no two of them at the same point */
  /* shell: translated */
  assert_true(has_vertex(m, 0.6, 0.2, 0.3, 1e-7));
  assert_true(has_vertex(m, 0.5, 0.2, 0.4, 1e-7));
  /* pad: (0.1,0,0) turned 90 deg about z is (0,0.1,0), then lifted by the parent */
  assert_true(has_vertex(m, 0, 0.1, 1, 1e-7));
  assert_true(has_vertex(m, -0.1, 0, 1, 1e-7));
  /* mirror: x negated, and the winding turned so the surface still faces out */
  assert_true(has_vertex(m, -0.1, 0, 0, 1e-7));
  assert_true(fabs(signed_volume(m) - 3 * 0.1 * 0.1 * 0.1 / 6) < 1e-9);
  assert_int_equal(part_triangles(m, "shell"), 4);
  assert_int_equal(part_triangles(m, "pad"), 4);
  assert_int_equal(part_triangles(m, "mirror"), 4);
  hexi_mesh_free(m);

  m = load_ok(path, NULL, "pad", NULL);
  check_counts(m, m->npart, 4, 4);
  assert_true(has_vertex(m, 0, 0, 1.1, 1e-7));
  assert_true(signed_volume(m) > 0);
  hexi_mesh_free(m);

  /* unnamed nodes take their mesh's name */
  const char *unnamed = test_tmp("unnamed.gltf");
  char json2[4096];
  snprintf(json2, sizeof json2, gltf_json_fmt, uri);
  char *shell = strstr(json2, "\"name\":\"shell\",");
  assert_non_null(shell);
  memmove(shell, shell + 15, strlen(shell + 15) + 1);
  test_write_text(unnamed, json2);
  m = load_ok(unnamed, NULL, NULL, NULL);
  assert_int_equal(m->npart, 3);
  assert_int_equal(part_triangles(m, "tet"), 4);
  hexi_mesh_free(m);

  /* the same scene as binary glTF, written by assimp's exporter */
  const struct aiScene *scene = aiImportFile(path, 0);
  assert_non_null(scene);
  const char *glb = test_tmp("tets.glb");
  assert_int_equal(aiExportScene(scene, "glb2", glb, 0), aiReturn_SUCCESS);
  aiReleaseImport(scene);
  m = load_ok(glb, NULL, NULL, NULL);
  check_counts(m, m->npart, 12, 12);
  assert_true(has_vertex(m, 0, 0.1, 1, 1e-7));
  assert_true(has_vertex(m, 0.6, 0.2, 0.3, 1e-7));
  assert_true(fabs(signed_volume(m) - 3 * 0.1 * 0.1 * 0.1 / 6) < 1e-9);
  hexi_mesh_free(m);
  /* glTF is metres by spec; an explicit unit still wins */
  m = load_ok(glb, "mm", NULL, NULL);
  assert_true(has_vertex(m, 0.6e-3, 0.2e-3, 0.3e-3, 1e-10));
  hexi_mesh_free(m);
}

/* ---------------------------------------------------------------- COLLADA */

static const char *collada_fmt =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
    "  <asset>%s<up_axis>Z_UP</up_axis></asset>\n"
    "  <library_geometries><geometry id=\"tet-mesh\" name=\"tet\"><mesh>\n"
    "    <source id=\"tet-pos\"><float_array id=\"tet-pos-array\" count=\"12\">0 0 0 100 0 0 0 100 0 0 0 100</float_array>\n"
    "      <technique_common><accessor source=\"#tet-pos-array\" count=\"4\" stride=\"3\">\n"
    "        <param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>\n"
    "      </accessor></technique_common></source>\n"
    "    <vertices id=\"tet-vtx\"><input semantic=\"POSITION\" source=\"#tet-pos\"/></vertices>\n"
    "    <triangles count=\"4\"><input semantic=\"VERTEX\" source=\"#tet-vtx\" offset=\"0\"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>\n"
    "  </mesh></geometry></library_geometries>\n"
    "  <library_visual_scenes><visual_scene id=\"Scene\" name=\"Scene\">\n"
    "    <node id=\"strap\" name=\"strap\"><translate>10 0 0</translate><instance_geometry url=\"#tet-mesh\"/></node>\n"
    "    <node id=\"buckle\" name=\"buckle\"><translate>0 0 200</translate><instance_geometry url=\"#tet-mesh\"/></node>\n"
    "  </visual_scene></library_visual_scenes>\n"
    "  <scene><instance_visual_scene url=\"#Scene\"/></scene>\n"
    "</COLLADA>\n";

static void collada_unit_element(void **state) {
  const char *path = test_tmp("tets-mm.dae");
  char text[8192];
  snprintf(text, sizeof text, collada_fmt, "<unit name=\"millimeter\" meter=\"0.001\"/>");
  test_write_text(path, text);
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  check_unit(m, &rep, "COLLADA", "mm", "file");
  check_counts(m, 2, 8, 8);
  /* millimetres to metres, the translation applied, Z_UP not rotated to Y_UP */
  assert_true(has_vertex(m, 0.11, 0, 0, 1e-9));
  assert_true(has_vertex(m, 0.01, 0, 0.1, 1e-9));
  assert_true(has_vertex(m, 0, 0, 0.3, 1e-9));
  assert_int_equal(part_triangles(m, "buckle"), 4);
  assert_true(fabs(signed_volume(m) - 2 * 0.1 * 0.1 * 0.1 / 6) < 1e-12);
  hexi_mesh_free(m);

  m = load_ok(path, "cm", "strap", NULL); /* explicit unit overrides <unit> */
  assert_string_equal(m->unit, "cm");
  assert_int_equal(m->ntri, 4);
  assert_true(has_vertex(m, 1.1, 0, 0, 1e-9));
  hexi_mesh_free(m);

  /* no <unit>: metres, as the COLLADA spec says */
  const char *metres = test_tmp("tets-m.dae");
  snprintf(text, sizeof text, collada_fmt, "");
  test_write_text(metres, text);
  m = load_ok(metres, NULL, "buckle", &rep);
  assert_string_equal(m->unit, "m");
  assert_true(has_vertex(m, 0, 0, 300, 1e-9));
  assert_true(rep.implausible); /* 100 m across */
  assert_string_equal(rep.suggest_unit, "mm");
  hexi_mesh_free(m);
}

/* ---------------------------------------------------------------- 3MF */

static void write_3mf(const char *path, const char *model) {
  remove(path);
  int zerr = 0;
  zip_t *za = zip_open(path, ZIP_CREATE | ZIP_TRUNCATE, &zerr);
  assert_non_null(za);
  const char *types =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">"
      "<Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>"
      "<Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/></Types>";
  const char *rels =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">"
      "<Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>"
      "</Relationships>";
  const char *names[3] = {"[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"};
  const char *data[3] = {types, rels, model};
  for (int i = 0; i < 3; i++) {
    zip_source_t *src = zip_source_buffer(za, data[i], strlen(data[i]), 0);
    assert_non_null(src);
    assert_true(zip_file_add(za, names[i], src, ZIP_FL_OVERWRITE) >= 0);
  }
  assert_int_equal(zip_close(za), 0);
}

static const char *model_fmt =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<model %s xml:lang=\"en-US\" xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
    "<resources>\n"
    "<object id=\"1\" name=\"Thigh cuff\" type=\"model\"><mesh><vertices>\n"
    "<vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"4\" y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"4\" z=\"0\"/><vertex x=\"0\" y=\"0\" z=\"4\"/>\n"
    "</vertices><triangles>\n"
    "<triangle v1=\"0\" v2=\"2\" v3=\"1\"/><triangle v1=\"0\" v2=\"1\" v3=\"3\"/><triangle v1=\"0\" v2=\"3\" v3=\"2\"/><triangle v1=\"1\" v2=\"2\" v3=\"3\"/>\n"
    "</triangles></mesh></object>\n"
    "<object id=\"2\" name=\"Liner\" type=\"model\"><mesh><vertices>\n"
    "<vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"2\" y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"2\" z=\"0\"/>\n"
    "</vertices><triangles><triangle v1=\"0\" v2=\"1\" v3=\"2\"/></triangles></mesh></object>\n"
    "</resources>\n"
    "<build><item objectid=\"1\"/><item objectid=\"2\" transform=\"1 0 0 0 1 0 0 0 1 10 0 0\"/></build>\n"
    "</model>\n";

static void threemf_unit_and_names(void **state) {
  const char *path = test_tmp("cuff-in.3mf");
  char model[8192];
  snprintf(model, sizeof model, model_fmt, "unit=\"inch\"");
  write_3mf(path, model);
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  check_unit(m, &rep, "3MF", "in", "file");
  assert_int_equal(m->npart, 2);
  assert_int_equal(part_triangles(m, "Thigh cuff"), 4);
  assert_int_equal(part_triangles(m, "Liner"), 1);
  assert_true(has_vertex(m, 4 * 0.0254, 0, 0, 1e-12));
  assert_true(has_vertex(m, 12 * 0.0254, 0, 0, 1e-12)); /* the liner's build transform */
  hexi_mesh_free(m);

  m = load_ok(path, NULL, "Thigh cuff", NULL);
  assert_int_equal(m->ntri, 4);
  assert_true(fabs(signed_volume(m) - pow(4 * 0.0254, 3) / 6) < 1e-12);
  hexi_mesh_free(m);

  m = load_ok(path, "mm", NULL, NULL); /* explicit unit overrides the attribute */
  assert_true(has_vertex(m, 0.004, 0, 0, 1e-12));
  hexi_mesh_free(m);

  /* no unit attribute: millimetres, the 3MF default */
  const char *mm = test_tmp("cuff-mm.3mf");
  snprintf(model, sizeof model, model_fmt, "");
  write_3mf(mm, model);
  m = load_ok(mm, NULL, NULL, &rep);
  assert_string_equal(m->unit, "mm");
  assert_true(has_vertex(m, 0.004, 0, 0, 1e-12));
  assert_false(rep.implausible); /* 12 mm across: small but plausible */
  hexi_mesh_free(m);

  snprintf(model, sizeof model, model_fmt, "unit=\"parsec\"");
  write_3mf(mm, model);
  load_fails(mm, NULL, NULL, "parsec");
  const char *notzip = test_tmp("notzip.3mf");
  test_write_text(notzip, "this is not a zip archive");
  load_fails(notzip, NULL, NULL, "3MF");
}

/* ---------------------------------------------------------------- bad input */

/* A face with an out-of-range vertex index, far (1000000) and just (3, of 3 vertices)
 * too large, in PLY, OFF and OBJ: HEXI_EINPUT from the library and exit 2 from
 * hexi mesh-info, naming the file, the face, the index and the vertex count. */
static void bad_vertex_index(void **state) {
  static const char *const ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                                 "0 0 0\n10 0 0\n0 10 0\n3 0 1 2\n3 0 1 %s\n";
  static const char *const off = "OFF\n# two faces\n3 2 0\n0 0 0\n10 0 0\n0 10 0\n3 0 1 2\n4 0 1 2 %s\n";
  static const char *const obj = "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\nf 1 2 %s\n";
  static const char *const big[] = {"1000000", "3"}, *const big_obj[] = {"1000000", "4"};
  char text[1024], args[8192], name[64];
  for (int b = 0; b < 2; b++) {
    snprintf(name, sizeof name, "bad-index-%d.ply", b);
    const char *path = test_tmp(name);
    snprintf(text, sizeof text, ply, big[b]);
    test_write_text(path, text);
    char needle[128];
    snprintf(needle, sizeof needle, "face 1 (counting from 0) refers to vertex %s, but the file has 3 vertices", big[b]);
    load_fails(path, NULL, NULL, needle);
    load_fails(path, NULL, NULL, "export the mesh again");
    const char *out = test_tmp("bad-index.out");
    snprintf(args, sizeof args, "mesh-info '%s'", path);
    assert_int_equal(test_run_hexi(args, out), 2);
    char *msg = test_read_file(out, NULL);
    assert_non_null(msg);
    assert_non_null(strstr(msg, needle));
    free(msg);

    snprintf(name, sizeof name, "bad-index-%d.off", b);
    path = test_tmp(name);
    snprintf(text, sizeof text, off, big[b]);
    test_write_text(path, text);
    snprintf(needle, sizeof needle, ":8: face 1 (counting from 0) refers to vertex %s, but the file has 3 vertices", big[b]);
    load_fails(path, NULL, NULL, needle);
    snprintf(args, sizeof args, "mesh-info '%s'", path);
    assert_int_equal(test_run_hexi(args, out), 2);
    msg = test_read_file(out, NULL);
    assert_non_null(strstr(msg, needle));
    free(msg);

    snprintf(name, sizeof name, "bad-index-%d.obj", b);
    path = test_tmp(name);
    snprintf(text, sizeof text, obj, big_obj[b]);
    test_write_text(path, text);
    /* the face's line named (assimp said only "vertex index out of range") */
    char want[128];
    snprintf(want, sizeof want, ":5: a face refers to vertex %s, but 3 vertices are defined before it", big_obj[b]);
    load_fails(path, NULL, NULL, want);
    load_fails(path, NULL, NULL, "export the mesh again");
    snprintf(args, sizeof args, "mesh-info '%s'", path);
    assert_int_equal(test_run_hexi(args, out), 2);
    msg = test_read_file(out, NULL);
    assert_non_null(strstr(msg, want));
    free(msg);
  }
}

/* OBJ's relative (negative) vertex indices and v/vt/vn triples are read as assimp reads them: the
 * index check accepts them. */
static void obj_relative_indices(void **state) {
  (void)state;
  const char *path = test_tmp("relative.obj");
  test_write_text(path, "v 0 0 0\nv 10 0 0\nv 0 10 0\nvt 0 0\nf -3/1 -2/1 -1/1\n");
  hexi_mesh *m = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_mesh_load(path, NULL, &m, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_int_equal(m->ntri, 1);
  hexi_mesh_free(m);
}

/* One mesh read in the child process and in hexi's own (HEXI_MESH_IN_PROCESS=1): the
 * same vertices bit for bit, triangles, parts, unit, source and report. */
static void same_in_child_and_in_process(const char *path, const char *part) {
  cadin_mesh_report rc, rp;
  hexi_mesh *c = load_ok(path, NULL, part, &rc);
  setenv("HEXI_MESH_IN_PROCESS", "1", 1);
  hexi_mesh *p = load_ok(path, NULL, part, &rp);
  unsetenv("HEXI_MESH_IN_PROCESS");
  assert_int_equal(c->nvert, p->nvert);
  assert_int_equal(c->ntri, p->ntri);
  assert_int_equal(c->npart, p->npart);
  assert_memory_equal(c->vert, p->vert, sizeof(double) * 3 * (size_t)p->nvert);
  assert_memory_equal(c->tri, p->tri, sizeof(int) * 3 * (size_t)p->ntri);
  assert_memory_equal(c->tri_part, p->tri_part, sizeof(int) * (size_t)p->ntri);
  for (int i = 0; i < p->npart; i++) assert_string_equal(c->part_name[i], p->part_name[i]);
  assert_string_equal(c->source, p->source);
  assert_string_equal(c->unit, p->unit);
  assert_memory_equal(&c->unit_scale, &p->unit_scale, sizeof p->unit_scale);
  assert_memory_equal(&rc, &rp, sizeof rc);
  hexi_mesh_free(c);
  hexi_mesh_free(p);
}

/* The child process: results as in-process, notes and warnings forwarded in order, and a
 * child that crashes, aborts, hangs or runs out of memory (HEXI_MESH_TEST_CHILD) is bad
 * input naming the file and what happened, with the parent unharmed. */
/* Open file descriptors of this process. */
static int count_fds(void) {
  DIR *d = opendir("/proc/self/fd");
  assert_non_null(d);
  int n = 0;
  for (struct dirent *e; (e = readdir(d));) n += e->d_name[0] != '.';
  closedir(d);
  return n;
}

/* Under AddressSanitizer the child has no memory limit (docs/meshes.md). */
#if defined(__SANITIZE_ADDRESS__)
#define CHILD_MEMORY_LIMIT 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CHILD_MEMORY_LIMIT 0
#endif
#endif
#ifndef CHILD_MEMORY_LIMIT
#define CHILD_MEMORY_LIMIT 1
#endif

static void child_process_contains_assimp(void **state) {
  const char *cuff = HEXI_DATA_DIR "/examples/shank_cuff.stl";
  same_in_child_and_in_process(cuff, NULL);
  same_in_child_and_in_process(HEXI_DATA_DIR "/examples/seat.stl", NULL);
  const char *obj = test_tmp("child-parts.obj");
  test_write_text(obj, obj_box_and_lid);
  same_in_child_and_in_process(obj, NULL);
  same_in_child_and_in_process(obj, "lid");

  /* the notes and warnings on stderr, the same in both ways and in the same order */
  const char *tiny = test_tmp("child-tiny.obj"); /* 0.1 mm across: an implausible-extent warning */
  test_write_text(tiny, "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 2 2\n");
  char args[8192];
  const char *out = test_tmp("child.out"), *err_child = test_tmp("child.err"), *err_inproc = test_tmp("inproc.err");
  snprintf(args, sizeof args, "mesh-info '%s'", tiny);
  assert_int_equal(test_run_hexi_split(args, out, err_child), 0);
  snprintf(args, sizeof args, "mesh-info '%s'", tiny);
  setenv("HEXI_MESH_IN_PROCESS", "1", 1);
  assert_int_equal(test_run_hexi_split(args, out, err_inproc), 0);
  unsetenv("HEXI_MESH_IN_PROCESS");
  char *a = test_read_file(err_child, NULL), *b = test_read_file(err_inproc, NULL);
  assert_non_null(a);
  assert_non_null(b);
  assert_non_null(strstr(a, "warning:"));
  assert_non_null(strstr(a, "carry no unit"));
  assert_string_equal(a, b);
  free(a);
  free(b);

  int fds_before = count_fds();
  static const char *const hook[] = {"segv", "abort", "hang", "oom"};
  static const char *const said[] = {"crashed with signal 11", "crashed with signal 6", "ran past 0.5 s",
                                     "ran out of memory (the limit is 256 MB"};
  setenv("HEXI_MESH_TIMEOUT_S", "0.5", 1);
  setenv("HEXI_MESH_MEMORY_MB", "256", 1);
  for (int i = 0; i < (CHILD_MEMORY_LIMIT ? 4 : 3); i++) {
    setenv("HEXI_MESH_TEST_CHILD", hook[i], 1);
    load_fails(cuff, NULL, NULL, said[i]);
    load_fails(cuff, NULL, NULL, "export the mesh again from CAD");
    snprintf(args, sizeof args, "mesh-info '%s'", cuff);
    assert_int_equal(test_run_hexi(args, out), 2);
    char *msg = test_read_file(out, NULL);
    assert_non_null(msg);
    if (!strstr(msg, said[i])) fprintf(stderr, "message: %s\n", msg);
    assert_non_null(strstr(msg, said[i]));
    assert_non_null(strstr(msg, cuff));
    free(msg);
  }
  unsetenv("HEXI_MESH_TEST_CHILD");
  /* the parent reads on: no zombie, no leaked pipe, the same mesh */
  same_in_child_and_in_process(cuff, NULL);
  assert_int_equal(count_fds(), fds_before);
  errno = 0;
  assert_int_equal(waitpid(-1, NULL, WNOHANG), -1);
  assert_int_equal(errno, ECHILD);
  setenv("HEXI_MESH_TIMEOUT_S", "soon", 1);
  load_fails(cuff, NULL, NULL, "HEXI_MESH_TIMEOUT_S");
  unsetenv("HEXI_MESH_TIMEOUT_S");
  unsetenv("HEXI_MESH_MEMORY_MB");
  /* a file whose header asks for 2e9 vertices: assimp runs out of the memory limit */
  if (!CHILD_MEMORY_LIMIT) return;
  const char *huge = test_tmp("huge-count.off");
  test_write_text(huge, "OFF\n2000000000 1 0\n0 0 0\n");
  setenv("HEXI_MESH_MEMORY_MB", "256", 1);
  load_fails(huge, NULL, NULL, "ran out of memory");
  unsetenv("HEXI_MESH_MEMORY_MB");
}

static void bad_files_named(void **state) {
  load_fails("/nonexistent/dir/cuff.stl", NULL, NULL, "cannot open");
  const char *step = test_tmp("cuff.step");
  test_write_text(step, "ISO-10303-21;\n");
  load_fails(step, NULL, NULL, "STL");
  const char *empty = test_tmp("empty.stl");
  test_write_text(empty, "");
  load_fails(empty, NULL, NULL, "empty");
  const char *garbage = test_tmp("garbage.obj");
  test_write_text(garbage, "# only a comment and a point\nv 1 2 3\n");
  load_fails(garbage, NULL, NULL, "no triangles");
  const char *nosolid = test_tmp("nofacets.stl");
  test_write_text(nosolid, "solid empty\nendsolid empty\n");
  load_fails(nosolid, NULL, NULL, "no triangles");
  /* a binary STL cut short in transfer, and one with bytes after its triangles: both numbers named */
  {
    size_t len = 0;
    char *src = test_read_file(HEXI_DATA_DIR "/examples/foot_strap.stl", &len);
    assert_non_null(src);
    assert_int_equal(len, 84 + 50 * 1076);
    const char *cut = test_tmp("cut.stl"), *longer = test_tmp("longer.stl");
    FILE *fp = fopen(cut, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(src, 1, 84 + 50 * 538 + 7, fp), 84 + 50 * 538 + 7);
    fclose(fp);
    load_fails(cut, NULL, NULL, "truncated binary STL: its header says 1076 triangles (53884 bytes) but the file has "
                                "26991 bytes, 538 whole triangles");
    fp = fopen(longer, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(src, 1, len, fp), len);
    for (int i = 0; i < 100; i++) fputc(0, fp);
    fclose(fp);
    load_fails(longer, NULL, NULL, "binary STL with 100 bytes after its triangles");
    free(src);
  }
  const char *dir = test_tmp("dir.stl");
  mkdir(dir, 0755);
  load_fails(dir, NULL, NULL, "directory");
  const char *flat = test_tmp("all-degenerate.off");
  test_write_text(flat, "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  load_fails(flat, NULL, NULL, "degenerate");
  assert_int_equal(test_run_hexi("mesh-info /nonexistent/cuff.stl", NULL), 2);
  char args[8192];
  snprintf(args, sizeof args, "mesh-info '%s'", step);
  assert_int_equal(test_run_hexi(args, NULL), 2);
  /* an unknown --part from the command line: exit 2 and the names on offer */
  const char *obj = test_tmp("parts.obj"), *out = test_tmp("parts.out");
  test_write_text(obj, obj_box_and_lid);
  snprintf(args, sizeof args, "mesh-info '%s' --part cuff", obj);
  assert_int_equal(test_run_hexi(args, out), 2);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, "no part named 'cuff'; the file has 2 parts: 'box', 'lid'"));
  free(text);
  snprintf(args, sizeof args, "mesh-info '%s' --part lid --quiet", obj);
  assert_int_equal(test_run_hexi(args, out), 0);
}

/* ---------------------------------------------------------------- implausible extents */

static void implausible_extents_warn(void **state) {
  /* a 120 mm cube modelled in metres (0.12) but read as the STL default, mm */
  const char *small = test_tmp("small-cube.stl");
  write_cube_stl_ascii(small, 0.12);
  int warnings = hexi_warn_count();
  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(small, NULL, NULL, &rep);
  assert_true(rep.implausible);
  assert_string_equal(rep.suggest_unit, "m");
  assert_int_equal(hexi_warn_count(), warnings + 1);
  hexi_mesh_free(m);
  m = load_ok(small, "m", NULL, &rep); /* with the right unit: quiet */
  assert_false(rep.implausible);
  assert_int_equal(hexi_warn_count(), warnings + 1);
  hexi_mesh_free(m);
  /* a 205 mm seat written in mm but declared metres: 205 m */
  const char *big = test_tmp("big-cube.stl");
  write_cube_stl_ascii(big, 205);
  m = load_ok(big, "m", NULL, &rep);
  assert_true(rep.implausible);
  assert_true(fabs(rep.extent_max - 205) < 1e-9);
  assert_string_equal(rep.suggest_unit, "mm");
  hexi_mesh_free(m);
  /* the CLI shows the suggested fix */
  char args[8192];
  const char *out = test_tmp("small.out");
  snprintf(args, sizeof args, "mesh-info '%s'", small);
  assert_int_equal(test_run_hexi(args, out), 0);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, "did you mean --unit m?"));
  free(text);
}

/* ---------------------------------------------------------------- the real scan */

static int cmp_corner(const void *a, const void *b) { return memcmp(a, b, 12); }

/* The OpenLimb below-knee skin scan (binary STL, mm): the welded vertex count
 * equals the number of distinct corner positions, counted here by sorting. */
static void real_scan_welds(void **state) {
  const char *path = HEXI_SHARED_DIR "/data/meshes/openlimb_FullSize_Mean_Skin_Shape_2025-04.stl";
  size_t len = 0;
  unsigned char *raw = (unsigned char *)test_read_file(path, &len);
  if (!raw) {
    fprintf(stderr, "real_scan_welds skipped: %s is missing (the OpenLimb scan, CC BY-SA 4.0, lives beside the "
            "repository in ../shared/data/meshes/ and is not shipped with hexi)\n", path);
    skip();
  }
  uint32_t n;
  memcpy(&n, raw + 80, 4);
  assert_int_equal(len, 84 + 50 * (size_t)n);
  float(*corner)[3] = malloc(sizeof *corner * 3 * n);
  assert_non_null(corner);
  for (uint32_t t = 0; t < n; t++) memcpy(corner[3 * t], raw + 84 + 50 * (size_t)t + 12, 36);
  for (uint32_t i = 0; i < 3 * n; i++)
    for (int k = 0; k < 3; k++)
      if (corner[i][k] == 0) corner[i][k] = 0; /* -0 is +0 */
  qsort(corner, 3 * (size_t)n, sizeof *corner, cmp_corner);
  int distinct = 0;
  for (uint32_t i = 0; i < 3 * n; i++) distinct += i == 0 || memcmp(corner[i], corner[i - 1], 12) != 0;
  free(corner);
  free(raw);

  cadin_mesh_report rep;
  hexi_mesh *m = load_ok(path, NULL, NULL, &rep);
  assert_int_equal(rep.ncorner, 3 * (int)n);
  assert_int_equal(m->ntri + rep.nrepeated + rep.nzero_area, (int)n);
  if (rep.nrepeated + rep.nzero_area == 0) assert_int_equal(m->nvert, distinct);
  assert_false(rep.implausible); /* a shank: tens of centimetres */
  assert_true(rep.extent_max > 0.1 && rep.extent_max < 0.6);
  hexi_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(stl_ascii_cad_normals_weld_to_8),
      cmocka_unit_test(stl_binary_and_units),
      cmocka_unit_test(nan_and_inf_rejected),
      cmocka_unit_test(obj_groups_are_parts),
      cmocka_unit_test(ply_tetrahedron),
      cmocka_unit_test(off_degenerate_faces_dropped),
      cmocka_unit_test(gltf_node_transforms),
      cmocka_unit_test(collada_unit_element),
      cmocka_unit_test(threemf_unit_and_names),
      cmocka_unit_test(bad_files_named),
      cmocka_unit_test(bad_vertex_index),
      cmocka_unit_test(obj_relative_indices),
      cmocka_unit_test(child_process_contains_assimp),
      cmocka_unit_test(implausible_extents_warn),
      cmocka_unit_test(real_scan_welds),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
