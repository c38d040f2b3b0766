// Uniform Catmull-Clark refinement: positions against the points of a cube
// derived by hand from the Catmull-Clark rules; level 0 against the cage.
#include <algorithm>
#include <cmath>
#include <vector>

#include "cage.hpp"
#include "rotkit/subdiv/refine.hpp"
#include "testing.hpp"

namespace rotkit::subdiv {
namespace {

using testing::Cage;

// The cube [-1, 1]^3 moved to `center`, outward quads (vertex index 4x + 2y + z with 0/1 coordinates).
Cage cube(const vec3& center) {
  Cage c;
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) {
        const vec3 p = center + vec3(2 * x - 1, 2 * y - 1, 2 * z - 1);
        c.v.insert(c.v.end(), {p.x, p.y, p.z});
      }
  c.idx = {0, 1, 3, 2, 4, 6, 7, 5, 0, 4, 5, 1, 2, 3, 7, 6, 0, 2, 6, 4, 1, 5, 7, 3};
  c.sizes.assign(6, 4);
  return c;
}

// The cube's 26 level-1 points are center + s_k d for the 26 nonzero d in {-1, 0, 1}^3, k = the
// nonzero count of d: face points (k = 1), edge points (k = 2), moved corners (k = 3). By hand,
// from the Catmull-Clark rules (all corners valence 3, level-1 points off the corners valence 4):
//   refined: s_1 = 1, s_2 = 3/4, s_3 = (F + 2R + (n - 3) V) / n = (1/3 + 2 * 2/3) / 3 = 5/9;
//   limit:   s_3 = (n^2 V + 4 sum(edge nbrs) + sum(diagonals)) / (n (n + 5)) = (9 + 4 - 1) / 24 = 1/2
//            on the cage; valence 4 on level 1: (16 V + 4 sum(edge nbrs) + sum(diagonals)) / 36,
//            s_1 = (16 + 4 * 4 * 3/4 + 4 * 5/9) / 36 = 68/81, s_2 = (12 + 4 * 19/9 + 3/2) / 36 = 395/648.
// Worst distance from a refined vertex to its nearest expected point, and from an expected point to
// its nearest vertex (so that every point is there).
double worst_distance_to_cube_points(const QuadMesh& q, const vec3& center, const double s[4]) {
  std::vector<vec3> expected;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int k = (x != 0) + (y != 0) + (z != 0);
        if (k > 0) expected.push_back(center + s[k] * vec3(x, y, z));
      }
  auto nearest = [](const vec3& p, const std::vector<vec3>& set) {
    double best = 1e300;
    for (const vec3& e : set) best = std::min(best, glm::length(p - e));
    return best;
  };
  std::vector<vec3> got;
  for (std::size_t i = 0; i < q.vertices.size() / 3; ++i) got.push_back(vec3_from(&q.vertices[3 * i]));
  EXPECT_EQ(got.size(), expected.size());
  double worst = 0.0;
  for (const vec3& p : got) worst = std::max(worst, nearest(p, expected));
  for (const vec3& e : expected) worst = std::max(worst, nearest(e, got));
  return worst;
}

TEST(Refine, CubePointsAreDoubleAccurateFarFromTheOrigin) {
  // Far from the origin the rounding of the weights is multiplied by the coordinates: float weights
  // (~6e-8 relative) put these points ~0.05 off; double rounding of 3e6 is ~5e-10.
  for (const vec3& center : {vec3(0.0), vec3(1e6, -2e6, 3e6)}) {
    const Cage c = cube(center);
    const double refined[4] = {0.0, 1.0, 3.0 / 4.0, 5.0 / 9.0};
    EXPECT_LT(
        worst_distance_to_cube_points(testing::value_of(subdivide_uniform(c.mesh(), 1)), center, refined),
        5e-9)
        << center.x;
    const double limit[4] = {0.0, 68.0 / 81.0, 395.0 / 648.0, 0.5};
    EXPECT_LT(
        worst_distance_to_cube_points(testing::value_of(subdivide_uniform(c.mesh(), 1, true)), center, limit),
        5e-9)
        << center.x;
  }
}

TEST(Refine, LevelZeroIsTheCageAndRefusesFacesThatAreNotQuads) {
  // All quads: the cage itself, vertices and faces as given.
  const Cage c = cube(vec3(0.0));
  const QuadMesh q = testing::value_of(subdivide_uniform(c.mesh(), 0));
  EXPECT_EQ(q.vertices, c.v);
  EXPECT_EQ(q.quads, c.idx);
  // A triangle cannot be returned as a quad; dropping it would leave a hole.
  Cage pyramid;  // one quad and four triangles
  pyramid.v = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1};
  pyramid.sizes = {4, 3, 3, 3, 3};
  pyramid.idx = {0, 3, 2, 1, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  EXPECT_EQ(subdivide_uniform(pyramid.mesh(), 0).code(), Code::invalid_argument);
  EXPECT_EQ(subdivide_uniform(pyramid.mesh(), 0, true).code(), Code::invalid_argument);
  // From level 1 on every face is refined into quads: 4 + 4 * 3 of them.
  EXPECT_EQ(testing::value_of(subdivide_uniform(pyramid.mesh(), 1)).quads.size(), std::size_t(4 * 16));
}

}  // namespace
}  // namespace rotkit::subdiv

namespace rotkit::subdiv {
namespace {

TEST(Refine, BlenderCreasesBecomeTenTimesTheirSquareAndOthersAreRefused) {
  const double creases[4] = {0.0, 0.5, 1.0, 0.1};
  const std::vector<float> s = testing::value_of(sharpness_from_creases(creases, 4));
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], 0.0f);
  EXPECT_EQ(s[1], 2.5f);
  EXPECT_EQ(s[2], 10.0f);
  EXPECT_FLOAT_EQ(s[3], 0.1f);
  const double bad[3] = {0.5, 1.5, -1.0};
  const Result<std::vector<float>> r = sharpness_from_creases(bad, 3);
  EXPECT_EQ(r.code(), Code::invalid_argument);
  EXPECT_EQ(r.message(),
            "argument 'creases' must be within [0, 1] (Blender's edge crease), got 1.500000 at index 1");
  const double nan[1] = {std::nan("")};
  EXPECT_FALSE(sharpness_from_creases(nan, 1).ok());
}

TEST(Refine, TheCagesFirstProblemIsNamed) {
  Cage c = cube(vec3(0.0));
  c.idx[3] = 8;
  const Result<QuadMesh> r = subdivide_uniform(c.mesh(), 1);
  EXPECT_EQ(r.code(), Code::out_of_range);
  EXPECT_EQ(r.message(), "face index 8 at position 3 is out of range for 8 vertices");
  c = cube(vec3(0.0));
  c.sizes[0] = 2;
  EXPECT_EQ(subdivide_uniform(c.mesh(), 1).code(), Code::bad_topology);
  EXPECT_EQ(subdivide_uniform(cube(vec3(0.0)).mesh(), 9).message(), "level must be in 0..8, got 9");
}

}  // namespace
}  // namespace rotkit::subdiv
