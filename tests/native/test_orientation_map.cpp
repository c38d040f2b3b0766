#include "rotkit/geometry/orientation_map.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "testing.hpp"

namespace rotkit::geometry {
namespace {

// A bake of one image; the mesh is set by the test.
struct Bake {
  std::vector<double> uvs, tangents, normals, signs;
  std::vector<std::int32_t> triangles;
  int width = 8, height = 8, margin = 0;
  std::vector<float> pixels;
  std::vector<std::uint8_t> coverage;
  std::size_t zero_area = 0;

  void corner(double u, double v, vec3 t, vec3 n, double s) {
    uvs.insert(uvs.end(), {u, v});
    tangents.insert(tangents.end(), {t.x, t.y, t.z});
    normals.insert(normals.end(), {n.x, n.y, n.z});
    signs.push_back(s);
  }
  OrientationMapJob job() {
    pixels.assign(static_cast<std::size_t>(width) * height * 4, -1.0f);
    coverage.assign(static_cast<std::size_t>(width) * height, 7);
    OrientationMapJob j;
    j.uvs = uvs.data();
    j.tangents = tangents.data();
    j.normals = normals.data();
    j.signs = signs.data();
    j.corners = signs.size();
    j.triangles = triangles.data();
    j.triangle_count = triangles.size() / 3;
    j.width = width;
    j.height = height;
    j.margin = margin;
    j.pixels = pixels.data();
    j.coverage = coverage.data();
    j.zero_area_triangles = &zero_area;
    return j;
  }
  // Texel (i, j) decoded from (x, y, z, w) / 2 + 1/2 to q [w, x, y, z].
  quat texel(int i, int j) const {
    const float* p = pixels.data() + 4 * (static_cast<std::size_t>(j) * width + i);
    return quat(2.0 * p[3] - 1.0, 2.0 * p[0] - 1.0, 2.0 * p[1] - 1.0, 2.0 * p[2] - 1.0);
  }
};

// Columns 0 and 2 of R(q), written out from the quaternion-to-matrix formula.
vec3 column0(const quat& q) {
  return vec3(1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y + q.w * q.z), 2 * (q.x * q.z - q.w * q.y));
}
vec3 column2(const quat& q) {
  return vec3(2 * (q.x * q.z + q.w * q.y), 2 * (q.y * q.z - q.w * q.x), 1 - 2 * (q.x * q.x + q.y * q.y));
}

TEST(OrientationMap, CoversExactlyTheTexelCentresInsideTheTriangle) {
  // The lower-left half u + v <= 1 of the square: texel (i, j) is inside when
  // (i + 1/2) + (j + 1/2) <= 16, i.e. i + j <= 15.
  Bake b;
  b.width = b.height = 16;
  const vec3 t(1, 0, 0), n(0, 0, 1);
  b.corner(0, 0, t, n, 1);
  b.corner(1, 0, t, n, 1);
  b.corner(0, 1, t, n, 1);
  b.triangles = {0, 1, 2};
  ASSERT_TRUE(b.job().Run().ok());
  // Centres with i + j = 15 lie on the hypotenuse itself (either side of rounding).
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      if (i + j != 15) EXPECT_EQ(b.coverage[j * 16 + i], i + j < 15 ? 0 : kTexelEmpty) << i << "," << j;
      // Identity frame everywhere: inside from the mesh (T = X, N = Z), outside the background.
      EXPECT_QUAT_NEAR(b.texel(i, j), quat(1, 0, 0, 0), 1e-7);
    }
}

TEST(OrientationMap, InterpolatesBarycentricallyThenOrthonormalizes) {
  // Normals tilting across the triangle; at texel (i, j) the interpolated
  // normal is the barycentric mix, written out here.
  Bake b;
  b.width = 10;
  b.height = 6;
  const vec3 n0(0, 0, 1), n1(0.6, 0, 0.8), n2(0, -0.6, 0.8);
  const vec3 t0(1, 0, 0), t1(1, 0.2, 0), t2(0.9, 0, 0.3);
  b.corner(0.05, 0.05, t0, n0, 1);
  b.corner(0.95, 0.1, t1, n1, 1);
  b.corner(0.2, 0.9, t2, n2, 1);
  b.triangles = {0, 1, 2};
  ASSERT_TRUE(b.job().Run().ok());
  int checked = 0;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 10; ++i) {
      const double u = (i + 0.5) / 10, v = (j + 0.5) / 6;
      // Barycentrics from the 2x2 system [p1 - p0, p2 - p0] (l1, l2) = p - p0 (Cramer).
      const double ax = 0.9, ay = 0.05, bx = 0.15, by = 0.85, px = u - 0.05, py = v - 0.05;
      const double det = ax * by - bx * ay;
      const double l1 = (px * by - bx * py) / det, l2 = (ax * py - px * ay) / det, l0 = 1 - l1 - l2;
      const bool inside = l0 > 1e-9 && l1 > 1e-9 && l2 > 1e-9;
      if (!inside) continue;
      ++checked;
      EXPECT_EQ(b.coverage[j * 10 + i], 0);
      const vec3 n = glm::normalize(l0 * n0 + l1 * n1 + l2 * n2);
      vec3 t = l0 * t0 + l1 * t1 + l2 * t2;
      t = glm::normalize(t - glm::dot(t, n) * n);
      const quat q = b.texel(i, j);
      EXPECT_LT(testing::max_abs_diff(column2(q), n), 1e-6);
      EXPECT_LT(testing::max_abs_diff(column0(q), t), 1e-6);
      EXPECT_GT(q.w, 0.0);
    }
  EXPECT_GT(checked, 15);
}

TEST(OrientationMap, MirroredTrianglesKeepTheirSignAndRgba8QuantizesIt) {
  Bake b;
  const vec3 t(1, 0, 0), n(0, 0, 1);
  b.corner(0, 0, t, n, -1);  // two of three corners mirrored: the triangle is
  b.corner(1, 0, t, n, -1);
  b.corner(1, 1, t, n, 1);
  b.triangles = {0, 1, 2};
  OrientationMapJob j = b.job();
  j.encoding = TexelEncoding::kRgba8;
  ASSERT_TRUE(j.Run().ok());
  const float* p = b.pixels.data() + 4 * (0 * 8 + 7);  // texel (7, 0): inside
  ASSERT_EQ(b.coverage[7], 0);
  // identity mirrored: w = -1 -> code 0; x, y, z = 0 -> code round(127.5) = 128.
  EXPECT_EQ(p[3], 0.0f);
  EXPECT_EQ(p[0], static_cast<float>(128 / 255.0));
  EXPECT_EQ(p[2], static_cast<float>(128 / 255.0));
}

TEST(OrientationMap, MarginGrowsOnePassPerTexelFromTheFirstFilledNeighbour) {
  Bake b;
  b.width = b.height = 12;
  b.margin = 3;
  const vec3 n(0, 0, 1);
  // A small square island (two triangles) covering texels 5..6 x 5..6, T turned 90 degrees about Z.
  b.corner(5 / 12.0, 5 / 12.0, vec3(0, 1, 0), n, 1);
  b.corner(7 / 12.0, 5 / 12.0, vec3(0, 1, 0), n, 1);
  b.corner(7 / 12.0, 7 / 12.0, vec3(0, 1, 0), n, 1);
  b.corner(5 / 12.0, 7 / 12.0, vec3(0, 1, 0), n, 1);
  b.triangles = {0, 1, 2, 0, 2, 3};
  ASSERT_TRUE(b.job().Run().ok());
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) {
      // Chebyshev distance to the 2 x 2 block of texels 5..6.
      const int d = std::max({5 - i, i - 6, 5 - j, j - 6, 0});
      const std::uint8_t want = d <= 3 ? static_cast<std::uint8_t>(d) : kTexelEmpty;
      EXPECT_EQ(b.coverage[j * 12 + i], want) << i << "," << j;
      const quat q = b.texel(i, j);
      if (d <= 3)  // every grown texel carries the island's frame: T = +Y
        EXPECT_LT(testing::max_abs_diff(column0(q), vec3(0, 1, 0)), 1e-6);
      else
        EXPECT_QUAT_NEAR(q, quat(1, 0, 0, 0), 1e-7);
    }
}

TEST(OrientationMap, NormalMapPerturbsNAndReorthogonalizesT) {
  Bake b;
  b.width = b.height = 4;
  const vec3 t(1, 0, 0), n(0, 0, 1);
  b.corner(0, 0, t, n, 1);
  b.corner(1, 0, t, n, 1);
  b.corner(1, 1, t, n, 1);
  b.corner(0, 1, t, n, 1);
  b.triangles = {0, 1, 2, 0, 2, 3};
  // A constant tangent-space normal tilted toward +T: (0.6, 0, 0.8) as colour (0.8, 0.5, 0.9).
  std::vector<float> nmap(4 * 4 * 3);
  for (std::size_t k = 0; k < nmap.size(); k += 3) {
    nmap[k] = 0.8f;
    nmap[k + 1] = 0.5f;
    nmap[k + 2] = 0.9f;
  }
  OrientationMapJob j = b.job();
  j.normal_map = nmap.data();
  j.normal_map_width = j.normal_map_height = 4;
  j.normal_map_channels = 3;
  ASSERT_TRUE(j.Run().ok());
  const vec3 want_n = glm::normalize(vec3(2 * 0.8f - 1, 0, 2 * 0.9f - 1));
  const vec3 want_t(want_n.z, 0, -want_n.x);  // X made perpendicular to N' (in the XZ plane)
  for (int k = 0; k < 16; ++k) {
    const quat q = b.texel(k % 4, k / 4);
    EXPECT_LT(testing::max_abs_diff(column2(q), want_n), 1e-6);
    EXPECT_LT(testing::max_abs_diff(column0(q), want_t), 1e-6);
  }
}

TEST(OrientationMap, ValidateRejectsBadInputAndCountsZeroAreaTriangles) {
  Bake b;
  const vec3 t(1, 0, 0), n(0, 0, 1);
  b.corner(0.1, 0.1, t, n, 1);
  b.corner(0.5, 0.5, t, n, 1);
  b.corner(0.9, 0.9, t, n, 1);  // collinear: zero area
  b.triangles = {0, 1, 2};
  ASSERT_TRUE(b.job().Run().ok());
  EXPECT_EQ(b.zero_area, 1u);
  for (std::uint8_t c : b.coverage) EXPECT_EQ(c, kTexelEmpty);
  b.triangles = {0, 1, 3};
  EXPECT_EQ(b.job().Validate().code(), Code::out_of_range);
  b.triangles = {0, 1, 2};
  b.signs[1] = 0.5;
  EXPECT_EQ(b.job().Validate().code(), Code::invalid_argument);
  b.signs[1] = 1;
  OrientationMapJob j = b.job();
  j.width = 0;
  EXPECT_EQ(j.Validate().code(), Code::invalid_argument);
  j = b.job();
  j.margin = 255;
  EXPECT_EQ(j.Validate().code(), Code::invalid_argument);
}

}  // namespace
}  // namespace rotkit::geometry
