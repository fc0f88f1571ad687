/* The hexi executable: help, an unknown command and missing arguments give the documented
 * exit codes. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void cli_exit_codes(void **state) {
  assert_int_equal(test_run_hexi("--help", NULL), 0);
  assert_int_equal(test_run_hexi("no-such-command", NULL), 2);
  assert_int_equal(test_run_hexi("mesh-info", NULL), 2);
  assert_int_equal(test_run_hexi("mesh-info --help", NULL), 0);
  assert_int_equal(test_run_hexi("mesh-info /nonexistent.stl", NULL), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cli_exit_codes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
