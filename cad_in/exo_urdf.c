/* URDF reader (libxml2): the files the SolidWorks, Fusion and Onshape URDF
 * exporters write. Links become segments, joints joints; meshes are resolved to
 * existing files. Units: URDF is SI (m, kg, kg·m^2, rad). */
#include "cad_in/cad_in.h"
#include "cad_in/exo_private.h"
#include "cad_in/text_private.h"
#include "cad_in/xml_private.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct urdf_ctx {
  const char *path;
  cadin_exo *exo;
  int cap_seg, cap_joint;
  hexi_error *err;
} urdf_ctx;

/* Attribute as a string copied into buf; 0 when absent or too long. */
static int attr(xmlNode *node, const char *name, char *buf, size_t size) {
  buf[0] = '\0';
  xmlChar *v = node ? xmlGetProp(node, (const xmlChar *)name) : NULL;
  if (!v) return 0;
  int ok = strlen((const char *)v) < size;
  if (ok) snprintf(buf, size, "%s", cadin_trim((char *)v));
  xmlFree(v);
  return ok;
}

/* Attribute with n numbers separated by spaces into x; absent keeps x.
 * Returns HEXI_EINPUT naming the element on a malformed value. */
static hexi_status attr_numbers(urdf_ctx *c, xmlNode *node, const char *name, int n, double *x) {
  char buf[512];
  xmlChar *v = node ? xmlGetProp(node, (const xmlChar *)name) : NULL;
  if (!v) return HEXI_OK;
  snprintf(buf, sizeof buf, "%s", (const char *)v);
  xmlFree(v);
  char *p = buf;
  for (int k = 0; k < n; k++) {
    char *end;
    x[k] = strtod(p, &end);
    if (end == p || !isfinite(x[k]))
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: <%s %s=\"%s\">: expected %d number%s", c->path,
                       (int)xmlGetLineNo(node), (const char *)node->name, name, buf, n, n > 1 ? "s" : "");
    p = end;
  }
  while (*p == ' ' || *p == '\t') p++;
  if (*p)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: <%s %s=\"%s\">: expected %d number%s", c->path, (int)xmlGetLineNo(node),
                     (const char *)node->name, name, buf, n, n > 1 ? "s" : "");
  return HEXI_OK;
}

/* <origin xyz rpy> (either may be absent: zero) into pose. */
static hexi_status origin(urdf_ctx *c, xmlNode *parent, cadin_pose *pose) {
  double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
  xmlNode *o = cadin_xml_child(parent, "origin");
  hexi_status st;
  if ((st = attr_numbers(c, o, "xyz", 3, xyz)) || (st = attr_numbers(c, o, "rpy", 3, rpy))) return st;
  memcpy(pose->p, xyz, sizeof xyz);
  hexi_m3_from_rpy(rpy, pose->R);
  return HEXI_OK;
}

/* Folder of package pkg for a URDF at path: an ancestor folder named pkg, a
 * folder pkg next to an ancestor, or pkg in a $ROS_PACKAGE_PATH entry. */
static int package_root(const char *path, const char *pkg, char *root, size_t size) {
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", path);
  struct stat sb;
  for (;;) {
    char *slash = strrchr(dir, '/');
    if (!slash) {
      /* relative path with no folder left: try the current folder */
      if (stat(pkg, &sb) == 0 && S_ISDIR(sb.st_mode)) return snprintf(root, size, "%s", pkg) < (int)size;
      break;
    }
    *slash = '\0';
    const char *base = strrchr(dir, '/') ? strrchr(dir, '/') + 1 : dir;
    if (!strcmp(base, pkg)) return snprintf(root, size, "%s", dir) < (int)size;
    char cand[4400];
    snprintf(cand, sizeof cand, "%s/%s", dir[0] ? dir : "", pkg);
    if (stat(cand, &sb) == 0 && S_ISDIR(sb.st_mode)) return snprintf(root, size, "%s", cand) < (int)size;
    if (!dir[0]) break;
  }
  const char *rpp = getenv("ROS_PACKAGE_PATH");
  if (rpp) {
    char list[4096];
    snprintf(list, sizeof list, "%s", rpp);
    for (char *save = NULL, *tok = strtok_r(list, ":", &save); tok; tok = strtok_r(NULL, ":", &save)) {
      char cand[4400];
      snprintf(cand, sizeof cand, "%s/%s", tok, pkg);
      if (stat(cand, &sb) == 0 && S_ISDIR(sb.st_mode)) return snprintf(root, size, "%s", cand) < (int)size;
    }
  }
  return 0;
}

/* Resolve a URDF mesh filename to a path; "" when the package is not found. */
static void resolve_mesh(const char *urdf, const char *name, char *out, size_t size) {
  out[0] = '\0';
  if (!strncmp(name, "package://", 10)) {
    const char *rest = name + 10, *slash = strchr(rest, '/');
    if (!slash) return;
    char pkg[256], root[4096];
    snprintf(pkg, sizeof pkg, "%.*s", (int)(slash - rest), rest);
    if (package_root(urdf, pkg, root, sizeof root)) snprintf(out, size, "%s%s", root, slash);
    return;
  }
  if (!strncmp(name, "file://", 7)) name += 7;
  cadin_path_relative_to(urdf, name, out, size);
}

static hexi_status read_meshes(urdf_ctx *c, xmlNode *link, cadin_exo_segment *s, const char *tag, int collision) {
  hexi_status st;
  int cap = s->nmesh;
  for (xmlNode *v = link->children; v; v = v->next) {
    if (v->type != XML_ELEMENT_NODE || strcmp((const char *)v->name, tag)) continue;
    xmlNode *mesh = cadin_xml_child(cadin_xml_child(v, "geometry"), "mesh");
    if (!mesh) {
      hexi_note("%s:%d: link '%s': <%s> geometry is not a mesh (box, cylinder or sphere); skipped", c->path,
                (int)xmlGetLineNo(v), s->name, tag);
      continue;
    }
    char fname[4096];
    if (!attr(mesh, "filename", fname, sizeof fname) || !fname[0])
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: link '%s': <mesh> without filename", c->path, (int)xmlGetLineNo(mesh),
                       s->name);
    if ((st = cadin_exo_grow((void **)&s->mesh, &cap, s->nmesh + 1, sizeof *s->mesh, c->err))) return st;
    cadin_exo_mesh *m = &s->mesh[s->nmesh++];
    resolve_mesh(c->path, fname, m->file, sizeof m->file);
    const char *bad = m->file[0] ? cadin_file_problem(m->file) : "not found";
    if (bad)
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: link '%s': mesh file '%s' %s%s%s%s; export the meshes with the URDF",
                       c->path, (int)xmlGetLineNo(mesh), s->name, fname, bad,
                       m->file[0] ? " (looked for " : " (package not found", m->file[0] ? m->file : ")",
                       m->file[0] ? ")" : "");
    snprintf(m->unit, sizeof m->unit, "m");
    m->scale[0] = m->scale[1] = m->scale[2] = 1.0;
    if ((st = attr_numbers(c, mesh, "scale", 3, m->scale))) return st;
    if ((st = origin(c, v, &m->pose))) return st;
    m->collision = collision;
  }
  return HEXI_OK;
}

static hexi_status read_link(urdf_ctx *c, xmlNode *link) {
  cadin_exo *exo = c->exo;
  hexi_status st;
  if ((st = cadin_exo_grow((void **)&exo->segment, &c->cap_seg, exo->nsegment + 1, sizeof *exo->segment, c->err)))
    return st;
  cadin_exo_segment *s = &exo->segment[exo->nsegment++];
  s->line = (int)xmlGetLineNo(link);
  if (!attr(link, "name", s->name, sizeof s->name) || !s->name[0])
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: <link> without a name (or longer than %d characters)", c->path, s->line,
                     CADIN_LABEL_MAX - 1);
  cadin_pose_identity(&s->pose0);
  xmlNode *in = cadin_xml_child(link, "inertial");
  if (!in)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: link '%s' has no <inertial>; export mass properties with the URDF", c->path,
                     s->line, s->name);
  cadin_pose ip;
  if ((st = origin(c, in, &ip))) return st;
  memcpy(s->com, ip.p, sizeof s->com);
  xmlNode *mass = cadin_xml_child(in, "mass"), *inertia = cadin_xml_child(in, "inertia");
  if (!mass || !inertia)
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: link '%s': <inertial> needs <mass value> and <inertia ixx..izz>", c->path,
                     (int)xmlGetLineNo(in), s->name);
  s->mass = NAN;
  if ((st = attr_numbers(c, mass, "value", 1, &s->mass))) return st;
  static const char *const comp[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  static const int at[6][2] = {{0, 0}, {1, 3}, {2, 6}, {4, 4}, {5, 7}, {8, 8}};
  double I[9];
  for (int k = 0; k < 6; k++) {
    double v = NAN;
    if ((st = attr_numbers(c, inertia, comp[k], 1, &v))) return st;
    if (isnan(v))
      return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: link '%s': <inertia> lacks %s", c->path, (int)xmlGetLineNo(inertia),
                       s->name, comp[k]);
    I[at[k][0]] = I[at[k][1]] = v;
  }
  /* URDF gives the inertia in the <inertial> origin's axes; hexi keeps link axes. */
  cadin_inertia_rotate(ip.R, I, s->inertia);
  if ((st = read_meshes(c, link, s, "visual", 0))) return st;
  return read_meshes(c, link, s, "collision", 1);
}

static hexi_status read_joint(urdf_ctx *c, xmlNode *jn) {
  cadin_exo *exo = c->exo;
  hexi_status st;
  if ((st = cadin_exo_grow((void **)&exo->joint, &c->cap_joint, exo->njoint + 1, sizeof *exo->joint, c->err))) return st;
  cadin_exo_joint *j = &exo->joint[exo->njoint++];
  j->line = (int)xmlGetLineNo(jn);
  char type[64];
  attr(jn, "name", j->name, sizeof j->name);
  attr(jn, "type", type, sizeof type);
  if (!strcmp(type, "fixed")) j->type = CADIN_JOINT_FIXED;
  else if (!strcmp(type, "revolute")) j->type = CADIN_JOINT_REVOLUTE;
  else if (!strcmp(type, "continuous")) j->type = CADIN_JOINT_CONTINUOUS;
  else if (!strcmp(type, "prismatic")) j->type = CADIN_JOINT_PRISMATIC;
  else
    return hexi_fail(c->err, HEXI_EINPUT,
                     "%s:%d: joint '%s' has type '%s'; hexi supports fixed, revolute, continuous and prismatic joints "
                     "(floating and planar are not supported)",
                     c->path, j->line, j->name, type);
  attr(cadin_xml_child(jn, "parent"), "link", j->parent, sizeof j->parent);
  attr(cadin_xml_child(jn, "child"), "link", j->child, sizeof j->child);
  if (!j->parent[0] || !j->child[0])
    return hexi_fail(c->err, HEXI_EINPUT, "%s:%d: joint '%s' needs <parent link> and <child link>", c->path, j->line,
                     j->name);
  if ((st = origin(c, jn, &j->origin))) return st;
  hexi_v3_set(j->axis, 1, 0, 0);
  if ((st = attr_numbers(c, cadin_xml_child(jn, "axis"), "xyz", 3, j->axis))) return st;
  xmlNode *lim = cadin_xml_child(jn, "limit");
  if (lim && (j->type == CADIN_JOINT_REVOLUTE || j->type == CADIN_JOINT_PRISMATIC)) {
    j->has_limits = 1;
    if ((st = attr_numbers(c, lim, "lower", 1, &j->lower)) || (st = attr_numbers(c, lim, "upper", 1, &j->upper))) return st;
  }
  if (lim && ((st = attr_numbers(c, lim, "effort", 1, &j->effort)) || (st = attr_numbers(c, lim, "velocity", 1, &j->velocity))))
    return st;
  return HEXI_OK;
}

hexi_status cadin_exo_read_urdf(const char *path, cadin_exo **out, hexi_error *err) {
  *out = NULL;
  xmlDoc *doc = cadin_xml_read(path, "URDF", err);
  if (!doc) return HEXI_EINPUT;
  urdf_ctx c = {path, calloc(1, sizeof(cadin_exo)), 0, 0, err};
  hexi_status st = HEXI_OK;
  xmlNode *robot = xmlDocGetRootElement(doc);
  if (!c.exo) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  snprintf(c.exo->source, sizeof c.exo->source, "%s", path);
  snprintf(c.exo->format, sizeof c.exo->format, "URDF");
  if (!robot || strcmp((const char *)robot->name, "robot")) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: the root element is not <robot>; is this a URDF file?", path);
    goto done;
  }
  attr(robot, "name", c.exo->name, sizeof c.exo->name);
  for (xmlNode *n = robot->children; n && !st; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (!strcmp((const char *)n->name, "link")) st = read_link(&c, n);
    else if (!strcmp((const char *)n->name, "joint")) st = read_joint(&c, n);
  }
  if (!st) st = cadin_exo_validate(c.exo, err);
done:
  xmlFreeDoc(doc);
  if (st) cadin_exo_free(c.exo);
  else *out = c.exo;
  return st;
}
