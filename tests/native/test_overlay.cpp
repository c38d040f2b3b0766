// Overlay line builders against independent constructions (GLM's quaternion
// rotation, explicit corner enumeration).
#include <algorithm>
#include <cmath>
#include <vector>

#include "rotkit/geometry/overlay.hpp"
#include "testing.hpp"

namespace rotkit::geometry {
namespace {

using rotkit::testing::random_quat;

vec3 vertex(const std::vector<float>& pos, std::size_t v) { return vec3(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]); }

void expect_color(const std::vector<float>& col, std::size_t v, const float* rgba) {
  for (int k = 0; k < 4; ++k) EXPECT_EQ(col[4 * v + k], rgba[k]) << "vertex " << v << " channel " << k;
}

void expect_near(const vec3& a, const vec3& b, double tol) {
  EXPECT_LE(glm::length(a - b), tol) << "(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y
                                     << ", " << b.z << ")";
}

TEST(Overlay, TriadsFromMatricesFollowColumnsAndSize) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  const std::size_t n = 20;
  std::vector<double> m(16 * n);
  for (double& x : m) x = u(rng);
  for (std::size_t i = 0; i < n; ++i) {  // affine: last row 0 0 0 1
    m[16 * i + 12] = m[16 * i + 13] = m[16 * i + 14] = 0.0;
    m[16 * i + 15] = 1.0;
  }
  const double size = 0.75;
  const AxisColors colors = default_axis_colors();
  for (bool normalize : {true, false}) {
    std::vector<float> pos(3 * kTriadVertices * n), col(4 * kTriadVertices * n);
    triad_lines_from_matrices(m.data(), n, Strided{&size, 0}, normalize, colors, pos.data(), col.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double* a = &m[16 * i];  // row-major: a[row * 4 + col]
      const vec3 origin(a[3], a[7], a[11]);
      for (int ax = 0; ax < 3; ++ax) {
        vec3 column(a[ax], a[4 + ax], a[8 + ax]);
        if (normalize) column /= glm::length(column);
        const std::size_t v = kTriadVertices * i + 2 * ax;
        expect_near(vertex(pos, v), origin, 1e-5);
        expect_near(vertex(pos, v + 1), origin + size * column, 1e-5);
        expect_color(col, v, colors.rgba[ax]);
        expect_color(col, v + 1, colors.rgba[ax]);
      }
    }
  }
}

TEST(Overlay, TriadsFromQuatsMatchQuaternionRotationOfTheBasis) {
  std::mt19937_64 rng(11);
  const std::size_t n = 50;
  std::vector<double> origins(3 * n), quats(4 * n), sizes(n);
  std::vector<quat> qs;
  for (std::size_t i = 0; i < n; ++i) {
    const quat q = random_quat(rng);
    qs.push_back(q);
    // Scaled by 3: the builder normalizes.
    quats[4 * i] = 3 * q.w, quats[4 * i + 1] = 3 * q.x, quats[4 * i + 2] = 3 * q.y, quats[4 * i + 3] = 3 * q.z;
    origins[3 * i] = double(i), origins[3 * i + 1] = -2.0, origins[3 * i + 2] = 0.5 * i;
    sizes[i] = 0.1 * (i + 1);
  }
  std::vector<float> pos(3 * kTriadVertices * n), col(4 * kTriadVertices * n);
  ASSERT_TRUE(triad_lines_from_quats(origins.data(), quats.data(), n, Strided{sizes.data(), 1},
                                     default_axis_colors(), pos.data(), col.data())
                  .ok());
  const vec3 basis[3] = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
  for (std::size_t i = 0; i < n; ++i)
    for (int ax = 0; ax < 3; ++ax) {
      const vec3 o = vec3_from(&origins[3 * i]);
      const vec3 d = qs[i] * basis[ax];  // GLM's q v q^-1, independent of matrix_from_quat
      expect_near(vertex(pos, kTriadVertices * i + 2 * ax + 1), o + sizes[i] * d, 1e-5);
      // Red, green, blue for X, Y, Z.
      EXPECT_EQ(col[4 * (kTriadVertices * i + 2 * ax) + ax], 1.0f);
    }
}

TEST(Overlay, ZeroQuaternionIsRejectedWithItsIndex) {
  const double origins[6] = {0, 0, 0, 1, 1, 1}, quats[8] = {1, 0, 0, 0, 0, 0, 0, 0}, size = 1.0;
  std::vector<float> pos(3 * 2 * kTriadVertices), col(4 * 2 * kTriadVertices);
  const Status s = triad_lines_from_quats(origins, quats, 2, Strided{&size, 0}, default_axis_colors(),
                                          pos.data(), col.data());
  ASSERT_EQ(s.code(), Code::degenerate) << "no error";
  EXPECT_NE(s.message().find("element 1"), std::string::npos) << s.message();
}

TEST(Overlay, TangentFramesHandednessAndColors) {
  // Frame 0 right-handed, frame 1 left-handed (mirrored UVs), frame 2 zero tangent.
  const double p[9] = {0, 0, 0, 1, 2, 3, 0, 0, 0};
  const double t[9] = {2, 0, 0, 0, 0.5, 0, 0, 0, 0};
  const double nrm[9] = {0, 0, 3, 1, 0, 0, 0, 0, 1};
  const double signs[3] = {1, -1, 1};
  const double size = 0.5;
  const AxisColors right = default_axis_colors(), left = default_left_handed_colors();
  std::vector<float> pos(3 * 3 * kTriadVertices), col(4 * 3 * kTriadVertices);
  tangent_frame_lines(p, t, signs, nrm, 3, Strided{&size, 0}, right, left, pos.data(), col.data());
  // Right-handed: T = x, B = cross(z, x) = y, N = z.
  expect_near(vertex(pos, 1), vec3(0.5, 0, 0), 1e-6);
  expect_near(vertex(pos, 3), vec3(0, 0.5, 0), 1e-6);
  expect_near(vertex(pos, 5), vec3(0, 0, 0.5), 1e-6);
  for (int a = 0; a < 3; ++a) expect_color(col, 2 * a, right.rgba[a]);
  // Left-handed: N = x, T = y, B = -cross(x, y) = -z; det(T, B, N) < 0.
  const vec3 o(1, 2, 3);
  const vec3 T = vertex(pos, 7) - o, B = vertex(pos, 9) - o, N = vertex(pos, 11) - o;
  expect_near(T, vec3(0, 0.5, 0), 1e-6);
  expect_near(B, vec3(0, 0, -0.5), 1e-6);
  expect_near(N, vec3(0.5, 0, 0), 1e-6);
  EXPECT_LT(glm::dot(glm::cross(T, B), N), 0.0);
  for (int a = 0; a < 3; ++a) expect_color(col, kTriadVertices + 2 * a, left.rgba[a]);
  // Left colors really differ from right ones on every axis.
  for (int a = 0; a < 3; ++a) EXPECT_FALSE(std::equal(left.rgba[a], left.rgba[a] + 4, right.rgba[a]));
  // Zero tangent: zero-length T and B, no NaN.
  for (std::size_t k = 3 * 2 * kTriadVertices; k < pos.size(); ++k) EXPECT_TRUE(std::isfinite(pos[k]));
  expect_near(vertex(pos, 2 * kTriadVertices + 1), vec3(0), 0);
  expect_near(vertex(pos, 2 * kTriadVertices + 5), vec3(0, 0, 0.5), 1e-6);
}

TEST(Overlay, TangentFramesMovedByATransform) {
  // M = translate (1, 2, 3) * scale (2, 1, -1): mirroring (det -2). A frame T = x, N = z, sign +1
  // at the origin: T' = L x = (2, 0, 0) -> x; N' = L^-T z = (0, 0, -1) -> -z; the sign becomes -1
  // (left colors), B' = -(N' x T') = -((-z) x x) = y, the side L B = L y = y points to.
  const double M[16] = {2, 0, 0, 1, 0, 1, 0, 2, 0, 0, -1, 3, 0, 0, 0, 1};
  const double p[3] = {0, 0, 0}, t[3] = {1, 0, 0}, nrm[3] = {0, 0, 1}, signs[1] = {1};
  const double size = 0.5;
  const AxisColors right = default_axis_colors(), left = default_left_handed_colors();
  std::vector<float> pos(3 * kTriadVertices), col(4 * kTriadVertices);
  tangent_frame_lines(p, t, signs, nrm, 1, Strided{&size, 0}, right, left, pos.data(), col.data(), M);
  const vec3 o(1, 2, 3);
  expect_near(vertex(pos, 0), o, 1e-6);
  expect_near(vertex(pos, 1) - o, vec3(0.5, 0, 0), 1e-6);
  expect_near(vertex(pos, 3) - o, vec3(0, 0.5, 0), 1e-6);
  expect_near(vertex(pos, 5) - o, vec3(0, 0, -0.5), 1e-6);
  for (int a = 0; a < 3; ++a) expect_color(col, 2 * a, left.rgba[a]);
}

TEST(Overlay, TangentFramesFromFloatsAreTheMovedFrames) {
  // The float overload on the frame of TangentFramesMovedByATransform (values exact in float):
  // the same expected lines, worked out by hand there.
  const double M[16] = {2, 0, 0, 1, 0, 1, 0, 2, 0, 0, -1, 3, 0, 0, 0, 1};
  const float p[3] = {0, 0, 0}, t[3] = {1, 0, 0}, nrm[3] = {0, 0, 1}, signs[1] = {1};
  const double size = 0.5;
  const AxisColors right = default_axis_colors(), left = default_left_handed_colors();
  std::vector<float> pos(3 * kTriadVertices), col(4 * kTriadVertices);
  tangent_frame_lines(p, t, signs, nrm, 1, Strided{&size, 0}, right, left, pos.data(), col.data(), M);
  const vec3 o(1, 2, 3);
  expect_near(vertex(pos, 0), o, 1e-6);
  expect_near(vertex(pos, 1) - o, vec3(0.5, 0, 0), 1e-6);
  expect_near(vertex(pos, 3) - o, vec3(0, 0.5, 0), 1e-6);
  expect_near(vertex(pos, 5) - o, vec3(0, 0, -0.5), 1e-6);
  for (int a = 0; a < 3; ++a) expect_color(col, 2 * a, left.rgba[a]);
}

TEST(Overlay, BoxEdgesSpanTheEightCornersAlongTheAxes) {
  std::mt19937_64 rng(3);
  const quat q = random_quat(rng);
  const double center[3] = {1, -2, 4}, quats[4] = {q.w, q.x, q.y, q.z}, sizes[3] = {3.0, 1.0, 0.25};
  const AxisColors colors = default_axis_colors();
  std::vector<float> pos(3 * kBoxVertices), col(4 * kBoxVertices);
  ASSERT_TRUE(box_lines(center, quats, sizes, 1, colors, pos.data(), col.data()).ok());
  const vec3 c = vec3_from(center);
  const vec3 axes[3] = {q * vec3(1, 0, 0), q * vec3(0, 1, 0), q * vec3(0, 0, 1)};
  // The 8 corners, independently: c + sum_k (+-size_k / 2) axis_k.
  std::vector<vec3> corners;
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2)
        corners.push_back(c + 0.5 * (sx * sizes[0] * axes[0] + sy * sizes[1] * axes[1] + sz * sizes[2] * axes[2]));
  std::vector<int> uses(8, 0);
  for (std::size_t v = 0; v < kBoxVertices; ++v) {
    const vec3 p = vertex(pos, v);
    int hit = -1;
    for (int k = 0; k < 8; ++k)
      if (glm::length(p - corners[k]) < 1e-5) hit = k;
    ASSERT_GE(hit, 0) << "vertex " << v << " is not a corner";
    ++uses[hit];
  }
  for (int k = 0; k < 8; ++k) EXPECT_EQ(uses[k], 3) << "corner " << k;  // 3 edges meet at each corner
  for (int e = 0; e < 12; ++e) {
    const int a = e / 4;  // 4 edges per axis, X first
    const vec3 d = vertex(pos, 2 * e + 1) - vertex(pos, 2 * e);
    EXPECT_NEAR(glm::length(d), sizes[a], 1e-5);
    EXPECT_NEAR(std::abs(glm::dot(glm::normalize(d), axes[a])), 1.0, 1e-6);
    expect_color(col, 2 * e, colors.rgba[a]);
  }
}

TEST(Overlay, AngularVelocityIsTheRotationVectorRateIncludingNearPi) {
  // About a known axis at known angles: the relative rotation's axis * angle / dt.
  const vec3 axis = glm::normalize(vec3(1, -2, 0.5));
  const quat q0 = glm::angleAxis(0.7, glm::normalize(vec3(0.3, 0.1, -1)));
  const double dt = 0.5;
  const float rgba[4] = {1, 1, 0, 1};
  for (double angle : {1e-9, 1e-4, 0.3, 2.0, 3.14159265358979 - 1e-7}) {
    const quat q1 = glm::angleAxis(angle, axis) * q0;
    const double origin[3] = {1, 2, 3};
    double b[4], a[4];
    quat_to_wxyz(q0, b);
    quat_to_wxyz(-q1, a);  // -q1: the same rotation, other hemisphere
    std::vector<float> pos(3 * kArrowVertices), col(4 * kArrowVertices);
    ASSERT_TRUE(angular_velocity_lines(origin, b, a, 1, dt, 2.0, rgba, pos.data(), col.data()).ok());
    const vec3 shaft = vertex(pos, 1) - vertex(pos, 0);
    const vec3 want = 2.0 * angle / dt * axis;
    EXPECT_LE(glm::length(shaft - want), 1e-5 * std::max(1.0, glm::length(want))) << "angle " << angle;
    expect_near(vertex(pos, 0), vec3(1, 2, 3), 1e-6);
    expect_near(vertex(pos, 2), vertex(pos, 1), 0);  // the head starts at the tip
  }
  const double o[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
  std::vector<float> pos(3 * kArrowVertices), col(4 * kArrowVertices);
  EXPECT_EQ(angular_velocity_lines(o, q, q, 1, 0.0, 1.0, rgba, pos.data(), col.data()).code(),
            Code::invalid_argument);
}

TEST(Overlay, TubesSurroundTheirSegmentsWithOutwardQuads) {
  const float seg[12] = {0, 0, 0, 0, 0, 2, 1, 1, 1, 3, 0, 1};
  const int sides = 6;
  const double radius = 0.05;
  std::vector<float> v(2 * 2 * sides * 3);
  std::vector<int> q(2 * sides * 4);
  ASSERT_TRUE(line_tubes(seg, 2, radius, sides, v.data(), q.data()).ok());
  for (int s = 0; s < 2; ++s) {
    const vec3 a(seg[6 * s], seg[6 * s + 1], seg[6 * s + 2]), b(seg[6 * s + 3], seg[6 * s + 4], seg[6 * s + 5]);
    const vec3 d = glm::normalize(b - a);
    for (int k = 0; k < 2 * sides; ++k) {
      const vec3 p = vertex(v, 2 * sides * s + k);
      const vec3 end = k < sides ? a : b;
      EXPECT_NEAR(glm::dot(p - end, d), 0.0, 1e-6);  // in the end's plane
      EXPECT_NEAR(glm::length(p - end), radius, 1e-6);
    }
    for (int f = 0; f < sides; ++f) {
      const int* quad = &q[4 * (sides * s + f)];
      for (int c = 0; c < 4; ++c) EXPECT_TRUE(quad[c] >= 2 * sides * s && quad[c] < 2 * sides * (s + 1));
      const vec3 p0 = vertex(v, quad[0]), p1 = vertex(v, quad[1]), p3 = vertex(v, quad[3]);
      const vec3 normal = glm::cross(p1 - p0, p3 - p0);
      const vec3 mid = 0.5 * (p1 + p3);
      const vec3 radial = (mid - a) - glm::dot(mid - a, d) * d;
      EXPECT_GT(glm::dot(normal, radial), 0.0) << "segment " << s << " quad " << f;
    }
  }
}

TEST(Overlay, TubeParametersAreCheckedBeforeAnythingIsWritten) {
  EXPECT_TRUE(check_line_tubes(0.1, 3).ok());
  EXPECT_TRUE(check_line_tubes(0.1, 64).ok());
  EXPECT_EQ(check_line_tubes(0.0, 6).message(), "radius must be positive, got 0.000000");
  EXPECT_EQ(check_line_tubes(std::nan(""), 6).code(), Code::invalid_argument);
  EXPECT_EQ(check_line_tubes(HUGE_VAL, 6).code(), Code::invalid_argument);
  EXPECT_EQ(check_line_tubes(0.1, 2).message(), "sides must be in 3..64, got 2");
  EXPECT_EQ(check_line_tubes(0.1, 65).message(), "sides must be in 3..64, got 65");
  const float seg[6] = {0, 0, 0, 0, 0, 1};
  float v[3] = {-1, -1, -1};
  int q[4] = {-1, -1, -1, -1};
  EXPECT_EQ(line_tubes(seg, 1, -1.0, 3, v, q).code(), Code::invalid_argument);
  EXPECT_EQ(v[0], -1.0f);
  EXPECT_EQ(q[0], -1);
}

}  // namespace
}  // namespace rotkit::geometry
