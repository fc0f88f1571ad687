/* Positional vertex welding and removal of degenerate triangles (see mesh_private.h). */
#include "cad_in/mesh_private.h"

#include <stdlib.h>
#include <string.h>

static uint64_t coord_bits(double x) {
  uint64_t u;
  if (x == 0) x = 0; /* -0 and +0 are the same point */
  memcpy(&u, &x, sizeof u);
  return u;
}

/* 64-bit mix of the three coordinates (splitmix64 finaliser per word). */
static uint64_t point_hash(const double p[3]) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (int k = 0; k < 3; k++) {
    uint64_t z = coord_bits(p[k]) + h;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    h = z ^ (z >> 31);
  }
  return h;
}

hexi_status cadin_welder_init(cadin_welder *w, double *vert, int capacity, hexi_error *err) {
  memset(w, 0, sizeof *w);
  size_t size = 16;
  while (size < 2 * (size_t)(capacity > 0 ? capacity : 1)) size *= 2;
  w->slot = malloc(sizeof(int) * size);
  if (!w->slot) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory welding %d vertices", capacity);
  memset(w->slot, 0xff, sizeof(int) * size); /* all -1 */
  w->mask = size - 1;
  w->vert = vert;
  w->capacity = capacity;
  return HEXI_OK;
}

int cadin_welder_add(cadin_welder *w, const double p[3]) {
  size_t i = (size_t)point_hash(p) & w->mask;
  for (;; i = (i + 1) & w->mask) {
    int id = w->slot[i];
    if (id < 0) break;
    const double *q = w->vert + 3 * (size_t)id;
    if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return id;
  }
  int id = w->nvert++;
  double *q = w->vert + 3 * (size_t)id;
  for (int k = 0; k < 3; k++) q[k] = p[k] == 0 ? 0.0 : p[k];
  w->slot[i] = id;
  return id;
}

void cadin_welder_free(cadin_welder *w) {
  free(w->slot);
  w->slot = NULL;
}

hexi_status cadin_mesh_drop_degenerate(hexi_mesh *m, int *nrepeated, int *nzero, hexi_error *err) {
  *nrepeated = *nzero = 0;
  int kept = 0;
  for (int t = 0; t < m->ntri; t++) {
    const int *v = m->tri + 3 * (size_t)t;
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      (*nrepeated)++;
      continue;
    }
    const double *a = m->vert + 3 * (size_t)v[0], *b = m->vert + 3 * (size_t)v[1], *c = m->vert + 3 * (size_t)v[2];
    double ab[3], ac[3], bc[3], cr[3];
    hexi_v3_sub(ab, b, a);
    hexi_v3_sub(ac, c, a);
    hexi_v3_sub(bc, c, b);
    hexi_v3_cross(cr, ab, ac);
    double longest = fmax(hexi_v3_dot(ab, ab), fmax(hexi_v3_dot(ac, ac), hexi_v3_dot(bc, bc)));
    if (hexi_v3_norm(cr) <= CADIN_DEGENERATE_REL * longest) {
      (*nzero)++;
      continue;
    }
    if (kept != t) {
      memmove(m->tri + 3 * (size_t)kept, v, 3 * sizeof(int));
      m->tri_part[kept] = m->tri_part[t];
    }
    kept++;
  }
  m->ntri = kept;
  if (*nrepeated + *nzero == 0) return HEXI_OK;
  /* Renumber the vertices still used, in their old order, in place. */
  int *new_id = malloc(sizeof(int) * (size_t)(m->nvert > 0 ? m->nvert : 1));
  if (!new_id) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory renumbering %d vertices", m->nvert);
  for (int i = 0; i < m->nvert; i++) new_id[i] = -1;
  for (int i = 0; i < 3 * m->ntri; i++) new_id[m->tri[i]] = 0;
  int n = 0;
  for (int i = 0; i < m->nvert; i++) {
    if (new_id[i] < 0) continue;
    new_id[i] = n;
    if (n != i) memcpy(m->vert + 3 * (size_t)n, m->vert + 3 * (size_t)i, 3 * sizeof(double));
    n++;
  }
  for (int i = 0; i < 3 * m->ntri; i++) m->tri[i] = new_id[m->tri[i]];
  m->nvert = n;
  free(new_id);
  return HEXI_OK;
}
