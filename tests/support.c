#include "support.h"

#include "cad_in/cad_in.h"
#include "solver/solver.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

extern const char *__progname;

const char *test_tmp(const char *name) {
  static char buf[8][4096];
  static int k = 0;
  char *b = buf[k++ & 7];
  snprintf(b, 4096, "%s/%s-%s", HEXI_TEST_TMP, __progname, name);
  return b;
}

static int run(const char *cmd) {
  int rc = system(cmd);
  if (rc == -1) return -1;
  return WEXITSTATUS(rc);
}

int test_run_hexi(const char *args, const char *out_path) {
  char cmd[16384];
  snprintf(cmd, sizeof cmd, "'%s' %s >'%s' 2>&1", HEXI_EXE, args, out_path ? out_path : "/dev/null");
  return run(cmd);
}

int test_run_hexi_split(const char *args, const char *out_path, const char *err_path) {
  char cmd[16384];
  snprintf(cmd, sizeof cmd, "'%s' %s >'%s' 2>'%s'", HEXI_EXE, args, out_path ? out_path : "/dev/null",
           err_path ? err_path : "/dev/null");
  return run(cmd);
}

char *test_read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
    free(b);
    b = NULL;
  }
  fclose(f);
  if (b) {
    b[n] = '\0';
    if (len) *len = (size_t)n;
  }
  return b;
}

int test_file_exists(const char *path) { return access(path, F_OK) == 0; }

double test_angle(const double a[3], const double b[3]) {
  double c[3];
  hexi_v3_cross(c, a, b);
  return atan2(hexi_v3_norm(c), hexi_v3_dot(a, b));
}

void test_assert_close(double a, double b, double tol, const char *expr, const char *file, int line) {
  if (fabs(a - b) <= tol) return;
  print_error("%s = %.17g, expected %.17g within %g (off by %.3g)\n", expr, a, b, tol, a - b);
  _fail(file, line);
}

void test_write_text(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  assert_true(fputs(text, fp) >= 0);
  assert_int_equal(fclose(fp), 0);
}

struct solver_model *test_load_model(const char *path, const char *text) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *spec = NULL;
  solver_model *model = NULL;
  hexi_status st = text ? cadin_osim_read_memory(text, strlen(text), path, &spec, &err)
                        : cadin_osim_read(path, &spec, &err);
  if (!st) st = solver_model_compile(spec, &model, &err);
  cadin_osim_free(spec);
  if (st) fail_msg("%s", err.msg);
  return model;
}

double test_csv_first(const char *path, const char *name) {
  size_t len;
  char *text = test_read_file(path, &len);
  assert_non_null(text);
  char *row = strchr(text, '\n');
  assert_non_null(row);
  *row++ = 0;
  int col = -1, n = 0;
  for (char *tok = strtok(text, ","); tok; tok = strtok(NULL, ","), n++)
    if (strcmp(tok, name) == 0) col = n;
  double v = NAN;
  for (int i = 0; col >= 0 && i <= col; i++) {
    v = strtod(row, &row);
    while (*row && *row != ',' && *row != '\n') row++; /* the status column is text */
    if (*row == ',') row++;
  }
  free(text);
  return v;
}
