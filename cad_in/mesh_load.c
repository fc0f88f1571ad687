/* Mesh import through assimp: formats, node transforms, units, named parts,
 * positional welding, degenerate triangles, validation (see cad_in.h). */
#include "cad_in/cad_in.h"
#include "cad_in/mesh_private.h"

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* Where a format keeps its unit. */
typedef enum unit_kind {
  UNIT_NONE,    /* none in the file: millimetres unless --unit */
  UNIT_METRES,  /* metres by the format's spec (glTF) */
  UNIT_COLLADA, /* <asset><unit meter="..."> */
  UNIT_3MF      /* <model unit="..."> */
} unit_kind;

typedef struct format_def {
  const char *ext;   /* lowercase file extension */
  const char *name;  /* format name in messages */
  unit_kind unit;
  int mesh_names;    /* 1 when mesh names are part names (glTF, COLLADA); OBJ mesh names are materials */
} format_def;

static const format_def formats[] = {
    {"stl", "STL", UNIT_NONE, 1},   {"obj", "OBJ", UNIT_NONE, 0},     {"ply", "PLY", UNIT_NONE, 0},
    {"off", "OFF", UNIT_NONE, 0},   {"3mf", "3MF", UNIT_3MF, 0},      {"gltf", "glTF", UNIT_METRES, 1},
    {"glb", "glTF", UNIT_METRES, 1}, {"dae", "COLLADA", UNIT_COLLADA, 1},
};
static const int nformats = (int)(sizeof formats / sizeof formats[0]);

/* Unit assumed for formats without one. */
#define DEFAULT_UNIT "mm"
/* Parts named in one note, and in the unknown-part error, before "...". */
#define PART_LIST_MAX 24

const char *cadin_mesh_formats(void) {
  return "STL (.stl, ASCII or binary), OBJ (.obj), PLY (.ply), OFF (.off), 3MF (.3mf), glTF (.gltf, .glb), "
         "COLLADA (.dae)";
}

/* ---------------------------------------------------------------- 4x4 transforms
 * In double, row-major like aiMatrix4x4 (translation in the 4th column), so that
 * chains of node transforms lose nothing beyond the file's own float precision. */

static void mat_from_ai(double r[16], const struct aiMatrix4x4 *m) {
  const ai_real *a = &m->a1;
  for (int i = 0; i < 16; i++) r[i] = (double)a[i];
}

static void mat_mul(double r[16], const double a[16], const double b[16]) {
  double t[16];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double s = 0;
      for (int k = 0; k < 4; k++) s += a[4 * i + k] * b[4 * k + j];
      t[4 * i + j] = s;
    }
  memcpy(r, t, sizeof t);
}

static void mat_apply(double r[3], const double m[16], const struct aiVector3D *v, double scale) {
  double x = v->x, y = v->y, z = v->z;
  for (int i = 0; i < 3; i++) r[i] = scale * (m[4 * i] * x + m[4 * i + 1] * y + m[4 * i + 2] * z + m[4 * i + 3]);
}

static double mat_det3(const double m[16]) {
  return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
}

/* ---------------------------------------------------------------- scene walk */

/* One placement of an assimp mesh by a node. */
typedef struct instance {
  unsigned mesh;  /* index into scene->mMeshes */
  double xf[16];  /* node-to-file transform (product of the node chain) */
  int part;       /* part id */
} instance;

typedef struct loader {
  const char *path;
  const format_def *fmt;
  const struct aiScene *scene;
  const cadin_3mf_info *info3mf; /* object names of a 3MF, else NULL */
  instance *inst;
  int ninst, inst_cap;
  char **part;   /* part names (npart) */
  int npart, part_cap;
  int nunnamed;  /* instances without a usable name (named after the file later) */
  hexi_error *err;
} loader;

/* Names assimp makes up when the file has none: "", "<STL_BINARY>", OBJ's
 * "defaultobject", glTF's "nodes[3]" / "meshes[0]". */
static int is_generic_name(const char *s) {
  size_t n = strlen(s);
  if (n == 0 || (s[0] == '<' && s[n - 1] == '>') || !strcmp(s, "defaultobject")) return 1;
  const char *open = strchr(s, '[');
  if ((!strncmp(s, "nodes[", 6) || !strncmp(s, "meshes[", 7)) && s[n - 1] == ']') {
    for (const char *c = open + 1; c < s + n - 1; c++)
      if (*c < '0' || *c > '9') return 0;
    return 1;
  }
  return 0;
}

/* Id of the part with this name, adding it when new; -1 when out of memory. */
static int part_id(loader *ld, const char *name) {
  for (int i = 0; i < ld->npart; i++)
    if (!strcmp(ld->part[i], name)) return i;
  if (ld->npart == ld->part_cap) {
    int cap = ld->part_cap ? 2 * ld->part_cap : 8;
    char **p = realloc(ld->part, sizeof *p * (size_t)cap);
    if (!p) return -1;
    ld->part = p;
    ld->part_cap = cap;
  }
  char *copy = strdup(name);
  if (!copy) return -1;
  ld->part[ld->npart] = copy;
  return ld->npart++;
}

/* The part name of a mesh placed by a node: the node's name (a 3MF object's name
 * attribute in place of assimp's "Object_<id>"), else the mesh's name where the
 * format names meshes, else "" (unnamed). */
static const char *instance_name(const loader *ld, const struct aiNode *node, const struct aiMesh *mesh) {
  const char *n = node->mName.data;
  if (ld->info3mf && !strncmp(n, "Object_", 7)) {
    int id = atoi(n + 7);
    for (int i = 0; i < ld->info3mf->nobject; i++)
      if (ld->info3mf->object_id[i] == id) return ld->info3mf->object_name[i];
  }
  if (node != ld->scene->mRootNode && !is_generic_name(n)) return n;
  if (ld->fmt->mesh_names && !is_generic_name(mesh->mName.data)) return mesh->mName.data;
  return "";
}

static hexi_status walk(loader *ld, const struct aiNode *node, const double parent[16]) {
  double xf[16];
  mat_from_ai(xf, &node->mTransformation);
  mat_mul(xf, parent, xf);
  for (unsigned i = 0; i < node->mNumMeshes; i++) {
    if (node->mMeshes[i] >= ld->scene->mNumMeshes) continue;
    if (ld->ninst == ld->inst_cap) {
      int cap = ld->inst_cap ? 2 * ld->inst_cap : 16;
      instance *p = realloc(ld->inst, sizeof *p * (size_t)cap);
      if (!p) return hexi_fail(ld->err, HEXI_ECOMPUTE, "%s: out of memory", ld->path);
      ld->inst = p;
      ld->inst_cap = cap;
    }
    instance *in = &ld->inst[ld->ninst++];
    in->mesh = node->mMeshes[i];
    memcpy(in->xf, xf, sizeof xf);
    const char *name = instance_name(ld, node, ld->scene->mMeshes[in->mesh]);
    in->part = name[0] ? part_id(ld, name) : -1 - ld->nunnamed++;
    if (name[0] && in->part < 0) return hexi_fail(ld->err, HEXI_ECOMPUTE, "%s: out of memory", ld->path);
  }
  for (unsigned c = 0; c < node->mNumChildren; c++) {
    hexi_status st = walk(ld, node->mChildren[c], xf);
    if (st) return st;
  }
  return HEXI_OK;
}

/* Name unnamed instances after the file: "<stem>", or "<stem>_<k>" when several. */
static hexi_status name_unnamed(loader *ld) {
  if (!ld->nunnamed) return HEXI_OK;
  const char *base = strrchr(ld->path, '/');
  base = base ? base + 1 : ld->path;
  char stem[256];
  snprintf(stem, sizeof stem, "%s", base);
  char *dot = strrchr(stem, '.');
  if (dot && dot != stem) *dot = '\0';
  for (int i = 0; i < ld->ninst; i++) {
    if (ld->inst[i].part >= 0) continue;
    char name[300];
    if (ld->nunnamed == 1)
      snprintf(name, sizeof name, "%s", stem);
    else
      snprintf(name, sizeof name, "%s_%d", stem, -ld->inst[i].part);
    ld->inst[i].part = part_id(ld, name);
    if (ld->inst[i].part < 0) return hexi_fail(ld->err, HEXI_ECOMPUTE, "%s: out of memory", ld->path);
  }
  return HEXI_OK;
}

/* "a, b, c" (at most PART_LIST_MAX names, then ", ...") into buf. */
static void part_list(const loader *ld, char *buf, size_t size) {
  buf[0] = '\0';
  size_t len = 0;
  for (int i = 0; i < ld->npart && len < size; i++) {
    if (i == PART_LIST_MAX) {
      snprintf(buf + len, size - len, ", ... (%d in all)", ld->npart);
      return;
    }
    len += (size_t)snprintf(buf + len, size - len, "%s'%s'", i ? ", " : "", ld->part[i]);
  }
}

static void loader_free(loader *ld) {
  for (int i = 0; i < ld->npart; i++) free(ld->part[i]);
  free(ld->part);
  free(ld->inst);
  if (ld->scene) aiReleaseImport(ld->scene);
}

/* ---------------------------------------------------------------- checks */

static const format_def *format_of(const char *path) {
  char ext[16];
  hexi_path_ext(path, ext, sizeof ext);
  for (int i = 0; i < nformats; i++)
    if (!strcmp(ext, formats[i].ext)) return &formats[i];
  return NULL;
}

static hexi_status check_file(const char *path, const format_def **fmt, hexi_error *err) {
  struct stat sb;
  if (stat(path, &sb) != 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: cannot open the mesh file (%s); check the path", path, strerror(errno));
  if (S_ISDIR(sb.st_mode)) return hexi_fail(err, HEXI_EINPUT, "%s: is a directory, not a mesh file", path);
  FILE *fp = fopen(path, "rb");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot read the mesh file (%s)", path, strerror(errno));
  fclose(fp);
  *fmt = format_of(path);
  if (!*fmt) {
    char ext[16];
    hexi_path_ext(path, ext, sizeof ext);
    return hexi_fail(err, HEXI_EINPUT,
                     "%s: unknown mesh format '%s%s'; hexi reads %s. From CAD formats such as STEP, IGES or "
                     "SLDPRT, export a mesh (binary STL or 3MF), see docs/meshes.md",
                     path, ext[0] ? "." : "", ext[0] ? ext : "no extension", cadin_mesh_formats());
  }
  if (sb.st_size == 0) return hexi_fail(err, HEXI_EINPUT, "%s: the file is empty; export the mesh again", path);
  return HEXI_OK;
}

/* Warn (or, when refuse is set, fail with HEXI_EINPUT) when the largest extent is
 * implausible for a body interface, with the --unit (of mm, cm, m, in) that brings
 * it nearest to a typical interface size. */
static hexi_status check_extents(const char *path, const char *part, const hexi_mesh *m, const char *unit_from,
                                 int refuse, cadin_mesh_report *rep, hexi_error *err) {
  double lo[3], hi[3];
  hexi_mesh_bounds(m, lo, hi);
  double ext = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
  rep->extent_max = ext;
  if (ext >= CADIN_EXTENT_MIN && ext <= CADIN_EXTENT_MAX) return HEXI_OK;
  rep->implausible = 1;
  static const char *const options[] = {"mm", "cm", "m", "in"};
  double best = INFINITY;
  for (int i = 0; i < 4; i++) {
    double e = ext / m->unit_scale * cadin_unit_scale(options[i]);
    if (!strcmp(options[i], m->unit) || e < CADIN_EXTENT_MIN || e > CADIN_EXTENT_MAX) continue;
    double d = fabs(log(e / CADIN_EXTENT_TYPICAL));
    if (d < best) {
      best = d;
      snprintf(rep->suggest_unit, sizeof rep->suggest_unit, "%s", options[i]);
    }
  }
  char fix[96];
  if (rep->suggest_unit[0])
    snprintf(fix, sizeof fix, "did you mean --unit %s?", rep->suggest_unit);
  else
    snprintf(fix, sizeof fix, "check the unit of the CAD export");
  const char *from = !strcmp(unit_from, "option") ? "given by --unit" : !strcmp(unit_from, "file") ? "the file's unit" : "the default";
  char msg[HEXI_ERR_MSG];
  snprintf(msg, sizeof msg,
           "%s%s%s%s: the mesh is %.4g m across (largest extent), implausibly %s for a body interface "
           "(expected %g m to %g m) with coordinates in %s (%s); %s",
           path, part ? " (part '" : "", part ? part : "", part ? "')" : "", ext, ext > CADIN_EXTENT_MAX ? "large" : "small",
           CADIN_EXTENT_MIN, CADIN_EXTENT_MAX, m->unit, from, fix);
  if (refuse) return hexi_fail(err, HEXI_EINPUT, "%s", msg);
  hexi_warn("%s", msg);
  return HEXI_OK;
}

/* Nodes present and not nested deeper than walk's recursion should go. */
static hexi_status check_nodes(const char *path, const struct aiNode *node, int depth, hexi_error *err) {
  if (depth > 1000)
    return hexi_fail(err, HEXI_EINPUT, "%s: the scene's nodes are nested more than 1000 deep; export the mesh again "
                                       "from CAD (binary STL, for example)",
                     path);
  if (node->mNumMeshes && !node->mMeshes) goto broken;
  if (node->mNumChildren && !node->mChildren) goto broken;
  for (unsigned c = 0; c < node->mNumChildren; c++) {
    if (!node->mChildren[c]) goto broken;
    hexi_status st = check_nodes(path, node->mChildren[c], depth + 1, err);
    if (st) return st;
  }
  return HEXI_OK;
broken:
  return hexi_fail(err, HEXI_EINPUT, "%s: assimp read an inconsistent scene (node '%s' without its mesh or child "
                                     "list); export the mesh again from CAD (binary STL, for example)",
                   path, node->mName.data);
}

/* What gather and walk rely on in the scene assimp read: meshes, vertex and face
 * arrays present, every vertex index of every face below its mesh's vertex count,
 * nodes present (walk skips node mesh indices out of range). */
static hexi_status check_scene(const char *path, const struct aiScene *scene, hexi_error *err) {
  if (scene->mNumMeshes && !scene->mMeshes) goto broken;
  for (unsigned i = 0; i < scene->mNumMeshes; i++) {
    const struct aiMesh *am = scene->mMeshes[i];
    if (!am || (am->mNumVertices && !am->mVertices) || (am->mNumFaces && !am->mFaces)) goto broken;
    int many = scene->mNumMeshes > 1;
    for (unsigned f = 0; f < am->mNumFaces; f++) {
      const struct aiFace *face = &am->mFaces[f];
      if (face->mNumIndices && !face->mIndices) goto broken;
      for (unsigned k = 0; k < face->mNumIndices; k++)
        if (face->mIndices[k] >= am->mNumVertices)
          return hexi_fail(err, HEXI_EINPUT,
                           "%s: face %u (counting from 0)%s%s%s refers to vertex %u, but the %s has %u vertices (0 to "
                           "%u); the export is broken: export the mesh again from CAD (binary STL, for example)",
                           path, f, many ? " of mesh '" : "", many ? am->mName.data : "", many ? "'" : "",
                           face->mIndices[k], many ? "mesh" : "file", am->mNumVertices,
                           am->mNumVertices ? am->mNumVertices - 1 : 0);
    }
  }
  return check_nodes(path, scene->mRootNode, 0, err);
broken:
  return hexi_fail(err, HEXI_EINPUT, "%s: assimp read an inconsistent scene (a mesh without its vertex or face "
                                     "arrays); export the mesh again from CAD (binary STL, for example)",
                   path);
}

/* Next token of an OFF file into tok, skipping '#' comments and counting lines; 0 at the end. */
static int off_token(FILE *fp, char *tok, size_t size, int *line) {
  int c;
  for (;;) {
    c = fgetc(fp);
    if (c == EOF) return 0;
    if (c == '\n') (*line)++;
    if (c == '#') {
      while ((c = fgetc(fp)) != EOF && c != '\n') {
      }
      if (c == EOF) return 0;
      (*line)++;
      continue;
    }
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') break;
  }
  size_t n = 0;
  while (c != EOF && c != ' ' && c != '\t' && c != '\r' && c != '\n' && c != '#') {
    if (n + 1 < size) tok[n++] = (char)c;
    c = fgetc(fp);
  }
  tok[n] = '\0';
  if (c != EOF) ungetc(c, fp);
  return 1;
}

/* Skip to the end of the current line. */
static void off_skip_line(FILE *fp, int *line) {
  int c;
  while ((c = fgetc(fp)) != EOF && c != '\n') {
  }
  if (c == '\n') (*line)++;
}

/* assimp clamps an OFF face's out-of-range vertex index to the last vertex and reads on,
 * so hexi checks OFF files itself: header, "V F E" counts, V vertex lines, then each face
 * "n i1 .. in". Only the indices are judged here; anything else assimp reports. */
/* A binary STL is 84 bytes of header and count, then 50 bytes per triangle: a file of another size
 * (truncated in transfer, or with bytes after its triangles) is refused here with both numbers, where
 * assimp says only "Failed to determine STL storage representation". A file that starts with "solid"
 * and does not have a binary STL's size is ASCII: left to assimp. */
static hexi_status check_stl_size(const char *path, hexi_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return HEXI_OK;
  unsigned char head[512];
  size_t got = fread(head, 1, sizeof head, fp);
  long size = fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
  fclose(fp);
  /* a file starting "solid" is ASCII (or a binary one whose header says solid: then its size fits) */
  int ascii = got >= 5 && !memcmp(head, "solid", 5);
  if (size < 0) return HEXI_OK;
  if (ascii && size < 84) return HEXI_OK;
  if (size < 84)
    return hexi_fail(err, HEXI_EINPUT, "%s: a binary STL needs an 84-byte header; the file has %ld bytes (truncated?): "
                     "export it again", path, size);
  unsigned long n = (unsigned long)head[80] | (unsigned long)head[81] << 8 | (unsigned long)head[82] << 16 |
                    (unsigned long)head[83] << 24;
  double want = 84.0 + 50.0 * (double)n;
  if (ascii && (double)size != want) return HEXI_OK;
  if ((double)size < want)
    return hexi_fail(err, HEXI_EINPUT, "%s: truncated binary STL: its header says %lu triangles (%.0f bytes) but the "
                     "file has %ld bytes, %ld whole triangles; the file was cut short: export or copy it again", path,
                     n, want, size, (size - 84) / 50);
  if ((double)size > want)
    return hexi_fail(err, HEXI_EINPUT, "%s: binary STL with %.0f bytes after its triangles: its header says %lu "
                     "triangles (%.0f bytes) but the file has %ld bytes; export it again (or it is not an STL)",
                     path, (double)size - want, n, want, size);
  return HEXI_OK;
}

/* OBJ faces refer to the vertices defined before them (1-based, or negative counting back from the
 * last): a face outside them is refused naming its line, where assimp says only "vertex index out of
 * range". Only the vertex part of v/vt/vn is checked. */
static hexi_status check_obj_indices(const char *path, hexi_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return HEXI_OK;
  char buf[4096];
  long nv = 0;
  int line = 0;
  hexi_status st = HEXI_OK;
  while (!st && fgets(buf, sizeof buf, fp)) {
    line++;
    size_t len = strlen(buf);
    int whole = len && buf[len - 1] == '\n';
    if (buf[0] == 'v' && (buf[1] == ' ' || buf[1] == '\t')) nv++;
    else if (buf[0] == 'f' && (buf[1] == ' ' || buf[1] == '\t')) {
      for (char *p = buf + 2; *p && !st;) {
        while (*p == ' ' || *p == '\t') p++;
        if (!*p || *p == '\n' || *p == '\r' || *p == '#') break;
        char *end;
        long i = strtol(p, &end, 10);
        if (end == p) break; /* not a number: assimp judges the line */
        long at = i > 0 ? i : nv + i + 1;
        if (i == 0 || at < 1 || at > nv)
          st = hexi_fail(err, HEXI_EINPUT, "%s:%d: a face refers to vertex %ld, but %ld vertices are defined before it; "
                         "the export is broken: export the mesh again from CAD (binary STL, for example)",
                         path, line, i, nv);
        p = end;
        while (*p && *p != ' ' && *p != '\t' && *p != '\n') p++; /* the /vt/vn part */
      }
    }
    /* a line longer than the buffer: skip its rest */
    while (!whole && len == sizeof buf - 1 && fgets(buf, sizeof buf, fp)) {
      len = strlen(buf);
      whole = len && buf[len - 1] == '\n';
    }
  }
  fclose(fp);
  return st;
}

static hexi_status check_off_indices(const char *path, hexi_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return HEXI_OK;
  char tok[64];
  int line = 1;
  long nv = -1, nf = -1;
  if (!off_token(fp, tok, sizeof tok, &line)) goto out;
  char *end;
  if (strstr(tok, "OFF")) {
    if (!off_token(fp, tok, sizeof tok, &line)) goto out;
  }
  nv = strtol(tok, &end, 10);
  if (*end || !off_token(fp, tok, sizeof tok, &line)) goto out;
  nf = strtol(tok, &end, 10);
  if (*end || nv < 0 || nf < 0) goto out;
  off_skip_line(fp, &line);
  for (long v = 0; v < nv; v++) {
    if (!off_token(fp, tok, sizeof tok, &line)) goto out;
    off_skip_line(fp, &line);
  }
  for (long f = 0; f < nf; f++) {
    if (!off_token(fp, tok, sizeof tok, &line)) goto out;
    long n = strtol(tok, &end, 10);
    if (*end || n < 0) goto out;
    for (long k = 0; k < n; k++) {
      if (!off_token(fp, tok, sizeof tok, &line)) goto out;
      long vi = strtol(tok, &end, 10);
      if (*end) goto out;
      if (vi < 0 || vi >= nv) {
        fclose(fp);
        return hexi_fail(err, HEXI_EINPUT,
                         "%s:%d: face %ld (counting from 0) refers to vertex %ld, but the file has %ld vertices (0 to %ld); the export "
                         "is broken: export the mesh again from CAD (binary STL, for example)",
                         path, line, f, vi, nv, nv ? nv - 1 : 0);
      }
    }
    off_skip_line(fp, &line);
  }
out:
  fclose(fp);
  return HEXI_OK;
}

/* ---------------------------------------------------------------- units */

/* Decide the unit: opt->unit, else the file's, else DEFAULT_UNIT. *factor maps
 * assimp's coordinates to metres (assimp already scales COLLADA to metres). */
static hexi_status decide_unit(const char *path, const format_def *fmt, const cadin_mesh_options *opt,
                               const cadin_3mf_info *info3mf, hexi_mesh *m, double *factor, cadin_mesh_report *rep,
                               hexi_error *err) {
  double applied = 1.0;
  switch (fmt->unit) {
  case UNIT_NONE:
    m->unit_scale = cadin_unit_scale(DEFAULT_UNIT);
    snprintf(m->unit, sizeof m->unit, DEFAULT_UNIT);
    snprintf(rep->unit_from, sizeof rep->unit_from, "default");
    break;
  case UNIT_METRES:
    m->unit_scale = 1.0;
    snprintf(m->unit, sizeof m->unit, "m");
    snprintf(rep->unit_from, sizeof rep->unit_from, "file");
    break;
  case UNIT_COLLADA: {
    double meter = 1;
    hexi_status st = cadin_collada_unit(path, &meter, m->unit, sizeof m->unit, err);
    if (st) return st;
    m->unit_scale = meter;
    applied = (double)(ai_real)meter; /* assimp scales the root node by meter in its own precision */
    snprintf(rep->unit_from, sizeof rep->unit_from, "file");
    break;
  }
  case UNIT_3MF:
    m->unit_scale = info3mf->unit_scale;
    snprintf(m->unit, sizeof m->unit, "%s", info3mf->unit);
    snprintf(rep->unit_from, sizeof rep->unit_from, "file");
    break;
  }
  if (opt && opt->unit) {
    double s = cadin_unit_scale(opt->unit);
    if (s == 0) return hexi_fail(err, HEXI_EINPUT, "unknown unit '%s' for %s; use mm, cm, m or in", opt->unit, path);
    m->unit_scale = s;
    snprintf(m->unit, sizeof m->unit, "%s", opt->unit);
    snprintf(rep->unit_from, sizeof rep->unit_from, "option");
  }
  *factor = m->unit_scale / applied;
  return HEXI_OK;
}

/* ---------------------------------------------------------------- the loader */

/* Replace the mesh's single default part by the loader's parts (or the one kept). */
static hexi_status set_parts(hexi_mesh *m, loader *ld, int keep, hexi_error *err) {
  int n = keep >= 0 ? 1 : ld->npart;
  char **names = calloc((size_t)n, sizeof *names);
  if (!names) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", ld->path);
  for (int i = 0; i < n; i++) {
    names[i] = strdup(ld->part[keep >= 0 ? keep : i]);
    if (!names[i]) {
      for (int j = 0; j < i; j++) free(names[j]);
      free(names);
      return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", ld->path);
    }
  }
  for (int i = 0; i < m->npart; i++) free(m->part_name[i]);
  free(m->part_name);
  m->part_name = names;
  m->npart = n;
  return HEXI_OK;
}

/* Index of the part opt_part names: exact, else the one case-insensitive match. */
static int find_part(const loader *ld, const char *name) {
  int found = -1, nfound = 0;
  for (int i = 0; i < ld->npart; i++)
    if (!strcmp(ld->part[i], name)) return i;
  for (int i = 0; i < ld->npart; i++)
    if (!strcasecmp(ld->part[i], name)) {
      found = i;
      nfound++;
    }
  return nfound == 1 ? found : -1;
}

/* Transform, check and weld the triangles of the kept instances into m. */
static hexi_status gather(loader *ld, int keep, double factor, hexi_mesh *m, cadin_mesh_report *rep) {
  cadin_welder w;
  hexi_status st = cadin_welder_init(&w, m->vert, 3 * m->ntri, ld->err);
  if (st) return st;
  int t = 0;
  for (int i = 0; i < ld->ninst && st == HEXI_OK; i++) {
    const instance *in = &ld->inst[i];
    if (keep >= 0 && in->part != keep) continue;
    const struct aiMesh *am = ld->scene->mMeshes[in->mesh];
    int flip = mat_det3(in->xf) < 0; /* a mirroring transform turns the winding over */
    for (unsigned f = 0; f < am->mNumFaces && st == HEXI_OK; f++) {
      const struct aiFace *face = &am->mFaces[f];
      if (face->mNumIndices != 3) continue;
      int id[3];
      for (int k = 0; k < 3; k++) {
        unsigned vi = face->mIndices[k];
        double p[3];
        mat_apply(p, in->xf, &am->mVertices[vi], factor);
        if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
          st = hexi_fail(ld->err, HEXI_EINPUT,
                         "%s (part '%s'): vertex %u of triangle %u has a non-finite coordinate (%g, %g, %g); "
                         "the export is broken: export the mesh again or repair it",
                         ld->path, ld->part[in->part], vi, f + 1, am->mVertices[vi].x, am->mVertices[vi].y, am->mVertices[vi].z);
          break;
        }
        id[k] = cadin_welder_add(&w, p);
      }
      if (st) break;
      int *tri = m->tri + 3 * (size_t)t;
      tri[0] = id[0];
      tri[1] = flip ? id[2] : id[1];
      tri[2] = flip ? id[1] : id[2];
      m->tri_part[t] = keep >= 0 ? 0 : in->part;
      t++;
    }
  }
  m->nvert = w.nvert;
  m->ntri = t;
  rep->ncorner = 3 * t;
  cadin_welder_free(&w);
  return st;
}

hexi_status cadin_mesh_load_in_process(const char *path, const cadin_mesh_options *opt, hexi_mesh **out,
                                       cadin_mesh_report *report, hexi_error *err) {
  *out = NULL;
  cadin_mesh_report rep_local;
  cadin_mesh_report *rep = report ? report : &rep_local;
  memset(rep, 0, sizeof *rep);
  const format_def *fmt = NULL;
  hexi_status st = check_file(path, &fmt, err);
  if (st) return st;
  snprintf(rep->format, sizeof rep->format, "%s", fmt->name);

  cadin_3mf_info info3mf;
  memset(&info3mf, 0, sizeof info3mf);
  if (fmt->unit == UNIT_3MF && (st = cadin_3mf_read(path, &info3mf, err))) return st;

  loader ld;
  memset(&ld, 0, sizeof ld);
  ld.path = path;
  ld.fmt = fmt;
  ld.err = err;
  ld.info3mf = fmt->unit == UNIT_3MF ? &info3mf : NULL;
  hexi_mesh *m = NULL;

  /* Keep COLLADA's coordinates as the CAD model has them (assimp would rotate
   * Z_UP files to Y_UP); frames computed on them must go back to the same model. */
  struct aiPropertyStore *props = aiCreatePropertyStore();
  if (!props) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  /* Read without post-processing, check what assimp read (triangulating or gathering a
   * face with a bad vertex index reads past the vertex array), then triangulate. hexi
   * checks the scene itself rather than asking for aiProcess_ValidateDataStructure:
   * when that validation fails, assimp 5.2's aiApplyPostProcessing frees the scene
   * twice, and at import it would pre-empt the messages below with assimp's own. */
  if ((fmt == &formats[3] && (st = check_off_indices(path, err))) || (fmt == &formats[0] && (st = check_stl_size(path, err))) ||
      (fmt == &formats[1] && (st = check_obj_indices(path, err)))) {
    aiReleasePropertyStore(props);
    goto done;
  }
  ld.scene = aiImportFileExWithProperties(path, 0, NULL, props);
  aiReleasePropertyStore(props);
  if (ld.scene && ld.scene->mRootNode) {
    if ((st = check_scene(path, ld.scene, err))) goto done;
    ld.scene = aiApplyPostProcessing(ld.scene, aiProcess_Triangulate);
    if (!ld.scene) {
      st = hexi_fail(err, HEXI_EINPUT, "%s: assimp could not triangulate the faces of the %s file; export the mesh "
                                       "again from CAD (binary STL, for example)",
                     path, fmt->name);
      goto done;
    }
  }
  if (!ld.scene || !ld.scene->mRootNode) {
    const char *why = aiGetErrorString();
    st = hexi_fail(err, HEXI_EINPUT, "%s: cannot read the file as %s (%s); %s", path, fmt->name, why,
                   strstr(why, "out of range") ? "a face refers to a vertex the file does not have: the export is "
                                                 "broken, export the mesh again from CAD (binary STL, for example)"
                                               : "export it again, or check that the extension matches the content");
    goto done;
  }
  double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  if ((st = walk(&ld, ld.scene->mRootNode, identity)) || (st = name_unnamed(&ld))) goto done;
  rep->npart_file = ld.npart;

  int keep = -1;
  if (opt && opt->part) {
    keep = find_part(&ld, opt->part);
    if (keep < 0) {
      char list[HEXI_ERR_MSG / 2];
      part_list(&ld, list, sizeof list);
      st = hexi_fail(err, HEXI_EINPUT, "%s: no part named '%s'; the file has %d part%s: %s", path, opt->part, ld.npart,
                     ld.npart == 1 ? "" : "s", list);
      goto done;
    }
  }

  size_t ntri = 0;
  for (int i = 0; i < ld.ninst; i++) {
    if (keep >= 0 && ld.inst[i].part != keep) continue;
    const struct aiMesh *am = ld.scene->mMeshes[ld.inst[i].mesh];
    for (unsigned f = 0; f < am->mNumFaces; f++) {
      if (am->mFaces[f].mNumIndices == 3)
        ntri++;
      else
        rep->nskipped++;
    }
  }
  if (ntri > (size_t)(INT_MAX / 3)) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: %zu triangles are more than hexi handles (%d); decimate the mesh", path, ntri, INT_MAX / 3);
    goto done;
  }
  if (ntri == 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s%s%s%s: holds no triangles%s; export the surface as a triangle mesh", path,
                   keep >= 0 ? " (part '" : "", keep >= 0 ? ld.part[keep] : "", keep >= 0 ? "')" : "",
                   rep->nskipped ? " (only points or lines)" : "");
    goto done;
  }
  m = hexi_mesh_alloc(3 * (int)ntri, (int)ntri, "mesh");
  if (!m) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for %zu triangles", path, ntri);
    goto done;
  }
  /* Later messages (repair, axis fit, sampling) name the part through source. */
  if (keep >= 0)
    snprintf(m->source, sizeof m->source, "%s (part '%s')", path, ld.part[keep]);
  else
    snprintf(m->source, sizeof m->source, "%s", path);
  double factor = 1;
  if ((st = decide_unit(path, fmt, opt, ld.info3mf, m, &factor, rep, err)) || (st = set_parts(m, &ld, keep, err)) ||
      (st = gather(&ld, keep, factor, m, rep)) ||
      (st = cadin_mesh_drop_degenerate(m, &rep->nrepeated, &rep->nzero_area, err)))
    goto done;
  double *shrunk = realloc(m->vert, sizeof(double) * 3 * (size_t)(m->nvert > 0 ? m->nvert : 1));
  if (shrunk) m->vert = shrunk;

  const char *part_label = keep >= 0 ? ld.part[keep] : NULL;
  if (rep->nrepeated + rep->nzero_area)
    hexi_note("%s: dropped %d degenerate triangle%s (%d with a repeated vertex after welding, %d of zero area)", path,
              rep->nrepeated + rep->nzero_area, rep->nrepeated + rep->nzero_area == 1 ? "" : "s", rep->nrepeated,
              rep->nzero_area);
  if (m->ntri == 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s%s%s%s: every triangle is degenerate (zero area); export the surface again", path,
                   part_label ? " (part '" : "", part_label ? part_label : "", part_label ? "')" : "");
    goto done;
  }
  if (rep->nskipped) hexi_note("%s: skipped %d points and line segments (not triangles)", path, rep->nskipped);
  if (fmt->unit == UNIT_NONE && !(opt && opt->unit))
    hexi_note("%s: %s files carry no unit; reading millimetres (--unit mm|cm|m|in to change)", path, fmt->name);
  if (keep < 0 && ld.npart > 1) {
    char list[2048];
    part_list(&ld, list, sizeof list);
    hexi_note("%s: merged %d parts: %s (--part NAME keeps one)", path, ld.npart, list);
  }
  st = check_extents(path, part_label, m, rep->unit_from, opt && opt->refuse_implausible, rep, err);

done:
  loader_free(&ld);
  cadin_3mf_free(&info3mf);
  if (st) {
    hexi_mesh_free(m);
    return st;
  }
  *out = m;
  return HEXI_OK;
}

hexi_status cadin_check_mesh_file(const char *path, hexi_error *err) {
  const format_def *fmt = NULL;
  return check_file(path, &fmt, err);
}
