/* osim_function.c — OpenSim's functions of one coordinate as read (Constant, LinearFunction,
 * SimmSpline knots, MultiplierFunction): copy and free. They are fitted and evaluated by the
 * compiled model (body/function.c). */
#include "cad_in/cad_in.h"

#include <stdlib.h>
#include <string.h>

void cadin_osim_function_clear(cadin_osim_function *f) {
  if (!f) return;
  free(f->x);
  free(f->y);
  if (f->inner) {
    cadin_osim_function_clear(f->inner);
    free(f->inner);
  }
  f->x = f->y = NULL;
  f->inner = NULL;
  f->npoint = 0;
}

static double *copy_doubles(const double *src, int n) {
  double *dst = malloc((size_t)n * sizeof *dst);
  if (dst) memcpy(dst, src, (size_t)n * sizeof *dst);
  return dst;
}

hexi_status cadin_osim_function_copy(cadin_osim_function *dst, const cadin_osim_function *src, hexi_error *err) {
  *dst = *src;
  dst->x = dst->y = NULL;
  dst->inner = NULL;
  if (src->type == CADIN_OSIM_SIMMSPLINE) {
    int n = src->npoint;
    dst->x = copy_doubles(src->x, n);
    dst->y = copy_doubles(src->y, n);
    if (!dst->x || !dst->y) goto oom;
  }
  if (src->inner) {
    dst->inner = calloc(1, sizeof *dst->inner);
    if (!dst->inner || cadin_osim_function_copy(dst->inner, src->inner, err)) goto oom;
  }
  return HEXI_OK;
oom:
  cadin_osim_function_clear(dst);
  return hexi_fail(err, HEXI_ECOMPUTE, "out of memory copying a function");
}
