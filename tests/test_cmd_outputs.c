/* Outputs from the command line that must not be lost, mixed or clobbered: two outputs
 * naming one file, an output naming an input (frames, export, id, solve), a symbolic link
 * written through to its target with its mode kept, devices refused, stale temporaries of
 * dead runs removed. Each case
 * asserts the exit code, the message and the files before and after. */
#include "support.h"

#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* A scratch path that stays valid (test_tmp rotates through a few buffers). */
static const char *tmp_keep(char buf[4096], const char *name) {
  snprintf(buf, 4096, "%s", test_tmp(name));
  return buf;
}

/* Run args; fail unless the exit code is rc and the output holds what. Returns the output. */
static char *run_expect(const char *args, int rc, const char *what) {
  const char *log = test_tmp("log.txt");
  int got = test_run_hexi(args, log);
  char *text = test_read_file(log, NULL);
  if (got != rc || !text || (what && !strstr(text, what)))
    fprintf(stderr, "hexi %s -> %d (expected %d, '%s')\n%s\n", args, got, rc, what ? what : "", text ? text : "");
  assert_int_equal(got, rc);
  if (what) assert_non_null(strstr(text, what));
  return text;
}

/* Number of hidden temporaries ".<base>.tmp-<pid>" of the output path. */
static int temporaries_of(const char *path) {
  char dir[4096], prefix[4200];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  assert_non_null(slash);
  *slash = '\0';
  snprintf(prefix, sizeof prefix, ".%s.tmp-", slash + 1);
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d))
    if (!strncmp(e->d_name, prefix, strlen(prefix))) n++;
  closedir(d);
  return n;
}

static void copy_file(const char *from, const char *to) {
  size_t len;
  char *text = test_read_file(from, &len);
  assert_non_null(text);
  FILE *fp = fopen(to, "wb");
  assert_non_null(fp);
  assert_int_equal(fwrite(text, 1, len, fp), len);
  assert_int_equal(fclose(fp), 0);
  free(text);
}

/* Fail unless path holds exactly the text `want`. */
static void assert_file_is(const char *path, const char *want) {
  char *text = test_read_file(path, NULL);
  assert_non_null(text);
  assert_string_equal(text, want);
  free(text);
}

/* hexi id -o p.sto --joint-loads p.sto: refused naming both, the old file untouched. */
static void id_two_outputs_one_file(void **state) {
  char b1[4096], b2[4096], args[16384];
  const char *sto = tmp_keep(b1, "same.sto");
  snprintf(b2, sizeof b2, "%s/./%s", HEXI_TEST_TMP, strrchr(sto, '/') + 1); /* the same file, spelt otherwise */
  remove(sto);
  snprintf(args, sizeof args, "id --motion %s -o %s --joint-loads %s", SQUAT, sto, sto);
  char *text = run_expect(args, 2, "name the same file");
  assert_non_null(strstr(text, sto));
  free(text);
  assert_false(test_file_exists(sto));
  test_write_text(sto, "old");
  snprintf(args, sizeof args, "id --motion %s -o %s --bodies %s", SQUAT, sto, b2);
  text = run_expect(args, 2, "name the same file");
  assert_non_null(strstr(text, b2));
  free(text);
  assert_file_is(sto, "old");
  assert_int_equal(temporaries_of(sto), 0);
  remove(sto);
}

/* -o equal to an input of frames, export, id and solve: refused, the input untouched. */
static void output_is_an_input(void **state) {
  char b1[4096], b2[4096], b3[4096], b4[4096], args[16384];
  const char *mot = tmp_keep(b1, "input.mot"), *json = tmp_keep(b2, "input.json"), *stl = tmp_keep(b3, "input.stl"),
             *csv = tmp_keep(b4, "input.csv");
  copy_file(SQUAT, mot);
  copy_file(HEXI_DATA_DIR "/../tests/data/squat_frame001.json", json);
  char *before_mot = test_read_file(mot, NULL), *before_json = test_read_file(json, NULL);
  snprintf(args, sizeof args, "id --motion %s -o %s", mot, mot);
  char *text = run_expect(args, 2, "is the input");
  assert_non_null(strstr(text, mot));
  free(text);
  assert_file_is(mot, before_mot);
  snprintf(args, sizeof args, "solve %s -o %s", json, json);
  free(run_expect(args, 2, "is the input"));
  assert_file_is(json, before_json);
  snprintf(args, sizeof args, "shape cuff -o %s", stl);
  free(run_expect(args, 0, NULL));
  char *before_stl = test_read_file(stl, NULL);
  snprintf(args, sizeof args, "frames %s --cuff -o %s", stl, stl);
  free(run_expect(args, 2, "is the input"));
  assert_file_is(stl, before_stl);
  snprintf(args, sizeof args, "frames %s --cuff -o %s", stl, csv);
  free(run_expect(args, 0, NULL));
  char *before_csv = test_read_file(csv, NULL);
  snprintf(args, sizeof args, "export %s -o %s", csv, csv);
  free(run_expect(args, 2, "is the input"));
  assert_file_is(csv, before_csv);
  assert_int_equal(temporaries_of(mot) + temporaries_of(json) + temporaries_of(stl) + temporaries_of(csv), 0);
  free(before_mot), free(before_json), free(before_stl), free(before_csv);
  remove(mot), remove(json), remove(stl), remove(csv);
}

/* -o through a symbolic link writes its target and keeps the link and the target's mode;
 * a device is refused and stays a device. */
static void links_modes_devices(void **state) {
  char b1[4096], b2[4096], args[16384];
  const char *target = tmp_keep(b1, "target.stl"), *link = tmp_keep(b2, "link.stl");
  remove(link);
  test_write_text(target, "old");
  assert_int_equal(chmod(target, 0440), 0);
  assert_int_equal(symlink(target, link), 0);
  snprintf(args, sizeof args, "shape cuff -o %s", link);
  free(run_expect(args, 0, NULL));
  struct stat sb;
  assert_int_equal(lstat(link, &sb), 0);
  assert_true(S_ISLNK(sb.st_mode));
  assert_int_equal(stat(target, &sb), 0);
  assert_true(S_ISREG(sb.st_mode));
  assert_int_equal(sb.st_mode & 07777, 0440);
  assert_true(sb.st_size > 1000); /* the STL, not "old" */
  remove(link);
  chmod(target, 0644);
  remove(target);
  free(run_expect("shape cuff -o /dev/full", 2, "/dev/full: is a character device, not a regular file"));
  assert_int_equal(stat("/dev/full", &sb), 0);
  assert_true(S_ISCHR(sb.st_mode));
}

/* A temporary left by a run that died is removed by the next run writing that output. */
static void stale_temporary_removed(void **state) {
  char b1[4096], stale[4096], args[16384];
  const char *stl = tmp_keep(b1, "stale.stl");
  fflush(NULL);
  pid_t dead = fork();
  assert_true(dead >= 0);
  if (dead == 0) _exit(0);
  assert_int_equal(waitpid(dead, NULL, 0), dead);
  snprintf(stale, sizeof stale, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, strrchr(stl, '/') + 1, (long)dead);
  test_write_text(stale, "half an STL");
  snprintf(args, sizeof args, "shape cuff -o %s", stl);
  free(run_expect(args, 0, NULL));
  assert_false(test_file_exists(stale));
  assert_true(test_file_exists(stl));
  remove(stl);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(id_two_outputs_one_file),
      cmocka_unit_test(output_is_an_input),
      cmocka_unit_test(links_modes_devices),
      cmocka_unit_test(stale_temporary_removed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
