#include "rotkit/subdiv/refine.hpp"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/version.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "topology.hpp"

namespace rotkit::subdiv {
namespace {

using namespace OpenSubdiv;

// Point type for Far::PrimvarRefinerReal<double> (it needs Clear and AddWithWeight). The weights are
// doubles too: Far::PrimvarRefiner is the float variant, and float weights (~6e-8 relative) put the
// points off by up to ~4e-8 of their distance from the origin (0.037 for a unit cube 10^6 away).
using PrimvarRefiner = Far::PrimvarRefinerReal<double>;

struct Point {
  double p[3];
  void Clear() { p[0] = p[1] = p[2] = 0.0; }
  void AddWithWeight(const Point& s, double w) {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
    p[2] += w * s.p[2];
  }
};

}  // namespace

// The level at which the limit of level `level`'s vertices is taken. PrimvarRefiner::Limit is exact
// only where no semi-sharp crease is left, and a crease's sharpness falls by one per level: with
// sharpness s it is gone at level ceil(s), and its neighbourhood is smooth one level later (at
// ceil(s) the limit is still ~1e-3 off; from ceil(s) + 1 on it matches Blender's modifier to 2e-7).
// A vertex's limit point is that of its child vertex, and in uniform refinement (child vertices of
// vertices first) level l's vertex i is vertex i of every later level: so refine on to that level,
// take the limit there, and keep the first vertices. The extra refinement stops at 2^20 faces (or
// level 8): past that, points next to the sharpest semi-sharp creases stay off the surface, less
// the further it got. A mesh already over 2^20 faces at `level` gets no extra refinement.
constexpr double kLimitFaceBudget = 1048576.0;

int limit_level(const PolyMesh& mesh, int level) {
  float semi = 0.0f;
  for (std::size_t i = 0; i < mesh.num_creases; ++i) {
    const float s = mesh.crease_sharpness[i];
    if (s > 0.0f && s < Sdc::Crease::SHARPNESS_INFINITE && s > semi) semi = s;
  }
  const int target = std::max(level, static_cast<int>(std::ceil(semi)) + 1);
  // Faces at `level`: a quad gives 4^level, an n-gon n 4^(level - 1).
  double faces = 0.0;
  for (std::size_t f = 0; f < mesh.num_faces; ++f)
    faces += mesh.face_sizes[f] == 4 ? std::pow(4.0, level)
                                     : (level == 0 ? 1.0 : mesh.face_sizes[f] * std::pow(4.0, level - 1));
  int reached = level;
  while (reached < target && reached < 8 && faces * 4.0 <= kLimitFaceBudget) {
    faces *= 4.0;
    ++reached;
  }
  return reached;
}

Result<QuadMesh> subdivide_uniform(const PolyMesh& mesh, int level, bool limit) {
  if (level < 0 || level > 8)
    return Status(Code::invalid_argument, "level must be in 0..8, got " + std::to_string(level));
  Status valid = detail::validate_poly_mesh(mesh);
  if (!valid.ok()) return valid;
  // Level 0 is the cage itself, and the result holds quads only: a cage with another face cannot be
  // returned whole, and dropping that face would leave a hole (an open mesh for mass_properties).
  if (level == 0)
    for (std::size_t f = 0; f < mesh.num_faces; ++f)
      if (mesh.face_sizes[f] != 4)
        return Status(Code::invalid_argument,
                      "level 0 returns the cage's faces as quads, but face " + std::to_string(f) + " has " +
                          std::to_string(mesh.face_sizes[f]) +
                          " corners; use level >= 1 (it splits an n-gon into n quads)");
  Result<std::unique_ptr<Far::TopologyRefiner>> created = detail::create_refiner(mesh);
  if (!created.ok()) return created.status();
  std::unique_ptr<Far::TopologyRefiner> refiner = std::move(*created);
  const int deepest = limit ? limit_level(mesh, level) : level;
  Far::TopologyRefiner::UniformOptions options(deepest);
  options.fullTopologyInLastLevel = limit;  // PrimvarRefiner::Limit needs the last level's full topology
  refiner->RefineUniform(options);

  std::vector<Point> verts(refiner->GetNumVerticesTotal());
  for (std::size_t i = 0; i < mesh.num_vertices; ++i)
    for (int c = 0; c < 3; ++c) verts[i].p[c] = mesh.vertices[3 * i + c];
  const PrimvarRefiner primvar(*refiner);
  Point* src = verts.data();
  for (int l = 1; l <= deepest; ++l) {
    Point* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, src, dst);
    src = dst;
  }

  const Far::TopologyLevel& last = refiner->GetLevel(level);
  std::vector<Point> on_limit;
  if (limit) {
    on_limit.resize(static_cast<std::size_t>(refiner->GetLevel(deepest).GetNumVertices()));
    Point* dst = on_limit.data();
    primvar.Limit(src, dst);
    src = on_limit.data();  // its first last.GetNumVertices() points are level `level`'s vertices
  }
  QuadMesh out;
  out.vertices.resize(3 * static_cast<std::size_t>(last.GetNumVertices()));
  for (int i = 0; i < last.GetNumVertices(); ++i)
    for (int c = 0; c < 3; ++c) out.vertices[3 * i + c] = src[i].p[c];
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = last.GetFaceVertices(f);
    if (fv.size() != 4) throw std::logic_error("Catmull-Clark produced a non-quad face");
    for (int c = 0; c < 4; ++c) out.quads.push_back(fv[c]);
  }
  return out;
}

Result<std::vector<float>> sharpness_from_creases(const double* creases, std::size_t n) {
  std::vector<float> sharpness(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double c = creases[i];
    if (!(c >= 0.0 && c <= 1.0))
      return Status(Code::invalid_argument,
                    "argument 'creases' must be within [0, 1] (Blender's edge crease), got " +
                        std::to_string(c) + " at index " + std::to_string(i));
    sharpness[i] = crease_to_sharpness(static_cast<float>(c));
  }
  return sharpness;
}

#define ROTKIT_STR2(x) #x
#define ROTKIT_STR(x) ROTKIT_STR2(x)
const char* opensubdiv_version() { return ROTKIT_STR(OPENSUBDIV_VERSION); }

}  // namespace rotkit::subdiv
