/* Reader for OpenSim motion and storage files (.mot, .sto). Written by hand:
 * no Debian library reads them, and the format is a few header lines and a
 * table of numbers. We need file and line in every message, so we read line by
 * line ourselves. */
#include "cad_in/cad_in.h"
#include "cad_in/text_private.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

void cadin_motion_free(cadin_motion *m) {
  if (!m) return;
  if (m->col_name)
    for (int c = 0; c < m->ncol; c++) free(m->col_name[c]);
  free(m->col_name);
  free(m->time);
  free(m->value);
  free(m);
}

int cadin_motion_column(const cadin_motion *m, const char *name) {
  for (int c = 0; c < m->ncol; c++)
    if (!strcmp(m->col_name[c], name)) return c;
  return -1;
}

hexi_status cadin_motion_columns(const cadin_motion *m, int nname, const char *const *name, int *col, hexi_error *err) {
  for (int i = 0; i < nname; i++)
    if ((col[i] = cadin_motion_column(m, name[i])) < 0)
      return hexi_fail(err, HEXI_EINPUT, "%s: no column '%s' among its %d columns; the motion must give every coordinate the model needs",
                       m->source, name[i], m->ncol);
  return HEXI_OK;
}

void cadin_motion_to_radians(cadin_motion *m, const int *rotational) {
  if (!m->in_degrees) return;
  for (int c = 0; c < m->ncol; c++) {
    if (!rotational[c]) continue;
    for (int r = 0; r < m->nrow; r++) m->value[(size_t)r * m->ncol + c] *= HEXI_PI / 180.0;
  }
  m->in_degrees = 0;
}

/* Header line "key=value": fills key/value (trimmed) and returns 1, else 0. */
static int header_key(char *line, char **key, char **val) {
  char *eq = strchr(line, '=');
  if (!eq) return 0;
  *eq = '\0';
  *key = cadin_trim(line);
  *val = cadin_trim(eq + 1);
  return 1;
}

/* Grow the row arrays to hold at least need rows. */
static hexi_status grow(cadin_motion *m, int *cap, int need, hexi_error *err) {
  if (need <= *cap) return HEXI_OK;
  int nc = *cap ? 2 * *cap : 256;
  while (nc < need) nc *= 2;
  double *t = realloc(m->time, (size_t)nc * sizeof *t);
  if (t) m->time = t;
  double *v = t ? realloc(m->value, (size_t)nc * (m->ncol ? m->ncol : 1) * sizeof *v) : NULL;
  if (!t || !v) return hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory reading %d rows", m->source, need);
  m->value = v;
  *cap = nc;
  return HEXI_OK;
}

hexi_status cadin_motion_read(const char *path, cadin_motion **out, hexi_error *err) {
  *out = NULL;
  /* a folder opens, then reads as nothing; a pipe may stream a motion, so only folders are refused */
  struct stat sb;
  if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
    return hexi_fail(err, HEXI_EINPUT, "%s: motion file is a directory, not a file", path);
  FILE *fp = fopen(path, "r");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open motion file (%s)", path, strerror(errno));
  cadin_motion *m = calloc(1, sizeof *m);
  char *line = NULL, **field = NULL;
  size_t cap = 0;
  int fcap = 0, rcap = 0, time_col = -1, ncol_all = 0;
  long lineno = 0, n_rows_key = -1, n_cols_key = -1;
  hexi_status st = HEXI_OK;
  if (!m) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  snprintf(m->source, sizeof m->source, "%s", path);
  int ended = 0;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    char *s = cadin_trim(line);
    if (!strcmp(s, "endheader")) {
      ended = 1;
      break;
    }
    char *key, *val;
    if (!header_key(s, &key, &val)) continue;
    if (!strcmp(key, "inDegrees")) {
      m->in_degrees_given = 1;
      if (!strcasecmp(val, "yes")) m->in_degrees = 1;
      else if (!strcasecmp(val, "no")) m->in_degrees = 0;
      else {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: inDegrees=%s; write inDegrees=yes or inDegrees=no", path, lineno, val);
        goto done;
      }
    } else if (!strcmp(key, "nRows")) n_rows_key = strtol(val, NULL, 10);
    else if (!strcmp(key, "nColumns")) n_cols_key = strtol(val, NULL, 10);
    else if (!strcmp(key, "version")) m->version = (int)strtol(val, NULL, 10);
  }
  if (!ended) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: no 'endheader' line; an OpenSim .mot/.sto file has header lines ending with 'endheader', then column names",
                   path);
    goto done;
  }
  /* Column names: the first non-empty line after the header. */
  int nf = 0;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    if ((nf = cadin_split_ws(line, &field, &fcap, strchr(line, '\t') != NULL)) < 0) {
      st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
      goto done;
    }
    if (nf > 0) break;
  }
  if (nf == 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: no column names after 'endheader'", path);
    goto done;
  }
  for (int k = 0; k < nf; k++)
    if (!strcmp(field[k], "time")) time_col = k;
  if (time_col < 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: no 'time' column among the %d column names; the first column of a .mot/.sto file is 'time'",
                   path, lineno, nf);
    goto done;
  }
  ncol_all = nf;
  m->ncol = nf - 1;
  m->col_name = calloc(m->ncol ? m->ncol : 1, sizeof *m->col_name);
  if (!m->col_name) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
    goto done;
  }
  for (int k = 0, c = 0; k < nf; k++) {
    if (k == time_col) continue;
    if (!(m->col_name[c++] = strdup(field[k]))) {
      st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
      goto done;
    }
  }
  for (int a = 0; a < m->ncol; a++)
    for (int b = 0; b < a; b++)
      if (!strcmp(m->col_name[a], m->col_name[b])) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: column '%s' appears twice; column names must be unique", path, lineno,
                       m->col_name[a]);
        goto done;
      }
  long names_line = lineno;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    if ((nf = cadin_split_ws(line, &field, &fcap, 0)) < 0) {
      st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
      goto done;
    }
    if (nf == 0) continue;
    if (nf != ncol_all) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: %d values in this row, but line %ld names %d columns", path, lineno, nf,
                     names_line, ncol_all);
      goto done;
    }
    if ((st = grow(m, &rcap, m->nrow + 1, err))) goto done;
    for (int k = 0, c = 0; k < nf; k++) {
      double x;
      if (!cadin_parse_double(field[k], &x)) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: column '%s' holds '%s', not a finite number; fill or cut the gap before reading",
                       path, lineno, k == time_col ? "time" : m->col_name[c], field[k]);
        goto done;
      }
      if (k == time_col) m->time[m->nrow] = x;
      else m->value[(size_t)m->nrow * m->ncol + c++] = x;
    }
    if (m->nrow > 0 && !(m->time[m->nrow] > m->time[m->nrow - 1])) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: time %g s does not increase (previous row %g s); times must be strictly increasing",
                     path, lineno, m->time[m->nrow], m->time[m->nrow - 1]);
      goto done;
    }
    m->nrow++;
  }
  if (m->nrow < 2) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: %d data row%s; a motion needs at least 2", path, m->nrow, m->nrow == 1 ? "" : "s");
    goto done;
  }
  if (n_rows_key >= 0 && n_rows_key != m->nrow)
    hexi_warn("%s: header says nRows=%ld but the file has %d rows; using the rows", path, n_rows_key, m->nrow);
  if (n_cols_key >= 0 && n_cols_key != ncol_all)
    hexi_warn("%s: header says nColumns=%ld but line %ld names %d columns; using the names", path, n_cols_key,
              names_line, ncol_all);
done:
  free(line);
  free(field);
  fclose(fp);
  if (st) cadin_motion_free(m);
  else *out = m;
  return st;
}
