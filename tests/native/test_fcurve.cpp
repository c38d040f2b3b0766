#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rotkit/anim/fcurve.hpp"
#include "testing.hpp"

namespace rotkit::anim {
namespace {

struct Curve {
  std::vector<double> co, hl, hr;
  std::vector<int> ip;
  FCurveKeys keys(Extrapolation e = Extrapolation::constant) const {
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
  EXPECT_NEAR(fcurve_evaluate(c.keys(Extrapolation::linear), -5.0), -10.0, 1e-12);
  EXPECT_NEAR(fcurve_evaluate(c.keys(Extrapolation::linear), 9.0), 18.0, 1e-12);
}

TEST(FCurve, ConstantAndLinearSegments) {
  const Curve c{{0, 1, 10, 3, 20, -1}, {0, 1, 10, 3, 20, -1}, {0, 1, 10, 3, 20, -1}, {0, 1, 1}};
  EXPECT_EQ(fcurve_evaluate(c.keys(), 9.99), 1.0);  // CONSTANT holds until the next key
  EXPECT_EQ(fcurve_evaluate(c.keys(), 10.0), 3.0);
  EXPECT_NEAR(fcurve_evaluate(c.keys(), 15.0), 1.0, 1e-15);
  // Linear extrapolation past a LINEAR end key follows the last segment.
  EXPECT_NEAR(fcurve_evaluate(c.keys(Extrapolation::linear), 25.0), -3.0, 1e-12);
  // ... and past a CONSTANT first key stays constant.
  EXPECT_EQ(fcurve_evaluate(c.keys(Extrapolation::linear), -4.0), 1.0);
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
}  // namespace rotkit::anim

namespace rotkit::anim {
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
    const FCurveKeys k = c.keys(trial % 2 ? Extrapolation::linear : Extrapolation::constant);
    fcurve_sample(k, frames.data(), frames.size(), out.data());
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(out[i], fcurve_evaluate(k, frames[i])) << trial;
  }
}

}  // namespace
}  // namespace rotkit::anim

namespace rotkit::anim {
namespace {

// Two curves, concatenated as foreach_get gives them: curve 0 LINEAR through
// (0, 0), (10, 10), (20, 0); curve 1 CONSTANT at 5 from frame 0, 3 from frame 5.
struct Concatenated {
  std::vector<double> co{0, 0, 10, 10, 20, 0, 0, 5, 5, 3};
  std::vector<int> ip{1, 1, 1, 0, 0};
  std::vector<int> counts{3, 2};
  std::vector<int> extrap{1, 0};
  Result<std::vector<FCurveKeys>> curves() const {
    return fcurves_from_arrays(co.data(), co.data(), co.data(), ip.data(), ip.size(), counts.data(),
                               extrap.data(), counts.size());
  }
  std::string error() const { return curves().message(); }
};

TEST(FCurves, ConcatenatedKeysAreCutIntoCurvesAndSampledAtOnce) {
  const Concatenated c;
  const std::vector<FCurveKeys> curves = testing::value_of(c.curves());
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[1].count, 2u);
  EXPECT_EQ(curves[1].co, c.co.data() + 6);
  const std::vector<double> frames{-10, 0, 2.5, 5, 15, 30};
  std::vector<double> out(2 * frames.size());
  fcurves_sample(curves, frames.data(), frames.size(), out.data());
  // Curve 0: the line y = x up to 10, back down to 0 at 20, extrapolated linearly past both ends.
  const double want0[] = {-10, 0, 2.5, 5, 5, -10};
  // Curve 1: constant extrapolation, 5 until frame 5, then 3.
  const double want1[] = {5, 5, 5, 3, 3, 3};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_NEAR(out[i], want0[i], 1e-12) << frames[i];
    EXPECT_EQ(out[frames.size() + i], want1[i]) << frames[i];
  }
}

TEST(FCurves, ManyFramesSplitOverTwoThreadsGiveEachCurvesOwnSamples) {
  const Concatenated c;
  const std::vector<FCurveKeys> curves = testing::value_of(c.curves());
  std::vector<double> frames;
  for (int i = 0; i < 10000; ++i) frames.push_back(-5.0 + 0.003 * i);
  std::vector<double> out(2 * frames.size()), one(frames.size());
  fcurves_sample(curves, frames.data(), frames.size(), out.data());
  for (int k = 0; k < 2; ++k) {
    fcurve_sample(curves[k], frames.data(), frames.size(), one.data());
    for (std::size_t i = 0; i < frames.size(); ++i)
      ASSERT_EQ(out[k * frames.size() + i], one[i]) << k << " " << i;
  }
}

TEST(FCurves, TheFirstProblemIsNamedCurveByCurve) {
  Concatenated c;
  c.counts = {0, 5};
  EXPECT_EQ(c.curves().code(), Code::invalid_argument);
  EXPECT_EQ(c.error(), "curve 0 has no keyframes");
  c.counts = {3, -2};
  EXPECT_EQ(c.error(), "curve 1 has a negative key count (-2 in 'key_counts')");
  c.counts = {3, 3};
  EXPECT_EQ(c.error(), "'key_counts' sum past the 5 keys");
  c.counts = {3, 1};
  EXPECT_EQ(c.error(), "'key_counts' sum to 4 but there are 5 keys");
  c.counts = {3, 2};
  c.extrap = {1, 2};
  EXPECT_EQ(c.error(), "curve 1 has extrapolation 2 (0 = constant, 1 = linear)");
  c.extrap = {1, 0};
  std::swap(c.co[0], c.co[2]);  // frames 10, 0, 20
  EXPECT_EQ(c.error(), "curve 0 has keyframes out of order");
  std::swap(c.co[0], c.co[2]);
  c.ip[1] = 12;  // SINE on a segment
  EXPECT_EQ(c.error(), "curve 0 uses an interpolation mode other than CONSTANT, LINEAR or BEZIER");
  c.ip[1] = 1;
  c.ip[2] = 12;  // on the last key it only affects extrapolation
  EXPECT_TRUE(c.curves().ok());
  // Curve by curve: curve 0's problem is named before curve 1's, and before the totals.
  c.counts = {0, -1};
  EXPECT_EQ(c.error(), "curve 0 has no keyframes");
}


// Three curves keyed at the same frames with the same handle frames (values apart), mixed segments: a
// Bezier with handles not at thirds (x(t) a true cubic) and one reaching past the next key (corrected),
// a LINEAR and a CONSTANT one.
std::vector<Curve> same_frame_curves(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Curve> out(3);
  const double x[] = {0.0, 4.0, 9.0, 10.0, 16.0};
  const int ip[] = {2, 2, 1, 0, 2};
  for (Curve& c : out) {
    for (int i = 0; i < 5; ++i) {
      const double y = u(rng);
      const double before = i == 2 ? 0.3 : 1.7, after = i == 1 ? 7.0 : 1.9;  // key 1's right handle: past key 2
      c.co.insert(c.co.end(), {x[i], y});
      c.hl.insert(c.hl.end(), {x[i] - before, y - u(rng)});
      c.hr.insert(c.hr.end(), {x[i] + after, y + u(rng)});
      c.ip.push_back(ip[i]);
    }
  }
  return out;
}

TEST(FCurves, SameFramesSampledTogetherGiveEachCurvesOwnValues) {
  std::mt19937 rng(5);
  const std::vector<Curve> cs = same_frame_curves(rng);
  std::vector<FCurveKeys> keys;
  for (const Curve& c : cs) keys.push_back(c.keys(Extrapolation::linear));
  ASSERT_TRUE(same_frames(keys[0], keys[1]) && same_frames(keys[0], keys[2]));
  Curve other = cs[1];
  other.hr[2] += 0.25;  // one handle frame apart: not the same frames
  EXPECT_FALSE(same_frames(keys[0], other.keys(Extrapolation::linear)));
  std::vector<double> frames;
  for (double f = -2.0; f <= 18.0; f += 1.0 / 16) frames.push_back(f);
  frames.push_back(4.00005);  // within Blender's key threshold of a key
  frames.push_back(3.0);      // out of order: evaluated on its own
  const std::size_t m = frames.size();
  std::vector<double> together(3 * m), alone(m);
  const FCurveKeys* ptrs[3] = {&keys[0], &keys[1], &keys[2]};
  double* outs[3] = {together.data(), together.data() + m, together.data() + 2 * m};
  fcurves_sample_same_frames(ptrs, 3, frames.data(), m, outs);
  for (int c = 0; c < 3; ++c) {
    fcurve_sample(keys[c], frames.data(), m, alone.data());
    for (std::size_t i = 0; i < m; ++i) EXPECT_EQ(together[c * m + i], alone[i]) << c << " at " << frames[i];
  }
}

TEST(FCurves, SlopesAreTheCurvesDerivativesOneSidedAtKeys) {
  std::mt19937 rng(8);
  const std::vector<Curve> cs = same_frame_curves(rng);
  std::vector<FCurveKeys> keys;
  for (const Curve& c : cs) keys.push_back(c.keys(Extrapolation::linear));
  std::vector<double> frames;
  for (double f = -1.5; f <= 17.5; f += 0.25) frames.push_back(f);
  const std::size_t m = frames.size();
  std::vector<double> left(3 * m), right(3 * m);
  std::vector<std::uint8_t> bad(m);
  const FCurveKeys* ptrs[3] = {&keys[0], &keys[1], &keys[2]};
  double* ls[3] = {left.data(), left.data() + m, left.data() + 2 * m};
  double* rs[3] = {right.data(), right.data() + m, right.data() + 2 * m};
  fcurves_slopes_same_frames(ptrs, 3, frames.data(), m, ls, rs, bad.data());
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < m; ++i) {
      const double f = frames[i], v = fcurve_evaluate(keys[c], f);
      // One-sided second-order differences of the evaluated curve (outside Blender's 1e-4 snap at keys).
      const double a = 2e-4;
      const double l = (3.0 * v - 4.0 * fcurve_evaluate(keys[c], f - a) + fcurve_evaluate(keys[c], f - 2.0 * a)) / (2.0 * a);
      const double r = (-3.0 * v + 4.0 * fcurve_evaluate(keys[c], f + a) - fcurve_evaluate(keys[c], f + 2.0 * a)) / (2.0 * a);
      EXPECT_EQ(bad[i], 0);
      if (f == 16.0) {  // the CONSTANT segment before it jumps here: it arrives flat
        EXPECT_EQ(left[c * m + i], 0.0);
      } else {
        EXPECT_NEAR(left[c * m + i], l, 2e-3 * (1.0 + std::abs(l))) << c << " left at " << f;
      }
      EXPECT_NEAR(right[c * m + i], r, 2e-3 * (1.0 + std::abs(r))) << c << " right at " << f;
    }
  }
  // A key (frame 4) has two slopes where its handles break; the CONSTANT segment (10 to 16) none.
  const std::size_t at4 = 22, at12 = 54;
  ASSERT_EQ(frames[at4], 4.0);
  ASSERT_EQ(frames[at12], 12.0);
  EXPECT_GT(std::abs(left[at4] - right[at4]), 1e-3);
  EXPECT_EQ(left[at12], 0.0);
  // A Bezier handle with no length in time (vertical tangent): flagged.
  Curve v = cs[0];
  v.hr[0] = v.co[0];
  const FCurveKeys vk = v.keys();
  const FCurveKeys* one[1] = {&vk};
  double f0 = 0.0, l0 = 0.0, r0 = 0.0;
  double* lp[1] = {&l0};
  double* rp[1] = {&r0};
  std::uint8_t b0 = 0;
  fcurves_slopes_same_frames(one, 1, &f0, 1, lp, rp, &b0);
  EXPECT_EQ(b0, 1);
}

}  // namespace
}  // namespace rotkit::anim
