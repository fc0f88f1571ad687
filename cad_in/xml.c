/* libxml2 helpers for the XML readers (see xml_private.h). */
#include "cad_in/xml_private.h"
#include "cad_in/text_private.h"

#include <string.h>

xmlDoc *cadin_xml_read(const char *path, const char *what, hexi_error *err) {
  if (!cadin_file_exists(path)) {
    hexi_fail(err, HEXI_EINPUT, "%s: %s file not found", path, what);
    return NULL;
  }
  xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (!doc) {
    const xmlError *xe = xmlGetLastError();
    hexi_fail(err, HEXI_EINPUT, "%s:%d: not well-formed XML (%s)", path, xe ? xe->line : 0,
              xe && xe->message ? cadin_trim(xe->message) : "parse error");
  }
  return doc;
}

xmlNode *cadin_xml_child(const xmlNode *node, const char *name) {
  for (xmlNode *c = node ? node->children : NULL; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && !strcmp((const char *)c->name, name)) return c;
  return NULL;
}
