/* yaml_private.h — helpers shared by the YAML readers in cad_in/ (the exoskeleton
 * description exo_yaml.c and the study file study.c), on libfyaml. Every helper that
 * fails fills the context's error record with "FILE:LINE: message" (HEXI_EINPUT) and
 * returns its status. Private to cad_in. */
#ifndef HEXI_CADIN_YAML_PRIVATE_H
#define HEXI_CADIN_YAML_PRIVATE_H

#include "cad_in/cad_in.h"

#include <libfyaml.h>

/* What a reader knows while it walks one file. */
typedef struct cadin_yaml {
  const char *path; /* the file, for messages */
  double length;    /* metres per length unit of the file (1 until length_unit is read) */
  hexi_error *err;
} cadin_yaml;

/* 1-based line of a node (a mapping or sequence: of its first scalar; an empty one: of the key it is
 * the value of, else of its parent); 0 when unknown. */
int cadin_yaml_line(struct fy_node *n);
/* HEXI_EINPUT "path:line: " + fmt with two string arguments a and b. */
hexi_status cadin_yaml_bad(cadin_yaml *c, struct fy_node *n, const char *fmt, const char *a, const char *b);
/* A finite number. */
hexi_status cadin_yaml_number(cadin_yaml *c, struct fy_node *n, const char *key, double *x);
/* [x, y, z], each multiplied by scale. */
hexi_status cadin_yaml_vec3(cadin_yaml *c, struct fy_node *n, const char *key, double scale, double x[3]);
/* A non-empty scalar that fits in size bytes. */
hexi_status cadin_yaml_string(cadin_yaml *c, struct fy_node *n, const char *key, char *buf, size_t size);
/* true/yes or false/no. */
hexi_status cadin_yaml_boolean(cadin_yaml *c, struct fy_node *n, const char *key, int *b);
/* map is a mapping and every key of it is in allowed (NULL-terminated); what names it in messages. */
hexi_status cadin_yaml_keys(cadin_yaml *c, struct fy_node *map, const char *what, const char *const *allowed);
/* Value of key in map, NULL when absent. */
struct fy_node *cadin_yaml_get(struct fy_node *map, const char *key);
/* {xyz: [..], rpy: [..]} (both optional; absent node: identity) into pose; xyz in the length
 * unit, rpy in degrees (hexi_m3_from_rpy). */
hexi_status cadin_yaml_pose(cadin_yaml *c, struct fy_node *n, const char *key, cadin_pose *out);
/* The sequence under key of root (absent: *seq NULL, *n 0); a non-sequence is an error. */
hexi_status cadin_yaml_items(cadin_yaml *c, struct fy_node *root, const char *key, struct fy_node **seq, int *n);
/* length_unit under key of root (absent: unchanged) into c->length. */
hexi_status cadin_yaml_length_unit(cadin_yaml *c, struct fy_node *root, const char *key);
/* Parse a file; NULL with err filled (line of libfyaml's first message) when it is not YAML. */
struct fy_document *cadin_yaml_parse(const char *path, hexi_error *err);

#endif
