/* core: error records, atomic output files (links, modes, non-regular files, outputs naming
 * one file, batches, signals, stale temporaries), round-trip number formatting, rotations, interpolation,
 * the arena. (The executable's exit codes: test_cmd_main.c.) */
#include "support.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

/* Writing through a symbolic link replaces its target and keeps the link; the old
 * file's mode (read-only here) is kept. */
static void outfile_follows_links_keeps_mode(void **state) {
  char target[4096], link[4096];
  snprintf(target, sizeof target, "%s", test_tmp("linked.txt"));
  snprintf(link, sizeof link, "%s", test_tmp("link.txt"));
  remove(link);
  test_write_text(target, "old");
  assert_int_equal(chmod(target, 0444), 0);
  const char *base = strrchr(target, '/') + 1;
  assert_int_equal(symlink(base, link), 0); /* relative to the link's directory */
  hexi_error err;
  hexi_error_clear(&err);
  hexi_outfile out;
  assert_int_equal(hexi_outfile_open(&out, link, &err), HEXI_OK);
  assert_string_equal(out.target, target);
  fputs("new", out.fp);
  assert_int_equal(hexi_outfile_commit(&out, &err), HEXI_OK);
  struct stat sb;
  assert_int_equal(lstat(link, &sb), 0);
  assert_true(S_ISLNK(sb.st_mode));
  assert_int_equal(stat(target, &sb), 0);
  assert_int_equal(sb.st_mode & 07777, 0444);
  char *text = test_read_file(link, NULL);
  assert_string_equal(text, "new");
  free(text);
  assert_false(test_file_exists(out.tmp_path));
  chmod(target, 0644);
  remove(link);
  remove(target);
}

/* Devices, FIFOs and directories are refused: a rename would replace them. */
static void outputs_must_be_regular_files(void **state) {
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(hexi_output_path_check("/dev/null", &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "/dev/null: is a character device, not a regular file"));
  hexi_outfile out;
  hexi_error_clear(&err);
  assert_int_equal(hexi_outfile_open(&out, "/dev/full", &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "/dev/full: is a character device"));
  const char *fifo = test_tmp("fifo");
  remove(fifo);
  assert_int_equal(mkfifo(fifo, 0644), 0);
  hexi_error_clear(&err);
  assert_int_equal(hexi_outfile_open(&out, fifo, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "is a FIFO"));
  struct stat sb;
  assert_int_equal(lstat(fifo, &sb), 0);
  assert_true(S_ISFIFO(sb.st_mode)); /* still there */
  remove(fifo);
  hexi_error_clear(&err);
  assert_int_equal(hexi_output_path_check(HEXI_TEST_TMP, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "is a directory"));
  assert_null(strstr(err.msg, "frames.csv")); /* the hint names no other command's file */
  assert_non_null(strstr(err.msg, "give the path of a file in it"));
}

/* Two outputs naming one file, or an output naming an input, are refused naming both. */
static void outputs_naming_one_file(void **state) {
  char a[4096], b[4096], dot[4096], in[4096], hard[4096], soft[4096];
  snprintf(a, sizeof a, "%s", test_tmp("new-a.csv"));
  snprintf(b, sizeof b, "%s", test_tmp("new-b.csv"));
  snprintf(dot, sizeof dot, "%s/./%s", HEXI_TEST_TMP, strrchr(a, '/') + 1);
  snprintf(in, sizeof in, "%s", test_tmp("input.csv"));
  snprintf(hard, sizeof hard, "%s", test_tmp("input-hard.csv"));
  snprintf(soft, sizeof soft, "%s", test_tmp("input-soft.csv"));
  remove(a), remove(b), remove(hard), remove(soft);
  test_write_text(in, "input");
  assert_int_equal(link(in, hard), 0);
  assert_int_equal(symlink(in, soft), 0);
  hexi_error err;
  hexi_error_clear(&err);
  const char *two[] = {a, NULL, b}, *inputs[] = {NULL, in};
  assert_int_equal(hexi_output_paths_check(two, 3, inputs, 2, &err), HEXI_OK);
  const char *same[] = {a, dot};
  assert_int_equal(hexi_output_paths_check(same, 2, NULL, 0, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "name the same file"));
  assert_non_null(strstr(err.msg, a));
  assert_non_null(strstr(err.msg, dot));
  const char *outs[][1] = {{in}, {hard}, {soft}};
  for (int i = 0; i < 3; i++) {
    hexi_error_clear(&err);
    assert_int_equal(hexi_output_paths_check(outs[i], 1, inputs, 2, &err), HEXI_EINPUT);
    assert_non_null(strstr(err.msg, "is the input"));
    assert_non_null(strstr(err.msg, outs[i][0]));
    assert_non_null(strstr(err.msg, in));
  }
  const char *missing[] = {test_tmp("no-such-input.csv")};
  hexi_error_clear(&err);
  assert_int_equal(hexi_output_paths_check(missing, 1, missing, 1, &err), HEXI_OK); /* the reader says not found */
  char *text = test_read_file(in, NULL);
  assert_string_equal(text, "input");
  free(text);
  remove(hard), remove(soft), remove(in);
}

/* Commits inside a batch check the writes and rename at its end: all files or none. */
static void batch_all_or_nothing(void **state) {
  char a[4096], b[4096];
  snprintf(a, sizeof a, "%s", test_tmp("batch-a.txt"));
  snprintf(b, sizeof b, "%s", test_tmp("batch-b.txt"));
  remove(a), remove(b);
  hexi_error err;
  hexi_error_clear(&err);
  hexi_outfile out;
  hexi_outfile_batch_begin();
  assert_int_equal(hexi_outfile_open(&out, a, &err), HEXI_OK);
  fputs("a", out.fp);
  assert_int_equal(hexi_outfile_commit(&out, &err), HEXI_OK);
  assert_false(test_file_exists(a)); /* waits for the end */
  hexi_outfile_batch_begin(); /* nested: the inner end renames nothing */
  assert_int_equal(hexi_outfile_open(&out, b, &err), HEXI_OK);
  fputs("b", out.fp);
  assert_int_equal(hexi_outfile_commit(&out, &err), HEXI_OK);
  assert_int_equal(hexi_outfile_batch_end(HEXI_OK, &err), HEXI_OK);
  assert_false(test_file_exists(b));
  assert_int_equal(hexi_outfile_batch_end(HEXI_OK, &err), HEXI_OK);
  assert_true(test_file_exists(a));
  assert_true(test_file_exists(b));
  /* the second output fails: the first is not replaced either */
  test_write_text(a, "old");
  hexi_outfile_batch_begin();
  assert_int_equal(hexi_outfile_open(&out, a, &err), HEXI_OK);
  fputs("new", out.fp);
  assert_int_equal(hexi_outfile_commit(&out, &err), HEXI_OK);
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s", out.tmp_path);
  assert_true(test_file_exists(tmp));
  hexi_status st = hexi_outfile_open(&out, "/nonexistent-dir/b.txt", &err);
  assert_int_equal(hexi_outfile_batch_end(st, &err), HEXI_EINPUT);
  char *text = test_read_file(a, NULL);
  assert_string_equal(text, "old");
  free(text);
  assert_false(test_file_exists(tmp));
  remove(a), remove(b);
}

/* A write error (here the file size limit) fails the commit and renames nothing. */
static void batch_write_error(void **state) {
  char a[4096], b[4096];
  snprintf(a, sizeof a, "%s", test_tmp("full-a.txt"));
  snprintf(b, sizeof b, "%s", test_tmp("full-b.txt"));
  test_write_text(a, "old a");
  test_write_text(b, "old b");
  fflush(NULL);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    struct rlimit rl = {4096, 4096};
    signal(SIGXFSZ, SIG_IGN); /* the write fails with EFBIG instead */
    setrlimit(RLIMIT_FSIZE, &rl);
    hexi_error err;
    hexi_error_clear(&err);
    hexi_outfile out;
    hexi_outfile_batch_begin();
    hexi_status st = hexi_outfile_open(&out, a, &err);
    if (!st) fputs("new a", out.fp), st = hexi_outfile_commit(&out, &err);
    if (!st) st = hexi_outfile_open(&out, b, &err);
    for (int i = 0; !st && i < 100000; i++) fputs("0123456789", out.fp);
    if (!st) st = hexi_outfile_commit(&out, &err);
    st = hexi_outfile_batch_end(st, &err);
    _exit(st == HEXI_ECOMPUTE && strstr(err.msg, "writing failed (File too large)") && strstr(err.msg, b) ? 0 : 3);
  }
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  char *ta = test_read_file(a, NULL), *tb = test_read_file(b, NULL);
  assert_string_equal(ta, "old a");
  assert_string_equal(tb, "old b");
  free(ta), free(tb);
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, strrchr(a, '/') + 1, (long)pid);
  assert_false(test_file_exists(tmp));
  snprintf(tmp, sizeof tmp, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, strrchr(b, '/') + 1, (long)pid);
  assert_false(test_file_exists(tmp));
  remove(a), remove(b);
}

/* A signal removes the open temporaries and still ends the process by that signal. */
static void signal_removes_temporaries(void **state) {
  const int sigs[] = {SIGINT, SIGTERM, SIGXFSZ};
  const char *path = test_tmp("signalled.txt");
  remove(path);
  for (int i = 0; i < 3; i++) {
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
      hexi_outfile_cleanup_on_signals();
      hexi_error err;
      hexi_error_clear(&err);
      hexi_outfile out;
      if (hexi_outfile_open(&out, path, &err)) _exit(3);
      fputs("half", out.fp);
      fflush(out.fp);
      raise(sigs[i]);
      _exit(4);
    }
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFSIGNALED(status));
    assert_int_equal(WTERMSIG(status), sigs[i]);
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, strrchr(path, '/') + 1, (long)pid);
    assert_false(test_file_exists(tmp));
    assert_false(test_file_exists(path));
  }
}

/* Opening an output removes the temporaries beside it of processes that are gone,
 * and leaves those of live ones. */
static void stale_temporaries_removed(void **state) {
  const char *path = test_tmp("stale.txt");
  const char *base = strrchr(path, '/') + 1;
  fflush(NULL);
  pid_t dead = fork();
  assert_true(dead >= 0);
  if (dead == 0) _exit(0);
  assert_int_equal(waitpid(dead, NULL, 0), dead);
  char stale[4096], stale_dir[4096], stale_in[8192], live[4096];
  snprintf(stale, sizeof stale, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, base, (long)dead);
  snprintf(live, sizeof live, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, base, (long)getppid());
  test_write_text(stale, "left by a dead run");
  test_write_text(live, "a run in progress");
  hexi_error err;
  hexi_error_clear(&err);
  hexi_outfile out;
  assert_int_equal(hexi_outfile_open(&out, path, &err), HEXI_OK);
  assert_false(test_file_exists(stale));
  assert_true(test_file_exists(live));
  hexi_outfile_abort(&out);
  /* a scratch directory (assimp's exports) of a dead run */
  snprintf(stale_dir, sizeof stale_dir, "%s/.%s.tmp-%ld", HEXI_TEST_TMP, base, (long)dead);
  assert_int_equal(mkdir(stale_dir, 0755), 0);
  snprintf(stale_in, sizeof stale_in, "%s/%s", stale_dir, base);
  test_write_text(stale_in, "x");
  assert_int_equal(hexi_outfile_remove_stale(path), 1);
  assert_false(test_file_exists(stale_dir));
  assert_true(test_file_exists(live));
  remove(live);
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

/* Rotations: each conversion against a rotation built by hand, and the Euler round trip. */
static void rotations(void **state) {
  double R[9], S[9], a[3];
  /* Rz(90 deg): x -> y */
  const double rpy[3] = {0, 0, HEXI_PI / 2}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  double v[3];
  hexi_m3_from_rpy(rpy, R);
  hexi_m3_vec(v, R, x);
  for (int k = 0; k < 3; k++) assert_close(v[k], y[k], 1e-15);
  /* rpy = (r, p, y) is Rz(y) Ry(p) Rx(r): compose three axis-angle rotations */
  const double rpy2[3] = {0.3, -0.7, 1.9};
  double Rx[9], Ry[9], Rz[9], T[9];
  hexi_m3_from_axis_angle(x, rpy2[0], Rx);
  hexi_m3_from_axis_angle(y, rpy2[1], Ry);
  hexi_m3_from_axis_angle(z, rpy2[2], Rz);
  hexi_m3_mul(T, Ry, Rx);
  hexi_m3_mul(T, Rz, T);
  hexi_m3_from_rpy(rpy2, R);
  for (int k = 0; k < 9; k++) assert_close(R[k], T[k], 1e-15);
  /* body-fixed X-Y-Z is Rx Ry Rz, and to_euler_xyz inverts it */
  const double e[3] = {0.4, -1.1, 2.5};
  hexi_m3_from_axis_angle(x, e[0], Rx);
  hexi_m3_from_axis_angle(y, e[1], Ry);
  hexi_m3_from_axis_angle(z, e[2], Rz);
  hexi_m3_mul(T, Rx, Ry);
  hexi_m3_mul(T, T, Rz);
  hexi_m3_from_euler_xyz(e, R);
  for (int k = 0; k < 9; k++) assert_close(R[k], T[k], 1e-15);
  hexi_m3_to_euler_xyz(R, a);
  for (int k = 0; k < 3; k++) assert_close(a[k], e[k], 1e-14);
  /* transposed products: R^T R = I, R R^T = I, tvec undoes vec */
  hexi_m3_tmul(S, R, R);
  for (int k = 0; k < 9; k++) assert_close(S[k], k % 4 == 0 ? 1.0 : 0.0, 1e-15);
  hexi_m3_mul_t(S, R, R);
  for (int k = 0; k < 9; k++) assert_close(S[k], k % 4 == 0 ? 1.0 : 0.0, 1e-15);
  const double w[3] = {0.2, -3, 7};
  hexi_m3_vec(v, R, w);
  hexi_m3_tvec(v, R, v);
  for (int k = 0; k < 3; k++) assert_close(v[k], w[k], 1e-14);
  /* det: a rotation's is 1; a reflection's -1; (2 1 0; 1 3 1; 0 1 4) by cofactors is 18 */
  assert_close(hexi_m3_det(R), 1, 1e-14);
  const double F[9] = {1, 0, 0, 0, -1, 0, 0, 0, 1}, A[9] = {2, 1, 0, 1, 3, 1, 0, 1, 4};
  assert_close(hexi_m3_det(F), -1, 0);
  assert_close(hexi_m3_det(A), 18, 0);
}

static void interpolation(void **state) {
  const double x[] = {0, 1, 3}, y[] = {10, -1, 20, -2, 40, -3}; /* two columns, stride 2 */
  assert_close(hexi_interp_linear(3, x, y, 2, -5), 10, 0);
  assert_close(hexi_interp_linear(3, x, y, 2, 0.25), 12.5, 1e-15);
  assert_close(hexi_interp_linear(3, x, y, 2, 2), 30, 1e-15);
  assert_close(hexi_interp_linear(3, x, y + 1, 2, 2), -2.5, 1e-15);
  assert_close(hexi_interp_linear(3, x, y, 2, 9), 40, 0);
  assert_close(hexi_interp_linear(1, x, y, 2, 9), 10, 0);
}

static void arena(void **state) {
  hexi_arena *a = hexi_arena_create(256);
  assert_non_null(a);
  double *d = hexi_arena_alloc(a, 10, sizeof *d);
  int *big = hexi_arena_alloc(a, 100000, sizeof *big); /* larger than a block: a block of its own */
  char *s = hexi_arena_strdup(a, "femur_r");
  void *empty = hexi_arena_alloc(a, 0, 8);
  assert_non_null(d);
  assert_non_null(big);
  assert_non_null(empty);
  assert_string_equal(s, "femur_r");
  assert_int_equal((uintptr_t)d % 64, 0);
  assert_int_equal((uintptr_t)big % 64, 0);
  for (int i = 0; i < 10; i++) assert_true(d[i] == 0.0);
  for (int i = 0; i < 100000; i++) assert_int_equal(big[i], 0);
  big[99999] = 1; /* the whole array is writable (ASan would say otherwise) */
  assert_false(hexi_arena_failed(a));
  assert_null(hexi_arena_alloc(a, SIZE_MAX / 2, 4)); /* overflow: refused and remembered */
  assert_true(hexi_arena_failed(a));
  hexi_arena_destroy(a);
  hexi_arena_destroy(NULL);
}


int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(first_error_wins),
      cmocka_unit_test(outfile_is_atomic),
      cmocka_unit_test(outfile_follows_links_keeps_mode),
      cmocka_unit_test(outputs_must_be_regular_files),
      cmocka_unit_test(outputs_naming_one_file),
      cmocka_unit_test(batch_all_or_nothing),
      cmocka_unit_test(batch_write_error),
      cmocka_unit_test(signal_removes_temporaries),
      cmocka_unit_test(stale_temporaries_removed),
      cmocka_unit_test(doubles_round_trip),
      cmocka_unit_test(rotations),
      cmocka_unit_test(interpolation),
      cmocka_unit_test(arena),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
