/* hexi model-info: the bundled model described as text and JSON, scaled to a subject with
 * --height and --mass, and bad options (exit 2). */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

static void cli_model_info(void **state) {
  const char *out = test_tmp("info.json");
  assert_int_equal(test_run_hexi_split("model-info " GAIT2392 " --json", out, NULL), 0);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  cJSON *o = cJSON_Parse(text);
  free(text);
  assert_non_null(o);
  cJSON *counts = cJSON_GetObjectItem(o, "counts");
  assert_int_equal(cJSON_GetObjectItem(counts, "bodies")->valueint, 12);
  assert_int_equal(cJSON_GetObjectItem(counts, "coordinates")->valueint, 23);
  assert_int_equal(cJSON_GetObjectItem(counts, "muscles")->valueint, 92);
  assert_close(cJSON_GetObjectItem(o, "total_mass_kg")->valuedouble, 75.1646, 1e-9);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "muscles")), 92);
  cJSON_Delete(o);
  const char *txt = test_tmp("info.txt");
  assert_int_equal(test_run_hexi("model-info " GAIT2392, txt), 0);
  text = test_read_file(txt, NULL);
  assert_non_null(strstr(text, "total mass   75.1646 kg"));
  assert_non_null(strstr(text, "92 muscles"));
  free(text);
  /* Without MODEL: the bundled gait2392. */
  assert_int_equal(test_run_hexi("model-info", txt), 0);
  text = test_read_file(txt, NULL);
  assert_non_null(strstr(text, "gait2392_thelen2003muscle.osim"));
  assert_non_null(strstr(text, "23 coordinates"));
  free(text);
  const char *bad = test_tmp("bad.osim");
  FILE *fp = fopen(bad, "wb");
  assert_non_null(fp);
  fputs("<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">\n<Model>\n</OpenSimDocument>\n", fp);
  fclose(fp);
  char args[4200];
  snprintf(args, sizeof args, "model-info %s", bad);
  assert_int_equal(test_run_hexi(args, txt), 2);
  text = test_read_file(txt, NULL);
  assert_non_null(strstr(text, "bad.osim:4:"));
  free(text);
  /* a folder and a device are not "not found" */
  const char *notfile[][2] = {{HEXI_TEST_TMP, "OpenSim model file is a directory, not a file"},
                              {"/dev/null", "/dev/null: OpenSim model file is not a regular file"}};
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "model-info '%s'", notfile[k][0]);
    assert_int_equal(test_run_hexi(args, txt), 2);
    text = test_read_file(txt, NULL);
    if (!strstr(text, notfile[k][1])) fail_msg("message '%s'", text);
    free(text);
  }
}

static void test_command(void **state) {
  (void)state;
  const char *out = test_tmp("scaled.txt");
  assert_int_equal(test_run_hexi("model-info " GAIT2392 " --height 1.63 --mass 73.8", out), 0);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  if (!strstr(text, "total mass   73.8 kg")) fail_msg("no scaled total mass in:\n%s", text);
  if (!strstr(text, "strength factor")) fail_msg("no scaling section in:\n%s", text);
  free(text);
  assert_int_equal(test_run_hexi_split("model-info " GAIT2392 " --height 1.63 --mass 73.8 --fat 0.25 --json", out, NULL),
                   0);
  text = test_read_file(out, NULL);
  assert_non_null(text);
  if (!strstr(text, "\"strength_factor\"") || !strstr(text, "\"fat_fraction\":\t0.25"))
    fail_msg("no scaling member with the given fat in:\n%.2000s", text);
  free(text);
  assert_int_equal(test_run_hexi("model-info " GAIT2392 " --height -1 --mass 73.8", NULL), 2);
  assert_int_equal(test_run_hexi("model-info " GAIT2392 " --height 1.63 --mass 73.8 --fat 0.8", NULL), 2);
  assert_int_equal(test_run_hexi("model-info " GAIT2392 " --height 1.63", NULL), 2);
  assert_int_equal(test_run_hexi("model-info " GAIT2392 " --height 1.63 --mass 73.8 --sex other", NULL), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cli_model_info),
      cmocka_unit_test(test_command),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
