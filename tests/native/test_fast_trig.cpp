#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotkit/math/euler.hpp"
#include "rotkit/math/fast_trig.hpp"
#include "rotkit/math/fast_trig_many.hpp"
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

}  // namespace
}  // namespace rotkit::math
