/* osim_function.c — OpenSim's functions of one coordinate (Constant, LinearFunction,
 * SimmSpline, MultiplierFunction): fitting, evaluation with two derivatives, copy.
 *
 * SimmSpline is written here by hand because it must reproduce OpenSim exactly and no
 * Debian library has this spline: OpenSim's SimmSpline::calcCoefficients is the routine
 * SPLINE of Forsythe, Malcolm and Moler, "Computer Methods for Mathematical
 * Computations" (Prentice-Hall 1977), ch. 4. It is NOT the natural spline: the end
 * conditions make the third derivative at each end equal to that of the cubic through
 * the first (last) four knots (so cubics are reproduced exactly); with three knots the
 * third derivative is zero at the ends (one parabola), with two knots the spline is the
 * straight line. Outside [x_0, x_{n-1}] OpenSim's SimmSpline::calcValue continues
 * linearly with the end slope b; that is what cadin_osim_function_eval does.
 */
#include "cad_in/cad_in.h"

#include <stdlib.h>
#include <string.h>

void cadin_osim_spline_fit(int n, const double *x, const double *y, double *b, double *c, double *d) {
  if (n < 2) return;
  if (n < 3) {
    b[0] = b[1] = (y[1] - y[0]) / (x[1] - x[0]);
    c[0] = c[1] = d[0] = d[1] = 0.0;
    return;
  }
  int nm1 = n - 1, nm2 = n - 2;
  /* Tridiagonal system for sigma (stored in c): b diagonal, d off-diagonal, c right-hand side. */
  d[0] = x[1] - x[0];
  c[1] = (y[1] - y[0]) / d[0];
  for (int i = 1; i < nm1; i++) {
    d[i] = x[i + 1] - x[i];
    b[i] = 2.0 * (d[i - 1] + d[i]);
    c[i + 1] = (y[i + 1] - y[i]) / d[i];
    c[i] = c[i + 1] - c[i];
  }
  /* End conditions: third derivatives at the ends from divided differences. */
  b[0] = -d[0];
  b[nm1] = -d[n - 2];
  c[0] = 0.0;
  c[nm1] = 0.0;
  if (n > 3) {
    c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
    c[nm1] = c[nm2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[nm2] - x[n - 4]);
    c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
    c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (x[nm1] - x[n - 4]);
  }
  for (int i = 1; i < n; i++) { /* forward elimination */
    double t = d[i - 1] / b[i - 1];
    b[i] -= t * d[i - 1];
    c[i] -= t * c[i - 1];
  }
  c[nm1] /= b[nm1]; /* back substitution */
  for (int i = nm2; i >= 0; i--) c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
  /* Polynomial coefficients. */
  b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1]);
  for (int i = 0; i < nm1; i++) {
    b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
    d[i] = (c[i + 1] - c[i]) / d[i];
    c[i] *= 3.0;
  }
  c[nm1] *= 3.0;
  d[nm1] = d[n - 2];
}

static void spline_eval(const cadin_osim_function *f, double x, double out[3]) {
  int n = f->npoint;
  if (x <= f->x[0]) {
    out[0] = f->y[0] + (x - f->x[0]) * f->b[0];
    out[1] = f->b[0];
    out[2] = x < f->x[0] ? 0.0 : 2.0 * f->c[0];
    return;
  }
  if (x >= f->x[n - 1]) {
    out[0] = f->y[n - 1] + (x - f->x[n - 1]) * f->b[n - 1];
    out[1] = f->b[n - 1];
    out[2] = x > f->x[n - 1] ? 0.0 : 2.0 * f->c[n - 1];
    return;
  }
  int lo = 0, hi = n - 1; /* x[lo] <= x < x[hi] */
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (x >= f->x[mid]) lo = mid;
    else hi = mid;
  }
  double t = x - f->x[lo], b = f->b[lo], c = f->c[lo], d = f->d[lo];
  out[0] = f->y[lo] + t * (b + t * (c + t * d));
  out[1] = b + t * (2.0 * c + 3.0 * t * d);
  out[2] = 2.0 * c + 6.0 * t * d;
}

void cadin_osim_function_eval(const cadin_osim_function *f, double x, double out[3]) {
  switch (f->type) {
  case CADIN_OSIM_CONSTANT:
    out[0] = f->value;
    out[1] = out[2] = 0.0;
    return;
  case CADIN_OSIM_LINEAR:
    out[0] = f->slope * x + f->intercept;
    out[1] = f->slope;
    out[2] = 0.0;
    return;
  case CADIN_OSIM_SIMMSPLINE:
    spline_eval(f, x, out);
    return;
  case CADIN_OSIM_MULTIPLIER:
    cadin_osim_function_eval(f->inner, x, out);
    for (int k = 0; k < 3; k++) out[k] *= f->scale;
    return;
  }
}

void cadin_osim_function_clear(cadin_osim_function *f) {
  if (!f) return;
  free(f->x);
  free(f->y);
  free(f->b);
  free(f->c);
  free(f->d);
  if (f->inner) {
    cadin_osim_function_clear(f->inner);
    free(f->inner);
  }
  f->x = f->y = f->b = f->c = f->d = NULL;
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
  dst->x = dst->y = dst->b = dst->c = dst->d = NULL;
  dst->inner = NULL;
  if (src->type == CADIN_OSIM_SIMMSPLINE) {
    int n = src->npoint;
    dst->x = copy_doubles(src->x, n);
    dst->y = copy_doubles(src->y, n);
    dst->b = copy_doubles(src->b, n);
    dst->c = copy_doubles(src->c, n);
    dst->d = copy_doubles(src->d, n);
    if (!dst->x || !dst->y || !dst->b || !dst->c || !dst->d) goto oom;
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
