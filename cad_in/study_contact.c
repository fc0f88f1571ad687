/* Reader of the study file's contact keys (docs/study.md, "Interfaces" to "Contact options"):
 * interfaces, ground zones, variants, contact options and static cases, into the specification of
 * cad_in.h (section "contact"). Lengths in the file's length_unit and speeds in length_unit/s are
 * stored in m and m/s, pose angles in degrees in rad (sampling angles stay degrees, as hexi frames
 * takes them), pressures in Pa. What the file leaves out stays unset (NAN, -1, ""): the study applies
 * the defaults. Body names are checked later, against the model; exoskeleton segments here. */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/study_private.h"
#include "cad_in/yaml_private.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG HEXI_DEG
/* A box of nodes without rows or cols: 5 x 5 under a foot (docs/study.md, "Ground zones"). */
#define BOX_ROWS 5
#define BOX_COLS 5

static const char *const ramp_names[] = {"linear", "cosine", NULL};

static hexi_status out_of_memory(cadin_yaml *c) { return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path); }

static void nan3(double x[3]) { x[0] = x[1] = x[2] = NAN; }

/* The scalar n among names (NULL-terminated) into *index; else an error listing them. */
static hexi_status choice(cadin_yaml *c, struct fy_node *n, const char *key, const char *const *names, int *index) {
  const char *v = n && fy_node_is_scalar(n) ? fy_node_get_scalar0(n) : NULL;
  for (int i = 0; v && names[i]; i++)
    if (!strcmp(v, names[i])) {
      *index = i;
      return HEXI_OK;
    }
  char what[200], list[200] = "";
  snprintf(what, sizeof what, "%.60s '%.100s'", key, v ? v : "(a list or map)");
  for (int i = 0; names[i]; i++) snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", names[i]);
  return cadin_yaml_bad(c, n, "%s is not one of %s", what, list);
}

/* A number under key of map (when present) that must be > 0, times scale. */
static hexi_status opt_positive(cadin_yaml *c, struct fy_node *map, const char *key, double scale, const char *unit,
                                double *x) {
  struct fy_node *n = cadin_yaml_get(map, key);
  if (!n) return HEXI_OK;
  hexi_status st = cadin_yaml_number(c, n, key, x);
  if (st) return st;
  if (!(*x > 0)) return cadin_yaml_bad(c, n, "'%s' must be positive (%s)", key, unit);
  *x *= scale;
  return HEXI_OK;
}

/* A whole number >= 1 (node n). */
static hexi_status count_node(cadin_yaml *c, struct fy_node *n, const char *key, int *out) {
  double x;
  hexi_status st = cadin_yaml_number(c, n, key, &x);
  if (st) return st;
  if (!(x >= 1 && x == floor(x) && x <= INT_MAX))
    return cadin_yaml_bad(c, n, "'%s' must be a whole number >= 1, not %s", key, fy_node_get_scalar0(n));
  *out = (int)x;
  return HEXI_OK;
}

/* A direction [x, y, z] (node n), not zero. */
static hexi_status direction(cadin_yaml *c, struct fy_node *n, const char *key, double x[3]) {
  hexi_status st = cadin_yaml_vec3(c, n, key, 1.0, x);
  if (st) return st;
  if (!(hexi_v3_norm(x) > 0)) return cadin_yaml_bad(c, n, "'%s' is a direction and must not be [0, 0, 0]%s", key, "");
  return HEXI_OK;
}

/* ramp_from (a fraction in [0, 1)) and ramp (linear, cosine) of a detection window or a speed factor. */
static hexi_status read_ramp(cadin_yaml *c, struct fy_node *n, double *ramp_from, int *ramp) {
  struct fy_node *f = cadin_yaml_get(n, "ramp_from"), *r = cadin_yaml_get(n, "ramp");
  hexi_status st;
  if (f) {
    if ((st = cadin_yaml_number(c, f, "ramp_from", ramp_from))) return st;
    if (!(*ramp_from >= 0 && *ramp_from < 1))
      return cadin_yaml_bad(c, f, "'ramp_from' is a fraction of the limit in [0, 1), not %s%s", fy_node_get_scalar0(f), "");
  }
  return r ? choice(c, r, "ramp", ramp_names, ramp) : HEXI_OK;
}

/* detection: {below, above, ramp_from, ramp} */
static hexi_status read_detection(cadin_yaml *c, struct fy_node *n, cadin_detection *d) {
  static const char *const k[] = {"below", "above", "ramp_from", "ramp", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "detection", k);
  if (st) return st;
  d->line = cadin_yaml_line(n);
  if ((st = opt_positive(c, n, "below", c->length, "length_unit", &d->below_m)) ||
      (st = opt_positive(c, n, "above", c->length, "length_unit", &d->above_m)))
    return st;
  return read_ramp(c, n, &d->ramp_from, &d->ramp);
}

/* speed: {limit, ramp_from, ramp} */
static hexi_status read_speed(cadin_yaml *c, struct fy_node *n, cadin_speed *v) {
  static const char *const k[] = {"limit", "ramp_from", "ramp", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "speed", k);
  if (st) return st;
  v->line = cadin_yaml_line(n);
  if ((st = opt_positive(c, n, "limit", c->length, "length_unit per second", &v->limit_mps))) return st;
  return read_ramp(c, n, &v->ramp_from, &v->ramp);
}

/* strength: N (constant), {s0, c1, c2} (gradient over a seat's rows) or {bw_fraction}. */
static hexi_status read_strength(cadin_yaml *c, struct fy_node *n, cadin_strength *s) {
  static const char *const k[] = {"s0", "c1", "c2", "bw_fraction", NULL};
  hexi_status st;
  s->line = cadin_yaml_line(n);
  if (fy_node_is_scalar(n)) {
    if ((st = cadin_yaml_number(c, n, "strength", &s->s0_n))) return st;
    if (!(s->s0_n > 0)) return cadin_yaml_bad(c, n, "strength must be positive (N per element), not %s%s", fy_node_get_scalar0(n), "");
    s->kind = CADIN_STRENGTH_CONSTANT;
    return HEXI_OK;
  }
  if ((st = cadin_yaml_keys(c, n, "strength", k))) return st;
  struct fy_node *s0 = cadin_yaml_get(n, "s0"), *bw = cadin_yaml_get(n, "bw_fraction");
  struct fy_node *c1 = cadin_yaml_get(n, "c1"), *c2 = cadin_yaml_get(n, "c2");
  if (!s0 == !bw)
    return cadin_yaml_bad(c, n, "strength needs s0 (N, with c1 and c2 a gradient over the rows) or bw_fraction (of the body "
                          "weight), not %s%s", s0 ? "both" : "neither", "");
  if (bw) {
    if (c1 || c2) return cadin_yaml_bad(c, c1 ? c1 : c2, "strength: c1 and c2 go with s0, not with bw_fraction%s%s", "", "");
    if ((st = cadin_yaml_number(c, bw, "bw_fraction", &s->bw_fraction))) return st;
    if (!(s->bw_fraction > 0))
      return cadin_yaml_bad(c, bw, "bw_fraction must be positive (a fraction of the body weight)%s%s", "", "");
    s->kind = CADIN_STRENGTH_BW_FRACTION;
    return HEXI_OK;
  }
  if ((st = cadin_yaml_number(c, s0, "s0", &s->s0_n))) return st;
  if (!(s->s0_n > 0)) return cadin_yaml_bad(c, s0, "strength s0 must be positive (N per element)%s%s", "", "");
  s->c1 = s->c2 = 1;
  if ((st = cadin_study_opt_number(c, n, "c1", &s->c1)) || (st = cadin_study_opt_number(c, n, "c2", &s->c2))) return st;
  if (!(s->c1 >= 0) || !(s->c2 >= 0))
    return cadin_yaml_bad(c, s->c1 >= 0 ? c2 : c1, "strength factors c1 and c2 must be >= 0%s%s", "", "");
  s->kind = CADIN_STRENGTH_GRADIENT;
  return HEXI_OK;
}

/* friction: mu > 0 */
static hexi_status read_friction(cadin_yaml *c, struct fy_node *n, double *mu) {
  hexi_status st = cadin_yaml_number(c, n, "friction", mu);
  if (st) return st;
  if (!(*mu > 0))
    return cadin_yaml_bad(c, n, "friction must be positive (a coefficient mu > 0), not %s%s", fy_node_get_scalar0(n), "");
  return HEXI_OK;
}

/* xyz (length_unit) and rpy (deg) of map, both optional, into pose. */
static hexi_status pose_in_map(cadin_yaml *c, struct fy_node *map, cadin_pose *pose) {
  double rpy[3] = {0, 0, 0};
  hexi_status st = HEXI_OK;
  cadin_pose_identity(pose);
  if (cadin_yaml_get(map, "xyz")) st = cadin_yaml_vec3(c, cadin_yaml_get(map, "xyz"), "xyz", c->length, pose->p);
  if (!st && cadin_yaml_get(map, "rpy")) st = cadin_yaml_vec3(c, cadin_yaml_get(map, "rpy"), "rpy", DEG, rpy);
  if (!st) hexi_m3_from_rpy(rpy, pose->R);
  return st;
}

/* A mesh given in map: the file under file_key_name (what names it in messages), unit, xyz, rpy. */
static hexi_status mesh_in_map(cadin_yaml *c, struct fy_node *map, const char *file_key_name, const char *what,
                               char file[4096], char unit[16], cadin_pose *pose) {
  struct fy_node *f = cadin_yaml_get(map, file_key_name), *u = cadin_yaml_get(map, "unit");
  if (!f) return cadin_yaml_bad(c, map, "%s needs %s: (the mesh file)", what, file_key_name);
  hexi_status st = cadin_study_file_key(c, f, what, file, 4096);
  if (!st && u && !(st = cadin_yaml_string(c, u, "unit", unit, 16)) && !cadin_unit_scale(unit))
    st = cadin_yaml_bad(c, u, "mesh unit '%s' is not one of mm, cm, m, in%s", unit, "");
  return st ? st : pose_in_map(c, map, pose);
}

/* Nodes on a body: a list of points, {from, to, count} (a line) or {heel, toe, width, rows, cols, up} (a box). */
static hexi_status read_nodes(cadin_yaml *c, struct fy_node *n, cadin_node_set *s) {
  static const char *const k[] = {"heel", "toe", "width", "rows", "cols", "up", "from", "to", "count", NULL};
  static const char *const box_keys[] = {"heel", "toe", "width", "rows", "cols", "up", NULL};
  static const char *const line_keys[] = {"from", "to", "count", NULL};
  hexi_status st;
  s->line = cadin_yaml_line(n);
  if (n && fy_node_is_sequence(n)) {
    int np = fy_node_sequence_item_count(n);
    if (np == 0) return cadin_yaml_bad(c, n, "nodes: the list of points is empty; give [x, y, z] points (length_unit)%s%s", "", "");
    if (!(s->point = calloc((size_t)np * 3, sizeof *s->point))) return out_of_memory(c);
    for (; s->npoint < np; s->npoint++)
      if ((st = cadin_yaml_vec3(c, fy_node_sequence_get_by_index(n, s->npoint), "nodes", c->length, &s->point[3 * s->npoint])))
        return st;
    return HEXI_OK;
  }
  if ((st = cadin_yaml_keys(c, n, "nodes", k))) return st;
  int box = 0, line = 0;
  for (int i = 0; box_keys[i]; i++) box |= cadin_yaml_get(n, box_keys[i]) != NULL;
  for (int i = 0; line_keys[i]; i++) line |= cadin_yaml_get(n, line_keys[i]) != NULL;
  if (box == line)
    return cadin_yaml_bad(c, n, "nodes are given %s: give a box {heel, toe, width, rows, cols, up}, a line {from, to, count} "
                          "or a list of points%s", box ? "two ways (box and line keys)" : "no way", "");
  if (line) {
    if (!cadin_yaml_get(n, "from") || !cadin_yaml_get(n, "to") || !cadin_yaml_get(n, "count"))
      return cadin_yaml_bad(c, n, "a line of nodes needs from, to (length_unit) and count%s%s", "", "");
    s->has_line = 1;
    if ((st = cadin_yaml_vec3(c, cadin_yaml_get(n, "from"), "from", c->length, s->from)) ||
        (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "to"), "to", c->length, s->to)))
      return st;
    return count_node(c, cadin_yaml_get(n, "count"), "count", &s->count);
  }
  if (!cadin_yaml_get(n, "heel") || !cadin_yaml_get(n, "toe") || !cadin_yaml_get(n, "width"))
    return cadin_yaml_bad(c, n, "a box of nodes needs heel, toe and width (length_unit); rows, cols and up are optional%s%s", "", "");
  s->has_box = 1;
  s->rows = BOX_ROWS;
  s->cols = BOX_COLS;
  s->up[0] = 0;
  s->up[1] = 1;
  s->up[2] = 0;
  if ((st = cadin_yaml_vec3(c, cadin_yaml_get(n, "heel"), "heel", c->length, s->heel)) ||
      (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "toe"), "toe", c->length, s->toe)) ||
      (st = opt_positive(c, n, "width", c->length, "length_unit", &s->width_m)) ||
      (cadin_yaml_get(n, "rows") && (st = count_node(c, cadin_yaml_get(n, "rows"), "rows", &s->rows))) ||
      (cadin_yaml_get(n, "cols") && (st = count_node(c, cadin_yaml_get(n, "cols"), "cols", &s->cols))) ||
      (cadin_yaml_get(n, "up") && (st = direction(c, cadin_yaml_get(n, "up"), "up", s->up))))
    return st;
  double d[3];
  hexi_v3_sub(d, s->toe, s->heel);
  if (!(hexi_v3_norm(d) > 0))
    return cadin_yaml_bad(c, cadin_yaml_get(n, "toe"), "a box of nodes needs toe apart from heel%s%s", "", "");
  return HEXI_OK;
}

/* Name n into name, unique among the interfaces and ground zones read so far (the item being read excluded). */
static hexi_status unique_name(cadin_yaml *c, struct fy_node *n, const cadin_study *s, char *name, size_t size) {
  hexi_status st = cadin_yaml_string(c, n, "name", name, size);
  if (st) return st;
  for (int i = 0; i < s->ninterface; i++)
    if (s->interface[i].name != name && !strcmp(s->interface[i].name, name))
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: name '%s' is used twice (also the interface of line %d); names of "
                       "interfaces and ground zones must be unique", c->path, cadin_yaml_line(n), name, s->interface[i].line);
  for (int i = 0; i < s->nground; i++)
    if (s->ground[i].name != name && !strcmp(s->ground[i].name, name))
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: name '%s' is used twice (also the ground zone of line %d); names of "
                       "interfaces and ground zones must be unique", c->path, cadin_yaml_line(n), name, s->ground[i].line);
  return HEXI_OK;
}

/* segment: "ground", or a segment of the study's exoskeleton. */
static hexi_status check_segment(cadin_yaml *c, struct fy_node *n, const cadin_study *s, const cadin_interface *f) {
  if (!strcmp(f->segment, "ground")) return HEXI_OK;
  if (!s->exo)
    return cadin_yaml_bad(c, n, "interface '%s': segment '%s' needs an exoskeleton (exoskeleton: file:); a surface fixed "
                          "in the world has segment: ground", f->name, f->segment);
  if (cadin_exo_segment_find(s->exo, f->segment) >= 0) return HEXI_OK;
  char list[1000] = "";
  for (int i = 0; i < s->exo->nsegment; i++)
    snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", s->exo->segment[i].name);
  return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: interface '%s': the exoskeleton %s has no segment '%s'; its segments: %s (or "
                   "ground)", c->path, cadin_yaml_line(n), f->name, s->exo->source, f->segment, list);
}

/* limb: FILE, {mesh, unit, xyz, rpy, frame} or {cone: {...}, frame}. */
static hexi_status read_limb(cadin_yaml *c, struct fy_node *n, cadin_interface *f) {
  static const char *const k[] = {"mesh", "unit", "xyz", "rpy", "cone", "frame", NULL};
  static const char *const ck[] = {"proximal", "distal", "radius", "radius_distal", "aspect", NULL};
  static const char *const frames[] = {"body", "segment", NULL};
  if (fy_node_is_scalar(n)) return cadin_study_file_key(c, n, "limb", f->limb_mesh, sizeof f->limb_mesh);
  hexi_status st = cadin_yaml_keys(c, n, "limb", k);
  if (st) return st;
  struct fy_node *mesh = cadin_yaml_get(n, "mesh"), *cone = cadin_yaml_get(n, "cone"), *frame = cadin_yaml_get(n, "frame");
  if (frame && (st = choice(c, frame, "limb frame", frames, &f->limb_in_segment))) return st;
  if (!mesh == !cone)
    return cadin_yaml_bad(c, n, "interface '%s': limb needs a mesh: (a file) or a cone: {proximal, distal, radius}, not %s",
                          f->name, mesh ? "both" : "neither");
  if (mesh) return mesh_in_map(c, n, "mesh", "limb mesh", f->limb_mesh, f->limb_unit, &f->limb_pose);
  struct fy_node *extra = cadin_yaml_get(n, "unit") ? cadin_yaml_get(n, "unit")
                          : cadin_yaml_get(n, "xyz") ? cadin_yaml_get(n, "xyz") : cadin_yaml_get(n, "rpy");
  if (extra) return cadin_yaml_bad(c, extra, "limb: unit, xyz and rpy are for a limb mesh; a cone is given by its points%s%s", "", "");
  if ((st = cadin_yaml_keys(c, cone, "limb cone", ck))) return st;
  if (!cadin_yaml_get(cone, "proximal") || !cadin_yaml_get(cone, "distal") || !cadin_yaml_get(cone, "radius"))
    return cadin_yaml_bad(c, cone, "a limb cone needs proximal, distal (centres, length_unit) and radius (length_unit); "
                          "radius_distal and aspect are optional%s%s", "", "");
  f->has_limb_cone = 1;
  if ((st = cadin_yaml_vec3(c, cadin_yaml_get(cone, "proximal"), "proximal", c->length, f->cone_proximal)) ||
      (st = cadin_yaml_vec3(c, cadin_yaml_get(cone, "distal"), "distal", c->length, f->cone_distal)) ||
      (st = opt_positive(c, cone, "radius", c->length, "length_unit", &f->cone_radius_proximal)) ||
      (st = opt_positive(c, cone, "radius_distal", c->length, "length_unit", &f->cone_radius_distal)) ||
      (st = opt_positive(c, cone, "aspect", 1.0, "semi-axis across / semi-axis along the 0 deg direction", &f->cone_aspect)))
    return st;
  double d[3];
  hexi_v3_sub(d, f->cone_distal, f->cone_proximal);
  if (!(hexi_v3_norm(d) > 0))
    return cadin_yaml_bad(c, cadin_yaml_get(cone, "distal"), "a limb cone needs distal apart from proximal%s%s", "", "");
  return HEXI_OK;
}

/* sampling: the options of hexi frames (docs/frames.md), cuff keys for cuffs and straps, seat keys for seats. */
static hexi_status read_sampling(cadin_yaml *c, struct fy_node *n, cadin_interface *f) {
  static const char *const k[] = {"every", "from", "to", "spacing", "grid", "rows", "cols", "axis", "front", "up",
                                  "max_gap", NULL};
  static const char *const cuff_keys[] = {"every", "from", "to", "axis", NULL};
  static const char *const seat_keys[] = {"grid", "rows", "cols", "up", NULL};
  static const char *const ak[] = {"point", "direction", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "sampling", k);
  if (st) return st;
  int seat = f->kind == CADIN_INTERFACE_SEAT;
  const char *const *wrong = seat ? cuff_keys : seat_keys;
  for (int i = 0; wrong[i]; i++)
    if (cadin_yaml_get(n, wrong[i]))
      return cadin_yaml_bad(c, cadin_yaml_get(n, wrong[i]), "sampling: '%s' is for %s", wrong[i],
                            seat ? "cuffs and straps (lines about an axis)" : "seats (a grid of rows and columns)");
  struct fy_node *every = cadin_yaml_get(n, "every"), *grid = cadin_yaml_get(n, "grid"), *axis = cadin_yaml_get(n, "axis");
  struct fy_node *rows = cadin_yaml_get(n, "rows"), *cols = cadin_yaml_get(n, "cols");
  if ((st = cadin_study_opt_number(c, n, "every", &f->every_deg)) || (st = cadin_study_opt_number(c, n, "from", &f->from_deg)) ||
      (st = cadin_study_opt_number(c, n, "to", &f->to_deg)) ||
      (st = opt_positive(c, n, "spacing", c->length, "length_unit", &f->spacing_m)) ||
      (st = opt_positive(c, n, "max_gap", c->length, "length_unit", &f->max_gap_m)))
    return st;
  if (every && !(f->every_deg > 0)) return cadin_yaml_bad(c, every, "sampling: 'every' must be positive (deg)%s%s", "", "");
  if (f->to_deg < f->from_deg)
    return cadin_yaml_bad(c, cadin_yaml_get(n, "to"), "sampling: 'to' is below 'from'; give from <= to (deg)%s%s", "", "");
  if (grid && (rows || cols))
    return cadin_yaml_bad(c, grid, "sampling: the grid is given two ways (grid and rows/cols); give one%s%s", "", "");
  if (grid) {
    const char *v = fy_node_is_scalar(grid) ? fy_node_get_scalar0(grid) : "";
    int r = 0, col = 0, used = 0;
    if (sscanf(v, "%dx%d%n", &r, &col, &used) != 2 || v[used] || r < 1 || col < 1 || !(v[0] >= '0' && v[0] <= '9'))
      return cadin_yaml_bad(c, grid, "sampling: grid '%s' must be ROWSxCOLS with both >= 1, e.g. 40x20%s", v, "");
    f->rows = r;
    f->cols = col;
  }
  if ((rows && (st = count_node(c, rows, "rows", &f->rows))) || (cols && (st = count_node(c, cols, "cols", &f->cols)))) return st;
  if (axis) {
    if ((st = cadin_yaml_keys(c, axis, "sampling axis", ak))) return st;
    if (!cadin_yaml_get(axis, "point") || !cadin_yaml_get(axis, "direction"))
      return cadin_yaml_bad(c, axis, "sampling axis needs point (inside the cuff, length_unit) and direction (proximal to "
                            "distal)%s%s", "", "");
    f->has_axis = 1;
    if ((st = cadin_yaml_vec3(c, cadin_yaml_get(axis, "point"), "point", c->length, f->axis_point)) ||
        (st = direction(c, cadin_yaml_get(axis, "direction"), "direction", f->axis_dir)))
      return st;
  }
  if (cadin_yaml_get(n, "front")) {
    f->has_front = 1;
    if ((st = direction(c, cadin_yaml_get(n, "front"), "front", f->front))) return st;
  }
  if (cadin_yaml_get(n, "up")) {
    f->has_up = 1;
    if ((st = direction(c, cadin_yaml_get(n, "up"), "up", f->up))) return st;
  }
  return HEXI_OK;
}

/* pressure_map: FILE or {file, threshold, unit, flip_rows, flip_columns}. */
static hexi_status read_pressure_map(cadin_yaml *c, struct fy_node *n, cadin_pressure_map *m) {
  static const char *const k[] = {"file", "threshold", "unit", "flip_rows", "flip_columns", NULL};
  hexi_status st;
  m->line = cadin_yaml_line(n);
  m->unit_pa = cadin_pressure_unit("kPa");
  if (fy_node_is_scalar(n)) return cadin_study_file_key(c, n, "pressure_map", m->file, sizeof m->file);
  if ((st = cadin_yaml_keys(c, n, "pressure_map", k))) return st;
  struct fy_node *file = cadin_yaml_get(n, "file"), *unit = cadin_yaml_get(n, "unit"), *th = cadin_yaml_get(n, "threshold");
  if (!file) return cadin_yaml_bad(c, n, "pressure_map needs file: (the CSV the pressure mat exported)%s%s", "", "");
  if ((st = cadin_study_file_key(c, file, "pressure_map file", m->file, sizeof m->file))) return st;
  if (unit) {
    char u[16];
    if ((st = cadin_yaml_string(c, unit, "unit", u, sizeof u))) return st;
    if (!(m->unit_pa = cadin_pressure_unit(u)))
      return cadin_yaml_bad(c, unit, "pressure unit '%s' is not one of %s", u, cadin_pressure_units());
  }
  if (th) {
    if ((st = cadin_yaml_number(c, th, "threshold", &m->threshold_pa))) return st;
    if (!(m->threshold_pa >= 0)) return cadin_yaml_bad(c, th, "pressure_map threshold must be >= 0 (in the map's unit)%s%s", "", "");
    m->threshold_pa *= m->unit_pa;
  }
  if ((cadin_yaml_get(n, "flip_rows") && (st = cadin_yaml_boolean(c, cadin_yaml_get(n, "flip_rows"), "flip_rows", &m->flip_rows))) ||
      (cadin_yaml_get(n, "flip_columns") &&
       (st = cadin_yaml_boolean(c, cadin_yaml_get(n, "flip_columns"), "flip_columns", &m->flip_columns))))
    return st;
  return HEXI_OK;
}

/* The surface of an interface: mesh or frames (cuff, seat, strap), plane and nodes (plane). */
static hexi_status read_surface(cadin_yaml *c, struct fy_node *n, cadin_interface *f) {
  static const char *const mk[] = {"file", "unit", "xyz", "rpy", NULL};
  static const char *const kinds[] = {"cuff", "seat", "strap", "plane"};
  struct fy_node *mesh = cadin_yaml_get(n, "mesh"), *frames = cadin_yaml_get(n, "frames"), *plane = cadin_yaml_get(n, "plane"),
                 *nodes = cadin_yaml_get(n, "nodes"), *limb = cadin_yaml_get(n, "limb"), *sampling = cadin_yaml_get(n, "sampling");
  hexi_status st;
  if (f->kind == CADIN_INTERFACE_PLANE) {
    struct fy_node *extra = mesh ? mesh : frames ? frames : limb ? limb : sampling;
    if (extra)
      return cadin_yaml_bad(c, extra, "interface '%s': kind plane is a plane of the segment with nodes given on the body "
                            "(plane:, nodes:); mesh, frames, limb and sampling are for cuffs, seats and straps%s", f->name, "");
    if (!plane || !nodes)
      return cadin_yaml_bad(c, n, "interface '%s': kind plane needs plane: {xyz, rpy} (its frame in the segment, x into the "
                            "body) and nodes: (on the body)%s", f->name, "");
    if ((st = cadin_yaml_pose(c, plane, "plane", &f->plane))) return st;
    return read_nodes(c, nodes, &f->nodes);
  }
  if (plane || nodes)
    return cadin_yaml_bad(c, plane ? plane : nodes, "interface '%s': plane: and nodes: are for kind plane; a %s is sampled from "
                          "its mesh", f->name, kinds[f->kind]);
  if (!mesh == !frames)
    return cadin_yaml_bad(c, mesh ? mesh : n, "interface '%s' needs mesh: (the surface in the segment's frame) or frames: (a "
                          "frames CSV of hexi frames), not %s", f->name, mesh ? "both" : "neither");
  if (frames) {
    if (sampling)
      return cadin_yaml_bad(c, sampling, "interface '%s': sampling is for mesh:; a frames CSV is sampled already%s", f->name, "");
    st = cadin_study_file_key(c, frames, "frames", f->frames_file, sizeof f->frames_file);
  } else if (fy_node_is_scalar(mesh)) {
    st = cadin_study_file_key(c, mesh, "mesh", f->mesh, sizeof f->mesh);
  } else if (!(st = cadin_yaml_keys(c, mesh, "mesh", mk))) {
    st = mesh_in_map(c, mesh, "file", "mesh file", f->mesh, f->mesh_unit, &f->mesh_pose);
  }
  if (!st && limb) st = read_limb(c, limb, f);
  if (!st && sampling) st = read_sampling(c, sampling, f);
  return st;
}

static hexi_status read_interface(cadin_yaml *c, struct fy_node *n, cadin_study *s, cadin_interface *f) {
  static const char *const k[] = {"name", "kind", "segment", "body", "mesh", "frames", "plane", "nodes", "limb",
                                  "sampling", "friction", "strength", "detection", "speed", "pressure_map", NULL};
  static const char *const kinds[] = {"cuff", "seat", "strap", "plane", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "interface", k);
  if (st) return st;
  f->line = cadin_yaml_line(n);
  static const char *const need[] = {"name", "kind", "segment", "body", NULL};
  for (int i = 0; need[i]; i++)
    if (!cadin_yaml_get(n, need[i]))
      return cadin_yaml_bad(c, n, "an interface needs %s: (name, kind cuff|seat|strap|plane, segment: an exoskeleton segment "
                            "or ground, body: a model body)%s", need[i], "");
  int kind;
  struct fy_node *seg = cadin_yaml_get(n, "segment"), *pm = cadin_yaml_get(n, "pressure_map"), *x;
  if ((st = unique_name(c, cadin_yaml_get(n, "name"), s, f->name, sizeof f->name)) ||
      (st = choice(c, cadin_yaml_get(n, "kind"), "kind", kinds, &kind)))
    return st;
  f->kind = (cadin_interface_kind)kind;
  if ((st = cadin_yaml_string(c, seg, "segment", f->segment, sizeof f->segment)) || (st = check_segment(c, seg, s, f)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "body"), "body", f->body, sizeof f->body)) || (st = read_surface(c, n, f)))
    return st;
  if (pm && f->kind != CADIN_INTERFACE_SEAT)
    return cadin_yaml_bad(c, pm, "interface '%s': pressure_map is for seats (its cells are the seat's rows and columns)%s",
                          f->name, "");
  if (((x = cadin_yaml_get(n, "friction")) && (st = read_friction(c, x, &f->friction))) ||
      ((x = cadin_yaml_get(n, "strength")) && (st = read_strength(c, x, &f->strength))) ||
      ((x = cadin_yaml_get(n, "detection")) && (st = read_detection(c, x, &f->detection))) ||
      ((x = cadin_yaml_get(n, "speed")) && (st = read_speed(c, x, &f->speed))) ||
      (pm && (st = read_pressure_map(c, pm, &f->pressure_map))))
    return st;
  return HEXI_OK;
}

static hexi_status read_ground(cadin_yaml *c, struct fy_node *n, cadin_study *s, cadin_ground_zone *g) {
  static const char *const k[] = {"name", "body", "nodes", "floor", "friction", "strength", "detection", "speed", NULL};
  static const char *const fk[] = {"point", "normal", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "ground zone", k);
  if (st) return st;
  g->line = cadin_yaml_line(n);
  if (!cadin_yaml_get(n, "name") || !cadin_yaml_get(n, "body") || !cadin_yaml_get(n, "nodes"))
    return cadin_yaml_bad(c, n, "a ground zone needs name:, body: (a model body or exoskeleton segment) and nodes: (on that "
                          "body)%s%s", "", "");
  struct fy_node *floor_n = cadin_yaml_get(n, "floor"), *x;
  if ((st = unique_name(c, cadin_yaml_get(n, "name"), s, g->name, sizeof g->name)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "body"), "body", g->body, sizeof g->body)) ||
      (st = read_nodes(c, cadin_yaml_get(n, "nodes"), &g->nodes)))
    return st;
  if (floor_n) {
    if ((st = cadin_yaml_keys(c, floor_n, "floor", fk))) return st;
    if ((x = cadin_yaml_get(floor_n, "point")) && (st = cadin_yaml_vec3(c, x, "point", c->length, g->floor_point))) return st;
    if ((x = cadin_yaml_get(floor_n, "normal"))) {
      if ((st = direction(c, x, "normal", g->floor_normal))) return st;
      hexi_v3_normalize(g->floor_normal);
    }
  }
  if (((x = cadin_yaml_get(n, "friction")) && (st = read_friction(c, x, &g->friction))) ||
      ((x = cadin_yaml_get(n, "strength")) && (st = read_strength(c, x, &g->strength))) ||
      ((x = cadin_yaml_get(n, "detection")) && (st = read_detection(c, x, &g->detection))) ||
      ((x = cadin_yaml_get(n, "speed")) && (st = read_speed(c, x, &g->speed))))
    return st;
  return HEXI_OK;
}

#define SHORTHANDS "CM, KJ, CMDS, KJDS, CMKJDS, IA"

/* A variant: a shorthand, or {name, like, kinetics, placement, dummy_segments, ideal}. */
static hexi_status read_variant(cadin_yaml *c, struct fy_node *n, cadin_variant *v) {
  static const char *const k[] = {"name", "like", "kinetics", "placement", "dummy_segments", "ideal", NULL};
  static const char *const kinetics[] = {"contact", "joints", "both", NULL};
  static const char *const placement[] = {"attached", "prescribed", NULL};
  char name[CADIN_LABEL_MAX];
  hexi_status st;
  if (fy_node_is_scalar(n)) {
    if ((st = cadin_yaml_string(c, n, "variant", name, sizeof name))) return st;
    if (cadin_variant_shorthand(name, v))
      return cadin_yaml_bad(c, n, "variant '%s' is not one of " SHORTHANDS "; or give a map {name, kinetics: contact|joints|both, "
                            "placement, dummy_segments, ideal}%s", name, "");
    v->line = cadin_yaml_line(n);
    return HEXI_OK;
  }
  if ((st = cadin_yaml_keys(c, n, "variant", k))) return st;
  struct fy_node *like = cadin_yaml_get(n, "like"), *kin = cadin_yaml_get(n, "kinetics"), *pl = cadin_yaml_get(n, "placement");
  if (!cadin_yaml_get(n, "name") || !(like || kin))
    return cadin_yaml_bad(c, n, "a variant map needs name: and kinetics: (contact, joints or both) or like: (one of " SHORTHANDS
                          ")%s%s", "", "");
  if ((st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", name, sizeof name))) return st;
  if (like) {
    char base[CADIN_LABEL_MAX];
    if ((st = cadin_yaml_string(c, like, "like", base, sizeof base))) return st;
    if (cadin_variant_shorthand(base, v)) return cadin_yaml_bad(c, like, "variant like '%s' is not one of %s", base, SHORTHANDS);
  } else {
    cadin_variant_shorthand("CM", v);
  }
  snprintf(v->name, sizeof v->name, "%s", name);
  v->line = cadin_yaml_line(n);
  if ((kin && (st = choice(c, kin, "kinetics", kinetics, &v->kinetics))) ||
      (pl && (st = choice(c, pl, "placement", placement, &v->placement))) ||
      (cadin_yaml_get(n, "dummy_segments") &&
       (st = cadin_yaml_boolean(c, cadin_yaml_get(n, "dummy_segments"), "dummy_segments", &v->dummy_segments))) ||
      (cadin_yaml_get(n, "ideal") && (st = cadin_yaml_boolean(c, cadin_yaml_get(n, "ideal"), "ideal", &v->ideal))))
    return st;
  return HEXI_OK;
}

/* A static case: {name, posture, rails}. */
static hexi_status read_case(cadin_yaml *c, struct fy_node *n, const cadin_study *s, int index, cadin_study_case *k) {
  static const char *const keys[] = {"name", "posture", "rails", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "case", keys);
  if (st) return st;
  k->line = cadin_yaml_line(n);
  if (!cadin_yaml_get(n, "name")) return cadin_yaml_bad(c, n, "a case needs name: (its output rows are named after it)%s%s", "", "");
  if ((st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", k->name, sizeof k->name))) return st;
  for (int i = 0; i < index; i++)
    if (!strcmp(s->cases[i].name, k->name))
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: case name '%s' is used twice (also line %d)", c->path, k->line, k->name,
                       s->cases[i].line);
  struct fy_node *posture = cadin_yaml_get(n, "posture"), *rails = cadin_yaml_get(n, "rails");
  if (posture && (st = cadin_study_values(c, posture, "posture", &k->nposture, &k->posture))) return st;
  if (!rails) return HEXI_OK;
  if (!s->exo)
    return cadin_yaml_bad(c, rails, "case '%s': rails are exoskeleton joints; the study has no exoskeleton:%s", k->name, "");
  if ((st = cadin_study_values(c, rails, "rails", &k->nrail, &k->rail))) return st;
  for (int i = 0; i < k->nrail; i++) {
    int joint;
    if ((st = cadin_study_rail(c, s->exo, &k->rail[i], &joint))) return st;
  }
  return HEXI_OK;
}

/* The items of the sequence under key (absent: none) into a new array of n items of size elem. */
static hexi_status items(cadin_yaml *c, struct fy_node *root, const char *key, struct fy_node **seq, int *n, int *line,
                         void **array, size_t elem) {
  hexi_status st = cadin_yaml_items(c, root, key, seq, n);
  if (st || !*seq) return st;
  *line = cadin_yaml_line(*seq);
  if (*n && !(*array = calloc((size_t)*n, elem))) return out_of_memory(c);
  return HEXI_OK;
}

hexi_status cadin_study_read_contact(cadin_yaml *c, struct fy_node *root, cadin_study *s) {
  static const char *const ck[] = {"friction_directions", NULL};
  static const char *const directions[] = {"anybody", "normalised", NULL};
  struct fy_node *seq, *n;
  int count;
  hexi_status st;
  if ((st = items(c, root, "interfaces", &seq, &count, &s->interfaces_line, (void **)&s->interface, sizeof *s->interface)))
    return st;
  /* each item is counted before it is read, so that a failure frees what it allocated */
  while (s->ninterface < count) {
    cadin_interface *f = &s->interface[s->ninterface++];
    cadin_interface_init(f);
    if ((st = read_interface(c, fy_node_sequence_get_by_index(seq, s->ninterface - 1), s, f))) return st;
  }
  if ((st = items(c, root, "ground", &seq, &count, &s->ground_line, (void **)&s->ground, sizeof *s->ground))) return st;
  while (s->nground < count) {
    cadin_ground_zone *g = &s->ground[s->nground++];
    cadin_ground_zone_init(g);
    if ((st = read_ground(c, fy_node_sequence_get_by_index(seq, s->nground - 1), s, g))) return st;
  }
  if ((st = items(c, root, "variants", &seq, &count, &s->variants_line, (void **)&s->variant, sizeof *s->variant))) return st;
  if (seq && count == 0)
    return cadin_yaml_bad(c, seq, "variants: [] lists no variant; leave the key out for the default ([CM] with interfaces or "
                          "ground zones) or give some of " SHORTHANDS "%s%s", "", "");
  for (; s->nvariant < count; s->nvariant++) {
    cadin_variant *v = &s->variant[s->nvariant];
    if ((st = read_variant(c, fy_node_sequence_get_by_index(seq, s->nvariant), v))) return st;
    for (int j = 0; j < s->nvariant; j++)
      if (!strcmp(s->variant[j].name, v->name))
        return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: variant name '%s' is used twice (also line %d); each variant is an output "
                         "folder", c->path, v->line, v->name, s->variant[j].line);
  }
  if ((n = cadin_yaml_get(root, "contact"))) {
    if ((st = cadin_yaml_keys(c, n, "contact", ck))) return st;
    if (cadin_yaml_get(n, "friction_directions") &&
        (st = choice(c, cadin_yaml_get(n, "friction_directions"), "friction_directions", directions, &s->friction_normalised)))
      return st;
  }
  if ((st = cadin_yaml_items(c, root, "cases", &seq, &count))) return st;
  if (seq && s->motion[0])
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: cases are static time frames, one per case, and the study has a motion: "
                     "(line %d); give cases or motion, not both", c->path, cadin_yaml_line(seq), s->motion_line);
  if ((st = items(c, root, "cases", &seq, &count, &s->cases_line, (void **)&s->cases, sizeof *s->cases))) return st;
  while (s->ncase < count) {
    cadin_study_case *k = &s->cases[s->ncase++];
    if ((st = read_case(c, fy_node_sequence_get_by_index(seq, s->ncase - 1), s, s->ncase - 1, k))) return st;
  }
  return HEXI_OK;
}

void cadin_study_free_contact(cadin_study *s) {
  for (int i = 0; i < s->ninterface; i++) free(s->interface[i].nodes.point);
  for (int i = 0; i < s->nground; i++) free(s->ground[i].nodes.point);
  for (int i = 0; i < s->ncase; i++) {
    free(s->cases[i].posture);
    free(s->cases[i].rail);
  }
  free(s->interface);
  free(s->ground);
  free(s->variant);
  free(s->cases);
  s->interface = NULL;
  s->ground = NULL;
  s->variant = NULL;
  s->cases = NULL;
  s->ninterface = s->nground = s->nvariant = s->ncase = 0;
}

int cadin_variant_shorthand(const char *name, cadin_variant *v) {
  /* thesis Table 5: how the exoskeleton's load reaches the human */
  static const struct {
    const char *name;
    int kinetics, placement, dummy_segments, ideal;
  } table[] = {
      {"CM", CADIN_KINETICS_CONTACT, -1, 0, 0},
      {"KJ", CADIN_KINETICS_JOINTS, -1, 0, 0},
      {"CMDS", CADIN_KINETICS_CONTACT, CADIN_EXO_PRESCRIBED, 1, 0},
      {"KJDS", CADIN_KINETICS_JOINTS, -1, 1, 0},
      {"CMKJDS", CADIN_KINETICS_BOTH, CADIN_EXO_ATTACHED, 1, 0},
      {"IA", CADIN_KINETICS_JOINTS, -1, 0, 1},
  };
  for (size_t i = 0; i < sizeof table / sizeof *table; i++)
    if (!strcmp(name, table[i].name)) {
      memset(v, 0, sizeof *v);
      snprintf(v->name, sizeof v->name, "%s", table[i].name);
      v->kinetics = table[i].kinetics;
      v->placement = table[i].placement;
      v->dummy_segments = table[i].dummy_segments;
      v->ideal = table[i].ideal;
      return 0;
    }
  return -1;
}

static void node_set_init(cadin_node_set *s) {
  memset(s, 0, sizeof *s);
  nan3(s->from);
  nan3(s->to);
  nan3(s->heel);
  nan3(s->toe);
  nan3(s->up);
  s->width_m = NAN;
  s->count = s->rows = s->cols = -1;
}

static void mechanics_init(double *friction, cadin_strength *s, cadin_detection *d, cadin_speed *v) {
  *friction = NAN;
  s->kind = CADIN_STRENGTH_UNSET;
  s->s0_n = s->c1 = s->c2 = s->bw_fraction = NAN;
  d->below_m = d->above_m = d->ramp_from = NAN;
  d->ramp = CADIN_RAMP_UNSET;
  v->limit_mps = v->ramp_from = NAN;
  v->ramp = CADIN_RAMP_UNSET;
}

void cadin_interface_init(cadin_interface *f) {
  memset(f, 0, sizeof *f);
  f->kind = CADIN_INTERFACE_CUFF;
  cadin_pose_identity(&f->mesh_pose);
  cadin_pose_identity(&f->plane);
  cadin_pose_identity(&f->limb_pose);
  nan3(f->cone_proximal);
  nan3(f->cone_distal);
  f->cone_radius_proximal = f->cone_radius_distal = f->cone_aspect = NAN;
  node_set_init(&f->nodes);
  f->every_deg = f->from_deg = f->to_deg = f->spacing_m = f->max_gap_m = NAN;
  nan3(f->axis_point);
  nan3(f->axis_dir);
  nan3(f->front);
  nan3(f->up);
  mechanics_init(&f->friction, &f->strength, &f->detection, &f->speed);
  f->pressure_map.threshold_pa = NAN;
  f->pressure_map.unit_pa = NAN;
}

void cadin_ground_zone_init(cadin_ground_zone *g) {
  memset(g, 0, sizeof *g);
  node_set_init(&g->nodes);
  nan3(g->floor_point);
  nan3(g->floor_normal);
  mechanics_init(&g->friction, &g->strength, &g->detection, &g->speed);
}
