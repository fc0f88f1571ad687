/* The commands' outputs against the committed outputs of an earlier version
 * (tests/data/golden, made as its README says): `hexi run` and `hexi id` on every
 * bundled study, `hexi id --motion` with its joint loads and body positions, and
 * `hexi model-info`. A redesign that moves code must not move these numbers.
 *
 * Tables (.csv, .sto) are matched row by row on the time column and field by field on
 * the column name; JSON files key by key, "frames" arrays by their time_s. A column or
 * key of the golden file must be in the new output (new ones may be added). Numbers
 * agree when |new - old| <= rtol * max(|old|, |new|, the largest |old| of the column
 * (tables) or of the array (JSON), 1): relative to the size of what the column holds, with
 * an absolute floor of rtol in SI units (N, N m, m, rad) for columns of small numbers.
 * Convergence diagnostics (KKT residuals, equation residuals, iteration counts) are
 * roundoff and are not compared. Where a number moved on purpose the test says why
 * (MOVED_* below) and docs/architecture.md records it. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#define GOLDEN HEXI_DATA_DIR "/../tests/data/golden"
#define MOTION HEXI_DATA_DIR "/examples/motion"

#define RTOL 1e-9 /* relative, as above: inverse dynamics, kinematics, model data */
/* Recruitment results (muscle forces, activations, reactions with muscles, objective): the
 * solver stops at its convergence tolerance (scaled residual 1e-11), so a change in the last
 * bit of any input moves the optimum it returns a little (seen: 6e-9 N of 3.49 N when a cable
 * tension was interpolated in another order), and activations near zero, where sum a^3 has
 * curvature 3 a^2, by up to ~2e-7 (an unloaded actuator pair trading 1.8e-7 between + and -). */
#define RTOL_RECRUIT 1e-6

/* ------------------------------------------------------------ comparing */

/* Joints and attachments whose reactions the equations leave undetermined, set by a test
 * (NULL-terminated): their reaction columns ("<name>_fx_N" .. "<name>_mz_Nm") and JSON
 * objects ("<name>") are not compared (see MOVED_LOOP_REACTIONS). */
static const char *const *undetermined;

static int undetermined_column(const char *name) {
  static const char *const comp[] = {"fx_N", "fy_N", "fz_N", "mx_Nm", "my_Nm", "mz_Nm"};
  for (int i = 0; undetermined && undetermined[i]; i++) {
    size_t n = strlen(undetermined[i]);
    if (strncmp(name, undetermined[i], n) || name[n] != '_') continue;
    for (int c = 0; c < 6; c++)
      if (strcmp(name + n + 1, comp[c]) == 0) return 1;
  }
  return 0;
}

/* Fields that report how a solve went rather than what it found (CSV columns and JSON keys). */
static int diagnostic(const char *name) {
  static const char *const names[] = {"kkt_primal", "kkt_stationarity", "kkt_complementarity", "kkt", "worst_kkt",
                                      "equation_residual_N_Nm", "equation_residual", "worst_equation_residual",
                                      "iterations", "max_iterations", NULL};
  if (undetermined_column(name)) return 1;
  for (int i = 0; names[i]; i++)
    if (strcmp(name, names[i]) == 0) return 1;
  return 0;
}

static int close_enough(double a, double b, double scale, double rtol) {
  double s = fmax(fmax(fabs(a), fabs(b)), fmax(scale, 1.0));
  return fabs(a - b) <= rtol * s;
}

static int parse_number(const char *s, double *x) {
  char *end;
  *x = strtod(s, &end);
  return end != s && *end == '\0';
}

typedef struct table {
  int nhead;      /* lines before the column names (.sto header) */
  char **head;
  int ncol, nrow;
  char **col;     /* (ncol) */
  char ***cell;   /* (nrow x ncol) */
} table;

static char *next_line(char **p) {
  if (!**p) return NULL;
  char *s = *p, *e = strchr(s, '\n');
  if (e) {
    *e = '\0';
    *p = e + 1;
  } else {
    *p = s + strlen(s);
  }
  return s;
}

static int split(char *line, char sep, char **out, int max) {
  int n = 0;
  for (char *s = line;; s++) {
    char *e = strchr(s, sep);
    if (n < max) out[n] = s;
    n++;
    if (!e) break;
    *e = '\0';
    s = e;
  }
  return n;
}

/* Read a CSV (sep ',') or .sto (sep '\t', header to endheader) into t; the text stays owned by *buf. */
static void table_read(const char *path, table *t, char **buf) {
  memset(t, 0, sizeof *t);
  *buf = test_read_file(path, NULL);
  if (!*buf) fprintf(stderr, "cannot read %s\n", path);
  assert_non_null(*buf);
  int sto = strstr(path, ".sto") != NULL;
  char sep = sto ? '\t' : ',', *p = *buf, *line;
  t->head = calloc(64, sizeof *t->head);
  if (sto)
    while ((line = next_line(&p)) && t->nhead < 64) {
      t->head[t->nhead++] = line;
      if (strcmp(line, "endheader") == 0) break;
    }
  line = next_line(&p);
  assert_non_null(line);
  int max = 4096;
  t->col = calloc((size_t)max, sizeof *t->col);
  t->ncol = split(line, sep, t->col, max);
  assert_true(t->ncol <= max);
  t->cell = calloc(2048, sizeof *t->cell);
  while ((line = next_line(&p)) && t->nrow < 2048) {
    if (!*line) continue;
    char **row = calloc((size_t)t->ncol, sizeof *row);
    int n = split(line, sep, row, t->ncol);
    if (n != t->ncol) fprintf(stderr, "%s: a row has %d fields, the header %d\n", path, n, t->ncol);
    assert_int_equal(n, t->ncol);
    t->cell[t->nrow++] = row;
  }
}

static void table_free(table *t, char *buf) {
  for (int r = 0; r < t->nrow; r++) free(t->cell[r]);
  free(t->cell);
  free(t->col);
  free(t->head);
  free(buf);
}

static int table_column(const table *t, const char *name) {
  for (int c = 0; c < t->ncol; c++)
    if (strcmp(t->col[c], name) == 0) return c;
  return -1;
}

/* Every row of the golden table old_path is in new_path (same time) with the same fields. */
static void compare_table(const char *old_path, const char *new_path, double rtol) {
  table a, b;
  char *abuf, *bbuf;
  table_read(old_path, &a, &abuf);
  table_read(new_path, &b, &bbuf);
  assert_int_equal(a.nhead, b.nhead);
  for (int i = 0; i < a.nhead; i++) {
    if (strcmp(a.head[i], b.head[i])) fprintf(stderr, "%s: header line %d '%s' was '%s'\n", new_path, i + 1, b.head[i], a.head[i]);
    assert_string_equal(a.head[i], b.head[i]);
  }
  int bad = 0;
  for (int c = 1; c < a.ncol; c++) {
    int bc = table_column(&b, a.col[c]);
    if (bc < 0) {
      fprintf(stderr, "%s: column '%s' is missing\n", new_path, a.col[c]);
      bad++;
      continue;
    }
    if (diagnostic(a.col[c])) continue;
    double scale = 0, x;
    for (int r = 0; r < a.nrow; r++)
      if (parse_number(a.cell[r][c], &x)) scale = fmax(scale, fabs(x));
    for (int r = 0; r < a.nrow; r++) {
      int br = -1;
      for (int k = 0; k < b.nrow && br < 0; k++)
        if (strcmp(b.cell[k][0], a.cell[r][0]) == 0) br = k;
      if (br < 0) {
        fprintf(stderr, "%s: no row at %s = %s\n", new_path, a.col[0], a.cell[r][0]);
        bad++;
        break;
      }
      const char *va = a.cell[r][c], *vb = b.cell[br][bc];
      double xa, xb;
      int ok = parse_number(va, &xa) && parse_number(vb, &xb) ? close_enough(xa, xb, scale, rtol) : strcmp(va, vb) == 0;
      if (!ok && bad++ < 20)
        fprintf(stderr, "%s: %s at %s = %s: %s, was %s\n", new_path, a.col[c], a.col[0], a.cell[r][0], vb, va);
    }
  }
  table_free(&a, abuf);
  table_free(&b, bbuf);
  if (bad) fprintf(stderr, "%s: %d differences from %s\n", new_path, bad, old_path);
  assert_int_equal(bad, 0);
}

static const char *base(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

/* Keys whose values are file paths: compared by their last component (the golden run used
 * paths relative to the source tree, the test absolute ones). */
static int path_key(const char *key) {
  return key && (strcmp(key, "file") == 0 || strcmp(key, "motion") == 0 || strcmp(key, "external_loads") == 0);
}

static double array_scale(const cJSON *a) {
  double s = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, a) if (cJSON_IsNumber(e)) s = fmax(s, fabs(e->valuedouble));
  return s;
}

static int compare_json(const cJSON *a, const cJSON *b, const char *where, double scale, double rtol);

static int compare_frames(const cJSON *a, const cJSON *b, const char *where, double rtol) {
  int bad = 0;
  const cJSON *fa;
  cJSON_ArrayForEach(fa, a) {
    const cJSON *ta = cJSON_GetObjectItemCaseSensitive(fa, "time_s"), *match = NULL, *fb;
    cJSON_ArrayForEach(fb, b) {
      const cJSON *tb = cJSON_GetObjectItemCaseSensitive(fb, "time_s");
      if (ta && tb && fabs(ta->valuedouble - tb->valuedouble) <= 1e-12) {
        match = fb;
        break;
      }
    }
    char w[512];
    snprintf(w, sizeof w, "%s[t=%g]", where, ta ? ta->valuedouble : NAN);
    if (!match) {
      fprintf(stderr, "%s: no such frame\n", w);
      bad++;
      continue;
    }
    bad += compare_json(fa, match, w, 0, rtol);
  }
  return bad;
}

static int compare_json(const cJSON *a, const cJSON *b, const char *where, double scale, double rtol) {
  const char *key = a->string;
  if (key && diagnostic(key)) return 0;
  if (cJSON_IsNumber(a)) {
    if (cJSON_IsNumber(b) && close_enough(a->valuedouble, b->valuedouble, scale, rtol)) return 0;
    fprintf(stderr, "%s: %.17g, was %.17g\n", where, cJSON_IsNumber(b) ? b->valuedouble : NAN, a->valuedouble);
    return 1;
  }
  if (cJSON_IsString(a)) {
    int ok = cJSON_IsString(b) && (path_key(key) ? strcmp(base(a->valuestring), base(b->valuestring)) == 0
                                                  : strcmp(a->valuestring, b->valuestring) == 0);
    if (!ok) fprintf(stderr, "%s: '%s', was '%s'\n", where, cJSON_IsString(b) ? b->valuestring : "?", a->valuestring);
    return !ok;
  }
  if (cJSON_IsObject(a)) {
    if (!cJSON_IsObject(b)) {
      fprintf(stderr, "%s: not an object any more\n", where);
      return 1;
    }
    int bad = 0, only_compression = 0;
    for (int i = 0; key && undetermined && undetermined[i]; i++) only_compression |= strcmp(key, undetermined[i]) == 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, a) {
      if (only_compression && !strstr(e->string, "compression")) continue; /* the loop's reactions */
      char w[512];
      snprintf(w, sizeof w, "%s.%s", where, e->string);
      const cJSON *f = cJSON_GetObjectItemCaseSensitive(b, e->string);
      if (!f) {
        fprintf(stderr, "%s: missing\n", w);
        bad++;
      } else {
        bad += compare_json(e, f, w, 0, rtol);
      }
    }
    return bad;
  }
  if (cJSON_IsArray(a)) {
    if (!cJSON_IsArray(b)) {
      fprintf(stderr, "%s: not an array any more\n", where);
      return 1;
    }
    if (key && strcmp(key, "frames") == 0) return compare_frames(a, b, where, rtol);
    if (cJSON_GetArraySize(a) != cJSON_GetArraySize(b)) {
      fprintf(stderr, "%s: %d entries, was %d\n", where, cJSON_GetArraySize(b), cJSON_GetArraySize(a));
      return 1;
    }
    double s = array_scale(a);
    int bad = 0, i = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, a) {
      char w[512];
      snprintf(w, sizeof w, "%s[%d]", where, i);
      bad += compare_json(e, cJSON_GetArrayItem(b, i++), w, s, rtol);
    }
    return bad;
  }
  /* true, false, null */
  int ok = (a->type & 0xff) == (b->type & 0xff);
  if (!ok) fprintf(stderr, "%s: changed type\n", where);
  return !ok;
}

static void compare_json_files(const char *old_path, const char *new_path, double rtol) {
  char *ta = test_read_file(old_path, NULL), *tb = test_read_file(new_path, NULL);
  if (!tb) fprintf(stderr, "cannot read %s\n", new_path);
  assert_non_null(ta);
  assert_non_null(tb);
  cJSON *a = cJSON_Parse(ta), *b = cJSON_Parse(tb);
  assert_non_null(a);
  assert_non_null(b);
  int bad = compare_json(a, b, base(new_path), 0, rtol);
  if (bad) fprintf(stderr, "%s: %d differences from %s\n", new_path, bad, old_path);
  cJSON_Delete(a);
  cJSON_Delete(b);
  free(ta);
  free(tb);
  assert_int_equal(bad, 0);
}

/* Compare the golden file or folder name (under GOLDEN) with the output at out. */
static void compare(const char *name, const char *file, const char *out, double rtol) {
  char old_path[4096], new_path[4096];
  if (file) {
    snprintf(old_path, sizeof old_path, "%s/%s/%s", GOLDEN, name, file);
    snprintf(new_path, sizeof new_path, "%s/%s", out, file);
  } else {
    snprintf(old_path, sizeof old_path, "%s/%s", GOLDEN, name);
    snprintf(new_path, sizeof new_path, "%s", out);
  }
  if (strstr(old_path, ".json")) compare_json_files(old_path, new_path, rtol);
  else compare_table(old_path, new_path, rtol);
}

/* ------------------------------------------------------------ the commands */

static const char *const RUN_FILES[] = {"inverse_dynamics.sto", "joint_moments.csv", "joint_moments.json",
                                        "muscles.csv",          "muscles.json",      "reactions.csv",
                                        "reactions.json",       "summary.json",      NULL};
static const char *const ID_FILES[] = {"inverse_dynamics.sto", "joint_moments.csv", "joint_moments.json",
                                       "summary.json", NULL};

static void study(const char *cmd, const char *name, const char *const *files, double rtol) {
  char args[8192], golden[256];
  const char *out = test_tmp(name);
  snprintf(args, sizeof args, "%s '%s/%s.yaml' -o '%s' --quiet", cmd, STUDIES, name, out);
  int rc = test_run_hexi(args, test_tmp("log.txt"));
  if (rc) fprintf(stderr, "hexi %s -> %d\n%s\n", args, rc, test_read_file(test_tmp("log.txt"), NULL));
  assert_int_equal(rc, 0);
  snprintf(golden, sizeof golden, "%s_%s", cmd, name);
  for (int i = 0; files[i]; i++)
    compare(golden, files[i], out, strstr(files[i], "muscles") || strstr(files[i], "reactions") || strstr(files[i], "summary")
                                       ? fmax(rtol, RTOL_RECRUIT) : rtol);
}

static void run_crouch(void **state) { study("run", "crouch", RUN_FILES, RTOL); }
static void run_squat(void **state) { study("run", "squat", RUN_FILES, RTOL); }
static void id_crouch(void **state) { study("id", "crouch", ID_FILES, RTOL); }
static void id_crouch_knee_exo(void **state) { study("id", "crouch_knee_exo", ID_FILES, RTOL); }
static void id_squat(void **state) { study("id", "squat", ID_FILES, RTOL); }

/* Moved on purpose (docs/architecture.md, "What moved"): the exoskeleton on a motion is placed
 * at every time frame on the filtered human coordinates, and its speeds and accelerations are
 * the placement's (body_exo_place_motion); before, it was placed at the motion's raw rows and
 * its fitted coordinates filtered with the human's, which met the attachments only to the
 * accuracy of a linear filter of a nonlinear constraint (6.5e-7 rad). Measured against the
 * previous version on the bundled squat with the knee exoskeleton: net moments and forces
 * within 2.7e-3 of max(column's largest value, 1 N or N m) (pelvis_tx_force 2.65e-3 N, hip
 * flexion 1.5e-3 of 54 N m), muscle forces within 4.1e-4 of their column's largest. */
#define MOVED_EXO_PLACEMENT 5e-3
/* Moved on purpose: the loop human knee - thigh strap - exoskeleton hinge - rail - shank strap
 * is closed by rigid attachments whose reactions cost nothing, so the equations leave a
 * lateral squeeze around it undetermined. The recruitment now returns the minimum-norm
 * reactions (solver_fast.c, recover_reactions), which vary smoothly from frame to frame (at
 * most 2 N between neighbouring frames of the squat); before, a basic solution put the
 * squeeze wherever the pivoting of the QR put it (jumps of up to 215 N). Those reactions are
 * not compared; the tibia compression columns are (they do not depend on the squeeze). */
static const char *const MOVED_LOOP_REACTIONS[] = {"knee_r", "knee", "shank_rail", "thigh_strap", "shank_strap", NULL};

static void run_crouch_knee_exo(void **state) {
  undetermined = MOVED_LOOP_REACTIONS;
  study("run", "crouch_knee_exo", RUN_FILES, RTOL);
  undetermined = NULL;
}
static void run_squat_knee_exo(void **state) {
  undetermined = MOVED_LOOP_REACTIONS;
  study("run", "squat_knee_exo", RUN_FILES, MOVED_EXO_PLACEMENT);
  undetermined = NULL;
}
static void id_squat_knee_exo(void **state) { study("id", "squat_knee_exo", ID_FILES, MOVED_EXO_PLACEMENT); }

/* hexi id straight from OpenSim files, with the net joint loads and the body positions. */
static void id_motion(void **state) {
  const char *sto = test_tmp("id.sto"), *loads = test_tmp("loads.csv"), *bodies = test_tmp("bodies.csv");
  char args[8192];
  snprintf(args, sizeof args,
           "id --motion '%s/squat.mot' --external-loads '%s/squat_external_loads.xml' -o '%s' --joint-loads '%s' "
           "--bodies '%s' --quiet",
           MOTION, MOTION, sto, loads, bodies);
  assert_int_equal(test_run_hexi(args, NULL), 0);
  compare("id_squat.sto", NULL, sto, RTOL);
  compare("id_squat_loads.csv", NULL, loads, RTOL);
  compare("id_squat_bodies.csv", NULL, bodies, RTOL);
}

/* model-info: the same text (but for the file line, which names the path as given) and JSON. */
static void model_info(void **state) {
  const char *txt = test_tmp("info.txt"), *json = test_tmp("info.json");
  char args[8192];
  snprintf(args, sizeof args, "model-info '%s'", GAIT2392);
  assert_int_equal(test_run_hexi_split(args, txt, NULL), 0);
  snprintf(args, sizeof args, "model-info '%s' --json", GAIT2392);
  assert_int_equal(test_run_hexi_split(args, json, NULL), 0);
  char *a = test_read_file(GOLDEN "/model_info.txt", NULL), *b = test_read_file(txt, NULL);
  assert_non_null(a);
  assert_non_null(b);
  char *pa = a, *pb = b, *la[512], *lb[512];
  int na = 0, nb = 0;
  while (na < 512 && (la[na] = next_line(&pa))) na++;
  while (nb < 512 && (lb[nb] = next_line(&pb))) nb++;
  assert_int_equal(na, nb);
  for (int i = 0; i < na; i++) {
    if (strncmp(la[i], "file ", 5) == 0 && strncmp(lb[i], "file ", 5) == 0) continue;
    if (strcmp(la[i], lb[i])) fprintf(stderr, "model-info line %d: '%s', was '%s'\n", i + 1, lb[i], la[i]);
    assert_string_equal(la[i], lb[i]);
  }
  free(a);
  free(b);
  compare("model_info.json", NULL, json, RTOL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(run_crouch),     cmocka_unit_test(run_crouch_knee_exo), cmocka_unit_test(run_squat),
      cmocka_unit_test(run_squat_knee_exo), cmocka_unit_test(id_crouch),      cmocka_unit_test(id_crouch_knee_exo),
      cmocka_unit_test(id_squat),       cmocka_unit_test(id_squat_knee_exo),  cmocka_unit_test(id_motion),
      cmocka_unit_test(model_info),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
