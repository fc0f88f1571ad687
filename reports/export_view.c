/* Contact frames for viewing (PLY, glTF) through assimp's exporter: the
 * interface surface plus a small arrow glyph per frame axis. The scene is built
 * here in plain C from assimp's C structs (assimp copies it before exporting and
 * never frees what we allocate). */
#include "reports/export_util.h"

#include <assimp/cexport.h>
#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/mesh.h>
#include <assimp/scene.h>
#include <dirent.h>
#include <errno.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string.h>

/* Base width of an axis arrow as a fraction of its length. */
#define GLYPH_WIDTH_RATIO 0.2

enum { MESH_SURFACE, MESH_N, MESH_T, MESH_B, NMESH };

static const char *mesh_name[NMESH] = {"surface", "frames_n", "frames_t", "frames_b"};
static const float mesh_color[NMESH][4] = {{0.7f, 0.7f, 0.7f, 1}, {0.9f, 0.1f, 0.1f, 1}, {0.1f, 0.8f, 0.1f, 1},
                                           {0.1f, 0.2f, 0.9f, 1}};

static void set_string(struct aiString *s, const char *text) {
  size_t n = strlen(text);
  if (n >= MAXLEN) n = MAXLEN - 1;
  memcpy(s->data, text, n);
  s->data[n] = '\0';
  s->length = (ai_uint32)n;
}

static struct aiMaterialProperty *new_property(const char *key, enum aiPropertyTypeInfo type, const void *data,
                                               unsigned len) {
  struct aiMaterialProperty *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->mData = malloc(len);
  if (!p->mData) {
    free(p);
    return NULL;
  }
  set_string(&p->mKey, key);
  p->mType = type;
  p->mDataLength = len;
  memcpy(p->mData, data, len);
  return p;
}

/* A material with a name, a diffuse and base colour, two-sided. NULL when out of memory. */
static struct aiMaterial *new_material(const char *name, const float rgba[4]) {
  struct aiMaterial *m = calloc(1, sizeof *m);
  enum { NPROP = 4 };
  if (!m || !(m->mProperties = calloc(NPROP, sizeof *m->mProperties))) {
    free(m);
    return NULL;
  }
  m->mNumAllocated = NPROP;
  /* A string property holds its length (32 bits) followed by the text and a NUL. */
  unsigned char sbuf[4 + MAXLEN];
  ai_uint32 n = (ai_uint32)strlen(name);
  if (n > MAXLEN - 1) n = MAXLEN - 1;
  memcpy(sbuf, &n, 4);
  memcpy(sbuf + 4, name, n);
  sbuf[4 + n] = 0;
  ai_real color[4] = {rgba[0], rgba[1], rgba[2], rgba[3]};
  int two_sided = 1;
  struct aiMaterialProperty *p[NPROP] = {
      new_property("?mat.name", aiPTI_String, sbuf, 4 + n + 1),
      new_property("$clr.diffuse", aiPTI_Float, color, sizeof color),
      new_property("$clr.base", aiPTI_Float, color, sizeof color),
      new_property("$mat.twosided", aiPTI_Integer, &two_sided, sizeof two_sided),
  };
  for (int k = 0; k < NPROP; k++) m->mProperties[m->mNumProperties++] = p[k];
  return m;
}

static void free_material(struct aiMaterial *m) {
  if (!m) return;
  for (unsigned k = 0; k < m->mNumProperties; k++) {
    if (m->mProperties[k]) free(m->mProperties[k]->mData);
    free(m->mProperties[k]);
  }
  free(m->mProperties);
  free(m);
}

/* A triangle mesh with room for nvert vertices (with colours) and ntri faces. */
static struct aiMesh *new_mesh(const char *name, unsigned nvert, unsigned ntri, unsigned material) {
  struct aiMesh *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  set_string(&m->mName, name);
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mMaterialIndex = material;
  m->mNumVertices = nvert;
  m->mNumFaces = ntri;
  m->mVertices = calloc(nvert ? nvert : 1, sizeof *m->mVertices);
  m->mColors[0] = calloc(nvert ? nvert : 1, sizeof *m->mColors[0]);
  m->mFaces = calloc(ntri ? ntri : 1, sizeof *m->mFaces);
  unsigned *idx = calloc(3 * (size_t)(ntri ? ntri : 1), sizeof *idx);
  if (!m->mVertices || !m->mColors[0] || !m->mFaces || !idx) {
    free(idx);
    free(m->mVertices);
    free(m->mColors[0]);
    free(m->mFaces);
    free(m);
    return NULL;
  }
  m->mFaces[0].mIndices = idx; /* owns the index block, also when ntri is 0 */
  for (unsigned f = 0; f < ntri; f++) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = idx + 3 * f;
  }
  return m;
}

static void free_mesh(struct aiMesh *m) {
  if (!m) return;
  if (m->mFaces) free(m->mFaces[0].mIndices);
  free(m->mFaces);
  free(m->mVertices);
  free(m->mColors[0]);
  free(m);
}

static void put_vertex(struct aiMesh *m, unsigned v, const double p[3], double scale, const float rgba[4]) {
  m->mVertices[v].x = (ai_real)(p[0] * scale);
  m->mVertices[v].y = (ai_real)(p[1] * scale);
  m->mVertices[v].z = (ai_real)(p[2] * scale);
  m->mColors[0][v].r = rgba[0], m->mColors[0][v].g = rgba[1], m->mColors[0][v].b = rgba[2], m->mColors[0][v].a = rgba[3];
}

/* The viewing scene: root node with one child node per mesh. */
typedef struct view_scene {
  struct aiScene scene;
  struct aiNode root, child[NMESH];
  struct aiNode *child_ptr[NMESH];
  unsigned child_mesh[NMESH];
  struct aiMesh *mesh[NMESH];
  struct aiMaterial *material[NMESH];
} view_scene;

static void identity(struct aiMatrix4x4 *t) {
  memset(t, 0, sizeof *t);
  t->a1 = t->b2 = t->c3 = t->d4 = 1;
}

static void view_scene_free(view_scene *v) {
  for (int k = 0; k < NMESH; k++) {
    free_mesh(v->mesh[k]);
    free_material(v->material[k]);
  }
}

/* Fill v; scale is the file's unit per metre. Returns 0, or -1 out of memory. */
static int view_scene_build(view_scene *v, const hexi_frameset *set, const hexi_mesh *surface, double glyph,
                            double scale, const char *title) {
  memset(v, 0, sizeof *v);
  int nmesh = 0;
  for (int k = surface ? 0 : 1; k < NMESH; k++) {
    unsigned nvert = k == MESH_SURFACE ? (unsigned)surface->nvert : 3u * (unsigned)set->nframe;
    unsigned ntri = k == MESH_SURFACE ? (unsigned)surface->ntri : (unsigned)set->nframe;
    v->material[nmesh] = new_material(mesh_name[k], mesh_color[k]);
    v->mesh[nmesh] = new_mesh(mesh_name[k], nvert, ntri, (unsigned)nmesh);
    if (!v->material[nmesh] || !v->mesh[nmesh]) {
      nmesh++;
      view_scene_free(v);
      return -1;
    }
    struct aiMesh *m = v->mesh[nmesh];
    if (k == MESH_SURFACE) {
      for (int i = 0; i < surface->nvert; i++) put_vertex(m, (unsigned)i, &surface->vert[3 * i], scale, mesh_color[k]);
      for (int f = 0; f < surface->ntri; f++)
        for (int c = 0; c < 3; c++) m->mFaces[f].mIndices[c] = (unsigned)surface->tri[3 * f + c];
    } else {
      for (int i = 0; i < set->nframe; i++) {
        const hexi_frame *f = &set->frame[i];
        /* The arrow's base lies across a neighbouring axis: n and b across t, t across b. */
        const double *axis = k == MESH_N ? f->n : k == MESH_T ? f->t : f->b;
        const double *across = k == MESH_T ? f->b : f->t;
        double p[3][3];
        hexi_v3_axpy(p[0], f->o, -0.5 * GLYPH_WIDTH_RATIO * glyph, across);
        hexi_v3_axpy(p[1], f->o, 0.5 * GLYPH_WIDTH_RATIO * glyph, across);
        hexi_v3_axpy(p[2], f->o, glyph, axis);
        for (unsigned c = 0; c < 3; c++) {
          put_vertex(m, 3u * (unsigned)i + c, p[c], scale, mesh_color[k]);
          m->mFaces[i].mIndices[c] = 3u * (unsigned)i + c;
        }
      }
    }
    struct aiNode *node = &v->child[nmesh];
    set_string(&node->mName, mesh_name[k]);
    identity(&node->mTransformation);
    node->mParent = &v->root;
    v->child_mesh[nmesh] = (unsigned)nmesh;
    node->mNumMeshes = 1;
    node->mMeshes = &v->child_mesh[nmesh];
    v->child_ptr[nmesh] = node;
    nmesh++;
  }
  set_string(&v->root.mName, title);
  identity(&v->root.mTransformation);
  v->root.mNumChildren = (unsigned)nmesh;
  v->root.mChildren = v->child_ptr;
  v->scene.mRootNode = &v->root;
  v->scene.mNumMeshes = (unsigned)nmesh;
  v->scene.mMeshes = v->mesh;
  v->scene.mNumMaterials = (unsigned)nmesh;
  v->scene.mMaterials = v->material;
  set_string(&v->scene.mName, title);
  return 0;
}

/* Remove a scratch directory and the files in it. */
static void remove_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (d) {
    struct dirent *e;
    char p[8192];
    while ((e = readdir(d)))
      if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        remove(p);
      }
    closedir(d);
  }
  rmdir(dir);
}

hexi_status report_frames_view(const hexi_frameset *set, const hexi_mesh *surface, const char *format_id,
                               const report_export_options *opt, const char *path, hexi_error *err) {
  if (report_frames_check(set, path, err)) return err->status;
  double scale;
  if (!strcmp(format_id, "ply") || !strcmp(format_id, "plyb"))
    scale = EXPORT_MM_PER_M;
  else if (!strcmp(format_id, "gltf2") || !strcmp(format_id, "glb2"))
    scale = 1.0;
  else
    return hexi_fail(err, HEXI_EINPUT, "%s: unknown viewing format '%s'; use ply, plyb, gltf2 or glb2", path,
                     format_id);
  if (surface && (surface->nvert <= 0 || surface->ntri <= 0))
    return hexi_fail(err, HEXI_EINPUT, "%s: the surface mesh is empty", surface->source);
  if (hexi_output_path_check(path, err)) return err->status;
  export_settings es = export_settings_of(set, opt);
  view_scene v;
  if (view_scene_build(&v, set, surface, es.glyph, scale, es.title))
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory building the scene", path);
  if (!strcmp(format_id, "plyb"))
    /* assimp 5.2 writes binary PLY colours as floats under a uchar header, which
     * no reader can read back: binary PLY goes without colours. */
    for (unsigned k = 0; k < v.scene.mNumMeshes; k++) {
      free(v.mesh[k]->mColors[0]);
      v.mesh[k]->mColors[0] = NULL;
    }

  /* assimp writes the file itself (and for .gltf a .bin next to it, named after
   * the file): export into a scratch directory under the final base name, then
   * move every file it wrote into place. */
  char tmpdir[4096], tmpfile[8192], target[4096];
  hexi_status st = hexi_output_target(path, target, sizeof target, err);
  if (st) {
    view_scene_free(&v);
    return st;
  }
  hexi_outfile_remove_stale(target); /* left by runs that died */
  hexi_tmp_path_for(target, tmpdir, sizeof tmpdir);
  if (mkdir(tmpdir, 0777) != 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: cannot create a scratch directory next to the output (%s); check that the "
                   "directory exists and is writable", path, strerror(errno));
    view_scene_free(&v);
    return st;
  }
  snprintf(tmpfile, sizeof tmpfile, "%s/%s", tmpdir, export_basename(target));
  if (aiExportScene(&v.scene, format_id, tmpfile, 0) != aiReturn_SUCCESS) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: assimp could not export the scene as %s: %s", path, format_id,
                   aiGetErrorString());
    goto done;
  }
  char dir[4096];
  const char *base = export_basename(target); /* beside a symbolic link's target */
  snprintf(dir, sizeof dir, "%.*s", (int)(base - target), target);
  struct stat old;
  int had_old = stat(target, &old) == 0;
  DIR *d = opendir(tmpdir);
  if (!d) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: cannot read the scratch directory %s", path, tmpdir);
    goto done;
  }
  struct dirent *e;
  while ((e = readdir(d)) && st == HEXI_OK) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    char from[8192], to[8192];
    snprintf(from, sizeof from, "%s/%s", tmpdir, e->d_name);
    snprintf(to, sizeof to, "%s%s", dir, e->d_name);
    if (had_old && !strcmp(e->d_name, base)) chmod(from, old.st_mode & 07777); /* keep the old file's mode */
    st = hexi_rename(from, to, err);
  }
  closedir(d);
done:
  remove_dir(tmpdir);
  view_scene_free(&v);
  return st;
}
