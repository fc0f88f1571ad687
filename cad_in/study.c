/* Reader of hexi's study file (YAML, libfyaml): the contract is in cad_in.h (section
 * "study"), the schema in docs/study.md. Lengths in the file's length_unit (default m),
 * angles in degrees, mass kg, force N, torque N·m, frequencies Hz, times s. Unknown keys
 * are errors with their line (a typo must not silently drop a load). Paths are relative to
 * the study file's folder; a file that does not exist is an error naming the key and line.
 * The contact keys (interfaces, ground, variants, contact, cases) are read by study_contact.c. */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/study_private.h"
#include "cad_in/text_private.h"
#include "cad_in/yaml_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG HEXI_DEG
#define DIR_NAMES {"tx", "ty", "tz", "rx", "ry", "rz"}

/* A file named by key (node n): resolved against the study's folder, must exist. */
hexi_status cadin_study_file_key(cadin_yaml *c, struct fy_node *n, const char *key, char *out, size_t size) {
  char name[4096];
  hexi_status st = cadin_yaml_string(c, n, key, name, sizeof name);
  if (st) return st;
  if (cadin_path_relative_to(c->path, name, out, size)) return cadin_yaml_bad(c, n, "'%s': path '%.200s' is too long", key, name);
  const char *bad = cadin_file_problem(out);
  if (bad)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: %s: file '%s' %s (looked for %s; paths are relative to the study file)",
                     c->path, cadin_yaml_line(n), key, name, bad, out);
  return HEXI_OK;
}

/* Optional number under key of map into *x (unchanged when absent). */
hexi_status cadin_study_opt_number(cadin_yaml *c, struct fy_node *map, const char *key, double *x) {
  struct fy_node *n = cadin_yaml_get(map, key);
  return n ? cadin_yaml_number(c, n, key, x) : HEXI_OK;
}

/* A map of name: number into values (both readings, cad_in.h). */
hexi_status cadin_study_values(cadin_yaml *c, struct fy_node *map, const char *what, int *nvalue,
                               cadin_study_value **value) {
  if (!fy_node_is_mapping(map)) return cadin_yaml_bad(c, map, "'%s' must be a map of name: value%s", what, "");
  int n = fy_node_mapping_item_count(map);
  if (n > 0 && !(*value = calloc((size_t)n, sizeof **value))) return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path);
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    cadin_study_value *v = &(*value)[*nvalue];
    hexi_status st = cadin_yaml_string(c, fy_node_pair_key(p), what, v->name, sizeof v->name);
    double x;
    if (!st) st = cadin_yaml_number(c, fy_node_pair_value(p), v->name, &x);
    if (st) return st;
    v->value_rad = x * DEG;
    v->value_m = x * c->length;
    v->line = cadin_yaml_line(fy_node_pair_key(p));
    ++*nvalue;
  }
  return HEXI_OK;
}

static hexi_status read_subject(cadin_yaml *c, struct fy_node *n, cadin_study *s) {
  static const char *const k[] = {"height", "mass", "fat", "sex", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "subject", k);
  if (st) return st;
  if (!cadin_yaml_get(n, "height") || !cadin_yaml_get(n, "mass"))
    return cadin_yaml_bad(c, n, "subject needs height (m) and mass (kg)%s%s", "", "");
  if ((st = cadin_yaml_number(c, cadin_yaml_get(n, "height"), "height", &s->height_m)) ||
      (st = cadin_yaml_number(c, cadin_yaml_get(n, "mass"), "mass", &s->mass_kg)) ||
      (st = cadin_study_opt_number(c, n, "fat", &s->fat_fraction)))
    return st;
  if (!(s->height_m > 0)) return cadin_yaml_bad(c, cadin_yaml_get(n, "height"), "subject height must be positive (m)%s%s", "", "");
  if (!(s->mass_kg > 0)) return cadin_yaml_bad(c, cadin_yaml_get(n, "mass"), "subject mass must be positive (kg)%s%s", "", "");
  struct fy_node *sex = cadin_yaml_get(n, "sex");
  if (sex) {
    char v[16];
    if ((st = cadin_yaml_string(c, sex, "sex", v, sizeof v))) return cadin_yaml_bad(c, sex, "sex must be male or female%s%s", "", "");
    if (!strcmp(v, "female")) s->female = 1;
    else if (strcmp(v, "male")) return cadin_yaml_bad(c, sex, "sex '%s' is not male or female%s", v, "");
  }
  s->has_subject = 1;
  return HEXI_OK;
}

static hexi_status read_motion(cadin_yaml *c, struct fy_node *n, cadin_study *s) {
  static const char *const k[] = {"file", "external_loads", "lowpass", "from", "to", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "motion", k);
  if (st) return st;
  s->motion_line = cadin_yaml_line(n);
  if (!cadin_yaml_get(n, "file")) return cadin_yaml_bad(c, n, "motion needs file: (a .mot or .sto of the coordinates)%s%s", "", "");
  if ((st = cadin_study_file_key(c, cadin_yaml_get(n, "file"), "motion file", s->motion, sizeof s->motion))) return st;
  if (cadin_yaml_get(n, "external_loads") &&
      (st = cadin_study_file_key(c, cadin_yaml_get(n, "external_loads"), "external_loads", s->external_loads,
                                 sizeof s->external_loads)))
    return st;
  if ((st = cadin_study_opt_number(c, n, "lowpass", &s->lowpass_hz)) ||
      (st = cadin_study_opt_number(c, n, "from", &s->t_from)) || (st = cadin_study_opt_number(c, n, "to", &s->t_to)))
    return st;
  if (s->lowpass_hz < 0) return cadin_yaml_bad(c, cadin_yaml_get(n, "lowpass"), "lowpass must be >= 0 Hz (0: no filter)%s%s", "", "");
  if (s->t_to < s->t_from)
    return cadin_yaml_bad(c, cadin_yaml_get(n, "to"), "motion 'to' is before 'from'; give from <= to (s)%s%s", "", "");
  return HEXI_OK;
}

static hexi_status read_load(cadin_yaml *c, struct fy_node *n, int index, cadin_study_load *l) {
  static const char *const k[] = {"name", "body", "mass", "point", "force", "torque", "frame", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "load", k);
  if (st) return st;
  l->line = cadin_yaml_line(n);
  l->in_ground = 1;
  if (!cadin_yaml_get(n, "body")) return cadin_yaml_bad(c, n, "a load needs body: (a body of the model)%s%s", "", "");
  if ((st = cadin_yaml_string(c, cadin_yaml_get(n, "body"), "body", l->body, sizeof l->body))) return st;
  if (cadin_yaml_get(n, "name")) st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", l->name, sizeof l->name);
  else snprintf(l->name, sizeof l->name, "load%d", index + 1);
  if (st) return st;
  struct fy_node *mass = cadin_yaml_get(n, "mass"), *force = cadin_yaml_get(n, "force"), *torque = cadin_yaml_get(n, "torque"),
                 *frame = cadin_yaml_get(n, "frame");
  if (!mass == !(force || torque))
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: load '%s' needs either mass (kg, a point mass) or force/torque (N, N m), "
                     "not %s", c->path, l->line, l->name, mass ? "both" : "neither");
  if (cadin_yaml_get(n, "point") && (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "point"), "point", c->length, l->point))) return st;
  if (mass) {
    l->type = CADIN_LOAD_POINT_MASS;
    if ((st = cadin_yaml_number(c, mass, "mass", &l->mass))) return st;
    if (!(l->mass > 0)) return cadin_yaml_bad(c, mass, "load '%s': mass must be positive (kg)%s", l->name, "");
    if (frame) return cadin_yaml_bad(c, frame, "load '%s': frame is for force loads; a point mass moves with its body%s", l->name, "");
    return HEXI_OK;
  }
  l->type = CADIN_LOAD_FORCE;
  if (force && (st = cadin_yaml_vec3(c, force, "force", 1.0, l->force))) return st;
  if (torque && (st = cadin_yaml_vec3(c, torque, "torque", 1.0, l->torque))) return st;
  if (frame) {
    char v[16];
    if ((st = cadin_yaml_string(c, frame, "frame", v, sizeof v))) return cadin_yaml_bad(c, frame, "frame must be ground or body%s%s", "", "");
    if (!strcmp(v, "body")) l->in_ground = 0;
    else if (strcmp(v, "ground")) return cadin_yaml_bad(c, frame, "load frame '%s' is not ground or body%s", v, "");
  }
  return HEXI_OK;
}

/* The joint a rail names, checked (study_private.h). */
hexi_status cadin_study_rail(cadin_yaml *c, const cadin_exo *exo, const cadin_study_value *rail, int *joint) {
  int k = 0;
  while (k < exo->njoint && strcmp(exo->joint[k].name, rail->name)) k++;
  if (k == exo->njoint)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: rails: the exoskeleton %s has no joint '%s'", c->path, rail->line,
                     exo->source, rail->name);
  const cadin_exo_joint *j = &exo->joint[k];
  if (j->type == CADIN_JOINT_FIXED)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: rails: joint '%s' is fixed; a rail is a revolute or prismatic joint",
                     c->path, rail->line, j->name);
  int prismatic = j->type == CADIN_JOINT_PRISMATIC;
  double v = prismatic ? rail->value_m : rail->value_rad, shown = prismatic ? 1.0 / c->length : 1.0 / DEG;
  if (j->has_limits && (v < j->lower || v > j->upper))
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: rails: %s = %g %s is outside the joint's limits [%g, %g] %s", c->path,
                     rail->line, j->name, v * shown, prismatic ? "(length_unit)" : "deg", j->lower * shown,
                     j->upper * shown, prismatic ? "(length_unit)" : "deg");
  *joint = k;
  return HEXI_OK;
}

/* rails: {joint: value}: lock those exoskeleton joints at the values. */
static hexi_status apply_rails(cadin_yaml *c, struct fy_node *n, cadin_exo *exo) {
  int nrail = 0;
  cadin_study_value *rail = NULL;
  hexi_status st = cadin_study_values(c, n, "rails", &nrail, &rail);
  for (int i = 0; i < nrail && !st; i++) {
    int k;
    if ((st = cadin_study_rail(c, exo, &rail[i], &k))) break;
    cadin_exo_joint *j = &exo->joint[k];
    j->locked = 1;
    j->value = j->type == CADIN_JOINT_PRISMATIC ? rail[i].value_m : rail[i].value_rad;
  }
  free(rail);
  return st;
}

static hexi_status read_attach(cadin_yaml *c, struct fy_node *n, const cadin_exo *exo, cadin_exo_attach *a) {
  static const char *const k[] = {"name", "frame", "body", "xyz", "rpy", "misalignment", "constrain", NULL};
  static const char *const dir[] = DIR_NAMES;
  hexi_status st = cadin_yaml_keys(c, n, "attachment", k);
  if (st) return st;
  a->line = cadin_yaml_line(n);
  if (!cadin_yaml_get(n, "frame") || !cadin_yaml_get(n, "body"))
    return cadin_yaml_bad(c, n, "an attachment needs frame: (an exoskeleton frame) and body: (a model body or ground)%s%s", "", "");
  if ((st = cadin_yaml_string(c, cadin_yaml_get(n, "frame"), "frame", a->frame, sizeof a->frame)) ||
      (st = cadin_yaml_string(c, cadin_yaml_get(n, "body"), "body", a->body, sizeof a->body)))
    return st;
  int found = 0;
  for (int i = 0; i < exo->nframe; i++) found |= !strcmp(exo->frame[i].name, a->frame);
  if (!found)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: attachment: the exoskeleton %s has no frame '%s'", c->path,
                     cadin_yaml_line(cadin_yaml_get(n, "frame")), exo->source, a->frame);
  if (cadin_yaml_get(n, "name")) {
    if ((st = cadin_yaml_string(c, cadin_yaml_get(n, "name"), "name", a->name, sizeof a->name))) return st;
  } else {
    snprintf(a->name, sizeof a->name, "%.60s_to_%.60s", a->frame, a->body);
  }
  /* H: xyz and rpy at the attachment's own level */
  cadin_pose_identity(&a->pose);
  double rpy[3] = {0, 0, 0};
  if (cadin_yaml_get(n, "xyz") && (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "xyz"), "xyz", c->length, a->pose.p))) return st;
  if (cadin_yaml_get(n, "rpy") && (st = cadin_yaml_vec3(c, cadin_yaml_get(n, "rpy"), "rpy", DEG, rpy))) return st;
  hexi_m3_from_rpy(rpy, a->pose.R);
  if ((st = cadin_yaml_pose(c, cadin_yaml_get(n, "misalignment"), "misalignment", &a->offset))) return st;
  struct fy_node *con = cadin_yaml_get(n, "constrain");
  if (!con) {
    for (int d = 0; d < 6; d++) a->constrain[d] = 1;
    return HEXI_OK;
  }
  if (!fy_node_is_sequence(con) || fy_node_sequence_item_count(con) == 0)
    return cadin_yaml_bad(c, con, "constrain needs a list of directions among tx, ty, tz, rx, ry, rz%s%s", "", "");
  for (int i = 0; i < fy_node_sequence_item_count(con); i++) {
    struct fy_node *e = fy_node_sequence_get_by_index(con, i);
    const char *v = fy_node_is_scalar(e) ? fy_node_get_scalar0(e) : NULL;
    int d = 0;
    while (d < 6 && !(v && !strcmp(v, dir[d]))) d++;
    if (d == 6) return cadin_yaml_bad(c, e, "constrain: '%s' is not one of tx, ty, tz, rx, ry, rz%s", v ? v : "?", "");
    a->constrain[d] = 1;
  }
  return HEXI_OK;
}

static hexi_status read_exo(cadin_yaml *c, struct fy_node *n, cadin_study *s) {
  static const char *const k[] = {"file", "placement", "motion", "rails", "attachments", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "exoskeleton", k);
  if (st) return st;
  s->exo_line = cadin_yaml_line(n);
  if (!cadin_yaml_get(n, "file")) return cadin_yaml_bad(c, n, "exoskeleton needs file: (URDF, .any or YAML)%s%s", "", "");
  struct fy_node *file = cadin_yaml_get(n, "file"), *pl = cadin_yaml_get(n, "placement"), *mo = cadin_yaml_get(n, "motion");
  if ((st = cadin_study_file_key(c, file, "exoskeleton file", s->exo_file, sizeof s->exo_file))) return st;
  hexi_error exo_err;
  hexi_error_clear(&exo_err);
  if ((st = cadin_exo_read(s->exo_file, &s->exo, &exo_err)))
    return hexi_fail(c->err, st, "%.800s (exoskeleton of %.150s:%d)", exo_err.msg, c->path, cadin_yaml_line(file));
  if (pl) {
    char v[16];
    if ((st = cadin_yaml_string(c, pl, "placement", v, sizeof v)) || (strcmp(v, "attached") && strcmp(v, "prescribed")))
      return cadin_yaml_bad(c, pl, "placement must be attached or prescribed%s%s", "", "");
    s->placement = strcmp(v, "prescribed") ? CADIN_EXO_ATTACHED : CADIN_EXO_PRESCRIBED;
  }
  if (s->placement == CADIN_EXO_PRESCRIBED && !mo)
    return cadin_yaml_bad(c, n, "placement: prescribed needs motion: (a .mot/.sto whose columns are exoskeleton "
                          "coordinate names)%s%s", "", "");
  if (s->placement == CADIN_EXO_ATTACHED && mo)
    return cadin_yaml_bad(c, mo, "exoskeleton motion: is for placement: prescribed; attached exoskeletons follow the "
                          "human%s%s", "", "");
  if (mo && (st = cadin_study_file_key(c, mo, "exoskeleton motion", s->exo_motion, sizeof s->exo_motion))) return st;
  if (cadin_yaml_get(n, "rails") && (st = apply_rails(c, cadin_yaml_get(n, "rails"), s->exo))) return st;
  struct fy_node *seq;
  int na;
  if ((st = cadin_yaml_items(c, n, "attachments", &seq, &na))) return st;
  if (na == 0)
    return cadin_yaml_bad(c, n, "exoskeleton needs attachments: (at least one exoskeleton frame tied to a body); "
                          "without them nothing holds it%s%s", "", "");
  if (!(s->attach = calloc((size_t)na, sizeof *s->attach))) return hexi_fail(c->err, HEXI_ECOMPUTE, "%s: out of memory", c->path);
  for (; s->nattach < na; s->nattach++)
    if ((st = read_attach(c, fy_node_sequence_get_by_index(seq, s->nattach), s->exo, &s->attach[s->nattach]))) return st;
  for (int i = 0; i < s->nattach; i++)
    for (int j = 0; j < i; j++)
      if (!strcmp(s->attach[i].name, s->attach[j].name))
        return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: attachment name '%s' is used twice (also line %d)", c->path,
                         s->attach[i].line, s->attach[i].name, s->attach[j].line);
  return HEXI_OK;
}

static hexi_status read_recruitment(cadin_yaml *c, struct fy_node *n, cadin_study *s) {
  static const char *const k[] = {"solver", "criterion", "actuator_strength", "residuals", "allow_unbalanced", NULL};
  static const char *const rk[] = {"force", "moment", "body", NULL};
  hexi_status st = cadin_yaml_keys(c, n, "recruitment", k);
  if (st) return st;
  s->recruitment_line = cadin_yaml_line(n);
  struct fy_node *ub = cadin_yaml_get(n, "allow_unbalanced");
  if (ub && (st = cadin_yaml_boolean(c, ub, "allow_unbalanced", &s->allow_unbalanced))) return st;
  struct fy_node *sv = cadin_yaml_get(n, "solver"), *cr = cadin_yaml_get(n, "criterion"), *res = cadin_yaml_get(n, "residuals");
  /* the solver and criterion are parsed by the study against the solver's own rules, with these lines */
  if (sv) {
    if ((st = cadin_yaml_string(c, sv, "solver", s->solver, sizeof s->solver))) return st;
    s->solver_line = cadin_yaml_line(sv);
  }
  if (cr) {
    if ((st = cadin_yaml_string(c, cr, "criterion", s->criterion, sizeof s->criterion))) return st;
    s->criterion_line = cadin_yaml_line(cr);
  }
  struct fy_node *as = cadin_yaml_get(n, "actuator_strength");
  if ((st = cadin_study_opt_number(c, n, "actuator_strength", &s->actuator_strength))) return st;
  if (as && !(s->actuator_strength > 0)) return cadin_yaml_bad(c, as, "actuator_strength must be positive (N m)%s%s", "", "");
  if (!res) return HEXI_OK;
  if ((st = cadin_yaml_keys(c, res, "residuals", rk)) ||
      (st = cadin_study_opt_number(c, res, "force", &s->residual_force)) ||
      (st = cadin_study_opt_number(c, res, "moment", &s->residual_moment)))
    return st;
  if (!(isnan(s->residual_force) || s->residual_force >= 0) || !(isnan(s->residual_moment) || s->residual_moment >= 0))
    return cadin_yaml_bad(c, res, "residual strengths must be >= 0 (N, N m; both 0: no residuals)%s%s", "", "");
  if (cadin_yaml_get(res, "body"))
    return cadin_yaml_string(c, cadin_yaml_get(res, "body"), "body", s->residual_body, sizeof s->residual_body);
  return HEXI_OK;
}

void cadin_study_init(cadin_study *s, const char *path) {
  memset(s, 0, sizeof *s);
  snprintf(s->source, sizeof s->source, "%s", path);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  snprintf(s->name, sizeof s->name, "%s", base);
  char *dot = strrchr(s->name, '.');
  if (dot && dot != s->name) *dot = '\0';
  s->fat_fraction = NAN;
  s->lowpass_hz = NAN;
  s->t_from = -INFINITY;
  s->t_to = INFINITY;
  s->placement = CADIN_EXO_ATTACHED;
  s->actuator_strength = NAN;
  s->residual_force = NAN;
  s->residual_moment = NAN;
  s->length_scale = 1.0;
  /* no interfaces, ground zones, variants or cases (counts 0, arrays NULL); friction directions AnyBody's
   * (friction_normalised 0). Their items start unset when read: cadin_interface_init, cadin_ground_zone_init. */
}

hexi_status cadin_study_read(const char *path, cadin_study **out, hexi_error *err) {
  static const char *const k[] = {"name", "length_unit", "model", "subject", "posture", "motion",
                                  "loads", "exoskeleton", "recruitment", "interfaces", "ground", "variants",
                                  "contact", "cases", NULL};
  *out = NULL;
  const char *bad = cadin_file_problem(path);
  if (bad) return hexi_fail(err, HEXI_EINPUT, "%s: study file %s", path, bad);
  struct fy_document *doc = cadin_yaml_parse(path, err);
  if (!doc) return HEXI_EINPUT;
  cadin_yaml c = {path, 1.0, err};
  cadin_study *s = calloc(1, sizeof *s);
  struct fy_node *root = fy_document_root(doc), *n;
  hexi_status st = HEXI_OK;
  if (!s) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  cadin_study_init(s, path);
  if (!root) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: the study file is empty; see docs/study.md", path);
    goto done;
  }
  if ((st = cadin_yaml_keys(&c, root, "the study file", k)) || (st = cadin_yaml_length_unit(&c, root, "length_unit"))) goto done;
  s->length_scale = c.length;
  if ((n = cadin_yaml_get(root, "name")) && (st = cadin_yaml_string(&c, n, "name", s->name, sizeof s->name))) goto done;
  if ((n = cadin_yaml_get(root, "model"))) {
    s->model_line = cadin_yaml_line(n);
    if ((st = cadin_study_file_key(&c, n, "model", s->model, sizeof s->model))) goto done;
  }
  if ((n = cadin_yaml_get(root, "subject")) && (st = read_subject(&c, n, s))) goto done;
  if ((n = cadin_yaml_get(root, "posture")) && (st = cadin_study_values(&c, n, "posture", &s->nposture, &s->posture)))
    goto done;
  if ((n = cadin_yaml_get(root, "motion")) && (st = read_motion(&c, n, s))) goto done;
  int nload = 0;
  if ((st = cadin_yaml_items(&c, root, "loads", &n, &nload))) goto done;
  if (nload && !(s->load = calloc((size_t)nload, sizeof *s->load))) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  for (; s->nload < nload; s->nload++)
    if ((st = read_load(&c, fy_node_sequence_get_by_index(n, s->nload), s->nload, &s->load[s->nload]))) goto done;
  if ((n = cadin_yaml_get(root, "exoskeleton")) && (st = read_exo(&c, n, s))) goto done;
  if ((n = cadin_yaml_get(root, "recruitment")) && (st = read_recruitment(&c, n, s))) goto done;
  st = cadin_study_read_contact(&c, root, s);
done:
  fy_document_destroy(doc);
  if (st) cadin_study_free(s);
  else *out = s;
  return st;
}

void cadin_study_free(cadin_study *s) {
  if (!s) return;
  free(s->posture);
  free(s->load);
  cadin_exo_free(s->exo);
  free(s->attach);
  cadin_study_free_contact(s);
  free(s);
}
