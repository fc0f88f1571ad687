/* Meshes and frame sets: allocation and simple measures. */
#include "core/core.h"

#include <stdlib.h>
#include <string.h>

hexi_mesh *hexi_mesh_alloc(int nvert, int ntri, const char *part) {
  hexi_mesh *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->nvert = nvert;
  m->ntri = ntri;
  m->vert = malloc(sizeof(double) * 3 * (size_t)(nvert > 0 ? nvert : 1));
  m->tri = malloc(sizeof(int) * 3 * (size_t)(ntri > 0 ? ntri : 1));
  m->tri_part = calloc((size_t)(ntri > 0 ? ntri : 1), sizeof(int));
  m->part_name = calloc(1, sizeof(char *));
  m->npart = 1;
  m->unit_scale = 1.0;
  snprintf(m->unit, sizeof m->unit, "m");
  if (m->part_name) m->part_name[0] = strdup(part ? part : "mesh");
  if (!m->vert || !m->tri || !m->tri_part || !m->part_name || !m->part_name[0]) {
    hexi_mesh_free(m);
    return NULL;
  }
  return m;
}

void hexi_mesh_free(hexi_mesh *m) {
  if (!m) return;
  if (m->part_name)
    for (int i = 0; i < m->npart; i++) free(m->part_name[i]);
  free(m->part_name);
  free(m->vert);
  free(m->tri);
  free(m->tri_part);
  free(m);
}

void hexi_mesh_part_triangles(const hexi_mesh *m, int *count) {
  for (int p = 0; p < m->npart; p++) count[p] = 0;
  for (int t = 0; t < m->ntri; t++)
    if (m->tri_part[t] >= 0 && m->tri_part[t] < m->npart) count[m->tri_part[t]]++;
}

void hexi_mesh_bounds(const hexi_mesh *m, double lo[3], double hi[3]) {
  for (int k = 0; k < 3; k++) { lo[k] = INFINITY; hi[k] = -INFINITY; }
  for (int i = 0; i < m->nvert; i++)
    for (int k = 0; k < 3; k++) {
      double x = m->vert[3 * i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
}

void hexi_mesh_tri_cross(const hexi_mesh *m, int i, double w[3]) {
  const double *a = m->vert + 3 * m->tri[3 * i], *b = m->vert + 3 * m->tri[3 * i + 1], *c = m->vert + 3 * m->tri[3 * i + 2];
  double u[3], v[3];
  hexi_v3_sub(u, b, a);
  hexi_v3_sub(v, c, a);
  hexi_v3_cross(w, u, v);
}

double hexi_mesh_area(const hexi_mesh *m) {
  double area = 0;
  for (int i = 0; i < m->ntri; i++) {
    double w[3];
    hexi_mesh_tri_cross(m, i, w);
    area += 0.5 * hexi_v3_norm(w);
  }
  return area;
}

void hexi_frameset_init(hexi_frameset *set) { memset(set, 0, sizeof *set); }

hexi_status hexi_frameset_push(hexi_frameset *set, const hexi_frame *frame, hexi_error *err) {
  if (set->nframe == set->capacity) {
    int cap = set->capacity ? 2 * set->capacity : 256;
    hexi_frame *f = realloc(set->frame, sizeof *f * (size_t)cap);
    if (!f) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for %d contact frames", cap);
    set->frame = f;
    set->capacity = cap;
  }
  set->frame[set->nframe++] = *frame;
  return HEXI_OK;
}

void hexi_frameset_free(hexi_frameset *set) {
  free(set->frame);
  memset(set, 0, sizeof *set);
}

double hexi_frameset_area(const hexi_frameset *set) {
  double a = 0;
  for (int i = 0; i < set->nframe; i++) a += set->frame[i].area;
  return a;
}
