/* JSON problems and solutions, and `hexi solve`: round trip (every field, bit for bit),
 * the bundled seat problem against its generator, the solution's keys, both solvers from the
 * command line, and every bad-input case (exit 2, nothing written). */
#include "support.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "solver/solver.h"

static void write_problem(const char *path, const solver_problem *p) {
  hexi_error err;
  hexi_error_clear(&err);
  if (solver_problem_write_json(p, path, &err)) fail_msg("%s", err.msg);
}

/* Every array of q equal to p's, bit for bit (doubles compared as bytes: -0 and 0 differ). */
static void assert_same_problem(const solver_problem *p, const solver_problem *q) {
  assert_int_equal(q->m, p->m);
  assert_int_equal(q->n, p->n);
  assert_int_equal(q->nnz, p->col_start[p->n]);
  assert_memory_equal(q->col_start, p->col_start, sizeof(int) * (size_t)(p->n + 1));
  assert_memory_equal(q->row, p->row, sizeof(int) * (size_t)p->col_start[p->n]);
  assert_memory_equal(q->val, p->val, sizeof(double) * (size_t)p->col_start[p->n]);
  assert_memory_equal(q->d, p->d, sizeof(double) * (size_t)p->m);
  assert_memory_equal(q->kind, p->kind, sizeof(int) * (size_t)p->n);
  assert_memory_equal(q->strength, p->strength, sizeof(double) * (size_t)p->n);
  assert_memory_equal(q->upper, p->upper, sizeof(double) * (size_t)p->n);
  for (int i = 0; i < p->n; i++) {
    if (!p->name[i]) assert_null(q->name[i]);
    else assert_string_equal(q->name[i], p->name[i]);
  }
  assert_int_equal(q->criterion.type, p->criterion.type);
  assert_memory_equal(&q->criterion.power, &p->criterion.power, sizeof(double));
}

/* solver_problem_write_json (to a path, atomically) and solver_problem_read_json give back
 * every field a solver reads, bit for bit: numbers that need 17 digits, -0, subnormals, huge
 * and tiny magnitudes, upper bounds, strength 0, empty columns, free unknowns (strength 0 and
 * no upper bound, as the reader makes them), names with quotes, backslashes, control
 * characters and UTF-8, unnamed unknowns, both criteria. */
static void round_trip_every_field(void **state) {
  solver_example_shape sh = {24, 10, 30, 6, 1e-3, 1e5, 0.3};
  solver_problem *p = solver_example_random(&sh, 7);
  p->val[0] = -0.0;
  p->val[1] = 4.9e-324;
  p->val[2] = 0.1 + 0.2;
  p->val[3] = -1.7976931348623157e308;
  p->d[0] = 2.2250738585072014e-308;
  p->d[1] = -0.0;
  p->upper[2] = 0.25;
  p->upper[5] = 1e-300;
  p->strength[4] = 0;
  p->strength[6] = 1.0 / 3.0;
  /* an empty unilateral column: its entries dropped (the capacity nnz stays) */
  int drop = p->col_start[9] - p->col_start[8];
  memmove(p->row + p->col_start[8], p->row + p->col_start[9], sizeof(int) * (size_t)(p->col_start[p->n] - p->col_start[9]));
  memmove(p->val + p->col_start[8], p->val + p->col_start[9],
          sizeof(double) * (size_t)(p->col_start[p->n] - p->col_start[9]));
  for (int i = 9; i <= p->n; i++) p->col_start[i] -= drop;
  free(p->name[1]);
  p->name[1] = strdup("quote \" backslash \\ tab \t newline \n bell \a, m\xc3\xbcscle \xe2\x86\x92 ok");
  free(p->name[3]);
  p->name[3] = NULL;
  for (int i = 0; i < p->n; i++)
    if (p->kind[i] == SOLVER_FREE) assert_true(p->strength[i] == 0 && isinf(p->upper[i]));
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_check(p, &err), HEXI_OK);
  const char *path = test_tmp("every-field.json");
  for (int c = 0; c < 2; c++) {
    p->criterion.type = c ? SOLVER_MINMAX : SOLVER_POLYNOMIAL;
    /* a min/max criterion keeps no power (no solver reads it): it reads back as the default */
    p->criterion.power = c ? SOLVER_POWER_DEFAULT : 1.0 + 1.0 / 3.0;
    remove(path);
    write_problem(path, p);
    solver_problem *q = NULL;
    if (solver_problem_read_json(path, &q, &err)) fail_msg("%s", err.msg);
    assert_same_problem(p, q);
    /* and once more from what was read: the same text, so the same problem */
    write_problem(path, q);
    solver_problem *r = NULL;
    if (solver_problem_read_json(path, &r, &err)) fail_msg("%s", err.msg);
    assert_same_problem(p, r);
    solver_problem_destroy(q);
    solver_problem_destroy(r);
  }
  /* atomic: no temporary left beside the file; a path that cannot be created is bad input
   * naming the path, and leaves nothing */
  char tmp[4096];
  hexi_tmp_path_for(path, tmp, sizeof tmp);
  assert_false(test_file_exists(tmp));
  const char *bad = test_tmp("no-such-dir/problem.json");
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_write_json(p, bad, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, bad));
  assert_false(test_file_exists(bad));
  solver_problem_destroy(p);
}

static void round_trip(void **state) {
  solver_example_shape sh = {36, 20, 60, 12, 1e-3, 1e5, 0.3};
  solver_problem *p = solver_example_random(&sh, 5);
  p->upper[3] = 0.25;
  p->criterion.power = 2.5;
  const char *path = test_tmp("roundtrip.json");
  write_problem(path, p);
  solver_problem *q = NULL;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_read_json(path, &q, &err), HEXI_OK);
  assert_int_equal(q->m, p->m);
  assert_int_equal(q->n, p->n);
  assert_memory_equal(q->col_start, p->col_start, sizeof(int) * (size_t)(p->n + 1));
  assert_memory_equal(q->row, p->row, sizeof(int) * (size_t)p->col_start[p->n]);
  assert_memory_equal(q->val, p->val, sizeof(double) * (size_t)p->col_start[p->n]);
  assert_memory_equal(q->d, p->d, sizeof(double) * (size_t)p->m);
  assert_memory_equal(q->kind, p->kind, sizeof(int) * (size_t)p->n);
  for (int i = 0; i < p->n; i++) {
    if (p->kind[i] == SOLVER_UNILATERAL) assert_true(q->strength[i] == p->strength[i]);
    assert_string_equal(q->name[i], p->name[i]);
  }
  assert_true(q->upper[3] == 0.25);
  assert_true(isinf(q->upper[4]));
  assert_true(q->criterion.power == 2.5);
  solver_problem_destroy(p);
  solver_problem_destroy(q);
}

/* data/solver/seat_contact_4000.json is solver_example_seat of the default shape, seed 1:
 * read back, it is the generated problem bit for bit (on a mismatch the generated one is
 * left in the scratch directory to replace it, when the generator changed on purpose). */
static void seat_example_file(void **state) {
  const char *path = HEXI_DATA_DIR "/solver/seat_contact_4000.json";
  solver_example_seat_shape sh = solver_example_seat_default();
  solver_problem *p = solver_example_seat(&sh, 1);
  assert_non_null(p);
  assert_int_equal(p->m, 18);
  assert_int_equal(p->n, 4061);
  int ncontact = 0, nfree = 0;
  for (int i = 0; i < p->n; i++) {
    ncontact += !strncmp(p->name[i], "seat_", 5);
    nfree += p->kind[i] == SOLVER_FREE;
  }
  assert_int_equal(ncontact, 4000);
  assert_int_equal(nfree, 9);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(solver_problem_check(p, &err), HEXI_OK);
  solver_problem *q = NULL;
  if (solver_problem_read_json(path, &q, &err)) fail_msg("%s", err.msg);
  const char *fresh = test_tmp("seat_contact_4000.json");
  write_problem(fresh, p);
  size_t a = 0, b = 0;
  char *ta = test_read_file(path, &a), *tb = test_read_file(fresh, &b);
  if (a != b || memcmp(ta, tb, a))
    fail_msg("%s is not what solver_example_seat makes now (%s); replace it if that is intended", path, fresh);
  free(ta);
  free(tb);
  assert_same_problem(p, q);
  solver_problem_destroy(p);
  solver_problem_destroy(q);
}

static cJSON *read_json(const char *path) {
  char *text = test_read_file(path, NULL);
  assert_non_null(text);
  cJSON *j = cJSON_Parse(text);
  free(text);
  assert_non_null(j);
  return j;
}

static double num(const cJSON *o, const char *key) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  assert_true(cJSON_IsNumber(v));
  return v->valuedouble;
}

static void cli_both_solvers(void **state) {
  solver_example_shape sh = {36, 40, 120, 20, 10, 5000, 0.3};
  solver_problem *p = solver_example_random(&sh, 6);
  const char *prob = test_tmp("cli.json"), *fast = test_tmp("cli-fast.json"), *ip = test_tmp("cli-ipopt.json");
  write_problem(prob, p);
  char args[8192];
  snprintf(args, sizeof args, "solve '%s' -o '%s' --quiet", prob, fast);
  assert_int_equal(test_run_hexi(args, NULL), 0);
  snprintf(args, sizeof args, "solve '%s' --solver ipopt --output '%s' --quiet", prob, ip);
  assert_int_equal(test_run_hexi(args, NULL), 0);
  cJSON *a = read_json(fast), *b = read_json(ip);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(a, "status")->valuestring, "optimal");
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(a, "solver")->valuestring, "fast");
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(b, "solver")->valuestring, "ipopt");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(a, "f")), p->n);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(a, "activation")), p->n);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(a, "multipliers")), p->m);
  const cJSON *kkt = cJSON_GetObjectItemCaseSensitive(a, "kkt");
  assert_true(num(kkt, "primal") < 1e-8);
  assert_true(num(kkt, "stationarity") < 1e-8);
  assert_true(num(kkt, "complementarity") < 1e-8);
  assert_true(num(a, "iterations") >= 0);
  assert_true(num(a, "time_ms") >= 0);
  double oa = num(a, "objective"), ob = num(b, "objective");
  assert_true(fabs(oa - ob) <= 1e-6 * ob);
  /* the forces balance the loads: C f = d, recomputed here from the file */
  const cJSON *f = cJSON_GetObjectItemCaseSensitive(a, "f");
  double *r = calloc((size_t)p->m, sizeof(double));
  for (int i = 0; i < p->n; i++) {
    double fi = cJSON_GetArrayItem(f, i)->valuedouble;
    if (p->kind[i] == SOLVER_UNILATERAL) assert_true(fi >= 0);
    for (int k = p->col_start[i]; k < p->col_start[i + 1]; k++) r[p->row[k]] += p->val[k] * fi;
  }
  for (int j = 0; j < p->m; j++) assert_true(fabs(r[j] - p->d[j]) <= 1e-8 * fmax(1, fabs(p->d[j])) + 1e-7);
  free(r);
  double amax = 0;
  const cJSON *act = cJSON_GetObjectItemCaseSensitive(a, "activation");
  for (int i = 0; i < p->n; i++) amax = fmax(amax, cJSON_GetArrayItem(act, i)->valuedouble);
  cJSON_Delete(a);
  cJSON_Delete(b);
  /* min/max from the command line */
  snprintf(args, sizeof args, "solve '%s' --criterion minmax -o '%s' --quiet", prob, fast);
  assert_int_equal(test_run_hexi(args, NULL), 0);
  a = read_json(fast);
  /* the least largest activation is no larger than the polynomial solution's largest */
  assert_true(num(a, "objective") <= amax * (1 + 1e-9));
  assert_true(num(a, "objective") > 0);
  cJSON_Delete(a);
  solver_problem_destroy(p);
}

/* Run hexi solve on text; expect exit 2, no output, and the message to contain needle. */
static void expect_bad(const char *text, const char *extra, const char *needle) {
  const char *in = test_tmp("bad.json"), *out = test_tmp("bad-out.json"), *log = test_tmp("bad.log");
  test_write_text(in, text);
  remove(out);
  char args[8192];
  snprintf(args, sizeof args, "solve '%s' -o '%s' %s", in, out, extra ? extra : "");
  int rc = test_run_hexi(args, log);
  char *msg = test_read_file(log, NULL);
  if (rc != 2) fail_msg("exit %d for %s: %s", rc, text, msg ? msg : "");
  assert_false(test_file_exists(out));
  if (!strstr(msg, needle)) fail_msg("message '%s' does not mention '%s'", msg, needle);
  free(msg);
}

#define COL_OK "{\"name\":\"vastus\",\"kind\":\"unilateral\",\"strength\":100,\"rows\":[0,1],\"vals\":[1,0.5]}"

static void bad_input(void **state) {
  expect_bad("{\"m\": 2, \"n\": 1,\n \"d\": [1, 2],\n \"columns\": [" COL_OK ",]}\n", NULL, ":3:");
  expect_bad("{\"m\": 2, \"n\": 1,\n \"d\": [1, NaN],\n \"columns\": [" COL_OK "]}\n", NULL, ":2:");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 1e999], \"columns\": [" COL_OK "]}", NULL, "d[1]");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"kind\":\"unilateral\",\"strength\":100,"
             "\"rows\":[0,1],\"vals\":[1,-1e999]}]}",
             NULL, "vals[1]");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"name\":\"soleus\",\"strength\":-5,"
             "\"rows\":[0],\"vals\":[1]}]}",
             NULL, "soleus");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"name\":\"soleus\",\"strength\":\"lots\","
             "\"rows\":[0],\"vals\":[1]}]}",
             NULL, "strength");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"strength\":5,\"rows\":[2],\"vals\":[1]}]}", NULL,
             "rows[0]");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2, 3], \"columns\": [" COL_OK "]}", NULL, "m = 2");
  expect_bad("{\"m\": 2, \"n\": 2, \"d\": [1, 2], \"columns\": [" COL_OK "]}", NULL, "n = 2");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"strength\":5,\"rows\":[0,1],\"vals\":[1]}]}", NULL,
             "same length");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [" COL_OK "], \"criterion\": {\"type\": \"polynomial\", "
             "\"power\": 7}}",
             NULL, "power");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [" COL_OK "]}", "--criterion poly:1", "power");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [" COL_OK "]}", "--solver simplex", "simplex");
  /* unknown keys, with their line and column, at every level */
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [" COL_OK "],\n \"criterion\": {\"type\": "
             "\"polynomial\",\n   \"pwr\": 4}}",
             NULL, ":3:4: unknown key \"pwr\" in the criterion");
  expect_bad("{\"m\": 2, \"n\": 1,\n \"D\": [1, 2], \"d\": [1, 2], \"columns\": [" COL_OK "]}", NULL,
             ":2:2: unknown key \"D\" in the problem");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [\n{\"name\": {\"rows\": 1}, \"strength\": 5, "
             "\"rows\": [0], \"vals\": [1], \"val\": 2}]}",
             NULL, ":2:64: unknown key \"val\" in column 0");
  /* duplicate keys, both places named */
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2],\n \"columns\": [" COL_OK "],\n \"m\": 3}", NULL,
             ":3:2: duplicate key \"m\" in the problem (first at line 1, column 2)");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"strength\": 5, \"rows\": [0],\n"
             "\"vals\": [1], \"strength\": 6}]}",
             NULL, ":2:14: duplicate key \"strength\" in column 0 (first at line 1, column 44)");
  /* a row twice in a column */
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"strength\":5,\"rows\":[1,0,1],"
             "\"vals\":[1,2,3]}]}",
             NULL, "rows[2] = 1 appears twice");
  /* options out of range name the option */
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [" COL_OK "]}", "--max-iter -5",
             "--max-iter must be >= 1 (got -5)");
  expect_bad("{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [" COL_OK "]}", "--max-iter 0", "--max-iter");
}

/* `hexi bench recruit --max-n` below the smallest problem: exit 2 naming the option. */
static void bench_bad_max_n(void **state) {
  const char *log = test_tmp("bench-bad.log");
  assert_int_equal(test_run_hexi("bench recruit --max-n -1", log), 2);
  char *msg = test_read_file(log, NULL);
  if (!strstr(msg, "--max-n must be >= 100") || !strstr(msg, "got -1")) fail_msg("message '%s'", msg);
  free(msg);
}

/* An infeasible problem from the command line: exit 1, the solution file names the row. */
static void cli_infeasible(void **state) {
  const char *in = test_tmp("inf.json"), *out = test_tmp("inf-out.json");
  test_write_text(in, "{\"m\": 2, \"n\": 2, \"d\": [-3, 1], \"columns\": [" COL_OK
                 ", {\"name\":\"r\",\"kind\":\"free\",\"rows\":[1],\"vals\":[1]}]}");
  char args[8192];
  snprintf(args, sizeof args, "solve '%s' -o '%s' --quiet", in, out);
  assert_int_equal(test_run_hexi(args, NULL), 1);
  cJSON *j = read_json(out);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "status")->valuestring, "infeasible");
  const cJSON *rows = cJSON_GetObjectItemCaseSensitive(j, "infeasible_rows");
  assert_int_equal(cJSON_GetArraySize(rows), 1);
  assert_int_equal(cJSON_GetArrayItem(rows, 0)->valueint, 0);
  cJSON_Delete(j);
}

/* `hexi bench recruit --json` prints one JSON object with the keys of the issue (times are
 * not asserted; the objective agreement is). */
static void bench_json(void **state) {
  const char *out = test_tmp("bench.json");
  assert_int_equal(test_run_hexi("bench recruit --json --max-n 100 --frames 3 --quiet", out), 0);
  cJSON *j = read_json(out);
  const cJSON *inst = cJSON_GetObjectItemCaseSensitive(j, "instances");
  assert_int_equal(cJSON_GetArraySize(inst), 2);
  const cJSON *row;
  cJSON_ArrayForEach(row, inst) {
    assert_int_equal((int)num(row, "n"), 100);
    assert_true(num(row, "m") == 36 || num(row, "m") == 100);
    assert_true(num(row, "ipopt_ms") > 0);
    assert_true(num(row, "fast_cold_ms") > 0);
    assert_true(num(row, "fast_warm_ms") > 0);
    assert_true(num(row, "ratio") > 0);
    assert_true(num(row, "obj_rel_diff") < 1e-6);
    assert_int_equal((int)num(row, "warm_not_optimal"), 0);
  }
  cJSON_Delete(j);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(round_trip),
      cmocka_unit_test(round_trip_every_field),
      cmocka_unit_test(seat_example_file),
      cmocka_unit_test(cli_both_solvers),
      cmocka_unit_test(bad_input),
      cmocka_unit_test(cli_infeasible),
      cmocka_unit_test(bench_json),
      cmocka_unit_test(bench_bad_max_n),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
