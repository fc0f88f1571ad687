/* Zero-lag low-pass filtering, differentiation and resampling of motions.
 * Written by hand: the Debian numeric libraries we use (LAPACK, GSL is not in
 * the dependency list) have no IIR filter design or filtfilt, and the whole
 * thing is two biquads and a few loops. Matches scipy.signal.sosfiltfilt with
 * butter(4, fc, fs=fs, output='sos'), padtype='odd', except for a longer pad
 * (docs/motions.md). */
#include "body/body_internal.h"

#include <stdlib.h>
#include <string.h>

#define NSECTION (BODY_MOTION_FILTER_ORDER / 2)
/* Shortest odd-reflection pad, samples (scipy's default for a 4th-order sos). */
#define PAD_MIN 15
/* Pad length in time constants of the slowest pole of the filter, so the start-up
 * transient has decayed by e^-8 (3e-4) before the real samples begin. */
#define PAD_TIME_CONSTANTS 8.0
/* Frame times may lie this fraction of a sample step outside the motion (round-off). */
#define FRAME_TIME_SLACK 1e-9

typedef struct biquad {
  double b0, b1, b2, a1, a2; /* normalised by a0 */
} biquad;

/* Butterworth low-pass sections by the bilinear transform, pre-warped so the
 * digital filter has |H| = 1/sqrt(2) exactly at the cut-off. */
static void design(double sample_hz, double cutoff_hz, biquad *sec) {
  double w = tan(HEXI_PI * cutoff_hz / sample_hz);
  for (int k = 0; k < NSECTION; k++) {
    double two_zeta = 2.0 * sin(HEXI_PI * (2 * k + 1) / (2.0 * BODY_MOTION_FILTER_ORDER));
    double a0 = 1.0 + two_zeta * w + w * w;
    sec[k].b0 = w * w / a0;
    sec[k].b1 = 2.0 * w * w / a0;
    sec[k].b2 = w * w / a0;
    sec[k].a1 = (2.0 * w * w - 2.0) / a0;
    sec[k].a2 = (1.0 - two_zeta * w + w * w) / a0;
  }
}

/* One pass over x (n, in place) through the cascade, direct form II transposed,
 * with the state each section has after a long run of constant input x[0]. */
static void pass(const biquad *sec, double *x, size_t n) {
  double z1[NSECTION], z2[NSECTION], u = x[0];
  for (int k = 0; k < NSECTION; k++) {
    const biquad *s = &sec[k];
    double y = u * (s->b0 + s->b1 + s->b2) / (1.0 + s->a1 + s->a2);
    z2[k] = s->b2 * u - s->a2 * y;
    z1[k] = s->b1 * u - s->a1 * y + z2[k];
    u = y;
  }
  for (size_t i = 0; i < n; i++) {
    double v = x[i];
    for (int k = 0; k < NSECTION; k++) {
      const biquad *s = &sec[k];
      double y = s->b0 * v + z1[k];
      z1[k] = s->b1 * v - s->a1 * y + z2[k];
      z2[k] = s->b2 * v - s->a2 * y;
      v = y;
    }
    x[i] = v;
  }
}

static void reverse(double *x, size_t n) {
  for (size_t i = 0, j = n - 1; i < j; i++, j--) {
    double t = x[i];
    x[i] = x[j];
    x[j] = t;
  }
}

hexi_status body_lowpass_filtfilt(const double *x, int n, double sample_hz, double cutoff_hz, double *y,
                                   hexi_error *err) {
  if (n < 1 || !(sample_hz > 0)) return hexi_fail(err, HEXI_EINPUT, "low-pass: no samples or sampling rate %g Hz", sample_hz);
  if (!(cutoff_hz > 0) || !(cutoff_hz < 0.5 * sample_hz))
    return hexi_fail(err, HEXI_EINPUT,
                     "low-pass cut-off %g Hz must be positive and below the Nyquist frequency %g Hz of data sampled at %g Hz",
                     cutoff_hz, 0.5 * sample_hz, sample_hz);
  biquad sec[NSECTION];
  design(sample_hz, cutoff_hz, sec);
  /* Slowest pole: the section with the smallest damping, sin(pi/(2N)). */
  double tau = sample_hz / (2.0 * HEXI_PI * cutoff_hz * sin(HEXI_PI / (2.0 * BODY_MOTION_FILTER_ORDER)));
  int pad = (int)ceil(PAD_TIME_CONSTANTS * tau);
  if (pad < PAD_MIN) pad = PAD_MIN;
  if (pad > n - 1) pad = n - 1;
  size_t next = (size_t)n + 2 * (size_t)pad;
  double *e = malloc(next * sizeof *e);
  if (!e) return hexi_fail(err, HEXI_ECOMPUTE, "low-pass: out of memory for %d samples", n);
  /* Remove the line through the end samples (added back below): the detrended
   * signal is 0 at both ends, so a ramp passes unchanged to the very ends. Then
   * odd reflection about each end keeps value and slope continuous. */
  double x0 = x[0], slope = n > 1 ? (x[n - 1] - x[0]) / (n - 1) : 0.0;
  for (int i = 0; i < n; i++) e[pad + i] = x[i] - (x0 + slope * i);
  for (int i = 0; i < pad; i++) {
    e[i] = -e[2 * pad - i];
    e[(size_t)pad + n + i] = -e[(size_t)pad + n - 2 - i];
  }
  pass(sec, e, next);
  reverse(e, next);
  pass(sec, e, next);
  reverse(e, next);
  for (int i = 0; i < n; i++) y[i] = e[pad + i] + x0 + slope * i;
  free(e);
  return HEXI_OK;
}

void body_motion_frames_free(body_motion_frames *f) {
  if (!f) return;
  free(f->time);
  free(f->q);
  free(f->qd);
  free(f->qdd);
  memset(f, 0, sizeof *f);
}

/* Derivatives of one uniformly sampled column: second-order central differences
 * inside, second-order one-sided at the ends (fewer points when n < 4). */
static void differentiate(const double *q, int n, double h, double *qd, double *qdd) {
  if (n == 2) {
    qd[0] = qd[1] = (q[1] - q[0]) / h;
    qdd[0] = qdd[1] = 0.0;
    return;
  }
  for (int i = 1; i < n - 1; i++) {
    qd[i] = (q[i + 1] - q[i - 1]) / (2.0 * h);
    qdd[i] = (q[i + 1] - 2.0 * q[i] + q[i - 1]) / (h * h);
  }
  qd[0] = (-3.0 * q[0] + 4.0 * q[1] - q[2]) / (2.0 * h);
  qd[n - 1] = (3.0 * q[n - 1] - 4.0 * q[n - 2] + q[n - 3]) / (2.0 * h);
  if (n == 3) {
    qdd[0] = qdd[2] = qdd[1];
    return;
  }
  qdd[0] = (2.0 * q[0] - 5.0 * q[1] + 4.0 * q[2] - q[3]) / (h * h);
  qdd[n - 1] = (2.0 * q[n - 1] - 5.0 * q[n - 2] + 4.0 * q[n - 3] - q[n - 4]) / (h * h);
}

/* Cubic Hermite on [0, 1] at s between values y0, y1 with slopes d0, d1 per step h. */
static double hermite(double s, double h, double y0, double y1, double d0, double d1) {
  double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * h * d1;
}

hexi_status body_motion_frames_make(const cadin_motion *m, const double *frame_time, int nframe, double lowpass_hz,
                                     body_motion_frames *out, hexi_error *err) {
  memset(out, 0, sizeof *out);
  if (m->nrow < 2) return hexi_fail(err, HEXI_EINPUT, "%s: %d rows; a motion needs at least 2", m->source, m->nrow);
  int n = m->nrow, nc = m->ncol;
  double t0 = m->time[0], t1 = m->time[n - 1], h = (t1 - t0) / (n - 1);
  if (lowpass_hz < 0)
    return hexi_fail(err, HEXI_EINPUT, "%s: low-pass cut-off %g Hz is negative; give a cut-off in Hz, or 0 for no filtering",
                     m->source, lowpass_hz);
  if (lowpass_hz > 0 && !(lowpass_hz < 0.5 / h))
    return hexi_fail(err, HEXI_EINPUT,
                     "%s: low-pass cut-off %g Hz is not below the Nyquist frequency %g Hz of this motion (sampled at %g Hz); give a lower cut-off",
                     m->source, lowpass_hz, 0.5 / h, 1.0 / h);
  if (nframe < 1) return hexi_fail(err, HEXI_EINPUT, "%s: no analysis frames asked for", m->source);
  for (int f = 0; f < nframe; f++) {
    double slack = FRAME_TIME_SLACK * h;
    if (frame_time[f] < t0 - slack || frame_time[f] > t1 + slack || (f && !(frame_time[f] > frame_time[f - 1])))
      return hexi_fail(err, HEXI_EINPUT,
                       "%s: analysis frame %d at %g s is outside the motion (%g to %g s) or not after the previous frame",
                       m->source, f, frame_time[f], t0, t1);
  }
  int uniform = 1;
  for (int i = 1; i < n && uniform; i++)
    if (fabs(m->time[i] - m->time[i - 1] - h) > BODY_MOTION_UNIFORM_RTOL * h) uniform = 0;
  size_t nq = (size_t)n * 3;
  double *work = malloc(nq * sizeof *work);
  out->time = malloc((size_t)nframe * sizeof *out->time);
  out->q = malloc((size_t)nframe * (nc ? nc : 1) * sizeof *out->q);
  out->qd = malloc((size_t)nframe * (nc ? nc : 1) * sizeof *out->qd);
  out->qdd = malloc((size_t)nframe * (nc ? nc : 1) * sizeof *out->qdd);
  hexi_status st = HEXI_OK;
  if (!work || !out->time || !out->q || !out->qd || !out->qdd) {
    st = hexi_fail(err, HEXI_ECOMPUTE, "%s: out of memory for %d frames", m->source, nframe);
    goto done;
  }
  out->nframe = nframe;
  out->ncol = nc;
  out->lowpass_hz = lowpass_hz;
  out->sample_hz = 1.0 / h;
  out->resampled = !uniform;
  if (!uniform) hexi_note("%s: time steps are not uniform; resampled linearly at %g Hz before filtering", m->source, 1.0 / h);
  memcpy(out->time, frame_time, (size_t)nframe * sizeof *frame_time);
  double *q = work, *qd = work + n, *qdd = work + 2 * n;
  for (int c = 0; c < nc; c++) {
    for (int i = 0, j = 0; i < n; i++) {
      if (uniform) {
        q[i] = m->value[(size_t)i * nc + c];
        continue;
      }
      double t = t0 + i * h;
      while (j < n - 2 && m->time[j + 1] <= t) j++;
      double s = (t - m->time[j]) / (m->time[j + 1] - m->time[j]);
      q[i] = (1 - s) * m->value[(size_t)j * nc + c] + s * m->value[(size_t)(j + 1) * nc + c];
    }
    if (lowpass_hz > 0 && (st = body_lowpass_filtfilt(q, n, 1.0 / h, lowpass_hz, q, err))) goto done;
    differentiate(q, n, h, qd, qdd);
    for (int f = 0; f < nframe; f++) {
      double u = (frame_time[f] - t0) / h;
      int i = (int)floor(u);
      if (i < 0) i = 0;
      if (i > n - 2) i = n - 2;
      double s = u - i;
      if (s < 0) s = 0;
      if (s > 1) s = 1;
      size_t k = (size_t)f * nc + c;
      out->q[k] = hermite(s, h, q[i], q[i + 1], qd[i], qd[i + 1]);
      out->qd[k] = hermite(s, h, qd[i], qd[i + 1], qdd[i], qdd[i + 1]);
      out->qdd[k] = (1 - s) * qdd[i] + s * qdd[i + 1];
    }
  }
done:
  free(work);
  if (st) body_motion_frames_free(out);
  return st;
}
