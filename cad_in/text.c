/* Text and path helpers for the hand-written readers (see text_private.h). */
#include "cad_in/text_private.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

char *cadin_trim(char *s) {
  while (*s && isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  return s;
}

int cadin_split_ws(char *line, char ***field, int *cap, int tabs) {
  size_t len = strlen(line);
  while (len && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
  int n = 0;
  char *p = line;
  if (tabs && !*cadin_trim(line)) return 0;
  for (;;) {
    if (!tabs) {
      while (*p && isspace((unsigned char)*p)) p++;
      if (!*p) break;
    }
    if (n == *cap) {
      int nc = *cap ? 2 * *cap : 64;
      char **f = realloc(*field, (size_t)nc * sizeof *f);
      if (!f) return -1;
      *field = f;
      *cap = nc;
    }
    char *end = p;
    if (tabs) {
      while (*end && *end != '\t') end++;
    } else {
      while (*end && !isspace((unsigned char)*end)) end++;
    }
    int last = *end == '\0';
    *end = '\0';
    (*field)[n++] = tabs ? cadin_trim(p) : p;
    if (last) break;
    p = end + 1;
  }
  return n;
}

int cadin_parse_double(const char *s, double *x) {
  char *end;
  errno = 0;
  *x = strtod(s, &end);
  return end != s && *end == '\0' && errno != ERANGE && isfinite(*x);
}

int cadin_path_relative_to(const char *base, const char *name, char *out, size_t out_size) {
  if (name[0] == '/') return snprintf(out, out_size, "%s", name) >= (int)out_size;
  const char *slash = strrchr(base, '/');
  int dirlen = slash ? (int)(slash - base) : 0;
  int n = slash ? snprintf(out, out_size, "%.*s/%s", dirlen, base, name) : snprintf(out, out_size, "%s", name);
  return n < 0 || n >= (int)out_size;
}

int cadin_file_exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

const char *cadin_file_problem(const char *path) {
  struct stat sb;
  if (stat(path, &sb) != 0) return "not found";
  if (S_ISDIR(sb.st_mode)) return "is a directory, not a file";
  if (!S_ISREG(sb.st_mode)) return "is not a regular file (a device, pipe or socket)";
  return NULL;
}
