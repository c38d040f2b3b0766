#include "rotkit/math/sclerp.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "rotkit/math/screw.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(Sclerp, EndpointsExactAndSelfInterpolationConstant) {
  std::mt19937_64 rng(23);
  for (int i = 0; i < 1000; ++i) {
    const DualQuat a = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng));
    const DualQuat b = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng));
    const DualQuat s0 = dq_sclerp(a, b, 0.0), s1 = dq_sclerp(a, b, 1.0);
    EXPECT_EQ(s0.real, a.real);
    EXPECT_EQ(s0.dual, a.dual);
    const double sign = glm::dot(a.real, b.real) < 0 ? -1.0 : 1.0;
    EXPECT_EQ(s1.real, sign * b.real);
    EXPECT_EQ(s1.dual, sign * b.dual);
    const DualQuat aa = dq_sclerp(a, a, 0.4);
    EXPECT_LE(glm::length(aa.real - a.real) + glm::length(aa.dual - a.dual), 1e-15 * 8);
    // b -> -b changes nothing
    const DualQuat m = dq_sclerp(a, b, 0.4), mn = dq_sclerp(a, {-b.real, -b.dual}, 0.4);
    EXPECT_LE(glm::length(m.real - mn.real) + glm::length(m.dual - mn.dual), 1e-15 * 8);
  }
}

TEST(Sclerp, NearPiAndNearZeroRelativeAngle) {
  const DualQuat a = dq_from_transform(quat_from_axis_angle(vec3(1, 2, 3), 0.8), vec3(1, -1, 2));
  for (double angle : {1e-12, 1e-7, 3.14159265358979323846 - 1e-7, 3.14159265358979323846 - 1e-12}) {
    const DualQuat rel = dq_from_screw({vec3(0, 0, 1), vec3(1, 0, 0), angle, 0.3});
    const DualQuat b = dq_mul(a, rel);
    for (double t : {0.25, 0.5, 0.75}) {
      const DualQuat s = dq_sclerp(a, b, t);
      const DualQuat want = dq_mul(a, dq_from_screw({vec3(0, 0, 1), vec3(1, 0, 0), t * angle, t * 0.3}));
      EXPECT_LE(glm::length(s.real - want.real) + glm::length(s.dual - want.dual), 1e-14) << angle;
    }
  }
}

}  // namespace
}  // namespace rotkit::math
