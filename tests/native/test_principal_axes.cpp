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

TEST(PrincipalAxes, OneOrCoincidentPointsAreRefusedSayingNoAxisIsDefined) {
  const double one[3] = {1, 2, 3};
  const Result<PrincipalAxes> a = principal_axes(one, nullptr, 1);
  EXPECT_EQ(a.code(), Code::invalid_argument);
  EXPECT_EQ(a.message(), "a single point: no axis is defined (needs points that span a line)");
  const double same[9] = {1, 2, 3, 1, 2, 3, 1, 2, 3};
  EXPECT_EQ(principal_axes(same, nullptr, 3).message(), "all 3 points are at the same position: no axis is defined");
  // Only the points that count: a zero-weight point elsewhere does not make an axis.
  const double P[9] = {1, 2, 3, 1, 2, 3, 5, 0, 0};
  const double w[3] = {1, 2, 0};
  EXPECT_EQ(principal_axes(P, w, 3).message(),
            "all 2 points of positive weight are at the same position: no axis is defined");
  const double w1[3] = {0, 0, 1};
  EXPECT_EQ(principal_axes(P, w1, 3).message(), "only one point has a positive weight: no axis is defined");
  EXPECT_EQ(principal_axes(P, nullptr, 3, -1.0).code(), Code::invalid_argument);
  EXPECT_EQ(principal_axes(P, nullptr, 3, 1.0).code(), Code::invalid_argument);
}

TEST(PrincipalAxes, DefinedAxesFollowTheRepeatedVariances) {
  // Analytic cases: which variances coincide is known from the shapes.
  const auto run = [](const std::vector<double>& P) {
    return testing::value_of(principal_axes(P.data(), nullptr, P.size() / 3));
  };
  std::mt19937_64 rng(7);
  const quat q = testing::random_quat(rng);
  const auto turn = [&](std::vector<vec3> pts) {
    std::vector<double> out;
    for (const vec3& p : pts) {
      const vec3 t = math::quat_rotate(q, p) + vec3(3, -1, 2);
      out.insert(out.end(), {t.x, t.y, t.z});
    }
    return out;
  };
  // Two points: a line; only the long axis, along the line.
  const PrincipalAxes two = run(turn({vec3(-1, 0, 0), vec3(2, 0, 0)}));
  EXPECT_EQ(two.dimension, 1);
  EXPECT_TRUE(two.defined[0]);
  EXPECT_FALSE(two.defined[1]);
  EXPECT_FALSE(two.defined[2]);
  EXPECT_NEAR(std::abs(glm::dot(math::matrix_from_quat(two.orientation)[0], math::quat_rotate(q, vec3(1, 0, 0)))),
              1.0, 1e-12);
  // Collinear, unevenly spaced.
  const PrincipalAxes line = run(turn({vec3(0, 0, 0), vec3(0.5, 0, 0), vec3(3, 0, 0), vec3(-7, 0, 0)}));
  EXPECT_EQ(line.dimension, 1);
  EXPECT_EQ(line.defined, (std::array<bool, 3>{true, false, false}));
  // A rectangle: coplanar, distinct in-plane variances: every axis, the normal the short one.
  const PrincipalAxes rect = run(turn({vec3(-2, -1, 0), vec3(2, -1, 0), vec3(2, 1, 0), vec3(-2, 1, 0)}));
  EXPECT_EQ(rect.dimension, 2);
  EXPECT_EQ(rect.defined, (std::array<bool, 3>{true, true, true}));
  EXPECT_NEAR(std::abs(glm::dot(math::matrix_from_quat(rect.orientation)[2], math::quat_rotate(q, vec3(0, 0, 1)))),
              1.0, 1e-12);
  EXPECT_LE(rect.box_size.z, 1e-12);
  // A square: coplanar, equal in-plane variances: only the normal.
  const PrincipalAxes square = run(turn({vec3(-1, -1, 0), vec3(1, -1, 0), vec3(1, 1, 0), vec3(-1, 1, 0)}));
  EXPECT_EQ(square.dimension, 2);
  EXPECT_EQ(square.defined, (std::array<bool, 3>{false, false, true}));
  EXPECT_NEAR(std::abs(glm::dot(math::matrix_from_quat(square.orientation)[2], math::quat_rotate(q, vec3(0, 0, 1)))),
              1.0, 1e-12);
  // A box with a square cross-section (4 x 1 x 1): the long axis only.
  std::vector<vec3> prism, cube;
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0})
      for (double z : {-1.0, 1.0}) {
        prism.push_back(vec3(4 * x, y, z));
        cube.push_back(vec3(x, y, z));
      }
  const PrincipalAxes rod = run(turn(prism));
  EXPECT_EQ(rod.dimension, 3);
  EXPECT_EQ(rod.defined, (std::array<bool, 3>{true, false, false}));
  // A flat box (4 x 4 x 1): the short axis only. A cube: none.
  std::vector<vec3> slab;
  for (const vec3& c : cube) slab.push_back(vec3(4 * c.x, 4 * c.y, c.z));
  EXPECT_EQ(run(turn(slab)).defined, (std::array<bool, 3>{false, false, true}));
  const PrincipalAxes box = run(turn(cube));
  EXPECT_EQ(box.dimension, 3);
  EXPECT_EQ(box.defined, (std::array<bool, 3>{false, false, false}));
  // The 4 x 2 x 1 box: all defined. The tolerance decides near-ties: 4 x 1 x 0.999.
  EXPECT_EQ(run(box_corners(q, vec3(0))).defined, (std::array<bool, 3>{true, true, true}));
  std::vector<vec3> near;
  for (const vec3& c : cube) near.push_back(vec3(4 * c.x, c.y, 0.999 * c.z));
  const std::vector<double> N = turn(near);
  EXPECT_EQ(testing::value_of(principal_axes(N.data(), nullptr, 8)).defined, (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(testing::value_of(principal_axes(N.data(), nullptr, 8, 1e-3)).defined,
            (std::array<bool, 3>{true, false, false}));
}

}  // namespace
}  // namespace rotkit::geometry
