/* json_private.h — private to reports/: how the JSON reports are put on a stream. */
#ifndef HEXI_REPORTS_JSON_PRIVATE_H
#define HEXI_REPORTS_JSON_PRIVATE_H

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>

/* Write the cJSON tree root to fp, indented, with a final newline, and free it; -1 when out
 * of memory (nothing written). */
static inline int report_put_json(FILE *fp, cJSON *root) {
  char *text = cJSON_Print(root);
  if (text) fprintf(fp, "%s\n", text);
  free(text);
  cJSON_Delete(root);
  return text ? 0 : -1;
}

#endif
