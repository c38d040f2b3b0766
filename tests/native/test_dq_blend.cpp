#include "rotkit/math/dq_blend.hpp"

#include "rotkit/math/quat.hpp"
#include "rotkit/math/sclerp.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(DqBlend, SignOfInputsDoesNotMatterAndResultIsUnit) {
  std::mt19937_64 rng(24);
  for (int i = 0; i < 500; ++i) {
    DualQuat d[3];
    for (auto& x : d) x = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng));
    const double w[3] = {0.5, 0.3, 0.2};
    const Result<DualQuat> blended = dq_blend(d, w, 3);
    ASSERT_TRUE(blended.ok());
    d[1] = {-d[1].real, -d[1].dual};
    const Result<DualQuat> flipped = dq_blend(d, w, 3);
    ASSERT_TRUE(flipped.ok());
    const DualQuat &r = *blended, &rf = *flipped;
    EXPECT_LE(glm::length(r.real - rf.real) + glm::length(r.dual - rf.dual), 1e-15 * 8);
    EXPECT_NEAR(glm::length(r.real), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(r.real, r.dual), 0.0, 1e-15 * 4);
  }
}

TEST(DqBlend, CancellingWeightsFail) {
  const DualQuat d[2] = {dq_from_transform(quat(1, 0, 0, 0), vec3(1, 0, 0)),
                         dq_from_transform(quat(1, 0, 0, 0), vec3(1, 0, 0))};
  const double w[2] = {1.0, -1.0};
  EXPECT_EQ(dq_blend(d, w, 2).code(), Code::degenerate);
  EXPECT_EQ(dq_blend(d, w, 0).code(), Code::degenerate);
}

}  // namespace
}  // namespace rotkit::math
