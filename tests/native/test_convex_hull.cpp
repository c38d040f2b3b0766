// Quickhull at any scale: the hull is combinatorial, so scaling the points (or
// moving them) must not change which triangles come out. Truths are analytic
// (the unit cube) or the definition of the hull (closed, outward, every point
// below every face's plane), evaluated on the unscaled points.
#include "rotkit/geometry/convex_hull.hpp"

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "testing.hpp"

namespace rotkit::geometry {
namespace {

std::vector<double> scaled(const std::vector<double>& P, double s, double offset = 0.0) {
  std::vector<double> out(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) out[i] = (P[i] + offset) * s;
  return out;
}

vec3 point(const std::vector<double>& P, std::int32_t i) {
  return vec3(P[3 * i], P[3 * i + 1], P[3 * i + 2]);
}

// The hull, or none after a failure naming the scale.
std::vector<std::int32_t> hull_of(const std::vector<double>& P, double s) {
  Result<std::vector<std::int32_t>> hull = convex_hull(P.data(), P.size() / 3);
  if (hull.ok()) return std::move(hull).value();
  ADD_FAILURE() << "scale " << s << ": " << hull.message();
  return {};
}

// Every directed edge once, with its reverse once: a closed, consistently
// oriented triangle surface.
bool closed_and_oriented(const std::vector<std::int32_t>& H) {
  std::map<std::pair<int, int>, int> edges;
  for (std::size_t f = 0; f < H.size(); f += 3)
    for (int i = 0; i < 3; ++i) ++edges[{H[f + i], H[f + (i + 1) % 3]}];
  for (const auto& [e, count] : edges) {
    const auto rev = edges.find({e.second, e.first});
    if (count != 1 || rev == edges.end() || rev->second != 1) return false;
  }
  return !H.empty();
}

// Volume and area of the triangles H over points P (divergence theorem).
std::pair<double, double> volume_area(const std::vector<double>& P, const std::vector<std::int32_t>& H) {
  double v = 0.0, a = 0.0;
  for (std::size_t f = 0; f < H.size(); f += 3) {
    const vec3 p = point(P, H[f]), q = point(P, H[f + 1]), r = point(P, H[f + 2]);
    v += glm::dot(p, glm::cross(q, r)) / 6.0;
    a += glm::length(glm::cross(q - p, r - p)) / 2.0;
  }
  return {v, a};
}

// Beyond the scales the hull used to work at (1.0 as a control): the normals'
// length squared (coordinates to the fourth power) underflowed below ~1e-80
// and overflowed above ~1e77.
const double kScales[] = {1e-300, 0x1p-1000, 1e-100, 1e-90, 1.0, 1e77, 1e100, 0x1p1000, 1e300};

TEST(ConvexHull, TheCubeAtAnyScaleAndPosition) {
  // A 5 x 5 x 5 lattice on the unit cube: the hull is the cube, whose corners
  // are its only vertices (the other lattice points are on its faces).
  std::vector<double> L;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) L.insert(L.end(), {i * 0.25, j * 0.25, k * 0.25});
  // Moved by 10^6 only with power-of-two scales, which keep the lattice exact
  // (after a decimal one the rounding at 10^6 would exceed the tolerance).
  std::vector<std::pair<double, double>> cases;
  for (const double s : kScales) cases.push_back({s, 0.0});
  for (const double s : {0x1p-1000, 1.0, 0x1p1000}) cases.push_back({s, 1e6});
  for (const auto& [s, offset] : cases) {
    const std::vector<double> P = scaled(L, s, offset);
    const std::vector<std::int32_t> H = hull_of(P, s);
    EXPECT_TRUE(closed_and_oriented(H)) << s << " " << offset;
    const auto [v, a] = volume_area(L, H);  // on the unscaled lattice
    EXPECT_NEAR(v, 1.0, 1e-14) << s << " " << offset;
    EXPECT_NEAR(a, 6.0, 1e-13) << s << " " << offset;
    for (const std::int32_t i : H) {
      const vec3 c = point(L, i);
      EXPECT_TRUE((c.x == 0.0 || c.x == 1.0) && (c.y == 0.0 || c.y == 1.0) && (c.z == 0.0 || c.z == 1.0))
          << s << " " << offset << ": vertex " << i << " is not a corner";
    }
  }
}

TEST(ConvexHull, RandomPointsAtAnyScale) {
  std::mt19937_64 rng(17);
  std::vector<double> Q(3 * 300);
  for (std::size_t i = 0; i < Q.size() / 3; ++i) vec3_to(testing::random_vec(rng), &Q[3 * i]);
  const std::size_t n = Q.size() / 3;
  for (const double s : kScales) {
    const std::vector<double> P = scaled(Q, s);
    const std::vector<std::int32_t> H = hull_of(P, s);
    // The definition of the hull, on the unscaled points: a closed, outward
    // surface on the points with all of them below (or on) each face's plane.
    EXPECT_TRUE(closed_and_oriented(H)) << s;
    EXPECT_GT(volume_area(Q, H).first, 1.0) << s;
    double worst = -1e300;
    for (std::size_t f = 0; f < H.size(); f += 3) {
      const vec3 a = point(Q, H[f]), b = point(Q, H[f + 1]), c = point(Q, H[f + 2]);
      const vec3 nrm = glm::normalize(glm::cross(b - a, c - a));
      for (std::size_t i = 0; i < n; ++i)
        worst = std::max(worst, glm::dot(nrm, point(Q, static_cast<std::int32_t>(i)) - a));
    }
    EXPECT_LT(worst, 1e-9) << s;
  }
}

TEST(ConvexHull, DegenerateSetsAreNamedAtAnyScale) {
  // Far from unit size the old code called coplanar and collinear sets
  // "coincident" (a difference's length squared under- or overflowed).
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> flat, line, same;
  for (int i = 0; i < 40; ++i) {
    flat.insert(flat.end(), {g(rng), g(rng), 0.0});
    const double t = g(rng);
    line.insert(line.end(), {t, 2.0 * t, 3.0 * t});
    same.insert(same.end(), {1.0, 1.0, 1.0});
  }
  const std::pair<const std::vector<double>*, std::string> cases[] = {
      {&flat, "coplanar"}, {&line, "collinear"}, {&same, "coincide"}};
  for (const double s : {1e-200, 1.0, 1e200})
    for (const auto& [pts, word] : cases) {
      const std::vector<double> P = scaled(*pts, s);
      const Result<std::vector<std::int32_t>> hull = convex_hull(P.data(), P.size() / 3);
      if (hull.ok()) {
        ADD_FAILURE() << s << ": no error for " << word;
      } else {
        EXPECT_EQ(hull.code(), Code::degenerate) << s << ": " << hull.message();
        EXPECT_NE(hull.message().find(word), std::string::npos) << s << ": " << hull.message();
      }
    }
}

}  // namespace
}  // namespace rotkit::geometry
