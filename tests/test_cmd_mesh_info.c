/* hexi mesh-info: what it prints for a mesh as text and JSON. */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

/* A closed 100 mm cube (OBJ, millimetres by default) with one triangle flipped. */
static const char *write_cube_obj(void) {
  const char *path = test_tmp("cube.obj");
  test_write_text(path, "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nv 0 0 100\nv 100 0 100\nv 100 100 100\nv 0 100 100\nf 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 6 2\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  return path;
}

static void mesh_info_command(void **state) {
  const char *obj = write_cube_obj();
  char args[8192];
  const char *out = test_tmp("mesh-info.txt");
  snprintf(args, sizeof args, "mesh-info '%s'", obj);
  assert_int_equal(test_run_hexi(args, out), 0);
  char *text = test_read_file(out, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, "unit                  mm"));
  assert_non_null(strstr(text, "components            1\n"));
  assert_non_null(strstr(text, "closed                yes"));
  assert_non_null(strstr(text, "border loops          0\n"));
  assert_non_null(strstr(text, "consistent            no"));
  assert_non_null(strstr(text, "surface area          0.06 m^2 (600 cm^2)"));
  assert_non_null(strstr(text, "1 triangle reversed"));
  free(text);

  snprintf(args, sizeof args, "mesh-info '%s' --json", obj);
  assert_int_equal(test_run_hexi_split(args, out, NULL), 0);
  text = test_read_file(out, NULL);
  cJSON *o = cJSON_Parse(text);
  assert_non_null(o);
  assert_int_equal(cJSON_GetObjectItem(o, "triangles")->valueint, 12);
  assert_int_equal(cJSON_GetObjectItem(o, "vertices")->valueint, 8);
  assert_int_equal(cJSON_GetObjectItem(o, "components")->valueint, 1);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(o, "closed")));
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(o, "consistent_orientation")));
  assert_true(fabs(cJSON_GetObjectItem(o, "area_m2")->valuedouble - 0.06) < 1e-12);
  assert_true(fabs(cJSON_GetObjectItem(o, "area_cm2")->valuedouble - 600) < 1e-9);
  assert_true(fabs(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "extents_m"), 2)->valuedouble - 0.1) < 1e-12);
  assert_int_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(o, "repair"), "triangles_reversed")->valueint, 1);
  cJSON_Delete(o);
  free(text);

  snprintf(args, sizeof args, "mesh-info '%s' --unit m --json", obj);
  assert_int_equal(test_run_hexi_split(args, out, NULL), 0);
  text = test_read_file(out, NULL);
  o = cJSON_Parse(text);
  assert_non_null(o);
  assert_true(fabs(cJSON_GetObjectItem(o, "area_m2")->valuedouble - 60000) < 1e-6);
  cJSON_Delete(o);
  free(text);

  assert_int_equal(test_run_hexi("mesh-info /nonexistent/cuff.stl", out), 2);
  text = test_read_file(out, NULL);
  assert_non_null(strstr(text, "/nonexistent/cuff.stl"));
  free(text);
  snprintf(args, sizeof args, "mesh-info '%s' --unit furlong", obj);
  assert_int_equal(test_run_hexi(args, NULL), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mesh_info_command),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
