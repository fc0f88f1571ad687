/* text_private.h — small text and path helpers shared by the hand-written
 * readers in cad_in/ (motions, loads, exoskeleton files). Private to cad_in. */
#ifndef HEXI_CADIN_TEXT_PRIVATE_H
#define HEXI_CADIN_TEXT_PRIVATE_H

#include <stddef.h>

/* Strip leading and trailing white space (and line endings) in place; returns
 * the first non-space character of s. */
char *cadin_trim(char *s);
/* Split line in place into fields separated by tabs (tabs != 0) or by any run
 * of white space; empty fields between tabs are kept, a trailing line ending is
 * stripped, a blank line gives 0 fields. *field is grown as needed (capacity
 * *cap). Returns the field count, -1 when out of memory. */
int cadin_split_ws(char *line, char ***field, int *cap, int tabs);
/* Parse the whole of s as a finite double. Returns 1 on success. */
int cadin_parse_double(const char *s, double *x);
/* Resolve name against the folder of the file base: absolute names are kept,
 * relative ones become "<dir of base>/<name>". Returns 0 when out fits. */
int cadin_path_relative_to(const char *base, const char *name, char *out, size_t out_size);
/* 1 when path names an existing regular file. */
int cadin_file_exists(const char *path);
/* NULL when path names an existing regular file, else what is wrong with it for a message
 * "<file> <what>": "not found", "is a directory, not a file" or "is not a regular file (a
 * device, pipe or socket)". */
const char *cadin_file_problem(const char *path);

#endif
