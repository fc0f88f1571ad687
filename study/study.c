/* The study: a cadin_study compiled against its model once (study_create) and run frame by
 * frame (study_run): inverse dynamics through the equations and, for a run, the muscle
 * recruitment (study.h; docs/study.md). */
#include "study/study_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One worker's time-frame data: created with the study, reused frame after frame. */
struct study_worker {
  body_kin *kin;
  body_dyn *dyn;
  body_eq *eq_net;              /* net_forces = 1 */
  body_eq *eq;                  /* recruitment (STUDY_RUN), else NULL */
  solver_problem *prob;         /* eq's numbers as the solver takes them (RUN) */
  solver_workspace *ws;         /* for prob */
  body_exo_data *placement;     /* NULL without an exoskeleton */
  body_load *load;              /* this frame's known loads (nload) */
  double *f_net;                /* net-force solution of the frame (eq_net->n) */
  int *coord_net_col;           /* column of eq_net holding each coordinate's net force, -1 when none (ncoord) */
  int warnings_start;           /* the equations' degenerate-frame count when the run began */
  contact_data *contact;        /* contact state of the frame, NULL without contact elements */
  study_links links;            /* dummy-segment / ideal-assistance links */
  double *arm;                  /* moment arms of every muscle about one coordinate (nmuscle) */
};

static void worker_destroy(study_worker *w) {
  if (!w) return;
  body_kin_destroy(w->kin);
  body_dyn_destroy(w->dyn);
  body_eq_destroy(w->eq_net);
  body_eq_destroy(w->eq);
  solver_problem_destroy(w->prob);
  solver_workspace_destroy(w->ws);
  body_exo_data_destroy(w->placement);
  contact_data_destroy(w->contact);
  study_links_free(&w->links);
}

void study_destroy(study *s) {
  if (!s) return;
  worker_destroy(s->worker);
  body_exo_destroy(s->exo);
  contact_model_destroy(s->contact);
  body_external_destroy(s->external);
  body_model_destroy(s->model);
  hexi_arena_destroy(s->arena);
}

/* count x size zeroed bytes from the study's arena (its failure is checked once per stage). */
static void *alloc(study *s, size_t count, size_t size) { return hexi_arena_alloc(s->arena, count, size); }

static hexi_status oom(const study *s, hexi_error *err) {
  return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", s->in.source);
}

/* "FILE:LINE" of a place in the study file, or "FILE" for a study built without one (line 0:
 * hexi id --motion), into buf. */
typedef struct where_buf {
  char text[4200];
} where_buf;

static const char *where(const cadin_study *sp, int line, where_buf *w) {
  if (line > 0) snprintf(w->text, sizeof w->text, "%s:%d", sp->source, line);
  else snprintf(w->text, sizeof w->text, "%s", sp->source);
  return w->text;
}

/* ------------------------------------------------------------ what the study was made from */

static void inputs(study *s, const cadin_study *sp, const char *default_model) {
  study_inputs *in = &s->in;
  snprintf(in->name, sizeof in->name, "%s", sp->name);
  snprintf(in->source, sizeof in->source, "%s", sp->source);
  snprintf(in->model_path, sizeof in->model_path, "%s", sp->model[0] ? sp->model : default_model);
  snprintf(in->motion, sizeof in->motion, "%s", sp->motion);
  snprintf(in->external_loads, sizeof in->external_loads, "%s", sp->external_loads);
  in->has_subject = sp->has_subject;
  in->height_m = sp->height_m;
  in->mass_kg = sp->mass_kg;
  in->female = sp->female;
  snprintf(in->exo_file, sizeof in->exo_file, "%s", sp->exo_file);
  if (sp->exo) snprintf(in->exo_name, sizeof in->exo_name, "%s", sp->exo->name);
  in->exo_prescribed = s->variant.placement == CADIN_EXO_PRESCRIBED;
  snprintf(in->exo_motion, sizeof in->exo_motion, "%s", sp->exo_motion);
  /* the defaults of what the study leaves unset: applied here, once */
  snprintf(in->solver, sizeof in->solver, "%s", sp->solver[0] ? sp->solver : STUDY_DEFAULT_SOLVER);
  snprintf(in->criterion, sizeof in->criterion, "%s", sp->criterion[0] ? sp->criterion : STUDY_DEFAULT_CRITERION);
  in->actuator_strength = isnan(sp->actuator_strength) ? BODY_ACTUATOR_STRENGTH : sp->actuator_strength;
  in->residual_force = isnan(sp->residual_force) ? BODY_RESIDUAL_FORCE : sp->residual_force;
  in->residual_moment = isnan(sp->residual_moment) ? BODY_RESIDUAL_MOMENT : sp->residual_moment;
  in->allow_unbalanced = sp->allow_unbalanced;
}

/* ------------------------------------------------------------ the model */

/* Model of the study (or the default), scaled to its subject, with the exoskeleton, compiled. */
static hexi_status read_model(study *s, const cadin_study *sp, hexi_error *err) {
  body_subject sub = {sp->height_m, sp->mass_kg, sp->fat_fraction, sp->female ? BODY_FEMALE : BODY_MALE};
  /* ideal assistance: the exoskeleton without mass, so that its links hand the cables' pull to the human */
  cadin_exo massless;
  cadin_exo_segment *seg = NULL;
  const cadin_exo *exo = sp->exo;
  if (exo && s->variant.ideal) {
    massless = *exo;
    if (!(seg = malloc(((size_t)exo->nsegment + 1) * sizeof *seg))) return oom(s, err);
    memcpy(seg, exo->segment, (size_t)exo->nsegment * sizeof *seg);
    for (int k = 0; k < exo->nsegment; k++) {
      seg[k].mass = 0.0;
      memset(seg[k].inertia, 0, sizeof seg[k].inertia);
    }
    massless.segment = seg;
    exo = &massless;
  }
  body_model_recipe recipe = {s->in.model_path, sp->has_subject ? &sub : NULL, NULL, exo, sp->source};
  body_model_built built = {0, 0, &s->scale};
  hexi_status st = body_model_build(&recipe, &s->model, &built, err);
  free(seg);
  s->scaled = built.scaled;
  if (!st && sp->exo) st = body_exo_create(s->model, sp->exo, sp->nattach, sp->attach, sp->source, &s->exo, err);
  if (st) return st;
  size_t nc = (size_t)s->model->ncoord;
  s->passive = alloc(s, nc, sizeof *s->passive);
  s->exo_prescribed = alloc(s, nc, sizeof *s->exo_prescribed);
  s->joint_tibia = alloc(s, (size_t)s->model->njoint, sizeof *s->joint_tibia);
  s->is_exo_body = alloc(s, (size_t)s->model->nbody, sizeof *s->is_exo_body);
  if (hexi_arena_failed(s->arena)) return oom(s, err);
  for (int k = 0; s->exo && k < s->exo->ncoord; k++) s->passive[s->exo->coord[k]] = 1;
  for (int k = 0; s->exo && k < s->exo->nsegment; k++) s->is_exo_body[s->exo->segment_body[k]] = 1;
  double mass = 0.0;
  for (int b = 1; b < s->model->nbody; b++) mass += s->is_exo_body[b] ? 0.0 : s->model->body_mass[b];
  /* the human's feet: OpenSim's foot bodies, and every human body a ground zone stands on */
  s->is_foot_body = alloc(s, (size_t)s->model->nbody, sizeof *s->is_foot_body);
  if (!s->is_foot_body) return oom(s, err);
  for (int b = 1; b < s->model->nbody; b++) {
    const char *n = s->model->body_name[b];
    s->is_foot_body[b] = !s->is_exo_body[b] && (!strncmp(n, "calcn", 5) || !strncmp(n, "toes", 4) || !strncmp(n, "talus", 5));
  }
  for (int i = 0; i < sp->nground; i++) {
    int b = body_model_body(s->model, sp->ground[i].body);
    if (b > BODY_GROUND && !s->is_exo_body[b]) s->is_foot_body[b] = 1;
  }
  s->body_weight_n = mass * hexi_v3_norm(s->model->gravity);
  for (int j = 0; j < s->model->njoint; j++) s->joint_tibia[j] = body_joint_tibia(s->model, j);
  return HEXI_OK;
}

/* Default coordinates with the posture on top (q0), and which coordinates it fixes. */
static hexi_status posture(study *s, const cadin_study *sp, double *q0, int *fixed, hexi_error *err) {
  const body_model *m = s->model;
  where_buf wb;
  body_model_default_q(m, q0);
  for (int i = 0; i < sp->nposture; i++) {
    const cadin_study_value *v = &sp->posture[i];
    int c = body_model_coord(m, v->name);
    if (c < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: posture: model '%s' has no coordinate '%s' ('hexi model-info' lists them)", where(sp, v->line, &wb), m->name, v->name);
    if (s->exo && s->exo->fitted[c])
      return hexi_fail(err, HEXI_EINPUT, "%s: posture: '%s' is an exoskeleton coordinate, set by the placement; lock "
                       "it with exoskeleton: rails: instead", where(sp, v->line, &wb), v->name);
    if (m->coord_coupler[c] >= 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: posture: coordinate '%s' is set by a coupler from another coordinate; "
                       "give that one instead", where(sp, v->line, &wb), v->name);
    int rot = m->coord_motion[c] != BODY_TRANSLATIONAL;
    q0[c] = rot ? v->value_rad : v->value_m;
    fixed[c] = 1;
    const double *r = m->coord_range + 2 * c;
    double shown = rot ? 1.0 / HEXI_DEG : 1.0;
    if (q0[c] < r[0] || q0[c] > r[1])
      hexi_warn("%s: posture: %s = %.4g %s is outside its range %.4g .. %.4g %s in the model", where(sp, v->line, &wb),
                v->name, q0[c] * shown, rot ? "deg" : "m", r[0] * shown, r[1] * shown, rot ? "deg" : "m");
  }
  return HEXI_OK;
}

/* ------------------------------------------------------------ the frames */

/* The posture and the rail values of a static case on top of q. */
static hexi_status case_values(study *s, const cadin_study *sp, const cadin_study_case *k, double *q, hexi_error *err) {
  const body_model *m = s->model;
  where_buf wb;
  for (int i = 0; i < k->nposture + k->nrail; i++) {
    int rail = i >= k->nposture;
    const cadin_study_value *v = rail ? &k->rail[i - k->nposture] : &k->posture[i];
    int c = body_model_coord(m, v->name);
    if (c < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: case '%s': %s '%s' is not a coordinate of model '%s'%s",
                       where(sp, v->line, &wb), k->name, rail ? "rail" : "posture", v->name, m->name,
                       rail ? " with its exoskeleton (a rail is a locked joint of the exoskeleton file)" : "");
    if (rail && !(s->passive[c] && m->coord_locked[c]))
      return hexi_fail(err, HEXI_EINPUT, "%s: case '%s': '%s' is not a locked joint of the exoskeleton; rails set locked "
                       "(adjustment) joints only", where(sp, v->line, &wb), k->name, v->name);
    if (!rail && ((s->exo && s->exo->fitted[c]) || m->coord_coupler[c] >= 0))
      return hexi_fail(err, HEXI_EINPUT, "%s: case '%s': posture '%s' is set by the placement or a coupler; give an "
                       "independent human coordinate", where(sp, v->line, &wb), k->name, v->name);
    q[c] = m->coord_motion[c] != BODY_TRANSLATIONAL ? v->value_rad : v->value_m;
  }
  return HEXI_OK;
}

/* Value of column c of motion at time t: linear between rows, held beyond them. */
static double motion_at(const cadin_motion *mo, int c, double t) {
  return hexi_interp_linear(mo->nrow, mo->time, mo->value + c, (size_t)mo->ncol, t);
}

/* The prescribed exoskeleton motion: read, every column an exoskeleton coordinate (xcol[c] its
 * column, -1 for the others), rotational ones converted to rad; those coordinates prescribed. */
static hexi_status exo_motion(study *s, const cadin_study *sp, cadin_motion **xm, int *xcol, hexi_error *err) {
  const body_model *m = s->model;
  where_buf wb;
  int *all = calloc((size_t)m->ncoord + 1, sizeof *all);
  if (!all) return oom(s, err);
  for (int c = 0; c < m->ncoord; c++) all[c] = 1;
  hexi_status st = cadin_motion_read(sp->exo_motion, xm, err);
  if (!st) st = body_motion_columns(m, *xm, all, xcol, err);
  free(all);
  if (st) return st;
  /* a file of every coordinate (hexi's coordinates.mot) is fine: the human's columns come from the
   * study's motion, and rail columns must hold the rail's value */
  int nhuman = 0;
  for (int k = 0; k < (*xm)->ncol; k++) {
    int c = body_model_coord(m, (*xm)->col_name[k]);
    if (c < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: column '%s' is not a coordinate of the model or of the exoskeleton %s (the "
                       "exoskeleton motion of %s prescribes exoskeleton coordinates)", sp->exo_motion,
                       (*xm)->col_name[k], sp->exo->source, where(sp, sp->exo_line, &wb));
    if (!s->passive[c]) {
      nhuman++;
      continue;
    }
    if (m->coord_locked[c]) {
      double v = m->coord_default[c];
      for (int i = 0; i < (*xm)->nrow; i++) {
        double x = (*xm)->value[(size_t)i * (size_t)(*xm)->ncol + (size_t)k];
        if (!(fabs(x - v) <= 1e-9 * fmax(1.0, fabs(v))))
          return hexi_fail(err, HEXI_EINPUT, "%s: column '%s' is a locked exoskeleton coordinate (a rail at %.9g) but "
                           "moves to %.9g at t = %g s; remove the column or the rail", sp->exo_motion,
                           (*xm)->col_name[k], v, x, (*xm)->time[i]);
      }
      continue;
    }
    s->exo_prescribed[c] = 1;
  }
  for (int c = 0; c < m->ncoord; c++)
    if (!s->exo_prescribed[c]) xcol[c] = -1;
  if (nhuman)
    hexi_note("%s: %d columns of human coordinates skipped: the exoskeleton's motion prescribes its own coordinates; "
              "the human's come from the study", sp->exo_motion, nhuman);
  return HEXI_OK;
}

/* The motion mo with the prescribed exoskeleton coordinates (columns xcol of xm) as extra
 * columns at mo's rows (linear in time, held beyond xm's ends), so that they are filtered and
 * differentiated with the human's; col (ncoord) maps them to the new motion's columns. */
static hexi_status with_exo_columns(study *s, const cadin_motion *mo, const cadin_motion *xm, const int *xcol, int *col,
                                    cadin_motion **out, hexi_error *err) {
  const body_model *m = s->model;
  size_t nrow = (size_t)mo->nrow, nc_old = (size_t)mo->ncol, nc = nc_old;
  for (int c = 0; c < m->ncoord; c++) nc += xcol[c] >= 0;
  cadin_motion *e = calloc(1, sizeof *e);
  if (!e || !(e->col_name = calloc(nc, sizeof *e->col_name)) || !(e->time = calloc(nrow, sizeof *e->time)) ||
      !(e->value = calloc(nrow * nc, sizeof *e->value))) {
    cadin_motion_free(e);
    return oom(s, err);
  }
  snprintf(e->source, sizeof e->source, "%s", mo->source);
  e->version = mo->version;
  e->nrow = mo->nrow;
  e->ncol = (int)nc;
  memcpy(e->time, mo->time, nrow * sizeof *e->time);
  int ok = 1;
  for (size_t k = 0; k < nc_old; k++) ok &= (e->col_name[k] = strdup(mo->col_name[k])) != NULL;
  for (size_t i = 0; i < nrow; i++) memcpy(e->value + i * nc, mo->value + i * nc_old, nc_old * sizeof *e->value);
  size_t k = nc_old;
  for (int c = 0; c < m->ncoord && ok; c++) {
    if (xcol[c] < 0) continue;
    ok &= (e->col_name[k] = strdup(m->coord_name[c])) != NULL;
    for (size_t i = 0; i < nrow; i++) e->value[i * nc + k] = motion_at(xm, xcol[c], mo->time[i]);
    col[c] = (int)k++;
  }
  if (!ok) {
    cadin_motion_free(e);
    return oom(s, err);
  }
  *out = e;
  return HEXI_OK;
}

/* Room for the frames' times and coordinates. */
static hexi_status frame_arrays(study *s, int n, hexi_error *err) {
  size_t nc = (size_t)s->model->ncoord;
  s->nframe = n;
  s->time = alloc(s, (size_t)n, sizeof *s->time);
  s->frame_q = alloc(s, (size_t)n * nc, sizeof *s->frame_q);
  s->frame_qd = alloc(s, (size_t)n * nc, sizeof *s->frame_qd);
  s->frame_qdd = alloc(s, (size_t)n * nc, sizeof *s->frame_qdd);
  s->q = alloc(s, (size_t)n * nc, sizeof *s->q);
  s->qd = alloc(s, (size_t)n * nc, sizeof *s->qd);
  s->qdd = alloc(s, (size_t)n * nc, sizeof *s->qdd);
  return hexi_arena_failed(s->arena) ? oom(s, err) : HEXI_OK;
}

/* Frames: one static frame, or the motion's rows in [from, to] filtered and differentiated.
 * q0 and fixed come from the posture. The exoskeleton's fitted coordinates start at q0 and
 * are placed by study_run. */
static hexi_status frames(study *s, const cadin_study *sp, double *q0, const int *fixed, hexi_error *err) {
  const body_model *m = s->model;
  where_buf wb;
  size_t nc = (size_t)m->ncoord;
  cadin_motion *mo = NULL, *xm = NULL;
  body_motion_frames fr;
  memset(&fr, 0, sizeof fr);
  int *col = calloc(nc + 1, sizeof *col), *xcol = calloc(nc + 1, sizeof *xcol), *need = calloc(nc + 1, sizeof *need);
  double *times = NULL;
  hexi_status st = col && xcol && need ? HEXI_OK : oom(s, err);
  for (size_t c = 0; c < nc; c++) xcol[c] = -1;
  int prescribed = s->exo && s->variant.placement == CADIN_EXO_PRESCRIBED;
  if (!st && prescribed && !sp->exo_motion[0])
    st = hexi_fail(err, HEXI_EINPUT, "%s: variant %s places the exoskeleton on its own motion (placement: prescribed) "
                   "but the study gives none; add exoskeleton: motion: FILE", where(sp, sp->exo_line, &wb),
                   s->variant.name);
  if (!st && prescribed) st = exo_motion(s, sp, &xm, xcol, err);
  if (!st && !sp->motion[0] && sp->ncase > 0) {
    s->static_posture = 1;
    s->ncase = sp->ncase;
    s->case_name = alloc(s, (size_t)sp->ncase, sizeof *s->case_name);
    if (!(st = frame_arrays(s, sp->ncase, err)))
      for (int f = 0; f < sp->ncase && !st; f++) {
        double *q = s->frame_q + (size_t)f * nc;
        memcpy(q, q0, nc * sizeof *q);
        for (size_t c = 0; xm && c < nc; c++)
          if (xcol[c] >= 0) q[c] = motion_at(xm, xcol[c], 0.0);
        snprintf(s->case_name[f], sizeof s->case_name[f], "%s", sp->cases[f].name);
        st = case_values(s, sp, &sp->cases[f], q, err);
      }
    goto done;
  }
  if (!st && !sp->motion[0]) {
    s->static_posture = 1;
    for (size_t c = 0; xm && c < nc; c++)
      if (xcol[c] >= 0) q0[c] = motion_at(xm, xcol[c], 0.0);
    if (!(st = frame_arrays(s, 1, err))) memcpy(s->frame_q, q0, nc * sizeof *s->frame_q);
    goto done;
  }
  for (size_t c = 0; !st && c < nc; c++) need[c] = fixed[c] || s->passive[c];
  if (!st) st = cadin_motion_read(sp->motion, &mo, err);
  if (!st) st = body_motion_columns(m, mo, need, col, err);
  if (!st && xm) {
    cadin_motion *both = NULL;
    if (!(st = with_exo_columns(s, mo, xm, xcol, col, &both, err))) {
      cadin_motion_free(mo);
      mo = both;
    }
  }
  if (!st && !(times = calloc((size_t)mo->nrow, sizeof *times))) st = oom(s, err);
  int n = 0;
  if (!st) {
    for (size_t c = 0; c < nc; c++)
      if (fixed[c] && col[c] >= 0)
        hexi_warn("%s: posture gives '%s' but the motion %s has a column for it; the motion's values are used",
                  sp->source, m->coord_name[c], sp->motion);
    /* a window reaching past the motion is a mistake (a wrong motion file or a time typed in the wrong unit) */
    double first = mo->time[0], last = mo->time[mo->nrow - 1],
           slack = mo->nrow > 1 ? 0.5 * (last - first) / (mo->nrow - 1) : 0.0;
    if ((isfinite(sp->t_from) && sp->t_from < first - slack) || (isfinite(sp->t_to) && sp->t_to > last + slack))
      st = hexi_fail(err, HEXI_EINPUT, "%s: motion: the analysis window %g .. %g s reaches past the motion %s, which "
                     "runs %g .. %g s; give from and to inside it (s)", where(sp, sp->motion_line, &wb),
                     isfinite(sp->t_from) ? sp->t_from : first, isfinite(sp->t_to) ? sp->t_to : last, sp->motion,
                     first, last);
    for (int i = 0; !st && i < mo->nrow; i++)
      if (mo->time[i] >= sp->t_from && mo->time[i] <= sp->t_to) times[n++] = mo->time[i];
    if (!st && n == 0)
      st = hexi_fail(err, HEXI_EINPUT, "%s: motion: no rows between from %g s and to %g s (%s runs %g .. %g s)", where(sp, sp->motion_line, &wb), sp->t_from, sp->t_to, sp->motion, mo->time[0], mo->time[mo->nrow - 1]);
  }
  double lowpass = isnan(sp->lowpass_hz) ? BODY_MOTION_LOWPASS_HZ : sp->lowpass_hz;
  if (!st) st = body_motion_frames_make(mo, times, n, lowpass, &fr, err);
  if (!st) {
    body_motion_warn_ranges(m, &fr, col, sp->motion, !mo->in_degrees_given);
    s->lowpass_hz = fr.lowpass_hz;
    st = frame_arrays(s, n, err);
  }
  for (int f = 0; !st && f < n; f++) {
    s->time[f] = fr.time[f];
    for (size_t c = 0; c < nc; c++) {
      size_t at = (size_t)f * (size_t)fr.ncol + (size_t)col[c], k = (size_t)f * nc + c;
      s->frame_q[k] = col[c] >= 0 ? fr.q[at] : q0[c];
      s->frame_qd[k] = col[c] >= 0 ? fr.qd[at] : 0.0;
      s->frame_qdd[k] = col[c] >= 0 ? fr.qdd[at] : 0.0;
    }
  }
done:
  body_motion_frames_free(&fr);
  cadin_motion_free(mo);
  cadin_motion_free(xm);
  free(times);
  free(col);
  free(xcol);
  free(need);
  return st;
}

/* ------------------------------------------------------------ loads */

/* External forces and the loads fixed to bodies. */
static hexi_status loads(study *s, const cadin_study *sp, hexi_error *err) {
  const body_model *m = s->model;
  where_buf wb;
  if (sp->external_loads[0]) {
    cadin_external_loads *ext = NULL;
    hexi_status st = cadin_external_loads_read(sp->external_loads, &ext, err);
    if (!st) st = body_external_create(m, ext, &s->external, err);
    cadin_external_loads_free(ext);
    if (st) return st;
    /* force plates held constant beyond their data would load the motion with a stale force */
    const body_external *x = s->external;
    double first = x->time[0], last = x->time[x->nrow - 1],
           slack = x->nrow > 1 ? 0.5 * (last - first) / (x->nrow - 1) : 0.0;
    if (!s->static_posture && x->nrow > 0 &&
        (s->time[0] < first - slack || s->time[s->nframe - 1] > last + slack))
      return hexi_fail(err, HEXI_EINPUT, "%s: external loads: the force data of %s run %g .. %g s but the motion is "
                       "analysed over %g .. %g s; give force data recorded with the motion (same clock), or a motion "
                       "window inside the force data (motion: from, to)", where(sp, sp->motion_line, &wb),
                       sp->external_loads, first, last, s->time[0], s->time[s->nframe - 1]);
  }
  s->nfixed = sp->nload;
  s->fixed = alloc(s, (size_t)sp->nload, sizeof *s->fixed);
  s->fixed_info = alloc(s, (size_t)sp->nload, sizeof *s->fixed_info);
  if (hexi_arena_failed(s->arena)) return oom(s, err);
  for (int i = 0; i < sp->nload; i++) {
    const cadin_study_load *l = &sp->load[i];
    body_fixed_load *x = &s->fixed[i];
    x->body = body_model_body(m, l->body);
    if (x->body <= BODY_GROUND)
      return hexi_fail(err, HEXI_EINPUT, "%s: load '%s': %s '%s'; give a body of model '%s' (e.g. torso)", where(sp, l->line, &wb), l->name, x->body == BODY_GROUND ? "a load cannot act on the" : "the model has no body",
                       l->body, m->name);
    x->point_mass = l->type == CADIN_LOAD_POINT_MASS;
    x->mass = l->mass;
    hexi_v3_copy(x->point, l->point);
    hexi_v3_copy(x->force, l->force);
    hexi_v3_copy(x->torque, l->torque);
    x->in_ground = l->in_ground;
    snprintf(s->fixed_info[i].name, sizeof s->fixed_info[i].name, "%s", l->name);
    snprintf(s->fixed_info[i].body, sizeof s->fixed_info[i].body, "%s", l->body);
  }
  s->nload = (s->external ? s->external->nforce : 0) + s->nfixed + (s->exo ? s->exo->nload : 0);
  return HEXI_OK;
}

/* ------------------------------------------------------------ the worker */

/* The recruitment settings: solver, criterion, residual body, parsed with their lines. */
static hexi_status recruitment(study *s, const cadin_study *sp, body_eq_options *opt, hexi_error *err) {
  const body_model *m = s->model;
  where_buf wb;
  opt->actuator_strength = s->in.actuator_strength;
  opt->residual_force = s->in.residual_force;
  opt->residual_moment = s->in.residual_moment;
  if (sp->residual_body[0] && (opt->residual_body = body_model_body(m, sp->residual_body)) <= BODY_GROUND)
    return hexi_fail(err, HEXI_EINPUT, "%s: recruitment: residuals body '%s' is not a body of model '%s'", where(sp, sp->recruitment_line, &wb), sp->residual_body, m->name);
  hexi_error e;
  hexi_error_clear(&e);
  s->options = solver_options_default();
  if (solver_method_parse(s->in.solver, &s->options.method, &e))
    return hexi_fail(err, HEXI_EINPUT, "%s: recruitment: %s", where(sp, sp->solver_line ? sp->solver_line : sp->recruitment_line, &wb), e.msg);
  if (solver_criterion_parse(s->in.criterion, &s->criterion, &e))
    return hexi_fail(err, HEXI_EINPUT, "%s: recruitment: %s", where(sp, sp->criterion_line ? sp->criterion_line : sp->recruitment_line, &wb), e.msg);
  return HEXI_OK;
}


solver_problem *study_problem_create(const body_eq *eq, solver_criterion criterion) {
  solver_problem *p = solver_problem_create(eq->m, eq->n, eq->nnz);
  if (!p) return NULL;
  memcpy(p->col_start, eq->col_start, ((size_t)eq->n + 1) * sizeof *p->col_start);
  memcpy(p->row, eq->row, (size_t)eq->nnz * sizeof *p->row);
  for (int i = 0; i < eq->n; i++) {
    p->kind[i] = eq->col_kind[i] == BODY_FREE ? SOLVER_FREE : SOLVER_UNILATERAL;
    if (!(p->name[i] = strdup(eq->col_name[i]))) {
      solver_problem_destroy(p);
      return NULL;
    }
  }
  p->criterion = criterion;
  return p;
}

void study_problem_update(const body_eq *eq, solver_problem *p) {
  memcpy(p->val, eq->val, (size_t)eq->nnz * sizeof *p->val);
  memcpy(p->d, eq->d, (size_t)eq->m * sizeof *p->d);
  memcpy(p->strength, eq->col_strength, (size_t)eq->n * sizeof *p->strength);
  memcpy(p->upper, eq->col_upper, (size_t)eq->n * sizeof *p->upper);
}

/* The study's first frame with the exoskeleton placed, in the worker's kinematics: the pose at which
 * the interfaces are sampled and their nodes put into the bodies' frames. */
static hexi_status reference_pose(study *s, hexi_error *err) {
  study_worker *w = s->worker;
  size_t nc = (size_t)s->model->ncoord;
  double *q = calloc(nc + 1, sizeof *q);
  if (!q) return oom(s, err);
  memcpy(q, s->frame_q, nc * sizeof *q);
  hexi_status st = s->exo ? body_exo_place(s->exo, w->placement, s->exo_prescribed, q, w->kin, NULL, err)
                          : body_kinematics(s->model, q, w->kin, err);
  body_exo_data_reset(w->placement);
  free(q);
  return st;
}

/* The contact elements of the variant: the interfaces (contact kinetics) and the ground zones (always:
 * under ideal assistance a zone on an exoskeleton segment pushes the massless segment, which its link
 * hands straight to the human body it is tied to — the floor acting on the human at those points). */
static hexi_status contact_columns(study *s, const cadin_study *sp, hexi_error *err) {
  int with_ifaces = s->variant.kinetics != CADIN_KINETICS_JOINTS && !s->variant.ideal;
  cadin_study view = *sp;
  view.ninterface = with_ifaces ? sp->ninterface : 0;
  hexi_status st = HEXI_OK;
  if (view.ninterface + view.nground > 0) {
    st = reference_pose(s, err);
    if (!st) st = contact_model_create(s->model, s->worker->kin, &view, s->body_weight_n, &s->contact, err);
    if (!st && !(s->worker->contact = contact_data_create(s->contact))) st = oom(s, err);
  }
  return st;
}

static hexi_status worker(study *s, const cadin_study *sp, hexi_error *err) {
  const body_model *m = s->model;
  study_worker *w = s->worker = alloc(s, 1, sizeof *s->worker);
  if (!w) return oom(s, err);
  w->kin = body_kin_create(m);
  w->dyn = body_dyn_create(m);
  if (s->exo) w->placement = body_exo_data_create(s->exo);
  w->load = alloc(s, (size_t)s->nload, sizeof *w->load);
  w->coord_net_col = alloc(s, (size_t)m->ncoord, sizeof *w->coord_net_col);
  if (!w->kin || !w->dyn || (s->exo && !w->placement) || hexi_arena_failed(s->arena)) return oom(s, err);
  body_eq_options opt = body_eq_options_default();
  opt.net_forces = 1;
  opt.passive = s->passive;
  if (s->exo) {
    opt.nextra = s->exo->nextra;
    opt.extra = s->exo->extra;
  }
  if (!(w->eq_net = body_eq_create(m, &opt, err))) return err->status ? err->status : HEXI_ECOMPUTE;
  w->f_net = alloc(s, (size_t)w->eq_net->n, sizeof *w->f_net);
  if (hexi_arena_failed(s->arena)) return oom(s, err);
  for (int c = 0; c < m->ncoord; c++) w->coord_net_col[c] = -1;
  for (int i = w->eq_net->col_actuator; i < w->eq_net->col_actuator + w->eq_net->nactuator; i++)
    w->coord_net_col[w->eq_net->col_ref[i]] = i;
  /* the recruitment settings are checked in both modes: a study is wrong or right whatever runs it */
  opt.net_forces = 0;
  hexi_status st = recruitment(s, sp, &opt, err);
  if (st || s->mode != STUDY_RUN) return st;
  if ((st = contact_columns(s, sp, err))) return st;
  /* the recruitment's extra columns: attachments (joints, both), contact elements, links */
  int *no_reaction = alloc(s, (size_t)m->njoint, sizeof *no_reaction);
  if (!no_reaction) return oom(s, err);
  if ((st = study_links_build(s, sp, &w->links, no_reaction, err))) return st;
  int natt = s->exo && s->variant.kinetics != CADIN_KINETICS_CONTACT && !s->variant.ideal ? s->exo->nextra : 0;
  int ncon = s->contact ? s->contact->nextra : 0, nextra = natt + ncon + w->links.n;
  body_extra_column *extra = alloc(s, (size_t)nextra + 1, sizeof *extra);
  if (!extra) return oom(s, err);
  if (natt) memcpy(extra, s->exo->extra, (size_t)natt * sizeof *extra);
  if (ncon) memcpy(extra + natt, s->contact->extra, (size_t)ncon * sizeof *extra);
  if (w->links.n) memcpy(extra + natt + ncon, w->links.extra, (size_t)w->links.n * sizeof *extra);
  s->extra_attach = natt ? 0 : -1;
  s->extra_contact = ncon ? natt : -1;
  s->extra_link = w->links.n ? natt + ncon : -1;
  opt.nextra = nextra;
  opt.extra = extra;
  opt.no_reaction = no_reaction;
  w->arm = alloc(s, (size_t)m->nmuscle + 1, sizeof *w->arm);
  if (!w->arm) return oom(s, err);
  if (!(w->eq = body_eq_create(m, &opt, err))) return err->status ? err->status : HEXI_ECOMPUTE;
  if (!(w->prob = study_problem_create(w->eq, s->criterion))) return oom(s, err);
  if (!(w->ws = solver_workspace_create(w->prob, err))) return err->status ? err->status : HEXI_ECOMPUTE;
  s->eq = w->eq;
  s->neq_unknown = w->eq->n;
  return HEXI_OK;
}

/* ------------------------------------------------------------ results */

static hexi_status results(study *s, hexi_error *err) {
  size_t nf = (size_t)s->nframe, nc = (size_t)s->model->ncoord, nj = (size_t)s->model->njoint,
         nb = (size_t)s->model->nbody, n = (size_t)s->neq_unknown, na = (size_t)(s->exo ? s->exo->nattach : 0);
  s->tau = alloc(s, nf * nc, sizeof *s->tau);
  s->net_residual = alloc(s, nf, sizeof *s->net_residual);
  s->net_joint_load = alloc(s, 6 * nf * nj, sizeof *s->net_joint_load);
  s->net_compression = alloc(s, nf * nj, sizeof *s->net_compression);
  s->body_origin = alloc(s, 3 * nf * nb, sizeof *s->body_origin);
  s->body_com = alloc(s, 3 * nf * nb, sizeof *s->body_com);
  s->worst_eq_frame = -1;
  if (s->mode == STUDY_RUN) {
    s->force = alloc(s, nf * n, sizeof *s->force);
    s->activation = alloc(s, nf * n, sizeof *s->activation);
    s->status = alloc(s, nf, sizeof *s->status);
    s->method = alloc(s, nf, sizeof *s->method);
    s->fallback = alloc(s, nf, sizeof *s->fallback);
    s->iterations = alloc(s, nf, sizeof *s->iterations);
    s->objective = alloc(s, nf, sizeof *s->objective);
    s->kkt = alloc(s, 3 * nf, sizeof *s->kkt);
    s->eq_residual = alloc(s, nf, sizeof *s->eq_residual);
    s->reaction = alloc(s, 6 * nf * nj, sizeof *s->reaction);
    s->compression = alloc(s, nf * nj, sizeof *s->compression);
    s->attach_reaction = alloc(s, 6 * nf * na, sizeof *s->attach_reaction);
    s->bw_share_exo = alloc(s, nf, sizeof *s->bw_share_exo);
    s->bw_share_residual = alloc(s, nf, sizeof *s->bw_share_residual);
    s->recruit_tau = alloc(s, nf * nc, sizeof *s->recruit_tau);
    s->residual_force = alloc(s, nf, sizeof *s->residual_force);
    s->residual_moment = alloc(s, nf, sizeof *s->residual_moment);
    if (s->contact) {
      s->node = alloc(s, nf * (size_t)s->contact->nnode, sizeof *s->node);
      s->iface = alloc(s, nf * (size_t)s->contact->ninterface, sizeof *s->iface);
    }
  }
  return hexi_arena_failed(s->arena) ? oom(s, err) : HEXI_OK;
}

hexi_status study_create(const cadin_study *spec, study_mode mode, const char *default_model, study **out,
                         hexi_error *err) {
  return study_create_variant(spec, 0, mode, default_model, out, err);
}

hexi_status study_create_variant(const cadin_study *spec, int k, study_mode mode, const char *default_model,
                                 study **out, hexi_error *err) {
  *out = NULL;
  hexi_arena *arena = hexi_arena_create(0);
  study *s = hexi_arena_alloc(arena, 1, sizeof *s);
  if (!s) {
    hexi_arena_destroy(arena);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", spec->source);
  }
  s->arena = arena;
  s->mode = mode;
  s->extra_attach = s->extra_contact = s->extra_link = -1;
  study_variant_get(spec, k, &s->variant, &s->variants_declared);
  inputs(s, spec, default_model);
  double *q0 = NULL;
  int *fixed = NULL;
  hexi_status st = read_model(s, spec, err);
  if (!st) {
    q0 = calloc((size_t)s->model->ncoord + 1, sizeof *q0);
    fixed = calloc((size_t)s->model->ncoord + 1, sizeof *fixed);
    st = q0 && fixed ? posture(s, spec, q0, fixed, err) : oom(s, err);
  }
  if (!st) st = frames(s, spec, q0, fixed, err);
  if (!st) st = loads(s, spec, err);
  if (!st) st = worker(s, spec, err);
  if (!st) st = results(s, err);
  free(q0);
  free(fixed);
  if (st) study_destroy(s);
  else *out = s;
  return st;
}

/* ------------------------------------------------------------ the frame loop */

/* Place the exoskeleton at frame f (its fitted coordinates and their rates written into the
 * frame's q, qd, qdd; kin left at the frame's kinematics); keeps the worst misfit. */
static hexi_status place(study *s, int f, double *q, double *qd, double *qdd, hexi_error *err) {
  study_worker *w = s->worker;
  body_exo_fit fit;
  hexi_error e;
  hexi_error_clear(&e);
  hexi_status st = s->static_posture
                       ? body_exo_place(s->exo, w->placement, s->exo_prescribed, q, w->kin, &fit, &e)
                       : body_exo_place_motion(s->exo, w->placement, s->exo_prescribed, q, qd, qdd, w->kin, &fit, &e);
  if (st) return hexi_fail(err, st, "%s: at t = %g s: %s", s->in.source, s->time[f], e.msg);
  /* an exoskeleton that cannot reach its attachments by centimetres or tens of degrees: a unit
   * mistake, not a misalignment; its loads would be meaningless (a 1 MN knee compression) */
  if ((fit.max_translation_m > STUDY_MISFIT_MAX_M || fit.max_rotation_rad > STUDY_MISFIT_MAX_RAD) &&
      fit.worst_attach >= 0) {
    const char *name = s->exo->attach_name[fit.worst_attach];
    if (s->variant.placement == CADIN_EXO_ATTACHED)
      return hexi_fail(err, HEXI_EINPUT, "%s: at t = %g s the exoskeleton cannot be placed on its attachments: "
                       "'%s' is missed by %.3g m and %.3g deg after %d iterations; an attachment position typed in "
                       "cm or mm while the study's length_unit is m, or an exoskeleton file whose length_unit does "
                       "not match its numbers, gives this: check the attachment's xyz and the exoskeleton file's "
                       "length_unit", s->in.source, s->time[f], name, fit.max_translation_m,
                       fit.max_rotation_rad / HEXI_DEG, fit.iterations);
    if (!s->misfit_warned)
      hexi_warn("%s: at t = %g s the exoskeleton on its own motion misses attachment '%s' by %.3g m and %.3g deg "
                "(more than %.3g m or %.3g deg): its contact or attachment loads carry that mismatch; check the "
                "exoskeleton motion's units and the attachment", s->in.source, s->time[f], name,
                fit.max_translation_m, fit.max_rotation_rad / HEXI_DEG, STUDY_MISFIT_MAX_M,
                STUDY_MISFIT_MAX_RAD / HEXI_DEG);
    s->misfit_warned = 1;
  }
  double weighted = fit.max_translation_m + BODY_EXO_FIT_LENGTH_M * fit.max_rotation_rad;
  if (s->nplaced == 0 || weighted > s->fit_worst_weighted) {
    s->fit_worst_weighted = weighted;
    s->fit.worst_attach = fit.worst_attach;
  }
  s->fit.max_translation_m = fmax(s->fit.max_translation_m, fit.max_translation_m);
  s->fit.max_rotation_rad = fmax(s->fit.max_rotation_rad, fit.max_rotation_rad);
  if (fit.iterations > s->fit.iterations) s->fit.iterations = fit.iterations;
  s->nplaced++;
  return HEXI_OK;
}

/* Inverse dynamics of frame f through eq_net (filled): net forces, residual, joint loads. */
static hexi_status net_frame(study *s, int f, hexi_error *err) {
  const body_model *m = s->model;
  study_worker *w = s->worker;
  size_t nj = (size_t)m->njoint;
  double *tau = s->tau + (size_t)f * (size_t)m->ncoord, residual = 0.0;
  hexi_status st = body_eq_net_forces(w->eq_net, w->f_net, tau, &residual, err);
  if (st) return st;
  s->net_residual[f] = residual;
  s->worst_net_residual = fmax(s->worst_net_residual, residual);
  static const double tibia_axis[3] = BODY_TIBIA_AXIS;
  for (size_t j = 0; j < nj; j++) {
    double *W = s->net_joint_load + 6 * ((size_t)f * nj + j);
    body_eq_joint_load(w->eq_net, w->kin, w->f_net, (int)j, W);
    int tib = s->joint_tibia[j];
    s->net_compression[(size_t)f * nj + j] = tib >= 0 ? body_axial_compression(w->kin, W, tib, tibia_axis) : NAN;
  }
  for (int c = 0; c < m->ncoord; c++)
    if (w->coord_net_col[c] < 0)
      tau[c] = body_joint_load_project(m, w->kin, c, s->net_joint_load + 6 * ((size_t)f * nj + (size_t)m->coord_joint[c]));
  for (int c = 0; c < m->ncoord; c++)
    if (!s->passive[c] && m->coord_motion[c] == BODY_ROTATIONAL && fabs(tau[c]) > s->moment_worst_nm) {
      s->moment_worst_nm = fabs(tau[c]);
      s->moment_worst_coord = c;
      s->moment_worst_frame = f;
    }
  return HEXI_OK;
}

/* What frame f's recruitment f puts through the contact elements, the residuals and the joints. */
static void recruit_extras(study *s, int f, const double *x) {
  const body_model *m = s->model;
  study_worker *w = s->worker;
  const body_eq *eq = w->eq;
  size_t nc = (size_t)m->ncoord;
  double up[3], feet = 0.0;
  hexi_v3_scale(up, m->gravity, -1.0);
  hexi_v3_normalize(up);
  /* what holds the human's feet up: contact on them (the floor, an exoskeleton's foot plate), force
   * plates and the study's force loads on them (a floor given as known forces) */
  if (s->contact) {
    const contact_model *c = s->contact;
    contact_node_result *node = s->node + (size_t)f * (size_t)c->nnode;
    contact_iface_result *iface = s->iface + (size_t)f * (size_t)c->ninterface;
    contact_results(c, w->contact, eq, x, s->extra_contact, w->kin, node, iface);
    for (int i = 0; i < c->ninterface; i++) {
      s->max_contact_activation = fmax(s->max_contact_activation, iface[i].max_activation);
      if (s->is_foot_body[c->iface_body[i]]) feet += hexi_v3_dot(iface[i].force, up);
    }
  }
  /* attachments and ideal-assistance welds to the feet: their reaction on the human */
  for (int k = 0; s->extra_attach >= 0 && k < s->exo->nattach; k++)
    if (s->exo->attach_human_body[k] > BODY_GROUND && s->is_foot_body[s->exo->attach_human_body[k]])
      feet -= hexi_v3_dot(s->attach_reaction + 6 * ((size_t)f * (size_t)s->exo->nattach + (size_t)k), up);
  for (int i = 0; s->extra_link >= 0 && i < w->links.n; i++) {
    const study_link *l = &w->links.link[i];
    if (l->type == STUDY_LINK_WELD && l->dir < 3 && l->body_b > BODY_GROUND && s->is_foot_body[l->body_b])
      feet -= x[eq->col_extra + s->extra_link + i] * up[l->dir];
  }
  int next = s->external ? s->external->nforce : 0;
  for (int k = 0; k < next; k++)
    if (s->is_foot_body[w->load[k].body]) feet += hexi_v3_dot(w->load[k].force, up);
  for (int k = 0; k < s->nfixed; k++)
    if (!s->fixed[k].point_mass && s->is_foot_body[s->fixed[k].body]) feet += hexi_v3_dot(w->load[next + k].force, up);
  s->bw_share_exo[f] = s->body_weight_n > 0 ? (s->body_weight_n - feet) / s->body_weight_n : NAN;
  double net[6] = {0};
  for (int i = eq->col_residual; i < eq->col_residual + eq->nresidual; i++) net[eq->col_ref[i]] += eq->col_sign[i] * x[i];
  s->residual_force[f] = fmax(fabs(net[0]), fmax(fabs(net[1]), fabs(net[2])));
  s->bw_share_residual[f] = s->body_weight_n > 0 ? hexi_v3_dot(net, up) / s->body_weight_n : NAN;
  s->residual_moment[f] = fmax(fabs(net[3]), fmax(fabs(net[4]), fabs(net[5])));
  /* the generalized force the recruited muscles and actuators exert on each human coordinate */
  double *tau = s->recruit_tau + (size_t)f * nc;
  for (size_t c = 0; c < nc; c++) tau[c] = NAN;
  for (int c = 0; c < m->ncoord; c++) {
    if (s->passive[c] || m->coord_locked[c] || m->coord_coupler[c] >= 0 || m->joint_parent[m->coord_joint[c]] == BODY_GROUND)
      continue;
    body_moment_arms(m, w->kin, c, w->arm);
    double t = 0.0;
    for (int mu = 0; mu < eq->nmuscle; mu++) t += x[eq->col_muscle + mu] * w->arm[mu];
    tau[c] = t;
  }
  for (int i = eq->col_actuator; i < eq->col_actuator + eq->nactuator; i++)
    if (!isnan(tau[eq->col_ref[i]])) tau[eq->col_ref[i]] += eq->col_sign[i] * x[i];
}

/* Recruitment of frame f through eq (filled), by the solver's frame policy
 * (solver_solve_frame: fast, then the phase-1 LP or Ipopt; the Ipopt frames counted). */
static hexi_status recruit_frame(study *s, int f, hexi_error *err) {
  const body_model *m = s->model;
  study_worker *w = s->worker;
  study_problem_update(w->eq, w->prob);
  solver_result res;
  int fell_back = 0;
  hexi_status st = solver_solve_frame(w->prob, &s->options, w->ws, &res, &fell_back, err);
  if (st) return st;
  s->fallback[f] = fell_back;
  s->nfallback += fell_back;
  size_t n = (size_t)s->neq_unknown, nj = (size_t)m->njoint;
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
  s->eq_residual[f] = body_eq_residual(w->eq, res.f);
  if (s->worst_eq_frame < 0 || s->eq_residual[f] > s->worst_eq_residual) {
    s->worst_eq_residual = s->eq_residual[f];
    s->worst_eq_frame = f;
  }
  static const double tibia_axis[3] = BODY_TIBIA_AXIS;
  for (size_t j = 0; j < nj; j++) {
    double *r = s->reaction + 6 * ((size_t)f * nj + j);
    body_eq_joint_reaction(w->eq, res.f, (int)j, r, r + 3);
    int tib = s->joint_tibia[j];
    s->compression[(size_t)f * nj + j] = tib >= 0 ? body_axial_compression(w->kin, r, tib, tibia_axis) : NAN;
  }
  for (int k = 0; s->extra_attach >= 0 && k < s->exo->nattach; k++) {
    double *r = s->attach_reaction + 6 * ((size_t)f * (size_t)s->exo->nattach + (size_t)k);
    body_exo_reaction(s->exo, w->eq, res.f, s->extra_attach, k, r, r + 3);
  }
  recruit_extras(s, f, res.f);
  return HEXI_OK;
}

/* Origins and mass centres of every body at frame f. */
static void body_positions(study *s, int f) {
  const study_worker *w = s->worker;
  size_t nb = (size_t)s->model->nbody;
  memcpy(s->body_origin + 3 * nb * (size_t)f, w->kin->body_p, 3 * nb * sizeof *s->body_origin);
  memcpy(s->body_com + 3 * nb * (size_t)f, w->dyn->com_pos, 3 * nb * sizeof *s->body_com);
}

/* The known loads of frame f, in the order external forces, fixed loads, cable points. */
static void frame_loads(study *s, int f) {
  study_worker *w = s->worker;
  int next = s->external ? s->external->nforce : 0;
  if (next) body_external_at(s->external, w->kin, s->time[f], w->load);
  body_fixed_loads_at(s->model, w->kin, w->dyn, s->nfixed, s->fixed, w->load + next);
  if (s->exo) body_exo_cable_loads(s->exo, w->kin, s->time[f], w->load + next + s->nfixed);
  /* a loaded plate's point far from the body it pushes: positions in mm, or the wrong body */
  for (int k = 0; k < next; k++) {
    const body_load *l = &w->load[k];
    double r[3];
    hexi_v3_sub(r, l->point, w->kin->body_p + 3 * l->body);
    double d = hexi_v3_norm(r);
    if (hexi_v3_norm(l->force) > STUDY_PLATE_LOADED_N && d > s->plate_far_m) {
      s->plate_far_m = d;
      s->plate_far_force = k;
      s->plate_far_frame = f;
    }
  }
}

/* Warnings of numbers no person produces: a loaded force plate's point far from its body, a net
 * joint moment beyond a person's strength. */
static void warn_implausible(const study *s) {
  const body_model *m = s->model;
  if (s->plate_far_force >= 0 && s->plate_far_m > STUDY_PLATE_FAR_M)
    hexi_warn("%s: external force '%s' acts %.3g m from the origin of %s at t = %g s (more than %.2g m): its point "
              "looks like millimetres or another body's; check the point columns of %s and the force's "
              "applied_to_body", s->in.source, s->external->force_name[s->plate_far_force], s->plate_far_m,
              m->body_name[s->external->body[3 * s->plate_far_force]], s->time[s->plate_far_frame],
              STUDY_PLATE_FAR_M, s->in.external_loads);
  if (s->moment_worst_coord >= 0 && s->moment_worst_nm > STUDY_MOMENT_MAX_NM)
    hexi_warn("%s: the net moment about %s reaches %.4g N m at t = %g s, more than a person produces (%.0f N m): "
              "check the units of the force plates' points and of the loads, and the motion", s->in.source,
              m->coord_name[s->moment_worst_coord], s->moment_worst_nm, s->time[s->moment_worst_frame],
              STUDY_MOMENT_MAX_NM);
}

/* Time frame f for a message, into buf (CADIN_LABEL_MAX + 16 bytes): "t = T s", or a static case's
 * name (in quotes after "case" when quoted). Returns buf. */
static const char *frame_label(const study *s, int f, int quoted, char *buf) {
  if (!s->ncase) snprintf(buf, CADIN_LABEL_MAX + 16, "t = %g s", s->time[f]);
  else snprintf(buf, CADIN_LABEL_MAX + 16, quoted ? "case '%s'" : "%s", s->case_name[f]);
  return buf;
}

/* One warning naming the frames where the residuals carried more than CONTACT_RESIDUAL_WARN_BW of
 * body weight: the model did not balance there. */
static void warn_residuals(const study *s) {
  double limit = CONTACT_RESIDUAL_WARN_BW * s->body_weight_n, worst = 0.0;
  char list[512] = "";
  int n = 0, at = 0;
  for (int f = 0; f < s->nframe; f++) {
    if (!(s->residual_force[f] > limit)) continue;
    worst = fmax(worst, s->residual_force[f]);
    char label[CADIN_LABEL_MAX + 16];
    if (n++ < 8 && at < (int)sizeof list - 48)
      at += snprintf(list + at, sizeof list - (size_t)at, "%s%s", n > 1 ? ", " : "", frame_label(s, f, 0, label));
  }
  if (n && !(!s->in.allow_unbalanced && worst > STUDY_UNBALANCED_BW * s->body_weight_n)) /* check_balance fails those */
    hexi_warn("%s:%s%s%s the pelvis residuals carry up to %.1f N (%.0f %% of body weight; more than %.0f %%, %.1f N, "
              "in %d frame(s): %s%s): the model does not balance there; check the interfaces' strengths and windows, "
              "the ground zones and the loads", s->in.source, s->variants_declared ? " variant " : "",
              s->variants_declared ? s->variant.name : "", s->variants_declared ? ":" : "", worst,
              100 * worst / s->body_weight_n, 100 * CONTACT_RESIDUAL_WARN_BW, limit, n, list, n > 8 ? ", ..." : "");
}

const solver_problem *study_frame_problem(const study *s) { return s->worker->prob; }

/* HEXI_ECOMPUTE when in some frame the residuals carry more than STUDY_UNBALANCED_BW of body weight:
 * the model could not balance; the message names the frame, and the interfaces and ground zones
 * short of support there (nodes outside their windows). */
static hexi_status check_balance(const study *s, hexi_error *err) {
  int worst = -1;
  for (int f = 0; !s->in.allow_unbalanced && f < s->nframe; f++)
    if (s->residual_force[f] > STUDY_UNBALANCED_BW * s->body_weight_n &&
        (worst < 0 || s->residual_force[f] > s->residual_force[worst]))
      worst = f;
  if (worst < 0) return HEXI_OK;
  char at[CADIN_LABEL_MAX + 16], shortage[1024] = "";
  frame_label(s, worst, 1, at);
  const contact_model *c = s->contact;
  size_t len = 0;
  for (int i = 0; c && i < c->ninterface && len < sizeof shortage - 200; i++) {
    int off = 0, n = c->iface_node[i + 1] - c->iface_node[i];
    double gmin = INFINITY, gmax = -INFINITY;
    for (int k = c->iface_node[i]; k < c->iface_node[i + 1]; k++) {
      const contact_node_result *r = s->node + (size_t)worst * (size_t)c->nnode + k;
      off += !(r->strength > 0);
      gmin = fmin(gmin, r->gap);
      gmax = fmax(gmax, r->gap);
    }
    if (off * 2 >= n)
      len += (size_t)snprintf(shortage + len, sizeof shortage - len, "%s'%s': %d of %d nodes outside the detection "
                              "or speed window (gaps %.3g .. %.3g m, window %.3g .. %.3g m)", len ? "; " : "",
                              c->iface_name[i], off, n, gmin, gmax, -c->iface_detect[i].below, c->iface_detect[i].above);
  }
  char variant[CADIN_LABEL_MAX + 16] = "";
  if (s->variants_declared) snprintf(variant, sizeof variant, " variant %s:", s->variant.name);
  return hexi_fail(err, HEXI_ECOMPUTE, "%s:%s the model cannot balance at %s: the pelvis residuals carry %.0f N "
                   "of the %.0f N body weight%s%s; %s", s->in.source, variant, at, s->residual_force[worst],
                   s->body_weight_n, len ? "; short of support: " : "", shortage,
                   len ? "move the interface onto the body or widen its window (detection: below, above)"
                       : "a support is missing: give the floor (ground zones or force plates) or an interface that "
                         "carries the load (recruitment: {allow_unbalanced: true}, hexi id --allow-unbalanced: finish "
                         "anyway)");
}

void study_run_begin(study *s) {
  study_worker *w = s->worker;
  s->nfallback = s->nnot_optimal = s->nplaced = s->misfit_warned = 0;
  s->plate_far_m = s->moment_worst_nm = 0.0;
  s->plate_far_force = s->moment_worst_coord = -1;
  s->plate_far_frame = s->moment_worst_frame = 0;
  s->worst_net_residual = s->worst_eq_residual = s->fit_worst_weighted = s->max_contact_activation = 0.0;
  s->worst_eq_frame = -1;
  memset(&s->fit, 0, sizeof s->fit);
  s->fit.worst_attach = -1;
  body_exo_data_reset(w->placement);
  solver_workspace_reset(w->ws);
  w->warnings_start = w->eq ? w->eq->warnings : w->eq_net->warnings;
}

hexi_status study_run_frame(study *s, int f, hexi_error *err) {
  const body_model *m = s->model;
  study_worker *w = s->worker;
  size_t nc = (size_t)m->ncoord;
  if (f < 0 || f >= s->nframe)
    return hexi_fail(err, HEXI_EINPUT, "%s: time frame %d does not exist (0 .. %d)", s->in.source, f, s->nframe - 1);
  size_t at = (size_t)f * nc;
  double *q = s->q + at, *qd = s->qd + at, *qdd = s->qdd + at;
  /* the frame as compiled; the placement writes the exoskeleton's fitted coordinates here */
  memcpy(q, s->frame_q + at, nc * sizeof *q);
  memcpy(qd, s->frame_qd + at, nc * sizeof *qd);
  memcpy(qdd, s->frame_qdd + at, nc * sizeof *qdd);
  hexi_status st = s->exo ? place(s, f, q, qd, qdd, err) : body_kinematics(m, q, w->kin, err);
  if (st || (st = body_dynamics(m, w->kin, qd, qdd, w->dyn, err))) return st;
  frame_loads(s, f);
  body_positions(s, f);
  body_eq_fill(w->eq_net, w->kin, w->dyn, s->nload, w->load);
  if (s->exo) body_exo_fill(s->exo, w->eq_net, w->kin, w->dyn, 0);
  if ((st = net_frame(s, f, err)) || s->mode != STUDY_RUN) {
    s->degenerate_frames = w->eq_net->warnings - w->warnings_start;
    return st;
  }
  body_eq_fill(w->eq, w->kin, w->dyn, s->nload, w->load);
  if (s->extra_attach >= 0) body_exo_fill(s->exo, w->eq, w->kin, w->dyn, s->extra_attach);
  if (s->contact) contact_fill(s->contact, w->contact, w->eq, w->kin, w->dyn, s->extra_contact);
  if (s->extra_link >= 0) study_links_fill(w->links.link, w->links.n, w->eq, w->kin, w->dyn, s->extra_link);
  st = recruit_frame(s, f, err);
  s->degenerate_frames = w->eq->warnings - w->warnings_start;
  return st;
}

hexi_status study_run(study *s, hexi_error *err) {
  hexi_progress prog;
  int show = s->mode == STUDY_RUN;
  if (show) hexi_progress_begin(&prog, "recruiting frames", s->nframe);
  hexi_status st = HEXI_OK;
  study_run_begin(s);
  for (int f = 0; f < s->nframe && !st; f++) {
    if (show) hexi_progress_update(&prog, f);
    st = study_run_frame(s, f, err);
  }
  if (show) hexi_progress_end(&prog);
  if (!st) warn_implausible(s);
  if (!st && s->mode == STUDY_RUN) {
    warn_residuals(s);
    st = check_balance(s, err);
  }
  return st;
}
