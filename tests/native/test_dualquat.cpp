#include "rotkit/math/dualquat.hpp"

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(DualQuat, ApplyIsRotationThenTranslation) {
  std::mt19937_64 rng(17);
  for (int i = 0; i < 1000; ++i) {
    const quat q = testing::random_quat(rng);
    const vec3 t = testing::random_vec(rng, 5.0), p = testing::random_vec(rng);
    const DualQuat d = dq_from_transform(q, t);
    EXPECT_LE(testing::max_abs_diff(dq_apply(d, p), quat_rotate(q, p) + t), 1e-14);
    EXPECT_LE(testing::max_abs_diff(dq_translation(d), t), 1e-14);
    // composition: a * b applies b first
    const DualQuat e = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng));
    EXPECT_LE(testing::max_abs_diff(dq_apply(dq_mul(d, e), p), dq_apply(d, dq_apply(e, p))), 1e-13);
    EXPECT_LE(testing::max_abs_diff(dq_apply(dq_mul(dq_conj(d), d), p), p), 1e-13);
  }
}

TEST(DualQuat, NormalizeMakesRealDotDualZero) {
  std::mt19937_64 rng(18);
  for (int i = 0; i < 1000; ++i) {
    DualQuat d = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng));
    d.real *= 3.0;
    d.dual = d.dual * 3.0 + quat(0.1, -0.2, 0.05, 0.3);
    const DualQuat n = dq_normalize(d);
    EXPECT_NEAR(glm::length(n.real), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(n.real, n.dual), 0.0, 1e-15 * 4);
  }
  const DualQuat u = dq_from_transform(quat(1, 0, 0, 0), vec3(1, 2, 3));
  const DualQuat same = dq_normalize(u);
  EXPECT_EQ(same.real, u.real);
  EXPECT_EQ(same.dual, u.dual);
}

}  // namespace
}  // namespace rotkit::math
