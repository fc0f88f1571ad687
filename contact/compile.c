/* Compiling a study's interfaces and ground zones into contact nodes (contact.h,
 * contact_model_create): frames sampled on the meshes or read, nodes on the limb put into the
 * human body's frame at the reference pose, strength fields, windows and the columns. */
#include "contact/contact.h"
#include "geom/geom.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A node as gathered before the model's arrays are sized. */
typedef struct node_tmp {
  char name[96];
  int row, col;
  double h[3];      /* in the human body's frame, m */
  double fr[12];    /* contact frame o, n, t, b in the segment's frame */
  double area;      /* m^2, NAN when unknown */
  double gap0;      /* m */
} node_tmp;

/* One interface as gathered. */
typedef struct iface_tmp {
  char name[CADIN_LABEL_MAX];
  int kind, segment, body, rows, cols, line;
  double friction;
  contact_window detect, speed;
  double frame[12], front[3], lateral[3];
  const cadin_strength *strength;
  const cadin_pressure_map *map;
  int ground;
  int node0, nnode;
} iface_tmp;

typedef struct gather {
  const body_model *model;
  const body_kin *kin;
  const cadin_study *spec;
  node_tmp *node;
  int nnode, cap;
  hexi_error *err;
} gather;

static hexi_status oom(gather *g) { return hexi_fail(g->err, HEXI_ECOMPUTE, "%s: out of memory", g->spec->source); }

static node_tmp *push(gather *g) {
  if (g->nnode == g->cap) {
    int cap = g->cap ? 2 * g->cap : 256;
    node_tmp *n = realloc(g->node, (size_t)cap * sizeof *n);
    if (!n) return NULL;
    g->node = n;
    g->cap = cap;
  }
  node_tmp *n = &g->node[g->nnode++];
  memset(n, 0, sizeof *n);
  n->row = n->col = -1;
  n->area = NAN;
  return n;
}

/* Pose of body b at the reference pose (the ground: identity). */
static void pose(const body_kin *kin, int b, double R[9], double p[3]) {
  if (b > BODY_GROUND) {
    memcpy(R, kin->body_R + 9 * b, 9 * sizeof *R);
    hexi_v3_copy(p, kin->body_p + 3 * b);
  } else {
    hexi_m3_identity(R);
    hexi_v3_set(p, 0, 0, 0);
  }
}

/* x in frame a -> frame b (points), both at the reference pose. */
static void point_between(const body_kin *kin, int from, int to, const double x[3], double out[3]) {
  double Ra[9], pa[3], Rb[9], pb[3], g[3];
  pose(kin, from, Ra, pa);
  pose(kin, to, Rb, pb);
  hexi_m3_vec(g, Ra, x);
  hexi_v3_add(g, g, pa);
  hexi_v3_sub(g, g, pb);
  hexi_m3_tvec(out, Rb, g);
}

static void dir_between(const body_kin *kin, int from, int to, const double v[3], double out[3]) {
  double Ra[9], pa[3], Rb[9], pb[3], g[3];
  pose(kin, from, Ra, pa);
  pose(kin, to, Rb, pb);
  hexi_m3_vec(g, Ra, v);
  hexi_m3_tvec(out, Rb, g);
}

static void pose_apply(const cadin_pose *P, const double x[3], double out[3]) {
  double y[3];
  hexi_m3_vec(y, P->R, x);
  hexi_v3_add(out, y, P->p);
}

/* ------------------------------------------------------------ windows and defaults */

static double or_default(double x, double d) { return isnan(x) ? d : x; }

static void window(contact_window *w, const cadin_detection *det) {
  w->below = or_default(det->below_m, CONTACT_DETECT_BELOW_M);
  w->above = or_default(det->above_m, CONTACT_DETECT_ABOVE_M);
  w->ramp_from = or_default(det->ramp_from, CONTACT_DETECT_RAMP_FROM);
  w->shape = det->ramp == CADIN_RAMP_COSINE ? CONTACT_RAMP_COSINE : CONTACT_RAMP_LINEAR;
}

static void speed_window(contact_window *w, const cadin_speed *sp) {
  w->below = w->above = or_default(sp->limit_mps, CONTACT_SPEED_LIMIT_MPS);
  w->ramp_from = or_default(sp->ramp_from, CONTACT_SPEED_RAMP_FROM);
  w->shape = sp->ramp == CADIN_RAMP_COSINE ? CONTACT_RAMP_COSINE : CONTACT_RAMP_LINEAR;
}

/* The lateral direction of a body of OpenSim's gait models in its own frame: +z for "_r", -z for
 * "_l"; zero when the name gives no side. */
static void lateral_of(const char *name, double lat[3]) {
  size_t n = strlen(name);
  hexi_v3_set(lat, 0, 0, 0);
  if (n >= 2 && name[n - 2] == '_' && (name[n - 1] == 'r' || name[n - 1] == 'R')) lat[2] = 1.0;
  if (n >= 2 && name[n - 2] == '_' && (name[n - 1] == 'l' || name[n - 1] == 'L')) lat[2] = -1.0;
}

/* A unit vector perpendicular to n, as close to hint as possible (hint, else x, else z). */
static void perpendicular(const double n[3], const double hint[3], double t[3]) {
  static const double x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
  const double *try[3] = {hint, x, z};
  for (int k = 0; k < 3; k++) {
    hexi_v3_axpy(t, try[k], -hexi_v3_dot(try[k], n), n);
    if (hexi_v3_normalize(t) > 1e-6) return;
  }
}

/* ------------------------------------------------------------ node sets (planes, ground zones) */

/* The points of a node set in its body's frame, each with its row (along) and column. */
static hexi_status node_set_points(gather *g, const cadin_node_set *s, const char *what, int line, int *rows,
                                   int *cols, double **pts, int **rc, int *npt) {
  *pts = NULL;
  *rc = NULL;
  *npt = 0;
  int n = s->has_line ? s->count : s->has_box ? s->rows * s->cols : s->npoint;
  if (n < 1)
    return hexi_fail(g->err, HEXI_EINPUT, "%s:%d: %s has no nodes; give nodes: {from, to, count}, a box {heel, toe, "
                     "width, rows, cols} or a list of points", g->spec->source, line, what);
  double *p = calloc(3 * (size_t)n, sizeof *p);
  int *r = calloc(2 * (size_t)n, sizeof *r);
  if (!p || !r) {
    free(p);
    free(r);
    return oom(g);
  }
  if (s->has_line) {
    *rows = n;
    *cols = 1;
    for (int k = 0; k < n; k++) {
      double a = n > 1 ? (double)k / (n - 1) : 0.5, d[3];
      hexi_v3_sub(d, s->to, s->from);
      hexi_v3_axpy(p + 3 * k, s->from, a, d);
      r[2 * k] = k;
      r[2 * k + 1] = 0;
    }
  } else if (s->has_box) {
    double along[3], across[3], up[3];
    hexi_v3_copy(up, s->up);
    if (!(hexi_v3_normalize(up) > 0)) hexi_v3_set(up, 0, 1, 0);
    hexi_v3_sub(along, s->toe, s->heel);
    hexi_v3_cross(across, up, along);
    if (!(hexi_v3_normalize(across) > 0)) {
      free(p);
      free(r);
      return hexi_fail(g->err, HEXI_EINPUT, "%s:%d: %s: heel and toe coincide or lie along up; give a heel and a toe "
                       "apart along the foot", g->spec->source, line, what);
    }
    *rows = s->rows;
    *cols = s->cols;
    for (int i = 0, k = 0; i < s->rows; i++)
      for (int j = 0; j < s->cols; j++, k++) {
        double a = s->rows > 1 ? (double)i / (s->rows - 1) : 0.5, b = s->cols > 1 ? (double)j / (s->cols - 1) - 0.5 : 0.0;
        hexi_v3_axpy(p + 3 * k, s->heel, a, along);
        hexi_v3_axpy(p + 3 * k, p + 3 * k, b * s->width_m, across);
        r[2 * k] = i;
        r[2 * k + 1] = j;
      }
  } else {
    *rows = n;
    *cols = 1;
    memcpy(p, s->point, 3 * (size_t)n * sizeof *p);
    for (int k = 0; k < n; k++) r[2 * k] = k;
  }
  *pts = p;
  *rc = r;
  *npt = n;
  return HEXI_OK;
}

/* The nodes of a node set (name, in the body t->body) against a plane of t->segment (origin O,
 * axes n into the body, tangent, binormal): each node's frame is the plane's, its origin the
 * node's foot on the plane at the reference pose. t->frame becomes the plane. */
static hexi_status plane_set(gather *g, const cadin_node_set *set, const char *what, const char *name, int line,
                             const double O[3], const double nrm[3], const double tan[3], const double bin[3],
                             iface_tmp *t) {
  double *pts = NULL;
  int *rc = NULL, n = 0;
  hexi_status st = node_set_points(g, set, what, line, &t->rows, &t->cols, &pts, &rc, &n);
  for (int k = 0; k < n && !st; k++) {
    node_tmp *x = push(g);
    if (!x) {
      st = oom(g);
      break;
    }
    snprintf(x->name, sizeof x->name, "%.80s_N%d", name, k);
    x->row = rc[2 * k];
    x->col = rc[2 * k + 1];
    hexi_v3_copy(x->h, pts + 3 * k);
    double p[3], rel[3];
    point_between(g->kin, t->body, t->segment, x->h, p);
    hexi_v3_sub(rel, p, O);
    x->gap0 = hexi_v3_dot(rel, nrm);
    hexi_v3_axpy(x->fr, p, -x->gap0, nrm);
    hexi_v3_copy(x->fr + 3, nrm);
    hexi_v3_copy(x->fr + 6, tan);
    hexi_v3_copy(x->fr + 9, bin);
  }
  free(pts);
  free(rc);
  hexi_v3_copy(t->frame, O);
  for (int k = 0; k < 3; k++) {
    t->frame[3 + 3 * k] = nrm[k];
    t->frame[4 + 3 * k] = tan[k];
    t->frame[5 + 3 * k] = bin[k];
  }
  return st;
}

/* Nodes of a plane interface: on the body, against the plane given in the segment's frame. */
static hexi_status plane_nodes(gather *g, const cadin_interface *I, iface_tmp *t) {
  const cadin_pose *P = &I->plane;
  double nrm[3] = {P->R[0], P->R[3], P->R[6]}, tan[3] = {P->R[1], P->R[4], P->R[7]}, bin[3] = {P->R[2], P->R[5], P->R[8]};
  return plane_set(g, &I->nodes, "plane interface", I->name, I->line, P->p, nrm, tan, bin, t);
}

/* Nodes of a ground zone: on the body, against the floor plane (t->segment is the ground). */
static hexi_status ground_nodes(gather *g, const cadin_ground_zone *G, iface_tmp *t) {
  double O[3], nrm[3], tan[3], bin[3];
  static const double x_axis[3] = {1, 0, 0};
  for (int k = 0; k < 3; k++) O[k] = or_default(G->floor_point[k], 0.0);
  if (isnan(G->floor_normal[0])) hexi_v3_set(nrm, 0, 1, 0);
  else hexi_v3_copy(nrm, G->floor_normal);
  if (!(hexi_v3_normalize(nrm) > 0))
    return hexi_fail(g->err, HEXI_EINPUT, "%s:%d: ground zone '%s': the floor normal is zero; give floor: {normal: [0, "
                     "1, 0]}", g->spec->source, G->line, G->name);
  perpendicular(nrm, x_axis, tan);
  hexi_v3_cross(bin, nrm, tan);
  return plane_set(g, &G->nodes, "ground zone", G->name, G->line, O, nrm, tan, bin, t);
}

/* ------------------------------------------------------------ sampled surfaces (cuffs, straps, seats) */

/* Load a mesh, move its vertices by P, then (from_body) from body's frame into segment's. */
static hexi_status load_placed(gather *g, const char *path, const char *unit, const cadin_pose *P, int from, int to,
                               hexi_mesh **out) {
  cadin_mesh_options mo = {unit && unit[0] ? unit : NULL, NULL, 0};
  hexi_status st = cadin_mesh_load(path, &mo, out, g->err);
  if (st) return st;
  hexi_mesh *m = *out;
  for (int v = 0; v < m->nvert; v++) {
    double x[3];
    pose_apply(P, m->vert + 3 * v, x);
    if (from != to) point_between(g->kin, from, to, x, m->vert + 3 * v);
    else hexi_v3_copy(m->vert + 3 * v, x);
  }
  if ((st = geom_mesh_prepare(m, g->err))) {
    hexi_mesh_free(m);
    *out = NULL;
  }
  return st;
}

/* Axis of a cuff from its frames (a frames file): direction the mean t, point the least-squares
 * meeting point of the normal lines; front the -n of the frame nearest 0 deg. */
static void axis_from_frames(const hexi_frameset *set, double axis[6], double front[3]) {
  double d[3] = {0, 0, 0}, A[9] = {0}, b[3] = {0, 0, 0}, c[3] = {0, 0, 0};
  int n = set->nframe, best = 0;
  for (int k = 0; k < n; k++) hexi_v3_add(d, d, set->frame[k].t);
  hexi_v3_normalize(d);
  for (int k = 0; k < n; k++) {
    const hexi_frame *f = &set->frame[k];
    hexi_v3_axpy(c, c, 1.0 / n, f->o);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double P = (i == j) - f->n[i] * f->n[j];
        A[3 * i + j] += P;
        b[i] += P * f->o[j];
      }
    if (fabs(f->angle_deg) < fabs(set->frame[best].angle_deg)) best = k;
  }
  /* fix the free direction along d at the centroid */
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) A[3 * i + j] += d[i] * d[j];
    b[i] += d[i] * hexi_v3_dot(d, c);
  }
  double det = hexi_m3_det(A), p[3];
  if (fabs(det) > 1e-12) {
    for (int col = 0; col < 3; col++) {
      double M[9];
      memcpy(M, A, sizeof M);
      for (int i = 0; i < 3; i++) M[3 * i + col] = b[i];
      p[col] = hexi_m3_det(M) / det;
    }
  } else {
    hexi_v3_copy(p, c);
  }
  memcpy(axis, p, 3 * sizeof *p);
  memcpy(axis + 3, d, 3 * sizeof *d);
  double minus_n[3];
  hexi_v3_scale(minus_n, set->frame[best].n, -1.0);
  perpendicular(d, minus_n, front);
}

/* Sample (mesh) or read (frames file) the frames of a cuff, strap or seat, with nodes. */
static hexi_status surface_nodes(gather *g, const cadin_interface *I, iface_tmp *t) {
  hexi_mesh *mesh = NULL, *limb = NULL;
  geom_scene *limb_scene = NULL;
  hexi_frameset set;
  hexi_frameset_init(&set);
  geom_interface_result res;
  memset(&res, 0, sizeof res);
  hexi_status st = HEXI_OK;
  int seat = I->kind == CADIN_INTERFACE_SEAT, limb_from = I->limb_in_segment ? t->segment : t->body;
  geom_interface_options o;
  geom_interface_defaults(&o);
  o.kind = seat ? GEOM_INTERFACE_SEAT : GEOM_INTERFACE_CUFF;
  o.name = I->name;
  if (!isnan(I->every_deg)) o.every_deg = I->every_deg;
  if (!isnan(I->from_deg)) o.from_deg = I->from_deg;
  if (!isnan(I->to_deg)) o.to_deg = I->to_deg;
  if (!isnan(I->spacing_m)) o.spacing = I->spacing_m;
  if (!isnan(I->max_gap_m)) o.max_gap = I->max_gap_m;
  if (I->rows > 0 && I->cols > 0) {
    o.rows = I->rows;
    o.cols = I->cols;
  }
  if (I->has_axis) {
    o.has_axis = 1;
    hexi_v3_copy(o.axis.p, I->axis_point);
    hexi_v3_copy(o.axis.d, I->axis_dir);
  }
  if (I->has_front) {
    o.has_front = 1;
    hexi_v3_copy(o.front, I->front);
  }
  if (I->has_up) hexi_v3_copy(o.up, I->up);
  if (I->has_limb_cone) {
    o.has_limb_cone = 1;
    point_between(g->kin, limb_from, t->segment, I->cone_proximal, o.limb_cone.p_proximal);
    point_between(g->kin, limb_from, t->segment, I->cone_distal, o.limb_cone.p_distal);
    o.limb_cone.radius_proximal = I->cone_radius_proximal;
    o.limb_cone.radius_distal = or_default(I->cone_radius_distal, I->cone_radius_proximal);
    o.limb_cone.aspect = or_default(I->cone_aspect, 1.0);
  }
  o.nthread = 1;
  if (I->limb_mesh[0]) st = load_placed(g, I->limb_mesh, I->limb_unit, &I->limb_pose, limb_from, t->segment, &limb);
  double axis[6] = {0}, front[3] = {1, 0, 0};
  if (!st && I->mesh[0]) {
    st = load_placed(g, I->mesh, I->mesh_unit, &I->mesh_pose, t->segment, t->segment, &mesh);
    if (!st) st = geom_interface_sample(mesh, limb, &o, &res, g->err);
    if (!st) {
      set = res.set;
      memset(&res.set, 0, sizeof res.set);
      memcpy(axis, res.axis.p, 3 * sizeof *axis);
      memcpy(axis + 3, res.axis.d, 3 * sizeof *axis);
      hexi_v3_copy(front, res.stats.ref);
    }
  } else if (!st) {
    st = cadin_frames_read_csv(I->frames_file, &set, g->err);
    if (!st && !set.has_nodes && (limb || I->has_limb_cone)) {
      if (limb) st = geom_scene_create(limb, &limb_scene, g->err);
      geom_limb lb = {limb_scene, limb_scene ? NULL : &o.limb_cone};
      int nmiss = 0, nfar = 0;
      if (!st) st = geom_limb_nodes(&lb, o.max_gap, 1, &set, 0, &nmiss, &nfar, NULL, NULL, 0, g->err);
      if (!st && nmiss + nfar)
        hexi_warn("%s:%d: interface '%s': %d frames of %s missed the limb and %d are farther than %g m from it",
                  g->spec->source, I->line, I->name, nmiss, I->frames_file, nfar, o.max_gap);
    }
    if (!st && set.nframe == 0)
      st = hexi_fail(g->err, HEXI_EINPUT, "%s:%d: interface '%s': %s holds no frames", g->spec->source, I->line,
                     I->name, I->frames_file);
    if (!st && !seat) axis_from_frames(&set, axis, front);
  }
  int maxrow = -1, maxcol = -1;
  for (int k = 0; !st && k < set.nframe; k++) {
    const hexi_frame *f = &set.frame[k];
    node_tmp *x = push(g);
    if (!x) {
      st = oom(g);
      break;
    }
    snprintf(x->name, sizeof x->name, "%s", f->name);
    x->row = f->line;
    x->col = f->node;
    maxrow = f->line > maxrow ? f->line : maxrow;
    maxcol = f->node > maxcol ? f->node : maxcol;
    hexi_v3_copy(x->fr, f->o);
    hexi_v3_copy(x->fr + 3, f->n);
    hexi_v3_copy(x->fr + 6, f->t);
    hexi_v3_copy(x->fr + 9, f->b);
    x->area = f->area > 0 ? f->area : NAN;
    const double *h = f->has_node ? f->h : f->o;
    x->gap0 = f->has_node ? f->gap : 0.0;
    point_between(g->kin, t->segment, t->body, h, x->h);
  }
  if (!st) {
    t->rows = o.rows > 0 ? o.rows : maxrow + 1;
    t->cols = o.cols > 0 ? o.cols : maxcol + 1;
    node_tmp *first = g->node + t->node0;
    int n = g->nnode - t->node0;
    if (seat) {
      /* e1 the mean normal, e2 the mean rear direction across it, origin on the front edge */
      double e1[3] = {0, 0, 0}, e2[3] = {0, 0, 0}, e3[3], c[3] = {0, 0, 0}, area = 0.0;
      for (int k = 0; k < n; k++) {
        hexi_v3_add(e1, e1, first[k].fr + 3);
        hexi_v3_add(e2, e2, first[k].fr + 6);
        hexi_v3_axpy(c, c, 1.0 / n, first[k].fr);
        area += isnan(first[k].area) ? 0.0 : first[k].area / n;
      }
      hexi_v3_normalize(e1);
      perpendicular(e1, e2, e2);
      hexi_v3_cross(e3, e1, e2);
      double front_edge = INFINITY;
      for (int k = 0; k < n; k++) {
        double rel[3];
        hexi_v3_sub(rel, first[k].fr, c);
        front_edge = fmin(front_edge, hexi_v3_dot(rel, e2));
      }
      front_edge -= 0.5 * sqrt(area);
      hexi_v3_axpy(t->frame, c, front_edge, e2);
      for (int k = 0; k < 3; k++) {
        t->frame[3 + 3 * k] = e1[k];
        t->frame[4 + 3 * k] = e2[k];
        t->frame[5 + 3 * k] = e3[k];
      }
    } else {
      /* cuff: origin on the axis at the frames' mean axial position; e1 = -front, e2 the axis */
      const double *p = axis, *d = axis + 3;
      double mean = 0.0, e1[3], e3[3];
      for (int k = 0; k < n; k++) {
        double rel[3];
        hexi_v3_sub(rel, first[k].fr, p);
        mean += hexi_v3_dot(rel, d) / n;
      }
      hexi_v3_axpy(t->frame, p, mean, d);
      /* 0 deg: the body's anterior direction (x of OpenSim's bodies) across the axis, else the sampling's */
      static const double anterior[3] = {1, 0, 0};
      double ant[3], across[3];
      dir_between(g->kin, t->body, t->segment, anterior, ant);
      hexi_v3_axpy(across, ant, -hexi_v3_dot(ant, d), d);
      perpendicular(d, hexi_v3_norm(across) > 0.5 ? across : front, t->front);
      hexi_v3_scale(e1, t->front, -1.0);
      hexi_v3_cross(e3, e1, d);
      for (int k = 0; k < 3; k++) {
        t->frame[3 + 3 * k] = e1[k];
        t->frame[4 + 3 * k] = d[k];
        t->frame[5 + 3 * k] = e3[k];
      }
      lateral_of(g->model->body_name[t->body], t->lateral);
    }
  }
  geom_scene_destroy(limb_scene);
  hexi_frameset_free(&set);
  geom_interface_result_free(&res);
  hexi_mesh_free(mesh);
  hexi_mesh_free(limb);
  return st;
}

/* ------------------------------------------------------------ strengths */

static hexi_status strengths(gather *g, const iface_tmp *t, double bw, double *out) {
  const cadin_strength *s = t->strength;
  const char *src = g->spec->source;
  int line = s->line ? s->line : t->line;
  node_tmp *node = g->node + t->node0;
  for (int k = 0; k < t->nnode; k++) {
    double v;
    switch (s->kind) {
    case CADIN_STRENGTH_CONSTANT: v = s->s0_n; break;
    case CADIN_STRENGTH_BW_FRACTION: v = s->bw_fraction * bw; break;
    case CADIN_STRENGTH_GRADIENT: {
      if (t->rows < 2 || node[k].row < 0)
        return hexi_fail(g->err, HEXI_EINPUT, "%s:%d: '%s': a strength gradient runs over a seat's rows or a line of "
                         "nodes; this interface has %d row(s); give a constant strength or a seat grid", src, line,
                         t->name, t->rows);
      /* eq. 16 numbers a seat's rows i = 1 .. rows from the rear (c1 at the rear row, c2 at the front: the thesis'
       * c1 0.8, c2 1.2 strengthens the front); hexi's seat rows run from the front, so i - 1 = rows - 1 - row.
       * A plane's line of nodes counts from its first node. */
      double c1 = or_default(s->c1, 1.0), c2 = or_default(s->c2, 1.0);
      int i = t->kind == CONTACT_SEAT ? t->rows - 1 - node[k].row : node[k].row;
      v = s->s0_n * (c1 + i * (c2 - c1) / (t->rows - 1));
    } break;
    default: v = t->ground ? CONTACT_GROUND_BW_FRACTION * bw : CONTACT_STRENGTH_N;
    }
    if (!(v >= 0) || !isfinite(v))
      return hexi_fail(g->err, HEXI_EINPUT, "%s:%d: '%s': strength %g N at node %s is negative; give s0 > 0 and c1, c2 "
                       ">= 0", src, line, t->name, v, node[k].name);
    out[k] = v;
  }
  const cadin_pressure_map *pm = t->map;
  if (!pm || !pm->file[0]) return HEXI_OK;
  cadin_pressure_grid grid;
  memset(&grid, 0, sizeof grid);
  hexi_status st = cadin_pressure_map_read(pm->file, or_default(pm->unit_pa, 1000.0), &grid, g->err);
  if (st) return st;
  if (grid.rows != t->rows || grid.cols != t->cols) {
    st = hexi_fail(g->err, HEXI_EINPUT, "%s:%d: '%s': the pressure map %s has %d x %d cells but the seat grid is %d x %d "
                   "(rows x columns); sample the seat with sampling: {grid: %dx%d} or export the mat at the seat's grid",
                   src, pm->line ? pm->line : t->line, t->name, pm->file, grid.rows, grid.cols, t->rows, t->cols,
                   grid.rows, grid.cols);
  } else {
    double threshold = or_default(pm->threshold_pa, 0.0);
    for (int k = 0; k < t->nnode; k++) {
      int r = pm->flip_rows ? t->rows - 1 - node[k].row : node[k].row;
      int c = pm->flip_columns ? t->cols - 1 - node[k].col : node[k].col;
      if (!(grid.pa[(size_t)r * (size_t)grid.cols + (size_t)c] > threshold)) out[k] = 0.0;
    }
  }
  cadin_pressure_grid_free(&grid);
  return st;
}

/* ------------------------------------------------------------ the model */

static hexi_status body_id(gather *g, const char *name, int ground_ok, const char *what, const char *iname, int line,
                           int *id) {
  if (ground_ok && !strcmp(name, "ground")) {
    *id = BODY_GROUND;
    return HEXI_OK;
  }
  *id = body_model_body(g->model, name);
  if (*id > BODY_GROUND) return HEXI_OK;
  return hexi_fail(g->err, HEXI_EINPUT, "%s:%d: '%s': %s '%s' is not a body of the model (with the exoskeleton's "
                   "segments); 'hexi model-info' lists them", g->spec->source, line, iname, what, name);
}

void contact_model_destroy(contact_model *c) {
  if (c) hexi_arena_destroy(c->arena);
}

static hexi_status build(gather *g, iface_tmp *t, int ni, double bw, contact_model **out) {
  hexi_arena *a = hexi_arena_create(0);
  contact_model *c = hexi_arena_alloc(a, 1, sizeof *c);
  if (!c) {
    hexi_arena_destroy(a);
    return oom(g);
  }
  size_t n = (size_t)g->nnode, m = (size_t)ni;
  c->arena = a;
  c->model = g->model;
  c->ninterface = ni;
  c->nnode = g->nnode;
  c->friction_normalised = g->spec->friction_normalised;
  c->iface_name = hexi_arena_alloc(a, m, sizeof *c->iface_name);
  c->iface_kind = hexi_arena_alloc(a, m, sizeof *c->iface_kind);
  c->iface_segment = hexi_arena_alloc(a, m, sizeof *c->iface_segment);
  c->iface_body = hexi_arena_alloc(a, m, sizeof *c->iface_body);
  c->iface_node = hexi_arena_alloc(a, m + 1, sizeof *c->iface_node);
  c->iface_friction = hexi_arena_alloc(a, m, sizeof *c->iface_friction);
  c->iface_detect = hexi_arena_alloc(a, m, sizeof *c->iface_detect);
  c->iface_speed = hexi_arena_alloc(a, m, sizeof *c->iface_speed);
  c->iface_frame = hexi_arena_alloc(a, 12 * m, sizeof *c->iface_frame);
  c->iface_front = hexi_arena_alloc(a, 3 * m, sizeof *c->iface_front);
  c->iface_lateral = hexi_arena_alloc(a, 3 * m, sizeof *c->iface_lateral);
  c->iface_area = hexi_arena_alloc(a, m, sizeof *c->iface_area);
  c->iface_rows = hexi_arena_alloc(a, m, sizeof *c->iface_rows);
  c->iface_cols = hexi_arena_alloc(a, m, sizeof *c->iface_cols);
  c->node_name = hexi_arena_alloc(a, n, sizeof *c->node_name);
  c->node_iface = hexi_arena_alloc(a, n, sizeof *c->node_iface);
  c->node_row = hexi_arena_alloc(a, n, sizeof *c->node_row);
  c->node_col = hexi_arena_alloc(a, n, sizeof *c->node_col);
  c->node_h = hexi_arena_alloc(a, 3 * n, sizeof *c->node_h);
  c->node_frame = hexi_arena_alloc(a, 12 * n, sizeof *c->node_frame);
  c->node_area = hexi_arena_alloc(a, n, sizeof *c->node_area);
  c->node_gap0 = hexi_arena_alloc(a, n, sizeof *c->node_gap0);
  c->node_strength = hexi_arena_alloc(a, n, sizeof *c->node_strength);
  c->nextra = CONTACT_NELEM * g->nnode;
  c->extra = hexi_arena_alloc(a, (size_t)c->nextra, sizeof *c->extra);
  for (size_t i = 0; i < m; i++) c->iface_name[i] = hexi_arena_strdup(a, t[i].name);
  for (size_t k = 0; k < n; k++) c->node_name[k] = hexi_arena_strdup(a, g->node[k].name);
  if (hexi_arena_failed(a)) {
    hexi_arena_destroy(a);
    return oom(g);
  }
  hexi_status st = HEXI_OK;
  for (int i = 0; i < ni && !st; i++) {
    const iface_tmp *x = &t[i];
    c->iface_kind[i] = x->kind;
    c->iface_segment[i] = x->segment;
    c->iface_body[i] = x->body;
    c->iface_node[i] = x->node0;
    c->iface_friction[i] = x->friction;
    c->iface_detect[i] = x->detect;
    c->iface_speed[i] = x->speed;
    memcpy(c->iface_frame + 12 * i, x->frame, sizeof x->frame);
    hexi_v3_copy(c->iface_front + 3 * i, x->front);
    hexi_v3_copy(c->iface_lateral + 3 * i, x->lateral);
    c->iface_rows[i] = x->rows;
    c->iface_cols[i] = x->cols;
    double area = 0.0;
    for (int k = x->node0; k < x->node0 + x->nnode; k++) area += g->node[k].area;
    c->iface_area[i] = area;
    st = strengths(g, x, bw, c->node_strength + x->node0);
  }
  c->iface_node[ni] = g->nnode;
  for (size_t k = 0; k < n && !st; k++) {
    const node_tmp *x = &g->node[k];
    int i = 0;
    while (c->iface_node[i + 1] <= (int)k) i++;
    c->node_iface[k] = i;
    c->node_row[k] = x->row;
    c->node_col[k] = x->col;
    hexi_v3_copy(c->node_h + 3 * k, x->h);
    memcpy(c->node_frame + 12 * k, x->fr, sizeof x->fr);
    c->node_area[k] = x->area;
    c->node_gap0[k] = x->gap0;
    static const char *suffix[CONTACT_NELEM] = {"n", "n+mu_t", "n-mu_t", "n+mu_b", "n-mu_b"};
    for (int e = 0; e < CONTACT_NELEM; e++) {
      body_extra_column *col = &c->extra[CONTACT_NELEM * k + e];
      char name[160];
      snprintf(name, sizeof name, "%s_%s", x->name, suffix[e]);
      col->name = hexi_arena_strdup(a, name);
      col->body_a = c->iface_body[i];
      col->body_b = c->iface_segment[i];
      col->kind = BODY_UNILATERAL;
      col->strength = c->node_strength[k];
      col->upper = INFINITY;
    }
  }
  if (!st && hexi_arena_failed(a)) st = oom(g);
  if (st) hexi_arena_destroy(a);
  else *out = c;
  return st;
}

hexi_status contact_model_create(const body_model *model, const body_kin *kin0, const cadin_study *spec,
                                 double body_weight_n, contact_model **out, hexi_error *err) {
  *out = NULL;
  gather g = {model, kin0, spec, NULL, 0, 0, err};
  int ni = spec->ninterface + spec->nground;
  iface_tmp *t = calloc((size_t)ni + 1, sizeof *t);
  hexi_status st = t ? HEXI_OK : oom(&g);
  for (int i = 0; i < spec->ninterface && !st; i++) {
    const cadin_interface *I = &spec->interface[i];
    iface_tmp *x = &t[i];
    snprintf(x->name, sizeof x->name, "%s", I->name);
    x->line = I->line;
    x->node0 = g.nnode;
    x->friction = or_default(I->friction, CONTACT_FRICTION);
    window(&x->detect, &I->detection);
    speed_window(&x->speed, &I->speed);
    x->strength = &I->strength;
    x->map = &I->pressure_map;
    if ((st = body_id(&g, I->segment, 1, "segment", I->name, I->line, &x->segment)) ||
        (st = body_id(&g, I->body, 0, "body", I->name, I->line, &x->body)))
      break;
    if (x->segment == x->body) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%d: '%s': segment and body are both '%s'; an interface joins an exoskeleton "
                     "segment (or the ground) to a human body", spec->source, I->line, I->name, I->body);
      break;
    }
    switch (I->kind) {
    case CADIN_INTERFACE_PLANE: x->kind = CONTACT_PLANE; st = plane_nodes(&g, I, x); break;
    case CADIN_INTERFACE_SEAT: x->kind = CONTACT_SEAT; st = surface_nodes(&g, I, x); break;
    default: x->kind = CONTACT_CUFF; st = surface_nodes(&g, I, x);
    }
    x->nnode = g.nnode - x->node0;
  }
  for (int i = 0; i < spec->nground && !st; i++) {
    const cadin_ground_zone *G = &spec->ground[i];
    iface_tmp *x = &t[spec->ninterface + i];
    snprintf(x->name, sizeof x->name, "%s", G->name);
    x->line = G->line;
    x->node0 = g.nnode;
    x->kind = CONTACT_GROUND;
    x->ground = 1;
    x->segment = BODY_GROUND;
    x->friction = or_default(G->friction, CONTACT_FRICTION);
    window(&x->detect, &G->detection);
    speed_window(&x->speed, &G->speed);
    x->strength = &G->strength;
    if ((st = body_id(&g, G->body, 0, "body", G->name, G->line, &x->body))) break;
    st = ground_nodes(&g, G, x);
    x->nnode = g.nnode - x->node0;
  }
  if (!st) st = build(&g, t, ni, body_weight_n, out);
  free(t);
  free(g.node);
  return st;
}
