// The Euler filter: rotation kept frame by frame (against the Rodrigues
// product of the axis rotations), jumps and branch flips removed, flips counted.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "rotkit/math/euler.hpp"
#include "rotkit/math/euler_filter.hpp"
#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr EulerOrder kOrders[] = {EulerOrder::xyz, EulerOrder::xzy, EulerOrder::yxz,
                                  EulerOrder::yzx, EulerOrder::zxy, EulerOrder::zyx};
const char* kNames[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

// The rotation matrix of Euler angles, built from axis rotations (not quat_from_euler).
mat3 rotation(const vec3& e, const char* name) {
  const vec3 ax[3] = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
  const int i = name[0] - 'X', j = name[1] - 'X', k = name[2] - 'X';
  return testing::rodrigues(ax[k], e[k]) * testing::rodrigues(ax[j], e[j]) * testing::rodrigues(ax[i], e[i]);
}

double max_step(const std::vector<double>& a, std::size_t n) {
  double worst = 0.0;
  for (std::size_t f = 1; f < n; ++f)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a[3 * f + c] - a[3 * (f - 1) + c]));
  return worst;
}

TEST(EulerFilter, AlternateIsTheSameRotationInEveryOrder) {
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> u(-7.0, 7.0);
  for (int o = 0; o < 6; ++o)
    for (int i = 0; i < 200; ++i) {
      const vec3 e(u(rng), u(rng), u(rng));
      EXPECT_LE(testing::max_abs_diff(rotation(euler_alternate(e, kOrders[o]), kNames[o]), rotation(e, kNames[o])),
                1e-13)
          << kNames[o];
    }
}

TEST(EulerFilter, RemovesTurnsAndFlipsKeepingTheRotation) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int o = 0; o < 6; ++o) {
    // A smooth motion (steps under 0.1 rad) with whole turns and the other set
    // put in at random frames: 3 distinct corruptions, so the flips are known.
    const std::size_t n = 400;
    std::vector<double> smooth(3 * n), bad(3 * n), out(3 * n);
    std::vector<std::uint8_t> alt(n);
    for (std::size_t f = 0; f < n; ++f)
      for (int c = 0; c < 3; ++c) smooth[3 * f + c] = 0.8 * std::sin(0.01 * f * (c + 1) + c) + 0.002 * f * c;
    std::size_t expected = 0;
    int prev_kind = 0;
    for (std::size_t f = 0; f < n; ++f) {
      const int kind = f < 50 ? 0 : (f / 50) % 4;  // 0 clean, 1 +2pi on x, 2 alternate, 3 alternate - 2pi on z
      if (f > 0 && kind != prev_kind) ++expected;
      prev_kind = kind;
      vec3 e = vec3_from(&smooth[3 * f]);
      if (kind == 1) e.x += 2.0 * kPi;
      if (kind >= 2) e = euler_alternate(e, kOrders[o]);
      if (kind == 3) e.z -= 2.0 * kPi;
      vec3_to(e, &bad[3 * f]);
    }
    const std::size_t flips = euler_filter(bad.data(), n, kOrders[o], nullptr, out.data(), alt.data());
    EXPECT_EQ(flips, expected) << kNames[o];
    for (std::size_t f = 0; f < n; ++f) {
      EXPECT_LE(testing::max_abs_diff(rotation(vec3_from(&out[3 * f]), kNames[o]),
                                      rotation(vec3_from(&bad[3 * f]), kNames[o])),
                1e-12);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[3 * f + c], smooth[3 * f + c], 1e-12) << kNames[o] << " " << f;
    }
    EXPECT_LT(max_step(out, n), 0.1);
    EXPECT_GT(max_step(bad, n), 3.0);
  }
}

TEST(EulerFilter, KeepsLongSpinsAndMovesTheFirstFrameOnlyTowardStart) {
  // A steady spin of 5 turns about x, wrapped into (-pi, pi] as a naive export does.
  const std::size_t n = 500;
  std::vector<double> wrapped(3 * n), out(3 * n);
  for (std::size_t f = 0; f < n; ++f) {
    const double x = 10.0 * kPi * f / (n - 1);
    wrapped[3 * f] = std::remainder(x, 2.0 * kPi);
    wrapped[3 * f + 1] = 0.2;
    wrapped[3 * f + 2] = -0.1;
  }
  const std::size_t flips = euler_filter(wrapped.data(), n, EulerOrder::zyx, nullptr, out.data(), nullptr);
  EXPECT_EQ(flips, 5u);  // x crosses pi, 3 pi, 5 pi, 7 pi and 9 pi
  EXPECT_NEAR(out[3 * (n - 1)], 10.0 * kPi, 1e-12);
  EXPECT_EQ(out[0], wrapped[0]);
  const double start[3] = {2.0 * kPi + 0.1, 0.2, -0.1};
  euler_filter(wrapped.data(), n, EulerOrder::zyx, start, out.data(), nullptr);
  EXPECT_NEAR(out[0], 2.0 * kPi, 1e-12);
  EXPECT_NEAR(out[3 * (n - 1)], 12.0 * kPi, 1e-12);
}

TEST(EulerFilter, SequencesMatchOneByOne) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  const std::size_t count = 40, n = 300;  // 12000 frames: two threads
  std::vector<double> in(3 * n * count), out(3 * n * count), one(3 * n), start(3 * count);
  for (auto& v : in) v = u(rng);
  for (auto& v : start) v = u(rng);
  std::vector<std::uint8_t> alt(n * count), alt1(n);
  std::vector<std::int64_t> flips(count);
  euler_filter_sequences(in.data(), count, n, EulerOrder::yzx, start.data(), out.data(), alt.data(), flips.data());
  for (std::size_t s = 0; s < count; ++s) {
    const std::size_t f1 =
        euler_filter(in.data() + 3 * n * s, n, EulerOrder::yzx, start.data() + 3 * s, one.data(), alt1.data());
    EXPECT_EQ(static_cast<std::size_t>(flips[s]), f1);
    for (std::size_t i = 0; i < 3 * n; ++i) ASSERT_EQ(out[3 * n * s + i], one[i]);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(alt[n * s + i], alt1[i]);
  }
}

}  // namespace
}  // namespace rotkit::math
