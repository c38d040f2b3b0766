#include "rotkit/math/matrix_convert.hpp"

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit {
namespace {

TEST(MatrixConvert, ScaledAndShearedMatricesGiveTheRotation) {
  std::mt19937_64 rng(19);
  for (int i = 0; i < 500; ++i) {
    const quat q = testing::random_quat(rng);
    mat3 M = matrix_from_quat(q) * 2.5;
    quat got;
    ASSERT_EQ(quat_from_matrix_any(M, &got), MatrixIssue::ok);
    EXPECT_QUAT_NEAR(got, q, 1e-14);
    M = matrix_from_quat(q);
    M[0][1] += 1e-7;  // slightly non-orthogonal
    ASSERT_EQ(quat_from_matrix_any(M, &got), MatrixIssue::ok);
    EXPECT_QUAT_NEAR(got, q, 1e-6);
  }
  mat3 reflect(1.0);
  reflect[1][1] = -1.0;
  quat q;
  EXPECT_EQ(quat_from_matrix_any(reflect, &q), MatrixIssue::reflection);
}

TEST(MatrixConvert, DualQuatMatrixRoundTrip) {
  std::mt19937_64 rng(20);
  for (int i = 0; i < 500; ++i) {
    const DualQuat d = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng, 4.0));
    const mat4 M = matrix_from_dq(d);
    DualQuat back;
    ASSERT_EQ(dq_from_matrix(M, &back), AffineIssue::ok);
    const double s = glm::dot(back.real, d.real) < 0 ? -1.0 : 1.0;
    EXPECT_LE(glm::length(back.real * s - d.real) + glm::length(back.dual * s - d.dual), 1e-14);
  }
  mat4 P(1.0);
  P[2][3] = 0.5;  // row 3, column 2: projective
  DualQuat d;
  EXPECT_EQ(dq_from_matrix(P, &d), AffineIssue::not_affine);
}

}  // namespace
}  // namespace rotkit
