#include "rotkit/math/nearest_rotation.hpp"

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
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
    const Result<mat3> got = nearest_rotation(R * S);
    ASSERT_EQ(got.code(), Code::ok);
    EXPECT_LE(testing::max_abs_diff(*got, R), 1e-13);
    EXPECT_LE(orthonormality_error(*got), 1e-15 * 8);
  }
}

TEST(NearestRotation, RejectsReflectionsAndSingular) {
  mat3 M(1.0);
  M[2][2] = -1.0;
  EXPECT_EQ(nearest_rotation(M).code(), Code::reflection);
  M[2][2] = 0.0;
  EXPECT_EQ(nearest_rotation(M).code(), Code::singular);
  EXPECT_EQ(nearest_rotation(mat3(0.0)).code(), Code::singular);
  EXPECT_EQ(orthonormality_error(mat3(1.0)), 0.0);
}

TEST(NearestRotation, ConditioningNotDeterminantDecides) {
  // M = R (Q^T diag(s) Q): polar factor R. One large scale (det(M / |M|_F) =
  // 1e-14) was refused as singular; det +1e-20 was called a reflection.
  std::mt19937_64 rng(9);
  const mat3 R = matrix_from_quat(testing::random_quat(rng)), Q = matrix_from_quat(testing::random_quat(rng));
  const struct {
    vec3 s;
    Code want;
    double tol;
  } cases[] = {
      {{1e7, 1, 1}, Code::ok, 1e-8},
      {{1, 1e-10, 1e-10}, Code::ok, 1e-5},
      {{1e200, 1e200, 2e200}, Code::ok, 1e-14},
      {{1e-170, 1e-170, 3e-170}, Code::ok, 1e-14},
      {{1, 1e-10, -1e-10}, Code::reflection, 0},
      {{1e7, 1, -1}, Code::reflection, 0},
      {{1, 1, 1e-15}, Code::singular, 0},
      {{1, 1e-15, -1e-15}, Code::singular, 0},
  };
  for (const auto& c : cases) {
    mat3 S(0.0);
    for (int i = 0; i < 3; ++i) S[i][i] = c.s[i];
    const Result<mat3> got = nearest_rotation(R * (glm::transpose(Q) * S * Q));
    EXPECT_EQ(got.code(), c.want) << c.s.x << " " << c.s.y << " " << c.s.z;
    if (c.want == Code::ok && got.ok())
      EXPECT_LE(testing::max_abs_diff(*got, R), c.tol) << c.s.x << " " << c.s.y;
  }
}

}  // namespace
}  // namespace rotkit::math
