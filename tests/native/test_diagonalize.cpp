#include "rotkit/math/diagonalize.hpp"

#include <algorithm>

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

mat3 reconstruct(const Eigen3& e) {
  const mat3 R = matrix_from_quat(e.orientation);
  mat3 D(0.0);
  for (int i = 0; i < 3; ++i) D[i][i] = e.values[i];
  return R * D * glm::transpose(R);
}

double norm_max(const mat3& m) { return testing::max_abs_diff(m, mat3(0.0)); }

TEST(Diagonalize, KnownRotatedDiagonal) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    const quat q = testing::random_quat(rng);
    const mat3 R = matrix_from_quat(q);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    double l[3] = {u(rng), u(rng), u(rng)};
    mat3 D(0.0);
    for (int i = 0; i < 3; ++i) D[i][i] = l[i];
    const mat3 S = R * D * glm::transpose(R);
    const Eigen3 e = diagonalize(S);
    std::sort(l, l + 3, [](double a, double b) { return a > b; });
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(e.values[i], l[i], 1e-12 * 10.0);
    EXPECT_LE(testing::max_abs_diff(reconstruct(e), S), 1e-12 * norm_max(S));
    EXPECT_GE(e.orientation.w, 0.0);
    EXPECT_NEAR(glm::length(e.orientation), 1.0, 1e-14);
    EXPECT_GT(glm::determinant(matrix_from_quat(e.orientation)), 0.0);
    EXPECT_LE(e.sweeps, 64);
  }
}

TEST(Diagonalize, RepeatedEigenvaluesReconstruct) {
  std::mt19937_64 rng(11);
  const double cases[][3] = {{2, 2, 2}, {3, 3, 1}, {5, 1, 1}, {0, 0, 0}, {1e-300, 1e-300, 2e-300}};
  for (const auto& l : cases) {
    const mat3 R = matrix_from_quat(testing::random_quat(rng));
    mat3 D(0.0);
    for (int i = 0; i < 3; ++i) D[i][i] = l[i];
    const mat3 S = R * D * glm::transpose(R);
    const Eigen3 e = diagonalize(S);
    const double scale = std::max(norm_max(S), 1e-300);
    EXPECT_LE(testing::max_abs_diff(reconstruct(e), S), 1e-12 * scale) << l[0] << " " << l[1] << " " << l[2];
    EXPECT_GE(e.values[0], e.values[1]);
    EXPECT_GE(e.values[1], e.values[2]);
  }
}

TEST(Diagonalize, UsesOnlyTheSymmetricPart) {
  mat3 S(0.0);
  S[0][0] = 2;
  S[1][1] = 1;
  S[2][2] = 0;
  S[1][0] = 1;   // row 0, col 1
  S[0][1] = -1;  // row 1, col 0: antisymmetric part cancels
  const Eigen3 e = diagonalize(S);
  EXPECT_NEAR(e.values[0], 2.0, 1e-15);
  EXPECT_NEAR(e.values[1], 1.0, 1e-15);
  EXPECT_NEAR(e.values[2], 0.0, 1e-15);
}

TEST(QuatFromMatrix, RoundTripsEveryBranch) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 10000; ++trial) {
    quat q = testing::random_quat(rng);
    if (trial % 4 == 1) q = glm::normalize(quat(1e-9, 1, 0, 0) * q);  // angle near pi
    const quat back = quat_from_matrix(matrix_from_quat(q));
    EXPECT_QUAT_NEAR(back, q, 1e-14);
    EXPECT_GE(back.w, 0.0);
  }
}

}  // namespace
}  // namespace rotkit::math

namespace rotkit::math {
namespace {

// The written-out q * (ch + sh e_k) in diagonalize must equal GLM's product:
// checked through the result, against a frame built with GLM products only.
TEST(Diagonalize, AxisAlignedRotationsAccumulateLikeGlmProducts) {
  const double h = 0.3;
  for (int k = 0; k < 3; ++k) {
    quat jr(std::cos(h), 0.0, 0.0, 0.0);
    jr[k] = std::sin(h);
    const quat q = quat(0.9, 0.1, -0.3, 0.2) * jr;
    const mat3 R = matrix_from_quat(q);
    mat3 D(0.0);
    D[0][0] = 3.0;
    D[1][1] = 2.0;
    D[2][2] = 1.0;
    const Eigen3 e = diagonalize(R * D * glm::transpose(R));
    EXPECT_NEAR(e.values[0], 3.0, 1e-14);
    EXPECT_NEAR(e.values[2], 1.0, 1e-14);
    const mat3 Rq = matrix_from_quat(e.orientation);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(std::abs(glm::dot(Rq[c], R[c])), 1.0, 1e-13);
  }
}

}  // namespace
}  // namespace rotkit::math
