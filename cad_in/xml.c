/* libxml2 helpers for the XML readers (see xml_private.h). */
#include "cad_in/xml_private.h"
#include "cad_in/text_private.h"

#include <stdio.h>
#include <string.h>

/* Line numbers past 65535 (long .osim files), no network access. */
static const int XML_OPTIONS = XML_PARSE_NONET | XML_PARSE_BIG_LINES;

/* The first XML error of a parse (libxml2 reports later errors caused by the first). */
typedef struct xml_first_error {
  int set, line;
  char msg[512];
} xml_first_error;

static void keep_first_error(void *user, xmlErrorPtr e) {
  xml_first_error *first = user;
  if (first->set || !e || e->level < XML_ERR_ERROR) return;
  first->set = 1;
  first->line = e->line;
  snprintf(first->msg, sizeof first->msg, "%s", e->message ? e->message : "unreadable");
  cadin_trim(first->msg);
}

xmlDoc *cadin_xml_parse(const char *path, const char *text, size_t len, const char *what, hexi_error *err) {
  const char *bad = text ? NULL : cadin_file_problem(path);
  if (bad) {
    hexi_fail(err, HEXI_EINPUT, "%s: %s file %s", path, what, bad);
    return NULL;
  }
  xmlParserCtxt *ctx = xmlNewParserCtxt();
  if (!ctx) {
    hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    return NULL;
  }
  xml_first_error first = {0};
  xmlSetStructuredErrorFunc(&first, keep_first_error);
  xmlDoc *doc = text ? xmlCtxtReadMemory(ctx, text, (int)len, path, NULL, XML_OPTIONS)
                     : xmlCtxtReadFile(ctx, path, NULL, XML_OPTIONS);
  xmlSetStructuredErrorFunc(NULL, NULL);
  int wellformed = ctx->wellFormed;
  xmlFreeParserCtxt(ctx);
  if (!doc || !wellformed) { /* libxml2 also reports errors (namespaces) in documents it parsed: those are kept */
    xmlFreeDoc(doc);
    hexi_fail(err, HEXI_EINPUT, "%s:%d: not well-formed XML (%s)", path, first.line,
              first.set ? first.msg : "parse error");
    return NULL;
  }
  return doc;
}

xmlDoc *cadin_xml_read(const char *path, const char *what, hexi_error *err) {
  return cadin_xml_parse(path, NULL, 0, what, err);
}

xmlNode *cadin_xml_child(const xmlNode *node, const char *name) {
  for (xmlNode *c = node ? node->children : NULL; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && !strcmp((const char *)c->name, name)) return c;
  return NULL;
}

int cadin_xml_child_text(const xmlNode *node, const char *name, char *buf, size_t size) {
  buf[0] = '\0';
  xmlNode *c = cadin_xml_child(node, name);
  if (!c) return 0;
  xmlChar *t = xmlNodeGetContent(c);
  if (!t) return 1;
  char *s = cadin_trim((char *)t);
  int ok = strlen(s) < size;
  snprintf(buf, size, "%s", ok ? s : "");
  xmlFree(t);
  return ok ? 1 : -1;
}
