// sin and cos together, and Euler angles to a quaternion with them, for the long per-sample loops of the
// fitted conversion (several sines a sample at 8 samples a frame): within 2 ulp of std::sin / std::cos
// (tests/native/test_fast_trig.cpp), about half the time of glibc's sincos.
#pragma once

#include <cmath>

#include "rotkit/conventions.hpp"
#include "rotkit/math/euler.hpp"

namespace rotkit::math {

// sin(x) and cos(x): x = k pi/2 + r with |r| <= pi/4 (pi/2 in three parts, Cody and Waite: exact products
// for |k| < 2^20), then Taylor series in r to r^17 and r^18 (remainders under 1e-19); |x| > 1e5 or not
// finite: ::sincos.
inline void fast_sincos(double x, double* s, double* c) {
  if (!(std::abs(x) <= 1e5)) {
    ::sincos(x, s, c);
    return;
  }
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double p1 = 1.57079632673412561417e+00, p2 = 6.07710050630396597660e-11,
                   p3 = 2.02226624879595063154e-21;
  const double k = std::nearbyint(x * two_over_pi);
  const double r = ((x - k * p1) - k * p2) - k * p3;
  const double z = r * r;
  const double sr =
      r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (-1.0 / 39916800 +
          z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0))))))));
  const double cr =
      1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 +
          z * (1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0 +
          z * (-1.0 / 6402373705728000.0)))))))));
  switch (static_cast<long long>(k) & 3) {
    case 0: *s = sr, *c = cr; break;
    case 1: *s = cr, *c = -sr; break;
    case 2: *s = -sr, *c = -cr; break;
    default: *s = -cr, *c = sr; break;
  }
}

// quat_from_euler with fast_sincos (the same product R = A_k A_j A_i of the axes' quaternions).
inline quat quat_from_euler_fast(const vec3& e, EulerOrder o) {
  static const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int* a = axes[static_cast<int>(o)];
  quat q[3];
  for (int n = 0; n < 3; ++n) {
    double sn, cs;
    fast_sincos(0.5 * e[a[n]], &sn, &cs);
    q[n] = quat(cs, 0.0, 0.0, 0.0);
    q[n][a[n]] = sn;  // glm::dquat operator[] indexes x, y, z, w
  }
  return q[2] * q[1] * q[0];
}

}  // namespace rotkit::math
