/* osim_read.c — read an OpenSim 4 .osim model (XML, through libxml2) into a
 * cadin_osim_model specification: bodies, joints written as SpatialTransforms,
 * coordinates, coordinate couplers, Thelen2003/Millard2012 muscles with their
 * GeometryPath. Elements that affect the mechanics but are not supported are errors
 * naming the element and its line; elements that do not (display geometry, markers,
 * controllers, probes, contact geometry, appearance) are skipped. See docs/model.md.
 */
#include "cad_in/cad_in.h"
#include "cad_in/xml_private.h"

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* OpenSimDocument Version of the first OpenSim 4 format (joints in a JointSet,
 * PhysicalOffsetFrames, sockets). */
#define OSIM_VERSION_4 30500

typedef struct reader {
  const char *path;
  hexi_error *err;
  cadin_osim_model *m;
  int cap_body, cap_joint, cap_coord, cap_coupler, cap_muscle;
} reader;

static hexi_status fail_at(reader *r, const xmlNode *node, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static hexi_status fail_at(reader *r, const xmlNode *node, const char *fmt, ...) {
  char msg[HEXI_ERR_MSG];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return hexi_fail(r->err, HEXI_EINPUT, "%s:%ld: %s", r->path, node ? xmlGetLineNo(node) : 0L, msg);
}

static int is_elem(const xmlNode *n, const char *name) {
  return n->type == XML_ELEMENT_NODE && (!name || !strcmp((const char *)n->name, name));
}

static const char *elem_name(const xmlNode *n) { return (const char *)n->name; }

/* name="..." attribute into buf (empty when absent). */
static void attr_name(const xmlNode *n, char *buf) {
  xmlChar *v = xmlGetProp(n, (const xmlChar *)"name");
  snprintf(buf, CADIN_OSIM_NAME, "%s", v ? (const char *)v : "");
  xmlFree(v);
}

/* Text of a child element, trimmed, into buf; 0 when the child is absent (a text too long
 * for buf reads as empty, which the callers report as missing). */
static int child_text(const xmlNode *parent, const char *name, char *buf, size_t size) {
  return cadin_xml_child_text(parent, name, buf, size) != 0;
}

/* Last component of an OpenSim socket path ("/bodyset/femur_r" -> "femur_r"). */
static void path_leaf(const char *path, char *buf) {
  const char *s = strrchr(path, '/');
  s = s ? s + 1 : path;
  size_t len = strlen(s);
  if (len >= CADIN_OSIM_NAME) len = CADIN_OSIM_NAME - 1;
  memcpy(buf, s, len);
  buf[len] = 0;
}

/* All numbers in an element's text (malloc'd *out, count *n). */
static hexi_status node_numbers(reader *r, const xmlNode *node, const char *what, double **out, int *n) {
  xmlChar *v = xmlNodeGetContent(node);
  const char *s = v ? (const char *)v : "";
  int cap = 16, cnt = 0;
  double *vals = malloc((size_t)cap * sizeof *vals);
  hexi_status st = HEXI_OK;
  if (!vals) st = hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
  while (!st) {
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') s++;
    if (!*s) break;
    char *end;
    double x = strtod(s, &end);
    if (end == s || !isfinite(x)) {
      st = fail_at(r, node, "<%s> holds '%.20s', not a finite number", what, s);
      break;
    }
    if (cnt == cap) {
      double *grown = realloc(vals, (size_t)(cap *= 2) * sizeof *vals);
      if (!grown) {
        st = hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
        break;
      }
      vals = grown;
    }
    vals[cnt++] = x;
    s = end;
  }
  xmlFree(v);
  if (st) {
    free(vals);
    return st;
  }
  *out = vals;
  *n = cnt;
  return HEXI_OK;
}

/* Exactly n numbers from child element name of parent into out. When the child is
 * absent: an error if required, else out is left as it is. */
static hexi_status child_numbers(reader *r, const xmlNode *parent, const char *owner, const char *name, int n,
                                 double *out, int required) {
  xmlNode *c = cadin_xml_child(parent, name);
  if (!c) {
    if (!required) return HEXI_OK;
    return fail_at(r, parent, "%s has no <%s>; add it (%d number%s)", owner, name, n, n > 1 ? "s" : "");
  }
  double *vals;
  int cnt;
  hexi_status st = node_numbers(r, c, name, &vals, &cnt);
  if (st) return st;
  if (cnt != n) st = fail_at(r, c, "%s: <%s> holds %d numbers, expected %d", owner, name, cnt, n);
  else memcpy(out, vals, (size_t)n * sizeof *out);
  free(vals);
  return st;
}

static hexi_status child_bool(reader *r, const xmlNode *parent, const char *name, int *out) {
  char buf[32];
  if (!child_text(parent, name, buf, sizeof buf)) return HEXI_OK;
  if (!strcasecmp(buf, "true") || !strcmp(buf, "1")) *out = 1;
  else if (!strcasecmp(buf, "false") || !strcmp(buf, "0")) *out = 0;
  else return fail_at(r, cadin_xml_child(parent, name), "<%s> holds '%s', expected true or false", name, buf);
  return HEXI_OK;
}

/* Grow an array of elements by one, zeroed; returns the new element or NULL. */
static void *grow(void **arr, int *n, int *cap, size_t size) {
  if (*n == *cap) {
    int ncap = *cap ? 2 * *cap : 16;
    void *p = realloc(*arr, (size_t)ncap * size);
    if (!p) return NULL;
    *arr = p;
    *cap = ncap;
  }
  void *e = (char *)*arr + (size_t)(*n)++ * size;
  memset(e, 0, size);
  return e;
}

/* ---------------------------------------------------------------- functions */

static const char *const FUNCTIONS_SUPPORTED = "Constant, LinearFunction, SimmSpline, MultiplierFunction";

static int is_function_name(const char *name) {
  static const char *const names[] = {"Constant", "LinearFunction", "SimmSpline", "MultiplierFunction",
                                      "NaturalCubicSpline", "GCVSpline", "PiecewiseLinearFunction",
                                      "PiecewiseConstantFunction", "PolynomialFunction", "StepFunction",
                                      "Sine", "LinearFunctionDeprecated", "FunctionSet", "MultivariatePolynomialFunction",
                                      "ExpressionBasedFunction"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (!strcmp(name, names[i])) return 1;
  return 0;
}

static hexi_status parse_function(reader *r, const xmlNode *node, const char *owner, cadin_osim_function *f);

/* The function held by parent: its first function element, or the element inside
 * an old-style <function> wrapper. NULL when none. */
static xmlNode *function_node(const xmlNode *parent) {
  for (xmlNode *c = parent->children; c; c = c->next) {
    if (!is_elem(c, NULL)) continue;
    if (!strcmp(elem_name(c), "function") || !strcmp(elem_name(c), "coupled_coordinates_function")) {
      for (xmlNode *g = c->children; g; g = g->next)
        if (is_elem(g, NULL)) return g;
      continue;
    }
    if (is_function_name(elem_name(c))) return c;
  }
  return NULL;
}

static hexi_status parse_function(reader *r, const xmlNode *node, const char *owner, cadin_osim_function *f) {
  const char *type = elem_name(node);
  memset(f, 0, sizeof *f);
  f->line = (int)xmlGetLineNo(node);
  if (!strcmp(type, "Constant")) {
    f->type = CADIN_OSIM_CONSTANT;
    return child_numbers(r, node, "Constant", "value", 1, &f->value, 1);
  }
  if (!strcmp(type, "LinearFunction")) {
    double coef[2];
    f->type = CADIN_OSIM_LINEAR;
    hexi_status st = child_numbers(r, node, "LinearFunction", "coefficients", 2, coef, 1);
    f->slope = coef[0];
    f->intercept = coef[1];
    return st;
  }
  if (!strcmp(type, "SimmSpline")) {
    f->type = CADIN_OSIM_SIMMSPLINE;
    xmlNode *xn = cadin_xml_child(node, "x"), *yn = cadin_xml_child(node, "y");
    if (!xn || !yn) return fail_at(r, node, "%s: SimmSpline needs <x> and <y>", owner);
    int nx, ny;
    hexi_status st = node_numbers(r, xn, "x", &f->x, &nx);
    if (st) return st;
    if ((st = node_numbers(r, yn, "y", &f->y, &ny))) return st;
    f->npoint = nx;
    if (nx != ny || nx < 2)
      return fail_at(r, node, "%s: SimmSpline has %d x and %d y values; it needs as many of each, at least 2", owner,
                     nx, ny);
    for (int i = 1; i < nx; i++)
      if (!(f->x[i] > f->x[i - 1]))
        return fail_at(r, xn, "%s: SimmSpline x values must increase strictly (x[%d] = %g after %g)", owner, i,
                       f->x[i], f->x[i - 1]);
    return HEXI_OK;
  }
  if (!strcmp(type, "MultiplierFunction")) {
    f->type = CADIN_OSIM_MULTIPLIER;
    f->scale = 1.0;
    hexi_status st = child_numbers(r, node, "MultiplierFunction", "scale", 1, &f->scale, 0);
    if (st) return st;
    xmlNode *in = function_node(node);
    if (!in) return fail_at(r, node, "%s: MultiplierFunction holds no function", owner);
    f->inner = calloc(1, sizeof *f->inner);
    if (!f->inner) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
    return parse_function(r, in, owner, f->inner);
  }
  return fail_at(r, node, "%s: function type <%s> is not supported (supported: %s); refit it as a SimmSpline", owner,
                 type, FUNCTIONS_SUPPORTED);
}

/* ---------------------------------------------------------------- bodies */

static hexi_status read_bodies(reader *r, const xmlNode *set) {
  xmlNode *objs = cadin_xml_child(set, "objects");
  if (!objs) return HEXI_OK;
  for (xmlNode *n = objs->children; n; n = n->next) {
    if (!is_elem(n, NULL)) continue;
    if (strcmp(elem_name(n), "Body"))
      return fail_at(r, n, "<%s> in the BodySet is not supported (only Body)", elem_name(n));
    cadin_osim_body *b = grow((void **)&r->m->body, &r->m->nbody, &r->cap_body, sizeof *b);
    if (!b) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
    attr_name(n, b->name);
    b->line = (int)xmlGetLineNo(n);
    char owner[CADIN_OSIM_NAME + 16];
    snprintf(owner, sizeof owner, "body '%s'", b->name);
    hexi_status st = child_numbers(r, n, owner, "mass", 1, &b->mass, 1);
    if (!st) st = child_numbers(r, n, owner, "mass_center", 3, b->mass_center, 0);
    if (!st) st = child_numbers(r, n, owner, "inertia", 6, b->inertia, 0);
    if (st) return st;
    if (!(b->mass >= 0)) return fail_at(r, n, "%s has a negative mass (%g kg)", owner, b->mass);
  }
  return HEXI_OK;
}

/* ---------------------------------------------------------------- joints */

/* The SpatialTransform written for joint types other than CustomJoint: which
 * coordinate (index among the joint's, -1 none) drives each of the six axes, and the
 * axis directions, in the joint's parent frame (OpenSim's definitions). */
typedef struct joint_kind {
  const char *name;
  cadin_osim_joint_type type;
  int ncoord;
  int coord[6];
  double axis[6][3];
} joint_kind;

#define AXES_XYZ_XYZ {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}
static const joint_kind JOINT_KINDS[] = {
    {"CustomJoint", CADIN_OSIM_CUSTOM, -1, {0}, AXES_XYZ_XYZ},
    {"WeldJoint", CADIN_OSIM_WELD, 0, {-1, -1, -1, -1, -1, -1}, AXES_XYZ_XYZ},
    {"PinJoint", CADIN_OSIM_PIN, 1, {0, -1, -1, -1, -1, -1}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
    {"SliderJoint", CADIN_OSIM_SLIDER, 1, {-1, -1, -1, 0, -1, -1}, AXES_XYZ_XYZ},
    {"UniversalJoint", CADIN_OSIM_UNIVERSAL, 2, {0, 1, -1, -1, -1, -1}, AXES_XYZ_XYZ},
    {"BallJoint", CADIN_OSIM_BALL, 3, {0, 1, 2, -1, -1, -1}, AXES_XYZ_XYZ},
    {"GimbalJoint", CADIN_OSIM_GIMBAL, 3, {0, 1, 2, -1, -1, -1}, AXES_XYZ_XYZ},
    {"PlanarJoint", CADIN_OSIM_PLANAR, 3, {0, -1, -1, 1, 2, -1}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
    {"FreeJoint", CADIN_OSIM_FREE, 6, {0, 1, 2, 3, 4, 5}, AXES_XYZ_XYZ},
};

static const char *const AXIS_NAMES[6] = {"rotation1", "rotation2", "rotation3",
                                          "translation1", "translation2", "translation3"};

/* Resolve a joint socket (parent or child frame) against the joint's <frames>. */
static hexi_status read_joint_frame(reader *r, const xmlNode *jn, const char *jname, const char *socket,
                                    cadin_osim_frame *fr) {
  char ref[4096], leaf[CADIN_OSIM_NAME];
  xmlNode *sn = cadin_xml_child(jn, socket);
  if (!sn || !child_text(jn, socket, ref, sizeof ref) || !ref[0])
    return fail_at(r, jn, "joint '%s' has no <%s>; name the frame or body it connects", jname, socket);
  fr->line = (int)xmlGetLineNo(sn);
  path_leaf(ref, leaf);
  xmlNode *frames = cadin_xml_child(jn, "frames");
  if (frames)
    for (xmlNode *f = frames->children; f; f = f->next) {
      if (!is_elem(f, NULL)) continue;
      char fname[CADIN_OSIM_NAME];
      attr_name(f, fname);
      if (strcmp(fname, leaf)) continue;
      if (strcmp(elem_name(f), "PhysicalOffsetFrame"))
        return fail_at(r, f, "joint '%s': frame <%s> is not supported (only PhysicalOffsetFrame)", jname,
                       elem_name(f));
      char parent[4096];
      if (!child_text(f, "socket_parent", parent, sizeof parent) || !parent[0])
        return fail_at(r, f, "joint '%s': frame '%s' has no <socket_parent>", jname, fname);
      path_leaf(parent, fr->body);
      for (xmlNode *g = frames->children; g; g = g->next) {
        char gname[CADIN_OSIM_NAME];
        if (!is_elem(g, NULL) || g == f) continue;
        attr_name(g, gname);
        if (!strcmp(gname, fr->body))
          return fail_at(r, f, "joint '%s': frame '%s' is offset from another offset frame ('%s'); only offsets "
                               "from a body are supported", jname, fname, gname);
      }
      hexi_status st = child_numbers(r, f, fname, "translation", 3, fr->translation, 0);
      if (!st) st = child_numbers(r, f, fname, "orientation", 3, fr->orientation, 0);
      fr->line = (int)xmlGetLineNo(cadin_xml_child(f, "socket_parent"));
      return st;
    }
  snprintf(fr->body, sizeof fr->body, "%s", leaf);
  return HEXI_OK;
}

static hexi_status read_transform_axis(reader *r, const xmlNode *tn, const char *jname, cadin_osim_axis *ax) {
  char owner[2 * CADIN_OSIM_NAME + 32], coords[1024];
  xmlChar *an = xmlGetProp(tn, (const xmlChar *)"name");
  snprintf(owner, sizeof owner, "joint '%s' %s", jname, an ? (const char *)an : "TransformAxis");
  xmlFree(an);
  hexi_status st = child_numbers(r, tn, owner, "axis", 3, ax->axis, 1);
  if (st) return st;
  child_text(tn, "coordinates", coords, sizeof coords);
  char extra[CADIN_OSIM_NAME];
  if (sscanf(coords, "%127s %127s", ax->coordinate, extra) == 2)
    return fail_at(r, tn, "%s is driven by several coordinates (%s); only one is supported", owner, coords);
  xmlNode *fn = function_node(tn);
  if (!fn) {
    for (xmlNode *c = tn->children; c; c = c->next)
      if (is_elem(c, NULL) && strcmp(elem_name(c), "axis") && strcmp(elem_name(c), "coordinates"))
        return parse_function(r, c, owner, &ax->function); /* names the unsupported type */
    return fail_at(r, tn, "%s has no function", owner);
  }
  return parse_function(r, fn, owner, &ax->function);
}

static hexi_status read_coordinates(reader *r, const xmlNode *jn, const char *jname, int *first, int *count) {
  *first = r->m->ncoordinate;
  *count = 0;
  xmlNode *cs = cadin_xml_child(jn, "coordinates");
  if (!cs) return HEXI_OK;
  for (xmlNode *c = cs->children; c; c = c->next) {
    if (!is_elem(c, NULL)) continue;
    if (strcmp(elem_name(c), "Coordinate"))
      return fail_at(r, c, "joint '%s': <%s> in coordinates is not supported", jname, elem_name(c));
    cadin_osim_coordinate *k = grow((void **)&r->m->coordinate, &r->m->ncoordinate, &r->cap_coord, sizeof *k);
    if (!k) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
    attr_name(c, k->name);
    snprintf(k->joint, sizeof k->joint, "%s", jname);
    k->line = (int)xmlGetLineNo(c);
    k->motion = (cadin_osim_motion)-1;
    k->range[0] = -INFINITY;
    k->range[1] = INFINITY;
    char owner[CADIN_OSIM_NAME + 16], motion[64];
    snprintf(owner, sizeof owner, "coordinate '%s'", k->name);
    hexi_status st = child_numbers(r, c, owner, "default_value", 1, &k->default_value, 0);
    if (!st) st = child_numbers(r, c, owner, "range", 2, k->range, 0);
    if (!st) st = child_bool(r, c, "locked", &k->locked);
    if (!st) st = child_bool(r, c, "clamped", &k->clamped);
    if (st) return st;
    if (child_text(c, "motion_type", motion, sizeof motion)) {
      if (!strcasecmp(motion, "rotational")) k->motion = CADIN_OSIM_ROTATIONAL;
      else if (!strcasecmp(motion, "translational")) k->motion = CADIN_OSIM_TRANSLATIONAL;
      else if (!strcasecmp(motion, "coupled")) k->motion = CADIN_OSIM_COUPLED;
      else return fail_at(r, cadin_xml_child(c, "motion_type"), "%s: unknown motion_type '%s'", owner, motion);
    }
    if (k->range[0] > k->range[1])
      return fail_at(r, c, "%s: range %g..%g has its minimum above its maximum", owner, k->range[0], k->range[1]);
    (*count)++;
  }
  return HEXI_OK;
}

static hexi_status read_joint(reader *r, const xmlNode *jn, const joint_kind *kind) {
  cadin_osim_joint *j = grow((void **)&r->m->joint, &r->m->njoint, &r->cap_joint, sizeof *j);
  if (!j) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
  attr_name(jn, j->name);
  snprintf(j->type_name, sizeof j->type_name, "%s", kind->name);
  j->type = kind->type;
  j->line = (int)xmlGetLineNo(jn);
  hexi_status st = read_joint_frame(r, jn, j->name, "socket_parent_frame", &j->parent);
  if (!st) st = read_joint_frame(r, jn, j->name, "socket_child_frame", &j->child);
  int first, count;
  if (!st) st = read_coordinates(r, jn, j->name, &first, &count);
  if (st) return st;
  if (kind->type == CADIN_OSIM_CUSTOM) {
    xmlNode *stn = cadin_xml_child(jn, "SpatialTransform");
    if (!stn) return fail_at(r, jn, "CustomJoint '%s' has no SpatialTransform", j->name);
    int seen[6] = {0};
    for (xmlNode *t = stn->children; t; t = t->next) {
      if (!is_elem(t, NULL)) continue;
      if (strcmp(elem_name(t), "TransformAxis"))
        return fail_at(r, t, "joint '%s': <%s> in SpatialTransform is not supported", j->name, elem_name(t));
      xmlChar *an = xmlGetProp(t, (const xmlChar *)"name");
      int k = -1;
      for (int i = 0; i < 6; i++)
        if (an && !strcmp((const char *)an, AXIS_NAMES[i])) k = i;
      xmlFree(an);
      if (k < 0) return fail_at(r, t, "joint '%s': TransformAxis must be named rotation1..3 or translation1..3", j->name);
      seen[k] = 1;
      if ((st = read_transform_axis(r, t, j->name, &j->axis[k]))) return st;
    }
    for (int k = 0; k < 6; k++)
      if (!seen[k]) {
        /* OpenSim fills a missing axis with a zero constant. */
        hexi_v3_copy(j->axis[k].axis, kind->axis[k]);
        j->axis[k].function.type = CADIN_OSIM_CONSTANT;
      }
    return HEXI_OK;
  }
  if (count != kind->ncoord)
    return fail_at(r, jn, "%s '%s' has %d coordinates, expected %d", kind->name, j->name, count, kind->ncoord);
  for (int k = 0; k < 6; k++) {
    cadin_osim_axis *ax = &j->axis[k];
    hexi_v3_copy(ax->axis, kind->axis[k]);
    ax->function.line = j->line;
    if (kind->coord[k] >= 0) {
      snprintf(ax->coordinate, sizeof ax->coordinate, "%s", r->m->coordinate[first + kind->coord[k]].name);
      ax->function.type = CADIN_OSIM_LINEAR;
      ax->function.slope = 1.0;
    } else {
      ax->function.type = CADIN_OSIM_CONSTANT;
    }
  }
  return HEXI_OK;
}

static hexi_status read_joints(reader *r, const xmlNode *set) {
  xmlNode *objs = cadin_xml_child(set, "objects");
  if (!objs) return HEXI_OK;
  for (xmlNode *n = objs->children; n; n = n->next) {
    if (!is_elem(n, NULL)) continue;
    const joint_kind *kind = NULL;
    for (size_t i = 0; i < sizeof JOINT_KINDS / sizeof JOINT_KINDS[0]; i++)
      if (!strcmp(elem_name(n), JOINT_KINDS[i].name)) kind = &JOINT_KINDS[i];
    if (!kind)
      return fail_at(r, n, "joint type <%s> is not supported (supported: CustomJoint, WeldJoint, PinJoint, "
                           "SliderJoint, UniversalJoint, BallJoint, GimbalJoint, PlanarJoint, FreeJoint)",
                     elem_name(n));
    hexi_status st = read_joint(r, n, kind);
    if (st) return st;
  }
  return HEXI_OK;
}

/* Motion type of coordinates without <motion_type>: rotational when they drive a rotation
 * axis, translational when they drive only translations. */
static void derive_motion(cadin_osim_model *m) {
  for (int c = 0; c < m->ncoordinate; c++) {
    cadin_osim_coordinate *k = &m->coordinate[c];
    if ((int)k->motion >= 0) continue;
    int rot = 0, trans = 0;
    for (int j = 0; j < m->njoint; j++)
      for (int a = 0; a < 6; a++)
        if (!strcmp(m->joint[j].axis[a].coordinate, k->name)) *(a < 3 ? &rot : &trans) = 1;
    /* A coordinate that turns any axis is in rad (the knee's also moves the tibia along splines). */
    k->motion = !rot && trans ? CADIN_OSIM_TRANSLATIONAL : CADIN_OSIM_ROTATIONAL;
  }
}

/* ---------------------------------------------------------------- constraints */

static hexi_status read_constraints(reader *r, const xmlNode *set) {
  xmlNode *objs = cadin_xml_child(set, "objects");
  if (!objs) return HEXI_OK;
  for (xmlNode *n = objs->children; n; n = n->next) {
    if (!is_elem(n, NULL)) continue;
    char name[CADIN_OSIM_NAME];
    attr_name(n, name);
    int enforced = 1;
    hexi_status st = child_bool(r, n, "isEnforced", &enforced);
    if (st) return st;
    if (!enforced) {
      r->m->nskipped++;
      continue;
    }
    if (strcmp(elem_name(n), "CoordinateCouplerConstraint"))
      return fail_at(r, n, "constraint <%s> '%s' is not supported (only CoordinateCouplerConstraint); remove it or set "
                           "<isEnforced>false</isEnforced>", elem_name(n), name);
    cadin_osim_coupler *k = grow((void **)&r->m->coupler, &r->m->ncoupler, &r->cap_coupler, sizeof *k);
    if (!k) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
    snprintf(k->name, sizeof k->name, "%s", name);
    k->line = (int)xmlGetLineNo(n);
    char indep[1024], dep[1024], extra[CADIN_OSIM_NAME];
    child_text(n, "independent_coordinate_names", indep, sizeof indep);
    child_text(n, "dependent_coordinate_name", dep, sizeof dep);
    int nind = sscanf(indep, "%127s %127s", k->independent, extra);
    if (nind != 1)
      return fail_at(r, n, "CoordinateCouplerConstraint '%s' has %s independent coordinates; exactly one is supported",
                     name, nind > 1 ? "several" : "no");
    if (sscanf(dep, "%127s", k->dependent) != 1)
      return fail_at(r, n, "CoordinateCouplerConstraint '%s' has no <dependent_coordinate_name>", name);
    xmlNode *fw = cadin_xml_child(n, "coupled_coordinates_function");
    xmlNode *fn = fw ? function_node(fw) : NULL;
    if (fw && !fn)
      for (xmlNode *c = fw->children; c && !fn; c = c->next)
        if (is_elem(c, NULL)) fn = c;
    if (!fn) return fail_at(r, n, "CoordinateCouplerConstraint '%s' has no coupled_coordinates_function", name);
    char owner[CADIN_OSIM_NAME + 32];
    snprintf(owner, sizeof owner, "constraint '%s'", name);
    if ((st = parse_function(r, fn, owner, &k->function))) return st;
  }
  return HEXI_OK;
}

/* ---------------------------------------------------------------- muscles */

static hexi_status read_point(reader *r, const xmlNode *pn, const char *mname, cadin_osim_path_point *p) {
  const char *type = elem_name(pn);
  char ref[4096], owner[2 * CADIN_OSIM_NAME + 32];
  attr_name(pn, p->name);
  p->line = (int)xmlGetLineNo(pn);
  snprintf(owner, sizeof owner, "muscle '%s' point '%s'", mname, p->name);
  if (!strcmp(type, "PathPoint")) p->type = CADIN_OSIM_POINT;
  else if (!strcmp(type, "ConditionalPathPoint")) p->type = CADIN_OSIM_CONDITIONAL;
  else if (!strcmp(type, "MovingPathPoint")) p->type = CADIN_OSIM_MOVING;
  else
    return fail_at(r, pn, "muscle '%s': path point type <%s> is not supported (PathPoint, ConditionalPathPoint, "
                          "MovingPathPoint)", mname, type);
  if (!child_text(pn, "socket_parent_frame", ref, sizeof ref) || !ref[0])
    return fail_at(r, pn, "%s has no <socket_parent_frame>", owner);
  path_leaf(ref, p->body);
  hexi_status st = child_numbers(r, pn, owner, "location", 3, p->location, p->type != CADIN_OSIM_MOVING);
  if (st) return st;
  if (p->type == CADIN_OSIM_CONDITIONAL) {
    if (!child_text(pn, "socket_coordinate", ref, sizeof ref) || !ref[0])
      return fail_at(r, pn, "%s has no <socket_coordinate>", owner);
    path_leaf(ref, p->coordinate[0]);
    return child_numbers(r, pn, owner, "range", 2, p->range, 1);
  }
  if (p->type == CADIN_OSIM_MOVING) {
    static const char *const sock[3] = {"socket_x_coordinate", "socket_y_coordinate", "socket_z_coordinate"};
    static const char *const loc[3] = {"x_location", "y_location", "z_location"};
    for (int k = 0; k < 3; k++) {
      xmlNode *ln = cadin_xml_child(pn, loc[k]);
      xmlNode *fn = ln ? function_node(ln) : NULL;
      if (ln && !fn)
        for (xmlNode *c = ln->children; c && !fn; c = c->next)
          if (is_elem(c, NULL)) fn = c;
      if (!fn) { /* no function: the fixed location */
        p->function[k].type = CADIN_OSIM_CONSTANT;
        p->function[k].value = p->location[k];
        continue;
      }
      if ((st = parse_function(r, fn, owner, &p->function[k]))) return st;
      if (!child_text(pn, sock[k], ref, sizeof ref) || !ref[0]) {
        if (p->function[k].type != CADIN_OSIM_CONSTANT) return fail_at(r, pn, "%s has no <%s>", owner, sock[k]);
      } else {
        path_leaf(ref, p->coordinate[k]);
      }
    }
  }
  return HEXI_OK;
}

static hexi_status read_muscle(reader *r, const xmlNode *n, cadin_osim_muscle_type type) {
  cadin_osim_muscle *mu = grow((void **)&r->m->muscle, &r->m->nmuscle, &r->cap_muscle, sizeof *mu);
  if (!mu) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
  attr_name(n, mu->name);
  mu->line = (int)xmlGetLineNo(n);
  mu->type = type;
  char owner[CADIN_OSIM_NAME + 16];
  snprintf(owner, sizeof owner, "muscle '%s'", mu->name);
  hexi_status st = child_numbers(r, n, owner, "max_isometric_force", 1, &mu->max_isometric_force, 1);
  if (!st) st = child_numbers(r, n, owner, "optimal_fiber_length", 1, &mu->optimal_fiber_length, 1);
  if (!st) st = child_numbers(r, n, owner, "tendon_slack_length", 1, &mu->tendon_slack_length, 1);
  if (!st) st = child_numbers(r, n, owner, "pennation_angle_at_optimal", 1, &mu->pennation_angle_at_optimal, 0);
  if (st) return st;
  if (!(mu->max_isometric_force >= 0) || !(mu->optimal_fiber_length > 0) || !(mu->tendon_slack_length >= 0))
    return fail_at(r, n, "%s: max_isometric_force must be >= 0 N, optimal_fiber_length > 0 m and "
                         "tendon_slack_length >= 0 m", owner);
  xmlNode *gp = cadin_xml_child(n, "GeometryPath");
  if (!gp) return fail_at(r, n, "%s has no GeometryPath", owner);
  xmlNode *wraps = cadin_xml_child(gp, "PathWrapSet");
  xmlNode *wobjs = wraps ? cadin_xml_child(wraps, "objects") : NULL;
  if (wobjs)
    for (xmlNode *w = wobjs->children; w; w = w->next)
      if (is_elem(w, NULL))
        return fail_at(r, w, "%s wraps over an obstacle (<%s>); wrapping surfaces are not supported", owner,
                       elem_name(w));
  xmlNode *pps = cadin_xml_child(gp, "PathPointSet");
  xmlNode *pobjs = pps ? cadin_xml_child(pps, "objects") : NULL;
  int cap = 0;
  if (pobjs)
    for (xmlNode *p = pobjs->children; p; p = p->next) {
      if (!is_elem(p, NULL)) continue;
      cadin_osim_path_point *pt = grow((void **)&mu->point, &mu->npoint, &cap, sizeof *pt);
      if (!pt) return hexi_fail(r->err, HEXI_ECOMPUTE, "out of memory");
      if ((st = read_point(r, p, mu->name, pt))) return st;
    }
  if (mu->npoint < 2) return fail_at(r, gp, "%s has %d path points; a path needs at least 2", owner, mu->npoint);
  return HEXI_OK;
}

static hexi_status read_forces(reader *r, const xmlNode *set) {
  xmlNode *objs = cadin_xml_child(set, "objects");
  if (!objs) return HEXI_OK;
  for (xmlNode *n = objs->children; n; n = n->next) {
    if (!is_elem(n, NULL)) continue;
    hexi_status st;
    if (!strcmp(elem_name(n), "Thelen2003Muscle")) st = read_muscle(r, n, CADIN_OSIM_THELEN2003);
    else if (!strcmp(elem_name(n), "Millard2012EquilibriumMuscle")) st = read_muscle(r, n, CADIN_OSIM_MILLARD2012);
    else {
      char name[CADIN_OSIM_NAME];
      attr_name(n, name);
      st = fail_at(r, n, "force <%s> '%s' is not supported (only Thelen2003Muscle and Millard2012EquilibriumMuscle); "
                         "remove it from the ForceSet", elem_name(n), name);
    }
    if (st) return st;
  }
  return HEXI_OK;
}

/* ---------------------------------------------------------------- model */

/* Model children that do not affect the mechanics hexi computes. */
static int is_skipped_set(const char *name) {
  static const char *const names[] = {"MarkerSet", "ControllerSet", "ProbeSet", "ContactGeometrySet",
                                      "ComponentSet", "AnalysisSet", "WrapObjectSet"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (!strcmp(name, names[i])) return 1;
  return 0;
}

static hexi_status read_units(reader *r, const xmlNode *model) {
  char u[64];
  if (child_text(model, "length_units", u, sizeof u) && strcasecmp(u, "meters") && strcasecmp(u, "m"))
    return fail_at(r, cadin_xml_child(model, "length_units"), "length_units '%s': only meters are supported", u);
  if (child_text(model, "force_units", u, sizeof u) && strcasecmp(u, "N") && strcasecmp(u, "newtons"))
    return fail_at(r, cadin_xml_child(model, "force_units"), "force_units '%s': only N are supported", u);
  return HEXI_OK;
}

static hexi_status read_model(reader *r, xmlDoc *doc) {
  xmlNode *root = xmlDocGetRootElement(doc);
  if (!root || strcmp(elem_name(root), "OpenSimDocument"))
    return fail_at(r, root, "not an OpenSim model: the root element is <%s>, expected <OpenSimDocument>",
                   root ? elem_name(root) : "");
  xmlChar *ver = xmlGetProp(root, (const xmlChar *)"Version");
  long version = ver ? strtol((const char *)ver, NULL, 10) : 0;
  xmlFree(ver);
  if (version < OSIM_VERSION_4)
    return fail_at(r, root, "OpenSimDocument Version %ld is the OpenSim 3 format; open the model in OpenSim 4 and "
                            "save it again", version);
  xmlNode *model = cadin_xml_child(root, "Model");
  if (!model) return fail_at(r, root, "no <Model> element");
  attr_name(model, r->m->name);
  hexi_v3_set(r->m->gravity, 0, -9.80665, 0);
  hexi_status st = read_units(r, model);
  if (!st) st = child_numbers(r, model, "Model", "gravity", 3, r->m->gravity, 0);
  for (xmlNode *n = model->children; n && !st; n = n->next) {
    if (!is_elem(n, NULL)) continue;
    const char *name = elem_name(n);
    if (!strcmp(name, "BodySet")) st = read_bodies(r, n);
    else if (!strcmp(name, "JointSet")) st = read_joints(r, n);
    else if (!strcmp(name, "ConstraintSet")) st = read_constraints(r, n);
    else if (!strcmp(name, "ForceSet")) st = read_forces(r, n);
    else if (is_skipped_set(name)) {
      xmlNode *objs = cadin_xml_child(n, "objects");
      if (objs)
        for (xmlNode *o = objs->children; o; o = o->next) r->m->nskipped += is_elem(o, NULL);
    } else if (strlen(name) > 3 && !strcmp(name + strlen(name) - 3, "Set")) {
      st = fail_at(r, n, "<%s> is not supported; remove it if it does not affect the mechanics", name);
    }
  }
  if (!st) derive_motion(r->m);
  return st;
}

/* Parse from a file (text NULL) or from memory, then read the model. */
static hexi_status parse_and_read(const char *path, const char *text, size_t len, cadin_osim_model **model,
                                  hexi_error *err) {
  *model = NULL;
  xmlDoc *doc = cadin_xml_parse(path, text, len, "OpenSim model", err);
  if (!doc) return err->status ? err->status : HEXI_EINPUT;
  reader r = {path, err, calloc(1, sizeof(cadin_osim_model))};
  hexi_status st;
  if (!r.m) st = hexi_fail(err, HEXI_ECOMPUTE, "out of memory");
  else {
    snprintf(r.m->source, sizeof r.m->source, "%s", path);
    st = read_model(&r, doc);
  }
  xmlFreeDoc(doc);
  if (st) cadin_osim_free(r.m);
  else *model = r.m;
  return st;
}

hexi_status cadin_osim_read(const char *path, cadin_osim_model **model, hexi_error *err) {
  *model = NULL;
  FILE *fp = fopen(path, "rb");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open the model file", path);
  fclose(fp);
  return parse_and_read(path, NULL, 0, model, err);
}

hexi_status cadin_osim_read_memory(const char *text, size_t len, const char *name, cadin_osim_model **model,
                                   hexi_error *err) {
  return parse_and_read(name, text, len, model, err);
}

void cadin_osim_free(cadin_osim_model *m) {
  if (!m) return;
  for (int j = 0; j < m->njoint; j++)
    for (int a = 0; a < 6; a++) cadin_osim_function_clear(&m->joint[j].axis[a].function);
  for (int c = 0; c < m->ncoupler; c++) cadin_osim_function_clear(&m->coupler[c].function);
  for (int i = 0; i < m->nmuscle; i++) {
    for (int p = 0; p < m->muscle[i].npoint; p++)
      for (int k = 0; k < 3; k++) cadin_osim_function_clear(&m->muscle[i].point[p].function[k]);
    free(m->muscle[i].point);
  }
  free(m->body);
  free(m->joint);
  free(m->coordinate);
  free(m->coupler);
  free(m->muscle);
  free(m);
}

double cadin_osim_total_mass(const cadin_osim_model *m) {
  double total = 0;
  for (int b = 0; b < m->nbody; b++) total += m->body[b].mass;
  return total;
}
