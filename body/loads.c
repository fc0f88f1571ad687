/* loads.c — the known loads of a frame (body.h, "known loads"): force plates compiled from
 * OpenSim's ExternalLoads, and loads fixed to a body (point masses, constant forces). */
#include "body/body_internal.h"

#include <string.h>

void body_external_destroy(body_external *x) {
  if (x) hexi_arena_destroy(x->arena);
}

hexi_status body_external_create(const body_model *m, const cadin_external_loads *loads, body_external **out,
                                 hexi_error *err) {
  *out = NULL;
  hexi_status st = cadin_external_loads_check_bodies(loads, m->nbody, (const char *const *)m->body_name, err);
  if (st) return st;
  hexi_arena *a = hexi_arena_create(0);
  body_external *x = hexi_arena_alloc(a, 1, sizeof *x);
  if (!x) {
    hexi_arena_destroy(a);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", loads->source);
  }
  x->arena = a;
  snprintf(x->source, sizeof x->source, "%s", loads->source);
  const cadin_motion *data = loads->data;
  x->nforce = loads->nforce;
  x->nrow = data->nrow;
  x->ncol = data->ncol;
  x->force_name = hexi_arena_alloc(a, (size_t)x->nforce, sizeof *x->force_name);
  x->body = hexi_arena_alloc(a, 3 * (size_t)x->nforce, sizeof *x->body);
  x->col = hexi_arena_alloc(a, 9 * (size_t)x->nforce, sizeof *x->col);
  x->time = hexi_arena_alloc(a, (size_t)x->nrow, sizeof *x->time);
  x->value = hexi_arena_alloc(a, (size_t)x->nrow * (size_t)x->ncol, sizeof *x->value);
  for (int f = 0; f < x->nforce; f++) x->force_name[f] = hexi_arena_strdup(a, loads->force[f].name);
  if (hexi_arena_failed(a)) {
    body_external_destroy(x);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", loads->source);
  }
  memcpy(x->time, data->time, (size_t)x->nrow * sizeof *x->time);
  memcpy(x->value, data->value, (size_t)x->nrow * (size_t)x->ncol * sizeof *x->value);
  for (int f = 0; f < x->nforce; f++) {
    const cadin_external_force *ef = &loads->force[f];
    const char *names[3] = {ef->applied_to_body, ef->force_expressed_in_body, ef->point_expressed_in_body};
    for (int i = 0; i < 3; i++) {
      int b = names[i][0] ? body_model_body(m, names[i]) : BODY_GROUND;
      x->body[3 * f + i] = b < 0 ? BODY_GROUND : b; /* "ground" is body 0 by name too */
      x->col[9 * f + i] = ef->col_force[i];
      x->col[9 * f + 3 + i] = ef->col_point[0] >= 0 ? ef->col_point[i] : -1;
      x->col[9 * f + 6 + i] = ef->col_torque[0] >= 0 ? ef->col_torque[i] : -1;
    }
    if (x->body[3 * f] == BODY_GROUND) {
      body_external_destroy(x);
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: external force '%s' is applied to the ground; name a body of the model",
                       loads->source, ef->line, ef->name);
    }
  }
  *out = x;
  return HEXI_OK;
}

/* Value of column col of the data table at time t: linear between rows, held beyond the ends. */
static double table_at(const body_external *x, int col, double t) {
  return hexi_interp_linear(x->nrow, x->time, x->value + col, (size_t)x->ncol, t);
}

void body_external_at(const body_external *x, const body_kin *k, double t, body_load *out) {
  for (int f = 0; f < x->nforce; f++) {
    const int *col = x->col + 9 * f;
    int fb = x->body[3 * f + 1], pb = x->body[3 * f + 2];
    double F[3], P[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
      F[i] = table_at(x, col[i], t);
      if (col[3] >= 0) P[i] = table_at(x, col[3 + i], t);
      if (col[6] >= 0) T[i] = table_at(x, col[6 + i], t);
    }
    out[f].body = x->body[3 * f];
    hexi_m3_vec(out[f].force, k->body_R + 9 * fb, F);
    hexi_m3_vec(out[f].torque, k->body_R + 9 * fb, T);
    if (col[3] >= 0) {
      hexi_m3_vec(out[f].point, k->body_R + 9 * pb, P);
      hexi_v3_add(out[f].point, out[f].point, k->body_p + 3 * pb);
    } else {
      hexi_v3_copy(out[f].point, k->body_p + 3 * out[f].body);
    }
  }
}

void body_fixed_loads_at(const body_model *m, const body_kin *kin, const body_dyn *dyn, int n,
                         const body_fixed_load *load, body_load *out) {
  for (int i = 0; i < n; i++) {
    const body_fixed_load *l = &load[i];
    int b = l->body;
    const double *R = kin->body_R + 9 * b;
    body_load *o = &out[i];
    memset(o, 0, sizeof *o);
    o->body = b;
    hexi_m3_vec(o->point, R, l->point);
    hexi_v3_add(o->point, o->point, kin->body_p + 3 * b);
    if (l->point_mass) {
      double v[3], a[3];
      body_point_motion(dyn, kin, b, o->point, v, a);
      hexi_v3_sub(o->force, m->gravity, a);
      hexi_v3_scale(o->force, o->force, l->mass);
    } else if (l->in_ground) {
      hexi_v3_copy(o->force, l->force);
      hexi_v3_copy(o->torque, l->torque);
    } else {
      hexi_m3_vec(o->force, R, l->force);
      hexi_m3_vec(o->torque, R, l->torque);
    }
  }
}
