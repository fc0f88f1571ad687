/* exo.c — the exoskeleton in the musculoskeletal model (body.h, "exoskeleton in the
 * model"; docs/exoskeleton.md, "In the model: placement, attachments, cables"):
 *   body_exo_add     the exoskeleton specification appended to the OpenSim specification
 *                      (bodies, a six-mobility root joint per root segment, its joints and
 *                      coordinates), before the model is compiled;
 *   body_exo_create  attachments, cables and the fitted coordinates resolved to ids;
 *   body_exo_place   the exoskeleton coordinates fitted to the attachments each frame
 *                      (Levenberg–Marquardt with an analytic Jacobian from the joint axes that
 *                      body_kinematics leaves, through the derivative of the rotation
 *                      logarithm: one kinematics pass per trial step), and
 *                      body_exo_place_motion, which also gives their rates;
 *   body_exo_fill    the attachment reactions as extra columns of C f = d;
 *   body_exo_cable_loads, body_exo_reaction.
 * The damped Gauss–Newton loop is a few lines over LAPACK's dposv; no library in Debian fits
 * poses of hexi's own joint tree. */
#include "body/body_internal.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

/* LAPACK: Cholesky solve of a symmetric positive definite system. */
void dposv_(const char *uplo, const int *n, const int *nrhs, double *a, const int *lda, double *b, const int *ldb,
            int *info);

#define EXO_ROOT_SUFFIX "_root"
#define EXO_RANGE_ROT_RAD (2.0 * HEXI_PI) /* range +/- of an exoskeleton rotation without limits, rad */
#define EXO_RANGE_LIN_M 1.0                /* range +/- of a root translation or a prismatic joint without limits, m */
#define EXO_LOG_SERIES 1e-4                /* rad: below this angle the log Jacobian uses its series */
#define EXO_LM_LAMBDA0 1e-3                /* first Marquardt damping (relative to the diagonal of J^T J) */
#define EXO_LM_DOWN 0.1                    /* damping factor after an accepted step */
#define EXO_LM_UP 10.0                     /* damping factor after a rejected step */
#define EXO_LM_LAMBDA_MIN 1e-12            /* smallest damping kept */
#define EXO_LM_LAMBDA_MAX 1e12             /* damping beyond which no step lowers the misfit: converged */
#define EXO_LM_FLOOR 1e-12                 /* diagonal floor, relative to the largest diagonal of J^T J */
#define EXO_LOG_NEAR_PI 1e-6               /* sin of the angle below which a turn near pi takes its axis from the
                                              symmetric part of R */
#define EXO_COST_ZERO 1e-40                /* m^2: a weighted misfit this small is an exact fit */

/* The state of one worker's placements (body.h). */
struct body_exo_data {
  int started;      /* 1 after the first placement (later ones start from the last) */
  int *fit;         /* exoskeleton coordinate index of each coordinate fitted in this placement (ncoord) */
  double *prev;     /* fitted values of the previous placement per exoskeleton coordinate (ncoord) */
  double *J;        /* Jacobian of the weighted residual, column-major (nextra x ncoord) */
  double *res, *res_try;            /* weighted residuals, m (nextra each) */
  double *A;        /* damped normal matrix (ncoord x ncoord) */
  double *g, *delta, *q_keep;       /* (ncoord each) */
  double *q_side, *q_plus, *q_minus; /* coordinates along the path of body_exo_place_motion (model ncoord each) */
  hexi_arena *arena;
};

/* ---------------------------------------------------------------- small geometry */

/* Rotation vector phi = log(R) (axis times angle in [0, pi]), rad. */
static void rot_log(const double R[9], double phi[3]) {
  double v[3] = {R[7] - R[5], R[2] - R[6], R[3] - R[1]}; /* 2 sin(theta) u */
  double s = 0.5 * hexi_v3_norm(v), c = 0.5 * (R[0] + R[4] + R[8] - 1.0);
  double theta = atan2(s, c);
  if (c > 0.0 || s > EXO_LOG_NEAR_PI) {
    hexi_v3_scale(phi, v, s > 0.0 ? 0.5 * theta / s : 0.5);
    return;
  }
  /* near pi: R = c I + (1 - c) u u^T + s [u]x; take u from the largest diagonal entry */
  int k = 0;
  for (int i = 1; i < 3; i++)
    if (R[4 * i] > R[4 * k]) k = i;
  double u[3], uk = sqrt(fmax(0.0, (R[4 * k] - c) / (1.0 - c)));
  for (int i = 0; i < 3; i++) u[i] = i == k ? uk : (R[3 * k + i] + R[3 * i + k]) / (2.0 * (1.0 - c) * uk);
  hexi_v3_normalize(u);
  if (hexi_v3_dot(u, v) < 0.0) hexi_v3_scale(u, u, -1.0);
  hexi_v3_scale(phi, u, theta);
}

/* Pose (p, R) of a frame given in body b (local p, R) in ground, for kinematics kin. */
static void frame_in_ground(const body_kin *kin, int b, const double *local, double p[3], double R[9]) {
  const double *Rb = kin->body_R + 9 * b;
  hexi_m3_vec(p, Rb, local);
  hexi_v3_add(p, p, kin->body_p + 3 * b);
  hexi_m3_mul(R, Rb, local + 3);
}

/* Misfit of attachment a: translation of E's origin from T in T's axes (m), then the rotation
 * log(R_T^T R_E) (rad). */
static void attach_misfit(const body_exo *x, const body_kin *kin, int a, double e[6]) {
  double pE[3], RE[9], pT[3], RT[9], d[3], Rrel[9];
  frame_in_ground(kin, x->attach_exo_body[a], x->attach_E + 12 * a, pE, RE);
  frame_in_ground(kin, x->attach_human_body[a], x->attach_T + 12 * a, pT, RT);
  hexi_v3_sub(d, pE, pT);
  hexi_m3_tvec(e, RT, d);
  hexi_m3_tmul(Rrel, RT, RE);
  rot_log(Rrel, e + 3);
}

/* Weighted residual (nextra): the constrained misfits, rotations times BODY_EXO_FIT_LENGTH_M. */
static void residual(const body_exo *x, const body_kin *kin, double *r) {
  for (int a = 0, i = 0; a < x->nattach; a++) {
    double e[6];
    attach_misfit(x, kin, a, e);
    for (int dir = 0; dir < 6; dir++)
      if (x->attach_constrain[6 * a + dir]) r[i++] = dir < 3 ? e[dir] : BODY_EXO_FIT_LENGTH_M * e[dir];
  }
}

static double sum_sq(const double *r, int n) {
  double s = 0.0;
  for (int i = 0; i < n; i++) s += r[i] * r[i];
  return s;
}

/* ---------------------------------------------------------------- body_exo_add */

static int is_root(const cadin_exo *exo, int s) {
  for (int j = 0; j < exo->njoint; j++)
    if (exo->joint[j].child_id == s) return 0;
  return 1;
}

/* Name lists to check clashes against: the human model's and those added so far. */
typedef struct name_check {
  const cadin_exo *exo;
  hexi_error *err;
} name_check;

static hexi_status check_len(const name_check *c, const char *what, const char *name, int line) {
  if (strlen(name) < CADIN_OSIM_NAME) return HEXI_OK;
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: exoskeleton %s name '%s' is longer than %d characters; shorten it",
                   c->exo->source, line, what, name, CADIN_OSIM_NAME - 1);
}

static hexi_status clash(const name_check *c, const char *what, const char *name, int line, const char *with) {
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: exoskeleton %s '%s' has the name of %s; rename the exoskeleton's part",
                   c->exo->source, line, what, name, with);
}

static void fill_axis(cadin_osim_axis *ax, const double u[3], const char *coord, int line) {
  memset(ax, 0, sizeof *ax);
  hexi_v3_copy(ax->axis, u);
  ax->function.line = line;
  if (coord) {
    snprintf(ax->coordinate, sizeof ax->coordinate, "%s", coord);
    ax->function.type = CADIN_OSIM_LINEAR;
    ax->function.slope = 1.0;
  } else {
    ax->function.type = CADIN_OSIM_CONSTANT;
  }
}

/* Two unit vectors completing u (unit) to an orthonormal basis. */
static void complete_basis(const double u[3], double v[3], double w[3]) {
  double t[3] = {0, 0, 0};
  t[fabs(u[0]) < 0.6 ? 0 : (fabs(u[1]) < 0.6 ? 1 : 2)] = 1.0;
  hexi_v3_cross(v, u, t);
  hexi_v3_normalize(v);
  hexi_v3_cross(w, u, v);
}

static void set_coord(cadin_osim_coordinate *k, const char *name, const char *joint, int line, int rotational,
                      double value, double lo, double hi, int locked) {
  memset(k, 0, sizeof *k);
  snprintf(k->name, sizeof k->name, "%s", name);
  snprintf(k->joint, sizeof k->joint, "%s", joint);
  k->line = line;
  k->motion = rotational ? CADIN_OSIM_ROTATIONAL : CADIN_OSIM_TRANSLATIONAL;
  k->default_value = value;
  k->range[0] = lo;
  k->range[1] = hi;
  k->locked = locked;
}

static int spec_body(const cadin_osim_model *s, int nb, const char *name) {
  for (int i = 0; i < nb; i++)
    if (!strcmp(s->body[i].name, name)) return i;
  return -1;
}
static int spec_joint(const cadin_osim_joint *j, int nj, const char *name) {
  for (int i = 0; i < nj; i++)
    if (!strcmp(j[i].name, name)) return i;
  return -1;
}
static int spec_coord(const cadin_osim_coordinate *k, int nk, const char *name) {
  for (int i = 0; i < nk; i++)
    if (!strcmp(k[i].name, name)) return i;
  return -1;
}

/* Check a new joint or coordinate name against the human model's (first nhuman) and the new
 * ones before it (nhuman .. n-1). */
static hexi_status check_joint_name(const name_check *c, const cadin_osim_joint *j, int nhuman, int n,
                                    const char *name, int line) {
  hexi_status st = check_len(c, "joint", name, line);
  if (st) return st;
  if (spec_joint(j, nhuman, name) >= 0) return clash(c, "joint", name, line, "a joint of the human model");
  if (spec_joint(j + nhuman, n - nhuman, name) >= 0)
    return clash(c, "joint", name, line, "another exoskeleton joint (root joints are '<segment>" EXO_ROOT_SUFFIX "')");
  return HEXI_OK;
}
static hexi_status check_coord_name(const name_check *c, const cadin_osim_coordinate *k, int nhuman, int n,
                                    const char *name, int line) {
  hexi_status st = check_len(c, "coordinate", name, line);
  if (st) return st;
  if (spec_coord(k, nhuman, name) >= 0) return clash(c, "coordinate", name, line, "a coordinate of the human model");
  if (spec_coord(k + nhuman, n - nhuman, name) >= 0)
    return clash(c, "coordinate", name, line,
                 "another exoskeleton coordinate (root coordinates are '<segment>_tx' .. '<segment>_rz')");
  return HEXI_OK;
}

/* The root joint of segment s to the ground: F at pose0's origin with ground axes, M at the
 * segment origin turned by pose0's rotation, translations along ground x, y, z, then
 * rotations about body-fixed X, Y, Z. */
static hexi_status add_root(const name_check *c, cadin_osim_model *spec, cadin_osim_joint *joint, int *nj,
                            cadin_osim_coordinate *coord, int *nk, const cadin_exo_segment *seg) {
  static const char *const suffix[6] = {"_rx", "_ry", "_rz", "_tx", "_ty", "_tz"};
  static const double unit[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  cadin_osim_joint *j = &joint[*nj];
  char name[2 * CADIN_LABEL_MAX];
  snprintf(name, sizeof name, "%s%s", seg->name, EXO_ROOT_SUFFIX);
  hexi_status st = check_joint_name(c, joint, spec->njoint, *nj, name, seg->line);
  if (st) return st;
  memset(j, 0, sizeof *j);
  snprintf(j->name, sizeof j->name, "%s", name);
  snprintf(j->type_name, sizeof j->type_name, "CustomJoint");
  j->type = CADIN_OSIM_CUSTOM;
  j->line = seg->line;
  snprintf(j->parent.body, sizeof j->parent.body, "ground");
  hexi_v3_copy(j->parent.translation, seg->pose0.p);
  j->parent.line = j->child.line = seg->line;
  snprintf(j->child.body, sizeof j->child.body, "%s", seg->name);
  double Rt[9];
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++) Rt[3 * r + k] = seg->pose0.R[3 * k + r];
  hexi_m3_to_euler_xyz(Rt, j->child.orientation);
  /* coordinates in the order tx, ty, tz, rx, ry, rz */
  static const int order[6] = {3, 4, 5, 0, 1, 2};
  for (int i = 0; i < 6; i++) {
    int a = order[i];
    char cname[2 * CADIN_LABEL_MAX];
    snprintf(cname, sizeof cname, "%s%s", seg->name, suffix[a]);
    st = check_coord_name(c, coord, spec->ncoordinate, *nk, cname, seg->line);
    if (st) return st;
    int rot = a < 3;
    double range = rot ? EXO_RANGE_ROT_RAD : EXO_RANGE_LIN_M;
    set_coord(&coord[*nk], cname, name, seg->line, rot, 0.0, -range, range, 0);
    fill_axis(&j->axis[a], unit[a % 3], cname, seg->line);
    (*nk)++;
  }
  (*nj)++;
  return HEXI_OK;
}

/* Exoskeleton joint ej: F = its origin in the parent segment, M = the child segment frame;
 * one coordinate named after the joint (none when fixed). */
static hexi_status add_joint(const name_check *c, cadin_osim_model *spec, cadin_osim_joint *joint, int *nj,
                             cadin_osim_coordinate *coord, int *nk, const cadin_exo_joint *ej) {
  static const double unit[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  hexi_status st = check_joint_name(c, joint, spec->njoint, *nj, ej->name, ej->line);
  if (st) return st;
  cadin_osim_joint *j = &joint[*nj];
  memset(j, 0, sizeof *j);
  snprintf(j->name, sizeof j->name, "%s", ej->name);
  snprintf(j->type_name, sizeof j->type_name, "CustomJoint");
  j->type = CADIN_OSIM_CUSTOM;
  j->line = ej->line;
  snprintf(j->parent.body, sizeof j->parent.body, "%s", ej->parent);
  snprintf(j->child.body, sizeof j->child.body, "%s", ej->child);
  hexi_v3_copy(j->parent.translation, ej->origin.p);
  hexi_m3_to_euler_xyz(ej->origin.R, j->parent.orientation);
  j->parent.line = j->child.line = ej->line;
  double u[3], v[3], w[3];
  hexi_v3_copy(u, ej->axis);
  if (hexi_v3_normalize(u) == 0.0) hexi_v3_set(u, 1, 0, 0);
  complete_basis(u, v, w);
  const char *cname = ej->type == CADIN_JOINT_FIXED ? NULL : ej->name;
  if (ej->type == CADIN_JOINT_REVOLUTE || ej->type == CADIN_JOINT_CONTINUOUS) {
    fill_axis(&j->axis[0], u, cname, ej->line);
    fill_axis(&j->axis[1], v, NULL, ej->line);
    fill_axis(&j->axis[2], w, NULL, ej->line);
    for (int a = 3; a < 6; a++) fill_axis(&j->axis[a], unit[a - 3], NULL, ej->line);
  } else if (ej->type == CADIN_JOINT_PRISMATIC) {
    for (int a = 0; a < 3; a++) fill_axis(&j->axis[a], unit[a], NULL, ej->line);
    fill_axis(&j->axis[3], u, cname, ej->line);
    fill_axis(&j->axis[4], v, NULL, ej->line);
    fill_axis(&j->axis[5], w, NULL, ej->line);
  } else {
    for (int a = 0; a < 6; a++) fill_axis(&j->axis[a], unit[a % 3], NULL, ej->line);
  }
  if (cname) {
    st = check_coord_name(c, coord, spec->ncoordinate, *nk, cname, ej->line);
    if (st) return st;
    int rot = ej->type != CADIN_JOINT_PRISMATIC;
    double range = rot ? EXO_RANGE_ROT_RAD : EXO_RANGE_LIN_M;
    int limited = ej->has_limits && ej->type != CADIN_JOINT_CONTINUOUS;
    set_coord(&coord[*nk], cname, ej->name, ej->line, rot, ej->value, limited ? ej->lower : -range,
              limited ? ej->upper : range, ej->locked);
    (*nk)++;
  }
  (*nj)++;
  return HEXI_OK;
}

hexi_status body_exo_add(cadin_osim_model *spec, const cadin_exo *exo, hexi_error *err) {
  name_check c = {exo, err};
  int nroot = 0, njc = 0;
  for (int s = 0; s < exo->nsegment; s++) nroot += is_root(exo, s);
  for (int j = 0; j < exo->njoint; j++) njc += exo->joint[j].type != CADIN_JOINT_FIXED;
  int nb = spec->nbody + exo->nsegment, nj = spec->njoint + nroot + exo->njoint,
      nk = spec->ncoordinate + 6 * nroot + njc;
  cadin_osim_body *body = calloc((size_t)nb + 1, sizeof *body);
  cadin_osim_joint *joint = calloc((size_t)nj + 1, sizeof *joint);
  cadin_osim_coordinate *coord = calloc((size_t)nk + 1, sizeof *coord);
  if (!body || !joint || !coord) {
    free(body), free(joint), free(coord);
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory adding exoskeleton '%s' to the model", exo->source);
  }
  /* shallow copies: the human joints' functions stay owned by the same pointers */
  if (spec->nbody) memcpy(body, spec->body, (size_t)spec->nbody * sizeof *body);
  if (spec->njoint) memcpy(joint, spec->joint, (size_t)spec->njoint * sizeof *joint);
  if (spec->ncoordinate) memcpy(coord, spec->coordinate, (size_t)spec->ncoordinate * sizeof *coord);
  hexi_status st = HEXI_OK;
  int ib = spec->nbody, ij = spec->njoint, ik = spec->ncoordinate;
  for (int s = 0; s < exo->nsegment && !st; s++) {
    const cadin_exo_segment *seg = &exo->segment[s];
    st = check_len(&c, "segment", seg->name, seg->line);
    if (!st && (!strcmp(seg->name, "ground") || spec_body(spec, spec->nbody, seg->name) >= 0))
      st = clash(&c, "segment", seg->name, seg->line, "a body of the human model");
    if (st) break;
    cadin_osim_body *b = &body[ib++];
    snprintf(b->name, sizeof b->name, "%s", seg->name);
    b->line = seg->line;
    b->mass = seg->mass;
    hexi_v3_copy(b->mass_center, seg->com);
    /* OpenSim's Ixx Iyy Izz Ixy Ixz Iyz are tensor entries about the mass centre (model.c) */
    const double *I = seg->inertia;
    double in[6] = {I[0], I[4], I[8], I[1], I[2], I[5]};
    memcpy(b->inertia, in, sizeof in);
  }
  for (int s = 0; s < exo->nsegment && !st; s++)
    if (is_root(exo, s)) st = add_root(&c, spec, joint, &ij, coord, &ik, &exo->segment[s]);
  for (int j = 0; j < exo->njoint && !st; j++) st = add_joint(&c, spec, joint, &ij, coord, &ik, &exo->joint[j]);
  if (st) {
    free(body), free(joint), free(coord);
    return st;
  }
  free(spec->body);
  free(spec->joint);
  free(spec->coordinate);
  spec->body = body;
  spec->joint = joint;
  spec->coordinate = coord;
  spec->nbody = nb;
  spec->njoint = nj;
  spec->ncoordinate = nk;
  return HEXI_OK;
}

/* ---------------------------------------------------------------- body_exo_create */

void body_exo_destroy(body_exo *x) {
  if (x) hexi_arena_destroy(x->arena);
}

static hexi_status oom(hexi_error *err) { return hexi_fail(err, HEXI_ECOMPUTE, "out of memory compiling the exoskeleton"); }

/* Root index (into x->root_joint) of model body b, an exoskeleton body; -1 when none. */
static int root_of(const body_exo *x, int b) {
  const body_model *m = x->model;
  int j = m->body_joint[b];
  while (j >= 0 && m->joint_parent[j] != BODY_GROUND) j = m->body_joint[m->joint_parent[j]];
  for (int r = 0; r < x->nroot; r++)
    if (x->root_joint[r] == j) return r;
  return -1;
}

static hexi_status resolve_attach(body_exo *x, const cadin_exo *exo, const cadin_exo_attach *at, int a,
                                  const char *source, hexi_error *err) {
  const body_model *m = x->model;
  int f = -1;
  for (int i = 0; i < exo->nframe && f < 0; i++)
    if (!strcmp(exo->frame[i].name, at->frame)) f = i;
  if (f < 0)
    return hexi_fail(err, HEXI_EINPUT, "%s:%d: attachment '%s' names exoskeleton frame '%s', which %s lacks; use one "
                     "of its frames", source, at->line, at->name, at->frame, exo->source);
  int h = !strcmp(at->body, "ground") ? BODY_GROUND : body_model_body(m, at->body);
  if (h < 0)
    return hexi_fail(err, HEXI_EINPUT, "%s:%d: attachment '%s' names body '%s', which the model lacks", source,
                     at->line, at->name, at->body);
  for (int s = 0; s < x->nsegment; s++)
    if (x->segment_body[s] == h)
      return hexi_fail(err, HEXI_EINPUT, "%s:%d: attachment '%s' ties the exoskeleton to its own segment '%s'; name a "
                       "human body or ground", source, at->line, at->name, at->body);
  int n = 0;
  for (int d = 0; d < 6; d++) n += at->constrain[d] != 0;
  if (n == 0)
    return hexi_fail(err, HEXI_EINPUT, "%s:%d: attachment '%s' constrains no direction; constrain at least one of tx, "
                     "ty, tz, rx, ry, rz", source, at->line, at->name);
  const cadin_exo_frame *fr = &exo->frame[f];
  if (!(x->attach_name[a] = hexi_arena_strdup(x->arena, at->name))) return oom(err);
  x->attach_exo_body[a] = x->segment_body[fr->segment_id];
  x->attach_human_body[a] = h;
  double *E = x->attach_E + 12 * a, *T = x->attach_T + 12 * a;
  hexi_v3_copy(E, fr->pose.p);
  memcpy(E + 3, fr->pose.R, 9 * sizeof *E);
  /* T = H O */
  hexi_m3_vec(T, at->pose.R, at->offset.p);
  hexi_v3_add(T, T, at->pose.p);
  hexi_m3_mul(T + 3, at->pose.R, at->offset.R);
  for (int d = 0; d < 6; d++) x->attach_constrain[6 * a + d] = at->constrain[d] != 0;
  return HEXI_OK;
}

/* Segments, root joints and coordinates of exo in the model (roots first: tx, ty, tz, rx, ry, rz). */
static hexi_status resolve_coordinates(body_exo *x, const cadin_exo *exo, hexi_error *err) {
  const body_model *m = x->model;
  for (int s = 0; s < exo->nsegment; s++) {
    x->segment_body[s] = body_model_body(m, exo->segment[s].name);
    if (x->segment_body[s] < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: exoskeleton segment '%s' is not in model '%s'; add the exoskeleton with "
                       "body_exo_add before compiling", exo->source, exo->segment[s].name, m->name);
  }
  for (int s = 0; s < exo->nsegment; s++) {
    if (!is_root(exo, s)) continue;
    char name[2 * CADIN_LABEL_MAX];
    snprintf(name, sizeof name, "%s%s", exo->segment[s].name, EXO_ROOT_SUFFIX);
    int j = body_model_joint(m, name);
    if (j < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: model '%s' has no root joint '%s'; add the exoskeleton with "
                       "body_exo_add", exo->source, m->name, name);
    x->root_joint[x->nroot] = j;
    x->root_attach[x->nroot++] = -1;
    static const int order[6] = {3, 4, 5, 0, 1, 2};
    for (int i = 0; i < 6; i++) {
      x->coord_rot[x->ncoord] = order[i] < 3;
      x->coord[x->ncoord++] = m->joint_axis_coord[6 * j + order[i]];
    }
  }
  for (int j = 0; j < exo->njoint; j++) {
    if (exo->joint[j].type == CADIN_JOINT_FIXED) continue;
    int c = body_model_coord(m, exo->joint[j].name);
    if (c < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: model '%s' has no coordinate '%s'; add the exoskeleton with "
                       "body_exo_add", exo->source, m->name, exo->joint[j].name);
    x->coord_rot[x->ncoord] = exo->joint[j].type != CADIN_JOINT_PRISMATIC;
    x->coord[x->ncoord++] = c;
  }
  for (int i = 0; i < x->ncoord; i++) x->fitted[x->coord[i]] = !m->coord_locked[x->coord[i]];
  return HEXI_OK;
}

/* The extra columns of the attachments: free, one per constrained direction. */
static hexi_status extra_columns(body_exo *x, hexi_error *err) {
  static const char *const dir_name[6] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  for (int a = 0, k = 0; a < x->nattach; a++)
    for (int d = 0; d < 6; d++) {
      if (!x->attach_constrain[6 * a + d]) continue;
      size_t len = strlen(x->attach_name[a]) + 4;
      char *name = hexi_arena_alloc(x->arena, len, 1);
      if (!name) return oom(err);
      snprintf(name, len, "%s_%s", x->attach_name[a], dir_name[d]);
      body_extra_column col = {name, x->attach_exo_body[a], x->attach_human_body[a], BODY_FREE, 0.0, INFINITY};
      x->extra[k] = col;
      x->extra_attach[k] = a;
      x->extra_dir[k++] = d;
    }
  return HEXI_OK;
}

/* The cables, copied: points in their bodies' frames, constant tensions or series. */
static void copy_cables(body_exo *x, const cadin_exo *exo) {
  int p = 0, k = 0;
  for (int c = 0; c < x->ncable; c++) {
    const cadin_exo_cable *cb = &exo->cable[c];
    x->cable_name[c] = hexi_arena_strdup(x->arena, cb->name);
    x->cable_point_start[c] = p;
    for (int i = 0; i < cb->npoint; i++, p++) {
      x->cable_point_body[p] = x->segment_body[cb->point_segment_id[i]];
      hexi_v3_copy(x->cable_point + 3 * p, cb->point + 3 * i);
    }
    x->cable_tension[c] = cb->nsample ? NAN : cb->tension;
    x->cable_sample_start[c] = k;
    for (int i = 0; i < cb->nsample; i++, k++) {
      x->cable_time[k] = cb->time[i];
      x->cable_force[k] = cb->force[i];
    }
  }
  x->cable_point_start[x->ncable] = p;
  x->cable_sample_start[x->ncable] = k;
}

hexi_status body_exo_create(const body_model *m, const cadin_exo *exo, int nattach, const cadin_exo_attach *attach,
                            const char *source, body_exo **out, hexi_error *err) {
  *out = NULL;
  hexi_arena *ar = hexi_arena_create(0);
  body_exo *x = hexi_arena_alloc(ar, 1, sizeof *x);
  if (!x) {
    hexi_arena_destroy(ar);
    return oom(err);
  }
  x->arena = ar;
  x->model = m;
  int nroot = 0, ncoord = 0, nsample = 0;
  for (int s = 0; s < exo->nsegment; s++) nroot += is_root(exo, s);
  for (int j = 0; j < exo->njoint; j++) ncoord += exo->joint[j].type != CADIN_JOINT_FIXED;
  ncoord += 6 * nroot;
  x->nsegment = exo->nsegment;
  x->nattach = nattach;
  x->ncable = exo->ncable;
  for (int c = 0; c < exo->ncable; c++) {
    x->nload += exo->cable[c].npoint;
    nsample += exo->cable[c].nsample;
  }
  size_t na = (size_t)nattach;
  x->segment_body = hexi_arena_alloc(ar, (size_t)x->nsegment, sizeof *x->segment_body);
  x->fitted = hexi_arena_alloc(ar, (size_t)m->ncoord, sizeof *x->fitted);
  x->root_joint = hexi_arena_alloc(ar, (size_t)nroot, sizeof *x->root_joint);
  x->root_attach = hexi_arena_alloc(ar, (size_t)nroot, sizeof *x->root_attach);
  x->coord = hexi_arena_alloc(ar, (size_t)ncoord, sizeof *x->coord);
  x->coord_rot = hexi_arena_alloc(ar, (size_t)ncoord, sizeof *x->coord_rot);
  x->attach_name = hexi_arena_alloc(ar, na, sizeof *x->attach_name);
  x->attach_exo_body = hexi_arena_alloc(ar, na, sizeof *x->attach_exo_body);
  x->attach_human_body = hexi_arena_alloc(ar, na, sizeof *x->attach_human_body);
  x->attach_E = hexi_arena_alloc(ar, 12 * na, sizeof *x->attach_E);
  x->attach_T = hexi_arena_alloc(ar, 12 * na, sizeof *x->attach_T);
  x->attach_constrain = hexi_arena_alloc(ar, 6 * na, sizeof *x->attach_constrain);
  x->cable_name = hexi_arena_alloc(ar, (size_t)x->ncable, sizeof *x->cable_name);
  x->cable_point_start = hexi_arena_alloc(ar, (size_t)x->ncable + 1, sizeof *x->cable_point_start);
  x->cable_point_body = hexi_arena_alloc(ar, (size_t)x->nload, sizeof *x->cable_point_body);
  x->cable_point = hexi_arena_alloc(ar, 3 * (size_t)x->nload, sizeof *x->cable_point);
  x->cable_tension = hexi_arena_alloc(ar, (size_t)x->ncable, sizeof *x->cable_tension);
  x->cable_sample_start = hexi_arena_alloc(ar, (size_t)x->ncable + 1, sizeof *x->cable_sample_start);
  x->cable_time = hexi_arena_alloc(ar, (size_t)nsample, sizeof *x->cable_time);
  x->cable_force = hexi_arena_alloc(ar, (size_t)nsample, sizeof *x->cable_force);
  hexi_status st = hexi_arena_failed(ar) ? oom(err) : resolve_coordinates(x, exo, err);
  for (int a = 0; a < nattach && !st; a++) st = resolve_attach(x, exo, &attach[a], a, source, err);
  for (int a = 0; a < nattach && !st; a++) {
    int r = root_of(x, x->attach_exo_body[a]);
    if (r >= 0 && x->root_attach[r] < 0) x->root_attach[r] = a;
    for (int d = 0; d < 6; d++) x->nextra += x->attach_constrain[6 * a + d];
  }
  if (!st) {
    x->extra = hexi_arena_alloc(ar, (size_t)x->nextra, sizeof *x->extra);
    x->extra_attach = hexi_arena_alloc(ar, (size_t)x->nextra, sizeof *x->extra_attach);
    x->extra_dir = hexi_arena_alloc(ar, (size_t)x->nextra, sizeof *x->extra_dir);
    st = hexi_arena_failed(ar) ? oom(err) : extra_columns(x, err);
  }
  if (!st) {
    copy_cables(x, exo);
    if (hexi_arena_failed(ar)) st = oom(err);
  }
  if (st) {
    body_exo_destroy(x);
    return st;
  }
  *out = x;
  return HEXI_OK;
}

body_exo_data *body_exo_data_create(const body_exo *x) {
  hexi_arena *ar = hexi_arena_create(0);
  body_exo_data *w = hexi_arena_alloc(ar, 1, sizeof *w);
  if (!w) {
    hexi_arena_destroy(ar);
    return NULL;
  }
  w->arena = ar;
  size_t nc = (size_t)x->ncoord, nr = (size_t)x->nextra, nq = (size_t)x->model->ncoord;
  w->fit = hexi_arena_alloc(ar, nc, sizeof *w->fit);
  w->prev = hexi_arena_alloc(ar, nc, sizeof *w->prev);
  w->J = hexi_arena_alloc(ar, nr * nc, sizeof *w->J);
  w->res = hexi_arena_alloc(ar, nr, sizeof *w->res);
  w->res_try = hexi_arena_alloc(ar, nr, sizeof *w->res_try);
  w->A = hexi_arena_alloc(ar, nc * nc, sizeof *w->A);
  w->g = hexi_arena_alloc(ar, nc, sizeof *w->g);
  w->delta = hexi_arena_alloc(ar, nc, sizeof *w->delta);
  w->q_keep = hexi_arena_alloc(ar, nc, sizeof *w->q_keep);
  w->q_side = hexi_arena_alloc(ar, nq, sizeof *w->q_side);
  w->q_plus = hexi_arena_alloc(ar, nq, sizeof *w->q_plus);
  w->q_minus = hexi_arena_alloc(ar, nq, sizeof *w->q_minus);
  if (hexi_arena_failed(ar)) {
    hexi_arena_destroy(ar);
    return NULL;
  }
  return w;
}

void body_exo_data_destroy(body_exo_data *w) {
  if (w) hexi_arena_destroy(w->arena);
}

void body_exo_data_reset(body_exo_data *w) {
  if (w) w->started = 0;
}

/* ---------------------------------------------------------------- body_exo_place */

/* 1 when joint j is on the path from body b to the ground. */
static int on_path(const body_model *m, int b, int j) {
  for (int jj = m->body_joint[b]; jj >= 0; jj = m->body_joint[m->joint_parent[jj]])
    if (jj == j) return 1;
  return 0;
}

/* d log(exp(delta) Q) / d delta = J_l^-1(phi) for phi = log Q: I - [phi]/2 + k [phi]^2 with
 * k = 1/theta^2 - (1 + cos theta) / (2 theta sin theta) (series 1/12 + theta^2/720 near 0). */
static void log_jacobian(const double phi[3], double Jinv[9]) {
  double theta = hexi_v3_norm(phi), k;
  if (theta < EXO_LOG_SERIES) k = 1.0 / 12.0 + theta * theta / 720.0;
  else k = 1.0 / (theta * theta) - (1.0 + cos(theta)) / (2.0 * theta * sin(theta));
  double P[9] = {0, -phi[2], phi[1], phi[2], 0, -phi[0], -phi[1], phi[0], 0}, P2[9];
  hexi_m3_mul(P2, P, P);
  for (int i = 0; i < 9; i++) Jinv[i] = (i % 4 == 0) - 0.5 * P[i] + k * P2[i];
}

/* Jacobian of the weighted residual with respect to the fitted coordinates (e->J, column-major
 * nextra x nfit), analytically from the joint axes of kin: a unit speed of a coordinate turns
 * (about its rotation axes, through the joint's child-frame origin) or slides (along its
 * translation axes) every body below its joint; E's origin moves with v, E turns with w;
 * translations give R_T^T v, rotations J_l^-1(phi) R_T^T w. Exoskeleton coordinates drive no
 * couplers and no human body. */
static void jacobian(const body_exo *x, body_exo_data *e, const body_kin *kin, int nfit) {
  const body_model *m = x->model;
  int nr = x->nextra;
  memset(e->J, 0, (size_t)nr * (size_t)nfit * sizeof *e->J);
  for (int a = 0, row = 0; a < x->nattach; a++) {
    double pE[3], RE[9], pT[3], RT[9], misfit[6], Jinv[9];
    frame_in_ground(kin, x->attach_exo_body[a], x->attach_E + 12 * a, pE, RE);
    frame_in_ground(kin, x->attach_human_body[a], x->attach_T + 12 * a, pT, RT);
    attach_misfit(x, kin, a, misfit);
    log_jacobian(misfit + 3, Jinv);
    for (int i = 0; i < nfit; i++) {
      int c = x->coord[e->fit[i]], j = m->coord_joint[c];
      if (!on_path(m, x->attach_exo_body[a], j)) continue;
      double v[3] = {0, 0, 0}, w[3] = {0, 0, 0}, r[3], t[3], dT[6];
      for (int ax = 0; ax < 6; ax++) {
        if (m->joint_axis_coord[6 * j + ax] != c) continue;
        double s = kin->joint_rate[6 * j + ax];
        const double *u = kin->joint_axis_g + 18 * j + 3 * ax;
        if (ax < 3) {
          hexi_v3_sub(r, pE, kin->joint_origin + 3 * j);
          hexi_v3_cross(t, u, r);
          hexi_v3_axpy(v, v, s, t);
          hexi_v3_axpy(w, w, s, u);
        } else {
          hexi_v3_axpy(v, v, s, u);
        }
      }
      hexi_m3_tvec(dT, RT, v);
      hexi_m3_tvec(t, RT, w);
      hexi_m3_vec(dT + 3, Jinv, t);
      double *col = e->J + (size_t)i * nr;
      for (int d = 0, k = row; d < 6; d++)
        if (x->attach_constrain[6 * a + d]) col[k++] = d < 3 ? dT[d] : BODY_EXO_FIT_LENGTH_M * dT[d];
    }
    for (int d = 0; d < 6; d++) row += x->attach_constrain[6 * a + d];
  }
}

/* Closed-form first guess: each root segment turned and moved so that its first attachment's
 * E coincides with T, with the other coordinates as in q. kin holds kinematics of q. */
static void first_guess(const body_exo *x, const int *prescribed, double *q, const body_kin *kin) {
  const body_model *m = x->model;
  for (int r = 0; r < x->nroot; r++) {
    int a = x->root_attach[r];
    if (a < 0) continue;
    int j = x->root_joint[r], root = m->joint_child[j];
    double pE[3], RE[9], pT[3], RT[9], d[3], p_rE[3], R_rE[9], R_new[9], p_new[3], R_xyz[9];
    frame_in_ground(kin, x->attach_exo_body[a], x->attach_E + 12 * a, pE, RE);
    frame_in_ground(kin, x->attach_human_body[a], x->attach_T + 12 * a, pT, RT);
    const double *R_root = kin->body_R + 9 * root, *p_root = kin->body_p + 3 * root;
    /* E in the root segment's frame (does not depend on the root coordinates) */
    hexi_m3_tmul(R_rE, R_root, RE);
    hexi_v3_sub(d, pE, p_root);
    hexi_m3_tvec(p_rE, R_root, d);
    /* root pose that puts E on T: R_new R_rE = R_T, p_new + R_new p_rE = p_T */
    hexi_m3_mul_t(R_new, RT, R_rE);
    hexi_m3_vec(d, R_new, p_rE);
    hexi_v3_sub(p_new, pT, d);
    /* R_new = R_xyz(r) R_CM^T (child frame M turned by pose0), p_new = pose0.p + t */
    hexi_m3_mul(R_xyz, R_new, m->joint_child_R + 9 * j);
    double ang[3];
    hexi_m3_to_euler_xyz(R_xyz, ang);
    for (int ax = 0; ax < 6; ax++) {
      int c = m->joint_axis_coord[6 * j + ax];
      if (c < 0 || !x->fitted[c] || (prescribed && prescribed[c])) continue;
      q[c] = ax < 3 ? ang[ax] : p_new[ax - 3] - m->joint_parent_p[3 * j + ax - 3];
    }
  }
}

static double step_size(const body_exo *x, const body_exo_data *e, int nfit, const double *delta) {
  double worst = 0.0;
  for (int i = 0; i < nfit; i++)
    worst = fmax(worst, fabs(delta[i]) * (x->coord_rot[e->fit[i]] ? BODY_EXO_FIT_LENGTH_M : 1.0));
  return worst;
}

static void report_fit(const body_exo *x, const body_kin *kin, int iterations, body_exo_fit *fit) {
  if (!fit) return;
  fit->iterations = iterations;
  fit->max_translation_m = fit->max_rotation_rad = 0.0;
  fit->worst_attach = -1;
  double worst = -1.0;
  for (int a = 0; a < x->nattach; a++) {
    double e[6], w = 0.0;
    attach_misfit(x, kin, a, e);
    for (int d = 0; d < 6; d++) {
      if (!x->attach_constrain[6 * a + d]) continue;
      if (d < 3) fit->max_translation_m = fmax(fit->max_translation_m, fabs(e[d]));
      else fit->max_rotation_rad = fmax(fit->max_rotation_rad, fabs(e[d]));
      double v = d < 3 ? e[d] : BODY_EXO_FIT_LENGTH_M * e[d];
      w += v * v;
    }
    if (w > worst) {
      worst = w;
      fit->worst_attach = a;
    }
  }
}

hexi_status body_exo_place(const body_exo *x, body_exo_data *e, const int *prescribed, double *q, body_kin *kin,
                           body_exo_fit *fit, hexi_error *err) {
  const body_model *m = x->model;
  int nfit = 0, nr = x->nextra;
  for (int i = 0; i < x->ncoord; i++) {
    int c = x->coord[i];
    if (x->fitted[c] && !(prescribed && prescribed[c])) e->fit[nfit++] = i;
  }
  hexi_status st;
  if (e->started)
    for (int i = 0; i < nfit; i++) q[x->coord[e->fit[i]]] = e->prev[e->fit[i]];
  if ((st = body_kinematics(m, q, kin, err))) return st;
  if (!e->started) {
    first_guess(x, prescribed, q, kin);
    if ((st = body_kinematics(m, q, kin, err))) return st;
  }
  int iter = 0;
  if (nfit > 0 && nr > 0) {
    residual(x, kin, e->res);
    double cost = sum_sq(e->res, nr), lambda = EXO_LM_LAMBDA0;
    while (iter < BODY_EXO_FIT_MAX_ITER && cost > EXO_COST_ZERO) {
      iter++;
      jacobian(x, e, kin, nfit);
      for (int i = 0; i < nfit; i++) {
        e->q_keep[i] = q[x->coord[e->fit[i]]];
        double gi = 0.0;
        for (int k = 0; k < nr; k++) gi += e->J[(size_t)i * nr + k] * e->res[k];
        e->g[i] = gi;
      }
      int accepted = 0, done = 0;
      while (!accepted && !done) {
        double dmax = 0.0;
        for (int i = 0; i < nfit; i++)
          for (int l = 0; l <= i; l++) {
            double s = 0.0;
            for (int k = 0; k < nr; k++) s += e->J[(size_t)i * nr + k] * e->J[(size_t)l * nr + k];
            e->A[i * nfit + l] = e->A[l * nfit + i] = s;
          }
        for (int i = 0; i < nfit; i++) dmax = fmax(dmax, e->A[i * nfit + i]);
        for (int i = 0; i < nfit; i++) {
          e->A[i * nfit + i] += lambda * (e->A[i * nfit + i] + EXO_LM_FLOOR * dmax) + DBL_MIN;
          e->delta[i] = -e->g[i];
        }
        int one = 1, info = 0;
        dposv_("L", &nfit, &one, e->A, &nfit, e->delta, &nfit, &info);
        if (info == 0) {
          for (int i = 0; i < nfit; i++) q[x->coord[e->fit[i]]] = e->q_keep[i] + e->delta[i];
          if ((st = body_kinematics(m, q, kin, err))) return st;
          residual(x, kin, e->res_try);
          double cost_try = sum_sq(e->res_try, nr);
          if (isfinite(cost_try) && cost_try < cost) {
            accepted = 1;
            cost = cost_try;
            memcpy(e->res, e->res_try, (size_t)nr * sizeof *e->res);
            lambda = fmax(lambda * EXO_LM_DOWN, EXO_LM_LAMBDA_MIN);
            if (step_size(x, e, nfit, e->delta) < BODY_EXO_FIT_TOL) done = 1;
            break;
          }
        }
        for (int i = 0; i < nfit; i++) q[x->coord[e->fit[i]]] = e->q_keep[i];
        if (step_size(x, e, nfit, e->delta) < BODY_EXO_FIT_TOL && info == 0) done = 1;
        lambda *= EXO_LM_UP;
        if (lambda > EXO_LM_LAMBDA_MAX) done = 1;
      }
      if (!isfinite(cost))
        return hexi_fail(err, HEXI_ECOMPUTE, "placing the exoskeleton: the fit of its coordinates diverged "
                         "(misfit not finite); check the attachments and the human posture");
      if (done) break;
    }
    if ((st = body_kinematics(m, q, kin, err))) return st;
  }
  for (int i = 0; i < nfit; i++) e->prev[e->fit[i]] = q[x->coord[e->fit[i]]];
  for (int i = 0; i < nfit; i++)
    if (!isfinite(q[x->coord[e->fit[i]]]))
      return hexi_fail(err, HEXI_ECOMPUTE, "placing the exoskeleton: coordinate '%s' diverged",
                       m->coord_name[x->coord[e->fit[i]]]);
  e->started = 1;
  report_fit(x, kin, iter, fit);
  return HEXI_OK;
}

/* q + t qd + t^2/2 qdd for the coordinates the placement does not fit, into out; the fitted
 * ones from start (the placement at t = 0, a close first guess). */
static void along_path(const body_exo *x, const int *prescribed, const double *q, const double *qd,
                       const double *qdd, double t, const double *start, double *out) {
  const body_model *m = x->model;
  for (int c = 0; c < m->ncoord; c++) {
    int fitted = x->fitted[c] && !(prescribed && prescribed[c]);
    out[c] = fitted ? start[c] : q[c] + t * qd[c] + 0.5 * t * t * qdd[c];
  }
}

hexi_status body_exo_place_motion(const body_exo *x, body_exo_data *e, const int *prescribed, double *q, double *qd,
                                  double *qdd, body_kin *kin, body_exo_fit *fit, hexi_error *err) {
  const body_model *m = x->model;
  hexi_status st = body_exo_place(x, e, prescribed, q, kin, fit, err);
  if (st) return st;
  const double h = BODY_EXO_RATE_STEP_S;
  size_t bytes = (size_t)m->ncoord * sizeof *q;
  memcpy(e->q_side, q, bytes);
  /* both side placements start from the placement at q (e->prev) */
  along_path(x, prescribed, q, qd, qdd, h, e->q_side, e->q_plus);
  if ((st = body_exo_place(x, e, prescribed, e->q_plus, kin, NULL, err))) return st;
  for (int i = 0; i < x->ncoord; i++) e->prev[i] = e->q_side[x->coord[i]];
  along_path(x, prescribed, q, qd, qdd, -h, e->q_side, e->q_minus);
  if ((st = body_exo_place(x, e, prescribed, e->q_minus, kin, NULL, err))) return st;
  for (int i = 0; i < x->ncoord; i++) {
    int c = x->coord[i];
    e->prev[i] = e->q_side[c]; /* the next frame starts from this frame's placement */
    if (!x->fitted[c] || (prescribed && prescribed[c])) continue;
    qd[c] = (e->q_plus[c] - e->q_minus[c]) / (2.0 * h);
    qdd[c] = (e->q_plus[c] - 2.0 * q[c] + e->q_minus[c]) / (h * h);
  }
  return body_kinematics(m, q, kin, err);
}

/* ---------------------------------------------------------------- equilibrium */

void body_exo_fill(const body_exo *x, body_eq *eq, const body_kin *kin, const body_dyn *dyn,
                     int first_extra) {
  static const double zero[3] = {0, 0, 0};
  for (int k = 0; k < x->nextra; k++) {
    int a = x->extra_attach[k], d = x->extra_dir[k];
    double pE[3], RE[9], pT[3], RT[9], u[3];
    frame_in_ground(kin, x->attach_exo_body[a], x->attach_E + 12 * a, pE, RE);
    frame_in_ground(kin, x->attach_human_body[a], x->attach_T + 12 * a, pT, RT);
    int ax = d % 3;
    hexi_v3_set(u, RT[ax], RT[3 + ax], RT[6 + ax]); /* T's axis in ground */
    body_eq_set_extra(eq, dyn, first_extra + k, d < 3 ? u : zero, pE, d < 3 ? zero : u);
  }
}

void body_exo_reaction(const body_exo *x, const body_eq *eq, const double *f, int first_extra, int k,
                         double force[3], double moment[3]) {
  /* A force column along u at E's origin puts (u, (E - com) x u) on the exoskeleton body's
   * block, a moment column (0, u): the forces sum to the reaction force, and the moment
   * about E's origin is the sum of the moment columns' entries alone. */
  hexi_v3_set(force, 0, 0, 0);
  hexi_v3_set(moment, 0, 0, 0);
  int body = x->attach_exo_body[k];
  for (int i = 0; i < x->nextra; i++) {
    if (x->extra_attach[i] != k) continue;
    int col = eq->col_extra + first_extra + i, d = x->extra_dir[i];
    for (int e = eq->col_start[col]; e < eq->col_start[col + 1]; e += 6) {
      if (eq->block_body[e / 6] != body) continue;
      if (d < 3) hexi_v3_axpy(force, force, f[col], eq->val + e);
      else hexi_v3_axpy(moment, moment, f[col], eq->val + e + 3);
    }
  }
}

/* Tension of cable c at time t, N: constant, or linear between samples and held beyond. */
static double cable_tension(const body_exo *x, int c, double t) {
  if (!isnan(x->cable_tension[c])) return x->cable_tension[c];
  int k = x->cable_sample_start[c];
  return hexi_interp_linear(x->cable_sample_start[c + 1] - k, x->cable_time + k, x->cable_force + k, 1, t);
}

void body_exo_cable_loads(const body_exo *x, const body_kin *kin, double t, body_load *out) {
  for (int c = 0; c < x->ncable; c++) {
    double tension = cable_tension(x, c, t);
    int start = x->cable_point_start[c], npoint = x->cable_point_start[c + 1] - start;
    for (int i = 0; i < npoint; i++) {
      body_load *ld = &out[start + i];
      ld->body = x->cable_point_body[start + i];
      const double *Rb = kin->body_R + 9 * ld->body;
      hexi_m3_vec(ld->point, Rb, x->cable_point + 3 * (start + i));
      hexi_v3_add(ld->point, ld->point, kin->body_p + 3 * ld->body);
      hexi_v3_set(ld->force, 0, 0, 0);
      hexi_v3_set(ld->torque, 0, 0, 0);
    }
    /* each straight piece pulls both its ends towards each other */
    for (int i = 0; i + 1 < npoint; i++) {
      body_load *a = &out[start + i], *b = &out[start + i + 1];
      double u[3];
      hexi_v3_sub(u, b->point, a->point);
      if (hexi_v3_normalize(u) == 0.0) continue;
      hexi_v3_axpy(a->force, a->force, tension, u);
      hexi_v3_axpy(b->force, b->force, -tension, u);
    }
  }
}
