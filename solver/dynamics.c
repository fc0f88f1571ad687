/* dynamics.c — velocities and accelerations of every body through the joint tree, and
 * inverse dynamics (net generalized forces, joint loads) of one frame. Conventions in
 * solver.h and docs/inverse-dynamics.md. Allocates nothing after solver_dyn_create.
 *
 * Written by hand: the recursion is a few lines over hexi's own joint tree (OpenSim's
 * CustomJoint with coordinate-dependent axis functions); no library in Debian offers it
 * for this model structure without pulling in a whole simulator. */
#include "solver/solver_internal.h"

#include <stdlib.h>
#include <string.h>

solver_dyn *solver_dyn_create(const solver_model *m) {
  solver_dyn *d = calloc(1, sizeof *d);
  if (!d) return NULL;
  size_t nc = (size_t)m->ncoord + 1, nb3 = 3 * (size_t)m->nbody, nj = (size_t)m->njoint + 1;
  d->qd = calloc(nc, sizeof *d->qd);
  d->qdd = calloc(nc, sizeof *d->qdd);
  d->tau = calloc(nc, sizeof *d->tau);
  d->axis_rate = calloc(6 * nj, sizeof *d->axis_rate);
  d->axis_accel = calloc(6 * nj, sizeof *d->axis_accel);
  d->joint_force = calloc(3 * nj, sizeof *d->joint_force);
  d->joint_moment = calloc(3 * nj, sizeof *d->joint_moment);
  double **v[] = {&d->body_w, &d->body_alpha, &d->body_v, &d->body_a, &d->com_pos, &d->com_v, &d->com_a,
                  &d->body_force, &d->body_moment};
  int ok = d->qd && d->qdd && d->tau && d->axis_rate && d->axis_accel && d->joint_force && d->joint_moment;
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
    *v[i] = calloc(nb3, sizeof **v[i]);
    ok = ok && *v[i];
  }
  if (!ok) {
    solver_dyn_destroy(d);
    return NULL;
  }
  return d;
}

void solver_dyn_destroy(solver_dyn *d) {
  if (!d) return;
  free(d->qd);
  free(d->qdd);
  free(d->tau);
  free(d->axis_rate);
  free(d->axis_accel);
  free(d->joint_force);
  free(d->joint_moment);
  free(d->body_w);
  free(d->body_alpha);
  free(d->body_v);
  free(d->body_a);
  free(d->com_pos);
  free(d->com_v);
  free(d->com_a);
  free(d->body_force);
  free(d->body_moment);
  free(d);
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
static void func_rates(const solver_model *m, int f, int coord, const double *q, const double *qd,
                       const double *qdd, double *rate, double *accel) {
  *rate = *accel = 0.0;
  if (coord < 0) return;
  double v[3];
  cadin_osim_function_eval(&m->func[f], q[coord], v);
  *rate = v[1] * qd[coord];
  *accel = v[2] * qd[coord] * qd[coord] + v[1] * qdd[coord];
}

hexi_status solver_dynamics(const solver_model *m, const solver_kin *k, const double *qd, const double *qdd,
                            solver_dyn *d, hexi_error *err) {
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

void solver_point_motion(const solver_dyn *d, const solver_kin *k, int b, const double x[3], double v[3],
                         double a[3]) {
  double r[3];
  hexi_v3_sub(r, x, k->body_p + 3 * b);
  transfer(d->body_v + 3 * b, d->body_a + 3 * b, d->body_w + 3 * b, d->body_alpha + 3 * b, r, v, a);
}

/* I in ground = R I_body R^T, applied through body components. */
void solver_body_loads(const solver_model *m, const solver_kin *k, solver_dyn *d, int nload, const solver_load *load) {
  for (int b = 0; b < m->nbody; b++) {
    double *F = d->body_force + 3 * b, *M = d->body_moment + 3 * b, mass = m->body_mass[b];
    const double *R = k->body_R + 9 * b, *Ib = m->body_inertia + 9 * b, *w = d->body_w + 3 * b,
                 *al = d->body_alpha + 3 * b;
    for (int i = 0; i < 3; i++) F[i] = mass * (d->com_a[3 * b + i] - m->gravity[i]);
    /* I w and I alpha in ground through body components */
    double wb[3], ab[3], Iw[3], Ia[3], t[3];
    for (int i = 0; i < 3; i++) {
      wb[i] = R[i] * w[0] + R[3 + i] * w[1] + R[6 + i] * w[2];
      ab[i] = R[i] * al[0] + R[3 + i] * al[1] + R[6 + i] * al[2];
    }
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

void solver_inverse_dynamics(const solver_model *m, const solver_kin *k, solver_dyn *d, int nload,
                             const solver_load *load) {
  solver_body_loads(m, k, d, nload, load);
  /* subtree sums, children before parents (reverse tree order): force, and moment about
   * the ground origin accumulated in joint_moment first */
  for (int j = 0; j < m->njoint; j++) {
    int cb = m->joint_child[j];
    double t[3];
    hexi_v3_copy(d->joint_force + 3 * j, d->body_force + 3 * cb);
    hexi_v3_cross(t, d->com_pos + 3 * cb, d->body_force + 3 * cb);
    hexi_v3_add(d->joint_moment + 3 * j, d->body_moment + 3 * cb, t);
  }
  for (int j = m->njoint - 1; j >= 0; j--) {
    int pj = m->body_joint[m->joint_parent[j]];
    if (pj < 0) continue;
    hexi_v3_add(d->joint_force + 3 * pj, d->joint_force + 3 * pj, d->joint_force + 3 * j);
    hexi_v3_add(d->joint_moment + 3 * pj, d->joint_moment + 3 * pj, d->joint_moment + 3 * j);
  }
  for (int j = 0; j < m->njoint; j++) { /* moment about the joint origin: M_o = M_0 - o x F */
    double t[3];
    hexi_v3_cross(t, k->joint_origin + 3 * j, d->joint_force + 3 * j);
    hexi_v3_sub(d->joint_moment + 3 * j, d->joint_moment + 3 * j, t);
  }
  for (int c = 0; c < m->ncoord; c++) {
    double tau = 0.0;
    for (int j = 0; j < m->njoint; j++)
      for (int a = 0; a < 6; a++) {
        double s = solver_coord_rate(m, k, m->joint_axis_coord[6 * j + a], c);
        if (s == 0.0) continue;
        const double *u = k->joint_axis_g + 18 * j + 3 * a;
        tau += s * k->joint_rate[6 * j + a] * hexi_v3_dot(u, a < 3 ? d->joint_moment + 3 * j : d->joint_force + 3 * j);
      }
    d->tau[c] = tau;
  }
}

double solver_axial_compression(const solver_kin *k, const double force[3], int body, const double axis[3]) {
  double u[3];
  hexi_m3_vec(u, k->body_R + 9 * body, axis);
  return -hexi_v3_dot(force, u);
}

double solver_joint_compression(const solver_kin *k, const solver_dyn *d, int joint, int body, const double axis[3]) {
  return solver_axial_compression(k, d->joint_force + 3 * joint, body, axis);
}

hexi_status solver_loads_map(const solver_model *m, const cadin_external_loads *loads, int *map, hexi_error *err) {
  hexi_status st = cadin_external_loads_check_bodies(loads, m->nbody, (const char *const *)m->body_name, err);
  if (st) return st;
  for (int f = 0; f < loads->nforce; f++) {
    const cadin_external_force *x = &loads->force[f];
    const char *names[3] = {x->applied_to_body, x->force_expressed_in_body, x->point_expressed_in_body};
    for (int i = 0; i < 3; i++) {
      map[3 * f + i] = names[i][0] ? solver_model_body(m, names[i]) : SOLVER_GROUND;
      if (map[3 * f + i] < 0) map[3 * f + i] = SOLVER_GROUND; /* "ground" is body 0 by name too */
    }
    if (map[3 * f] == SOLVER_GROUND)
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: external force '%s' is applied to the ground; name a body of the model",
                       loads->source, x->line, x->name);
  }
  return HEXI_OK;
}

/* Value of column col of a table at time t: linear between rows, held beyond the ends. */
static double table_at(const cadin_motion *tab, int col, double t) {
  return hexi_interp_linear(tab->nrow, tab->time, tab->value + col, (size_t)tab->ncol, t);
}

void solver_loads_at(const solver_model *m, const solver_kin *k, const cadin_external_loads *loads, const int *map,
                     double t, solver_load *out) {
  (void)m;
  for (int f = 0; f < loads->nforce; f++) {
    const cadin_external_force *x = &loads->force[f];
    int fb = map[3 * f + 1], pb = map[3 * f + 2];
    double F[3], P[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
      F[i] = table_at(loads->data, x->col_force[i], t);
      if (x->col_point[0] >= 0) P[i] = table_at(loads->data, x->col_point[i], t);
      if (x->col_torque[0] >= 0) T[i] = table_at(loads->data, x->col_torque[i], t);
    }
    out[f].body = map[3 * f];
    hexi_m3_vec(out[f].force, k->body_R + 9 * fb, F);
    hexi_m3_vec(out[f].torque, k->body_R + 9 * fb, T);
    if (x->col_point[0] >= 0) {
      hexi_m3_vec(out[f].point, k->body_R + 9 * pb, P);
      hexi_v3_add(out[f].point, out[f].point, k->body_p + 3 * pb);
    } else {
      hexi_v3_copy(out[f].point, k->body_p + 3 * out[f].body);
    }
  }
}
