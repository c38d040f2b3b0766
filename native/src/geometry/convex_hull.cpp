#include "rotkit/geometry/convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "rotkit/conventions.hpp"
#include "numeric.hpp"

namespace rotkit::geometry {
namespace {

using detail::binary_exponent;
using detail::Pow2;

// One hull triangle. Edge i runs v[i] -> v[(i + 1) % 3]; nb[i] is the face on
// the other side of it (which holds the same edge reversed).
struct Face {
  int v[3];
  int nb[3] = {-1, -1, -1};
  vec3 normal{0.0};  // unit outward normal (zero for a numerically degenerate face)
  double offset = 0.0;  // plane: dot(normal, x) = offset
  bool alive = true;
  bool visible = false;  // scratch flag while one point is added
  std::vector<int> outside;  // points above this face, not yet on the hull
  int farthest = -1;
  double farthest_dist = 0.0;
};

class Quickhull {
 public:
  // n fits an int32 (convex_hull checks).
  Quickhull(const double* points, std::size_t n) : n_(n) {
    // Work relative to the bounding-box center (precision far from the origin)
    // and at unit size: the predicates multiply up to four coordinates (a
    // normal's length squared), which underflowed below ~1e-80 and overflowed
    // above ~1e77, so the hull depended on the scale of the points. The scale
    // is a power of two: exact, it commutes with every operation below, so the
    // hull is the one the raw coordinates gave, bit for bit, wherever they
    // neither under- nor overflowed. Halves first, so that neither the center
    // nor the extent can overflow (nor the differences to the center).
    vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) {
      const vec3 p = vec3_from(points + 3 * i);
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const vec3 center = 0.5 * lo + 0.5 * hi;
    const Pow2 unit(n ? -binary_exponent(glm::max(hi - center, center - lo)) : 0);
    P_.resize(n);
    for (std::size_t i = 0; i < n; ++i) P_[i] = unit(vec3_from(points + 3 * i) - center);
    diag_ = n ? 2.0 * glm::length(unit(0.5 * hi - 0.5 * lo)) : 0.0;
    tol_ = 1e-11 * diag_;
  }

  Result<std::vector<std::int32_t>> run() {
    if (n_ < 4)
      return Status(Code::degenerate, "convex hull needs at least 4 points, got " + std::to_string(n_));
    Status simplex = initial_simplex();
    if (!simplex.ok()) return simplex;
    while (!pending_.empty()) {
      const int f = pending_.back();
      pending_.pop_back();
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      if (!add_point(f)) return breakdown();
    }
    return output();
  }

 private:
  double dist(const Face& f, int p) const { return glm::dot(f.normal, P_[p]) - f.offset; }

  int make_face(int a, int b, int c) {
    Face f;
    f.v[0] = a;
    f.v[1] = b;
    f.v[2] = c;
    const vec3 n = glm::cross(P_[b] - P_[a], P_[c] - P_[a]);
    const double len = glm::length(n);
    if (len > 0.0) f.normal = n / len;
    // Offset from the centroid: the same plane whichever corner is used.
    f.offset = glm::dot(f.normal, (P_[a] + P_[b] + P_[c]) / 3.0);
    faces_.push_back(std::move(f));
    return static_cast<int>(faces_.size()) - 1;
  }

  // Index of edge (a -> b) in face g, or -1.
  int edge_index(const Face& g, int a, int b) const {
    for (int i = 0; i < 3; ++i)
      if (g.v[i] == a && g.v[(i + 1) % 3] == b) return i;
    return -1;
  }

  void assign(int p, const int* candidates, std::size_t count) {
    int best = -1;
    double best_d = tol_;
    for (std::size_t k = 0; k < count; ++k) {
      const double d = dist(faces_[candidates[k]], p);
      if (d > best_d) {
        best_d = d;
        best = candidates[k];
      }
    }
    if (best < 0) return;  // inside (or within tolerance of) the hull: never a hull vertex
    Face& f = faces_[best];
    if (f.outside.empty()) pending_.push_back(best);
    f.outside.push_back(p);
    if (best_d > f.farthest_dist) {
      f.farthest_dist = best_d;
      f.farthest = p;
    }
  }

  Status initial_simplex() {
    // The extreme points along x, y, z; the farthest pair of them.
    int ext[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < n_; ++i)
      for (int a = 0; a < 3; ++a) {
        if (P_[i][a] < P_[ext[2 * a]][a]) ext[2 * a] = static_cast<int>(i);
        if (P_[i][a] > P_[ext[2 * a + 1]][a]) ext[2 * a + 1] = static_cast<int>(i);
      }
    int i0 = 0, i1 = 0;
    double best = -1.0;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        const double d = glm::length(P_[ext[a]] - P_[ext[b]]);
        if (d > best) {
          best = d;
          i0 = ext[a];
          i1 = ext[b];
        }
      }
    if (!(best > tol_ && diag_ > 0.0)) return Status(Code::degenerate, "convex hull: all points coincide");
    const vec3 u = glm::normalize(P_[i1] - P_[i0]);
    int i2 = -1;
    best = tol_;
    for (std::size_t i = 0; i < n_; ++i) {
      const double d = glm::length(glm::cross(P_[i] - P_[i0], u));
      if (d > best) {
        best = d;
        i2 = static_cast<int>(i);
      }
    }
    if (i2 < 0) return Status(Code::degenerate, "convex hull: all points are collinear (no volume)");
    const vec3 n = glm::normalize(glm::cross(P_[i1] - P_[i0], P_[i2] - P_[i0]));
    int i3 = -1;
    best = tol_;
    for (std::size_t i = 0; i < n_; ++i) {
      const double d = std::abs(glm::dot(P_[i] - P_[i0], n));
      if (d > best) {
        best = d;
        i3 = static_cast<int>(i);
      }
    }
    if (i3 < 0) return Status(Code::degenerate, "convex hull: all points are coplanar (no volume)");
    // Orient so that i3 is below face (i0, i1, i2).
    if (glm::dot(P_[i3] - P_[i0], n) > 0.0) std::swap(i1, i2);
    const int f[4] = {make_face(i0, i1, i2), make_face(i0, i3, i1), make_face(i1, i3, i2), make_face(i2, i3, i0)};
    for (int a = 0; a < 4; ++a)
      for (int e = 0; e < 3; ++e) {
        Face& fa = faces_[f[a]];
        for (int b = 0; b < 4; ++b)
          if (b != a && edge_index(faces_[f[b]], fa.v[(e + 1) % 3], fa.v[e]) >= 0) fa.nb[e] = f[b];
      }
    for (std::size_t i = 0; i < n_; ++i) {
      const int p = static_cast<int>(i);
      if (p == i0 || p == i1 || p == i2 || p == i3) continue;
      assign(p, f, 4);
    }
    return Status();
  }

  // Adds the farthest outside point of face `seed`: the faces it sees go, a
  // fan from it to their horizon comes. False at a numerical breakdown.
  bool add_point(int seed) {
    const int eye = faces_[seed].farthest;
    visible_.clear();
    horizon_.clear();
    // Depth-first search over visible faces (iterative: the visible region can be large).
    struct Frame {
      int face, entered, k;
    };
    std::vector<Frame> stack;
    faces_[seed].visible = true;
    visible_.push_back(seed);
    stack.push_back({seed, -1, 0});
    while (!stack.empty()) {
      Frame& fr = stack.back();
      if (fr.k == 3) {
        stack.pop_back();
        continue;
      }
      const int i = fr.entered < 0 ? fr.k : (fr.entered + fr.k) % 3;
      ++fr.k;
      if (i == fr.entered) continue;
      const Face& f = faces_[fr.face];
      const int g = f.nb[i];
      if (faces_[g].visible) continue;
      if (dist(faces_[g], eye) > tol_) {
        faces_[g].visible = true;
        visible_.push_back(g);
        const int j = edge_index(faces_[g], f.v[(i + 1) % 3], f.v[i]);
        if (j < 0) return false;
        stack.push_back({g, j, 1});  // k = 1: the edge after the one we came through
      } else {
        horizon_.push_back({fr.face, i});
      }
    }

    // New faces (u, w, eye) on every horizon edge u -> w.
    start_of_.clear();
    new_faces_.clear();
    for (const auto& [fi, i] : horizon_) {
      const int u = faces_[fi].v[i], w = faces_[fi].v[(i + 1) % 3], g = faces_[fi].nb[i];
      const int nf = make_face(u, w, eye);
      faces_[nf].nb[0] = g;
      const int j = edge_index(faces_[g], w, u);
      if (j < 0) return false;
      faces_[g].nb[j] = nf;
      if (!start_of_.emplace(u, nf).second) return false;
      new_faces_.push_back(nf);
    }
    for (const int nf : new_faces_) {
      const int w = faces_[nf].v[1];
      const auto it = start_of_.find(w);
      if (it == start_of_.end()) return false;
      faces_[nf].nb[1] = it->second;  // its edge 2 is eye -> w
      faces_[it->second].nb[2] = nf;
    }
    // The visible faces go; their outside points look for a new face.
    for (const int f : visible_) {
      Face& face = faces_[f];
      face.alive = false;
      std::vector<int> pts;
      pts.swap(face.outside);
      for (const int p : pts)
        if (p != eye) assign(p, new_faces_.data(), new_faces_.size());
    }
    return true;
  }

  static Status breakdown() {
    return Status(Code::degenerate,
                  "convex hull: numerical breakdown (non-simple horizon); the points are too degenerate");
  }

  Result<std::vector<std::int32_t>> output() const {
    std::vector<std::int32_t> tri;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Face& face = faces_[f];
      if (!face.alive) continue;
      // Every edge is shared with one live face holding it reversed.
      for (int i = 0; i < 3; ++i) {
        const Face& g = faces_[face.nb[i]];
        const int j = edge_index(g, face.v[(i + 1) % 3], face.v[i]);
        if (!g.alive || j < 0 || g.nb[j] != static_cast<int>(f)) return breakdown();
      }
      tri.insert(tri.end(), face.v, face.v + 3);
    }
    return tri;
  }

  std::size_t n_;
  std::vector<vec3> P_;
  double diag_ = 0.0, tol_ = 0.0;
  std::vector<Face> faces_;
  std::vector<int> pending_;  // faces that may have outside points
  std::vector<int> visible_;
  std::vector<std::pair<int, int>> horizon_;  // (visible face, edge index)
  std::unordered_map<int, int> start_of_;      // horizon edge start vertex -> new face
  std::vector<int> new_faces_;
};

}  // namespace

Result<std::vector<std::int32_t>> convex_hull(const double* points, std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    return Status(Code::invalid_argument, "convex hull: too many points");
  return Quickhull(points, n).run();
}

}  // namespace rotkit::geometry
