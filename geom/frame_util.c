/* Helpers shared by the cuff and seat samplers. */
#define _DEFAULT_SOURCE /* madvise */
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <string.h>

#include "geom/internal.h"

/* A hint closer to n than this (|sin| of the angle) gives no usable tangent. */
#define FRAME_HINT_MIN_SIN 1e-6

void geom_perpendicular(const double a[3], double out[3]) {
  double best = -1;
  for (int k = 0; k < 3; k++) {
    double e[3] = {0, 0, 0}, p[3];
    e[k] = 1;
    hexi_v3_axpy(p, e, -hexi_v3_dot(e, a), a);
    double l = hexi_v3_norm(p);
    if (l > best) {
      best = l;
      hexi_v3_scale(out, p, 1.0 / l);
    }
  }
}

int geom_frame_axes(hexi_frame *f, const double n[3], const double hint[3]) {
  double nn[3], t[3];
  hexi_v3_copy(nn, n);
  hexi_v3_normalize(nn);
  hexi_v3_axpy(t, hint, -hexi_v3_dot(hint, nn), nn);
  double hl = hexi_v3_norm(hint);
  if (hexi_v3_normalize(t) <= FRAME_HINT_MIN_SIN * hl) return 0;
  /* one Gram-Schmidt pass more, so the frame is orthonormal to rounding */
  hexi_v3_axpy(t, t, -hexi_v3_dot(t, nn), nn);
  hexi_v3_normalize(t);
  hexi_v3_copy(f->n, nn);
  hexi_v3_copy(f->t, t);
  hexi_v3_cross(f->b, nn, t);
  hexi_v3_normalize(f->b);
  return 1;
}

static char *put_int(char *p, char *end, int v) {
  char digits[12];
  int nd = 0;
  unsigned u = v < 0 ? (unsigned)(-(long long)v) : (unsigned)v;
  do {
    digits[nd++] = (char)('0' + u % 10);
    u /= 10;
  } while (u);
  if (v < 0 && p < end) *p++ = '-';
  while (nd && p < end) *p++ = digits[--nd];
  return p;
}

void geom_frame_name(char *name, size_t size, const char *prefix, char a, int i, char b, int j) {
  char *p = name, *end = name + size - 1;
  size_t lp = strlen(prefix);
  if (lp > (size_t)(end - p)) lp = (size_t)(end - p);
  memcpy(p, prefix, lp);
  p += lp;
  if (p < end) *p++ = '_';
  if (p < end) *p++ = a;
  p = put_int(p, end, i);
  if (p < end) *p++ = '_';
  if (p < end) *p++ = b;
  p = put_int(p, end, j);
  *p = '\0';
}

#define BIG_PAGE ((size_t)2 << 20) /* transparent huge page, bytes */

void geom_big_advise(void *ptr, size_t size) {
#ifdef MADV_HUGEPAGE
  uintptr_t lo = ((uintptr_t)ptr + BIG_PAGE - 1) & ~(uintptr_t)(BIG_PAGE - 1);
  uintptr_t hi = ((uintptr_t)ptr + size) & ~(uintptr_t)(BIG_PAGE - 1);
  if (ptr && hi > lo) madvise((void *)lo, hi - lo, MADV_HUGEPAGE); /* a hint: failure changes nothing */
#endif
}

void *geom_big_alloc(size_t size) {
  void *p = malloc(size > 0 ? size : 1);
  geom_big_advise(p, size);
  return p;
}

hexi_status geom_frameset_reserve(hexi_frameset *set, int n, hexi_error *err) {
  if (set->capacity >= n) return HEXI_OK;
  hexi_frame *f = realloc(set->frame, sizeof *f * (size_t)n);
  if (!f) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory for %d contact frames", n);
  geom_big_advise(f, sizeof *f * (size_t)n);
  set->frame = f;
  set->capacity = n;
  return HEXI_OK;
}
