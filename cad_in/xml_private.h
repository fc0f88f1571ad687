/* xml_private.h — libxml2 helpers shared by the XML readers in cad_in/
 * (ExternalLoads, URDF). Private to cad_in. */
#ifndef HEXI_CADIN_XML_PRIVATE_H
#define HEXI_CADIN_XML_PRIVATE_H

#include "core/core.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

/* Parse an XML file without network access and without libxml2 printing to
 * stderr. On failure returns NULL and fills err (HEXI_EINPUT) with
 * "<path>:<line>: not well-formed XML (...)", or "<path>: <what> file not found". */
xmlDoc *cadin_xml_read(const char *path, const char *what, hexi_error *err);
/* First element child of node (may be NULL) named name, or NULL. */
xmlNode *cadin_xml_child(const xmlNode *node, const char *name);

#endif
