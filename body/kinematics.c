/* kinematics.c — poses of the bodies, path point positions and muscle-tendon lengths
 * of a compiled model for one vector of coordinate values (OpenSim's CustomJoint
 * SpatialTransform; conventions in body.h). Allocates nothing after body_kin_create.
 */
#include "body/body_internal.h"

#include <stdlib.h>
#include <string.h>

body_kin *body_kin_create(const body_model *m) {
  hexi_arena *a = hexi_arena_create(0);
  body_kin *k = hexi_arena_alloc(a, 1, sizeof *k);
  if (!k) {
    hexi_arena_destroy(a);
    return NULL;
  }
  k->arena = a;
  size_t nc = (size_t)m->ncoord, nb = (size_t)m->nbody, np = (size_t)m->npoint, nj = (size_t)m->njoint;
  k->q = hexi_arena_alloc(a, nc, sizeof *k->q);
  k->body_R = hexi_arena_alloc(a, 9 * nb, sizeof *k->body_R);
  k->body_p = hexi_arena_alloc(a, 3 * nb, sizeof *k->body_p);
  k->point_pos = hexi_arena_alloc(a, 3 * np, sizeof *k->point_pos);
  k->point_active = hexi_arena_alloc(a, np, sizeof *k->point_active);
  k->muscle_length = hexi_arena_alloc(a, (size_t)m->nmuscle, sizeof *k->muscle_length);
  k->joint_origin = hexi_arena_alloc(a, 3 * nj, sizeof *k->joint_origin);
  k->joint_axis_g = hexi_arena_alloc(a, 18 * nj, sizeof *k->joint_axis_g);
  k->joint_rate = hexi_arena_alloc(a, 6 * nj, sizeof *k->joint_rate);
  k->coupler_rate = hexi_arena_alloc(a, (size_t)m->ncoupler, sizeof *k->coupler_rate);
  if (hexi_arena_failed(a)) {
    hexi_arena_destroy(a);
    return NULL;
  }
  return k;
}

void body_kin_destroy(body_kin *k) {
  if (k) hexi_arena_destroy(k->arena);
}

/* Value and derivative of function f at its coordinate's value (0 when coord < 0). */
static double func_eval(const body_model *m, int f, int coord, const double *q, double *rate) {
  double v[3];
  body_func_eval(m, f, coord >= 0 ? q[coord] : 0.0, v);
  if (rate) *rate = coord >= 0 ? v[1] : 0.0;
  return v[0];
}

/* X_FM of joint j: R_FM (9) and p_FM (3) in F; the axes in F as turned by the rotations
 * before them (axis_F, 6 x 3) and the functions' derivatives (rate, 6). */
static void joint_transform(const body_model *m, int j, const double *q, double R[9], double p[3],
                            double axis_F[18], double rate[6]) {
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(R, I, sizeof I);
  hexi_v3_set(p, 0, 0, 0);
  for (int a = 0; a < 6; a++) {
    double v = func_eval(m, m->joint_axis_func[6 * j + a], m->joint_axis_coord[6 * j + a], q, &rate[a]);
    const double *u = m->joint_axis + 18 * j + 3 * a;
    if (a < 3) {
      hexi_m3_vec(axis_F + 3 * a, R, u);
      if (v == 0.0) continue;
      double Ra[9], Rn[9];
      hexi_m3_from_axis_angle(u, v, Ra);
      hexi_m3_mul(Rn, R, Ra); /* body-fixed: each rotation about the axis of the frame turned so far */
      memcpy(R, Rn, sizeof Rn);
    } else {
      hexi_v3_copy(axis_F + 3 * a, u);
      hexi_v3_axpy(p, p, v, u);
    }
  }
}

hexi_status body_kinematics_default(const body_model *m, body_kin *k, hexi_error *err) {
  body_model_default_q(m, k->q);
  return body_kinematics(m, k->q, k, err);
}

hexi_status body_kinematics(const body_model *m, const double *q, body_kin *k, hexi_error *err) {
  for (int c = 0; c < m->ncoord; c++)
    if (!isfinite(q[c]))
      return hexi_fail(err, HEXI_EINPUT, "coordinate '%s' has the value %g; give a finite value", m->coord_name[c],
                       q[c]);
  if (k->q != q) memcpy(k->q, q, (size_t)m->ncoord * sizeof *q);
  for (int i = 0; i < m->ncoupler; i++)
    k->q[m->coupler_dep[i]] = func_eval(m, m->coupler_func[i], m->coupler_indep[i], k->q, &k->coupler_rate[i]);
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(k->body_R, I, sizeof I);
  hexi_v3_set(k->body_p, 0, 0, 0);
  for (int j = 0; j < m->njoint; j++) {
    int pb = m->joint_parent[j], cb = m->joint_child[j];
    const double *Rp = k->body_R + 9 * pb, *pp = k->body_p + 3 * pb;
    double R_FM[9], p_FM[3], R_GF[9], R_GM[9], v[3], axis_F[18];
    joint_transform(m, j, k->q, R_FM, p_FM, axis_F, k->joint_rate + 6 * j);
    hexi_m3_mul(R_GF, Rp, m->joint_parent_R + 9 * j);
    hexi_m3_mul(R_GM, R_GF, R_FM);
    for (int a = 0; a < 6; a++) hexi_m3_vec(k->joint_axis_g + 18 * j + 3 * a, R_GF, axis_F + 3 * a);
    /* origin of M: p_parent + R_parent p_PF + R_GF p_FM */
    double *pc = k->body_p + 3 * cb, *Rc = k->body_R + 9 * cb;
    hexi_m3_vec(v, Rp, m->joint_parent_p + 3 * j);
    hexi_v3_add(pc, pp, v);
    hexi_m3_vec(v, R_GF, p_FM);
    hexi_v3_add(pc, pc, v);
    hexi_v3_copy(k->joint_origin + 3 * j, pc);
    /* child body: R_GC = R_GM R_CM^T, p_C = p_M - R_GC p_CM */
    hexi_m3_mul_t(Rc, R_GM, m->joint_child_R + 9 * j);
    hexi_m3_vec(v, Rc, m->joint_child_p + 3 * j);
    hexi_v3_sub(pc, pc, v);
  }
  for (int p = 0; p < m->npoint; p++) {
    double loc[3];
    const int *coord = m->point_coord + 3 * p;
    hexi_v3_copy(loc, m->point_location + 3 * p);
    k->point_active[p] = 1;
    if (m->point_type[p] == BODY_POINT_CONDITIONAL && coord[0] >= 0) {
      double x = k->q[coord[0]];
      k->point_active[p] = x >= m->point_range[2 * p] && x <= m->point_range[2 * p + 1];
    } else if (m->point_type[p] == BODY_POINT_MOVING) {
      for (int c = 0; c < 3; c++) loc[c] = func_eval(m, m->point_func[3 * p + c], coord[c], k->q, NULL);
    }
    int b = m->point_body[p];
    double *x = k->point_pos + 3 * p;
    hexi_m3_vec(x, k->body_R + 9 * b, loc);
    hexi_v3_add(x, x, k->body_p + 3 * b);
  }
  for (int i = 0; i < m->nmuscle; i++) {
    double len = 0;
    int prev = -1;
    for (int p = m->muscle_point_start[i]; p < m->muscle_point_start[i + 1]; p++) {
      if (!k->point_active[p]) continue;
      if (prev >= 0) {
        double d[3];
        hexi_v3_sub(d, k->point_pos + 3 * p, k->point_pos + 3 * prev);
        len += hexi_v3_norm(d);
      }
      prev = p;
    }
    k->muscle_length[i] = len;
  }
  return HEXI_OK;
}

double body_coord_rate(const body_model *m, const body_kin *k, int other, int coord) {
  if (other == coord) return 1.0;
  if (other < 0) return 0.0;
  int c = m->coord_coupler[other];
  return c >= 0 && m->coupler_indep[c] == coord ? k->coupler_rate[c] : 0.0;
}

/* d x / d q_coord of path point p (ground), m per unit of the coordinate. */
static void point_rate(const body_model *m, const body_kin *k, int p, int coord, double dx[3]) {
  const double *x = k->point_pos + 3 * p;
  hexi_v3_set(dx, 0, 0, 0);
  int b = m->point_body[p];
  if (m->point_type[p] == BODY_POINT_MOVING) {
    double dloc[3];
    for (int c = 0; c < 3; c++) {
      int pc = m->point_coord[3 * p + c];
      double s = body_coord_rate(m, k, pc, coord), rate = 0.0;
      if (s != 0.0) func_eval(m, m->point_func[3 * p + c], pc, k->q, &rate);
      dloc[c] = s * rate;
    }
    hexi_m3_vec(dloc, k->body_R + 9 * b, dloc);
    hexi_v3_add(dx, dx, dloc);
  }
  for (int j = m->body_joint[b]; j >= 0; j = m->body_joint[m->joint_parent[j]]) {
    for (int a = 0; a < 6; a++) {
      double s = body_coord_rate(m, k, m->joint_axis_coord[6 * j + a], coord) * k->joint_rate[6 * j + a];
      if (s == 0.0) continue;
      const double *u = k->joint_axis_g + 18 * j + 3 * a;
      if (a < 3) { /* turning about u through the joint's M origin */
        double r[3], w[3];
        hexi_v3_sub(r, x, k->joint_origin + 3 * j);
        hexi_v3_cross(w, u, r);
        hexi_v3_axpy(dx, dx, s, w);
      } else {
        hexi_v3_axpy(dx, dx, s, u);
      }
    }
  }
}

void body_moment_arms(const body_model *m, const body_kin *k, int coord, double *arm) {
  for (int i = 0; i < m->nmuscle; i++) {
    double dlen = 0, dprev[3] = {0, 0, 0};
    int prev = -1;
    for (int p = m->muscle_point_start[i]; p < m->muscle_point_start[i + 1]; p++) {
      if (!k->point_active[p]) continue;
      double dx[3];
      point_rate(m, k, p, coord, dx);
      if (prev >= 0) {
        double e[3], dd[3];
        hexi_v3_sub(e, k->point_pos + 3 * p, k->point_pos + 3 * prev);
        if (hexi_v3_normalize(e) > 0) {
          hexi_v3_sub(dd, dx, dprev);
          dlen += hexi_v3_dot(e, dd);
        }
      }
      hexi_v3_copy(dprev, dx);
      prev = p;
    }
    arm[i] = -dlen;
  }
}
