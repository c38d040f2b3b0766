// quat_from_euler_fast over many angle triples, four at a time with AVX2 where the CPU has it (chosen at run
// time): bit for bit the scalar function's results (the same operations in the same order, no fused
// multiply-adds), for the fitted conversion's per-sample loops.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "rotkit/conventions.hpp"
#include "rotkit/math/euler.hpp"

namespace rotkit::math {

// quat_from_euler_fast(vec3(ex[i], ey[i], ez[i]), o) for i < n into wxyz[4 i .. 4 i + 3] as w, x, y, z.
void quats_from_euler_fast(const double* ex, const double* ey, const double* ez, std::size_t n, EulerOrder o,
                           double* wxyz);

// The unit quaternions of n quaternion channel samples (w[i], x[i], y[i], z[i]) into wxyz[4 i ..], each
// component divided by the norm (as anim's rotation_of): four lanes at a time with AVX2, bit for bit.
void quats_normalized(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                      double* wxyz);

// 4 atan2(sqrt(d2), sqrt(s2)) for d2, s2 >= 0: where d2 < 1e-6 s2 (angles under ~0.2 degrees: the usual check
// sample) by atan's series to x^5 in x = sqrt(d2 / s2), whose remainder (under x^7 / 7) is below 2^-60 of the
// result; else std::atan2.
inline double quarter_angle_times_4(double d2, double s2) {
  if (d2 < 1e-6 * s2) {
    const double x2 = d2 / s2, x = std::sqrt(x2);
    return 4.0 * x * (1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0)));
  }
  return 4.0 * std::atan2(std::sqrt(d2), std::sqrt(s2));
}

// The angle between the unit quaternion p and the rotation r (w, x, y, z), r taken on p's hemisphere: the
// check's per-sample angle (check_angles, and the axis-angle check of anim's hermite_angles).
inline double angle_to(const quat& p, const double* r) {
  double w = r[0], x = r[1], y = r[2], z = r[3];
  if (p.w * w + p.x * x + p.y * y + p.z * z < 0.0) w = -w, x = -x, y = -y, z = -z;
  const double dw = p.w - w, dx = p.x - x, dy = p.y - y, dz = p.z - z;
  const double sw = p.w + w, sx = p.x + x, sy = p.y + y, sz = p.z + z;
  return quarter_angle_times_4(dw * dw + dx * dx + dy * dy + dz * dz, sw * sw + sx * sx + sy * sy + sz * sz);
}

// The check of a fitted conversion on n samples: angles[i], the angle between delta * q_i and the unit
// quaternion original[4 i .. 4 i + 3] (w, x, y, z), where q_i is the rotation of the channel samples
// c[0][i], c[1][i], ...: Euler angles in order o (quaternion false), or quaternion channels w, x, y, z,
// normalized (quaternion true). Returns the first i whose quaternion channels are zero (its angle 0), else
// n. Four lanes at a time with AVX2 where the CPU has it: bit for bit the scalar loop's angles.
std::size_t check_angles(bool quaternion, EulerOrder o, const double* const* c, std::size_t n, const quat& delta,
                         const double* original, double* angles);

// The parameter t in [0, 1] where a Bezier segment's x(t) = x, for the segment's (corrected) frames x1
// (its key), x2, x3 (the handles), x4 (the next key): x(t) is monotonic after Blender's handle correction but
// may be flat at the root (handles meeting the other key), so: Newton steps kept inside a shrinking bracket,
// bisection when Newton is slow, and a stop on the step size rather than on |x(t) - x|. x(t) - x and x'(t) by
// Horner's rule on the cubic's coefficients. Depends on the frames alone.
inline double bezier_parameter(double x1, double x2, double x3, double x4, double x) {
  const double len = x4 - x1;
  const double c0 = x1 - x, c1 = 3.0 * (x2 - x1), c2 = 3.0 * (x1 - 2.0 * x2 + x3), c3 = x4 - x1 + 3.0 * (x2 - x3);
  double lo = 0.0, hi = 1.0, t = len > 0.0 ? std::clamp((x - x1) / len, 0.0, 1.0) : 0.0;
  for (int it = 0; it < 100; ++it) {
    const double f = ((c3 * t + c2) * t + c1) * t + c0;
    if (f == 0.0) break;
    if (f < 0.0) lo = t; else hi = t;
    const double d = (3.0 * c3 * t + 2.0 * c2) * t + c1;
    double next = d > 0.0 ? t - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi) || std::abs(next - t) > 0.25 * (hi - lo)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - t);
    t = next;
    if (step < 1e-15 || hi - lo < 1e-15) break;
  }
  return t;
}

// bezier_parameter(x1[i], x2[i], x3[i], x4[i], x[i]) for i < n into t[i]: four lanes at a time with AVX2
// where the CPU has it, bit for bit the scalar function's (the lanes iterate until all four stop).
void bezier_parameters(const double* x1, const double* x2, const double* x3, const double* x4, const double* x,
                       std::size_t n, double* t);

namespace detail {
void bezier_parameters_scalar(const double* x1, const double* x2, const double* x3, const double* x4,
                              const double* x, std::size_t n, double* t);
void bezier_parameters_avx2(const double* x1, const double* x2, const double* x3, const double* x4,
                            const double* x, std::size_t n, double* t);
std::size_t check_angles_scalar(bool quaternion, EulerOrder o, const double* const* c, std::size_t n,
                                const quat& delta, const double* original, double* angles);
std::size_t check_angles_avx2(bool quaternion, EulerOrder o, const double* const* c, std::size_t n,
                              const quat& delta, const double* original, double* angles);
void quats_normalized_scalar(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                             double* wxyz);
void quats_normalized_avx2(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                           double* wxyz);
// The two paths, for the tests: the scalar loop, and the AVX2 one (only where cpu_has_avx2()).
void quats_from_euler_fast_scalar(const double* ex, const double* ey, const double* ez, std::size_t n,
                                  EulerOrder o, double* wxyz);
void quats_from_euler_fast_avx2(const double* ex, const double* ey, const double* ez, std::size_t n,
                                EulerOrder o, double* wxyz);
// AVX2 with the OS saving the YMM registers (CPUID and XGETBV), unless ROTKIT_TRIG_ISA=sse2.
bool cpu_has_avx2();
}  // namespace detail

}  // namespace rotkit::math
