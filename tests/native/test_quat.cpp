#include "rotkit/math/quat.hpp"

#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(Quat, RotateMatchesRodriguesAndMatrix) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 2000; ++trial) {
    const vec3 axis = testing::random_vec(rng);
    const double angle = std::uniform_real_distribution<double>(-4, 4)(rng);
    const quat q = quat_from_axis_angle(axis, angle);
    const vec3 v = testing::random_vec(rng);
    const vec3 want = testing::rodrigues(axis, angle) * v;
    EXPECT_LE(testing::max_abs_diff(quat_rotate(q, v), want), 1e-14);
    EXPECT_LE(testing::max_abs_diff(quat_rotate(3.0 * q, v), want), 1e-14);  // normalized first
    EXPECT_LE(testing::max_abs_diff(matrix_from_quat(q), testing::rodrigues(axis, angle)), 1e-15 * 4);
  }
}

TEST(Quat, CompositionOrderAppliesRightFactorFirst) {
  const quat qx = quat_from_axis_angle(vec3(1, 0, 0), 0.5 * 3.14159265358979323846);
  const quat qz = quat_from_axis_angle(vec3(0, 0, 1), 0.5 * 3.14159265358979323846);
  // x-axis: rotate about z first (-> y), then about x (-> z).
  const vec3 v = quat_rotate(quat_mul(qx, qz), vec3(1, 0, 0));
  EXPECT_LE(testing::max_abs_diff(v, vec3(0, 0, 1)), 1e-15);
  EXPECT_EQ(quat_conj(quat(1, 2, 3, 4)), quat(1, -2, -3, -4));
}

TEST(Quat, AxisAngleRoundTripIncludingTinyAndHalfTurn) {
  const double angles[] = {0.0, 1e-300, 1e-20, 1e-8, 0.3, 3.0, 3.14159265358979323846};
  for (double a : angles) {
    const quat q = quat_from_axis_angle(vec3(0, 3, 4), a);
    vec3 axis;
    double got;
    axis_angle_from_quat(q, &axis, &got);
    EXPECT_NEAR(got, a, 1e-15 * (1 + a)) << a;
    if (a > 0) EXPECT_LE(testing::max_abs_diff(axis, vec3(0, 0.6, 0.8)), 1e-15);
  }
  vec3 axis;
  double got;
  axis_angle_from_quat(quat(-1, 0, 0, 0), &axis, &got);  // -identity is the identity
  EXPECT_EQ(got, 0.0);
  EXPECT_EQ(axis, vec3(1, 0, 0));
}

TEST(Quat, AngleUsesAtan2NearZeroAndPi) {
  const quat a = quat_from_axis_angle(vec3(1, 2, 3), 0.7);
  const quat b = a * quat_from_axis_angle(vec3(0, 0, 1), 1e-12);
  // absolute error at rounding level of b itself (acos would be off by ~1e-8)
  EXPECT_NEAR(quat_angle(a, b), 1e-12, 1e-16);
  EXPECT_NEAR(quat_angle(a, -b), 1e-12, 1e-16);
  const quat c = a * quat_from_axis_angle(vec3(0, 1, 0), 3.14159265358979323846 - 1e-10);
  EXPECT_NEAR(quat_angle(a, c), 3.14159265358979323846 - 1e-10, 1e-15);
}

TEST(Quat, UnitInputPassesNormalizationBitForBit) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100; ++i) {
    const quat q = testing::random_quat(rng);
    const quat n = quat_normalize(q);
    EXPECT_EQ(quat_normalize(n), n);
    EXPECT_NEAR(glm::length(quat_normalize(7.5 * q)), 1.0, 1e-15);
  }
  EXPECT_TRUE(quat_is_nonzero(quat(1e-150, 0, 0, 0)));
  EXPECT_FALSE(quat_is_nonzero(quat(0, 0, 0, 0)));
  EXPECT_LE(testing::max_abs_diff(vec_normalize(vec3(1e-300, 0, 1e-300)), vec3(std::sqrt(0.5), 0, std::sqrt(0.5))),
            1e-15);
}

}  // namespace
}  // namespace rotkit::math
