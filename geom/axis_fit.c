/* Cuff axis: least-squares cylinder fit of the inner surface (LAPACK). */
#include <stdlib.h>
#include <string.h>

#include "geom/internal.h"

extern void dgels_(const char *trans, const int *m, const int *n, const int *nrhs, double *a, const int *lda,
                   double *b, const int *ldb, double *work, const int *lwork, int *info);
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
                   double *work, const int *lwork, int *info);

/* Sampling of the inner surface used by the fit: rays from the axis. */
#define FIT_NANGLE 48
#define FIT_NAXIAL 16
#define FIT_MIN_POINTS 12
#define FIT_OUTER_ITER 6    /* recast rays from the improved axis this often at most */
#define FIT_GN_ITER 30      /* Gauss-Newton steps per set of points at most */
#define FIT_STEP_TOL 1e-12  /* stop Gauss-Newton when the step's squared norm is below this (m^2, rad^2) */
#define FIT_SETTLE_TOL 1e-9 /* the axis has settled when it moves less than this, m / rad */

/* Least squares min |A x - b| for A (m x n, column-major, overwritten); x in b[0..n). */
static int least_squares(int m, int n, double *a, double *b) {
  int nrhs = 1, lda = m, ldb = m, lwork = -1, info = 0;
  double wq;
  dgels_("N", &m, &n, &nrhs, a, &lda, b, &ldb, &wq, &lwork, &info);
  lwork = (int)wq;
  double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
  if (!work) return 0;
  dgels_("N", &m, &n, &nrhs, a, &lda, b, &ldb, work, &lwork, &info);
  free(work);
  return info == 0;
}

int geom_circle_fit(const hexi_mesh *m, const double d[3], double centre[3], double *radius) {
  double e1[3], e2[3], mean[3] = {0, 0, 0};
  geom_perpendicular(d, e1);
  hexi_v3_cross(e2, d, e1);
  for (int i = 0; i < m->nvert; i++) hexi_v3_add(mean, mean, m->vert + 3 * i);
  hexi_v3_scale(mean, mean, 1.0 / m->nvert);
  /* Kasa fit: x^2 + y^2 + D x + E y + F = 0, linear in D, E, F. */
  int n = m->nvert;
  double *a = malloc(sizeof(double) * 3 * (size_t)n), *b = malloc(sizeof(double) * (size_t)n);
  if (!a || !b || n < 3) {
    free(a);
    free(b);
    return 0;
  }
  for (int i = 0; i < n; i++) {
    double q[3];
    hexi_v3_sub(q, m->vert + 3 * i, mean);
    double x = hexi_v3_dot(q, e1), y = hexi_v3_dot(q, e2);
    a[i] = x;
    a[n + i] = y;
    a[2 * n + i] = 1;
    b[i] = -(x * x + y * y);
  }
  int ok = least_squares(n, 3, a, b);
  double cx = -0.5 * b[0], cy = -0.5 * b[1], r2 = cx * cx + cy * cy - b[2];
  free(a);
  free(b);
  if (!ok || !(r2 > 0)) return 0;
  for (int k = 0; k < 3; k++) centre[k] = mean[k] + cx * e1[k] + cy * e2[k];
  *radius = sqrt(r2);
  return 1;
}

void geom_axis_extent(const hexi_mesh *m, const geom_axis *axis, double *lo, double *hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (int i = 0; i < m->nvert; i++) {
    double q[3];
    hexi_v3_sub(q, m->vert + 3 * i, axis->p);
    double z = hexi_v3_dot(q, axis->d);
    if (z < *lo) *lo = z;
    if (z > *hi) *hi = z;
  }
}

/* Distance of point x from the axis (p, d unit). */
static double axis_distance(const double x[3], const double p[3], const double d[3]) {
  double q[3], c[3];
  hexi_v3_sub(q, x, p);
  hexi_v3_cross(c, q, d);
  return hexi_v3_norm(c);
}

/* Axis from parameters (a, b: tilt of d along e1, e2; c, e: shift of p along e1, e2). */
static void axis_from_params(const double p0[3], const double d0[3], const double e1[3], const double e2[3],
                             const double *x, double p[3], double d[3]) {
  for (int k = 0; k < 3; k++) {
    d[k] = d0[k] + x[0] * e1[k] + x[1] * e2[k];
    p[k] = p0[k] + x[2] * e1[k] + x[3] * e2[k];
  }
  hexi_v3_normalize(d);
}

/* Gauss-Newton on residuals dist(x_i, axis) - (r + k s_i), s_i = (x_i - p).d,
 * over (tilt, shift, r, k): a cone fit, which is a cylinder fit when the taper k
 * comes out 0; a conical thigh cuff fitted as a cylinder would tilt the axis.
 * Updates axis, r and k. */
static int cone_gauss_newton(const double *pts, int npt, geom_axis *axis, double *r, double *k) {
  enum { NPAR = 6 };
  double *jac = malloc(sizeof(double) * NPAR * (size_t)npt), *res = malloc(sizeof(double) * (size_t)npt);
  if (!jac || !res) {
    free(jac);
    free(res);
    return 0;
  }
  int ok = 1;
  for (int it = 0; it < FIT_GN_ITER; it++) {
    double e1[3], e2[3];
    geom_perpendicular(axis->d, e1);
    hexi_v3_cross(e2, axis->d, e1);
    const double h = 1e-7; /* finite-difference step, m and rad (the problem is scaled in metres) */
    for (int i = 0; i < npt; i++) {
      const double *x = pts + 3 * i;
      double q[3];
      hexi_v3_sub(q, x, axis->p);
      double s = hexi_v3_dot(q, axis->d);
      double base = axis_distance(x, axis->p, axis->d) - *k * s;
      res[i] = -(base - *r);
      for (int j = 0; j < 4; j++) {
        double par[4] = {0, 0, 0, 0}, p[3], d[3];
        par[j] = h;
        axis_from_params(axis->p, axis->d, e1, e2, par, p, d);
        hexi_v3_sub(q, x, p);
        jac[j * npt + i] = (axis_distance(x, p, d) - *k * hexi_v3_dot(q, d) - base) / h;
      }
      jac[4 * npt + i] = -1;
      jac[5 * npt + i] = -s;
    }
    if (!least_squares(npt, NPAR, jac, res)) {
      ok = 0;
      break;
    }
    double p[3], d[3];
    axis_from_params(axis->p, axis->d, e1, e2, res, p, d);
    hexi_v3_copy(axis->p, p);
    hexi_v3_copy(axis->d, d);
    *r += res[4];
    *k += res[5];
    double step2 = 0;
    for (int j = 0; j < NPAR; j++) step2 += res[j] * res[j];
    if (step2 < FIT_STEP_TOL * FIT_STEP_TOL) break;
  }
  free(jac);
  free(res);
  return ok;
}

/* Orient d towards -z, or -x, or -y when perpendicular to those. */
static void orient_distal(double d[3]) {
  const double tol = 1e-6;
  int k = fabs(d[2]) > tol ? 2 : fabs(d[0]) > tol ? 0 : 1;
  if (d[k] > 0) hexi_v3_scale(d, d, -1);
}

hexi_status geom_fit_axis(const geom_scene *scene, geom_axis *axis, double *radius, double *rms, hexi_error *err) {
  const hexi_mesh *m = geom_scene_mesh(scene);
  /* 1. direction: the eigenvector of sum(area n n^T) with the smallest eigenvalue */
  double tensor[9] = {0};
  for (int f = 0; f < m->ntri; f++) {
    const int *t = m->tri + 3 * f;
    double e1[3], e2[3], c[3];
    hexi_v3_sub(e1, m->vert + 3 * t[1], m->vert + 3 * t[0]);
    hexi_v3_sub(e2, m->vert + 3 * t[2], m->vert + 3 * t[0]);
    hexi_v3_cross(c, e1, e2);
    double a2 = hexi_v3_normalize(c);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) tensor[3 * i + j] += a2 * c[i] * c[j];
  }
  int n3 = 3, lwork = 64, info = 0;
  double eig[3], work[64];
  dsyev_("V", "U", &n3, tensor, &n3, eig, work, &lwork, &info);
  if (info != 0) return hexi_fail(err, HEXI_ECOMPUTE, "%s: cannot fit a cuff axis (eigen solver failed)", m->source);
  hexi_v3_set(axis->d, tensor[0], tensor[1], tensor[2]); /* eigenvalues ascending: column 0 */
  hexi_v3_normalize(axis->d);
  /* 2. a point: circle fit of the vertices seen along d */
  double r = 0;
  if (!geom_circle_fit(m, axis->d, axis->p, &r))
    return hexi_fail(err, HEXI_EINPUT, "%s: cannot fit a cuff axis: the mesh is not curved about any axis; give "
                     "the axis (a point inside the cuff and the direction proximal->distal)", m->source);
  /* 3. Gauss-Newton on the inner surface as rays from the current axis see it */
  double *pts = malloc(sizeof(double) * 3 * FIT_NANGLE * FIT_NAXIAL);
  if (!pts) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  int npt = 0;
  double taper = 0; /* dr/ds along the axis */
  for (int outer = 0; outer < FIT_OUTER_ITER; outer++) {
    double lo, hi, e1[3], e2[3];
    geom_axis_extent(m, axis, &lo, &hi);
    geom_perpendicular(axis->d, e1);
    hexi_v3_cross(e2, axis->d, e1);
    npt = 0;
    for (int j = 0; j < FIT_NAXIAL; j++) {
      double o[3];
      hexi_v3_axpy(o, axis->p, lo + (hi - lo) * (j + 0.5) / FIT_NAXIAL, axis->d);
      for (int i = 0; i < FIT_NANGLE; i++) {
        double th = 2 * GEOM_PI * i / FIT_NANGLE, dir[3];
        for (int k = 0; k < 3; k++) dir[k] = cos(th) * e1[k] + sin(th) * e2[k];
        geom_hit h;
        if (geom_ray_first_hit(scene, o, dir, INFINITY, &h)) hexi_v3_copy(pts + 3 * npt++, h.p);
      }
    }
    if (npt < FIT_MIN_POINTS) {
      free(pts);
      return hexi_fail(err, HEXI_EINPUT, "%s: cannot fit a cuff axis: only %d of %d rays from the estimated axis "
                       "meet the surface; give the axis (a point inside the cuff and the direction "
                       "proximal->distal)", m->source, npt, FIT_NANGLE * FIT_NAXIAL);
    }
    geom_axis before = *axis;
    if (!cone_gauss_newton(pts, npt, axis, &r, &taper)) {
      free(pts);
      return hexi_fail(err, HEXI_ECOMPUTE, "%s: the cylinder fit failed; give the cuff axis", m->source);
    }
    double c[3];
    hexi_v3_cross(c, axis->d, before.d);
    double moved = axis_distance(before.p, axis->p, axis->d);
    if (hexi_v3_norm(c) < FIT_SETTLE_TOL && moved < FIT_SETTLE_TOL) break;
  }
  /* report the axis point nearest the centroid of the fitted points */
  double cen[3] = {0, 0, 0}, q[3], ss = 0;
  for (int i = 0; i < npt; i++) hexi_v3_add(cen, cen, pts + 3 * i);
  hexi_v3_scale(cen, cen, 1.0 / npt);
  hexi_v3_sub(q, cen, axis->p);
  double s_cen = hexi_v3_dot(q, axis->d);
  hexi_v3_axpy(axis->p, axis->p, s_cen, axis->d);
  r += taper * s_cen; /* the radius there */
  for (int i = 0; i < npt; i++) {
    double e = axis_distance(pts + 3 * i, axis->p, axis->d) - r;
    hexi_v3_sub(q, pts + 3 * i, axis->p);
    e -= taper * hexi_v3_dot(q, axis->d);
    ss += e * e;
  }
  free(pts);
  orient_distal(axis->d);
  *radius = r;
  if (rms) *rms = sqrt(ss / npt);
  return HEXI_OK;
}
