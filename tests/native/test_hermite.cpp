#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rotkit/anim/hermite.hpp"

namespace rotkit::anim {
namespace {

// A cubic in time, x(t) = 0.25 + 0.5 t - 0.125 t^2 + 0.0625 t^3: Hermite segments through its values and
// slopes reproduce it exactly (key values chosen exact in float32).
double cubic(double t) { return 0.25 + 0.5 * t - 0.125 * t * t + 0.0625 * t * t * t; }
double cubic_slope(double t) { return 0.5 - 0.25 * t + 0.1875 * t * t; }

struct Keys {
  std::vector<double> kt, v, l, r;
};

// Euler XYZ channels: x the cubic, y = z = 0, keys at t = 0, 1, 2, 4.
Keys cubic_about_x() {
  Keys k;
  k.kt = {0.0, 1.0, 2.0, 4.0};
  const std::size_t n = k.kt.size();
  k.v.assign(3 * n, 0.0);
  k.l.assign(3 * n, 0.0);
  k.r.assign(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    k.v[i] = cubic(k.kt[i]);
    k.l[i] = k.r[i] = cubic_slope(k.kt[i]);
  }
  return k;
}

HermiteChannels channels(const Keys& k, std::size_t c, ChannelMode mode) {
  HermiteChannels ch;
  ch.key_times = k.kt.data();
  ch.values = k.v.data();
  ch.left = k.l.data();
  ch.right = k.r.data();
  ch.keys = k.kt.size();
  ch.channels = c;
  ch.mode = mode;
  return ch;
}

TEST(HermiteAngles, ACubicAboutOneAxisAgainstItsClosedFormAndAKnownOffset) {
  const Keys k = cubic_about_x();
  const HermiteChannels ch = channels(k, 3, ChannelMode::euler);
  std::vector<double> times, same, offset;
  const double theta = 0.3;  // the original turned further about Z by theta: the angle between is theta
  for (double t = -0.5; t <= 4.5; t += 1.0 / 16) {
    times.push_back(t);
    const double x = cubic(std::clamp(t, 0.0, 4.0));
    const double c = std::cos(0.5 * x), s = std::sin(0.5 * x);
    same.insert(same.end(), {c, s, 0.0, 0.0});
    // Rz(theta) Rx(x): w = cz c, x = cz s, y = sz s, z = sz c.
    const double cz = std::cos(0.5 * theta), sz = std::sin(0.5 * theta);
    offset.insert(offset.end(), {-cz * c, -cz * s, -sz * s, -sz * c});  // the other hemisphere
  }
  std::vector<double> a(times.size()), b(times.size());
  ASSERT_TRUE(hermite_angles(ch, times.data(), times.size(), quat(1, 0, 0, 0), same.data(), a.data()).ok());
  ASSERT_TRUE(hermite_angles(ch, times.data(), times.size(), quat(1, 0, 0, 0), offset.data(), b.data()).ok());
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_NEAR(a[i], 0.0, 1e-12) << times[i];
    EXPECT_NEAR(b[i], theta, 1e-12) << times[i];
  }
  // Times in any order give the same angles.
  std::vector<double> rt(times.rbegin(), times.rend()), rq, c(times.size());
  for (std::size_t i = times.size(); i-- > 0;) rq.insert(rq.end(), offset.begin() + 4 * i, offset.begin() + 4 * i + 4);
  ASSERT_TRUE(hermite_angles(ch, rt.data(), rt.size(), quat(1, 0, 0, 0), rq.data(), c.data()).ok());
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(c[i], b[times.size() - 1 - i]);
}

TEST(HermiteAngles, DeltaOnTheLeftAndAZeroQuaternionNamed) {
  // Quaternion channels holding the identity (unnormalized: 2), a delta of a quarter turn about Y:
  // the angle to the identity is the delta's.
  Keys k;
  k.kt = {0.0, 10.0};
  k.v = {2.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  k.l.assign(8, 0.0);
  k.r.assign(8, 0.0);
  const HermiteChannels ch = channels(k, 4, ChannelMode::quaternion);
  const double t[] = {0.0, 3.3, 10.0};
  const double id[] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  double a[3];
  const quat d(std::cos(M_PI / 4), 0.0, std::sin(M_PI / 4), 0.0);
  ASSERT_TRUE(hermite_angles(ch, t, 3, d, id, a).ok());
  for (double x : a) EXPECT_NEAR(x, M_PI / 2, 1e-12);
  k.v = {1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // through zero halfway
  const HermiteChannels z = channels(k, 4, ChannelMode::quaternion);
  const double mid[] = {5.0};
  const Status st = hermite_angles(z, mid, 1, quat(1, 0, 0, 0), id, a);
  EXPECT_EQ(st.code(), Code::degenerate);
  EXPECT_NE(st.message().find("sample 0"), std::string::npos);
}

}  // namespace
}  // namespace rotkit::anim
