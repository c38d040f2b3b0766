// Limit-surface frames: derivatives against central finite differences of
// OpenSubdiv limit positions; positions against deep uniform refinement (Far).
#include "rotkit/subdiv/limit.hpp"

#include <algorithm>
#include <vector>

#include "cage.hpp"
#include "testing.hpp"

namespace rotkit::subdiv {
namespace {

using testing::Cage;

// A cube squashed along z, all valence-3 (extraordinary) corners.
Cage cube() {
  Cage c;
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) c.v.insert(c.v.end(), {2.0 * x - 1, 1.5 * y - 0.75, 0.6 * z - 0.3});
  c.idx = {0, 1, 3, 2, 4, 6, 7, 5, 0, 4, 5, 1, 2, 3, 7, 6, 0, 2, 6, 4, 1, 5, 7, 3};
  c.sizes.assign(6, 4);
  return c;
}

// An open patch with a triangle and a pentagon (sub-face parameterizations) and a boundary.
Cage mixed() {
  Cage c;
  c.v = {0, 0, 0, 1, 0, 0.2, 2, 0, 0, 0, 1, 0.1, 1, 1, 0.5, 2, 1, 0, 0.5, 2, 0.3, 1.5, 2, 0.2, 2.5, 1.5, -0.1};
  // quad (0 1 4 3), quad (1 2 5 4), triangle (3 4 6), pentagon (4 5 8 7 6)
  c.sizes = {4, 4, 3, 5};
  c.idx = {0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, 4, 5, 8, 7, 6};
  return c;
}

// Worst |finite difference - derivative| relative to |derivative|.
double expect_derivatives_match_finite_differences(const Cage& cage, int approx_level) {
  const LimitSurface s = testing::value_of(LimitSurface::create(cage.mesh(), approx_level));
  const LimitFrames fr = testing::value_of(s.grid_frames(3));
  const double h = 1e-5;
  double worst = 0.0;
  for (std::size_t k = 0; k < fr.faces.size(); ++k) {
    const int f = fr.faces[k];
    const double u = fr.uv[2 * k], v = fr.uv[2 * k + 1];
    double Pp[3], Pm[3], d1[3], d2[3];
    EXPECT_TRUE(s.evaluate(f, u + h, v, Pp, d1, d2).ok());
    EXPECT_TRUE(s.evaluate(f, u - h, v, Pm, d1, d2).ok());
    double P[3];
    EXPECT_TRUE(s.evaluate(f, u, v, P, d1, d2).ok());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(P[c], fr.positions[3 * k + c], 1e-12);
      const double fd = (Pp[c] - Pm[c]) / (2 * h);
      worst = std::max(worst, std::abs(fd - fr.du[3 * k + c]) / glm::length(vec3_from(&fr.du[3 * k])));
    }
    EXPECT_TRUE(s.evaluate(f, u, v + h, Pp, d1, d2).ok());
    EXPECT_TRUE(s.evaluate(f, u, v - h, Pm, d1, d2).ok());
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs((Pp[c] - Pm[c]) / (2 * h) - fr.dv[3 * k + c]) /
                                             glm::length(vec3_from(&fr.dv[3 * k])));
    // Unit normal, orthogonal to both derivatives.
    const vec3 n = vec3_from(&fr.normals[3 * k]);
    EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(n, vec3_from(&fr.du[3 * k])), 0.0, 1e-9);
    EXPECT_NEAR(glm::dot(n, vec3_from(&fr.dv[3 * k])), 0.0, 1e-9);
  }
  return worst;
}

TEST(Limit, DerivativesMatchFiniteDifferencesOnACube) {
  // Samples 1/6 from the valence-3 corners are outside the level-3 Gregory patches.
  EXPECT_LT(expect_derivatives_match_finite_differences(cube(), kDefaultLimitApproxLevel), 1e-6);
}

TEST(Limit, DerivativesMatchFiniteDifferencesOnTrianglesPentagonsAndBoundaries) {
  // Deep enough that no sample lies in a Gregory patch: exact to FD accuracy.
  EXPECT_LT(expect_derivatives_match_finite_differences(mixed(), 5), 1e-6);
  // At the default level the samples next to n-gon centers are in Gregory
  // patches: close (DESIGN.md's trap on OpenSubdiv's approximation-level bias), but measurably not exact.
  const double gregory = expect_derivatives_match_finite_differences(mixed(), kDefaultLimitApproxLevel);
  EXPECT_LT(gregory, 1e-2);
  EXPECT_GT(gregory, 1e-6);
}

TEST(Limit, SampleCountsFollowFaceSizes) {
  const LimitFrames fr = testing::value_of(limit_frames(mixed().mesh(), 2));
  // Quads give density^2 samples, an n-gon n * density^2.
  EXPECT_EQ(fr.faces.size(), std::size_t(4 + 4 + 3 * 4 + 5 * 4));
  EXPECT_EQ(fr.positions.size(), 3 * fr.faces.size());
  EXPECT_EQ(std::count(fr.faces.begin(), fr.faces.end(), 3), 20);
}

TEST(Limit, CubeNormalsPointOutward) {
  const LimitFrames fr = testing::value_of(limit_frames(cube().mesh(), 2));
  for (std::size_t k = 0; k < fr.faces.size(); ++k)
    EXPECT_GT(glm::dot(vec3_from(&fr.normals[3 * k]), vec3_from(&fr.positions[3 * k])), 0.0);
}

TEST(Limit, PositionsLieOnDeepUniformRefinement) {
  // Far's uniform refinement converges to the limit surface: each limit sample
  // is within a shrinking distance of the level-L vertices.
  const Cage c = cube();
  const LimitFrames fr = testing::value_of(limit_frames(c.mesh(), 4));
  double previous = 1e9;
  for (int level : {3, 5, 7}) {
    const QuadMesh q = testing::value_of(subdivide_uniform(c.mesh(), level));
    double worst = 0.0;
    for (std::size_t k = 0; k < fr.faces.size(); ++k) {
      double best = 1e9;
      for (std::size_t i = 0; i < q.vertices.size() / 3; ++i)
        best = std::min(best, glm::length(vec3_from(&q.vertices[3 * i]) - vec3_from(&fr.positions[3 * k])));
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, previous) << "level " << level;
    previous = worst;
  }
  EXPECT_LT(previous, 0.02);  // vertex spacing at level 7 is ~2/128
}

TEST(Limit, BadInputIsRejected) {
  Cage c = cube();
  c.idx[5] = 42;
  EXPECT_EQ(LimitSurface::create(c.mesh()).code(), Code::out_of_range);
  EXPECT_EQ(LimitSurface::create(cube().mesh(), 0).code(), Code::invalid_argument);
  const LimitSurface s = testing::value_of(LimitSurface::create(cube().mesh()));
  EXPECT_EQ(s.grid_frames(0).code(), Code::invalid_argument);
  double P[3], Du[3], Dv[3];
  EXPECT_EQ(s.evaluate(6, 0.5, 0.5, P, Du, Dv).code(), Code::out_of_range);
}

}  // namespace
}  // namespace rotkit::subdiv
