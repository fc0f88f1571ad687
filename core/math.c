/* Rotations, interpolation: the small dense math every module needs (core.h). */
#include "core/core.h"

void hexi_m3_from_rpy(const double rpy[3], double R[9]) {
  double cr = cos(rpy[0]), sr = sin(rpy[0]), cp = cos(rpy[1]), sp = sin(rpy[1]), cy = cos(rpy[2]), sy = sin(rpy[2]);
  R[0] = cy * cp; R[1] = cy * sp * sr - sy * cr; R[2] = cy * sp * cr + sy * sr;
  R[3] = sy * cp; R[4] = sy * sp * sr + cy * cr; R[5] = sy * sp * cr - cy * sr;
  R[6] = -sp;     R[7] = cp * sr;                R[8] = cp * cr;
}

void hexi_m3_from_euler_xyz(const double a[3], double R[9]) {
  double cx = cos(a[0]), sx = sin(a[0]), cy = cos(a[1]), sy = sin(a[1]), cz = cos(a[2]), sz = sin(a[2]);
  R[0] = cy * cz;                R[1] = -cy * sz;               R[2] = sy;
  R[3] = cx * sz + sx * sy * cz; R[4] = cx * cz - sx * sy * sz; R[5] = -sx * cy;
  R[6] = sx * sz - cx * sy * cz; R[7] = sx * cz + cx * sy * sz; R[8] = cx * cy;
}

/* Below this cos(a1) the X and Z rotations are not told apart (gimbal lock). */
#define EULER_GIMBAL_LOCK 1e-12

void hexi_m3_to_euler_xyz(const double R[9], double a[3]) {
  double cy = sqrt(R[0] * R[0] + R[1] * R[1]);
  a[1] = atan2(R[2], cy);
  if (cy > EULER_GIMBAL_LOCK) {
    a[0] = atan2(-R[5], R[8]);
    a[2] = atan2(-R[1], R[0]);
  } else {
    a[0] = 0.0;
    a[2] = atan2(R[3], R[4]);
  }
}

void hexi_m3_from_axis_angle(const double u[3], double angle, double R[9]) {
  double c = cos(angle), s = sin(angle), t = 1.0 - c;
  R[0] = t * u[0] * u[0] + c;        R[1] = t * u[0] * u[1] - s * u[2]; R[2] = t * u[0] * u[2] + s * u[1];
  R[3] = t * u[0] * u[1] + s * u[2]; R[4] = t * u[1] * u[1] + c;        R[5] = t * u[1] * u[2] - s * u[0];
  R[6] = t * u[0] * u[2] - s * u[1]; R[7] = t * u[1] * u[2] + s * u[0]; R[8] = t * u[2] * u[2] + c;
}

double hexi_interp_linear(int n, const double *x, const double *y, size_t stride, double t) {
  if (t <= x[0]) return y[0];
  if (t >= x[n - 1]) return y[(size_t)(n - 1) * stride];
  int lo = 0, hi = n - 1; /* x[lo] <= t < x[hi] */
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (x[mid] <= t) lo = mid;
    else hi = mid;
  }
  double w = (t - x[lo]) / (x[hi] - x[lo]);
  return (1.0 - w) * y[(size_t)lo * stride] + w * y[(size_t)hi * stride];
}
