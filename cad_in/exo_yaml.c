/* Reader for hexi's YAML exoskeleton description (libfyaml). Schema and
 * units in docs/exoskeleton.md: lengths in the file's length_unit (default m),
 * angles in degrees, mass kg, inertia kg·m^2, tension N, time s. Unknown keys
 * are errors (a typo must not silently drop a part). */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/text_private.h"

#include <libfyaml.h>
#include <stdlib.h>
#include <string.h>

#define DEG (CADIN_PI / 180.0)

typedef struct yctx {
  const char *path;
  cadin_exo *exo;
  double length;   /* metres per length_unit */
  hexi_error *err;
} yctx;

/* 1-based line of a node (a mapping or sequence: of its first scalar). */
static int node_line(struct fy_node *n) {
  while (n) {
    if (fy_node_is_scalar(n)) {
      struct fy_token *t = fy_node_get_scalar_token(n);
      const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
      return m ? m->line + 1 : 0;
    }
    void *it = NULL;
    if (fy_node_is_mapping(n)) {
      struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
      n = p ? fy_node_pair_key(p) : NULL;
    } else {
      n = fy_node_sequence_iterate(n, &it);
    }
  }
  return 0;
}

static hexi_status bad(yctx *c, struct fy_node *n, const char *fmt, const char *a, const char *b) {
  char msg[600];
  snprintf(msg, sizeof msg, fmt, a, b);
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: %s", c->path, node_line(n), msg);
}

static hexi_status number(yctx *c, struct fy_node *n, const char *key, double *x) {
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  if (!s || !cadin_parse_double(s, x)) return bad(c, n, "'%s' needs a finite number, not '%s'", key, s ? s : "a list or map");
  return HEXI_OK;
}

static hexi_status vec3(yctx *c, struct fy_node *n, const char *key, double scale, double x[3]) {
  if (!n || !fy_node_is_sequence(n) || fy_node_sequence_item_count(n) != 3)
    return bad(c, n, "'%s' needs three numbers [x, y, z]%s", key, "");
  for (int k = 0; k < 3; k++) {
    hexi_status st = number(c, fy_node_sequence_get_by_index(n, k), key, &x[k]);
    if (st) return st;
    x[k] *= scale;
  }
  return HEXI_OK;
}

static hexi_status string(yctx *c, struct fy_node *n, const char *key, char *buf, size_t size) {
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  if (!s || !*s || strlen(s) >= size) return bad(c, n, "'%s' needs a name or file name (at most %s characters)", key, size > 200 ? "4095" : "127");
  snprintf(buf, size, "%s", s);
  return HEXI_OK;
}

static hexi_status boolean(yctx *c, struct fy_node *n, const char *key, int *b) {
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : "";
  if (!strcmp(s, "true") || !strcmp(s, "yes")) *b = 1;
  else if (!strcmp(s, "false") || !strcmp(s, "no")) *b = 0;
  else return bad(c, n, "'%s' needs true or false, not '%s'", key, s);
  return HEXI_OK;
}

/* Every key of map must be in allowed (NULL-terminated), and map a mapping. */
static hexi_status keys(yctx *c, struct fy_node *map, const char *what, const char *const *allowed) {
  if (!map || !fy_node_is_mapping(map)) return bad(c, map, "%s must be a map of keys%s", what, "");
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    const char *k = fy_node_get_scalar0(fy_node_pair_key(p));
    int ok = 0;
    for (int i = 0; allowed[i] && !ok; i++) ok = k && !strcmp(k, allowed[i]);
    if (!ok) {
      char list[400] = "";
      for (int i = 0; allowed[i]; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", allowed[i]);
      char what_key[300];
      snprintf(what_key, sizeof what_key, "%.100s: unknown key '%.100s'", what, k ? k : "?");
      return bad(c, fy_node_pair_key(p), "%s; known keys: %s", what_key, list);
    }
  }
  return HEXI_OK;
}

static struct fy_node *get(struct fy_node *map, const char *key) { return fy_node_mapping_lookup_by_string(map, key, FY_NT); }

/* {xyz: [..], rpy: [..]} (both optional) into pose; lengths in length_unit, rpy in degrees. */
static hexi_status pose(yctx *c, struct fy_node *n, const char *key, cadin_pose *out) {
  static const char *const k[] = {"xyz", "rpy", NULL};
  cadin_pose_identity(out);
  if (!n) return HEXI_OK;
  hexi_status st = keys(c, n, key, k);
  double rpy[3] = {0, 0, 0};
  if (!st && get(n, "xyz")) st = vec3(c, get(n, "xyz"), "xyz", c->length, out->p);
  if (!st && get(n, "rpy")) st = vec3(c, get(n, "rpy"), "rpy", DEG, rpy);
  if (!st) cadin_rpy_to_R(rpy, out->R);
  return st;
}

/* Items of a sequence under key (absent: none). */
static hexi_status items(yctx *c, struct fy_node *root, const char *key, struct fy_node **seq, int *n) {
  *seq = get(root, key);
  *n = 0;
  if (!*seq) return HEXI_OK;
  if (!fy_node_is_sequence(*seq)) return bad(c, *seq, "'%s' must be a list (items starting with '-')%s", key, "");
  *n = fy_node_sequence_item_count(*seq);
  return HEXI_OK;
}

static hexi_status read_mesh(yctx *c, struct fy_node *n, cadin_exo_segment *s, cadin_exo_mesh *m) {
  static const char *const k[] = {"file", "unit", "scale", "origin", NULL};
  hexi_status st;
  char name[4096];
  if ((st = keys(c, n, "mesh", k)) || (st = string(c, get(n, "file"), "file", name, sizeof name))) return st;
  if (cadin_path_relative_to(c->path, name, m->file, sizeof m->file) || !cadin_file_exists(m->file))
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: segment '%s': mesh file '%s' not found (looked for %s; relative to this file)",
                     c->path, node_line(n), s->name, name, m->file);
  m->unit[0] = '\0';
  if (get(n, "unit")) {
    if ((st = string(c, get(n, "unit"), "unit", m->unit, sizeof m->unit))) return st;
    if (cadin_unit_scale(m->unit) == 0) return bad(c, get(n, "unit"), "mesh unit '%s' is not one of mm, cm, m, in%s", m->unit, "");
  }
  m->scale[0] = m->scale[1] = m->scale[2] = 1.0;
  if (get(n, "scale") && (st = vec3(c, get(n, "scale"), "scale", 1.0, m->scale))) return st;
  return pose(c, get(n, "origin"), "origin", &m->pose);
}

static hexi_status read_segment(yctx *c, struct fy_node *n, cadin_exo_segment *s) {
  static const char *const k[] = {"name", "mass", "com", "inertia", "pose", "meshes", NULL};
  static const char *const ik[] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz", NULL};
  static const int at[6][2] = {{0, 0}, {4, 4}, {8, 8}, {1, 3}, {2, 6}, {5, 7}};
  hexi_status st;
  s->line = node_line(n);
  if ((st = keys(c, n, "segment", k)) || (st = string(c, get(n, "name"), "name", s->name, sizeof s->name))) return st;
  if (!get(n, "mass") || !get(n, "inertia"))
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: segment '%s' needs mass (kg) and inertia (kg*m^2)", c->path, s->line, s->name);
  if ((st = number(c, get(n, "mass"), "mass", &s->mass))) return st;
  if (get(n, "com") && (st = vec3(c, get(n, "com"), "com", c->length, s->com))) return st;
  struct fy_node *in = get(n, "inertia");
  if ((st = keys(c, in, "inertia", ik))) return st;
  for (int i = 0; i < 6; i++) {
    double v = 0;
    if (i < 3 && !get(in, ik[i]))
      return bad(c, in, "inertia needs %s (kg*m^2, about the mass centre)%s", ik[i], "");
    if (get(in, ik[i]) && (st = number(c, get(in, ik[i]), ik[i], &v))) return st;
    s->inertia[at[i][0]] = s->inertia[at[i][1]] = v;
  }
  s->has_pose0 = get(n, "pose") != NULL;
  if ((st = pose(c, get(n, "pose"), "pose", &s->pose0))) return st;
  struct fy_node *seq;
  if ((st = items(c, n, "meshes", &seq, &s->nmesh))) return st;
  if (s->nmesh && !(s->mesh = calloc((size_t)s->nmesh, sizeof *s->mesh)))
    return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path);
  for (int i = 0; i < s->nmesh; i++)
    if ((st = read_mesh(c, fy_node_sequence_get_by_index(seq, i), s, &s->mesh[i]))) return st;
  return HEXI_OK;
}

static hexi_status read_joint(yctx *c, struct fy_node *n, cadin_exo_joint *j) {
  static const char *const k[] = {"name", "type", "parent", "child", "origin", "axis", "limits", "locked", "value", NULL};
  hexi_status st;
  char type[32];
  j->line = node_line(n);
  if ((st = keys(c, n, "joint", k)) || (st = string(c, get(n, "name"), "name", j->name, sizeof j->name)) ||
      (st = string(c, get(n, "type"), "type", type, sizeof type)) ||
      (st = string(c, get(n, "parent"), "parent", j->parent, sizeof j->parent)) ||
      (st = string(c, get(n, "child"), "child", j->child, sizeof j->child)))
    return st;
  if (!strcmp(type, "fixed")) j->type = CADIN_JOINT_FIXED;
  else if (!strcmp(type, "revolute")) j->type = CADIN_JOINT_REVOLUTE;
  else if (!strcmp(type, "prismatic")) j->type = CADIN_JOINT_PRISMATIC;
  else return bad(c, get(n, "type"), "joint type '%s' is not fixed, revolute or prismatic%s", type, "");
  double unit = j->type == CADIN_JOINT_PRISMATIC ? c->length : DEG;
  if ((st = pose(c, get(n, "origin"), "origin", &j->origin))) return st;
  hexi_v3_set(j->axis, 1, 0, 0);
  if (j->type != CADIN_JOINT_FIXED) {
    if (!get(n, "axis")) return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: joint '%s' needs an axis [x, y, z]", c->path, j->line, j->name);
    if ((st = vec3(c, get(n, "axis"), "axis", 1.0, j->axis))) return st;
  }
  struct fy_node *lim = get(n, "limits");
  if (lim) {
    if (!fy_node_is_sequence(lim) || fy_node_sequence_item_count(lim) != 2)
      return bad(c, lim, "'limits' needs [lower, upper] (%s)%s", j->type == CADIN_JOINT_PRISMATIC ? "length unit" : "deg", "");
    if ((st = number(c, fy_node_sequence_get_by_index(lim, 0), "limits", &j->lower)) ||
        (st = number(c, fy_node_sequence_get_by_index(lim, 1), "limits", &j->upper)))
      return st;
    j->lower *= unit;
    j->upper *= unit;
    j->has_limits = 1;
  }
  if (get(n, "locked") && (st = boolean(c, get(n, "locked"), "locked", &j->locked))) return st;
  if (get(n, "value")) {
    if ((st = number(c, get(n, "value"), "value", &j->value))) return st;
    j->value *= unit;
  }
  return HEXI_OK;
}

static hexi_status read_frame(yctx *c, struct fy_node *n, cadin_exo_frame *f) {
  static const char *const k[] = {"name", "segment", "origin", NULL};
  hexi_status st;
  f->line = node_line(n);
  if ((st = keys(c, n, "frame", k)) || (st = string(c, get(n, "name"), "name", f->name, sizeof f->name)) ||
      (st = string(c, get(n, "segment"), "segment", f->segment, sizeof f->segment)))
    return st;
  return pose(c, get(n, "origin"), "origin", &f->pose);
}

static hexi_status read_cable(yctx *c, struct fy_node *n, cadin_exo_cable *cb) {
  static const char *const k[] = {"name", "points", "tension", "tension_file", NULL};
  static const char *const pk[] = {"segment", "at", NULL};
  hexi_status st;
  cb->line = node_line(n);
  if ((st = keys(c, n, "cable", k)) || (st = string(c, get(n, "name"), "name", cb->name, sizeof cb->name))) return st;
  struct fy_node *seq;
  if ((st = items(c, n, "points", &seq, &cb->npoint))) return st;
  if (cb->npoint < 2)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cable '%s' needs at least 2 points (origin, via points, insertion)", c->path,
                     cb->line, cb->name);
  cb->point_segment = calloc((size_t)cb->npoint, sizeof *cb->point_segment);
  cb->point_segment_id = calloc((size_t)cb->npoint, sizeof *cb->point_segment_id);
  cb->point = calloc((size_t)cb->npoint * 3, sizeof *cb->point);
  if (!cb->point_segment || !cb->point_segment_id || !cb->point) return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path);
  for (int i = 0; i < cb->npoint; i++) {
    struct fy_node *p = fy_node_sequence_get_by_index(seq, i);
    if ((st = keys(c, p, "cable point", pk)) ||
        (st = string(c, get(p, "segment"), "segment", cb->point_segment[i], CADIN_LABEL_MAX)) ||
        (st = vec3(c, get(p, "at"), "at", c->length, cb->point + 3 * i)))
      return st;
  }
  struct fy_node *t = get(n, "tension"), *tf = get(n, "tension_file");
  if (!t == !tf)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cable '%s' needs exactly one of tension (N) or tension_file (CSV time,force)",
                     c->path, cb->line, cb->name);
  if (t) return number(c, t, "tension", &cb->tension);
  char name[4096];
  if ((st = string(c, tf, "tension_file", name, sizeof name))) return st;
  if (cadin_path_relative_to(c->path, name, cb->tension_file, sizeof cb->tension_file))
    return bad(c, tf, "tension_file '%.200s' is too long%s", name, "");
  if (!cadin_file_exists(cb->tension_file))
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cable '%s': tension_file '%s' not found (looked for %s; relative to this file)",
                     c->path, node_line(tf), cb->name, name, cb->tension_file);
  hexi_error csv_err;
  hexi_error_clear(&csv_err);
  if ((st = cadin_tension_csv_read(cb->tension_file, &cb->nsample, &cb->time, &cb->force, &csv_err)))
    return hexi_fail(c->err, st, "%.700s (tension_file of cable '%s', %.200s:%d)", csv_err.msg, cb->name, c->path,
                     node_line(tf));
  return HEXI_OK;
}

/* Parse the file; on a syntax error, the first message libfyaml collected. */
static struct fy_document *parse(const char *path, hexi_error *err) {
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  struct fy_diag *diag = fy_diag_create(&dcfg);
  if (diag) fy_diag_set_collect_errors(diag, true);
  struct fy_parse_cfg cfg = {NULL, FYPCF_QUIET, NULL, diag};
  struct fy_document *doc = fy_document_build_from_file(&cfg, path);
  if (!doc) {
    void *it = NULL;
    struct fy_diag_error *e = diag ? fy_diag_errors_iterate(diag, &it) : NULL;
    if (e) hexi_fail(err, HEXI_EINPUT, "%s:%d: not valid YAML: %s", path, e->line + 1, e->msg);
    else hexi_fail(err, HEXI_EINPUT, "%s: not valid YAML", path);
  }
  if (diag) fy_diag_destroy(diag);
  return doc;
}

hexi_status cadin_exo_read_yaml(const char *path, cadin_exo **out, hexi_error *err) {
  *out = NULL;
  if (!cadin_file_exists(path)) return hexi_fail(err, HEXI_EINPUT, "%s: exoskeleton file not found", path);
  struct fy_document *doc = parse(path, err);
  if (!doc) return HEXI_EINPUT;
  static const char *const k[] = {"name", "length_unit", "segments", "joints", "frames", "cables", NULL};
  yctx c = {path, calloc(1, sizeof(cadin_exo)), 1.0, err};
  struct fy_node *root = fy_document_root(doc), *seq;
  hexi_status st = HEXI_OK;
  if (!c.exo) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  snprintf(c.exo->source, sizeof c.exo->source, "%s", path);
  snprintf(c.exo->format, sizeof c.exo->format, "YAML");
  if ((st = keys(&c, root, "the exoskeleton file", k))) goto done;
  if (get(root, "name") && (st = string(&c, get(root, "name"), "name", c.exo->name, sizeof c.exo->name))) goto done;
  if (get(root, "length_unit")) {
    char u[16];
    if ((st = string(&c, get(root, "length_unit"), "length_unit", u, sizeof u))) goto done;
    if (!(c.length = cadin_unit_scale(u))) {
      st = bad(&c, get(root, "length_unit"), "length_unit '%s' is not one of mm, cm, m, in%s", u, "");
      goto done;
    }
  }
  int n;
  if ((st = items(&c, root, "segments", &seq, &n))) goto done;
  if (n && !(c.exo->segment = calloc((size_t)n, sizeof *c.exo->segment))) goto oom;
  for (; c.exo->nsegment < n; c.exo->nsegment++)
    if ((st = read_segment(&c, fy_node_sequence_get_by_index(seq, c.exo->nsegment), &c.exo->segment[c.exo->nsegment]))) {
      c.exo->nsegment++;
      goto done;
    }
  if ((st = items(&c, root, "joints", &seq, &n))) goto done;
  if (n && !(c.exo->joint = calloc((size_t)n, sizeof *c.exo->joint))) goto oom;
  for (c.exo->njoint = n; n > 0; n--)
    if ((st = read_joint(&c, fy_node_sequence_get_by_index(seq, c.exo->njoint - n), &c.exo->joint[c.exo->njoint - n]))) goto done;
  if ((st = items(&c, root, "frames", &seq, &n))) goto done;
  if (n && !(c.exo->frame = calloc((size_t)n, sizeof *c.exo->frame))) goto oom;
  for (c.exo->nframe = n; n > 0; n--)
    if ((st = read_frame(&c, fy_node_sequence_get_by_index(seq, c.exo->nframe - n), &c.exo->frame[c.exo->nframe - n]))) goto done;
  if ((st = items(&c, root, "cables", &seq, &n))) goto done;
  if (n && !(c.exo->cable = calloc((size_t)n, sizeof *c.exo->cable))) goto oom;
  for (c.exo->ncable = n; n > 0; n--)
    if ((st = read_cable(&c, fy_node_sequence_get_by_index(seq, c.exo->ncable - n), &c.exo->cable[c.exo->ncable - n]))) goto done;
  st = cadin_exo_validate(c.exo, err);
  goto done;
oom:
  st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
done:
  fy_document_destroy(doc);
  if (st) cadin_exo_free(c.exo);
  else *out = c.exo;
  return st;
}
