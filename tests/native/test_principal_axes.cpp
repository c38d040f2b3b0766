#include <vector>

#include "rotkit/geometry/principal_axes.hpp"
#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::geometry {
namespace {

// The 8 corners of a box with sides (4, 2, 1) centered at c, turned by q.
std::vector<double> box_corners(const quat& q, const vec3& c) {
  std::vector<double> P;
  for (double x : {-2.0, 2.0})
    for (double y : {-1.0, 1.0})
      for (double z : {-0.5, 0.5}) {
        const vec3 p = c + math::quat_rotate(q, vec3(x, y, z));
        P.insert(P.end(), {p.x, p.y, p.z});
      }
  return P;
}

TEST(PrincipalAxes, BoxCornersGiveTheBoxAxesVariancesAndBox) {
  // Analytic: the corners' covariance is diag(2^2, 1^2, 0.5^2) in the box frame.
  std::mt19937_64 rng(12);
  const quat q = testing::random_quat(rng);
  const vec3 c(10.0, -3.0, 7.0);
  const std::vector<double> P = box_corners(q, c);
  const PrincipalAxes r = testing::value_of(principal_axes(P.data(), nullptr, 8));
  EXPECT_LE(glm::length(r.center - c), 1e-13);
  EXPECT_NEAR(r.variances.x, 4.0, 1e-13);
  EXPECT_NEAR(r.variances.y, 1.0, 1e-13);
  EXPECT_NEAR(r.variances.z, 0.25, 1e-13);
  EXPECT_GE(r.orientation.w, 0.0);
  const mat3 R = math::matrix_from_quat(r.orientation), want = math::matrix_from_quat(q);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(glm::dot(R[a], want[a])), 1.0, 1e-12) << a;
  EXPECT_LE(testing::max_abs_diff(r.box_size, vec3(4.0, 2.0, 1.0)), 1e-12);
  EXPECT_LE(glm::length(r.box_center - c), 1e-12);
}

TEST(PrincipalAxes, WeightsMoveTheCenterAndBadWeightsAreRefused) {
  const double P[6] = {0, 0, 0, 4, 0, 0};
  const double w[2] = {3.0, 1.0};
  const PrincipalAxes r = testing::value_of(principal_axes(P, w, 2));
  EXPECT_NEAR(r.center.x, 1.0, 1e-15);     // (3 * 0 + 1 * 4) / 4
  EXPECT_NEAR(r.variances.x, 3.0, 1e-14);  // (3 * 1 + 1 * 9) / 4
  const double negative[2] = {1.0, -1.0}, zero[2] = {0.0, 0.0};
  const Result<PrincipalAxes> n = principal_axes(P, negative, 2);
  EXPECT_EQ(n.code(), Code::invalid_argument);
  EXPECT_EQ(n.message(), "argument 'weights' has a negative value at 1");
  EXPECT_EQ(principal_axes(P, zero, 2).message(), "argument 'weights' sums to zero");
  EXPECT_EQ(principal_axes(P, nullptr, 0).code(), Code::invalid_argument);
}

}  // namespace
}  // namespace rotkit::geometry
