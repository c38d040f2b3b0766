#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotkit/math/euler.hpp"
#include "rotkit/math/fast_trig.hpp"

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

}  // namespace
}  // namespace rotkit::math
