/* Units and names stored in mesh files that assimp 5.2 does not hand over:
 * the COLLADA <unit> element (assimp applies it to the root node, but does not
 * tell which it was) and the 3MF <model unit="..."> attribute and object names
 * (assimp ignores both). libxml2 reads the XML, libzip opens the 3MF package. */
#include "cad_in/cad_in.h"
#include "cad_in/mesh_private.h"

#include <libxml/xmlreader.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <zip.h>

/* Units hexi knows: short name (what `--unit` takes and mesh->unit shows),
 * metres per unit, the 3MF spelling, and whether --unit accepts it. */
typedef struct unit_def {
  const char *name;
  double scale;
  const char *name_3mf;
  int option;
} unit_def;

static const unit_def units[] = {
    {"mm", 1e-3, "millimeter", 1}, {"cm", 1e-2, "centimeter", 1}, {"m", 1.0, "meter", 1},
    {"in", 0.0254, "inch", 1},     {"um", 1e-6, "micron", 0},     {"ft", 0.3048, "foot", 0},
};
static const int nunits = (int)(sizeof units / sizeof units[0]);

/* Two scales name the same unit when they agree to this relative tolerance
 * (COLLADA writers print 0.0254 or 0.025400000000000002). */
#define UNIT_MATCH_REL 1e-9

double cadin_unit_scale(const char *unit) {
  if (!unit) return 0;
  for (int i = 0; i < nunits; i++)
    if (units[i].option && !strcmp(unit, units[i].name)) return units[i].scale;
  return 0;
}

/* Short name of a scale (metres per unit), or NULL when it is none of ours. */
static const char *unit_name_of(double scale) {
  for (int i = 0; i < nunits; i++)
    if (fabs(scale - units[i].scale) <= UNIT_MATCH_REL * units[i].scale) return units[i].name;
  return NULL;
}

static xmlChar *attr(xmlTextReaderPtr r, const char *name) { return xmlTextReaderGetAttribute(r, (const xmlChar *)name); }

static int is_element(xmlTextReaderPtr r, const char *local) {
  return xmlTextReaderNodeType(r) == XML_READER_TYPE_ELEMENT &&
         !strcmp((const char *)xmlTextReaderConstLocalName(r), local);
}

hexi_status cadin_collada_unit(const char *path, double *meter, char *name, size_t name_size, hexi_error *err) {
  *meter = 1.0;
  snprintf(name, name_size, "m");
  xmlTextReaderPtr r = xmlReaderForFile(path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (!r) return hexi_fail(err, HEXI_EINPUT, "%s: cannot read the COLLADA file as XML", path);
  hexi_status st = HEXI_OK;
  int rc;
  while ((rc = xmlTextReaderRead(r)) == 1) {
    if (xmlTextReaderNodeType(r) != XML_READER_TYPE_ELEMENT) continue;
    const char *local = (const char *)xmlTextReaderConstLocalName(r);
    if (!strncmp(local, "library_", 8) || !strcmp(local, "scene")) break; /* past <asset>: no unit */
    if (strcmp(local, "unit") != 0) continue;
    xmlChar *m = attr(r, "meter"), *n = attr(r, "name");
    if (m) {
      char *end;
      double v = strtod((const char *)m, &end);
      if (end == (char *)m || !isfinite(v) || v <= 0)
        st = hexi_fail(err, HEXI_EINPUT, "%s:%d: <unit meter=\"%s\"> is not a positive number of metres; fix the file or give --unit",
                       path, xmlTextReaderGetParserLineNumber(r), (const char *)m);
      else
        *meter = v;
    }
    const char *known = unit_name_of(*meter);
    if (known)
      snprintf(name, name_size, "%s", known);
    else if (n)
      snprintf(name, name_size, "%s", (const char *)n);
    else
      snprintf(name, name_size, "%.6gm", *meter);
    xmlFree(m);
    xmlFree(n);
    break;
  }
  if (rc < 0 && st == HEXI_OK) st = hexi_fail(err, HEXI_EINPUT, "%s: the COLLADA file is not well-formed XML", path);
  xmlFreeTextReader(r);
  return st;
}

/* ---------------------------------------------------------------- 3MF */

static int zip_read_cb(void *ctx, char *buf, int len) { return (int)zip_fread((zip_file_t *)ctx, buf, (zip_uint64_t)len); }
static int zip_close_cb(void *ctx) { return 0; }

/* Target of the 3dmodel relationship in _rels/.rels, without the leading '/'. */
static int model_part_name(zip_t *za, char *target, size_t target_size) {
  zip_file_t *zf = zip_fopen(za, "_rels/.rels", ZIP_FL_NOCASE);
  if (!zf) return 0;
  int found = 0;
  xmlTextReaderPtr r = xmlReaderForIO(zip_read_cb, zip_close_cb, zf, NULL, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  while (r && !found && xmlTextReaderRead(r) == 1) {
    if (!is_element(r, "Relationship")) continue;
    xmlChar *type = attr(r, "Type"), *tgt = attr(r, "Target");
    size_t lt = type ? strlen((const char *)type) : 0;
    if (tgt && lt >= 8 && !strcasecmp((const char *)type + lt - 8, "/3dmodel")) {
      const char *t = (const char *)tgt;
      snprintf(target, target_size, "%s", t[0] == '/' ? t + 1 : t);
      found = 1;
    }
    xmlFree(type);
    xmlFree(tgt);
  }
  if (r) xmlFreeTextReader(r);
  zip_fclose(zf);
  return found;
}

static hexi_status push_object(cadin_3mf_info *info, int id, const char *name, const char *path, hexi_error *err) {
  int *ids = realloc(info->object_id, sizeof(int) * (size_t)(info->nobject + 1));
  if (ids) info->object_id = ids;
  char **names = realloc(info->object_name, sizeof(char *) * (size_t)(info->nobject + 1));
  if (names) info->object_name = names;
  char *copy = strdup(name);
  if (!ids || !names || !copy) {
    free(copy);
    return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory reading object names", path);
  }
  info->object_id[info->nobject] = id;
  info->object_name[info->nobject] = copy;
  info->nobject++;
  return HEXI_OK;
}

hexi_status cadin_3mf_read(const char *path, cadin_3mf_info *info, hexi_error *err) {
  memset(info, 0, sizeof *info);
  info->unit_scale = 1e-3; /* the 3MF core spec's default: millimeter */
  snprintf(info->unit, sizeof info->unit, "mm");
  int zerr = 0;
  zip_t *za = zip_open(path, ZIP_RDONLY, &zerr);
  if (!za) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, zerr);
    hexi_status st = hexi_fail(err, HEXI_EINPUT, "%s: not a 3MF package (cannot open it as a zip archive: %s); export 3MF again or use STL",
                               path, zip_error_strerror(&ze));
    zip_error_fini(&ze);
    return st;
  }
  char target[1024];
  if (!model_part_name(za, target, sizeof target)) snprintf(target, sizeof target, "3D/3dmodel.model");
  zip_file_t *zf = zip_fopen(za, target, ZIP_FL_NOCASE);
  if (!zf) {
    zip_close(za);
    return hexi_fail(err, HEXI_EINPUT, "%s: the 3MF package has no 3D model part '%s'", path, target);
  }
  hexi_status st = HEXI_OK;
  xmlTextReaderPtr r = xmlReaderForIO(zip_read_cb, zip_close_cb, zf, NULL, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_HUGE);
  int rc = r ? xmlTextReaderRead(r) : -1;
  while (rc == 1 && st == HEXI_OK) {
    if (is_element(r, "model")) {
      xmlChar *u = attr(r, "unit");
      if (u) {
        int k = -1;
        for (int i = 0; i < nunits; i++)
          if (!strcmp((const char *)u, units[i].name_3mf)) k = i;
        if (k < 0)
          st = hexi_fail(err, HEXI_EINPUT, "%s: <model unit=\"%s\"> is not a 3MF unit (micron, millimeter, centimeter, inch, foot, meter); give --unit",
                         path, (const char *)u);
        else {
          info->unit_scale = units[k].scale;
          snprintf(info->unit, sizeof info->unit, "%s", units[k].name);
        }
        xmlFree(u);
      }
    } else if (is_element(r, "object")) {
      xmlChar *id = attr(r, "id"), *name = attr(r, "name");
      if (id && name && name[0]) st = push_object(info, atoi((const char *)id), (const char *)name, path, err);
      xmlFree(id);
      xmlFree(name);
    } else if (is_element(r, "mesh")) {
      rc = xmlTextReaderNext(r); /* skip vertices and triangles: assimp reads those */
      continue;
    }
    rc = xmlTextReaderRead(r);
  }
  if (rc < 0 && st == HEXI_OK) st = hexi_fail(err, HEXI_EINPUT, "%s: the 3D model part '%s' is not well-formed XML", path, target);
  if (r) xmlFreeTextReader(r);
  zip_fclose(zf);
  zip_close(za);
  if (st != HEXI_OK) cadin_3mf_free(info);
  return st;
}

void cadin_3mf_free(cadin_3mf_info *info) {
  for (int i = 0; i < info->nobject; i++) free(info->object_name[i]);
  free(info->object_name);
  free(info->object_id);
  info->object_name = NULL;
  info->object_id = NULL;
  info->nobject = 0;
}
