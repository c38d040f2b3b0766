#include "rotkit/math/nearest_rotation.hpp"

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit {
namespace {

TEST(NearestRotation, RemovesScaleAndKeepsRotation) {
  std::mt19937_64 rng(8);
  for (int i = 0; i < 500; ++i) {
    const mat3 R = matrix_from_quat(testing::random_quat(rng));
    mat3 S(0.0);
    S[0][0] = 0.01;
    S[1][1] = 5.0;
    S[2][2] = 300.0;
    // M = R S: polar factor R exactly (S is symmetric positive definite).
    mat3 got;
    ASSERT_EQ(nearest_rotation(R * S, &got), MatrixIssue::ok);
    EXPECT_LE(testing::max_abs_diff(got, R), 1e-13);
    EXPECT_LE(orthonormality_error(got), 1e-15 * 8);
  }
}

TEST(NearestRotation, RejectsReflectionsAndSingular) {
  mat3 R;
  mat3 M(1.0);
  M[2][2] = -1.0;
  EXPECT_EQ(nearest_rotation(M, &R), MatrixIssue::reflection);
  M[2][2] = 0.0;
  EXPECT_EQ(nearest_rotation(M, &R), MatrixIssue::singular);
  EXPECT_EQ(nearest_rotation(mat3(0.0), &R), MatrixIssue::singular);
  EXPECT_EQ(orthonormality_error(mat3(1.0)), 0.0);
}

}  // namespace
}  // namespace rotkit
