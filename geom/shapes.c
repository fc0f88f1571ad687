/* Parametric interface shapes as meshes: cuff shell, seat, limb cone.
 * Written by hand: these are structured grids on analytic surfaces, a few
 * dozen lines each, and no library offers them with the parameters engineers use. */
#include <stdlib.h>

#include "geom/internal.h"

/* Emit one triangle. */
static void tri(hexi_mesh *m, int *nt, int a, int b, int c) {
  m->tri[3 * *nt] = a;
  m->tri[3 * *nt + 1] = b;
  m->tri[3 * *nt + 2] = c;
  (*nt)++;
}

static hexi_mesh *alloc_mesh(int nv, int nt, const char *part, const char *source) {
  hexi_mesh *m = hexi_mesh_alloc(nv, nt, part);
  if (!m) return NULL;
  snprintf(m->source, sizeof m->source, "%s", source);
  snprintf(m->unit, sizeof m->unit, "m");
  m->unit_scale = 1.0;
  return m;
}

hexi_status geom_shape_cuff(const geom_cuff_shape *c, hexi_mesh **out, hexi_error *err) {
  *out = NULL;
  if (!(c->radius_x > 0) || !(c->radius_y > 0) || !(c->length > 0) || !(c->distal_scale > 0) ||
      !(c->thickness >= 0))
    return hexi_fail(err, HEXI_EINPUT, "cuff shape: radii, length and distal scale must be positive and the "
                     "thickness non-negative (radius %g x %g m, length %g m, scale %g, thickness %g m)",
                     c->radius_x, c->radius_y, c->length, c->distal_scale, c->thickness);
  if (!(c->extent_deg > 0 && c->extent_deg <= 360))
    return hexi_fail(err, HEXI_EINPUT, "cuff shape: angular extent %g deg must be in (0, 360]", c->extent_deg);
  if (c->nseg < 3 || c->nring < 1)
    return hexi_fail(err, HEXI_EINPUT, "cuff shape: need at least 3 segments around and 1 along (got %d, %d)",
                     c->nseg, c->nring);
  int closed = c->extent_deg >= 360;
  int ncol = closed ? c->nseg : c->nseg + 1, nrow = c->nring + 1;
  int thick = c->thickness > 0;
  int nlayer = thick ? 2 : 1;
  int nv = nlayer * ncol * nrow;
  int nt = 2 * c->nseg * c->nring * nlayer;
  if (thick) nt += 4 * c->nseg + (closed ? 0 : 4 * c->nring);
  hexi_mesh *m = alloc_mesh(nv, nt, "cuff", "parametric cuff");
  if (!m) return hexi_fail(err, HEXI_ECOMPUTE, "cuff shape: out of memory for %d triangles", nt);
  double ext = c->extent_deg * GEOM_DEG;
  for (int j = 0; j < nrow; j++) {
    double s = (double)j / c->nring, scale = 1 + (c->distal_scale - 1) * s;
    double z = c->z0 - c->length * s;
    for (int i = 0; i < ncol; i++) {
      double phi = closed ? 2 * GEOM_PI * i / c->nseg : -0.5 * ext + ext * i / c->nseg;
      double x = scale * c->radius_x * cos(phi), y = scale * c->radius_y * sin(phi);
      double *p = m->vert + 3 * (j * ncol + i);
      hexi_v3_set(p, x, y, z);
      if (thick) {
        double nrm[3] = {c->radius_y * cos(phi), c->radius_x * sin(phi), 0};
        hexi_v3_normalize(nrm);
        hexi_v3_axpy(m->vert + 3 * (ncol * nrow + j * ncol + i), p, c->thickness, nrm);
      }
    }
  }
#define IN(j, i) ((j) * ncol + ((i) % ncol))
#define OUT(j, i) (ncol * nrow + (j) * ncol + ((i) % ncol))
  int t = 0;
  for (int j = 0; j < c->nring; j++)
    for (int i = 0; i < c->nseg; i++) {
      /* inner surface faces the axis */
      tri(m, &t, IN(j, i), IN(j, i + 1), IN(j + 1, i));
      tri(m, &t, IN(j, i + 1), IN(j + 1, i + 1), IN(j + 1, i));
      if (thick) {
        tri(m, &t, OUT(j, i), OUT(j + 1, i), OUT(j, i + 1));
        tri(m, &t, OUT(j, i + 1), OUT(j + 1, i), OUT(j + 1, i + 1));
      }
    }
  if (thick) {
    int jl = c->nring;
    for (int i = 0; i < c->nseg; i++) {
      tri(m, &t, IN(0, i), OUT(0, i), IN(0, i + 1)); /* proximal rim faces +z */
      tri(m, &t, IN(0, i + 1), OUT(0, i), OUT(0, i + 1));
      tri(m, &t, IN(jl, i), IN(jl, i + 1), OUT(jl, i)); /* distal rim faces -z */
      tri(m, &t, IN(jl, i + 1), OUT(jl, i + 1), OUT(jl, i));
    }
    if (!closed) {
      int il = c->nseg;
      for (int j = 0; j < c->nring; j++) {
        tri(m, &t, IN(j, 0), IN(j + 1, 0), OUT(j, 0));
        tri(m, &t, IN(j + 1, 0), OUT(j + 1, 0), OUT(j, 0));
        tri(m, &t, IN(j, il), OUT(j, il), IN(j + 1, il));
        tri(m, &t, IN(j + 1, il), OUT(j, il), OUT(j + 1, il));
      }
    }
  }
#undef IN
#undef OUT
  m->ntri = t;
  *out = m;
  return HEXI_OK;
}

static double seat_top(const geom_seat_shape *s, double x, double y) {
  double q = 2 * y / s->width;
  return 0.5 * s->curvature * x * x + s->concavity * q * q;
}

hexi_status geom_shape_seat(const geom_seat_shape *s, hexi_mesh **out, hexi_error *err) {
  *out = NULL;
  if (!(s->length > 0) || !(s->width > 0) || !(s->thickness >= 0) || !isfinite(s->curvature) ||
      !isfinite(s->concavity) || !(fabs(s->inclination_deg) < 90))
    return hexi_fail(err, HEXI_EINPUT, "seat shape: length and width must be positive, thickness non-negative and "
                     "the inclination within +-90 deg (length %g m, width %g m, thickness %g m, inclination %g deg)",
                     s->length, s->width, s->thickness, s->inclination_deg);
  if (s->nlen < 1 || s->nwid < 1)
    return hexi_fail(err, HEXI_EINPUT, "seat shape: need at least 1 segment along and across (got %d, %d)", s->nlen,
                     s->nwid);
  int nx = s->nlen + 1, ny = s->nwid + 1;
  int thick = s->thickness > 0;
  int nv = (thick ? 2 : 1) * nx * ny;
  int nt = 2 * s->nlen * s->nwid * (thick ? 2 : 1) + (thick ? 4 * (s->nlen + s->nwid) : 0);
  hexi_mesh *m = alloc_mesh(nv, nt, "seat", "parametric seat");
  if (!m) return hexi_fail(err, HEXI_ECOMPUTE, "seat shape: out of memory for %d triangles", nt);
  double ca = cos(s->inclination_deg * GEOM_DEG), sa = sin(s->inclination_deg * GEOM_DEG);
  for (int layer = 0; layer < (thick ? 2 : 1); layer++)
    for (int i = 0; i < nx; i++)
      for (int k = 0; k < ny; k++) {
        double x = -0.5 * s->length + s->length * i / s->nlen, y = -0.5 * s->width + s->width * k / s->nwid;
        double z = seat_top(s, x, y) - (layer ? s->thickness : 0);
        /* rotate about y so that the front (+x) edge rises */
        hexi_v3_set(m->vert + 3 * (layer * nx * ny + i * ny + k), x * ca - z * sa, y, x * sa + z * ca);
      }
#define TOP(i, k) ((i) * ny + (k))
#define BOT(i, k) (nx * ny + (i) * ny + (k))
  int t = 0;
  for (int i = 0; i < s->nlen; i++)
    for (int k = 0; k < s->nwid; k++) {
      tri(m, &t, TOP(i, k), TOP(i + 1, k), TOP(i, k + 1));
      tri(m, &t, TOP(i + 1, k), TOP(i + 1, k + 1), TOP(i, k + 1));
      if (thick) {
        tri(m, &t, BOT(i, k), BOT(i, k + 1), BOT(i + 1, k));
        tri(m, &t, BOT(i + 1, k), BOT(i, k + 1), BOT(i + 1, k + 1));
      }
    }
  if (thick) {
    int il = s->nlen, kl = s->nwid;
    for (int k = 0; k < s->nwid; k++) {
      tri(m, &t, BOT(il, k), BOT(il, k + 1), TOP(il, k)); /* front wall faces +x */
      tri(m, &t, BOT(il, k + 1), TOP(il, k + 1), TOP(il, k));
      tri(m, &t, BOT(0, k), TOP(0, k), BOT(0, k + 1)); /* rear wall faces -x */
      tri(m, &t, BOT(0, k + 1), TOP(0, k), TOP(0, k + 1));
    }
    for (int i = 0; i < s->nlen; i++) {
      tri(m, &t, BOT(i, kl), TOP(i, kl), BOT(i + 1, kl)); /* side wall faces +y */
      tri(m, &t, BOT(i + 1, kl), TOP(i, kl), TOP(i + 1, kl));
      tri(m, &t, BOT(i, 0), BOT(i + 1, 0), TOP(i, 0)); /* side wall faces -y */
      tri(m, &t, BOT(i + 1, 0), TOP(i + 1, 0), TOP(i, 0));
    }
  }
#undef TOP
#undef BOT
  m->ntri = t;
  *out = m;
  return HEXI_OK;
}

/* Orthonormal basis of a cone: w along the axis (proximal->distal), u the
 * reference direction made perpendicular to w, v = w x u. Returns the length. */
static double cone_basis(const geom_limb_cone *c, double u[3], double v[3], double w[3]) {
  hexi_v3_sub(w, c->p_distal, c->p_proximal);
  double len = hexi_v3_normalize(w);
  hexi_v3_axpy(u, c->u, -hexi_v3_dot(c->u, w), w);
  if (hexi_v3_normalize(u) < GEOM_REL_EPS) geom_perpendicular(w, u);
  hexi_v3_cross(v, w, u);
  return len;
}

hexi_status geom_shape_limb(const geom_limb_cone *c, int nseg, int nring, hexi_mesh **out, hexi_error *err) {
  *out = NULL;
  double u[3], v[3], w[3];
  double len = cone_basis(c, u, v, w);
  if (!(len > 0) || !(c->radius_proximal > 0) || !(c->radius_distal > 0) || !(c->aspect > 0))
    return hexi_fail(err, HEXI_EINPUT, "limb shape: the axis must have a length and the radii and aspect must be "
                     "positive (length %g m, radii %g and %g m, aspect %g)",
                     len, c->radius_proximal, c->radius_distal, c->aspect);
  if (nseg < 3 || nring < 1)
    return hexi_fail(err, HEXI_EINPUT, "limb shape: need at least 3 segments around and 1 along (got %d, %d)", nseg,
                     nring);
  int nrow = nring + 1;
  int nv = nseg * nrow + 2, nt = 2 * nseg * nring + 2 * nseg;
  hexi_mesh *m = alloc_mesh(nv, nt, "limb", "parametric limb");
  if (!m) return hexi_fail(err, HEXI_ECOMPUTE, "limb shape: out of memory for %d triangles", nt);
  for (int j = 0; j < nrow; j++) {
    double s = (double)j / nring, r = c->radius_proximal + (c->radius_distal - c->radius_proximal) * s;
    double centre[3];
    hexi_v3_axpy(centre, c->p_proximal, s * len, w);
    for (int i = 0; i < nseg; i++) {
      double phi = 2 * GEOM_PI * i / nseg;
      double *p = m->vert + 3 * (j * nseg + i);
      for (int k = 0; k < 3; k++) p[k] = centre[k] + r * (cos(phi) * u[k] + c->aspect * sin(phi) * v[k]);
    }
  }
  int cp = nseg * nrow, cd = cp + 1;
  hexi_v3_copy(m->vert + 3 * cp, c->p_proximal);
  hexi_v3_copy(m->vert + 3 * cd, c->p_distal);
  int t = 0;
#define P(j, i) ((j) * nseg + ((i) % nseg))
  for (int j = 0; j < nring; j++)
    for (int i = 0; i < nseg; i++) {
      tri(m, &t, P(j, i), P(j, i + 1), P(j + 1, i));
      tri(m, &t, P(j, i + 1), P(j + 1, i + 1), P(j + 1, i));
    }
  for (int i = 0; i < nseg; i++) {
    tri(m, &t, cp, P(0, i + 1), P(0, i));
    tri(m, &t, cd, P(nring, i), P(nring, i + 1));
  }
#undef P
  m->ntri = t;
  *out = m;
  return HEXI_OK;
}

/* |A| of the ray-cone quadratic below which it is linear: the ray runs parallel
 * to a generator (A is dimensionless, of order 1 for a ray across the axis). */
#define CONE_RAY_LINEAR_EPS 1e-15

int geom_limb_cone_ray(const geom_limb_cone *c, const double o[3], const double d[3], double tmin, double *t_out,
                       double p_out[3]) {
  double u[3], v[3], w[3];
  double len = cone_basis(c, u, v, w);
  if (!(len > 0)) return 0;
  /* In the cone's frame: x = (p-p0).u, y = (p-p0).v / aspect, s = (p-p0).w;
   * the surface is x^2 + y^2 = (r0 + k s)^2 with k = (r1 - r0) / len. */
  double q[3];
  hexi_v3_sub(q, o, c->p_proximal);
  double ox = hexi_v3_dot(q, u), oy = hexi_v3_dot(q, v) / c->aspect, os = hexi_v3_dot(q, w);
  double dx = hexi_v3_dot(d, u), dy = hexi_v3_dot(d, v) / c->aspect, ds = hexi_v3_dot(d, w);
  double k = (c->radius_distal - c->radius_proximal) / len;
  double ro = c->radius_proximal + k * os, rd = k * ds;
  double A = dx * dx + dy * dy - rd * rd, B = 2 * (ox * dx + oy * dy - ro * rd), C = ox * ox + oy * oy - ro * ro;
  double roots[2];
  int nroot = 0;
  if (fabs(A) < CONE_RAY_LINEAR_EPS) {
    if (fabs(B) > 0) roots[nroot++] = -C / B;
  } else {
    double disc = B * B - 4 * A * C;
    if (disc < 0) return 0;
    double sq = sqrt(disc);
    /* stable form of the two roots */
    double qq = -0.5 * (B + (B >= 0 ? sq : -sq));
    double r1 = qq / A, r2 = qq != 0 ? C / qq : r1;
    roots[nroot++] = r1 < r2 ? r1 : r2;
    roots[nroot++] = r1 < r2 ? r2 : r1;
  }
  for (int i = 0; i < nroot; i++) {
    double t = roots[i];
    if (!(t > tmin)) continue;
    double s = os + t * ds;
    if (s < 0 || s > len || c->radius_proximal + k * s < 0) continue;
    *t_out = t;
    hexi_v3_axpy(p_out, o, t, d);
    return 1;
  }
  return 0;
}
