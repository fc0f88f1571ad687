/* Every input the fuzzers of fuzz/ ever crashed a reader with (tests/data/fuzz-crashes/<reader>/,
 * saved by scripts/fuzz) is read again: the reader must return HEXI_OK or an error with a
 * message, and free what it gave back; a crash, or a sanitizer report under SANITIZE=1, fails
 * the test. The input is handed over as the harness fuzz/fuzz_<reader>.c does (same file name
 * and extension; for meshes the first byte picks the format). docs/reliability.md. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cad_in/cad_in.h"
#include "core/core.h"
#include "solver/solver.h"
#include "support.h"

#define CRASH_DIR HEXI_DATA_DIR "/../tests/data/fuzz-crashes"

/* Write bytes to the scratch file `name`; its path. */
static const char *put(const char *name, const char *data, size_t len) {
  const char *path = test_tmp(name);
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  if (len) assert_int_equal(fwrite(data, 1, len, fp), len);
  assert_int_equal(fclose(fp), 0);
  return path;
}

/* Run reader `r` on the input; returns the status (checked against the message). */
static hexi_status run(const char *r, const char *data, size_t len) {
  hexi_error err = {0};
  hexi_status st = HEXI_OK;
  if (!strcmp(r, "mesh")) {
    static const char *const names[] = {"fuzz-in.stl", "fuzz-in.obj", "fuzz-in.ply", "fuzz-in.off"};
    if (!len) return HEXI_OK;
    hexi_mesh *m = NULL;
    st = cadin_mesh_load(put(names[(unsigned char)data[0] % 4], data + 1, len - 1), NULL, &m, &err);
    hexi_mesh_free(m);
  } else if (!strcmp(r, "frames_csv")) {
    hexi_frameset set;
    hexi_frameset_init(&set);
    st = cadin_frames_read_csv(put("fuzz-frames.csv", data, len), &set, &err);
    hexi_frameset_free(&set);
  } else if (!strcmp(r, "osim")) {
    cadin_osim_model *m = NULL;
    st = cadin_osim_read_memory(data, len, "fuzz.osim", &m, &err);
    cadin_osim_free(m);
  } else if (!strncmp(r, "exo_", 4)) {
    char name[64];
    snprintf(name, sizeof name, "fuzz-exo.%s", r + 4);
    cadin_exo *e = NULL;
    st = cadin_exo_read(put(name, data, len), &e, &err);
    cadin_exo_free(e);
  } else if (!strcmp(r, "study")) {
    cadin_study *s = NULL;
    st = cadin_study_read(put("fuzz-study.yaml", data, len), &s, &err);
    cadin_study_free(s);
  } else if (!strcmp(r, "motion")) {
    cadin_motion *m = NULL;
    st = cadin_motion_read(put("fuzz-motion.mot", data, len), &m, &err);
    cadin_motion_free(m);
  } else if (!strcmp(r, "external_loads")) {
    cadin_external_loads *l = NULL;
    st = cadin_external_loads_read(put("fuzz-loads.xml", data, len), &l, &err);
    cadin_external_loads_free(l);
  } else if (!strcmp(r, "solver_json")) {
    solver_problem *p = NULL;
    st = solver_problem_read_json(put("fuzz-problem.json", data, len), &p, &err);
    solver_problem_destroy(p);
  } else if (!strcmp(r, "pressure_map")) {
    cadin_pressure_grid g = {0};
    st = cadin_pressure_map_read(put("fuzz-map.csv", data, len), 1000.0, &g, &err);
    cadin_pressure_grid_free(&g);
  } else {
    fail_msg("tests/data/fuzz-crashes/%s: no such reader (see fuzz/)", r);
  }
  if (st != HEXI_OK) assert_true(err.msg[0] != '\0'); /* an error always says what is wrong */
  return st;
}

static void every_saved_crash(void **state) {
  (void)state;
  hexi_log_set_quiet(1);
  DIR *top = opendir(CRASH_DIR);
  if (!top) {
    print_message("no %s: no crash found by the fuzzers so far\n", CRASH_DIR);
    return;
  }
  int n = 0;
  struct dirent *r;
  while ((r = readdir(top))) {
    if (r->d_name[0] == '.') continue;
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/%s", CRASH_DIR, r->d_name);
    DIR *d = opendir(dir);
    if (!d) continue;
    struct dirent *f;
    while ((f = readdir(d))) {
      if (f->d_name[0] == '.' || !strcmp(f->d_name, "README.md")) continue;
      char path[8192];
      snprintf(path, sizeof path, "%s/%s", dir, f->d_name);
      size_t len = 0;
      char *data = test_read_file(path, &len);
      assert_non_null(data);
      hexi_status st = run(r->d_name, data, len);
      print_message("%s/%s: status %d\n", r->d_name, f->d_name, (int)st);
      free(data);
      n++;
    }
    closedir(d);
  }
  closedir(top);
  print_message("%d saved fuzzer input(s) read without a crash\n", n);
}

/* libfyaml 0.7.12 never returned on a directive line ending the file in a byte that is not
 * UTF-8 (found by fuzz_exo_yaml): the YAML readers refuse such files first, naming the place. */
static void yaml_not_utf8(void **state) {
  (void)state;
  hexi_error err = {0};
  cadin_exo *e = NULL;
  assert_int_equal(cadin_exo_read(put("fuzz-hang.yaml", "%\xff", 2), &e, &err), HEXI_EINPUT);
  assert_null(e);
  assert_non_null(strstr(err.msg, ":1: not valid YAML: byte 0xFF at column 2 is not UTF-8"));
  hexi_error_clear(&err);
  cadin_study *s = NULL;
  assert_int_equal(cadin_study_read(put("fuzz-hang-study.yaml", "name: x\n%\xc3", 10), &s, &err), HEXI_EINPUT);
  assert_null(s);
  assert_non_null(strstr(err.msg, ":2: not valid YAML: byte 0xC3 at column 2 is not UTF-8"));
  hexi_error_clear(&err);
  /* UTF-8 beyond ASCII is fine */
  assert_int_equal(cadin_exo_read(put("fuzz-utf8.yaml", "name: caf\xc3\xa9 \xf0\x9f\xa6\xbf\n", 17), &e, &err), HEXI_EINPUT);
  assert_null(strstr(err.msg, "UTF-8"));
}

/* A node number beyond int's range was converted with (int)x, undefined (fuzz_frames_csv, UBSan). */
static void frames_node_beyond_int(void **state) {
  (void)state;
  static const char csv[] = "name,line,node,angle_deg,ox,oy,oz,nx,ny,nz,tx,ty,tz,bx,by,bz,area_m2\n"
                            "thigh,0,3e36,0,0.1,0,0.4,1,0,0,0,1,0,0,0,1,0.0004\n";
  hexi_frameset set;
  hexi_frameset_init(&set);
  hexi_error err = {0};
  assert_int_equal(cadin_frames_read_csv(put("fuzz-node.csv", csv, sizeof csv - 1), &set, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, ":2: column 'node' holds '3e36', not a finite integer"));
  hexi_frameset_free(&set);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(every_saved_crash), cmocka_unit_test(yaml_not_utf8),
                                     cmocka_unit_test(frames_node_beyond_int)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
