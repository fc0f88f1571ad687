/* Reader for hexi's YAML exoskeleton description (libfyaml). Schema and
 * units in docs/exoskeleton.md: lengths in the file's length_unit (default m),
 * angles in degrees, mass kg, inertia kg·m^2, tension N, time s. Unknown keys
 * are errors (a typo must not silently drop a part). */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/text_private.h"
#include "cad_in/yaml_private.h"

#include <stdlib.h>
#include <string.h>

#define DEG (HEXI_PI / 180.0)

static hexi_status read_mesh(cadin_yaml *c, struct fy_node *n, cadin_exo_segment *s, cadin_exo_mesh *m) {
  static const char *const k[] = {"file", "unit", "scale", "origin", NULL};
  hexi_status st;
  char name[4096];
  if ((st = cadin_yaml_keys(c, n, "mesh", k)) || (st = cadin_yaml_string(c, cadin_yaml_get(n, "file"), "file", name, sizeof name))) return st;
  int too_long = cadin_path_relative_to(c->path, name, m->file, sizeof m->file);
  const char *bad = too_long ? "not found" : cadin_file_problem(m->file);
  if (bad)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: segment '%s': mesh file '%s' %s (looked for %s; relative to this file)",
                     c->path, cadin_yaml_line(n), s->name, name, bad, m->file);
  m->unit[0] = '\0';
  if (cadin_yaml_get(n, "unit")) {
    if ((st = cadin_yaml_string(c, cadin_yaml_get(n, "unit"), "unit", m->unit, sizeof m->unit))) return st;
    if (cadin_unit_scale(m->unit) == 0) return cadin_yaml_bad(c, cadin_yaml_get(n, "unit"), "mesh unit '%s' is not one of mm, cm, m, in%s", m->unit, "");
  }
  m->scale[0] = m->scale[1] = m->scale[2] = 1.0;
  if (cadin_yaml_get(n, "scale") && (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "scale"), "scale", 1.0, m->scale))) return st;
  return cadin_yaml_pose(c, cadin_yaml_get(n, "origin"), "origin", &m->pose);
}

static hexi_status read_segment(cadin_yaml *c, struct fy_node *n, cadin_exo_segment *s) {
  static const char *const k[] = {"name", "mass", "com", "inertia", "pose", "meshes", NULL};
  static const char *const ik[] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz", NULL};
  static const int at[6][2] = {{0, 0}, {4, 4}, {8, 8}, {1, 3}, {2, 6}, {5, 7}};
  hexi_status st;
  s->line = cadin_yaml_line(n);
  if ((st = cadin_yaml_keys(c, n, "segment", k)) || (st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", s->name, sizeof s->name))) return st;
  if (!cadin_yaml_get(n, "mass") || !cadin_yaml_get(n, "inertia"))
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: segment '%s' needs mass (kg) and inertia (kg*m^2)", c->path, s->line, s->name);
  if ((st = cadin_yaml_number(c, cadin_yaml_get(n, "mass"), "mass", &s->mass))) return st;
  if (cadin_yaml_get(n, "com") && (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "com"), "com", c->length, s->com))) return st;
  struct fy_node *in = cadin_yaml_get(n, "inertia");
  if ((st = cadin_yaml_keys(c, in, "inertia", ik))) return st;
  for (int i = 0; i < 6; i++) {
    double v = 0;
    if (i < 3 && !cadin_yaml_get(in, ik[i]))
      return cadin_yaml_bad(c, in, "inertia needs %s (kg*m^2, about the mass centre)%s", ik[i], "");
    if (cadin_yaml_get(in, ik[i]) && (st = cadin_yaml_number(c, cadin_yaml_get(in, ik[i]), ik[i], &v))) return st;
    s->inertia[at[i][0]] = s->inertia[at[i][1]] = v;
  }
  s->has_pose0 = cadin_yaml_get(n, "pose") != NULL;
  if ((st = cadin_yaml_pose(c, cadin_yaml_get(n, "pose"), "pose", &s->pose0))) return st;
  struct fy_node *seq;
  if ((st = cadin_yaml_items(c, n, "meshes", &seq, &s->nmesh))) return st;
  if (s->nmesh && !(s->mesh = calloc((size_t)s->nmesh, sizeof *s->mesh)))
    return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path);
  for (int i = 0; i < s->nmesh; i++)
    if ((st = read_mesh(c, fy_node_sequence_get_by_index(seq, i), s, &s->mesh[i]))) return st;
  return HEXI_OK;
}

static hexi_status read_joint(cadin_yaml *c, struct fy_node *n, cadin_exo_joint *j) {
  static const char *const k[] = {"name", "type", "parent", "child", "origin", "axis", "limits", "locked", "value", NULL};
  hexi_status st;
  char type[32];
  j->line = cadin_yaml_line(n);
  if ((st = cadin_yaml_keys(c, n, "joint", k)) || (st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", j->name, sizeof j->name)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "type"), "type", type, sizeof type)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "parent"), "parent", j->parent, sizeof j->parent)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "child"), "child", j->child, sizeof j->child)))
    return st;
  if (!strcmp(type, "fixed")) j->type = CADIN_JOINT_FIXED;
  else if (!strcmp(type, "revolute")) j->type = CADIN_JOINT_REVOLUTE;
  else if (!strcmp(type, "prismatic")) j->type = CADIN_JOINT_PRISMATIC;
  else return cadin_yaml_bad(c, cadin_yaml_get(n, "type"), "joint type '%s' is not fixed, revolute or prismatic%s", type, "");
  double unit = j->type == CADIN_JOINT_PRISMATIC ? c->length : DEG;
  if ((st = cadin_yaml_pose(c, cadin_yaml_get(n, "origin"), "origin", &j->origin))) return st;
  hexi_v3_set(j->axis, 1, 0, 0);
  if (j->type != CADIN_JOINT_FIXED) {
    if (!cadin_yaml_get(n, "axis")) return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: joint '%s' needs an axis [x, y, z]", c->path, j->line, j->name);
    if ((st = cadin_yaml_vec3(c, cadin_yaml_get(n, "axis"), "axis", 1.0, j->axis))) return st;
  }
  struct fy_node *lim = cadin_yaml_get(n, "limits");
  if (lim) {
    if (!fy_node_is_sequence(lim) || fy_node_sequence_item_count(lim) != 2)
      return cadin_yaml_bad(c, lim, "'limits' needs [lower, upper] (%s)%s", j->type == CADIN_JOINT_PRISMATIC ? "length unit" : "deg", "");
    if ((st = cadin_yaml_number(c, fy_node_sequence_get_by_index(lim, 0), "limits", &j->lower)) ||
        (st = cadin_yaml_number(c, fy_node_sequence_get_by_index(lim, 1), "limits", &j->upper)))
      return st;
    j->lower *= unit;
    j->upper *= unit;
    j->has_limits = 1;
  }
  if (cadin_yaml_get(n, "locked") && (st = cadin_yaml_boolean(c, cadin_yaml_get(n, "locked"), "locked", &j->locked))) return st;
  if (cadin_yaml_get(n, "value")) {
    if ((st = cadin_yaml_number(c, cadin_yaml_get(n, "value"), "value", &j->value))) return st;
    j->value *= unit;
  }
  return HEXI_OK;
}

static hexi_status read_frame(cadin_yaml *c, struct fy_node *n, cadin_exo_frame *f) {
  static const char *const k[] = {"name", "segment", "origin", NULL};
  hexi_status st;
  f->line = cadin_yaml_line(n);
  if ((st = cadin_yaml_keys(c, n, "frame", k)) || (st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", f->name, sizeof f->name)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "segment"), "segment", f->segment, sizeof f->segment)))
    return st;
  return cadin_yaml_pose(c, cadin_yaml_get(n, "origin"), "origin", &f->pose);
}

static hexi_status read_cable(cadin_yaml *c, struct fy_node *n, cadin_exo_cable *cb) {
  static const char *const k[] = {"name", "points", "tension", "tension_file", NULL};
  static const char *const pk[] = {"segment", "at", NULL};
  hexi_status st;
  cb->line = cadin_yaml_line(n);
  if ((st = cadin_yaml_keys(c, n, "cable", k)) || (st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", cb->name, sizeof cb->name))) return st;
  struct fy_node *seq;
  if ((st = cadin_yaml_items(c, n, "points", &seq, &cb->npoint))) return st;
  if (cb->npoint < 2)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cable '%s' needs at least 2 points (origin, via points, insertion)", c->path,
                     cb->line, cb->name);
  cb->point_segment = calloc((size_t)cb->npoint, sizeof *cb->point_segment);
  cb->point_segment_id = calloc((size_t)cb->npoint, sizeof *cb->point_segment_id);
  cb->point = calloc((size_t)cb->npoint * 3, sizeof *cb->point);
  if (!cb->point_segment || !cb->point_segment_id || !cb->point) return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path);
  for (int i = 0; i < cb->npoint; i++) {
    struct fy_node *p = fy_node_sequence_get_by_index(seq, i);
    if ((st = cadin_yaml_keys(c, p, "cable point", pk)) ||
        (st = cadin_yaml_string(c, cadin_yaml_get(p, "segment"), "segment", cb->point_segment[i], CADIN_LABEL_MAX)) ||
        (st = cadin_yaml_vec3(c, cadin_yaml_get(p, "at"), "at", c->length, cb->point + 3 * i)))
      return st;
  }
  struct fy_node *t = cadin_yaml_get(n, "tension"), *tf = cadin_yaml_get(n, "tension_file");
  if (!t == !tf)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cable '%s' needs exactly one of tension (N) or tension_file (CSV time,force)",
                     c->path, cb->line, cb->name);
  if (t) return cadin_yaml_number(c, t, "tension", &cb->tension);
  char name[4096];
  if ((st = cadin_yaml_string(c, tf, "tension_file", name, sizeof name))) return st;
  if (cadin_path_relative_to(c->path, name, cb->tension_file, sizeof cb->tension_file))
    return cadin_yaml_bad(c, tf, "tension_file '%.200s' is too long%s", name, "");
  const char *bad = cadin_file_problem(cb->tension_file);
  if (bad)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cable '%s': tension_file '%s' %s (looked for %s; relative to this file)",
                     c->path, cadin_yaml_line(tf), cb->name, name, bad, cb->tension_file);
  hexi_error csv_err;
  hexi_error_clear(&csv_err);
  if ((st = cadin_tension_csv_read(cb->tension_file, &cb->nsample, &cb->time, &cb->force, &csv_err)))
    return hexi_fail(c->err, st, "%.700s (tension_file of cable '%s', %.200s:%d)", csv_err.msg, cb->name, c->path,
                     cadin_yaml_line(tf));
  return HEXI_OK;
}

hexi_status cadin_exo_read_yaml(const char *path, cadin_exo **out, hexi_error *err) {
  *out = NULL;
  const char *bad = cadin_file_problem(path);
  if (bad) return hexi_fail(err, HEXI_EINPUT, "%s: exoskeleton file %s", path, bad);
  struct fy_document *doc = cadin_yaml_parse(path, err);
  if (!doc) return HEXI_EINPUT;
  static const char *const k[] = {"name", "length_unit", "segments", "joints", "frames", "cables", NULL};
  cadin_yaml c = {path, 1.0, err};
  cadin_exo *exo = calloc(1, sizeof *exo);
  struct fy_node *root = fy_document_root(doc), *seq;
  hexi_status st = HEXI_OK;
  if (!exo) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  snprintf(exo->source, sizeof exo->source, "%s", path);
  snprintf(exo->format, sizeof exo->format, "YAML");
  if ((st = cadin_yaml_keys(&c, root, "the exoskeleton file", k))) goto done;
  if (cadin_yaml_get(root, "name") && (st = cadin_yaml_string(&c, cadin_yaml_get(root, "name"), "name", exo->name, sizeof exo->name))) goto done;
  if ((st = cadin_yaml_length_unit(&c, root, "length_unit"))) goto done;
  int n;
  if ((st = cadin_yaml_items(&c, root, "segments", &seq, &n))) goto done;
  if (n && !(exo->segment = calloc((size_t)n, sizeof *exo->segment))) goto oom;
  for (; exo->nsegment < n; exo->nsegment++)
    if ((st = read_segment(&c, fy_node_sequence_get_by_index(seq, exo->nsegment), &exo->segment[exo->nsegment]))) {
      exo->nsegment++;
      goto done;
    }
  if ((st = cadin_yaml_items(&c, root, "joints", &seq, &n))) goto done;
  if (n && !(exo->joint = calloc((size_t)n, sizeof *exo->joint))) goto oom;
  for (exo->njoint = n; n > 0; n--)
    if ((st = read_joint(&c, fy_node_sequence_get_by_index(seq, exo->njoint - n), &exo->joint[exo->njoint - n]))) goto done;
  if ((st = cadin_yaml_items(&c, root, "frames", &seq, &n))) goto done;
  if (n && !(exo->frame = calloc((size_t)n, sizeof *exo->frame))) goto oom;
  for (exo->nframe = n; n > 0; n--)
    if ((st = read_frame(&c, fy_node_sequence_get_by_index(seq, exo->nframe - n), &exo->frame[exo->nframe - n]))) goto done;
  if ((st = cadin_yaml_items(&c, root, "cables", &seq, &n))) goto done;
  if (n && !(exo->cable = calloc((size_t)n, sizeof *exo->cable))) goto oom;
  for (exo->ncable = n; n > 0; n--)
    if ((st = read_cable(&c, fy_node_sequence_get_by_index(seq, exo->ncable - n), &exo->cable[exo->ncable - n]))) goto done;
  st = cadin_exo_validate(exo, err);
  goto done;
oom:
  st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
done:
  fy_document_destroy(doc);
  if (st) cadin_exo_free(exo);
  else *out = exo;
  return st;
}
