#include "rotkit/anim/fcurve.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace rotkit {
namespace {

struct Curve {
  std::vector<double> co, hl, hr;
  std::vector<int> ip;
  FCurveKeys keys(Extrapolation e = Extrapolation::Constant) const {
    return {co.data(), hl.data(), hr.data(), ip.data(), ip.size(), e};
  }
};

// Keys (0, 0) and (3, 6) with handles at one third: the Bezier is the straight line y = 2x.
Curve straight_bezier() {
  return {{0, 0, 3, 6}, {-1, -2, 2, 4}, {1, 2, 4, 8}, {2, 2}};
}

TEST(FCurve, BezierWithThirdHandlesIsLinear) {
  const Curve c = straight_bezier();
  for (double f = 0.0; f <= 3.0; f += 0.125) EXPECT_NEAR(fcurve_evaluate(c.keys(), f), 2.0 * f, 1e-12);
}

TEST(FCurve, ExtrapolationConstantAndAlongHandles) {
  const Curve c = straight_bezier();
  EXPECT_EQ(fcurve_evaluate(c.keys(), -5.0), 0.0);
  EXPECT_EQ(fcurve_evaluate(c.keys(), 9.0), 6.0);
  EXPECT_NEAR(fcurve_evaluate(c.keys(Extrapolation::Linear), -5.0), -10.0, 1e-12);
  EXPECT_NEAR(fcurve_evaluate(c.keys(Extrapolation::Linear), 9.0), 18.0, 1e-12);
}

TEST(FCurve, ConstantAndLinearSegments) {
  const Curve c{{0, 1, 10, 3, 20, -1}, {0, 1, 10, 3, 20, -1}, {0, 1, 10, 3, 20, -1}, {0, 1, 1}};
  EXPECT_EQ(fcurve_evaluate(c.keys(), 9.99), 1.0);  // CONSTANT holds until the next key
  EXPECT_EQ(fcurve_evaluate(c.keys(), 10.0), 3.0);
  EXPECT_NEAR(fcurve_evaluate(c.keys(), 15.0), 1.0, 1e-15);
  // Linear extrapolation past a LINEAR end key follows the last segment.
  EXPECT_NEAR(fcurve_evaluate(c.keys(Extrapolation::Linear), 25.0), -3.0, 1e-12);
  // ... and past a CONSTANT first key stays constant.
  EXPECT_EQ(fcurve_evaluate(c.keys(Extrapolation::Linear), -4.0), 1.0);
}

TEST(FCurve, OverlongHandlesStayAFunctionOfTime) {
  // Right handle reaching far past the next key: shortened to the segment, so
  // sampling densely gives a curve that stays within its control hull.
  const Curve c{{0, 0, 1, 1}, {-1, 0, 0.5, 1}, {50, 0, 2, 1}, {2, 2}};
  double prev = -1.0;
  for (double f = 0.0; f <= 1.0; f += 1.0 / 64) {
    const double y = fcurve_evaluate(c.keys(), f);
    EXPECT_GE(y, -1e-12);
    EXPECT_LE(y, 1.0 + 1e-12);
    EXPECT_GE(y, prev - 1e-12);  // handles are flat: the value never goes back
    prev = y;
  }
}

TEST(FCurve, SupportedModes) {
  Curve c = straight_bezier();
  EXPECT_TRUE(fcurve_supported(c.keys()));
  c.ip[0] = 12;  // SINE on a segment
  EXPECT_FALSE(fcurve_supported(c.keys()));
  c.ip = {2, 12};  // on the last key it only affects extrapolation
  EXPECT_TRUE(fcurve_supported(c.keys()));
}

}  // namespace
}  // namespace rotkit

namespace rotkit {
namespace {

TEST(FCurve, SampleWalksSegmentsLikeEvaluate) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    Curve c;
    double x = -10.0;
    const int n = 2 + trial % 9;
    for (int i = 0; i < n; ++i) {
      x += 0.5 + std::abs(u(rng));
      const double y = u(rng);
      c.co.insert(c.co.end(), {x, y});
      c.hl.insert(c.hl.end(), {x - 0.3, y + u(rng)});
      c.hr.insert(c.hr.end(), {x + 0.4, y + u(rng)});
      c.ip.push_back(trial % 3);
    }
    std::vector<double> frames;
    for (double f = -15.0; f < x + 5.0; f += 0.173) frames.push_back(f);
    for (int i = 0; i < n; ++i) frames.push_back(c.co[2 * i]);  // key frames, then out of order
    std::vector<double> out(frames.size());
    const FCurveKeys k = c.keys(trial % 2 ? Extrapolation::Linear : Extrapolation::Constant);
    fcurve_sample(k, frames.data(), frames.size(), out.data());
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(out[i], fcurve_evaluate(k, frames[i])) << trial;
  }
}

}  // namespace
}  // namespace rotkit
