/* core: error records, atomic output files, round-trip number formatting, CLI exit codes. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

static void first_error_wins(void **state) {
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(hexi_fail(&err, HEXI_EINPUT, "first %d", 1), HEXI_EINPUT);
  hexi_fail(&err, HEXI_ECOMPUTE, "second");
  assert_int_equal(err.status, HEXI_EINPUT);
  assert_string_equal(err.msg, "first 1");
}

static void outfile_is_atomic(void **state) {
  const char *path = test_tmp("atomic.txt");
  remove(path);
  hexi_error err;
  hexi_error_clear(&err);
  hexi_outfile out;
  assert_int_equal(hexi_outfile_open(&out, path, &err), HEXI_OK);
  fputs("half", out.fp);
  fflush(out.fp);
  assert_false(test_file_exists(path)); /* nothing under the final name yet */
  hexi_outfile_abort(&out);
  assert_false(test_file_exists(path));
  assert_false(test_file_exists(out.tmp_path));
  assert_int_equal(hexi_outfile_open(&out, path, &err), HEXI_OK);
  fputs("whole", out.fp);
  assert_int_equal(hexi_outfile_commit(&out, &err), HEXI_OK);
  char *text = test_read_file(path, NULL);
  assert_non_null(text);
  assert_string_equal(text, "whole");
  free(text);
  assert_int_not_equal(hexi_outfile_open(&out, "/nonexistent-dir/x.csv", &err), HEXI_OK);
  assert_non_null(strstr(err.msg, "/nonexistent-dir/x.csv"));
}

static void doubles_round_trip(void **state) {
  char buf[32];
  const double xs[] = {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.12, 5.65e-4, 4.9406564584124654e-324};
  for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
    hexi_fmt_double(buf, xs[i]);
    assert_true(strtod(buf, NULL) == xs[i]);
  }
  srand(7);
  for (int i = 0; i < 10000; i++) {
    double x = ((double)rand() / RAND_MAX - 0.5) * pow(10.0, rand() % 20 - 10);
    hexi_fmt_double(buf, x);
    assert_true(strtod(buf, NULL) == x);
  }
}

static void cli_exit_codes(void **state) {
  assert_int_equal(test_run_hexi("--help", NULL), 0);
  assert_int_equal(test_run_hexi("no-such-command", NULL), 2);
  assert_int_equal(test_run_hexi("mesh-info", NULL), 2);
  assert_int_equal(test_run_hexi("mesh-info --help", NULL), 0);
  assert_int_equal(test_run_hexi("mesh-info /nonexistent.stl", NULL), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(first_error_wins),
      cmocka_unit_test(outfile_is_atomic),
      cmocka_unit_test(doubles_round_trip),
      cmocka_unit_test(cli_exit_codes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
