// Pins the boundary conventions of rotkit/conventions.hpp.
#include "rotkit/conventions.hpp"

#include <cstring>

#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

TEST(Conventions, GlmQuatConstructorIsWFirstButMemoryIsXyzw) {
  const quat q(1.0, 2.0, 3.0, 4.0);  // w, x, y, z
  EXPECT_EQ(q.w, 1.0);
  EXPECT_EQ(q.x, 2.0);
  double mem[4];
  std::memcpy(mem, &q, sizeof mem);
  // Memory order is x, y, z, w: never copy a glm::dquat as a [w, x, y, z] array.
  EXPECT_EQ(mem[0], 2.0);
  EXPECT_EQ(mem[3], 1.0);
  double wxyz[4];
  quat_to_wxyz(q, wxyz);
  EXPECT_EQ(wxyz[0], 1.0);
  EXPECT_EQ(wxyz[3], 4.0);
  EXPECT_EQ(quat_from_wxyz(wxyz), q);
}

TEST(Conventions, RowMajorArraysMapToColumnMajorGlm) {
  const double a[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};  // rows (1 2 3), (4 5 6), (7 8 9)
  const mat3 m = mat3_from_rowmajor(a);
  EXPECT_EQ(m[0][1], 4.0);  // column 0, row 1
  EXPECT_EQ((m * vec3(1, 0, 0)).y, 4.0);  // column vectors: M e_x is column 0
  double back[9];
  mat3_to_rowmajor(m, back);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(back[i], a[i]);
}

TEST(Conventions, HamiltonProductIjIsK) {
  const quat i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  EXPECT_EQ(i * j, k);
  EXPECT_EQ(j * i, -k);
}

TEST(Conventions, ActiveRotationAboutZTakesXToY) {
  const double h = std::sqrt(0.5);
  const quat qz(h, 0, 0, h);  // +90 degrees about Z
  const vec3 v = matrix_from_quat(qz) * vec3(1, 0, 0);
  EXPECT_NEAR(v.x, 0.0, 1e-15);
  EXPECT_NEAR(v.y, 1.0, 1e-15);
  // Composition: q2 * q1 applies q1 first, like R2 * R1.
  const quat qx(h, h, 0, 0);
  const mat3 R = matrix_from_quat(qz) * matrix_from_quat(qx);
  EXPECT_LE(testing::max_abs_diff(R, matrix_from_quat(qz * qx)), 1e-15);
}

}  // namespace
}  // namespace rotkit::math
