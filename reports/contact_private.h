/* contact_private.h — private to reports/: the interface writers study_write.c lists. */
#ifndef HEXI_REPORTS_CONTACT_PRIVATE_H
#define HEXI_REPORTS_CONTACT_PRIVATE_H

#include "reports/reports.h"
#include "study/study.h"

#include <stdio.h>

/* interfaces.csv, interfaces.json, contact_nodes.csv of a study with contact (s->contact); 0, or
 * -1 when out of memory or the stream failed. */
int report_interfaces_csv(FILE *fp, const study *s);
int report_interfaces_json(FILE *fp, const study *s);
int report_contact_nodes_csv(FILE *fp, const study *s);

#endif
