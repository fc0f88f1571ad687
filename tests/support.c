#include "support.h"

#include "cad_in/cad_in.h"
#include "body/body_internal.h"
#include "study/study.h"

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

struct body_model *test_load_model(const char *path, const char *text) {
  hexi_error err;
  hexi_error_clear(&err);
  cadin_osim_model *spec = NULL;
  body_model *model = NULL;
  hexi_status st = text ? cadin_osim_read_memory(text, strlen(text), path, &spec, &err)
                        : cadin_osim_read(path, &spec, &err);
  if (!st) st = body_model_compile(spec, &model, &err);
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

/* The recursion over the joint tree that hexi's inverse dynamics used before it went through
 * the equations (kept here as an independent check of body_eq_net_forces): subtree sums of
 * the net body loads, the moment moved to each joint's child-frame origin, then the
 * projection on every coordinate's axes. */
void test_tree_inverse_dynamics(const body_model *m, const body_kin *k, body_dyn *d, int nload, const body_load *load,
                                double *tau, double *joint_force, double *joint_moment) {
  body_net_loads(m, k, d, nload, load);
  /* subtree sums, children before parents (reverse tree order): force, and moment about
   * the ground origin accumulated in joint_moment first */
  for (int j = 0; j < m->njoint; j++) {
    int cb = m->joint_child[j];
    double t[3];
    hexi_v3_copy(joint_force + 3 * j, d->body_force + 3 * cb);
    hexi_v3_cross(t, d->com_pos + 3 * cb, d->body_force + 3 * cb);
    hexi_v3_add(joint_moment + 3 * j, d->body_moment + 3 * cb, t);
  }
  for (int j = m->njoint - 1; j >= 0; j--) {
    int pj = m->body_joint[m->joint_parent[j]];
    if (pj < 0) continue;
    hexi_v3_add(joint_force + 3 * pj, joint_force + 3 * pj, joint_force + 3 * j);
    hexi_v3_add(joint_moment + 3 * pj, joint_moment + 3 * pj, joint_moment + 3 * j);
  }
  for (int j = 0; j < m->njoint; j++) { /* moment about the joint origin: M_o = M_0 - o x F */
    double t[3];
    hexi_v3_cross(t, k->joint_origin + 3 * j, joint_force + 3 * j);
    hexi_v3_sub(joint_moment + 3 * j, joint_moment + 3 * j, t);
  }
  for (int c = 0; c < m->ncoord; c++) {
    double sum = 0.0;
    for (int j = 0; j < m->njoint; j++)
      for (int a = 0; a < 6; a++) {
        double s = body_coord_rate(m, k, m->joint_axis_coord[6 * j + a], c);
        if (s == 0.0) continue;
        const double *u = k->joint_axis_g + 18 * j + 3 * a;
        sum += s * k->joint_rate[6 * j + a] * hexi_v3_dot(u, a < 3 ? joint_moment + 3 * j : joint_force + 3 * j);
      }
    tau[c] = sum;
  }
}

solver_result test_solve_eq(const body_eq *eq, solver_problem **prob, solver_workspace **ws) {
  hexi_error err;
  hexi_error_clear(&err);
  solver_criterion crit = {SOLVER_POLYNOMIAL, SOLVER_POWER_DEFAULT};
  if (!*prob) *prob = study_problem_create(eq, crit);
  assert_non_null(*prob);
  study_problem_update(eq, *prob);
  if (!*ws) *ws = solver_workspace_create(*prob, &err);
  assert_non_null(*ws);
  solver_result res;
  if (solver_solve_frame(*prob, NULL, *ws, &res, NULL, &err)) fail_msg("%s", err.msg);
  assert_int_equal(res.status, SOLVER_OPTIMAL);
  return res;
}

cadin_study *test_read_study(const char *name, const char *text) {
  const char *path = test_tmp(name);
  test_write_text(path, text);
  cadin_study *s = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = cadin_study_read(path, &s, &err);
  if (st) fprintf(stderr, "%s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
  assert_non_null(s);
  return s;
}
