/* hexi bench recruit --problem: the JSON keys and the table's units on the bundled problems,
 * fast and Ipopt agreeing on them, and bad input (exit 2, the file named). Times are never
 * asserted; the repeat counts are kept small. */
#include "support.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#define TWO_MUSCLES HEXI_DATA_DIR "/solver/two_muscles.json"
#define SEAT HEXI_DATA_DIR "/solver/seat_contact_4000.json"
#define OBJ_REL_TOL 1e-6
#define QUICK "--repeat 3 --frames 3 --quiet"

static const char *const NUMBER_KEYS[] = {
    "m", "n", "nnz", "n_unilateral", "fast_cold_ms", "fast_cold_q1_ms", "fast_cold_q3_ms", "fast_cold_repeat",
    "fast_cold_iter", "fast_warm_ms", "fast_warm_q1_ms", "fast_warm_q3_ms", "fast_warm_frames", "fast_warm_iter",
    "ipopt_ms", "ipopt_q1_ms", "ipopt_q3_ms", "ipopt_repeat", "ipopt_iter", "ipopt_over_fast_cold",
    "ipopt_over_fast_warm", "objective_fast", "objective_ipopt", "objective_rel_diff", "kkt_primal_fast",
    "kkt_primal_ipopt", "cold_fallback", "warm_fallback", "warm_not_optimal", NULL};

static double num(const cJSON *o, const char *key) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsNumber(v)) fail_msg("key \"%s\" is missing or not a number", key);
  return v->valuedouble;
}

static const char *str(const cJSON *o, const char *key) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsString(v)) fail_msg("key \"%s\" is missing or not a string", key);
  return v->valuestring;
}

/* Run the bench on path with extra options; the parsed JSON (stderr must hold no warning). */
static cJSON *bench_problem(const char *path, const char *extra) {
  const char *out = test_tmp("bench.json"), *log = test_tmp("bench.log");
  char args[8192];
  snprintf(args, sizeof args, "bench recruit --problem '%s' --json %s", path, extra);
  int rc = test_run_hexi_split(args, out, log);
  char *text = test_read_file(out, NULL), *msg = test_read_file(log, NULL);
  if (rc != 0) fail_msg("exit %d: %s", rc, msg ? msg : "");
  if (msg && strstr(msg, "warning")) fail_msg("warnings: %s", msg);
  cJSON *j = text ? cJSON_Parse(text) : NULL;
  if (!j) fail_msg("not JSON: %s", text ? text : "(no output)");
  free(text);
  free(msg);
  return j;
}

/* Every key there, the sizes of the problem, counts as asked, and fast == Ipopt. */
static void check_result(const cJSON *j, const char *path, int m, int n, int nnz, int nuni) {
  for (int k = 0; NUMBER_KEYS[k]; k++) assert_true(num(j, NUMBER_KEYS[k]) >= 0);
  assert_string_equal(str(j, "problem"), path);
  assert_int_equal((int)num(j, "m"), m);
  assert_int_equal((int)num(j, "n"), n);
  assert_int_equal((int)num(j, "nnz"), nnz);
  assert_int_equal((int)num(j, "n_unilateral"), nuni);
  assert_int_equal((int)num(j, "fast_cold_repeat"), 3);
  assert_int_equal((int)num(j, "fast_warm_frames"), 3);
  assert_int_equal((int)num(j, "ipopt_repeat"), 3);
  assert_string_equal(str(j, "status_fast"), "optimal");
  assert_string_equal(str(j, "status_ipopt"), "optimal");
  assert_string_equal(str(j, "method_fast"), "fast");
  assert_int_equal((int)num(j, "cold_fallback"), 0);
  assert_int_equal((int)num(j, "warm_fallback"), 0);
  assert_int_equal((int)num(j, "warm_not_optimal"), 0);
  double of = num(j, "objective_fast"), oi = num(j, "objective_ipopt");
  assert_true(of > 0);
  assert_true(fabs(of - oi) <= OBJ_REL_TOL * fabs(oi));
  assert_true(num(j, "objective_rel_diff") <= OBJ_REL_TOL);
}

static void two_muscles(void **state) {
  cJSON *j = bench_problem(TWO_MUSCLES, QUICK);
  check_result(j, TWO_MUSCLES, 2, 3, 5, 2);
  /* the optimum of docs/solver.md: flexor 2 N of 10, extensor 8 N of 20, p = 2 */
  assert_close(num(j, "objective_fast"), 0.2, 1e-12);
  cJSON_Delete(j);
  /* the table: one line per method, every time in ms */
  const char *out = test_tmp("table.txt");
  assert_int_equal(test_run_hexi("bench recruit --problem '" TWO_MUSCLES "' " QUICK, out), 0);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, "m = 2 equations, n = 3 unknowns"));
  assert_non_null(strstr(text, "median [ms]"));
  assert_non_null(strstr(text, "fast, cold"));
  assert_non_null(strstr(text, "fast, warm"));
  assert_non_null(strstr(text, "Ipopt"));
  free(text);
}

/* The bundled 4,000-element seat: the fast path finishes cold and warm, and agrees with Ipopt. */
static void seat(void **state) {
  cJSON *j = bench_problem(SEAT, QUICK);
  check_result(j, SEAT, 18, 4061, 48624, 4052);
  cJSON_Delete(j);
}

/* Run the bench; expect exit 2 and every needle in what it printed. */
static void expect_bad(const char *args, const char *needle1, const char *needle2) {
  const char *log = test_tmp("bad.log");
  int rc = test_run_hexi(args, log);
  char *msg = test_read_file(log, NULL);
  if (rc != 2) fail_msg("exit %d for %s: %s", rc, args, msg ? msg : "");
  if (!strstr(msg, needle1)) fail_msg("message '%s' does not mention '%s'", msg, needle1);
  if (needle2 && !strstr(msg, needle2)) fail_msg("message '%s' does not mention '%s'", msg, needle2);
  free(msg);
}

static void bad_input(void **state) {
  const char *missing = test_tmp("no-such-problem.json");
  remove(missing);
  char args[8192];
  snprintf(args, sizeof args, "bench recruit --problem '%s' --json " QUICK, missing);
  expect_bad(args, missing, "cannot open");
  const char *bad = test_tmp("malformed.json");
  test_write_text(bad, "{\"m\": 2, \"n\": 1,\n \"d\": [1, 2],,\n \"columns\": []}\n");
  snprintf(args, sizeof args, "bench recruit --problem '%s' " QUICK, bad);
  expect_bad(args, bad, "malformed JSON");
  test_write_text(bad, "{\"m\": 2, \"n\": 1, \"d\": [1, 2], \"columns\": [{\"strength\": -5, \"rows\": [0], \"vals\": [1]}]}");
  expect_bad(args, bad, "strength");
  expect_bad("bench recruit --problem '" TWO_MUSCLES "' --max-n 100", "--max-n", NULL);
  expect_bad("bench recruit --problem '" TWO_MUSCLES "' --repeat 0", "--repeat", NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(two_muscles),
      cmocka_unit_test(seat),
      cmocka_unit_test(bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
