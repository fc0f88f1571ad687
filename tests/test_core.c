/* core: error records, atomic output files, round-trip number formatting, rotations, interpolation,
 * the arena. (The executable's exit codes: test_cmd_main.c.) */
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
      cmocka_unit_test(doubles_round_trip),
      cmocka_unit_test(rotations),
      cmocka_unit_test(interpolation),
      cmocka_unit_test(arena),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
