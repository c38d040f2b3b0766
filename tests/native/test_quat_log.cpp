#include "rotkit/math/quat_log.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(QuatLog, UnitQuatLogIsHalfAngleAxis) {
  const quat q = quat_from_axis_angle(vec3(0, 0, 2), 1.2);
  const quat l = quat_log(q);
  EXPECT_NEAR(l.w, 0.0, 1e-16);
  EXPECT_NEAR(l.z, 0.6, 1e-16);
}

TEST(QuatLog, ExpInvertsLogForAnyNonZeroQuat) {
  std::mt19937_64 rng(4);
  for (int i = 0; i < 2000; ++i) {
    const quat q = testing::random_quat(rng) * std::exp(std::normal_distribution<double>(0, 2)(rng));
    const quat back = quat_exp(quat_log(q));
    EXPECT_LE(glm::length(back - q) / glm::length(q), 1e-15 * 4);
  }
  for (double s : {1e-300, 1e-100, 1e-9}) {
    const quat q(1.0, s, 0, 0);
    EXPECT_NEAR(quat_log(q).x, s, s * 1e-15);
    EXPECT_EQ(quat_exp(quat(0, s, 0, 0)).x, s);
  }
  EXPECT_NEAR(quat_log(quat(-2, 0, 0, 0)).x, 3.14159265358979323846, 1e-15);
}

}  // namespace
}  // namespace rotkit::math
