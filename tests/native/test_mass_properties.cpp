#include "rotkit/geometry/mass_properties.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "meshes.hpp"
#include "rotkit/geometry/convex_hull.hpp"
#include "rotkit/math/quat.hpp"
#include "testing.hpp"

namespace rotkit::geometry {
namespace {

using math::matrix_from_quat;
using testing::kPi;
using testing::Mesh;
using testing::value_of;

Result<MassProperties> try_props(const Mesh& m, MassMode mode = MassMode::exact, double density = 1.0) {
  return mass_properties(m.V.data(), m.nv(), m.T.data(), m.nt(), density, mode);
}

MassProperties props(const Mesh& m, MassMode mode = MassMode::exact, double density = 1.0) {
  return value_of(try_props(m, mode, density));
}

MeshDiagnostics diagnostics(const double* V, std::size_t nv, const std::int32_t* T, std::size_t nt) {
  return value_of(mesh_diagnostics(V, nv, T, nt));
}

mat3 diag(double a, double b, double c) {
  mat3 D(0.0);
  D[0][0] = a;
  D[1][1] = b;
  D[2][2] = c;
  return D;
}

// Relative error of an inertia tensor against the truth.
double rel(const mat3& got, const mat3& want) {
  return testing::max_abs_diff(got, want) / testing::max_abs_diff(want, mat3(0.0));
}

Mesh transformed(Mesh m, const mat3& R, const vec3& t) {
  for (std::size_t i = 0; i < m.nv(); ++i) {
    const vec3 p = R * vec3_from(&m.V[3 * i]) + t;
    vec3_to(p, &m.V[3 * i]);
  }
  return m;
}

// The message of the mode's refusal of the mesh ("" if it was not refused).
std::string error_of(const Mesh& m, MassMode mode) {
  const Result<MassProperties> r = try_props(m, mode);
  return r.code() == Code::unsuitable_mesh ? r.message() : "";
}

TEST(MassProperties, BoxIsExact) {
  const double a = 3.0, b = 2.0, c = 0.5, rho = 7.8;
  const MassProperties r = props(testing::grid_box(a, b, c, 3), MassMode::exact, rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(r.volume, a * b * c, 1e-14);
  EXPECT_NEAR(r.area, 2 * (a * b + b * c + c * a), 1e-13);
  EXPECT_NEAR(r.mass, m, 1e-13);
  EXPECT_LE(glm::length(r.center_of_mass - vec3(a, b, c) / 2.0), 1e-14);
  EXPECT_LE(rel(r.inertia, diag(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b))), 1e-14);
  // The equivalent box of a box is the box: sides along the principal axes,
  // shortest side with the largest moment.
  EXPECT_NEAR(r.box_size[0], c, 1e-13);
  EXPECT_NEAR(r.box_size[1], b, 1e-13);
  EXPECT_NEAR(r.box_size[2], a, 1e-13);
  EXPECT_FALSE(r.box_clamped);
  const mat3 R = matrix_from_quat(r.principal_orientation);
  EXPECT_NEAR(std::abs(R[0].z), 1.0, 1e-12);  // largest moment (about z) first: shortest side c
  EXPECT_TRUE(r.diagnostics.closed && r.diagnostics.consistently_oriented && !r.diagnostics.inverted);
  EXPECT_EQ(r.diagnostics.degenerate_triangles, 0u);
}

TEST(MassProperties, RotatedTranslatedCopyTransformsAsRIRt) {
  std::mt19937_64 rng(42);
  const Mesh base = testing::torus(2.0, 0.5, 48, 24);
  const MassProperties r0 = props(base);
  for (int trial = 0; trial < 20; ++trial) {
    const mat3 R = matrix_from_quat(testing::random_quat(rng));
    std::uniform_real_distribution<double> u(-50.0, 50.0);
    const vec3 t(u(rng), u(rng), u(rng));
    const MassProperties r = props(transformed(base, R, t));
    EXPECT_NEAR(r.mass, r0.mass, 1e-12 * r0.mass);
    EXPECT_LE(glm::length(r.center_of_mass - (R * r0.center_of_mass + t)), 1e-12);
    EXPECT_LE(rel(r.inertia, R * r0.inertia * glm::transpose(R)), 1e-12);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.principal_moments[i], r0.principal_moments[i], 1e-12 * r0.principal_moments[0]);
  }
}

TEST(MassProperties, FarFromOriginKeepsPrecision) {
  // A 1 x 2 x 3 box, rotated, 1e6 away: the truth is the box's own tensor
  // rotated, independent of the offset.
  const mat3 R = matrix_from_quat(glm::normalize(quat(0.9, 0.2, -0.3, 0.1)));
  const vec3 t(1e6, -2e6, 1.5e6);
  Mesh m = testing::grid_box(1.0, 2.0, 3.0, 4);
  for (std::size_t i = 0; i < m.nv(); ++i) {  // center it first, then move
    vec3 p = vec3_from(&m.V[3 * i]) - vec3(0.5, 1.0, 1.5);
    vec3_to(R * p + t, &m.V[3 * i]);
  }
  const MassProperties r = props(m);
  const double mass = 6.0;
  const mat3 want = R * diag(mass / 12 * 13, mass / 12 * 10, mass / 12 * 5) * glm::transpose(R);
  EXPECT_NEAR(r.volume, 6.0, 1e-8);  // inputs themselves carry 1e6 * 1e-16 absolute rounding
  EXPECT_LE(glm::length(r.center_of_mass - t), 1e-9);
  EXPECT_LE(rel(r.inertia, want), 1e-8);
}

TEST(MassProperties, ManyTrianglesSummationStaysAccurate) {
  // 12 * 400^2 = 1.92e6 triangles of a 1 x 1 x 1 box offset by 1000.
  Mesh m = testing::grid_box(1.0, 1.0, 1.0, 400);
  for (std::size_t i = 0; i < m.nv(); ++i) m.V[3 * i] += 1000.0;
  const MassProperties r = props(m);
  EXPECT_NEAR(r.volume, 1.0, 1e-11);
  EXPECT_NEAR(r.area, 6.0, 1e-11);
  EXPECT_LE(glm::length(r.center_of_mass - vec3(1000.5, 0.5, 0.5)), 1e-11);
  EXPECT_LE(rel(r.inertia, diag(1.0 / 6, 1.0 / 6, 1.0 / 6)), 1e-10);
}

// Errors at resolution M and 2M shrink by ~4 (inscribed polyhedra: O(h^2)).
template <class F>
void expect_second_order(F err_at, int M) {
  const double e1 = err_at(M), e2 = err_at(2 * M), e3 = err_at(4 * M);
  EXPECT_GT(e1, 0.0);
  EXPECT_NEAR(e1 / e2, 4.0, 0.2) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 4.0, 0.1) << e2 << " " << e3;
  EXPECT_LT(e3, 1e-3);
}

TEST(MassProperties, SphereConverges) {
  const double R = 1.5, V = 4.0 / 3.0 * kPi * R * R * R, I = 0.4 * V * R * R;
  auto err = [&](int M) {
    const MassProperties r = props(testing::uv_sphere(R, M));
    EXPECT_LE(glm::length(r.center_of_mass), 1e-12);
    return std::max(std::abs(r.volume - V) / V, rel(r.inertia, diag(I, I, I)));
  };
  expect_second_order(err, 64);
  // The polyhedron's volume is below the sphere's (inscribed).
  EXPECT_LT(props(testing::uv_sphere(R, 64)).volume, V);
}

TEST(MassProperties, CylinderPrismIsExactAndConverges) {
  const double r = 0.7, h = 2.5;
  for (int M : {6, 17, 100}) {  // the inscribed M-gon prism: area M/2 r^2 sin(2 pi / M)
    const MassProperties p = props(testing::cylinder(r, h, M));
    EXPECT_NEAR(p.volume, 0.5 * M * r * r * std::sin(2 * kPi / M) * h, 1e-13);
    EXPECT_NEAR(p.center_of_mass.z, h / 2, 1e-13);
  }
  const double V = kPi * r * r * h;
  const mat3 I = diag(V * (3 * r * r + h * h) / 12, V * (3 * r * r + h * h) / 12, V * r * r / 2);
  expect_second_order([&](int M) { return rel(props(testing::cylinder(r, h, M)).inertia, I); }, 64);
}

TEST(MassProperties, ConeConverges) {
  const double r = 1.2, h = 3.0, V = kPi * r * r * h / 3;
  const double Ix = V * (3.0 / 20 * r * r + 3.0 / 80 * h * h), Iz = V * 0.3 * r * r;
  auto err = [&](int M) {
    const MassProperties p = props(testing::cone(r, h, M));
    EXPECT_NEAR(p.center_of_mass.z, h / 4, 1e-12);
    return std::max(std::abs(p.volume - V) / V, rel(p.inertia, diag(Ix, Ix, Iz)));
  };
  expect_second_order(err, 64);
}

TEST(MassProperties, TorusConverges) {
  const double R = 2.0, r = 0.6, V = 2 * kPi * kPi * R * r * r;
  const double Iz = V * (R * R + 0.75 * r * r), Ix = V * (0.5 * R * R + 0.625 * r * r);
  auto err = [&](int M) {
    const MassProperties p = props(testing::torus(R, r, M, M / 2));
    return std::max(std::abs(p.volume - V) / V, rel(p.inertia, diag(Ix, Ix, Iz)));
  };
  expect_second_order(err, 64);
}

TEST(MassProperties, ShellOfSphereAndBox) {
  // Thin spherical shell: I = 2/3 m R^2; area 4 pi R^2 (to O(h^2)).
  const double R = 2.0, A = 4 * kPi * R * R;
  const MassProperties s = props(testing::uv_sphere(R, 512), MassMode::shell, 3.0);
  EXPECT_NEAR(s.area, A, 1e-4 * A);
  EXPECT_NEAR(s.mass, 3.0 * s.area, 1e-12 * s.mass);
  EXPECT_LE(rel(s.inertia, diag(1, 1, 1) * (2.0 / 3 * s.mass * R * R)), 1e-4);
  EXPECT_NEAR(s.volume, 4.0 / 3 * kPi * R * R * R, 1e-4 * s.volume);  // closed: enclosed volume reported
  // Box surface a x b x c: exact, sum of six plates.
  const double a = 1, b = 2, c = 3;
  const MassProperties bx = props(testing::grid_box(a, b, c, 2), MassMode::shell);
  EXPECT_NEAR(bx.area, 22.0, 1e-13);
  // Ixx of the surface: plates normal to x (area bc, at x = +-a/2: contributes (b^2+c^2)/12 each),
  // normal to y (area ac: a^2 is not in Ixx; y = +-b/2 -> b^2/4 + c^2/12), normal to z likewise.
  auto Iaxis = [](double p, double q, double r) {  // moment about axis of extent p (p, q, r sides)
    return 2 * q * r * (q * q + r * r) / 12 + 2 * p * r * (q * q / 4 + r * r / 12) +
           2 * p * q * (r * r / 4 + q * q / 12);
  };
  EXPECT_LE(rel(bx.inertia, diag(Iaxis(a, b, c), Iaxis(b, c, a), Iaxis(c, a, b))), 1e-13);
}

TEST(MassProperties, OpenMeshIsAnErrorInExactButNotInShellOrConvex) {
  Mesh m = testing::uv_sphere(1.0, 32);
  m.T.resize(m.T.size() - 3 * 5);  // five holes' worth of triangles gone
  const std::string e = error_of(m, MassMode::exact);
  EXPECT_NE(e.find("open"), std::string::npos) << e;
  EXPECT_NE(e.find("shell"), std::string::npos) << e;
  EXPECT_NE(e.find("convex"), std::string::npos) << e;
  const MeshDiagnostics d = diagnostics(m.V.data(), m.nv(), m.T.data(), m.nt());
  EXPECT_FALSE(d.closed);
  EXPECT_TRUE(d.consistently_oriented);
  EXPECT_GT(d.boundary_edges, 0u);
  EXPECT_GT(props(m, MassMode::shell).area, 0.0);
  EXPECT_TRUE(std::isnan(props(m, MassMode::shell).volume));
  // The hull of the sphere's vertices is the closed sphere.
  EXPECT_NEAR(props(m, MassMode::convex).volume, props(testing::uv_sphere(1.0, 32)).volume, 1e-12);
}

TEST(MassProperties, MisorientedAndNonManifoldAreErrors) {
  Mesh m = testing::cylinder(1.0, 1.0, 16);
  std::swap(m.T[4], m.T[5]);  // one triangle flipped
  const std::string e = error_of(m, MassMode::exact);
  EXPECT_NE(e.find("not consistently oriented (3 edges"), std::string::npos) << e;
  Mesh n = testing::grid_box(1, 1, 1, 1);
  n.V.insert(n.V.end(), {0.5, 0.5, 3.0});
  n.T.insert(n.T.end(), {n.T[0], n.T[1], static_cast<std::int32_t>(n.nv() - 1)});  // a fin on edge 0-1
  const std::string e2 = error_of(n, MassMode::exact);
  EXPECT_NE(e2.find("non-manifold (1 edges"), std::string::npos) << e2;
}

TEST(MassProperties, InvertedMeshIsReportedAndFlipped) {
  Mesh m = testing::torus(2.0, 0.5, 32, 16);
  const MassProperties good = props(m);
  for (std::size_t t = 0; t < m.nt(); ++t) std::swap(m.T[3 * t + 1], m.T[3 * t + 2]);
  const MassProperties r = props(m);
  EXPECT_TRUE(r.diagnostics.inverted);
  EXPECT_LT(r.diagnostics.signed_volume, 0.0);
  EXPECT_NEAR(r.volume, good.volume, 1e-13);
  EXPECT_LE(rel(r.inertia, good.inertia), 1e-13);
}

TEST(MassProperties, DegenerateInputs) {
  const Mesh tri{{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}};
  EXPECT_NE(error_of(tri, MassMode::exact).find("open (3 boundary"), std::string::npos);
  const MassProperties s = props(tri, MassMode::shell);
  EXPECT_NEAR(s.area, 0.5, 1e-15);
  EXPECT_LE(glm::length(s.center_of_mass - vec3(1.0 / 3, 1.0 / 3, 0)), 1e-15);
  EXPECT_FALSE(s.box_clamped);  // a flat plate sits on the triangle inequality, within rounding
  EXPECT_NE(error_of(tri, MassMode::convex).find("at least 4 points"), std::string::npos);
  const Mesh quad{{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, {0, 1, 2}};
  EXPECT_NE(error_of(quad, MassMode::convex).find("coplanar"), std::string::npos);
  // Two back-to-back triangles: closed, zero volume.
  const Mesh flat{{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2, 0, 2, 1}};
  EXPECT_NE(error_of(flat, MassMode::exact).find("zero volume"), std::string::npos);
  // Collinear triangle counted as degenerate.
  const Mesh line{{0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 2}};
  EXPECT_EQ(diagnostics(line.V.data(), 3, line.T.data(), 1).degenerate_triangles, 1u);
  EXPECT_NE(error_of(line, MassMode::shell).find("zero surface area"), std::string::npos);
  // Index out of range and empty input.
  const Mesh bad{{0, 0, 0}, {0, 0, 1}};
  EXPECT_EQ(try_props(bad).code(), Code::out_of_range);
  EXPECT_EQ(try_props(Mesh{{0, 0, 0}, {}}).code(), Code::unsuitable_mesh);
}

TEST(MassProperties, UnusedFarVerticesDoNotMakeAClosedMeshFlat) {
  // The zero-volume test measures the triangles' corners, not every vertex.
  Mesh m = testing::grid_box(1.0, 1.0, 1.0, 1);
  for (double far : {1e6, 1e12}) {
    Mesh b = m;
    b.V.insert(b.V.end(), {0.5, far, 0.5, 0.5, -far, 0.5});
    const MassProperties r = value_of(mass_properties(b.V.data(), b.nv(), b.T.data(), b.nt()));
    EXPECT_NEAR(r.volume, 1.0, 1e-12) << far;
  }
}

TEST(MassProperties, LooseVerticesFarAwayCostNoPrecision) {
  // A vertex no triangle uses, far off to one side, must not move the point
  // the integrals are taken about (it did: the tensor was 70% off at 10^6).
  const double a = 3.0, b = 2.0, c = 0.5, rho = 7.8, m = rho * a * b * c;
  const mat3 solid = diag(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b));
  auto plates = [](double p, double q, double r) {  // the box surface's moment about the axis of extent p
    return 2 * q * r * (q * q + r * r) / 12 + 2 * p * r * (q * q / 4 + r * r / 12) +
           2 * p * q * (r * r / 4 + q * q / 12);
  };
  const mat3 surface = diag(plates(a, b, c), plates(b, c, a), plates(c, a, b)) * rho;
  for (double far : {0.0, 1e3, 1e6, 1e9, 1e12}) {
    Mesh box = testing::grid_box(a, b, c, 3);
    if (far > 0.0) box.V.insert(box.V.end(), {far, -far / 3, far / 7});
    const MassProperties r = props(box, MassMode::exact, rho);
    EXPECT_NEAR(r.volume, a * b * c, 1e-14) << far;
    EXPECT_LE(glm::length(r.center_of_mass - vec3(a, b, c) / 2.0), 1e-14) << far;
    EXPECT_LE(rel(r.inertia, solid), 1e-14) << far;
    EXPECT_NEAR(std::abs(matrix_from_quat(r.principal_orientation)[0].z), 1.0, 1e-12) << far;
    const MassProperties sh = props(box, MassMode::shell, rho);
    EXPECT_NEAR(sh.area, 2 * (a * b + b * c + c * a), 1e-13) << far;
    EXPECT_LE(rel(sh.inertia, surface), 1e-13) << far;
  }
}

TEST(MassProperties, FarDegenerateTrianglesAndSmallFarPiecesCostNoPrecision) {
  // A triangle with a repeated index reaching a far vertex adds nothing, but
  // its corner stretched the box the integrals were taken about (the tensor
  // was 27x off at 10^6); a tiny closed piece far away (85% off at 10^6).
  const double a = 3.0, b = 2.0, c = 0.5;
  const mat3 solid = diag((b * b + c * c) / 12, (a * a + c * c) / 12, (a * a + b * b) / 12) * (a * b * c);
  for (double far : {1e3, 1e6, 1e9, 1e12}) {
    Mesh m = testing::grid_box(a, b, c, 2);
    const int v = static_cast<int>(m.nv());
    m.V.insert(m.V.end(), {far, -far / 3, far / 7});
    m.T.insert(m.T.end(), {0, 0, v});
    const MassProperties r = props(m);
    EXPECT_LE(rel(r.inertia, solid), 1e-14) << far;
    EXPECT_LE(glm::length(r.center_of_mass - vec3(a, b, c) / 2.0), 1e-14) << far;
    EXPECT_EQ(r.diagnostics.degenerate_triangles, 1u);
  }
  // A cube of side s at distance d: the sum of two boxes by the parallel-axis
  // theorem, each about its own center. What is left is the floor of one
  // reference point: the far cube's terms cancel by ~d / s each.
  for (const auto [d, side, tol] : {std::tuple{1e3, 1e-3, 1e-12}, {1e6, 1e-6, 1e-8}, {1e6, 1e-2, 1e-7}}) {
    Mesh m = testing::grid_box(a, b, c, 2);
    Mesh speck = transformed(testing::grid_box(side, side, side, 1), mat3(1.0), vec3(d, 0.3 * d, 0.0));
    const int off = static_cast<int>(m.nv());
    m.V.insert(m.V.end(), speck.V.begin(), speck.V.end());
    for (int i : speck.T) m.T.push_back(i + off);
    const double m1 = a * b * c, m2 = side * side * side;
    const vec3 c1 = vec3(a, b, c) / 2.0, c2 = vec3(d, 0.3 * d, 0.0) + vec3(side / 2);
    const vec3 com = (m1 * c1 + m2 * c2) / (m1 + m2);
    auto shifted = [&](const mat3& I, double mass, const vec3& at) {  // about com
      const vec3 r = at - com;
      return I + mass * (mat3(glm::dot(r, r)) - glm::outerProduct(r, r));
    };
    const mat3 want = shifted(solid, m1, c1) + shifted(mat3(m2 * side * side / 6), m2, c2);
    const MassProperties r = props(m);
    EXPECT_LE(rel(r.inertia, want), tol) << d << " " << side;
    EXPECT_LE(glm::length(r.center_of_mass - com), tol) << d << " " << side;
    EXPECT_NEAR(r.volume, m1 + m2, 1e-13) << d;
  }
}

TEST(MassProperties, SmallMomentsOfLongObjectsKeepTheirDigits) {
  // Two unit cubes at +-d on the x axis: Ixx is two cubes' own 1/6 whatever d;
  // tr(C) - C_xx lost it to the 2 d^2 in C_xx (4.9e-4 off at 10^6).
  for (double d : {1e3, 1e6}) {
    Mesh m = transformed(testing::grid_box(1, 1, 1, 1), mat3(1.0), vec3(d - 0.5, -0.5, -0.5));
    const Mesh other = transformed(testing::grid_box(1, 1, 1, 1), mat3(1.0), vec3(-d - 0.5, -0.5, -0.5));
    const int off = static_cast<int>(m.nv());
    m.V.insert(m.V.end(), other.V.begin(), other.V.end());
    for (int i : other.T) m.T.push_back(i + off);
    const MassProperties r = props(m);
    // (Each cube's terms about the center between them cancel by ~d: 1e-16 d.)
    EXPECT_NEAR(r.inertia[0][0], 2.0 / 6.0, 1e-15 * d) << d;
    EXPECT_NEAR(r.inertia[1][1], 2.0 / 6.0 + 2 * d * d, 1e-10 * d * d) << d;
  }
}

TEST(MassProperties, DensityThatOverflowsTheInertiaIsAnError) {
  // A 1e5 cube at density 1e290: mass 1e305 fits, the inertia does not (it was NaN, silently).
  const Mesh m = testing::grid_box(1e5, 1e5, 1e5, 1);
  const Result<MassProperties> r = try_props(m, MassMode::exact, 1e290);
  EXPECT_EQ(r.code(), Code::overflow) << "no error";
  EXPECT_NE(r.message().find("overflows at density"), std::string::npos) << r.message();
  EXPECT_NEAR(props(m, MassMode::exact, 1e280).mass, 1e295, 1e281);
}

TEST(MassProperties, TinyAndHugeMeshesAreMeasuredNotCalledDegenerate) {
  // The integrals take the coordinates at unit size (a power of two): below
  // ~1e-82 every triangle was degenerate (|e1 x e2|^2 underflowed), so a
  // closed box was an error; from ~1e62 the diagnostics refused a mesh whose
  // volume fits, for second moments they never report.
  const double a = 3.0, b = 2.0, c = 0.5;
  const Mesh unit = testing::grid_box(a, b, c, 2);
  for (double s : {1e-100, 1e-82, 1e-40, 1e40, 1e62, 1e100}) {
    const Mesh m = transformed(unit, mat3(s), vec3(0.0));
    const MeshDiagnostics d = diagnostics(m.V.data(), m.nv(), m.T.data(), m.nt());
    EXPECT_TRUE(d.closed) << s;
    EXPECT_EQ(d.degenerate_triangles, 0u) << s;
    EXPECT_NEAR(d.signed_volume / (s * s * s), a * b * c, 1e-13) << s;
    const double s5 = s * s * s * s * s;  // the inertia's scale: representable from ~1e-61 to ~1e61
    if (std::abs(s) > 1e61 || std::abs(s) < 1e-61) {
      if (std::abs(s) > 1e61)
        EXPECT_EQ(try_props(m).code(), Code::overflow) << s;  // "too large to integrate"
      else EXPECT_NEAR(props(m).volume / (s * s * s), a * b * c, 1e-13) << s;
      continue;
    }
    for (MassMode mode : {MassMode::exact, MassMode::convex}) {
      const MassProperties r = props(m, mode);
      EXPECT_NEAR(r.volume / (s * s * s), a * b * c, 1e-13) << s;
      EXPECT_LE(glm::length(r.center_of_mass / s - vec3(a, b, c) / 2.0), 1e-14) << s;
      const mat3 want = diag((b * b + c * c) / 12, (a * a + c * c) / 12, (a * a + b * b) / 12) * (a * b * c);
      EXPECT_LE(rel(r.inertia / s5, want), 1e-13) << s;
    }
    EXPECT_NEAR(props(m, MassMode::shell).area / (s * s), 2 * (a * b + b * c + c * a), 1e-12) << s;
  }
}

TEST(MassProperties, NonFiniteCoordinatesAreNamedAndRefused) {
  const Mesh m = testing::grid_box(1.0, 2.0, 3.0, 2);
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    for (std::size_t i : {std::size_t(0), std::size_t(7), m.V.size() - 1}) {
      Mesh b = m;
      b.V[i] = bad;
      const std::string want = "vertex " + std::to_string(i / 3) + " has " + (std::isnan(bad) ? "NaN" : "inf") +
                               " as coordinate " + std::to_string(i % 3);
      for (MassMode mode : {MassMode::exact, MassMode::shell, MassMode::convex}) {
        const Result<MassProperties> r = mass_properties(b.V.data(), b.nv(), b.T.data(), b.nt(), 1.0, mode);
        EXPECT_EQ(r.code(), Code::non_finite) << "no error for " << want;
        EXPECT_EQ(r.message(), want);
      }
      EXPECT_EQ(mesh_diagnostics(b.V.data(), b.nv(), b.T.data(), b.nt()).code(), Code::non_finite);
      EXPECT_EQ(mass_properties(b.V.data(), b.nv(), b.T.data(), 0).code(),
                Code::non_finite);  // before "no triangles"
    }
  }
}

TEST(InertiaBox, ClampsImpossibleMoments) {
  const InertiaBox box = inertia_box(1.0, vec3(10.0, 1.0, 1.0));  // 10 > 1 + 1
  EXPECT_TRUE(box.clamped);
  EXPECT_EQ(box.size[0], 0.0);
  EXPECT_NEAR(box.size[1], std::sqrt(6.0 * 10.0), 1e-12);
}

TEST(ConvexHull, RandomPointsAreAllInsideAndHullIsConvex) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 50 + 500 * trial;
    std::vector<double> P(3 * n);
    for (auto& x : P) x = g(rng) + (trial % 2 ? 1e5 : 0.0);
    const std::vector<std::int32_t> H = value_of(convex_hull(P.data(), n));
    const std::size_t nh = H.size() / 3;
    const MeshDiagnostics d = diagnostics(P.data(), n, H.data(), nh);
    EXPECT_TRUE(d.closed) << trial;
    EXPECT_GT(d.signed_volume, 0.0);
    // Every point is below (or on) every hull face's plane.
    double worst = -1e300;
    for (std::size_t f = 0; f < nh; ++f) {
      const vec3 a = vec3_from(&P[3 * H[3 * f]]), b = vec3_from(&P[3 * H[3 * f + 1]]),
                 c = vec3_from(&P[3 * H[3 * f + 2]]);
      const vec3 nrm = glm::normalize(glm::cross(b - a, c - a));
      for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, glm::dot(nrm, vec3_from(&P[3 * i]) - a));
    }
    EXPECT_LT(worst, 1e-9) << trial;
  }
}

TEST(ConvexHull, CoplanarPointsOnACube) {
  // A 5 x 5 x 5 lattice: many coplanar and collinear points; the hull is the cube.
  std::vector<double> P;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) P.insert(P.end(), {i * 0.25, j * 0.25, k * 0.25});
  const std::vector<std::int32_t> H = value_of(convex_hull(P.data(), P.size() / 3));
  const MassProperties r = value_of(mass_properties(P.data(), P.size() / 3, H.data(), H.size() / 3));
  EXPECT_NEAR(r.volume, 1.0, 1e-14);
  EXPECT_NEAR(r.area, 6.0, 1e-13);
}

TEST(MassProperties, ModesDensitiesAndIndicesAreCheckedInTheCoresWords) {
  for (MassMode m : {MassMode::exact, MassMode::shell, MassMode::convex})
    EXPECT_EQ(value_of(parse_mass_mode(mass_mode_name(m))), m);
  const Result<MassMode> solid = parse_mass_mode("solid");
  EXPECT_EQ(solid.code(), Code::invalid_argument);
  EXPECT_EQ(solid.message(), "mode must be 'exact', 'shell' or 'convex', got 'solid'");
  EXPECT_TRUE(check_density(1e-300).ok());
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL})
    EXPECT_EQ(check_density(bad).code(), Code::invalid_argument);
  // The words of the range check, for an index an int64 cannot hold.
  const Status big = triangle_index_error(10, 18446744073709551615ull, 8);
  EXPECT_EQ(big.code(), Code::out_of_range);
  EXPECT_EQ(big.message(),
            "triangle 3 has vertex index 18446744073709551615 (corner 1), out of range for 8 vertices");
  // ... which are mass_properties' own for an index it finds.
  const Mesh box = testing::grid_box(1, 1, 1, 1);
  Mesh bad = box;
  bad.T[10] = static_cast<std::int32_t>(bad.nv());
  EXPECT_EQ(try_props(bad).message(), triangle_index_error(10, bad.nv(), bad.nv()).message());
  EXPECT_EQ(try_props(box, MassMode::exact, -2.0).message(), check_density(-2.0).message());
}

TEST(LoadPoints, WidensFloat32AndAppliesAnAffineTransformOnBothThreads) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  for (std::size_t n : {std::size_t(1), std::size_t(7), std::size_t(1) << 17}) {  // the last on two threads
    std::vector<float> p(3 * n);
    for (auto& x : p) x = u(rng);
    std::vector<double> pd(p.begin(), p.end()), out(3 * n, -1.0);
    ASSERT_TRUE(load_points(p.data(), n, nullptr, out.data()).ok());
    for (std::size_t i = 0; i < 3 * n; ++i) ASSERT_EQ(out[i], static_cast<double>(p[i])) << i;
    // A rotation (30 degrees about z), a scale and a translation, row-major.
    const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
    const double M[16] = {2 * c, -2 * s, 0, 1.5, 2 * s, 2 * c, 0, -3, 0, 0, 0.5, 7, 0, 0, 0, 1};
    for (int source = 0; source < 2; ++source) {
      std::fill(out.begin(), out.end(), -1.0);
      ASSERT_TRUE((source ? load_points(pd.data(), n, M, out.data()) : load_points(p.data(), n, M, out.data())).ok());
      for (std::size_t i = 0; i < n; ++i) {
        const double x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        const double want[3] = {2 * c * x - 2 * s * y + 1.5, 2 * s * x + 2 * c * y - 3, 0.5 * z + 7};
        for (int j = 0; j < 3; ++j) ASSERT_NEAR(out[3 * i + j], want[j], 1e-12 * 30) << i << " " << j;
      }
    }
    double bad[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    bad[12] = 0.5;  // a projective last row
    EXPECT_EQ(load_points(p.data(), n, bad, out.data()).code(), Code::invalid_argument);
    bad[12] = 0.0;
    bad[3] = std::nan("");
    EXPECT_EQ(load_points(p.data(), n, bad, out.data()).code(), Code::invalid_argument);
  }
}

}  // namespace
}  // namespace rotkit::geometry
