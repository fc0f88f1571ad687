/* dynamics.c — velocities and accelerations of every body through the joint tree, and the
 * net load (inertia, gravity, known loads) on every body of one frame: the right-hand side
 * of C f = d. Conventions in body.h and docs/inverse-dynamics.md. Allocates nothing after
 * body_dyn_create.
 *
 * Written by hand: the recursion is a few lines over hexi's own joint tree (OpenSim's
 * CustomJoint with coordinate-dependent axis functions); no library in Debian offers it
 * for this model structure without pulling in a whole simulator. */
#include "body/body_internal.h"

#include <stdlib.h>
#include <string.h>

body_dyn *body_dyn_create(const body_model *m) {
  hexi_arena *a = hexi_arena_create(0);
  body_dyn *d = hexi_arena_alloc(a, 1, sizeof *d);
  if (!d) {
    hexi_arena_destroy(a);
    return NULL;
  }
  d->arena = a;
  size_t nc = (size_t)m->ncoord, nb3 = 3 * (size_t)m->nbody, nj = (size_t)m->njoint;
  d->qd = hexi_arena_alloc(a, nc, sizeof *d->qd);
  d->qdd = hexi_arena_alloc(a, nc, sizeof *d->qdd);
  d->axis_rate = hexi_arena_alloc(a, 6 * nj, sizeof *d->axis_rate);
  d->axis_accel = hexi_arena_alloc(a, 6 * nj, sizeof *d->axis_accel);
  double **v[] = {&d->body_w, &d->body_alpha, &d->body_v, &d->body_a, &d->com_pos, &d->com_v, &d->com_a,
                  &d->body_force, &d->body_moment};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) *v[i] = hexi_arena_alloc(a, nb3, sizeof **v[i]);
  if (hexi_arena_failed(a)) {
    hexi_arena_destroy(a);
    return NULL;
  }
  return d;
}

void body_dyn_destroy(body_dyn *d) {
  if (d) hexi_arena_destroy(d->arena);
}

/* Velocity v and acceleration a of a point at offset r from a frame point moving with
 * (v0, a0), on a body turning with w, alpha: rigid-body transfer. */
static void transfer(const double v0[3], const double a0[3], const double w[3], const double alpha[3],
                     const double r[3], double v[3], double a[3]) {
  double wr[3], t[3];
  hexi_v3_cross(wr, w, r);
  hexi_v3_add(v, v0, wr);
  hexi_v3_cross(t, alpha, r);
  hexi_v3_add(a, a0, t);
  hexi_v3_cross(t, w, wr);
  hexi_v3_add(a, a, t);
}

/* First and second time derivative of function f of coordinate coord (0 when coord < 0). */
static void func_rates(const body_model *m, int f, int coord, const double *q, const double *qd,
                       const double *qdd, double *rate, double *accel) {
  *rate = *accel = 0.0;
  if (coord < 0) return;
  double v[3];
  body_func_eval(m, f, q[coord], v);
  *rate = v[1] * qd[coord];
  *accel = v[2] * qd[coord] * qd[coord] + v[1] * qdd[coord];
}

hexi_status body_dynamics(const body_model *m, const body_kin *k, const double *qd, const double *qdd,
                            body_dyn *d, hexi_error *err) {
  for (int c = 0; c < m->ncoord; c++)
    if (!isfinite(qd[c]) || !isfinite(qdd[c]))
      return hexi_fail(err, HEXI_EINPUT, "coordinate '%s' has speed %g and acceleration %g; give finite values",
                       m->coord_name[c], qd[c], qdd[c]);
  memcpy(d->qd, qd, (size_t)m->ncoord * sizeof *qd);
  memcpy(d->qdd, qdd, (size_t)m->ncoord * sizeof *qdd);
  for (int i = 0; i < m->ncoupler; i++)
    func_rates(m, m->coupler_func[i], m->coupler_indep[i], k->q, d->qd, d->qdd, &d->qd[m->coupler_dep[i]],
               &d->qdd[m->coupler_dep[i]]);
  hexi_v3_set(d->body_w, 0, 0, 0);
  hexi_v3_set(d->body_alpha, 0, 0, 0);
  hexi_v3_set(d->body_v, 0, 0, 0);
  hexi_v3_set(d->body_a, 0, 0, 0);
  for (int j = 0; j < m->njoint; j++) {
    int pb = m->joint_parent[j], cb = m->joint_child[j];
    double *rate = d->axis_rate + 6 * j, *accel = d->axis_accel + 6 * j;
    for (int a = 0; a < 6; a++)
      func_rates(m, m->joint_axis_func[6 * j + a], m->joint_axis_coord[6 * j + a], k->q, d->qd, d->qdd, &rate[a],
                 &accel[a]);
    const double *wp = d->body_w + 3 * pb, *alp = d->body_alpha + 3 * pb;
    const double *axis = k->joint_axis_g + 18 * j, *oM = k->joint_origin + 3 * j;
    /* origin of F, fixed in the parent */
    double r[3], vF[3], aF[3], t[3], vM[3], aM[3], trate[3] = {0, 0, 0}, taccel[3] = {0, 0, 0}, x[3];
    hexi_m3_vec(r, k->body_R + 9 * pb, m->joint_parent_p + 3 * j);
    transfer(d->body_v + 3 * pb, d->body_a + 3 * pb, wp, alp, r, vF, aF);
    /* translations along axes fixed in F: t = o_M - o_F */
    hexi_v3_add(x, k->body_p + 3 * pb, r);
    hexi_v3_sub(t, oM, x);
    for (int a = 3; a < 6; a++) {
      hexi_v3_axpy(trate, trate, rate[a], axis + 3 * a);
      hexi_v3_axpy(taccel, taccel, accel[a], axis + 3 * a);
    }
    transfer(vF, aF, wp, alp, t, vM, aM);
    hexi_v3_add(vM, vM, trate);
    hexi_v3_add(aM, aM, taccel);
    hexi_v3_cross(x, wp, trate);
    hexi_v3_axpy(aM, aM, 2.0, x); /* Coriolis of the sliding in a turning F */
    /* rotations about body-fixed axes, each turning with the frame turned so far */
    double *w = d->body_w + 3 * cb, *al = d->body_alpha + 3 * cb;
    hexi_v3_copy(w, wp);
    hexi_v3_copy(al, alp);
    for (int a = 0; a < 3; a++) {
      const double *u = axis + 3 * a;
      hexi_v3_cross(x, w, u);
      hexi_v3_axpy(al, al, rate[a], x);
      hexi_v3_axpy(al, al, accel[a], u);
      hexi_v3_axpy(w, w, rate[a], u);
    }
    hexi_v3_sub(r, k->body_p + 3 * cb, oM);
    transfer(vM, aM, w, al, r, d->body_v + 3 * cb, d->body_a + 3 * cb);
  }
  for (int b = 0; b < m->nbody; b++) {
    double r[3];
    hexi_m3_vec(r, k->body_R + 9 * b, m->body_com + 3 * b);
    hexi_v3_add(d->com_pos + 3 * b, k->body_p + 3 * b, r);
    transfer(d->body_v + 3 * b, d->body_a + 3 * b, d->body_w + 3 * b, d->body_alpha + 3 * b, r, d->com_v + 3 * b,
             d->com_a + 3 * b);
  }
  return HEXI_OK;
}

void body_point_motion(const body_dyn *d, const body_kin *k, int b, const double x[3], double v[3],
                         double a[3]) {
  double r[3];
  hexi_v3_sub(r, x, k->body_p + 3 * b);
  transfer(d->body_v + 3 * b, d->body_a + 3 * b, d->body_w + 3 * b, d->body_alpha + 3 * b, r, v, a);
}

/* I in ground = R I_body R^T, applied through body components. */
void body_net_loads(const body_model *m, const body_kin *k, body_dyn *d, int nload, const body_load *load) {
  for (int b = 0; b < m->nbody; b++) {
    double *F = d->body_force + 3 * b, *M = d->body_moment + 3 * b, mass = m->body_mass[b];
    const double *R = k->body_R + 9 * b, *Ib = m->body_inertia + 9 * b, *w = d->body_w + 3 * b,
                 *al = d->body_alpha + 3 * b;
    for (int i = 0; i < 3; i++) F[i] = mass * (d->com_a[3 * b + i] - m->gravity[i]);
    /* I w and I alpha in ground through body components */
    double wb[3], ab[3], Iw[3], Ia[3], t[3];
    hexi_m3_tvec(wb, R, w);
    hexi_m3_tvec(ab, R, al);
    hexi_m3_vec(Iw, Ib, wb);
    hexi_m3_vec(Ia, Ib, ab);
    hexi_m3_vec(Iw, R, Iw);
    hexi_m3_vec(Ia, R, Ia);
    hexi_v3_cross(t, w, Iw);
    hexi_v3_add(M, Ia, t);
  }
  for (int l = 0; l < nload; l++) {
    int b = load[l].body;
    double r[3], t[3];
    hexi_v3_sub(d->body_force + 3 * b, d->body_force + 3 * b, load[l].force);
    hexi_v3_sub(r, load[l].point, d->com_pos + 3 * b);
    hexi_v3_cross(t, r, load[l].force);
    hexi_v3_sub(d->body_moment + 3 * b, d->body_moment + 3 * b, t);
    hexi_v3_sub(d->body_moment + 3 * b, d->body_moment + 3 * b, load[l].torque);
  }
}

double body_axial_compression(const body_kin *k, const double force[3], int body, const double axis[3]) {
  double u[3];
  hexi_m3_vec(u, k->body_R + 9 * body, axis);
  return -hexi_v3_dot(force, u);
}

