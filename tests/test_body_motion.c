/* Motions filtered and differentiated (body_motion_frames_make): the zero-lag Butterworth
 * low-pass against its closed-form gain, derivatives of a sine (amplitude and phase), a
 * step, a constant and a ramp, resampling of non-uniform times, and bad frame times or
 * cut-offs. The signals are made by the test. */
#include "support.h"

#include "body/body.h"

#include <stdlib.h>
#include <string.h>

#define PI HEXI_PI

static cadin_motion *make_motion(int n, double fs, double (*fn)(double)) {
  cadin_motion *m = calloc(1, sizeof *m);
  m->nrow = n;
  m->ncol = 1;
  m->col_name = calloc(1, sizeof *m->col_name);
  m->col_name[0] = strdup("q");
  m->time = malloc((size_t)n * sizeof *m->time);
  m->value = malloc((size_t)n * sizeof *m->value);
  snprintf(m->source, sizeof m->source, "memory");
  for (int i = 0; i < n; i++) {
    m->time[i] = i / fs;
    m->value[i] = fn(m->time[i]);
  }
  return m;
}

/* Frames at every sample of m. */
static void frames_at_samples(const cadin_motion *m, double lowpass, body_motion_frames *f) {
  hexi_error err;
  hexi_error_clear(&err);
  hexi_status st = body_motion_frames_make(m, m->time, m->nrow, lowpass, f, &err);
  if (st) fprintf(stderr, "unexpected error: %s\n", err.msg);
  assert_int_equal(st, HEXI_OK);
}

/* ---------------------------------------------------------------- reading */

/* ---------------------------------------------------------------- filter */

#define FS 100.0        /* sampling rate of the test signals, Hz */
#define SINE_HZ 1.0     /* a sine well below the cut-off */
#define SINE_AMP 0.5    /* rad */

static double sine(double t) { return SINE_AMP * sin(2 * PI * SINE_HZ * t + 0.3); }

/* Squared gain of the pre-warped digital Butterworth of order N at f (one pass);
 * forward-backward applies it twice, so the filtfilt gain is this value. */
static double butter_gain2(double f, double fc) {
  double r = tan(PI * f / FS) / tan(PI * fc / FS);
  return 1.0 / (1.0 + pow(r, 2 * BODY_MOTION_FILTER_ORDER));
}

static void test_filter_gain(void **state) {
  /* Sines at several frequencies; amplitude in the middle (away from the ends)
   * equals the closed-form |H(f)|^2, and there is no phase lag. */
  const double freq[] = {2.0, 6.0, 9.0};
  const int n = 2000;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  for (size_t k = 0; k < sizeof freq / sizeof freq[0]; k++) {
    for (int i = 0; i < n; i++) x[i] = sin(2 * PI * freq[k] * i / FS);
    hexi_error err;
    hexi_error_clear(&err);
    assert_int_equal(body_lowpass_filtfilt(x, n, FS, BODY_MOTION_LOWPASS_HZ, y, &err), HEXI_OK);
    double g = butter_gain2(freq[k], BODY_MOTION_LOWPASS_HZ);
    for (int i = n / 4; i < 3 * n / 4; i++) assert_true(fabs(y[i] - g * x[i]) < 1e-6);
  }
  /* At the cut-off a forward-backward pass halves the amplitude (-6 dB). */
  assert_true(fabs(butter_gain2(BODY_MOTION_LOWPASS_HZ, BODY_MOTION_LOWPASS_HZ) - 0.5) < 1e-15);
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_lowpass_filtfilt(x, n, FS, 50.0, y, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "Nyquist"));
  free(x);
  free(y);
}

static void test_sine_derivatives(void **state) {
  cadin_motion *m = make_motion(400, FS, sine);
  body_motion_frames f;
  frames_at_samples(m, BODY_MOTION_LOWPASS_HZ, &f);
  assert_true(fabs(f.sample_hz - FS) < 1e-9);
  assert_int_equal(f.resampled, 0);
  double w = 2 * PI * SINE_HZ, g = butter_gain2(SINE_HZ, BODY_MOTION_LOWPASS_HZ);
  /* Central differences: relative error (w h)^2 / 6 in qd, / 12 in qdd; the filter: 1 - g. */
  double h = 1.0 / FS, tol_qd = 2 * (w * h) * (w * h) / 6 + (1 - g), tol_qdd = 2 * (w * h) * (w * h) / 12 + (1 - g);
  double max_q = 0, max_qd = 0, max_qdd = 0;
  for (int i = 0; i < f.nframe; i++) {
    double t = f.time[i], ph = w * t + 0.3;
    max_q = fmax(max_q, fabs(f.q[i] - SINE_AMP * sin(ph)));
    max_qd = fmax(max_qd, fabs(f.qd[i] - SINE_AMP * w * cos(ph)));
    max_qdd = fmax(max_qdd, fabs(f.qdd[i] + SINE_AMP * w * w * sin(ph)));
  }
  /* Amplitude and phase at once: the pointwise error relative to the amplitude.
   * Over the whole record, ends included, it is bounded by the end bias of odd
   * reflection (which flips the curvature at the ends; docs/motions.md): about
   * 0.2 % in q, 3 % in qd and 30 % in qdd at the very first and last samples. */
  assert_true(max_q < 3e-3 * SINE_AMP);
  assert_true(max_qd < 5e-2 * SINE_AMP * w);
  assert_true(max_qdd < 0.4 * SINE_AMP * w * w);
  /* From 0.5 s (about 7 time constants of the filter's slowest pole) inside the
   * ends, the tight bounds hold. */
  for (int i = 50; i < 350; i++) {
    double ph = w * f.time[i] + 0.3;
    assert_true(fabs(f.qd[i] - SINE_AMP * w * cos(ph)) < tol_qd * SINE_AMP * w);
    assert_true(fabs(f.qdd[i] + SINE_AMP * w * w * sin(ph)) < tol_qdd * SINE_AMP * w * w);
  }
  /* Resampled to frames between samples: still the sine. */
  double ft[50];
  for (int i = 0; i < 50; i++) ft[i] = 0.5 + i * 0.0537;
  body_motion_frames r;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_motion_frames_make(m, ft, 50, BODY_MOTION_LOWPASS_HZ, &r, &err), HEXI_OK);
  for (int i = 0; i < 50; i++) {
    double ph = w * ft[i] + 0.3;
    assert_true(fabs(r.q[i] - SINE_AMP * sin(ph)) < 1e-5);
    assert_true(fabs(r.qd[i] - SINE_AMP * w * cos(ph)) < tol_qd * SINE_AMP * w);
    assert_true(fabs(r.qdd[i] + SINE_AMP * w * w * sin(ph)) < 2 * tol_qdd * SINE_AMP * w * w);
  }
  body_motion_frames_free(&r);
  body_motion_frames_free(&f);
  cadin_motion_free(m);
}

#define STEP_T 1.0      /* s */
#define STEP_H 0.2      /* rad */
static double step(double t) { return t < STEP_T ? 0.0 : STEP_H; }
static double constant(double t) { return 0.7; }
#define RAMP_SLOPE 0.8  /* rad/s */
static double ramp(double t) { return 0.1 + RAMP_SLOPE * t; }

static void test_step_constant_ramp(void **state) {
  /* Step at 1 s, between samples 99 and 100 of 200: zero-lag means the filtered
   * step is point-symmetric about 0.995 s (to round-off near the step; the two
   * ends are handled alike but not identically, 1e-6 there); far from the step it settles to its
   * levels; the velocity integrates to the jump. */
  cadin_motion *m = make_motion(200, FS, step);
  body_motion_frames f;
  frames_at_samples(m, BODY_MOTION_LOWPASS_HZ, &f);
  for (int k = 0; k < 100; k++) assert_true(fabs(f.q[99 - k] + f.q[100 + k] - STEP_H) < (k < 20 ? 1e-10 : 1e-6));
  assert_true(fabs(f.q[0]) < 1e-6 && fabs(f.q[199] - STEP_H) < 1e-6);
  double integral = 0;
  for (int i = 0; i < 199; i++) integral += 0.5 * (f.qd[i] + f.qd[i + 1]) / FS;
  assert_true(fabs(integral - STEP_H) < 1e-6);
  /* The peak velocity is at the step, not delayed. */
  int imax = 0;
  for (int i = 0; i < 200; i++)
    if (f.qd[i] > f.qd[imax]) imax = i;
  assert_true(imax == 99 || imax == 100);
  body_motion_frames_free(&f);
  cadin_motion_free(m);

  m = make_motion(50, FS, constant);
  frames_at_samples(m, BODY_MOTION_LOWPASS_HZ, &f);
  for (int i = 0; i < 50; i++) {
    assert_true(fabs(f.q[i] - 0.7) < 1e-12);
    assert_true(fabs(f.qd[i]) < 1e-9 && fabs(f.qdd[i]) < 1e-6);
  }
  body_motion_frames_free(&f);
  cadin_motion_free(m);

  /* A ramp passes unchanged to the very ends (odd reflection keeps the slope). */
  m = make_motion(80, FS, ramp);
  frames_at_samples(m, BODY_MOTION_LOWPASS_HZ, &f);
  for (int i = 0; i < 80; i++) {
    assert_true(fabs(f.q[i] - ramp(f.time[i])) < 1e-9);
    assert_true(fabs(f.qd[i] - RAMP_SLOPE) < 1e-7);
    assert_true(fabs(f.qdd[i]) < 1e-4);
  }
  body_motion_frames_free(&f);
  /* No filtering: derivatives of the raw samples. */
  frames_at_samples(m, 0.0, &f);
  assert_true(f.lowpass_hz == 0.0);
  for (int i = 0; i < 80; i++) assert_true(fabs(f.qd[i] - RAMP_SLOPE) < 1e-9);
  body_motion_frames_free(&f);
  cadin_motion_free(m);
}

static void test_nonuniform_and_errors(void **state) {
  /* Times jittered by 20 %: resampled to a uniform grid first; a ramp stays a ramp. */
  cadin_motion *m = make_motion(60, FS, ramp);
  for (int i = 1; i < 59; i++) m->time[i] += (i % 2 ? 0.2 : -0.2) / FS;
  for (int i = 0; i < 60; i++) m->value[i] = ramp(m->time[i]);
  double ft[3] = {0.1, 0.2, 0.3};
  body_motion_frames f;
  hexi_error err;
  hexi_error_clear(&err);
  assert_int_equal(body_motion_frames_make(m, ft, 3, BODY_MOTION_LOWPASS_HZ, &f, &err), HEXI_OK);
  assert_int_equal(f.resampled, 1);
  for (int i = 0; i < 3; i++) {
    assert_true(fabs(f.q[i] - ramp(ft[i])) < 1e-9);
    assert_true(fabs(f.qd[i] - RAMP_SLOPE) < 1e-7);
  }
  body_motion_frames_free(&f);
  double outside[2] = {0.1, 0.7};
  assert_int_equal(body_motion_frames_make(m, outside, 2, BODY_MOTION_LOWPASS_HZ, &f, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "outside"));
  hexi_error_clear(&err);
  assert_int_equal(body_motion_frames_make(m, ft, 3, 60.0, &f, &err), HEXI_EINPUT);
  assert_non_null(strstr(err.msg, "Nyquist"));
  hexi_error_clear(&err);
  assert_int_equal(body_motion_frames_make(m, ft, 3, -1.0, &f, &err), HEXI_EINPUT);
  cadin_motion_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_filter_gain),
      cmocka_unit_test(test_sine_derivatives),
      cmocka_unit_test(test_step_constant_ramp),
      cmocka_unit_test(test_nonuniform_and_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
