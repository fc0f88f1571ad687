/* Reader of pressure-mat exports (cadin_pressure_map_read, cad_in.h): a grid of pressures as a
 * mat's software writes it as CSV (Tekscan, XSENSOR: header lines, a row-label column, commas,
 * semicolons, tabs or spaces). Written by hand, as frames_csv.c, for the line and column in
 * every message. The rules (docs/study.md, "Pressure maps"):
 *  - each line is split at semicolons if it has one, else at tabs, else at commas, else at runs of
 *    spaces; fields are trimmed, empty fields at the end (a trailing separator) dropped; in a line
 *    split at semicolons or tabs a decimal comma reads as a point (0,5 is 0.5);
 *  - a line whose fields are all numbers is a row of the grid; a first field that is not a number
 *    (a row label) is dropped first;
 *  - every other line is skipped (noted with their count): a header, a line of text, a label with
 *    one number (a header entry such as "Rows,44" or "Frame 1"), and a first row that counts the
 *    columns (1, 2, ..., n or 0, 1, ..., n - 1 with n >= 4: a header of column numbers);
 *  - the grid is one block of rows: rows after a skipped or blank line that followed the grid are
 *    an error (a file of several frames);
 *  - every row has the same count; every value is finite and >= 0. */
#include "cad_in/cad_in.h"
#include "cad_in/text_private.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const struct {
  const char *name;
  double pa;
} units[] = {
    {"Pa", 1.0},
    {"kPa", 1e3},
    {"mmHg", 133.322387415},  /* conventional millimetre of mercury: 13.5951 g/cm^3 x 1 mm x 9.80665 m/s^2 */
    {"N/cm2", 1e4},
    {"psi", 6894.757293168},  /* pound-force per square inch */
};

double cadin_pressure_unit(const char *unit) {
  for (size_t i = 0; unit && i < sizeof units / sizeof *units; i++)
    if (!strcmp(unit, units[i].name)) return units[i].pa;
  return 0;
}

const char *cadin_pressure_units(void) { return "Pa, kPa, mmHg, N/cm2, psi"; }

void cadin_pressure_grid_free(cadin_pressure_grid *grid) {
  if (!grid) return;
  free(grid->pa);
  grid->pa = NULL;
  grid->rows = grid->cols = 0;
}

/* Split line in place into trimmed fields (rules above); *field grows (capacity *cap). Returns the
 * count, -1 when out of memory. */
static int split(char *line, char ***field, int *cap) {
  char sep = strchr(line, ';') ? ';' : strchr(line, '\t') ? '\t' : strchr(line, ',') ? ',' : ' ';
  if (sep == ' ') return cadin_split_ws(line, field, cap, 0);
  int n = 0;
  for (char *p = line;;) {
    if (n == *cap) {
      int nc = *cap ? 2 * *cap : 64;
      char **f = realloc(*field, (size_t)nc * sizeof *f);
      if (!f) return -1;
      *field = f;
      *cap = nc;
    }
    char *end = strchr(p, sep);
    if (end) *end = '\0';
    char *v = cadin_trim(p);
    if (sep != ',')
      for (char *d = v; *d; d++)
        if (*d == ',') *d = '.';
    (*field)[n++] = v;
    if (!end) break;
    p = end + 1;
  }
  while (n > 0 && !*(*field)[n - 1]) n--;
  return n;
}

/* 1 when s is a whole number as strtod reads it (nan and inf included: they are checked later). */
static int is_number(const char *s) {
  char *end;
  if (!*s) return 0;
  errno = 0;
  (void)strtod(s, &end);
  return *end == '\0';
}

/* A header of column numbers counts at least this many columns (no row of pressures does, from 0 or 1 by 1). */
#define COUNTING_MIN 4

/* 1 when the n >= COUNTING_MIN fields count 1, 2, ..., n or 0, 1, ..., n - 1: a header of column numbers. */
static int counts_columns(char *const *field, int n) {
  if (n < COUNTING_MIN) return 0;
  double first = strtod(field[0], NULL);
  if (first != 0 && first != 1) return 0;
  for (int k = 1; k < n; k++)
    if (strtod(field[k], NULL) != first + k) return 0;
  return 1;
}

hexi_status cadin_pressure_map_read(const char *path, double unit_pa, cadin_pressure_grid *grid, hexi_error *err) {
  memset(grid, 0, sizeof *grid);
  snprintf(grid->source, sizeof grid->source, "%s", path);
  if (!(unit_pa > 0) || !isfinite(unit_pa))
    return hexi_fail(err, HEXI_EINPUT, "%s: pressure unit of %g Pa per number; give a positive unit (%s)", path, unit_pa,
                     cadin_pressure_units());
  FILE *fp = fopen(path, "r");
  if (!fp) return hexi_fail(err, HEXI_EINPUT, "%s: cannot open the pressure map (%s); check the path", path, strerror(errno));
  char *line = NULL, **field = NULL;
  size_t cap = 0;
  int fcap = 0, nskipped = 0, ncell_cap = 0;
  long lineno = 0, first_row = 0, grid_end = 0; /* grid_end: the line that ended the block of rows, 0 while open */
  hexi_status st = HEXI_OK;
  while (getline(&line, &cap, fp) >= 0) {
    lineno++;
    int nf = split(line, &field, &fcap);
    if (nf < 0) {
      st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
      goto done;
    }
    int label = nf > 0 && !is_number(field[0]), numbers = 1;
    for (int k = label; k < nf && numbers; k++) numbers = is_number(field[k]);
    int ncol = nf - label;
    if (nf == 0 || !numbers || ncol == 0 || (label && ncol == 1)) {
      nskipped += nf > 0;
      if (grid->rows && !grid_end) grid_end = lineno;
      continue;
    }
    if (grid->rows == 0 && counts_columns(field + label, ncol)) {
      nskipped++;
      continue;
    }
    if (grid_end) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: a second block of numbers: the grid of line %ld ended at line %ld; the file "
                     "seems to hold several frames. Export one frame, or remove the lines after the grid",
                     path, lineno, first_row, grid_end);
      goto done;
    }
    if (grid->rows == 0) {
      grid->cols = ncol;
      first_row = lineno;
    } else if (ncol != grid->cols) {
      st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: %d numbers in this row, %d in the rows above (from line %ld); every row of a "
                     "pressure map needs the same count", path, lineno, ncol, grid->cols, first_row);
      goto done;
    }
    if ((grid->rows + 1) * grid->cols > ncell_cap) {
      int nc = ncell_cap ? 2 * ncell_cap : 64 * grid->cols;
      double *pa = realloc(grid->pa, (size_t)nc * sizeof *pa);
      if (!pa) {
        st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory", path);
        goto done;
      }
      grid->pa = pa;
      ncell_cap = nc;
    }
    double *row = grid->pa + (size_t)grid->rows * grid->cols;
    for (int k = 0; k < ncol; k++) {
      double x = strtod(field[label + k], NULL);
      if (!isfinite(x) || x < 0) {
        st = hexi_fail(err, HEXI_EINPUT, "%s:%ld: column %d holds %s, %s; a pressure map holds pressures >= 0", path, lineno,
                       label + k + 1, field[label + k], isfinite(x) ? "a negative pressure" : "not a finite number");
        goto done;
      }
      row[k] = x * unit_pa;
    }
    grid->rows++;
  }
  if (grid->rows == 0) {
    st = hexi_fail(err, HEXI_EINPUT, "%s: no row of numbers; a pressure map is rows of pressures (header lines and a label "
                   "column are skipped)", path);
    goto done;
  }
  if (nskipped)
    hexi_note("%s: %d line%s without a row of numbers skipped (header, labels); the grid is %d x %d from line %ld", path,
              nskipped, nskipped == 1 ? "" : "s", grid->rows, grid->cols, first_row);
done:
  free(line);
  free(field);
  fclose(fp);
  if (st) cadin_pressure_grid_free(grid);
  return st;
}
