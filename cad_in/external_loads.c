/* Reader for OpenSim ExternalLoads .xml files (libxml2) and the force-plate
 * .mot they name. */
#include "cad_in/cad_in.h"
#include "cad_in/text_private.h"
#include "cad_in/xml_private.h"

#include <stdlib.h>
#include <string.h>

static const char *const axis_suffix[3] = {"x", "y", "z"};

/* Depth-first search for the first element named name. */
static xmlNode *find_element(xmlNode *node, const char *name) {
  for (xmlNode *c = node; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (!strcmp((const char *)c->name, name)) return c;
    xmlNode *f = find_element(c->children, name);
    if (f) return f;
  }
  return NULL;
}

void cadin_external_loads_free(cadin_external_loads *l) {
  if (!l) return;
  free(l->force);
  cadin_motion_free(l->data);
  free(l);
}

/* Columns identifier+x/y/z of the data, or a message naming the missing ones. */
static hexi_status resolve(const cadin_external_loads *l, const cadin_external_force *f, const char *what,
                           const char *id, int col[3], hexi_error *err) {
  for (int k = 0; k < 3; k++) {
    char name[2 * CADIN_LABEL_MAX];
    snprintf(name, sizeof name, "%s%s", id, axis_suffix[k]);
    if ((col[k] = cadin_motion_column(l->data, name)) < 0)
      return hexi_fail(err, HEXI_EINPUT,
                       "%s:%d: ExternalForce '%s': %s_identifier '%s' needs column '%s' in %s, which has no such column; "
                       "check the identifier or the data file",
                       l->source, f->line, f->name, what, id, name, l->datafile);
  }
  return HEXI_OK;
}

hexi_status cadin_external_loads_read(const char *path, cadin_external_loads **out, hexi_error *err) {
  *out = NULL;
  xmlDoc *doc = cadin_xml_read(path, "external loads", err);
  if (!doc) return HEXI_EINPUT;
  hexi_status st = HEXI_OK;
  cadin_external_loads *l = calloc(1, sizeof *l);
  xmlNode *el = find_element(xmlDocGetRootElement(doc), "ExternalLoads");
  if (!l) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  snprintf(l->source, sizeof l->source, "%s", path);
  l->lowpass_hz = -1;
  if (!el) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: no <ExternalLoads> element; is this an OpenSim external loads file?", path);
    goto done;
  }
  char buf[4096];
  if (cadin_xml_child_text(el, "datafile", buf, sizeof buf) < 0 || !buf[0]) {
    st = hexi_fail(err, HEXI_EINPUT, "%s:%d: <datafile> is missing or empty; name the force-plate .mot file (relative to this file)",
                   path, (int)xmlGetLineNo(el));
    goto done;
  }
  const char *bad =
      cadin_path_relative_to(path, buf, l->datafile, sizeof l->datafile) ? "not found" : cadin_file_problem(l->datafile);
  if (bad) {
    st = hexi_fail(err, HEXI_EINPUT, "%s:%d: <datafile> '%s' %s (looked for %s; it is taken relative to this file)",
                   path, (int)xmlGetLineNo(cadin_xml_child(el, "datafile")), buf, bad, l->datafile);
    goto done;
  }
  char lp[64];
  if (cadin_xml_child_text(el, "lowpass_cutoff_frequency_for_load_kinematics", lp, sizeof lp) > 0 && lp[0]) {
    double x;
    if (cadin_parse_double(lp, &x) && x > 0) l->lowpass_hz = x;
  }
  if ((st = cadin_motion_read(l->datafile, &l->data, err))) goto done;
  xmlNode *objects = cadin_xml_child(el, "objects");
  int cap = 0;
  for (xmlNode *c = objects ? objects->children : NULL; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (strcmp((const char *)c->name, "ExternalForce")) {
      hexi_warn("%s:%d: <%s> in <objects> is not supported (only ExternalForce); skipped", path, (int)xmlGetLineNo(c),
                (const char *)c->name);
      continue;
    }
    cadin_external_force f;
    memset(&f, 0, sizeof f);
    f.line = (int)xmlGetLineNo(c);
    xmlChar *nm = xmlGetProp(c, (const xmlChar *)"name");
    snprintf(f.name, sizeof f.name, "%s", nm ? (const char *)nm : "");
    xmlFree(nm);
    char flag[16];
    cadin_xml_child_text(c, "isDisabled", flag, sizeof flag);
    int disabled = !strcmp(flag, "true");
    cadin_xml_child_text(c, "appliesForce", flag, sizeof flag);
    if (!strcmp(flag, "false")) disabled = 1;
    if (disabled) {
      hexi_note("%s:%d: ExternalForce '%s' is disabled; skipped", path, f.line, f.name);
      continue;
    }
    struct {
      const char *tag;
      char *dst;
    } fields[] = {{"applied_to_body", f.applied_to_body},     {"force_expressed_in_body", f.force_expressed_in_body},
                  {"point_expressed_in_body", f.point_expressed_in_body}, {"force_identifier", f.force_identifier},
                  {"point_identifier", f.point_identifier},   {"torque_identifier", f.torque_identifier},
                  {"data_source_name", f.data_source_name}};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++)
      if (cadin_xml_child_text(c, fields[k].tag, fields[k].dst, CADIN_LABEL_MAX) < 0) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%d: ExternalForce '%s': <%s> is longer than %d characters", path, f.line,
                       f.name, fields[k].tag, CADIN_LABEL_MAX - 1);
        goto done;
      }
    if (!f.applied_to_body[0] || !f.force_identifier[0]) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%d: ExternalForce '%s' needs <applied_to_body> and <force_identifier>", path,
                     f.line, f.name);
      goto done;
    }
    if (!f.force_expressed_in_body[0]) snprintf(f.force_expressed_in_body, sizeof f.force_expressed_in_body, "ground");
    if (!f.point_expressed_in_body[0]) snprintf(f.point_expressed_in_body, sizeof f.point_expressed_in_body, "ground");
    for (int k = 0; k < 3; k++) f.col_point[k] = f.col_torque[k] = -1;
    if ((st = resolve(l, &f, "force", f.force_identifier, f.col_force, err))) goto done;
    if (f.point_identifier[0] && (st = resolve(l, &f, "point", f.point_identifier, f.col_point, err))) goto done;
    if (f.torque_identifier[0] && (st = resolve(l, &f, "torque", f.torque_identifier, f.col_torque, err))) goto done;
    if (l->nforce == cap) {
      cap = cap ? 2 * cap : 4;
      cadin_external_force *g = realloc(l->force, (size_t)cap * sizeof *g);
      if (!g) {
        st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
        goto done;
      }
      l->force = g;
    }
    l->force[l->nforce++] = f;
  }
  if (l->nforce == 0) hexi_warn("%s: no enabled ExternalForce elements; no external loads will act", path);
done:
  xmlFreeDoc(doc);
  if (st) cadin_external_loads_free(l);
  else *out = l;
  return st;
}

hexi_status cadin_external_loads_check_bodies(const cadin_external_loads *l, int nbody, const char *const *body_name,
                                              hexi_error *err) {
  for (int i = 0; i < l->nforce; i++) {
    const cadin_external_force *f = &l->force[i];
    const char *names[3] = {f->applied_to_body, f->force_expressed_in_body, f->point_expressed_in_body};
    const char *role[3] = {"applied_to_body", "force_expressed_in_body", "point_expressed_in_body"};
    for (int k = 0; k < 3; k++) {
      if (k > 0 && !strcmp(names[k], "ground")) continue;
      int found = 0;
      for (int b = 0; b < nbody && !found; b++) found = !strcmp(body_name[b], names[k]);
      if (!found)
        return hexi_fail(err, HEXI_EINPUT, "%s:%d: ExternalForce '%s': %s '%s' is not a body of the model; use one of its body names",
                         l->source, f->line, f->name, role[k], names[k]);
    }
  }
  return HEXI_OK;
}
