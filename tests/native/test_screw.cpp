#include "rotkit/math/screw.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

// The screw's transform written out: x -> R (x - p) + p + d l.
vec3 screw_apply(const vec3& l, const vec3& p, double angle, double d, const vec3& x) {
  return testing::rodrigues(l, angle) * (x - p) + p + d * glm::normalize(l);
}

TEST(Screw, ParametersRecoverTheScrew) {
  std::mt19937_64 rng(22);
  for (int i = 0; i < 2000; ++i) {
    const vec3 l = glm::normalize(testing::random_vec(rng));
    vec3 p = testing::random_vec(rng, 2.0);
    p -= glm::dot(p, l) * l;
    const double angle = std::uniform_real_distribution<double>(1e-3, 3.14)(rng);
    const double d = std::normal_distribution<double>(0, 1)(rng);
    const DualQuat dq = dq_from_screw({l, p + 2.0 * l, angle, d});
    const vec3 x = testing::random_vec(rng);
    EXPECT_LE(testing::max_abs_diff(dq_apply(dq, x), screw_apply(l, p, angle, d, x)), 1e-13);
    const Screw s = screw_from_dq(dq);
    EXPECT_LE(testing::max_abs_diff(s.axis, l), 1e-13);
    EXPECT_LE(testing::max_abs_diff(s.point, p), 1e-11);
    EXPECT_NEAR(s.angle, angle, 1e-14);
    EXPECT_NEAR(s.displacement, d, 1e-13);
  }
}

TEST(Screw, PureTranslationAndHalfTurn) {
  const Screw s = screw_from_dq(dq_from_transform(quat(1, 0, 0, 0), vec3(0, 0, -2)));
  EXPECT_EQ(s.angle, 0.0);
  EXPECT_EQ(s.axis, vec3(0, 0, -1));
  EXPECT_EQ(s.displacement, 2.0);
  const DualQuat h = dq_from_screw({vec3(0, 1, 0), vec3(1, 0, 0), 3.14159265358979323846, 0.5});
  const Screw sh = screw_from_dq(h);
  EXPECT_NEAR(sh.angle, 3.14159265358979323846, 1e-15);
  EXPECT_LE(testing::max_abs_diff(sh.point, vec3(1, 0, 0)), 1e-15 * 4);
}

TEST(Screw, PowIsSmoothAsTheAngleGoesToZero) {
  // d^t for a screw of angle a -> the same screw with t a and t d; compare
  // against the written-out screw, down to angles where sin(a/2) is tiny.
  const vec3 l = glm::normalize(vec3(0.3, -0.2, 0.9)), p(1.0, 2.0, -0.5);
  const vec3 pp = p - glm::dot(p, l) * l;
  for (double angle : {0.0, 1e-300, 1e-15, 1e-9, 1e-5, 0.1, 3.0, 3.14159265358979323846 - 1e-9}) {
    const DualQuat dq = dq_from_screw({l, pp, angle, 0.7});
    for (double t : {0.0, 0.25, 0.5, 1.0, 1.5}) {
      const DualQuat r = dq_pow(dq, t);
      const vec3 x(0.4, -1.0, 2.0);
      EXPECT_LE(testing::max_abs_diff(dq_apply(r, x), screw_apply(l, pp, t * angle, t * 0.7, x)), 1e-13)
          << angle << " " << t;
    }
  }
}

}  // namespace
}  // namespace rotkit::math
