/* Contact elements per time frame: windows, the columns of C f = d, and what a solution puts
 * through them (contact.h; docs/contact.md). */
#include "contact/contact.h"

#include <math.h>
#include <string.h>

double contact_window_factor(const contact_window *w, double x) {
  double limit = x >= 0 ? w->above : w->below, r = fabs(x) / limit;
  if (!(r > w->ramp_from)) return 1.0;
  if (r >= 1.0) return 0.0;
  double s = (r - w->ramp_from) / (1.0 - w->ramp_from);
  return w->shape == CONTACT_RAMP_COSINE ? 0.5 * (1.0 + cos(HEXI_PI * s)) : 1.0 - s;
}

contact_data *contact_data_create(const contact_model *c) {
  hexi_arena *a = hexi_arena_create(0);
  contact_data *d = hexi_arena_alloc(a, 1, sizeof *d);
  if (!d) {
    hexi_arena_destroy(a);
    return NULL;
  }
  size_t n = (size_t)c->nnode;
  d->arena = a;
  d->p = hexi_arena_alloc(a, 3 * n, sizeof *d->p);
  d->frame = hexi_arena_alloc(a, 12 * n, sizeof *d->frame);
  d->gap = hexi_arena_alloc(a, n, sizeof *d->gap);
  d->speed = hexi_arena_alloc(a, n, sizeof *d->speed);
  d->factor = hexi_arena_alloc(a, n, sizeof *d->factor);
  d->dir = hexi_arena_alloc(a, 3 * CONTACT_NELEM * n, sizeof *d->dir);
  if (hexi_arena_failed(a)) {
    hexi_arena_destroy(a);
    return NULL;
  }
  return d;
}

void contact_data_destroy(contact_data *d) {
  if (d) hexi_arena_destroy(d->arena);
}

/* Pose of body b in ground (the ground: identity). */
static void pose(const body_kin *kin, int b, const double **R, const double **p) {
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
  *R = b > BODY_GROUND ? kin->body_R + 9 * b : I;
  *p = b > BODY_GROUND ? kin->body_p + 3 * b : zero;
}

void contact_fill(const contact_model *c, contact_data *d, body_eq *eq, const body_kin *kin, const body_dyn *dyn,
                  int first_extra) {
  static const double zero[3] = {0, 0, 0};
  for (int k = 0; k < c->nnode; k++) {
    int i = c->node_iface[k], seg = c->iface_segment[i], body = c->iface_body[i];
    const double *Rb, *pb, *Rs, *ps, *fr = c->node_frame + 12 * k;
    pose(kin, body, &Rb, &pb);
    pose(kin, seg, &Rs, &ps);
    double *p = d->p + 3 * k, *g = d->frame + 12 * k;
    hexi_m3_vec(p, Rb, c->node_h + 3 * k);
    hexi_v3_add(p, p, pb);
    hexi_m3_vec(g, Rs, fr);
    hexi_v3_add(g, g, ps);
    for (int a = 1; a < 4; a++) hexi_m3_vec(g + 3 * a, Rs, fr + 3 * a);
    const double *n = g + 3, *t = g + 6, *b = g + 9;
    double r[3], v[3], acc[3], vs[3] = {0, 0, 0};
    hexi_v3_sub(r, p, g);
    d->gap[k] = hexi_v3_dot(r, n);
    body_point_motion(dyn, kin, body, p, v, acc);
    if (seg > BODY_GROUND) body_point_motion(dyn, kin, seg, p, vs, acc);
    hexi_v3_sub(v, v, vs);
    hexi_v3_axpy(v, v, -hexi_v3_dot(v, n), n);
    d->speed[k] = hexi_v3_norm(v);
    d->factor[k] = contact_window_factor(&c->iface_detect[i], d->gap[k]) *
                   contact_window_factor(&c->iface_speed[i], d->speed[k]);
    double mu = c->iface_friction[i], scale = c->friction_normalised ? 1.0 / sqrt(1.0 + mu * mu) : 1.0;
    double *u = d->dir + 3 * CONTACT_NELEM * k;
    hexi_v3_copy(u, n);
    hexi_v3_axpy(u + 3, n, mu, t);
    hexi_v3_axpy(u + 6, n, -mu, t);
    hexi_v3_axpy(u + 9, n, mu, b);
    hexi_v3_axpy(u + 12, n, -mu, b);
    for (int e = 1; e < CONTACT_NELEM; e++) hexi_v3_scale(u + 3 * e, u + 3 * e, scale);
    double strength = c->node_strength[k] * d->factor[k];
    for (int e = 0; e < CONTACT_NELEM; e++) {
      int x = first_extra + CONTACT_NELEM * k + e;
      body_eq_set_extra(eq, dyn, x, u + 3 * e, p, zero);
      eq->col_strength[eq->col_extra + x] = strength;
    }
  }
}

/* Cuff halves: anterior, posterior, medial, lateral. */
enum { HALF_ANTERIOR, HALF_POSTERIOR, HALF_MEDIAL, HALF_LATERAL };

/* Angle about axis d of direction r from front (right-handed about d), deg. */
static double angle_about(const double d[3], const double front[3], const double r[3]) {
  double x[3];
  hexi_v3_cross(x, front, r);
  return atan2(hexi_v3_dot(x, d), hexi_v3_dot(front, r)) / HEXI_DEG;
}

/* One interface's resultant, CoP, pressures. */
static void iface_result(const contact_model *c, const contact_data *d, const body_kin *kin, int i,
                         const contact_node_result *node, contact_iface_result *r) {
  const double *Rs, *ps, *fr = c->iface_frame + 12 * i;
  pose(kin, c->iface_segment[i], &Rs, &ps);
  double O[3], E[9], F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  hexi_m3_vec(O, Rs, fr);
  hexi_v3_add(O, O, ps);
  hexi_m3_mul(E, Rs, fr + 3); /* columns e1 e2 e3 in ground */
  double e1[3] = {E[0], E[3], E[6]}, e2[3] = {E[1], E[4], E[7]}, e3[3] = {E[2], E[5], E[8]};
  memset(r, 0, sizeof *r);
  r->peak_pressure = r->contact_area = isnan(c->iface_area[i]) ? NAN : 0.0;
  int k0 = c->iface_node[i], k1 = c->iface_node[i + 1];
  /* cuff: radial directions about the axis (e2) from the front */
  double front[3] = {1, 0, 0}, lateral[3] = {0, 0, 0}, radial_sum[3] = {0, 0, 0}, axial_sum = 0.0;
  double half_radial[4][3] = {{0}}, half_axial[4] = {0};
  int has_side = 0;
  if (c->iface_kind[i] == CONTACT_CUFF) {
    hexi_m3_vec(front, Rs, c->iface_front + 3 * i);
    const double *Rb, *pb;
    pose(kin, c->iface_body[i], &Rb, &pb);
    hexi_m3_vec(lateral, Rb, c->iface_lateral + 3 * i);
    hexi_v3_axpy(lateral, lateral, -hexi_v3_dot(lateral, e2), e2);
    has_side = hexi_v3_normalize(lateral) > 0.5;
  }
  for (int k = k0; k < k1; k++) {
    const contact_node_result *nr = node + (k - k0);
    double rel[3], m[3];
    hexi_v3_add(F, F, nr->force);
    hexi_v3_sub(rel, d->p + 3 * k, O);
    hexi_v3_cross(m, rel, nr->force);
    hexi_v3_add(M, M, m);
    r->normal += nr->normal;
    r->max_activation = fmax(r->max_activation, nr->activation);
    int loaded = isnan(nr->pressure) ? nr->normal > 0.01 : nr->pressure > CONTACT_LOADED_PA;
    r->nloaded += loaded;
    if (!isnan(nr->pressure)) {
      r->peak_pressure = fmax(r->peak_pressure, nr->pressure);
      if (loaded) r->contact_area += c->node_area[k];
    }
    if (c->iface_kind[i] == CONTACT_CUFF) {
      /* outward radial direction at the node: -n across the axis */
      double rad[3];
      hexi_v3_scale(rad, d->frame + 12 * k + 3, -1.0);
      hexi_v3_axpy(rad, rad, -hexi_v3_dot(rad, e2), e2);
      hexi_v3_normalize(rad);
      double axial = hexi_v3_dot(rel, e2);
      hexi_v3_axpy(radial_sum, radial_sum, nr->normal, rad);
      axial_sum += nr->normal * axial;
      int ap = hexi_v3_dot(rad, front) >= 0 ? HALF_ANTERIOR : HALF_POSTERIOR;
      hexi_v3_axpy(half_radial[ap], half_radial[ap], nr->normal, rad);
      half_axial[ap] += nr->normal * axial;
      r->half_force[ap] += nr->normal;
      if (has_side) {
        int ml = hexi_v3_dot(rad, lateral) >= 0 ? HALF_LATERAL : HALF_MEDIAL;
        hexi_v3_axpy(half_radial[ml], half_radial[ml], nr->normal, rad);
        half_axial[ml] += nr->normal * axial;
        r->half_force[ml] += nr->normal;
      }
    }
  }
  hexi_v3_copy(r->force, F);
  hexi_m3_tvec(r->force_local, E, F);
  hexi_m3_tvec(r->moment_local, E, M);
  r->cop[0] = r->cop[1] = NAN;
  hexi_v3_set(r->cop_ground, NAN, NAN, NAN);
  for (int h = 0; h < 4; h++) r->half_cop[h][0] = r->half_cop[h][1] = NAN;
  if (c->iface_kind[i] == CONTACT_CUFF) {
    if (r->normal > CONTACT_COP_MIN_N) {
      r->cop[0] = angle_about(e2, front, radial_sum);
      r->cop[1] = axial_sum / r->normal;
    }
    for (int h = 0; h < 4; h++)
      if (r->half_force[h] > CONTACT_COP_MIN_N) {
        r->half_cop[h][0] = angle_about(e2, front, half_radial[h]);
        r->half_cop[h][1] = half_axial[h] / r->half_force[h];
      }
    return;
  }
  /* a plane through O with normal e1: the point where the moment is along e1, (e1 x M) / F.e1 */
  double Fn = hexi_v3_dot(F, e1);
  if (Fn > CONTACT_COP_MIN_N) {
    double x[3];
    hexi_v3_cross(x, e1, M);
    hexi_v3_scale(x, x, 1.0 / Fn);
    r->cop[0] = hexi_v3_dot(x, e2);
    r->cop[1] = hexi_v3_dot(x, e3);
    hexi_v3_add(r->cop_ground, O, x);
  }
}

void contact_results(const contact_model *c, const contact_data *d, const body_eq *eq, const double *f,
                     int first_extra, const body_kin *kin, contact_node_result *node, contact_iface_result *iface) {
  for (int i = 0; i < c->ninterface; i++) {
    int k0 = c->iface_node[i], k1 = c->iface_node[i + 1];
    for (int k = k0; k < k1; k++) {
      contact_node_result nr;
      memset(&nr, 0, sizeof nr);
      for (int e = 0; e < CONTACT_NELEM; e++) {
        int col = eq->col_extra + first_extra + CONTACT_NELEM * k + e;
        hexi_v3_axpy(nr.force, nr.force, f[col], d->dir + 3 * (CONTACT_NELEM * k + e));
        double s = eq->col_strength[col];
        if (s > 0) nr.activation = fmax(nr.activation, f[col] / s);
      }
      const double *n = d->frame + 12 * k + 3;
      nr.normal = hexi_v3_dot(nr.force, n);
      double tang[3];
      hexi_v3_axpy(tang, nr.force, -nr.normal, n);
      nr.shear = hexi_v3_norm(tang);
      nr.pressure = c->node_area[k] > 0 ? nr.normal / c->node_area[k] : NAN;
      nr.gap = d->gap[k];
      nr.speed = d->speed[k];
      nr.strength = eq->col_strength[eq->col_extra + first_extra + CONTACT_NELEM * k];
      node[k] = nr;
    }
    if (iface) iface_result(c, d, kin, i, node + k0, iface + i);
  }
}
