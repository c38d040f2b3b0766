// MikkTSpace tangents against closed forms: on a planar mesh with an affine UV map uv = A p + b
// every triangle's first-order tangent is the direction of dp/du, the first column of A^-1, and
// the sign is that of det A (the normal +Z); mirrored halves meet at a seam; a degenerate triangle
// takes its vertex's tangent; bad input gives the documented codes. Blender's own calc_tangents
// is the oracle for curved meshes (tests/blender/test_mikktspace.py).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "rotkit/geometry/mikktspace.hpp"

using namespace rotkit;
using namespace rotkit::geometry;

namespace {

struct TestMesh {
  std::vector<float> positions, normals, uvs;
  std::vector<std::int32_t> corner_verts, sizes;
  void add_face(std::initializer_list<std::int32_t> verts) {
    for (const std::int32_t v : verts) corner_verts.push_back(v);
    sizes.push_back(static_cast<std::int32_t>(verts.size()));
  }
  // Normals +Z, UVs from the affine map of each corner's vertex (x, y).
  void affine_uvs(const double a[2][2], const double b[2]) {
    normals.clear();
    uvs.clear();
    for (const std::int32_t v : corner_verts) {
      const double x = positions[3 * v], y = positions[3 * v + 1];
      uvs.push_back(static_cast<float>(a[0][0] * x + a[0][1] * y + b[0]));
      uvs.push_back(static_cast<float>(a[1][0] * x + a[1][1] * y + b[1]));
      normals.insert(normals.end(), {0.0f, 0.0f, 1.0f});
    }
  }
  Status run(std::vector<float>* t, std::vector<float>* s) const {
    t->assign(3 * corner_verts.size(), 0.0f);
    s->assign(corner_verts.size(), 0.0f);
    return mikktspace_tangents(positions.data(), positions.size() / 3, corner_verts.data(), corner_verts.size(),
                               sizes.data(), sizes.size(), normals.data(), uvs.data(), t->data(), s->data());
  }
};

// An n by n grid of vertices on z = 0, jittered inside the plane; quads, with every third cell
// split into two triangles.
TestMesh planar_grid(int n, std::mt19937_64& rng) {
  TestMesh m;
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool edge = i == 0 || j == 0 || i == n - 1 || j == n - 1;
      m.positions.push_back(static_cast<float>(i + (edge ? 0.0 : jitter(rng))));
      m.positions.push_back(static_cast<float>(j + (edge ? 0.0 : jitter(rng))));
      m.positions.push_back(0.0f);
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const std::int32_t a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      if ((i + j) % 3 == 0) {
        m.add_face({a, b, c});
        m.add_face({a, c, d});
      } else {
        m.add_face({a, b, c, d});
      }
    }
  return m;
}

// Largest angle between each corner's tangent and `want` (unit), and whether all signs are `sign`.
double worst_angle(const std::vector<float>& t, const std::vector<float>& s, const double want[3], double sign,
                   bool* signs_ok) {
  double worst = 0.0;
  *signs_ok = true;
  for (std::size_t c = 0; c < s.size(); ++c) {
    const double x = t[3 * c], y = t[3 * c + 1], z = t[3 * c + 2];
    const double len = std::sqrt(x * x + y * y + z * z);
    const double cx = y * want[2] - z * want[1], cy = z * want[0] - x * want[2], cz = x * want[1] - y * want[0];
    const double ang = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), x * want[0] + y * want[1] + z * want[2]);
    worst = std::max(worst, ang);
    if (std::abs(len - 1.0) > 1e-5) worst = std::max(worst, 1.0);  // not unit: fail loudly
    if (s[c] != sign) *signs_ok = false;
  }
  return worst;
}

// Unit first column of A^-1 (the direction of dp/du) for a 2x2 A, as a 3-vector in z = 0.
void dp_du(const double a[2][2], double out[3]) {
  const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  const double x = a[1][1] / det, y = -a[1][0] / det;
  const double len = std::hypot(x, y);
  out[0] = x / len;
  out[1] = y / len;
  out[2] = 0.0;
}

}  // namespace

TEST(MikkTSpace, AffineUvMapGivesTheClosedFormTangent) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    double a[2][2] = {{coef(rng), coef(rng)}, {coef(rng), coef(rng)}};
    const double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if (std::abs(det) < 0.2) continue;
    const double b[2] = {coef(rng), coef(rng)};
    TestMesh m = planar_grid(9, rng);
    m.affine_uvs(a, b);
    std::vector<float> t, s;
    ASSERT_TRUE(m.run(&t, &s).ok());
    double want[3];
    dp_du(a, want);
    bool signs_ok = false;
    const double worst = worst_angle(t, s, want, det > 0 ? 1.0 : -1.0, &signs_ok);
    EXPECT_LT(worst, 2e-5) << "trial " << trial << " det " << det;
    EXPECT_TRUE(signs_ok) << "trial " << trial << " det " << det;
  }
}

TEST(MikkTSpace, MirroredHalvesMeetAtASeam) {
  // A strip x in [-3, 3], UV u = |x| (mirrored about x = 0, the seam's corners share UV u = 0), v = y.
  TestMesh m;
  const int nx = 7, ny = 3;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.positions.insert(m.positions.end(), {float(i - 3), float(j), 0.0f});
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::int32_t a = j * nx + i;
      m.add_face({a, a + 1, a + nx + 1, a + nx});
    }
  for (const std::int32_t v : m.corner_verts) {
    m.uvs.push_back(std::abs(m.positions[3 * v]));
    m.uvs.push_back(m.positions[3 * v + 1]);
    m.normals.insert(m.normals.end(), {0.0f, 0.0f, 1.0f});
  }
  std::vector<float> t, s;
  ASSERT_TRUE(m.run(&t, &s).ok());
  for (std::size_t f = 0; f < m.sizes.size(); ++f) {
    // A face's side: its corners' mean x.
    double mean = 0.0;
    for (int k = 0; k < 4; ++k) mean += m.positions[3 * m.corner_verts[4 * f + k]];
    const double side = mean > 0 ? 1.0 : -1.0;  // right half: u = x (T = +X, sign +1); left: u = -x
    for (int k = 0; k < 4; ++k) {
      const std::size_t c = 4 * f + k;
      EXPECT_NEAR(t[3 * c], side, 1e-6) << "corner " << c;
      EXPECT_NEAR(t[3 * c + 1], 0.0, 1e-6) << "corner " << c;
      EXPECT_EQ(s[c], side) << "corner " << c;
    }
  }
}

TEST(MikkTSpace, TangentIsProjectedIntoTheCornerNormalsPlane) {
  // A flat square with tilted corner normals: each corner's tangent is dp/du = +X minus its part
  // along that corner's normal, normalized.
  TestMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  m.add_face({0, 1, 2, 3});
  const double tilt[4][3] = {{0.3, 0.1, 1.0}, {-0.2, 0.4, 1.0}, {0.5, -0.3, 1.0}, {0.0, 0.0, 1.0}};
  for (int c = 0; c < 4; ++c) {
    const double len = std::sqrt(tilt[c][0] * tilt[c][0] + tilt[c][1] * tilt[c][1] + tilt[c][2] * tilt[c][2]);
    for (int k = 0; k < 3; ++k) m.normals.push_back(static_cast<float>(tilt[c][k] / len));
    m.uvs.push_back(m.positions[3 * c]);
    m.uvs.push_back(m.positions[3 * c + 1]);
  }
  std::vector<float> t, s;
  ASSERT_TRUE(m.run(&t, &s).ok());
  for (int c = 0; c < 4; ++c) {
    const double* n = &tilt[c][0];
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double nx = n[0] / len, ny = n[1] / len, nz = n[2] / len;
    double w[3] = {1.0 - nx * nx, -nx * ny, -nx * nz};
    const double wl = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t[3 * c + k], w[k] / wl, 1e-6) << "corner " << c;
    EXPECT_EQ(s[c], 1.0f);
  }
}

TEST(MikkTSpace, DegenerateTriangleTakesItsVertexsTangent) {
  // Two triangles of a square (u = x, v = y) and a third triangle with two corners at one
  // position, sharing (position, normal, UV) with the square's corner 2: its corners there take
  // the square's tangent (+X, sign +1), not the default.
  TestMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0};  // vertex 4 duplicates vertex 2
  m.add_face({0, 1, 2});
  m.add_face({0, 2, 3});
  m.add_face({2, 4, 1});  // degenerate: vertices 2 and 4 coincide
  const double a[2][2] = {{0.0, 1.0}, {1.0, 0.0}};  // u = y, v = x: dp/du = +Y, mirrored (sign -1)
  const double b[2] = {0.0, 0.0};
  m.affine_uvs(a, b);
  std::vector<float> t, s;
  ASSERT_TRUE(m.run(&t, &s).ok());
  for (std::size_t c = 0; c < 9; ++c) {
    EXPECT_NEAR(t[3 * c], 0.0, 1e-6) << "corner " << c;
    EXPECT_NEAR(t[3 * c + 1], 1.0, 1e-6) << "corner " << c;
    EXPECT_EQ(s[c], -1.0f) << "corner " << c;
  }
}

TEST(MikkTSpace, BadInputGivesItsCode) {
  TestMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0};
  m.add_face({0, 1, 2, 3, 4});
  const double a[2][2] = {{1.0, 0.0}, {0.0, 1.0}};
  const double b[2] = {0.0, 0.0};
  m.affine_uvs(a, b);
  std::vector<float> t, s;
  EXPECT_EQ(m.run(&t, &s).code(), Code::bad_topology);  // a pentagon
  m.sizes = {3, 3};
  EXPECT_EQ(m.run(&t, &s).code(), Code::invalid_argument);  // 6 corners named, 5 given
  m.sizes = {3};
  m.corner_verts = {0, 1, 2};
  m.affine_uvs(a, b);
  m.corner_verts[2] = 7;  // past the 5 vertices
  EXPECT_EQ(m.run(&t, &s).code(), Code::out_of_range);
  m.corner_verts = {0, 1, 2};
  m.affine_uvs(a, b);
  m.uvs[3] = std::nanf("");
  EXPECT_EQ(m.run(&t, &s).code(), Code::non_finite);
  // Two triangles, the first bad corner in corner order is named, whichever its problem.
  m.sizes = {3, 3};
  m.corner_verts = {0, 1, 2, 0, 2, 3};
  m.affine_uvs(a, b);
  m.uvs[2 * 1] = std::nanf("");  // corner 1: NaN UV
  m.corner_verts[4] = -1;        // corner 4: out of range
  Status st = m.run(&t, &s);
  EXPECT_EQ(st.code(), Code::non_finite);
  EXPECT_NE(st.message().find("corner 1 "), std::string::npos) << st.message();
  m.corner_verts = {0, 1, 2, 0, 2, 3};
  m.affine_uvs(a, b);
  m.corner_verts[4] = 9;  // corner 4 out of range, corner 5's normal infinite
  m.normals[3 * 5] = INFINITY;
  st = m.run(&t, &s);
  EXPECT_EQ(st.code(), Code::out_of_range);
  EXPECT_NE(st.message().find("corner 4 "), std::string::npos) << st.message();
}

TEST(MikkTSpace, BuffersKeptOrFreedBetweenCallsGiveTheSameTangents) {
  // A mesh past the kept-buffer size (freed after its call), then smaller ones reusing the kept
  // buffers of different sizes: each still gives the closed form. (Float32 coordinates up to 300
  // with unit edges round 300 times coarser relative to the edges than at the origin: 1e-4 rad.)
  std::mt19937_64 rng(11);
  const double a[2][2] = {{0.7, -1.1}, {0.4, 0.9}};
  const double b[2] = {0.25, -0.5};
  double want[3];
  dp_du(a, want);
  for (const int n : {300, 40, 9, 40}) {
    TestMesh m = planar_grid(n, rng);
    m.affine_uvs(a, b);
    std::vector<float> t, s;
    ASSERT_TRUE(m.run(&t, &s).ok());
    bool signs_ok = false;
    EXPECT_LT(worst_angle(t, s, want, 1.0, &signs_ok), 1e-4) << "n " << n;
    EXPECT_TRUE(signs_ok) << "n " << n;
  }
}
