#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rotkit/anim/fitted.hpp"

namespace rotkit::anim {
namespace {

// The grid by its definition: the check samples, every frame +-eps, +-2 eps at kinks, sorted.
std::vector<double> grid_by_definition(const std::vector<double>& every, const std::vector<std::uint8_t>& kinks,
                                       std::size_t n, double eps) {
  std::vector<double> t;
  for (std::size_t i = 0; i + 1 < every.size(); ++i)
    for (std::size_t j = 0; j < n; ++j) t.push_back(every[i] + (every[i + 1] - every[i]) * (double(j) / double(n)));
  t.push_back(every.back());
  for (std::size_t i = 0; i < every.size(); ++i) {
    t.push_back(every[i] - eps);
    t.push_back(every[i] + eps);
    if (kinks[i]) {
      t.push_back(every[i] - 2 * eps);
      t.push_back(every[i] + 2 * eps);
    }
  }
  std::sort(t.begin(), t.end());
  return t;
}

// The grid of the frames every (kinks: one per frame, or empty for kinks everywhere), n check samples a frame.
FitGrid grid_of(const std::vector<double>& every, const std::vector<std::uint8_t>& kinks, std::size_t n = 8) {
  FitGrid g;
  g.every = every.data();
  g.kinks = kinks.empty() ? nullptr : kinks.data();
  g.frames = every.size();
  g.subframes = n;
  return g;
}

struct Fit {
  std::vector<double> values, left, right, original, angles;
};

Fit run(const std::vector<double>& src, const FitGrid& g, const FitSettings& s, Status* st = nullptr) {
  const std::size_t k = s.target.channels(), f = g.frames, n = fit_check_size(g);
  Fit r;
  r.values.assign(k * f, 0.0);
  r.left.assign(k * f, 0.0);
  r.right.assign(k * f, 0.0);
  r.original.assign(4 * n, 0.0);
  r.angles.assign(n, -1.0);
  FitOutput out;
  out.values = r.values.data();
  out.left = r.left.data();
  out.right = r.right.data();
  out.original = r.original.data();
  out.angles = r.angles.data();
  const Status status = fit_conversion(src.data(), g, s, out);
  if (st) *st = status;
  else EXPECT_TRUE(status.ok()) << status.message();
  return r;
}

TEST(FittedConversion, TheGridIsItsDefinitionInTimeOrder) {
  const std::vector<double> every = {0.0, 1.0, 2.0, 2.5, 4.0};
  const std::vector<std::uint8_t> kinks = {1, 0, 1, 0, 1};
  const FitGrid g = grid_of(every, kinks, 4);
  const double eps = 1e-3 * std::min(1.0, 0.5 * 4);
  EXPECT_EQ(fit_grid_eps(g), eps);
  const std::vector<double> want = grid_by_definition(every, kinks, 4, eps);
  ASSERT_EQ(fit_grid_size(g), want.size());
  std::vector<double> got(want.size());
  fit_grid_times(g, got.data());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], want[i]) << i;
  std::vector<double> check(fit_check_size(g));
  ASSERT_EQ(check.size(), 4u * 4u + 1u);
  fit_check_times(g, check.data());
  EXPECT_EQ(check[5], 1.25);
  EXPECT_EQ(check[13], 2.5 + 1.5 * 0.25);
  EXPECT_EQ(check.back(), 4.0);
}

// A spin about Z at w rad a frame as quaternion channels (cos, 0, 0, sin of w t / 2), converted to XYZ Euler:
// z = w t continuous (its turns kept, though the spin is fast: 2.5 rad a frame), slopes w, x = y = 0.
TEST(FittedConversion, AFastSpinToEulerKeepsItsTurnsAndItsRate) {
  const double w = 2.5;
  std::vector<double> every;
  for (int i = 0; i <= 10; ++i) every.push_back(i);
  const std::vector<std::uint8_t> kinks(every.size(), 1);
  const FitGrid g = grid_of(every, kinks);
  std::vector<double> t(fit_grid_size(g));
  fit_grid_times(g, t.data());
  const std::size_t T = t.size();
  std::vector<double> src(4 * T, 0.0);
  for (std::size_t i = 0; i < T; ++i) {
    src[i] = std::cos(0.5 * w * t[i]);
    src[3 * T + i] = std::sin(0.5 * w * t[i]);
  }
  FitSettings s;
  s.source.kind = ChannelMode::quaternion;
  s.target.kind = ChannelMode::euler;
  const Fit r = run(src, g, s);
  const std::size_t F = every.size();
  for (std::size_t i = 0; i < F; ++i) {
    EXPECT_NEAR(r.values[2 * F + i], w * every[i], 1e-5) << i;  // float32 source: ~1e-7 relative
    EXPECT_NEAR(r.values[i], 0.0, 1e-6);
    EXPECT_NEAR(r.values[F + i], 0.0, 1e-6);
    EXPECT_NEAR(r.left[2 * F + i], w, 1e-5) << i;
    EXPECT_NEAR(r.right[2 * F + i], w, 1e-5) << i;
    EXPECT_NEAR(r.left[i], 0.0, 1e-6);
  }
  // The originals are the source's rotations at the check samples (8 a frame).
  std::vector<double> ct(fit_check_size(g));
  fit_check_times(g, ct.data());
  for (std::size_t i = 0; i < ct.size(); ++i) {
    EXPECT_NEAR(r.original[4 * i], std::cos(0.5 * w * ct[i]), 1e-12);
    EXPECT_NEAR(r.original[4 * i + 3], std::sin(0.5 * w * ct[i]), 1e-12);
  }
  // Hermite segments with slope w reproduce z = w t: the check finds only float32 rounding.
  for (double a : r.angles) EXPECT_LT(a, 1e-5);
}

// XYZ Euler z = w |t - 2| (a kink at frame 2) to quaternions: the slopes there are one-sided,
// d/dt (cos, 0, 0, sin)(z / 2) = (-sin, 0, 0, cos) z' / 2 with z' = -w on the left and +w on the right.
TEST(FittedConversion, AKinkKeepsTwoSlopesAndQuaternionsStayOnOneHemisphere) {
  const double w = 0.7;
  const std::vector<double> every = {0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<std::uint8_t> kinks = {0, 0, 1, 0, 0};
  const FitGrid g = grid_of(every, kinks);
  std::vector<double> t(fit_grid_size(g));
  fit_grid_times(g, t.data());
  const std::size_t T = t.size();
  std::vector<double> src(3 * T, 0.0);
  for (std::size_t i = 0; i < T; ++i) src[2 * T + i] = w * std::abs(t[i] - 2.0) + 3.0;  // from 4.4 down to 3
  FitSettings s;
  s.source.kind = ChannelMode::euler;
  s.target.kind = ChannelMode::quaternion;
  const Fit r = run(src, g, s);
  const std::size_t F = every.size();
  for (std::size_t i = 0; i < F; ++i) {
    const double z = w * std::abs(every[i] - 2.0) + 3.0;
    // One hemisphere along the motion: the first sample's as the Euler angles give it (cos(4.4 / 2) < 0, kept).
    const double sg = 1.0;
    EXPECT_NEAR(r.values[i], sg * std::cos(0.5 * z), 1e-6) << i;
    EXPECT_NEAR(r.values[3 * F + i], sg * std::sin(0.5 * z), 1e-6) << i;
    const double dl = every[i] <= 2.0 ? -w : w, dr = every[i] < 2.0 ? -w : w;
    EXPECT_NEAR(r.left[i], sg * -std::sin(0.5 * z) * 0.5 * dl, 1e-6) << i;
    EXPECT_NEAR(r.right[i], sg * -std::sin(0.5 * z) * 0.5 * dr, 1e-6) << i;
    EXPECT_NEAR(r.left[3 * F + i], sg * std::cos(0.5 * z) * 0.5 * dl, 1e-6) << i;
    EXPECT_NEAR(r.right[3 * F + i], sg * std::cos(0.5 * z) * 0.5 * dr, 1e-6) << i;
  }
}

TEST(FittedConversion, AZeroQuaternionSourceIsNamedByItsTime) {
  const std::vector<double> every = {0.0, 1.0};
  const FitGrid g = grid_of(every, {});
  std::vector<double> t(fit_grid_size(g));
  fit_grid_times(g, t.data());
  const std::size_t T = t.size();
  std::vector<double> src(4 * T, 0.0);
  for (std::size_t i = 0; i < T; ++i) src[i] = 1.0 - 2.0 * (t[i] >= 0.5);  // jumps 1 -> -1 at 0.5 ...
  for (std::size_t i = 0; i < T; ++i)
    if (t[i] == 0.5) src[i] = 0.0;  // ... through zero there
  FitSettings s;
  s.source.kind = ChannelMode::quaternion;
  Status st;
  run(src, g, s, &st);
  EXPECT_EQ(st.code(), Code::degenerate);
  EXPECT_NE(st.message().find("time 0.5"), std::string::npos) << st.message();
}

TEST(FittedConversion, TheFirstBadTimeIsNamedNanInfOrZeroInAnyChannel) {
  // NaN or inf in any channel, or quaternion channels zero as float32: whichever time comes first.
  const std::vector<double> every = {0.0, 1.0, 2.0, 3.0, 4.0};
  const FitGrid g = grid_of(every, {});
  std::vector<double> t(fit_grid_size(g));
  fit_grid_times(g, t.data());
  const std::size_t T = t.size();
  auto at = [&](double x) { return static_cast<std::size_t>(std::find(t.begin(), t.end(), x) - t.begin()); };
  for (std::size_t channel = 0; channel < 4; ++channel) {
    std::vector<double> src(4 * T, 0.0);
    std::fill(src.begin(), src.begin() + T, 1.0);
    src[channel * T + at(2.0)] = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t c = 0; c < 4; ++c) src[c * T + at(3.0)] = 1e-30;  // zero as float32
    src[(3 - channel) * T + T - 1] = -std::numeric_limits<double>::infinity();
    FitSettings s;
    s.source.kind = ChannelMode::quaternion;
    Status st;
    run(src, g, s, &st);
    EXPECT_EQ(st.code(), Code::invalid_argument) << channel;
    EXPECT_NE(st.message().find("NaN or inf at time 2"), std::string::npos) << st.message();
    for (std::size_t c = 0; c < 4; ++c) src[c * T + at(1.0)] = 0.0;
    run(src, g, s, &st);
    EXPECT_EQ(st.code(), Code::degenerate) << channel;
    EXPECT_NE(st.message().find("zero at time 1"), std::string::npos) << st.message();
    // An Euler source: inf in the last channel named, a NaN later left for it.
    std::vector<double> e(3 * T, 0.25);
    e[std::min<std::size_t>(channel, 2) * T + at(3.0)] = std::numeric_limits<double>::infinity();
    e[T - 1] = std::numeric_limits<double>::quiet_NaN();
    FitSettings se;
    run(e, g, se, &st);
    EXPECT_EQ(st.code(), Code::invalid_argument) << channel;
    EXPECT_NE(st.message().find("NaN or inf at time 3"), std::string::npos) << st.message();
  }
}

}  // namespace
}  // namespace rotkit::anim
