/* Outputs from the command line that must not be lost, mixed or clobbered: two outputs
 * naming one file, an output naming an input (frames, export, id, solve), a symbolic link
 * written through to its target with its mode kept, devices refused, stale temporaries of
 * dead runs removed, and hexi run and hexi demo writing all their files or none. Each case
 * asserts the exit code, the message and the files before and after. */
#include "support.h"

#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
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

/* hexi export to a viewing format (assimp writes the file in a scratch folder): through a
 * symbolic link to its target with the mode kept, and a dead run's scratch folder removed. */
static void export_view_through_link(void **state) {
  char b1[4096], b2[4096], b3[4096], b4[4096], stale[4096], args[16384];
  const char *stl = tmp_keep(b1, "view.stl"), *csv = tmp_keep(b2, "view.csv"), *target = tmp_keep(b3, "view-target.ply"),
             *link = tmp_keep(b4, "view-link.ply");
  snprintf(args, sizeof args, "shape cuff -o %s", stl);
  free(run_expect(args, 0, NULL));
  snprintf(args, sizeof args, "frames %s --cuff -o %s", stl, csv);
  free(run_expect(args, 0, NULL));
  remove(link);
  test_write_text(target, "old");
  assert_int_equal(chmod(target, 0640), 0);
  assert_int_equal(symlink(strrchr(target, '/') + 1, link), 0);
  fflush(NULL);
  pid_t dead = fork();
  assert_true(dead >= 0);
  if (dead == 0) _exit(0);
  assert_int_equal(waitpid(dead, NULL, 0), dead);
  snprintf(stale, sizeof stale, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, strrchr(target, '/') + 1, (long)dead);
  assert_int_equal(mkdir(stale, 0755), 0);
  snprintf(args, sizeof args, "export %s -o %s", csv, link);
  free(run_expect(args, 0, NULL));
  struct stat sb;
  assert_int_equal(lstat(link, &sb), 0);
  assert_true(S_ISLNK(sb.st_mode));
  assert_int_equal(stat(target, &sb), 0);
  assert_int_equal(sb.st_mode & 07777, 0640);
  char *text = test_read_file(target, NULL);
  assert_non_null(text);
  assert_int_equal(strncmp(text, "ply", 3), 0);
  free(text);
  assert_false(test_file_exists(stale));
  assert_int_equal(temporaries_of(target) + temporaries_of(link), 0);
  remove(link), remove(target), remove(stl), remove(csv);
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

/* Overwrite every regular file of dir and of its sub-folders with "old"; returns how many. */
static int mark_old(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  char path[8192];
  int n = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    struct stat sb;
    if (e->d_name[0] == '.') continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (stat(path, &sb) != 0) continue;
    if (S_ISDIR(sb.st_mode)) n += mark_old(path);
    else if (S_ISREG(sb.st_mode)) test_write_text(path, "old"), n++;
  }
  closedir(d);
  return n;
}

/* Fail unless every regular file of dir and its sub-folders holds "old" and no temporary
 * is left; returns how many files there are. */
static int all_old(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  char path[8192];
  int n = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    struct stat sb;
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    assert_null(strstr(e->d_name, ".tmp-"));
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (stat(path, &sb) != 0) continue;
    if (S_ISDIR(sb.st_mode)) {
      n += all_old(path);
    } else if (S_ISREG(sb.st_mode)) {
      assert_file_is(path, "old");
      n++;
    }
  }
  closedir(d);
  return n;
}

/* hexi run of the knee exoskeleton study (variants CMDS, KJ, KJDS, CMKJDS, IA) over a file
 * size limit of 1.2 MB, as a disk that fills up: the variants before CMKJDS fit, CMKJDS's
 * muscles.json does not. Killed by SIGXFSZ while writing it, no file is replaced (not those
 * of the variants that fitted either) and no temporary is left. */
static void run_all_or_nothing(void **state) {
  char b1[4096], args[16384], cmd[20000];
  const char *dir = tmp_keep(b1, "run_full");
  const char *study = HEXI_DATA_DIR "/examples/knee_exo/study.yaml";
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  snprintf(args, sizeof args, "run %s -o %s --quiet", study, dir);
  free(run_expect(args, 0, NULL));
  int n = mark_old(dir);
  assert_true(n >= 5 * 12 + 1);
  fflush(NULL);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    struct rlimit rl = {1200000, 1200000};
    setrlimit(RLIMIT_FSIZE, &rl);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(HEXI_EXE, "hexi", "run", study, "-o", dir, "--quiet", (char *)NULL);
    _exit(127);
  }
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFSIGNALED(status));
  assert_int_equal(WTERMSIG(status), SIGXFSZ);
  assert_int_equal(all_old(dir), n);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
}

/* hexi demo into a folder where one output is blocked (a directory in its place): exit 2
 * naming it, and none of the other files written. */
static void demo_all_or_nothing(void **state) {
  char b1[4096], b2[8192], args[16384], cmd[20000];
  const char *dir = tmp_keep(b1, "demo_blocked");
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  snprintf(b2, sizeof b2, "%s/seat.any", dir);
  assert_int_equal(hexi_mkdir_p(b2, &(hexi_error){0}), HEXI_OK);
  snprintf(args, sizeof args, "demo -o %s --quiet", dir);
  free(run_expect(args, 2, "seat.any: is a directory"));
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  for (struct dirent *e = readdir(d); e; e = readdir(d))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  assert_int_equal(n, 1); /* only the blocking seat.any */
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(id_two_outputs_one_file),
      cmocka_unit_test(output_is_an_input),
      cmocka_unit_test(links_modes_devices),
      cmocka_unit_test(stale_temporary_removed),
      cmocka_unit_test(export_view_through_link),
      cmocka_unit_test(run_all_or_nothing),
      cmocka_unit_test(demo_all_or_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
