/* xml_private.h — libxml2 helpers shared by the XML readers in cad_in/
 * (ExternalLoads, URDF). Private to cad_in. */
#ifndef HEXI_CADIN_XML_PRIVATE_H
#define HEXI_CADIN_XML_PRIVATE_H

#include "core/core.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

/* Parse an XML file without network access, with line numbers past 65535, and without
 * libxml2 printing to stderr. On failure returns NULL and fills err (HEXI_EINPUT) with
 * "<path>:<line>: not well-formed XML (<the first error>)", or "<path>: <what> file not found". */
xmlDoc *cadin_xml_read(const char *path, const char *what, hexi_error *err);
/* The same from len bytes of text in memory when text is not NULL (path names it in
 * messages); from the file path otherwise. */
xmlDoc *cadin_xml_parse(const char *path, const char *text, size_t len, const char *what, hexi_error *err);
/* First element child of node (may be NULL) named name, or NULL. */
xmlNode *cadin_xml_child(const xmlNode *node, const char *name);
/* Text of the first child element named name, without leading and trailing white space,
 * into buf (size bytes). Returns 1 when found, 0 when there is no such child (buf ""),
 * -1 when the text does not fit (buf ""). */
int cadin_xml_child_text(const xmlNode *node, const char *name, char *buf, size_t size);

#endif
