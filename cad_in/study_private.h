/* study_private.h — the parts of the study reader shared by study.c (the file, subject, motion,
 * loads, exoskeleton, recruitment) and study_contact.c (interfaces, ground zones, variants, contact
 * options, static cases). Every function that fails fills the context's error record with
 * "FILE:LINE: message" and returns its status. Private to cad_in. */
#ifndef HEXI_CADIN_STUDY_PRIVATE_H
#define HEXI_CADIN_STUDY_PRIVATE_H

#include "cad_in/cad_in.h"
#include "cad_in/yaml_private.h"

/* A file named by key (node n): resolved against the study's folder into out, must exist. */
hexi_status cadin_study_file_key(cadin_yaml *c, struct fy_node *n, const char *key, char *out, size_t size);
/* Optional number under key of map into *x (unchanged when absent). */
hexi_status cadin_study_opt_number(cadin_yaml *c, struct fy_node *map, const char *key, double *x);
/* A map of name: number into a new array *value of *nvalue entries, both readings (value_rad from
 * degrees, value_m from the length unit); what names the map in messages. */
hexi_status cadin_study_values(cadin_yaml *c, struct fy_node *map, const char *what, int *nvalue,
                               cadin_study_value **value);
/* The exoskeleton joint a rail value names, checked: the joint exists, is not fixed, and the value
 * (rail->value_rad for a revolute joint, value_m for a prismatic one) lies inside its limits.
 * *joint is its index in exo->joint. */
hexi_status cadin_study_rail(cadin_yaml *c, const cadin_exo *exo, const cadin_study_value *rail, int *joint);
/* The contact keys of the study file's root (interfaces, ground, variants, contact, cases) into s;
 * s->exo and s->motion are already read. */
hexi_status cadin_study_read_contact(cadin_yaml *c, struct fy_node *root, cadin_study *s);
/* Free what the contact keys allocated (interfaces, ground zones, variants, cases). */
void cadin_study_free_contact(cadin_study *s);

#endif
