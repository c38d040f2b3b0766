#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotkit/math/euler.hpp"
#include "rotkit/math/fast_trig.hpp"
#include "rotkit/math/fast_trig_many.hpp"
#include "rotkit/math/quat.hpp"
#include <cstring>
#include <vector>

namespace rotkit::math {
namespace {

// Within 2 ulp of 1 (the scale of sin and cos) of glibc's, from tiny angles to 1e5 rad, at the quadrant
// edges, and beyond (where it is glibc's own).
TEST(FastTrig, SincosIsLibmsToTwoUlp) {
  std::mt19937_64 rng(3);
  const double ulp = std::ldexp(1.0, -52);
  double worst = 0.0;
  auto check = [&](double x) {
    double s, c;
    fast_sincos(x, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    ASSERT_LE(std::abs(s - std::sin(x)), 2 * ulp) << x;
    ASSERT_LE(std::abs(c - std::cos(x)), 2 * ulp) << x;
  };
  for (double scale : {1e-6, 1.0, 10.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> u(-scale, scale);
    for (int i = 0; i < 200000; ++i) check(u(rng));
  }
  const double half_pi = 1.57079632679489661923;
  for (int k = -2000; k <= 2000; ++k)
    for (double d : {-1e-9, 0.0, 1e-9, 0.785398, -0.785398}) check(k * half_pi + d);
  for (double x : {0.0, -0.0, 2e5, -3e7, 1e300}) check(x);
  EXPECT_GT(worst, 0.0);  // not libm itself: the series and the reduction are this file's
  double s, c;
  fast_sincos(std::nan(""), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(FastTrig, EulerQuaternionIsQuatFromEulerInEveryOrder) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int o = 0; o < 6; ++o) {
    const EulerOrder order = static_cast<EulerOrder>(o);
    for (int i = 0; i < 20000; ++i) {
      const vec3 e(u(rng), u(rng), u(rng));
      const quat a = quat_from_euler_fast(e, order), b = quat_from_euler(e, order);
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(a[c], b[c], 1e-15) << o;
    }
  }
}

// The many-at-once paths give quat_from_euler_fast's values bit for bit (signed zeros too), in every order,
// with angles in range, at quadrant edges, zeros, out of range (1e6: libm's sincos in that lane) and NaN,
// and tails of 1-3 after the lanes. The AVX2 path runs where this CPU has it, else it is reported skipped.
TEST(FastTrig, ManyAtOnceAreTheScalarsBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  const std::size_t n = 4099;
  std::vector<double> e[3];
  for (auto& a : e) {
    a.resize(n);
    for (auto& x : a) x = u(rng);
  }
  const double half_pi = 1.57079632679489661923;
  for (std::size_t i = 0; i < 64; ++i) e[i % 3][i] = static_cast<double>(i) * half_pi;  // quadrant edges
  e[0][70] = 0.0, e[1][71] = -0.0, e[2][72] = 1e6, e[0][73] = std::nan(""), e[1][80] = -3e5;
  auto bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  auto agree = [&](void (*f)(const double*, const double*, const double*, std::size_t, EulerOrder, double*),
                   const char* name) {
    for (int o = 0; o < 6; ++o) {
      const EulerOrder order = static_cast<EulerOrder>(o);
      std::vector<double> out(4 * n, 7.0);
      f(e[0].data(), e[1].data(), e[2].data(), n, order, out.data());
      for (std::size_t i = 0; i < n; ++i) {
        const quat q = quat_from_euler_fast(vec3(e[0][i], e[1][i], e[2][i]), order);
        const double want[4] = {q.w, q.x, q.y, q.z};
        for (int c = 0; c < 4; ++c) {
          if (std::isnan(want[c])) {
            ASSERT_TRUE(std::isnan(out[4 * i + c])) << name << " order " << o << " sample " << i;
          } else {
            ASSERT_TRUE(bits(out[4 * i + c], want[c]))
                << name << " order " << o << " sample " << i << ": " << out[4 * i + c] << " vs " << want[c];
          }
        }
      }
    }
  };
  agree(detail::quats_from_euler_fast_scalar, "scalar");
  agree(quats_from_euler_fast, "dispatched");
  if (!detail::cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: its lanes were not run";
  agree(detail::quats_from_euler_fast_avx2, "avx2");
}

// quats_normalized: unit quaternions (as quat_normalize, to rounding), the lanes bit for bit the scalar loop's,
// tails included.
TEST(FastTrig, NormalizedQuaternionLanesAreTheScalars) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  const std::size_t n = 1030;
  std::vector<double> c[4];
  for (auto& a : c) {
    a.resize(n);
    for (auto& x : a) x = u(rng);
  }
  std::vector<double> scalar(4 * n), avx2(4 * n, 7.0);
  detail::quats_normalized_scalar(c[0].data(), c[1].data(), c[2].data(), c[3].data(), n, scalar.data());
  for (std::size_t i = 0; i < n; ++i) {
    const quat q = quat_normalize(quat(c[0][i], c[1][i], c[2][i], c[3][i]));
    const double want[4] = {q.w, q.x, q.y, q.z};
    for (int k = 0; k < 4; ++k) ASSERT_NEAR(scalar[4 * i + k], want[k], 1e-15) << i;
  }
  if (!detail::cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: quats_normalized's lanes were not run";
  detail::quats_normalized_avx2(c[0].data(), c[1].data(), c[2].data(), c[3].data(), n, avx2.data());
  for (std::size_t i = 0; i < 4 * n; ++i) ASSERT_EQ(std::memcmp(&avx2[i], &scalar[i], sizeof(double)), 0) << i;
}

// bezier_parameters: x(t) = x at the returned t (the cubic evaluated here in its Bernstein form), and the
// AVX2 lanes bit for bit the scalar solve's: handles at thirds (x linear in t), long handles meeting the other
// key (a flat root), random monotonic handles, a zero-length segment, x outside the segment, NaN, tails.
TEST(FastTrig, BezierParameterLanesAreTheScalarsAndSolveTheCubic) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x1, x2, x3, x4, x;
  auto add = [&](double a, double b, double c, double d, double at) {
    x1.push_back(a), x2.push_back(b), x3.push_back(c), x4.push_back(d), x.push_back(at);
  };
  for (int i = 0; i < 2000; ++i) {
    const double a = 100.0 * (u(rng) - 0.5), len = i % 7 == 0 ? 1.0 : 0.01 + 20.0 * u(rng);
    const double d = a + len, at = a + len * u(rng);
    switch (i % 4) {
      case 0: add(a, a + len / 3.0, d - len / 3.0, d, at); break;  // thirds
      case 1: add(a, d, a, d, at); break;                          // each handle reaching the other key
      case 2: add(a, a + len * u(rng), a + len * u(rng), d, at); break;
      default: add(a, a, d, d, i % 8 == 3 ? a : d); break;          // flat at both ends, x at an end
    }
  }
  add(3.0, 3.0, 3.0, 3.0, 3.0);                                 // no length
  add(0.0, 0.3, 0.7, 1.0, -0.5), add(0.0, 0.3, 0.7, 1.0, 1.5);  // outside
  add(0.0, 0.3, 0.7, 1.0, std::nan(""));
  add(0.0, 0.3, 0.7, 1.0, 0.25);  // a tail of 1 (n % 4 == 1 here)
  const std::size_t n = x.size();
  ASSERT_EQ(n % 4, 1u);
  std::vector<double> scalar(n), avx2(n, 7.0);
  detail::bezier_parameters_scalar(x1.data(), x2.data(), x3.data(), x4.data(), x.data(), n, scalar.data());
  for (std::size_t i = 0; i + 4 < n; ++i) {
    const double t = scalar[i], s = 1.0 - t, len = x4[i] - x1[i];
    ASSERT_TRUE(t >= 0.0 && t <= 1.0) << i;
    const double xt = s * s * s * x1[i] + 3.0 * s * s * t * x2[i] + 3.0 * s * t * t * x3[i] + t * t * t * x4[i];
    ASSERT_NEAR(xt, x[i], 1e-12 * (std::abs(x1[i]) + len)) << i;
  }
  EXPECT_EQ(scalar[n - 5], 0.0);  // no length: t = 0
  // outside: t = 0 before the segment, 1 after it
  EXPECT_EQ(scalar[n - 4], 0.0);
  EXPECT_EQ(scalar[n - 3], 1.0);
  EXPECT_TRUE(std::isnan(scalar[n - 2]));
  if (!detail::cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: bezier_parameters' lanes were not run";
  detail::bezier_parameters_avx2(x1.data(), x2.data(), x3.data(), x4.data(), x.data(), n, avx2.data());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(std::memcmp(&avx2[i], &scalar[i], sizeof(double)), 0) << i;
}

// check_angles: the angle between delta * (the samples' rotation) and the originals, as quat_angle gives it,
// and the AVX2 lanes bit for bit the scalar loop's, for Euler (every order) and quaternion channels: small
// angles (the series), large ones (atan2), originals on the far hemisphere, a zero quaternion (named: the
// first), NaN, Euler angles out of the fast range, tails.
TEST(FastTrig, CheckAnglesAreQuatAngleAndTheLanesTheScalars) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-3.0, 3.0), tiny(-1e-4, 1e-4);
  const std::size_t n = 1027;
  const quat delta = quat_normalize(quat(0.9, 0.1, -0.3, 0.2));
  auto bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (int mode = 0; mode < 7; ++mode) {  // 0-5: the Euler orders, 6: quaternion
    const bool quaternion = mode == 6;
    const EulerOrder order = static_cast<EulerOrder>(quaternion ? 0 : mode);
    std::vector<double> ch[4], original(4 * n);
    for (auto& a : ch) a.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      quat q;
      if (quaternion) {
        q = quat_normalize(quat(u(rng), u(rng), u(rng), u(rng)));
        const double scale = 0.5 + (i % 3);  // channels not of unit length
        ch[0][i] = q.w * scale, ch[1][i] = q.x * scale, ch[2][i] = q.y * scale, ch[3][i] = q.z * scale;
      } else {
        const vec3 e(u(rng), u(rng), u(rng));
        ch[0][i] = e.x, ch[1][i] = e.y, ch[2][i] = e.z;
        q = quat_from_euler(e, order);
      }
      // The original: near (the series) or anywhere (atan2), on either hemisphere.
      const quat off = i % 5 == 0 ? quat_normalize(quat(u(rng), u(rng), u(rng), u(rng)))
                                  : quat_normalize(quat(1.0, tiny(rng), tiny(rng), tiny(rng)));
      quat r = quat_mul(quat_mul(delta, q), off);
      if (i % 2) r = -r;
      original[4 * i] = r.w, original[4 * i + 1] = r.x, original[4 * i + 2] = r.y, original[4 * i + 3] = r.z;
    }
    if (quaternion) {
      for (auto& a : ch) a[101] = 0.0, a[400] = 0.0;  // zero quaternions: 101 is named
      ch[2][500] = std::nan("");
    } else {
      ch[1][77] = 1e6, ch[0][78] = std::nan("");
    }
    const double* rows[4] = {ch[0].data(), ch[1].data(), ch[2].data(), quaternion ? ch[3].data() : nullptr};
    std::vector<double> scalar(n, -1.0), avx2(n, -1.0);
    const std::size_t z = detail::check_angles_scalar(quaternion, order, rows, n, delta, original.data(),
                                                      scalar.data());
    EXPECT_EQ(z, quaternion ? 101u : n) << mode;
    for (std::size_t i = 0; i < n; ++i) {
      if (quaternion && (i == 101 || i == 400)) {
        EXPECT_EQ(scalar[i], 0.0);
        continue;
      }
      if ((quaternion && i == 500) || (!quaternion && i == 78)) continue;  // NaN in, NaN out
      quat q = quaternion ? quat_normalize(quat(ch[0][i], ch[1][i], ch[2][i], ch[3][i]))
                          : quat_from_euler(vec3(ch[0][i], ch[1][i], ch[2][i]), order);
      const quat r(original[4 * i], original[4 * i + 1], original[4 * i + 2], original[4 * i + 3]);
      ASSERT_NEAR(scalar[i], quat_angle(quat_mul(delta, q), r), 1e-9) << "mode " << mode << " sample " << i;
    }
    if (!detail::cpu_has_avx2()) continue;
    EXPECT_EQ(detail::check_angles_avx2(quaternion, order, rows, n, delta, original.data(), avx2.data()), z);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_TRUE(bits(avx2[i], scalar[i]) || (std::isnan(avx2[i]) && std::isnan(scalar[i])))
          << "mode " << mode << " sample " << i << ": " << avx2[i] << " vs " << scalar[i];
  }
  if (!detail::cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: check_angles' lanes were not run";
}

}  // namespace
}  // namespace rotkit::math
