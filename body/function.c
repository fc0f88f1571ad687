/* function.c — the compiled model's functions of one coordinate (OpenSim's Constant,
 * LinearFunction, SimmSpline, MultiplierFunction): compiled from the specification once,
 * evaluated with two derivatives every frame.
 *
 * SimmSpline is written here by hand because it must reproduce OpenSim exactly and no
 * Debian library has this spline: OpenSim's SimmSpline::calcCoefficients is the routine
 * SPLINE of Forsythe, Malcolm and Moler, "Computer Methods for Mathematical
 * Computations" (Prentice-Hall 1977), ch. 4. It is NOT the natural spline: the end
 * conditions make the third derivative at each end equal to that of the cubic through
 * the first (last) four knots (so cubics are reproduced exactly); with three knots the
 * third derivative is zero at the ends (one parabola), with two knots the spline is the
 * straight line. Outside [x_0, x_{n-1}] OpenSim's SimmSpline::calcValue continues
 * linearly with the end slope b; that is what body_func_eval does.
 */
#include "body/body_internal.h"

#include <string.h>

void body_spline_fit(int n, const double *x, const double *y, double *b, double *c, double *d) {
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

void body_spline_eval(int n, const double *x, const double *y, const double *b, const double *c, const double *d,
                      double x0, double out[3]) {
  if (x0 <= x[0]) {
    out[0] = y[0] + (x0 - x[0]) * b[0];
    out[1] = b[0];
    out[2] = x0 < x[0] ? 0.0 : 2.0 * c[0];
    return;
  }
  if (x0 >= x[n - 1]) {
    out[0] = y[n - 1] + (x0 - x[n - 1]) * b[n - 1];
    out[1] = b[n - 1];
    out[2] = x0 > x[n - 1] ? 0.0 : 2.0 * c[n - 1];
    return;
  }
  int lo = 0, hi = n - 1; /* x[lo] <= x0 < x[hi] */
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (x0 >= x[mid]) lo = mid;
    else hi = mid;
  }
  double t = x0 - x[lo], bk = b[lo], ck = c[lo], dk = d[lo];
  out[0] = y[lo] + t * (bk + t * (ck + t * dk));
  out[1] = bk + t * (2.0 * ck + 3.0 * t * dk);
  out[2] = 2.0 * ck + 6.0 * t * dk;
}

void body_func_eval(const body_model *m, int f, double x, double out[3]) {
  const double *D = m->func_data + m->func_start[f];
  switch (m->func_type[f]) {
  case BODY_FUNC_CONSTANT:
    out[0] = D[0];
    out[1] = out[2] = 0.0;
    break;
  case BODY_FUNC_LINEAR:
    out[0] = D[0] * x + D[1];
    out[1] = D[0];
    out[2] = 0.0;
    break;
  default: {
    int n = m->func_npoint[f];
    body_spline_eval(n, D, D + n, D + 2 * n, D + 3 * n, D + 4 * n, x, out);
  }
  }
  double s = m->func_scale[f];
  if (s != 1.0)
    for (int k = 0; k < 3; k++) out[k] *= s;
}

int body_func_data_size(const cadin_osim_function *src) {
  while (src->type == CADIN_OSIM_MULTIPLIER) src = src->inner;
  switch (src->type) {
  case CADIN_OSIM_CONSTANT: return 1;
  case CADIN_OSIM_LINEAR: return 2;
  default: return 5 * src->npoint;
  }
}

void body_func_compile(body_model *m, int f, const cadin_osim_function *src) {
  double scale = 1.0;
  while (src->type == CADIN_OSIM_MULTIPLIER) {
    scale *= src->scale;
    src = src->inner;
  }
  double *D = m->func_data + m->func_start[f];
  m->func_scale[f] = scale;
  m->func_npoint[f] = 0;
  m->func_start[f + 1] = m->func_start[f] + body_func_data_size(src);
  switch (src->type) {
  case CADIN_OSIM_CONSTANT:
    m->func_type[f] = BODY_FUNC_CONSTANT;
    D[0] = src->value;
    break;
  case CADIN_OSIM_LINEAR:
    m->func_type[f] = BODY_FUNC_LINEAR;
    D[0] = src->slope;
    D[1] = src->intercept;
    break;
  default: {
    int n = src->npoint;
    m->func_type[f] = BODY_FUNC_SPLINE;
    m->func_npoint[f] = n;
    memcpy(D, src->x, (size_t)n * sizeof *D);
    memcpy(D + n, src->y, (size_t)n * sizeof *D);
    body_spline_fit(n, D, D + n, D + 2 * n, D + 3 * n, D + 4 * n);
  }
  }
}
