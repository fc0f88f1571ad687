/* Mesh import through assimp. */
#include "cad_in/cad_in.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stdlib.h>
#include <string.h>

double cadin_unit_scale(const char *unit) {
  if (!unit) return 0;
  if (!strcmp(unit, "mm")) return 1e-3;
  if (!strcmp(unit, "cm")) return 1e-2;
  if (!strcmp(unit, "m")) return 1.0;
  if (!strcmp(unit, "in")) return 0.0254;
  return 0;
}

hexi_status cadin_mesh_load(const char *path, const cadin_mesh_options *opt, hexi_mesh **out, hexi_error *err) {
  *out = NULL;
  double scale = 1e-3;
  const char *unit = "mm";
  if (opt && opt->unit) {
    scale = cadin_unit_scale(opt->unit);
    if (scale == 0) return hexi_fail(err, HEXI_EINPUT, "unknown unit '%s'; use mm, cm, m or in", opt->unit);
    unit = opt->unit;
  }
  const struct aiScene *scene = aiImportFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene) return hexi_fail(err, HEXI_EINPUT, "%s: cannot read mesh (%s)", path, aiGetErrorString());
  size_t nv = 0, nt = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; i++) {
    nv += scene->mMeshes[i]->mNumVertices;
    nt += scene->mMeshes[i]->mNumFaces;
  }
  hexi_mesh *m = hexi_mesh_alloc((int)nv, (int)nt, "mesh");
  if (!m) {
    aiReleaseImport(scene);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
  }
  int vbase = 0, t = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; i++) {
    const struct aiMesh *am = scene->mMeshes[i];
    for (unsigned v = 0; v < am->mNumVertices; v++) {
      m->vert[3 * (vbase + v) + 0] = scale * am->mVertices[v].x;
      m->vert[3 * (vbase + v) + 1] = scale * am->mVertices[v].y;
      m->vert[3 * (vbase + v) + 2] = scale * am->mVertices[v].z;
    }
    for (unsigned f = 0; f < am->mNumFaces; f++) {
      if (am->mFaces[f].mNumIndices != 3) continue;
      for (int k = 0; k < 3; k++) m->tri[3 * t + k] = vbase + (int)am->mFaces[f].mIndices[k];
      t++;
    }
    vbase += (int)am->mNumVertices;
  }
  m->ntri = t;
  aiReleaseImport(scene);
  snprintf(m->source, sizeof m->source, "%s", path);
  snprintf(m->unit, sizeof m->unit, "%s", unit);
  m->unit_scale = scale;
  if (m->ntri == 0) {
    hexi_mesh_free(m);
    return hexi_fail(err, HEXI_EINPUT, "%s: the file holds no triangles; export the surface as a mesh", path);
  }
  *out = m;
  return HEXI_OK;
}
