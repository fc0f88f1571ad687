/* The study runner: a cadin_study compiled against its model and run frame by frame,
 * inverse dynamics through the equations and (hexi run) the muscle recruitment
 * (solver.h, section "studies"; docs/study.md). */
#include "solver/solver.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void solver_study_destroy(solver_study *s) {
  if (!s) return;
  solver_model_destroy(s->model);
  free(s->time);
  free(s->q);
  free(s->qd);
  free(s->qdd);
  cadin_external_loads_free(s->external);
  free(s->external_map);
  free(s->load_body);
  free(s->load);
  solver_workspace_destroy(s->ws);
  solver_eq_destroy(s->eq);
  solver_eq_destroy(s->eq_net);
  solver_kin_destroy(s->kin);
  solver_dyn_destroy(s->dyn);
  solver_exo_destroy(s->exo);
  free(s->passive);
  free(s->exo_prescribed);
  free(s->attach_reaction);
  free(s->f_net);
  free(s->coord_net_col);
  free(s->tau);
  free(s->net_residual);
  free(s->net_compression);
  free(s->force);
  free(s->activation);
  free(s->status);
  free(s->method);
  free(s->fallback);
  free(s->iterations);
  free(s->objective);
  free(s->kkt);
  free(s->eq_residual);
  free(s->reaction);
  free(s->compression);
  free(s);
}

static void *zalloc(size_t n, size_t size) { return calloc(n + 1, size); }

static hexi_status oom(const solver_study *s, hexi_error *err) {
  return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", s->spec->source);
}

/* Model of the study (or the default), scaled to its subject, compiled. */
static hexi_status read_model(solver_study *s, const char *default_model, hexi_error *err) {
  const cadin_study *sp = s->spec;
  snprintf(s->model_path, sizeof s->model_path, "%s", sp->model[0] ? sp->model : default_model);
  cadin_osim_model *osim = NULL;
  hexi_status st = cadin_osim_read(s->model_path, &osim, err);
  if (!st && sp->has_subject) {
    solver_subject sub = {sp->height_m, sp->mass_kg, sp->fat_fraction, sp->female ? SOLVER_FEMALE : SOLVER_MALE};
    hexi_error e;
    hexi_error_clear(&e);
    if ((st = solver_scale_subject(osim, &sub, NULL, &s->scale, &e)))
      hexi_fail(err, st, "%s: subject: %s", sp->source, e.msg);
    s->scaled = !st;
  }
  if (!st && sp->exo) st = solver_exo_add(osim, sp->exo, err);
  if (!st) st = solver_model_compile(osim, &s->model, err);
  cadin_osim_free(osim);
  if (!st && sp->exo) st = solver_exo_create(s->model, sp->exo, sp->nattach, sp->attach, sp->source, &s->exo, err);
  if (st) return st;
  size_t nc = (size_t)s->model->ncoord;
  s->passive = zalloc(nc, sizeof *s->passive);
  s->exo_prescribed = zalloc(nc, sizeof *s->exo_prescribed);
  s->kin = solver_kin_create(s->model);
  s->dyn = solver_dyn_create(s->model);
  if (!s->passive || !s->exo_prescribed || !s->kin || !s->dyn) return oom(s, err);
  for (int k = 0; s->exo && k < s->exo->ncoord; k++) s->passive[s->exo->coord[k]] = 1;
  return HEXI_OK;
}

/* Default coordinates with the posture on top (q0), and which coordinates it fixes. */
static hexi_status posture(solver_study *s, double *q0, int *fixed, hexi_error *err) {
  const cadin_study *sp = s->spec;
  const solver_model *m = s->model;
  solver_model_default_q(m, q0);
  for (int i = 0; i < sp->nposture; i++) {
    const cadin_study_value *v = &sp->posture[i];
    int c = solver_model_coord(m, v->name);
    if (c < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: posture: model '%s' has no coordinate '%s' ('hexi model-info' lists them)",
                       sp->source, v->line, m->name, v->name);
    if (s->exo && s->exo->fitted[c])
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: posture: '%s' is an exoskeleton coordinate, set by the placement; lock "
                       "it with exoskeleton: rails: instead", sp->source, v->line, v->name);
    if (m->coord_coupler[c] >= 0)
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: posture: coordinate '%s' is set by a coupler from another coordinate; "
                       "give that one instead", sp->source, v->line, v->name);
    int rot = m->coord_motion[c] != CADIN_OSIM_TRANSLATIONAL;
    q0[c] = rot ? v->value_rad : v->value_m;
    fixed[c] = 1;
    const double *r = m->coord_range + 2 * c;
    double shown = rot ? 180.0 / HEXI_PI : 1.0;
    if (q0[c] < r[0] || q0[c] > r[1])
      hexi_warn("%s:%d: posture: %s = %.4g %s is outside its range %.4g .. %.4g %s in the model", sp->source, v->line,
                v->name, q0[c] * shown, rot ? "deg" : "m", r[0] * shown, r[1] * shown, rot ? "deg" : "m");
  }
  return HEXI_OK;
}

/* Value of column c of motion at time t: linear between rows, held beyond them. */
static double motion_at(const cadin_motion *mo, int c, double t) {
  return hexi_interp_linear(mo->nrow, mo->time, mo->value + c, (size_t)mo->ncol, t);
}

/* The prescribed exoskeleton motion: read, every column an exoskeleton coordinate (xcol[c] its
 * column, -1 for the others), rotational ones converted to rad; those coordinates prescribed. */
static hexi_status exo_motion(solver_study *s, cadin_motion **xm, int *xcol, hexi_error *err) {
  const cadin_study *sp = s->spec;
  const solver_model *m = s->model;
  int *all = zalloc((size_t)m->ncoord, sizeof *all);
  if (!all) return oom(s, err);
  for (int c = 0; c < m->ncoord; c++) all[c] = 1;
  hexi_status st = cadin_motion_read(sp->exo_motion, xm, err);
  if (!st) st = solver_motion_columns(m, *xm, all, xcol, err);
  free(all);
  if (st) return st;
  for (int k = 0; k < (*xm)->ncol; k++) {
    int c = solver_model_coord(m, (*xm)->col_name[k]);
    if (c < 0 || !s->passive[c])
      return hexi_fail(err, HEXI_EINPUT, "%s: column '%s' is not a coordinate of the exoskeleton %s (the exoskeleton "
                       "motion of %s:%d prescribes exoskeleton coordinates only)", sp->exo_motion, (*xm)->col_name[k],
                       sp->exo->source, sp->source, sp->exo_line);
    if (m->coord_locked[c])
      return hexi_fail(err, HEXI_EINPUT, "%s: column '%s' is a locked exoskeleton coordinate (a rail); remove the column "
                       "or the rail", sp->exo_motion, (*xm)->col_name[k]);
    s->exo_prescribed[c] = 1;
  }
  return HEXI_OK;
}

/* Place the exoskeleton on the human at coordinates q (in/out); keeps the worst misfit. */
static hexi_status place(solver_study *s, double *q, double t, hexi_error *err) {
  solver_exo_fit fit;
  hexi_error e;
  hexi_error_clear(&e);
  hexi_status st = solver_exo_place(s->exo, s->exo_prescribed, q, s->kin, &fit, &e);
  if (st) return hexi_fail(err, st, "%s: placing the exoskeleton at t = %g s: %s", s->spec->source, t, e.msg);
  double w = fit.max_translation_m + SOLVER_EXO_FIT_LENGTH_M * fit.max_rotation_rad;
  if (s->nplaced == 0 || w > s->fit_worst_weighted) {
    s->fit_worst_weighted = w;
    s->fit.worst_attach = fit.worst_attach;
  }
  s->fit.max_translation_m = fmax(s->fit.max_translation_m, fit.max_translation_m);
  s->fit.max_rotation_rad = fmax(s->fit.max_rotation_rad, fit.max_rotation_rad);
  if (fit.iterations > s->fit.iterations) s->fit.iterations = fit.iterations;
  s->nplaced++;
  return HEXI_OK;
}

/* The motion mo with the exoskeleton's coordinates as extra columns, fitted at every raw row
 * (prescribed ones from xm); col (ncoord) maps the coordinates to the new motion's columns. */
static hexi_status exo_columns(solver_study *s, const cadin_motion *mo, const double *q0, const cadin_motion *xm,
                               const int *xcol, int *col, cadin_motion **out, hexi_error *err) {
  const solver_model *m = s->model;
  const solver_exo *x = s->exo;
  size_t nrow = (size_t)mo->nrow, nc_old = (size_t)mo->ncol, nc = nc_old + (size_t)x->ncoord;
  cadin_motion *e = calloc(1, sizeof *e);
  double *q = zalloc((size_t)m->ncoord, sizeof *q);
  if (!e || !q || !(e->col_name = calloc(nc, sizeof *e->col_name)) || !(e->time = zalloc(nrow, sizeof *e->time)) ||
      !(e->value = zalloc(nrow * nc, sizeof *e->value))) {
    cadin_motion_free(e);
    free(q);
    return oom(s, err);
  }
  snprintf(e->source, sizeof e->source, "%s", mo->source);
  e->version = mo->version;
  e->nrow = mo->nrow;
  e->ncol = (int)nc;
  memcpy(e->time, mo->time, nrow * sizeof *e->time);
  int ok = 1;
  for (size_t k = 0; k < nc; k++)
    ok &= (e->col_name[k] = strdup(k < nc_old ? mo->col_name[k] : m->coord_name[x->coord[k - nc_old]])) != NULL;
  hexi_status st = ok ? HEXI_OK : oom(s, err);
  memcpy(q, q0, (size_t)m->ncoord * sizeof *q);
  for (size_t i = 0; i < nrow && !st; i++) {
    for (int c = 0; c < m->ncoord; c++) {
      if (col[c] >= 0 && !s->passive[c]) q[c] = mo->value[i * nc_old + (size_t)col[c]];
      if (xm && xcol[c] >= 0) q[c] = motion_at(xm, xcol[c], mo->time[i]);
    }
    if ((st = place(s, q, mo->time[i], err))) break;
    memcpy(e->value + i * nc, mo->value + i * nc_old, nc_old * sizeof *e->value);
    for (int k = 0; k < x->ncoord; k++) e->value[i * nc + nc_old + (size_t)k] = q[x->coord[k]];
  }
  for (int k = 0; k < x->ncoord; k++) col[x->coord[k]] = (int)nc_old + k;
  free(q);
  if (st) cadin_motion_free(e);
  else *out = e;
  return st;
}

/* Frames: one static frame, or the motion's rows in [from, to] filtered and differentiated;
 * with an exoskeleton, placed on the human first (see solver.h). q0 (in/out) and fixed come
 * from the posture. */
static hexi_status frames(solver_study *s, double *q0, const int *fixed, hexi_error *err) {
  const cadin_study *sp = s->spec;
  const solver_model *m = s->model;
  size_t nc = (size_t)m->ncoord;
  cadin_motion *mo = NULL, *xm = NULL;
  cadin_motion_frames fr;
  memset(&fr, 0, sizeof fr);
  int *col = zalloc(nc, sizeof *col), *xcol = zalloc(nc, sizeof *xcol), *need = zalloc(nc, sizeof *need);
  double *times = NULL;
  hexi_status st = col && xcol && need ? HEXI_OK : oom(s, err);
  if (!st && s->exo && sp->exo_motion[0]) st = exo_motion(s, &xm, xcol, err);
  if (!st && !sp->motion[0]) {
    s->nframe = 1;
    s->static_posture = 1;
    for (size_t c = 0; xm && c < nc; c++)
      if (xcol[c] >= 0) q0[c] = motion_at(xm, xcol[c], 0.0);
    if (s->exo) st = place(s, q0, 0.0, err);
    s->time = zalloc(1, sizeof *s->time);
    s->q = zalloc(nc, sizeof *s->q);
    s->qd = zalloc(nc, sizeof *s->qd);
    s->qdd = zalloc(nc, sizeof *s->qdd);
    if (!st && (!s->time || !s->q || !s->qd || !s->qdd)) st = oom(s, err);
    if (!st) memcpy(s->q, q0, nc * sizeof *s->q);
    goto done;
  }
  for (size_t c = 0; !st && c < nc; c++) need[c] = fixed[c] || s->passive[c];
  if (!st) st = cadin_motion_read(sp->motion, &mo, err);
  if (!st) st = solver_motion_columns(m, mo, need, col, err);
  if (!st && s->exo) {
    cadin_motion *with_exo = NULL;
    if (!(st = exo_columns(s, mo, q0, xm, xcol, col, &with_exo, err))) {
      cadin_motion_free(mo);
      mo = with_exo;
    }
  }
  if (!st && !(times = zalloc((size_t)mo->nrow, sizeof *times))) st = oom(s, err);
  int n = 0;
  if (!st) {
    for (size_t c = 0; c < nc; c++)
      if (fixed[c] && col[c] >= 0)
        hexi_warn("%s: posture gives '%s' but the motion %s has a column for it; the motion's values are used",
                  sp->source, m->coord_name[c], sp->motion);
    for (int i = 0; i < mo->nrow; i++)
      if (mo->time[i] >= sp->t_from && mo->time[i] <= sp->t_to) times[n++] = mo->time[i];
    if (n == 0)
      st = hexi_fail(err, HEXI_EINPUT, "%s:%d: motion: no rows between from %g s and to %g s (%s runs %g .. %g s)",
                     sp->source, sp->motion_line, sp->t_from, sp->t_to, sp->motion, mo->time[0], mo->time[mo->nrow - 1]);
  }
  if (!st) st = cadin_motion_frames_make(mo, times, n, sp->lowpass_hz, &fr, err);
  if (!st) {
    solver_motion_warn_ranges(m, &fr, col, sp->motion);
    s->nframe = n;
    s->lowpass_hz = fr.lowpass_hz;
    s->time = zalloc((size_t)n, sizeof *s->time);
    s->q = zalloc((size_t)n * nc, sizeof *s->q);
    s->qd = zalloc((size_t)n * nc, sizeof *s->qd);
    s->qdd = zalloc((size_t)n * nc, sizeof *s->qdd);
    if (!s->time || !s->q || !s->qd || !s->qdd) st = oom(s, err);
  }
  for (int f = 0; !st && f < n; f++) {
    s->time[f] = fr.time[f];
    for (size_t c = 0; c < nc; c++) {
      size_t at = (size_t)f * (size_t)fr.ncol + (size_t)col[c], k = (size_t)f * nc + c;
      s->q[k] = col[c] >= 0 ? fr.q[at] : q0[c];
      s->qd[k] = col[c] >= 0 ? fr.qd[at] : 0.0;
      s->qdd[k] = col[c] >= 0 ? fr.qdd[at] : 0.0;
    }
  }
done:
  cadin_motion_frames_free(&fr);
  cadin_motion_free(mo);
  cadin_motion_free(xm);
  free(times);
  free(col);
  free(xcol);
  free(need);
  return st;
}

/* External forces and study loads, mapped to bodies. */
static hexi_status loads(solver_study *s, hexi_error *err) {
  const cadin_study *sp = s->spec;
  hexi_status st = HEXI_OK;
  if (sp->external_loads[0]) {
    if ((st = cadin_external_loads_read(sp->external_loads, &s->external, err))) return st;
    if (!(s->external_map = zalloc(3 * (size_t)s->external->nforce, sizeof *s->external_map))) return oom(s, err);
    if ((st = solver_loads_map(s->model, s->external, s->external_map, err))) return st;
  }
  int next = s->external ? s->external->nforce : 0;
  s->nload = next + sp->nload + (s->exo ? s->exo->nload : 0);
  s->load_body = zalloc((size_t)sp->nload, sizeof *s->load_body);
  s->load = zalloc((size_t)s->nload, sizeof *s->load);
  if (!s->load_body || !s->load) return oom(s, err);
  return solver_study_loads_map(s->model, sp, s->load_body, err);
}

/* The equations: net forces always, recruitment for a run. */
static hexi_status equations(solver_study *s, hexi_error *err) {
  const cadin_study *sp = s->spec;
  const solver_model *m = s->model;
  solver_eq_options opt = solver_eq_options_default();
  opt.net_forces = 1;
  opt.passive = s->passive;
  if (s->exo) {
    opt.nextra = s->exo->nextra;
    opt.extra = s->exo->extra;
  }
  if (!(s->eq_net = solver_eq_create(m, &opt, err))) return err->status ? err->status : HEXI_ECOMPUTE;
  s->coord_net_col = zalloc((size_t)m->ncoord, sizeof *s->coord_net_col);
  s->f_net = zalloc((size_t)s->eq_net->prob->n, sizeof *s->f_net);
  if (!s->coord_net_col || !s->f_net) return oom(s, err);
  for (int c = 0; c < m->ncoord; c++) s->coord_net_col[c] = -1;
  for (int i = s->eq_net->col_actuator; i < s->eq_net->col_actuator + s->eq_net->nactuator; i++)
    s->coord_net_col[s->eq_net->col_ref[i]] = i;
  if (s->mode != SOLVER_STUDY_RUN) return HEXI_OK;
  opt.net_forces = 0;
  opt.actuator_strength = sp->actuator_strength;
  opt.residual_force = sp->residual_force;
  opt.residual_moment = sp->residual_moment;
  if (sp->residual_body[0] && (opt.residual_body = solver_model_body(m, sp->residual_body)) <= SOLVER_GROUND)
    return hexi_fail(err, HEXI_EINPUT, "%s:%d: recruitment: residuals body '%s' is not a body of model '%s'", sp->source,
                     sp->recruitment_line, sp->residual_body, m->name);
  hexi_error e;
  hexi_error_clear(&e);
  s->options = solver_options_default();
  if (solver_method_parse(sp->solver, &s->options.method, &e))
    return hexi_fail(err, HEXI_EINPUT, "%s:%d: recruitment: %s", sp->source, sp->recruitment_line, e.msg);
  if (!(s->eq = solver_eq_create(m, &opt, err))) return err->status ? err->status : HEXI_ECOMPUTE;
  if (solver_criterion_parse(sp->criterion, &s->eq->prob->criterion, &e))
    return hexi_fail(err, HEXI_EINPUT, "%s:%d: recruitment: %s", sp->source,
                     sp->criterion_line ? sp->criterion_line : sp->recruitment_line, e.msg);
  if (!(s->ws = solver_workspace_create(s->eq->prob, err))) return err->status ? err->status : HEXI_ECOMPUTE;
  s->n = s->eq->prob->n;
  return HEXI_OK;
}

/* Arrays of the results. */
static hexi_status results(solver_study *s, hexi_error *err) {
  size_t nf = (size_t)s->nframe, nc = (size_t)s->model->ncoord, nj = (size_t)s->model->njoint, n = (size_t)s->n;
  s->tau = zalloc(nf * nc, sizeof *s->tau);
  s->net_residual = zalloc(nf, sizeof *s->net_residual);
  s->net_compression = zalloc(nf * nj, sizeof *s->net_compression);
  if (!s->tau || !s->net_residual || !s->net_compression) return oom(s, err);
  s->worst_eq_frame = -1;
  if (s->mode != SOLVER_STUDY_RUN) return HEXI_OK;
  s->force = zalloc(nf * n, sizeof *s->force);
  s->activation = zalloc(nf * n, sizeof *s->activation);
  s->status = zalloc(nf, sizeof *s->status);
  s->method = zalloc(nf, sizeof *s->method);
  s->fallback = zalloc(nf, sizeof *s->fallback);
  s->iterations = zalloc(nf, sizeof *s->iterations);
  s->objective = zalloc(nf, sizeof *s->objective);
  s->kkt = zalloc(3 * nf, sizeof *s->kkt);
  s->eq_residual = zalloc(nf, sizeof *s->eq_residual);
  s->reaction = zalloc(6 * nf * nj, sizeof *s->reaction);
  s->compression = zalloc(nf * nj, sizeof *s->compression);
  s->attach_reaction = zalloc(6 * nf * (size_t)(s->exo ? s->exo->nattach : 0), sizeof *s->attach_reaction);
  if (!s->attach_reaction || !s->force || !s->activation || !s->status || !s->method || !s->fallback || !s->iterations || !s->objective ||
      !s->kkt || !s->eq_residual || !s->reaction || !s->compression)
    return oom(s, err);
  return HEXI_OK;
}

hexi_status solver_study_create(const cadin_study *spec, solver_study_mode mode, const char *default_model,
                                solver_study **out, hexi_error *err) {
  *out = NULL;
  solver_study *s = calloc(1, sizeof *s);
  if (!s) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", spec->source);
  s->spec = spec;
  s->mode = mode;
  double *q0 = NULL;
  int *fixed = NULL;
  hexi_status st = read_model(s, default_model, err);
  if (!st) {
    q0 = zalloc((size_t)s->model->ncoord, sizeof *q0);
    fixed = zalloc((size_t)s->model->ncoord, sizeof *fixed);
    st = q0 && fixed ? posture(s, q0, fixed, err) : oom(s, err);
  }
  if (!st) st = frames(s, q0, fixed, err);
  if (!st) st = loads(s, err);
  if (!st) st = equations(s, err);
  if (!st) st = results(s, err);
  free(q0);
  free(fixed);
  if (st) solver_study_destroy(s);
  else *out = s;
  return st;
}

/* Position of coordinate c among the mobilities of joint j in eq, -1 when not mobile. */
static int mobile_index(const solver_eq *eq, int j, int c) {
  for (int i = 0; i < eq->joint_nmobile[j]; i++)
    if (eq->joint_mobile[6 * j + i] == c) return i;
  return -1;
}

static void add_wrench(double W[6], double s, const double *V) {
  for (int e = 0; e < 6; e++) W[e] += s * V[e];
}

/* The load joint j transmits from its parent to its child in solution f of eq (force N,
 * moment N·m about the child-frame origin, ground axes): its reactions plus the generalized
 * forces of its coordinates' columns and of the couplers acting on them. */
static void joint_transmitted(const solver_eq *eq, const solver_kin *kin, const double *f, int j, double W[6]) {
  const solver_model *m = eq->model;
  solver_eq_joint_reaction(eq, f, j, W, W + 3);
  const double *dual = eq->joint_dual + 36 * j;
  for (int i = eq->col_actuator; i < eq->col_actuator + eq->nactuator; i++) {
    int c = eq->col_ref[i], k = m->coord_joint[c] == j ? mobile_index(eq, j, c) : -1;
    if (k >= 0) add_wrench(W, f[i] * eq->col_sign[i], dual + 6 * k);
  }
  for (int i = eq->col_coupler; i < eq->col_coupler + m->ncoupler; i++) {
    int cp = eq->col_ref[i], dep = m->coupler_dep[cp], ind = m->coupler_indep[cp];
    int kd = m->coord_joint[dep] == j ? mobile_index(eq, j, dep) : -1;
    int ki = m->coord_joint[ind] == j ? mobile_index(eq, j, ind) : -1;
    if (kd >= 0) add_wrench(W, f[i], dual + 6 * kd);
    if (ki >= 0) add_wrench(W, -f[i] * kin->coupler_rate[cp], dual + 6 * ki);
  }
}

/* Generalized force of coordinate c from its joint's transmitted load W: the sum over the
 * joint's axes it drives of rate x (axis . moment) for rotations, (axis . force) for
 * translations — the tree inverse dynamics' projection (docs/inverse-dynamics.md). */
static double project(const solver_model *m, const solver_kin *kin, int c, const double W[6]) {
  int j = m->coord_joint[c];
  double tau = 0.0;
  for (int a = 0; a < 6; a++)
    if (m->joint_axis_coord[6 * j + a] == c)
      tau += kin->joint_rate[6 * j + a] * hexi_v3_dot(kin->joint_axis_g + 18 * j + 3 * a, a < 3 ? W + 3 : W);
  return tau;
}

/* Inverse dynamics of frame f through eq_net (filled): net forces, residual, compressions. */
static hexi_status net_frame(solver_study *s, int f, hexi_error *err) {
  const solver_model *m = s->model;
  double *tau = s->tau + (size_t)f * (size_t)m->ncoord, residual = 0.0;
  hexi_status st = solver_eq_net_forces(s->eq_net, s->f_net, tau, &residual, err);
  if (st) return st;
  s->net_residual[f] = residual;
  s->worst_net_residual = fmax(s->worst_net_residual, residual);
  static const double tibia_axis[3] = SOLVER_TIBIA_AXIS;
  for (int c = 0; c < m->ncoord; c++) {
    if (s->coord_net_col[c] >= 0) continue;
    double W[6];
    joint_transmitted(s->eq_net, s->kin, s->f_net, m->coord_joint[c], W);
    tau[c] = project(m, s->kin, c, W);
  }
  for (int j = 0; j < m->njoint; j++) {
    int tib = solver_joint_tibia(m, j);
    double W[6];
    if (tib >= 0) joint_transmitted(s->eq_net, s->kin, s->f_net, j, W);
    s->net_compression[(size_t)f * (size_t)m->njoint + (size_t)j] =
        tib >= 0 ? solver_axial_compression(s->kin, W, tib, tibia_axis) : NAN;
  }
  return HEXI_OK;
}

/* Recruitment of frame f through eq (filled), by the solver's frame policy
 * (solver_solve_frame: fast, then the phase-1 LP or Ipopt; the Ipopt frames counted). */
static hexi_status recruit_frame(solver_study *s, int f, hexi_error *err) {
  const solver_model *m = s->model;
  solver_result res;
  int fell_back = 0;
  hexi_status st = solver_solve_frame(s->eq->prob, &s->options, s->ws, &res, &fell_back, err);
  if (st) return st;
  s->fallback[f] = fell_back;
  s->nfallback += fell_back;
  size_t n = (size_t)s->n, nj = (size_t)m->njoint;
  memcpy(s->force + (size_t)f * n, res.f, n * sizeof *res.f);
  memcpy(s->activation + (size_t)f * n, res.activation, n * sizeof *res.activation);
  s->status[f] = res.status;
  s->method[f] = res.method;
  s->iterations[f] = res.iterations;
  s->objective[f] = res.objective;
  s->kkt[3 * f] = res.kkt_primal;
  s->kkt[3 * f + 1] = res.kkt_stationarity;
  s->kkt[3 * f + 2] = res.kkt_complementarity;
  s->nnot_optimal += res.status != SOLVER_OPTIMAL;
  s->eq_residual[f] = solver_eq_residual(s->eq, res.f);
  if (s->worst_eq_frame < 0 || s->eq_residual[f] > s->worst_eq_residual) {
    s->worst_eq_residual = s->eq_residual[f];
    s->worst_eq_frame = f;
  }
  static const double tibia_axis[3] = SOLVER_TIBIA_AXIS;
  for (size_t j = 0; j < nj; j++) {
    double *r = s->reaction + 6 * ((size_t)f * nj + j);
    solver_eq_joint_reaction(s->eq, res.f, (int)j, r, r + 3);
    int tib = solver_joint_tibia(m, (int)j);
    s->compression[(size_t)f * nj + j] = tib >= 0 ? solver_axial_compression(s->kin, r, tib, tibia_axis) : NAN;
  }
  for (int k = 0; s->exo && k < s->exo->nattach; k++) {
    double *r = s->attach_reaction + 6 * ((size_t)f * (size_t)s->exo->nattach + (size_t)k);
    solver_exo_reaction(s->exo, s->eq, res.f, 0, k, r, r + 3);
  }
  return HEXI_OK;
}

hexi_status solver_study_run(solver_study *s, hexi_error *err) {
  const solver_model *m = s->model;
  size_t nc = (size_t)m->ncoord;
  int next = s->external ? s->external->nforce : 0;
  hexi_progress prog;
  int show = s->mode == SOLVER_STUDY_RUN;
  if (show) hexi_progress_begin(&prog, "recruiting frames", s->nframe);
  hexi_status st = HEXI_OK;
  s->nfallback = s->nnot_optimal = 0;
  s->worst_net_residual = s->worst_eq_residual = 0.0;
  s->worst_eq_frame = -1;
  for (int f = 0; f < s->nframe && !st; f++) {
    if (show) hexi_progress_update(&prog, f);
    const double *q = s->q + (size_t)f * nc, *qd = s->qd + (size_t)f * nc, *qdd = s->qdd + (size_t)f * nc;
    if ((st = solver_kinematics(m, q, s->kin, err)) || (st = solver_dynamics(m, s->kin, qd, qdd, s->dyn, err))) break;
    if (next) solver_loads_at(m, s->kin, s->external, s->external_map, s->time[f], s->load);
    solver_study_loads(m, s->kin, s->dyn, s->spec->nload, s->spec->load, s->load_body, s->load + next);
    if (s->exo) solver_exo_cable_loads(s->exo, s->kin, s->time[f], s->load + next + s->spec->nload);
    solver_eq_fill(s->eq_net, s->kin, s->dyn, s->nload, s->load);
    if (s->exo) solver_exo_fill(s->exo, s->eq_net, s->kin, s->dyn, 0);
    if ((st = net_frame(s, f, err))) break;
    if (s->mode != SOLVER_STUDY_RUN) continue;
    solver_eq_fill(s->eq, s->kin, s->dyn, s->nload, s->load);
    if (s->exo) solver_exo_fill(s->exo, s->eq, s->kin, s->dyn, 0);
    st = recruit_frame(s, f, err);
  }
  if (show) hexi_progress_end(&prog);
  return st;
}
