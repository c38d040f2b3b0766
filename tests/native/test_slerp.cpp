#include "rotkit/math/slerp.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(Slerp, ConstantAngularVelocityOnTheShortPath) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 1000; ++i) {
    const quat a = testing::random_quat(rng), b = testing::random_quat(rng);
    const double total = quat_angle(a, b);
    for (double t : {0.0, 0.2, 0.5, 0.8, 1.0}) {
      const quat q = quat_slerp(a, b, t);
      EXPECT_NEAR(quat_angle(a, q), t * total, 1e-13);
      EXPECT_NEAR(quat_angle(q, b), (1 - t) * total, 1e-13);
    }
    EXPECT_EQ(quat_slerp(a, b, 0.0), a);
    EXPECT_EQ(quat_slerp(a, b, 1.0), glm::dot(a, b) < 0 ? -b : b);
  }
}

TEST(Slerp, AntipodalAtOneUlpStaysFinite) {
  const quat a = quat_normalize(quat(0.3, -0.4, 0.5, 0.7));
  quat b = -a;
  b.w = std::nextafter(b.w, 0.0);
  for (double t : {0.1, 0.5, 0.9}) {
    const quat q = quat_slerp(a, b, t);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_LE(quat_angle(q, a), 1e-14);
  }
}

TEST(Slerp, NlerpAndContinuity) {
  const quat a(1, 0, 0, 0), b = -quat_from_axis_angle(vec3(0, 0, 1), 0.2);
  const quat n = quat_nlerp(a, b, 0.5);
  EXPECT_GT(n.w, 0.0);  // short path: through b's antipode
  EXPECT_NEAR(quat_angle(a, n), 0.1, 1e-4);
  quat seq[3] = {a, b, -b};
  quat_continuity(seq, 3);
  EXPECT_GE(glm::dot(seq[0], seq[1]), 0.0);
  EXPECT_GE(glm::dot(seq[1], seq[2]), 0.0);
}

}  // namespace
}  // namespace rotkit::math
