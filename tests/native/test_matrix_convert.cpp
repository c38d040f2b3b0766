#include "rotkit/math/matrix_convert.hpp"

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(MatrixConvert, ScaledAndShearedMatricesGiveTheRotation) {
  std::mt19937_64 rng(19);
  for (int i = 0; i < 500; ++i) {
    const quat q = testing::random_quat(rng);
    mat3 M = matrix_from_quat(q) * 2.5;
    Result<quat> got = quat_from_matrix_any(M);
    ASSERT_EQ(got.code(), Code::ok);
    EXPECT_QUAT_NEAR(*got, q, 1e-14);
    M = matrix_from_quat(q);
    M[0][1] += 1e-7;  // slightly non-orthogonal
    got = quat_from_matrix_any(M);
    ASSERT_EQ(got.code(), Code::ok);
    EXPECT_QUAT_NEAR(*got, q, 1e-6);
  }
  mat3 reflect(1.0);
  reflect[1][1] = -1.0;
  EXPECT_EQ(quat_from_matrix_any(reflect).code(), Code::reflection);
}

TEST(MatrixConvert, DualQuatMatrixRoundTrip) {
  std::mt19937_64 rng(20);
  for (int i = 0; i < 500; ++i) {
    const DualQuat d = dq_from_transform(testing::random_quat(rng), testing::random_vec(rng, 4.0));
    const mat4 M = matrix_from_dq(d);
    const Result<DualQuat> converted = dq_from_matrix(M);
    ASSERT_EQ(converted.code(), Code::ok);
    const DualQuat& back = *converted;
    const double s = glm::dot(back.real, d.real) < 0 ? -1.0 : 1.0;
    EXPECT_LE(glm::length(back.real * s - d.real) + glm::length(back.dual * s - d.dual), 1e-14);
  }
  mat4 P(1.0);
  P[2][3] = 0.5;  // row 3, column 2: projective
  EXPECT_EQ(dq_from_matrix(P).code(), Code::not_affine);
}

TEST(MatrixConvert, AffineCheckAndTheOrderOfTheRefusals) {
  EXPECT_TRUE(check_affine(mat4(1.0)).ok());
  mat4 P(1.0);
  P[0][3] = 1e-11;  // row 3 off by more than 1e-12
  EXPECT_EQ(check_affine(P).code(), Code::not_affine);
  P[0][3] = 1e-13;
  EXPECT_TRUE(check_affine(P).ok());
  // Not affine is named before the block's problems; a singular and a mirrored block.
  mat4 M(1.0);
  M[1][1] = 0.0;
  EXPECT_EQ(dq_from_matrix(M).code(), Code::singular);
  M[0][3] = 0.5;
  EXPECT_EQ(dq_from_matrix(M).code(), Code::not_affine);
  mat4 F(1.0);
  F[2][2] = -2.0;
  EXPECT_EQ(dq_from_matrix(F).code(), Code::reflection);
  EXPECT_EQ(quat_from_matrix_any(mat3(0.0)).code(), Code::singular);
}

}  // namespace
}  // namespace rotkit::math
