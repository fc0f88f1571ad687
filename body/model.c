/* model.c — compile an OpenSim model specification (cad_in) into the immutable
 * body_model: the ground as body 0, the joint tree in order, names resolved to ids,
 * functions compiled (function.c). Everything that can be wrong with the names and the
 * tree is found here, once, with the file and line it came from. Every array lives in the
 * model's arena.
 */
#include "body/body_internal.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* Relative tolerance on the symmetry of an inertia and on its eigenvalues being
 * non-negative (OpenSim files carry 6 numbers, so only definiteness can be wrong). */
#define INERTIA_TOL 1e-12
/* How far (relative to the trace) the triangle inequality of the principal moments may be
 * broken: room for numbers rounded to a few digits in the file. */
#define INERTIA_TRIANGLE_TOL 1e-3
/* Shortest joint axis accepted before normalising (the file's own unit). */
#define AXIS_MIN_LENGTH 1e-12

typedef struct compiler {
  const cadin_osim_model *spec;
  body_model *m;
  hexi_error *err;
} compiler;

static hexi_status fail_line(compiler *c, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static hexi_status fail_line(compiler *c, int line, const char *fmt, ...) {
  char msg[HEXI_ERR_MSG];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: %s", c->spec->source, line, msg);
}

static int find_name(char **names, int n, const char *name) {
  for (int i = 0; i < n; i++)
    if (!strcmp(names[i], name)) return i;
  return -1;
}

int body_model_body(const body_model *m, const char *name) { return find_name(m->body_name, m->nbody, name); }
int body_model_joint(const body_model *m, const char *name) { return find_name(m->joint_name, m->njoint, name); }
int body_model_coord(const body_model *m, const char *name) { return find_name(m->coord_name, m->ncoord, name); }
int body_model_muscle(const body_model *m, const char *name) { return find_name(m->muscle_name, m->nmuscle, name); }

double body_model_total_mass(const body_model *m) {
  double total = 0;
  for (int b = 0; b < m->nbody; b++) total += m->body_mass[b];
  return total;
}

void body_model_default_q(const body_model *m, double *q) {
  memcpy(q, m->coord_default, (size_t)m->ncoord * sizeof *q);
}

void body_model_destroy(body_model *m) {
  if (m) hexi_arena_destroy(m->arena);
}

/* Compile function f of the specification into the model's next function slot; its id in *id
 * (the room for it was counted by count_funcs). */
static void add_func(compiler *c, const cadin_osim_function *f, int *id) {
  body_model *m = c->m;
  body_func_compile(m, m->nfunc, f);
  *id = m->nfunc++;
}

static char *dup_name(compiler *c, const char *s) { return hexi_arena_strdup(c->m->arena, s); }

/* Functions of the specification and the numbers they need: six per joint, one per coupler,
 * three per moving path point. */
static void count_funcs(const cadin_osim_model *s, int *nfunc, int *ndata) {
  *nfunc = *ndata = 0;
  for (int j = 0; j < s->njoint; j++)
    for (int a = 0; a < 6; a++, ++*nfunc) *ndata += body_func_data_size(&s->joint[j].axis[a].function);
  for (int i = 0; i < s->ncoupler; i++, ++*nfunc) *ndata += body_func_data_size(&s->coupler[i].function);
  for (int i = 0; i < s->nmuscle; i++)
    for (int p = 0; p < s->muscle[i].npoint; p++)
      if (s->muscle[i].point[p].type == CADIN_OSIM_MOVING)
        for (int k = 0; k < 3; k++, ++*nfunc) *ndata += body_func_data_size(&s->muscle[i].point[p].function[k]);
}

#define ALLOC(ptr, count) ((ptr) = hexi_arena_alloc(a, (size_t)(count), sizeof *(ptr)))

static hexi_status alloc_arrays(body_model *m, const cadin_osim_model *spec, hexi_error *err) {
  int nb = m->nbody, nj = m->njoint, nc = m->ncoord, nk = m->ncoupler, nm = m->nmuscle, np = m->npoint, nf, nd;
  hexi_arena *a = m->arena;
  count_funcs(spec, &nf, &nd);
  ALLOC(m->body_name, nb); ALLOC(m->body_mass, nb); ALLOC(m->body_com, 3 * nb); ALLOC(m->body_inertia, 9 * nb);
  ALLOC(m->body_joint, nb);
  ALLOC(m->joint_name, nj); ALLOC(m->joint_type, nj); ALLOC(m->joint_parent, nj); ALLOC(m->joint_child, nj);
  ALLOC(m->joint_parent_p, 3 * nj); ALLOC(m->joint_parent_R, 9 * nj); ALLOC(m->joint_child_p, 3 * nj);
  ALLOC(m->joint_child_R, 9 * nj); ALLOC(m->joint_axis, 18 * nj); ALLOC(m->joint_axis_coord, 6 * nj);
  ALLOC(m->joint_axis_func, 6 * nj);
  ALLOC(m->coord_name, nc); ALLOC(m->coord_joint, nc); ALLOC(m->coord_motion, nc); ALLOC(m->coord_default, nc);
  ALLOC(m->coord_range, 2 * nc); ALLOC(m->coord_locked, nc); ALLOC(m->coord_clamped, nc); ALLOC(m->coord_coupler, nc);
  ALLOC(m->coupler_name, nk); ALLOC(m->coupler_indep, nk); ALLOC(m->coupler_dep, nk); ALLOC(m->coupler_func, nk);
  ALLOC(m->muscle_name, nm); ALLOC(m->muscle_type, nm); ALLOC(m->muscle_max_isometric_force, nm);
  ALLOC(m->muscle_optimal_fiber_length, nm); ALLOC(m->muscle_tendon_slack_length, nm); ALLOC(m->muscle_pennation, nm);
  ALLOC(m->muscle_point_start, nm + 1);
  ALLOC(m->point_name, np); ALLOC(m->point_muscle, np); ALLOC(m->point_type, np); ALLOC(m->point_body, np);
  ALLOC(m->point_location, 3 * np); ALLOC(m->point_coord, 3 * np); ALLOC(m->point_range, 2 * np);
  ALLOC(m->point_func, 3 * np);
  ALLOC(m->func_type, nf); ALLOC(m->func_scale, nf); ALLOC(m->func_npoint, nf); ALLOC(m->func_start, nf + 1);
  ALLOC(m->func_data, nd);
  if (hexi_arena_failed(a)) return hexi_fail(err, HEXI_ECOMPUTE, "out of memory compiling the model");
  return HEXI_OK;
}

/* Inertia (Ixx Iyy Izz Ixy Ixz Iyz) to a symmetric 3 x 3 and check it is positive
 * semi-definite (principal minors, relative to its trace). */
static int inertia_matrix(const double in[6], double I[9]) {
  I[0] = in[0]; I[4] = in[1]; I[8] = in[2];
  I[1] = I[3] = in[3];
  I[2] = I[6] = in[4];
  I[5] = I[7] = in[5];
  double tr = in[0] + in[1] + in[2], tol = INERTIA_TOL * tr * tr;
  if (in[0] < 0 || in[1] < 0 || in[2] < 0) return 0;
  if (in[0] * in[1] - in[3] * in[3] < -tol || in[0] * in[2] - in[4] * in[4] < -tol ||
      in[1] * in[2] - in[5] * in[5] < -tol)
    return 0;
  return hexi_m3_det(I) >= -tol * tr;
}

/* The principal moments of I (from inertia_matrix) obey the triangle inequality, each at most
 * the sum of the other two: the second moments of the mass, tr(I)/2 - I, are positive
 * semi-definite (principal minors, with a tolerance relative to the trace). */
static int inertia_triangle(const double I[9]) {
  double tr = I[0] + I[4] + I[8], h = tr / 2, t = INERTIA_TRIANGLE_TOL;
  double J[9];
  for (int i = 0; i < 9; i++) J[i] = -I[i];
  J[0] += h;
  J[4] += h;
  J[8] += h;
  if (J[0] < -t * tr || J[4] < -t * tr || J[8] < -t * tr) return 0;
  if (J[0] * J[4] - J[1] * J[1] < -t * tr * tr || J[0] * J[8] - J[2] * J[2] < -t * tr * tr ||
      J[4] * J[8] - J[5] * J[5] < -t * tr * tr)
    return 0;
  return hexi_m3_det(J) >= -t * tr * tr * tr;
}

static hexi_status compile_bodies(compiler *c) {
  const cadin_osim_model *s = c->spec;
  body_model *m = c->m;
  if (!(m->body_name[0] = dup_name(c, "ground"))) return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
  m->body_joint[0] = -1;
  for (int b = 0; b < s->nbody; b++) {
    const cadin_osim_body *sb = &s->body[b];
    if (!strcmp(sb->name, "ground") || find_name(m->body_name, b + 1, sb->name) >= 0)
      return fail_line(c, sb->line, "body name '%s' is used twice; give every body its own name", sb->name);
    if (!(m->body_name[b + 1] = dup_name(c, sb->name))) return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
    m->body_mass[b + 1] = sb->mass;
    hexi_v3_copy(m->body_com + 3 * (b + 1), sb->mass_center);
    if (!inertia_matrix(sb->inertia, m->body_inertia + 9 * (b + 1)))
      return fail_line(c, sb->line, "body '%s': inertia %g %g %g %g %g %g kg m^2 is not positive semi-definite",
                       sb->name, sb->inertia[0], sb->inertia[1], sb->inertia[2], sb->inertia[3], sb->inertia[4],
                       sb->inertia[5]);
    if (!inertia_triangle(m->body_inertia + 9 * (b + 1)))
      return fail_line(c, sb->line, "body '%s': inertia %g %g %g %g %g %g kg m^2 breaks the triangle inequality (a "
                       "principal moment exceeds the sum of the other two): no rigid body has it; check the numbers "
                       "(Ixx Iyy Izz Ixy Ixz Iyz, about the mass centre)",
                       sb->name, sb->inertia[0], sb->inertia[1], sb->inertia[2], sb->inertia[3], sb->inertia[4],
                       sb->inertia[5]);
    m->body_joint[b + 1] = -1;
  }
  return HEXI_OK;
}

static hexi_status compile_coordinates(compiler *c) {
  const cadin_osim_model *s = c->spec;
  body_model *m = c->m;
  for (int i = 0; i < s->ncoordinate; i++) {
    const cadin_osim_coordinate *k = &s->coordinate[i];
    if (find_name(m->coord_name, i, k->name) >= 0)
      return fail_line(c, k->line, "coordinate name '%s' is used twice", k->name);
    if (!(m->coord_name[i] = dup_name(c, k->name))) return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
    m->coord_motion[i] = k->motion == CADIN_OSIM_TRANSLATIONAL ? BODY_TRANSLATIONAL
                         : k->motion == CADIN_OSIM_COUPLED     ? BODY_COUPLED
                                                               : BODY_ROTATIONAL;
    m->coord_default[i] = k->default_value;
    m->coord_range[2 * i] = k->range[0];
    m->coord_range[2 * i + 1] = k->range[1];
    m->coord_locked[i] = k->locked;
    m->coord_clamped[i] = k->clamped;
    m->coord_coupler[i] = -1;
    m->coord_joint[i] = -1;
  }
  return HEXI_OK;
}

/* Resolve a body name of the specification (ground included) to an id. */
static int body_id(const body_model *m, const char *name) { return find_name(m->body_name, m->nbody, name); }

static hexi_status compile_joint(compiler *c, const cadin_osim_joint *sj, int j) {
  body_model *m = c->m;
  int parent = body_id(m, sj->parent.body), child = body_id(m, sj->child.body);
  if (parent < 0)
    return fail_line(c, sj->parent.line, "joint '%s': parent frame refers to body '%s', which the model lacks",
                     sj->name, sj->parent.body);
  if (child < 0)
    return fail_line(c, sj->child.line, "joint '%s': child frame refers to body '%s', which the model lacks", sj->name,
                     sj->child.body);
  if (child == BODY_GROUND || child == parent)
    return fail_line(c, sj->line, "joint '%s': the child body '%s' cannot be the ground or the parent", sj->name,
                     sj->child.body);
  if (m->body_joint[child] >= 0)
    return fail_line(c, sj->line, "joint '%s': body '%s' is already the child of joint '%s'; loops are not supported",
                     sj->name, sj->child.body, m->joint_name[m->body_joint[child]]);
  if (!(m->joint_name[j] = dup_name(c, sj->name)) || !(m->joint_type[j] = dup_name(c, sj->type_name)))
    return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
  m->joint_parent[j] = parent;
  m->joint_child[j] = child;
  m->body_joint[child] = j;
  hexi_v3_copy(m->joint_parent_p + 3 * j, sj->parent.translation);
  hexi_m3_from_euler_xyz(sj->parent.orientation, m->joint_parent_R + 9 * j);
  hexi_v3_copy(m->joint_child_p + 3 * j, sj->child.translation);
  hexi_m3_from_euler_xyz(sj->child.orientation, m->joint_child_R + 9 * j);
  for (int a = 0; a < 6; a++) {
    const cadin_osim_axis *ax = &sj->axis[a];
    double *u = m->joint_axis + 18 * j + 3 * a;
    hexi_v3_copy(u, ax->axis);
    if (hexi_v3_normalize(u) < AXIS_MIN_LENGTH)
      return fail_line(c, ax->function.line, "joint '%s': axis %d is zero; give it a direction", sj->name, a + 1);
    int coord = -1;
    if (ax->coordinate[0]) {
      coord = body_model_coord(m, ax->coordinate);
      if (coord < 0)
        return fail_line(c, ax->function.line, "joint '%s': axis %d is driven by coordinate '%s', which the model lacks",
                         sj->name, a + 1, ax->coordinate);
    } else if (ax->function.type != CADIN_OSIM_CONSTANT) {
      return fail_line(c, ax->function.line, "joint '%s': axis %d has a function but no coordinate", sj->name, a + 1);
    }
    m->joint_axis_coord[6 * j + a] = coord;
    add_func(c, &ax->function, &m->joint_axis_func[6 * j + a]);
  }
  return HEXI_OK;
}

/* Joints in tree order: repeatedly take the first joint whose parent is placed. */
static hexi_status compile_joints(compiler *c) {
  const cadin_osim_model *s = c->spec;
  body_model *m = c->m;
  int *done = calloc((size_t)(s->njoint ? s->njoint : 1), sizeof *done);
  char *placed = calloc((size_t)m->nbody, 1);
  hexi_status st = HEXI_OK;
  if (!done || !placed) st = hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
  else placed[BODY_GROUND] = 1;
  for (int j = 0; j < s->njoint && !st; j++) {
    int pick = -1;
    for (int i = 0; i < s->njoint && pick < 0; i++) {
      if (done[i]) continue;
      int parent = body_id(m, s->joint[i].parent.body);
      if (parent < 0 || placed[parent]) pick = i; /* a missing parent is reported by compile_joint */
    }
    if (pick < 0) {
      for (int i = 0; i < s->njoint && pick < 0; i++)
        if (!done[i]) pick = i;
      st = fail_line(c, s->joint[pick].line, "joint '%s': its parent body '%s' is not connected to the ground",
                     s->joint[pick].name, s->joint[pick].parent.body);
      break;
    }
    done[pick] = 1;
    st = compile_joint(c, &s->joint[pick], j);
    if (!st) placed[m->joint_child[j]] = 1;
  }
  for (int b = 1; b < m->nbody && !st; b++)
    if (m->body_joint[b] < 0)
      st = fail_line(c, s->body[b - 1].line, "body '%s' is the child of no joint; connect it with a joint (WeldJoint "
                                            "to fix it)", m->body_name[b]);
  for (int i = 0; i < s->ncoordinate && !st; i++) {
    m->coord_joint[i] = body_model_joint(m, s->coordinate[i].joint);
  }
  free(done);
  free(placed);
  return st;
}

static hexi_status compile_couplers(compiler *c) {
  const cadin_osim_model *s = c->spec;
  body_model *m = c->m;
  for (int i = 0; i < s->ncoupler; i++) {
    const cadin_osim_coupler *k = &s->coupler[i];
    int ind = body_model_coord(m, k->independent), dep = body_model_coord(m, k->dependent);
    if (ind < 0 || dep < 0)
      return fail_line(c, k->line, "CoordinateCouplerConstraint '%s' names coordinate '%s', which the model lacks",
                       k->name, ind < 0 ? k->independent : k->dependent);
    if (ind == dep || m->coord_coupler[dep] >= 0 || m->coord_coupler[ind] >= 0)
      return fail_line(c, k->line, "CoordinateCouplerConstraint '%s': coordinate '%s' is coupled twice or to itself; "
                                   "chains of couplers are not supported", k->name, m->coord_name[dep]);
    if (!(m->coupler_name[i] = dup_name(c, k->name))) return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
    m->coupler_indep[i] = ind;
    m->coupler_dep[i] = dep;
    m->coord_coupler[dep] = i;
    add_func(c, &k->function, &m->coupler_func[i]);
  }
  return HEXI_OK;
}

static hexi_status compile_point(compiler *c, const cadin_osim_muscle *mu, const cadin_osim_path_point *sp, int i,
                                 int p) {
  body_model *m = c->m;
  if (!(m->point_name[p] = dup_name(c, sp->name))) return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
  m->point_muscle[p] = i;
  m->point_type[p] = sp->type == CADIN_OSIM_MOVING        ? BODY_POINT_MOVING
                     : sp->type == CADIN_OSIM_CONDITIONAL ? BODY_POINT_CONDITIONAL
                                                          : BODY_POINT_FIXED;
  m->point_body[p] = body_id(m, sp->body);
  if (m->point_body[p] < 0)
    return fail_line(c, sp->line, "muscle '%s' point '%s' is fixed in body '%s', which the model lacks", mu->name,
                     sp->name, sp->body);
  hexi_v3_copy(m->point_location + 3 * p, sp->location);
  m->point_range[2 * p] = sp->range[0];
  m->point_range[2 * p + 1] = sp->range[1];
  for (int k = 0; k < 3; k++) {
    m->point_coord[3 * p + k] = -1;
    m->point_func[3 * p + k] = -1;
    int uses = (sp->type == CADIN_OSIM_CONDITIONAL && k == 0) || sp->type == CADIN_OSIM_MOVING;
    if (uses && sp->coordinate[k][0]) {
      m->point_coord[3 * p + k] = body_model_coord(m, sp->coordinate[k]);
      if (m->point_coord[3 * p + k] < 0)
        return fail_line(c, sp->line, "muscle '%s' point '%s' depends on coordinate '%s', which the model lacks",
                         mu->name, sp->name, sp->coordinate[k]);
    }
    if (sp->type == CADIN_OSIM_MOVING) add_func(c, &sp->function[k], &m->point_func[3 * p + k]);
  }
  return HEXI_OK;
}

static hexi_status compile_muscles(compiler *c) {
  const cadin_osim_model *s = c->spec;
  body_model *m = c->m;
  int p = 0;
  for (int i = 0; i < s->nmuscle; i++) {
    const cadin_osim_muscle *mu = &s->muscle[i];
    if (find_name(m->muscle_name, i, mu->name) >= 0)
      return fail_line(c, mu->line, "muscle name '%s' is used twice", mu->name);
    if (!(m->muscle_name[i] = dup_name(c, mu->name))) return hexi_fail(c->err, HEXI_ECOMPUTE, "out of memory");
    m->muscle_type[i] = (int)mu->type;
    m->muscle_max_isometric_force[i] = mu->max_isometric_force;
    m->muscle_optimal_fiber_length[i] = mu->optimal_fiber_length;
    m->muscle_tendon_slack_length[i] = mu->tendon_slack_length;
    m->muscle_pennation[i] = mu->pennation_angle_at_optimal;
    m->muscle_point_start[i] = p;
    for (int k = 0; k < mu->npoint; k++, p++) {
      hexi_status st = compile_point(c, mu, &mu->point[k], i, p);
      if (st) return st;
    }
  }
  m->muscle_point_start[s->nmuscle] = p;
  return HEXI_OK;
}

hexi_status body_model_build(const body_model_recipe *r, body_model **model, body_model_built *built,
                             hexi_error *err) {
  *model = NULL;
  cadin_osim_model *osim = NULL;
  hexi_status st = cadin_osim_read(r->osim_path, &osim, err);
  if (!st && built) {
    built->nskipped = osim->nskipped;
    built->scaled = 0;
  }
  if (!st && r->subject) {
    body_scale_report report;
    hexi_error e;
    hexi_error_clear(&e);
    if ((st = body_scale_subject(osim, r->subject, r->ref, &report, &e))) {
      if (r->subject_source) hexi_fail(err, st, "%s: subject: %s", r->subject_source, e.msg);
      else hexi_fail(err, st, "%s", e.msg);
    } else if (built) {
      built->scaled = 1;
      if (built->scale) *built->scale = report;
    }
  }
  if (!st && r->exo) st = body_exo_add(osim, r->exo, err);
  if (!st) st = body_model_compile(osim, model, err);
  cadin_osim_free(osim);
  return st;
}

hexi_status body_model_compile(const cadin_osim_model *spec, body_model **model, hexi_error *err) {
  *model = NULL;
  hexi_arena *arena = hexi_arena_create(0);
  body_model *m = hexi_arena_alloc(arena, 1, sizeof *m);
  if (!m) {
    hexi_arena_destroy(arena);
    return hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  }
  m->arena = arena;
  compiler c = {spec, m, err};
  snprintf(m->source, sizeof m->source, "%s", spec->source);
  snprintf(m->name, sizeof m->name, "%s", spec->name);
  hexi_v3_copy(m->gravity, spec->gravity);
  m->nbody = spec->nbody + 1;
  m->njoint = spec->njoint;
  m->ncoord = spec->ncoordinate;
  m->ncoupler = spec->ncoupler;
  m->nmuscle = spec->nmuscle;
  for (int i = 0; i < spec->nmuscle; i++) m->npoint += spec->muscle[i].npoint;
  hexi_status st = alloc_arrays(m, spec, err);
  if (!st) st = compile_bodies(&c);
  if (!st) st = compile_coordinates(&c);
  if (!st) st = compile_joints(&c);
  if (!st) st = compile_couplers(&c);
  if (!st) st = compile_muscles(&c);
  if (st) {
    body_model_destroy(m);
    return st;
  }
  *model = m;
  return HEXI_OK;
}
