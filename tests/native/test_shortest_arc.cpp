#include "rotkit/math/shortest_arc.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(ShortestArc, TakesV0ToV1) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 2000; ++i) {
    const vec3 v0 = testing::random_vec(rng), v1 = testing::random_vec(rng, 10.0);
    const quat q = quat_between(v0, v1);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_LE(testing::max_abs_diff(quat_rotate(q, glm::normalize(v0)), glm::normalize(v1)), 1e-15 * 4);
    // shortest: the axis is perpendicular to both
    EXPECT_NEAR(glm::dot(vec3(q.x, q.y, q.z), v0), 0.0, 1e-14);
  }
}

TEST(ShortestArc, NearAndExactlyAntiparallel) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 2000; ++i) {
    const vec3 u = glm::normalize(testing::random_vec(rng));
    const double eps = std::pow(10.0, -std::uniform_real_distribution<double>(2, 15)(rng));
    const vec3 v1 = glm::normalize(-u + eps * testing::random_vec(rng));
    const quat q = quat_between(u, v1);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_LE(testing::max_abs_diff(quat_rotate(q, u), v1), 1e-15 * 8);
  }
  for (const vec3& v : {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1), vec3(1, 1, 1)}) {
    const quat q = quat_between(v, -v);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_LE(testing::max_abs_diff(quat_rotate(q, glm::normalize(v)), -glm::normalize(v)), 1e-15 * 4);
  }
  EXPECT_EQ(quat_between(vec3(2, 0, 0), vec3(5, 0, 0)), quat(1, 0, 0, 0));
}

TEST(SwingTwist, RecomposesAndSeparates) {
  std::mt19937_64 rng(15);
  for (int i = 0; i < 1000; ++i) {
    const quat q = testing::random_quat(rng);
    const vec3 a = glm::normalize(testing::random_vec(rng));
    quat swing, twist;
    swing_twist(q, a, &swing, &twist);
    EXPECT_LE(glm::length(swing * twist - q), 1e-15 * 4);
    EXPECT_LE(glm::length(glm::cross(vec3(twist.x, twist.y, twist.z), a)), 1e-15 * 2);
    EXPECT_NEAR(glm::dot(vec3(swing.x, swing.y, swing.z), a), 0.0, 1e-15 * 2);
  }
}

}  // namespace
}  // namespace rotkit::math
