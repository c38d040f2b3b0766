// The run-time choice of quats_from_euler_fast's path (fast_trig_many.hpp), and its scalar loop. Compiled
// for the x86-64 baseline; only fast_trig_many_avx2.cpp is built with -mavx2.
#include "rotkit/math/fast_trig_many.hpp"

#include <cstdlib>
#include <cstring>

#include "rotkit/math/fast_trig.hpp"
#include "rotkit/math/quat.hpp"

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace rotkit::math {
namespace detail {

bool cpu_has_avx2() {
  static const bool has = [] {
    const char* cap = std::getenv("ROTKIT_TRIG_ISA");
    if (cap && std::strcmp(cap, "sse2") == 0) return false;
#if defined(__x86_64__)
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
    const bool osxsave = c & (1u << 27), avx = c & (1u << 28);
    if (!osxsave || !avx) return false;
    unsigned xcr0 = 0, xcr0_hi = 0;
    __asm__("xgetbv" : "=a"(xcr0), "=d"(xcr0_hi) : "c"(0));
    if ((xcr0 & 0x6u) != 0x6u || !__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;  // XMM, YMM state
    return (b & (1u << 5)) != 0;
#else
    return false;
#endif
  }();
  return has;
}

void quats_from_euler_fast_scalar(const double* ex, const double* ey, const double* ez, std::size_t n,
                                  EulerOrder o, double* wxyz) {
  for (std::size_t i = 0; i < n; ++i) {
    const quat q = quat_from_euler_fast(vec3(ex[i], ey[i], ez[i]), o);
    wxyz[4 * i] = q.w, wxyz[4 * i + 1] = q.x, wxyz[4 * i + 2] = q.y, wxyz[4 * i + 3] = q.z;
  }
}

void bezier_parameters_scalar(const double* x1, const double* x2, const double* x3, const double* x4,
                              const double* x, std::size_t n, double* t) {
  for (std::size_t i = 0; i < n; ++i) t[i] = bezier_parameter(x1[i], x2[i], x3[i], x4[i], x[i]);
}

void quats_normalized_scalar(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                             double* wxyz) {
  for (std::size_t i = 0; i < n; ++i) {
    const double nn = std::sqrt(w[i] * w[i] + x[i] * x[i] + y[i] * y[i] + z[i] * z[i]);
    wxyz[4 * i] = w[i] / nn, wxyz[4 * i + 1] = x[i] / nn, wxyz[4 * i + 2] = y[i] / nn, wxyz[4 * i + 3] = z[i] / nn;
  }
}

std::size_t check_angles_scalar(bool quaternion, EulerOrder o, const double* const* c, std::size_t n,
                                const quat& delta, const double* original, double* angles) {
  std::size_t zero = n;
  for (std::size_t i = 0; i < n; ++i) {
    quat q;
    if (quaternion) {
      const double v0 = c[0][i], v1 = c[1][i], v2 = c[2][i], v3 = c[3][i];
      const double nn = std::sqrt(v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3);
      if (!(nn > 0.0)) {
        if (zero == n) zero = i;
        angles[i] = 0.0;
        continue;
      }
      const double inv = 1.0 / nn;  // one division (the check needs no last-bit quotients)
      q = quat(v0 * inv, v1 * inv, v2 * inv, v3 * inv);
    } else {
      q = quat_from_euler_fast(vec3(c[0][i], c[1][i], c[2][i]), o);
    }
    angles[i] = angle_to(quat_mul(delta, q), original + 4 * i);
  }
  return zero;
}

#if !defined(__x86_64__)
void quats_normalized_avx2(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                           double* wxyz) {
  quats_normalized_scalar(w, x, y, z, n, wxyz);
}

std::size_t check_angles_avx2(bool quaternion, EulerOrder o, const double* const* c, std::size_t n,
                              const quat& delta, const double* original, double* angles) {
  return check_angles_scalar(quaternion, o, c, n, delta, original, angles);
}

void quats_from_euler_fast_avx2(const double* ex, const double* ey, const double* ez, std::size_t n,
                                EulerOrder o, double* wxyz) {
  quats_from_euler_fast_scalar(ex, ey, ez, n, o, wxyz);
}
#endif

}  // namespace detail

void quats_from_euler_fast(const double* ex, const double* ey, const double* ez, std::size_t n, EulerOrder o,
                           double* wxyz) {
  if (n >= 4 && detail::cpu_has_avx2())
    detail::quats_from_euler_fast_avx2(ex, ey, ez, n, o, wxyz);
  else
    detail::quats_from_euler_fast_scalar(ex, ey, ez, n, o, wxyz);
}

void bezier_parameters(const double* x1, const double* x2, const double* x3, const double* x4, const double* x,
                       std::size_t n, double* t) {
  if (n >= 4 && detail::cpu_has_avx2())
    detail::bezier_parameters_avx2(x1, x2, x3, x4, x, n, t);
  else
    detail::bezier_parameters_scalar(x1, x2, x3, x4, x, n, t);
}

void quats_normalized(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                      double* wxyz) {
  if (n >= 4 && detail::cpu_has_avx2())
    detail::quats_normalized_avx2(w, x, y, z, n, wxyz);
  else
    detail::quats_normalized_scalar(w, x, y, z, n, wxyz);
}

std::size_t check_angles(bool quaternion, EulerOrder o, const double* const* c, std::size_t n, const quat& delta,
                         const double* original, double* angles) {
  return n >= 4 && detail::cpu_has_avx2() ? detail::check_angles_avx2(quaternion, o, c, n, delta, original, angles)
                                          : detail::check_angles_scalar(quaternion, o, c, n, delta, original, angles);
}

}  // namespace rotkit::math
