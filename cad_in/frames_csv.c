/* Reader for the frames CSV (the format reports/frames_csv.c writes). Written by
 * hand: the format is plain comma-separated numbers with no quoting, and we need
 * line and column in every message, which no Debian CSV library gives. */
#include "cad_in/cad_in.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { COL_NAME, COL_LINE, COL_NODE, COL_ANGLE, COL_O, COL_N = COL_O + 3, COL_T = COL_N + 3, COL_B = COL_T + 3,
       COL_AREA = COL_B + 3, COL_H, COL_GAP = COL_H + 3, NCOL };

static const char *col_names[NCOL] = {"name", "line", "node", "angle_deg", "ox", "oy", "oz", "nx", "ny", "nz",
                                      "tx", "ty", "tz", "bx", "by", "bz", "area_m2", "hx", "hy", "hz", "gap_m"};

#define MAX_FIELDS 256

/* Split line in place at commas; strips the line ending. Returns the field count. */
static int split(char *line, char **field) {
  size_t len = strlen(line);
  while (len && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
  int n = 0;
  char *p = line;
  for (;;) {
    if (n == MAX_FIELDS) return -1;
    field[n++] = p;
    char *c = strchr(p, ',');
    if (!c) break;
    *c = '\0';
    p = c + 1;
  }
  return n;
}

static int parse_num(const char *s, double *x) {
  char *end;
  errno = 0;
  *x = strtod(s, &end);
  return end != s && *end == '\0' && errno != ERANGE && isfinite(*x);
}

hexi_status cadin_frames_read_csv(const char *path, hexi_frameset *set, hexi_error *err) {
  struct stat sb;
  if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
    return hexi_fail(err, HEXI_EINPUT, "%s: is a directory, not a frames CSV; give the CSV written by 'hexi frames'",
                     path);
  FILE *fp = fopen(path, "r");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open the frames CSV (%s); check the path", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  char *field[MAX_FIELDS];
  int where[NCOL];
  hexi_status st = HEXI_OK;
  long lineno = 1;
  if (getline(&line, &cap, fp) < 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: empty file; expected a frames CSV with header '%s,...'", path,
                   col_names[0]);
    goto done;
  }
  /* a UTF-8 byte order mark (spreadsheets write one) is not part of the first name */
  char *head = line;
  if (!strncmp(head, "\xef\xbb\xbf", 3)) head += 3;
  int nf = split(head, field);
  if (nf < 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s:1: more than %d columns in the header; is this a frames CSV written by "
                   "'hexi frames'?", path, MAX_FIELDS);
    goto done;
  }
  for (int k = 1; k < nf; k++)
    for (int q = 0; q < k; q++)
      if (!strcmp(field[k], field[q])) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:1: column '%s' appears twice in the header (columns %d and %d); "
                       "keep one", path, field[k], q + 1, k + 1);
        goto done;
      }
  int nhead = nf;
  for (int c = 0; c < NCOL; c++) {
    where[c] = -1;
    for (int k = 0; k < nf; k++)
      if (!strcmp(field[k], col_names[c])) where[c] = k;
    if (where[c] < 0 && c < COL_H) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:1: column '%s' missing from the header; is this a frames CSV written by 'hexi frames'?",
                     path, col_names[c]);
      goto done;
    }
  }
  int has_nodes = where[COL_H] >= 0 && where[COL_H + 1] >= 0 && where[COL_H + 2] >= 0 && where[COL_GAP] >= 0;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    if (line[0] == '\n' || line[0] == '\r' || line[0] == '\0') continue;
    nf = split(line, field);
    if (nf != nhead) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: %s%d fields where the header has %d; check the commas of this row",
                     path, lineno, nf < 0 ? "more than " : "", nf < 0 ? MAX_FIELDS : nf, nhead);
      goto done;
    }
    hexi_frame f;
    memset(&f, 0, sizeof f);
    int ncol = has_nodes ? NCOL : COL_H;
    for (int c = 0; c < ncol; c++) {
      int k = where[c];
      const char *s = field[k];
      if (c == COL_NAME) {
        if (!*s || strlen(s) >= sizeof f.name) {
          st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: frame name is empty or longer than %zu characters", path, lineno,
                         sizeof f.name - 1);
          goto done;
        }
        snprintf(f.name, sizeof f.name, "%s", s);
        continue;
      }
      double x;
      if (c == COL_ANGLE && *s == '\0') {
        f.angle_deg = NAN;
        continue;
      }
      /* an integer column: in int's range first, (int)x of a larger number is undefined */
      if (!parse_num(s, &x) ||
          ((c == COL_LINE || c == COL_NODE) && (!(x >= INT_MIN && x <= INT_MAX) || x != (int)x))) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: column '%s' holds '%s', not a finite %s", path, lineno,
                       col_names[c], s, (c == COL_LINE || c == COL_NODE) ? "integer" : "number");
        goto done;
      }
      if (c == COL_LINE) f.line = (int)x;
      else if (c == COL_NODE) f.node = (int)x;
      else if (c == COL_ANGLE) f.angle_deg = x;
      else if (c == COL_AREA) f.area = x;
      else if (c == COL_GAP) f.gap = x;
      else if (c >= COL_H) f.h[c - COL_H] = x;
      else if (c >= COL_B) f.b[c - COL_B] = x;
      else if (c >= COL_T) f.t[c - COL_T] = x;
      else if (c >= COL_N) f.n[c - COL_N] = x;
      else f.o[c - COL_O] = x;
    }
    f.has_node = has_nodes;
    if ((st = hexi_frameset_push(set, &f, err))) goto done;
  }
  set->has_nodes = has_nodes;
  if (set->nframe == 0) st = hexi_fail(err, HEXI_EINPUT, "%s: no frames after the header", path);
done:
  free(line);
  fclose(fp);
  return st;
}
