#include "rotkit/subdiv/refine.hpp"

#include <memory>
#include <string>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/version.h>

#include "topology.hpp"

namespace rotkit {
namespace {

using namespace OpenSubdiv;

// Point type for Far::PrimvarRefiner (it needs Clear and AddWithWeight).
struct Point {
  double p[3];
  void Clear() { p[0] = p[1] = p[2] = 0.0; }
  void AddWithWeight(const Point& s, float w) {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
    p[2] += w * s.p[2];
  }
};

}  // namespace

QuadMesh subdivide_uniform(const PolyMesh& mesh, int level, bool limit) {
  if (level < 0 || level > 8)
    throw std::invalid_argument("level must be in 0..8, got " + std::to_string(level));
  detail::validate_poly_mesh(mesh);
  std::unique_ptr<Far::TopologyRefiner> refiner = detail::create_refiner(mesh);
  Far::TopologyRefiner::UniformOptions options(level);
  options.fullTopologyInLastLevel = limit;  // PrimvarRefiner::Limit needs the last level's full topology
  refiner->RefineUniform(options);

  std::vector<Point> verts(refiner->GetNumVerticesTotal());
  for (std::size_t i = 0; i < mesh.num_vertices; ++i)
    for (int c = 0; c < 3; ++c) verts[i].p[c] = mesh.vertices[3 * i + c];
  Far::PrimvarRefiner primvar(*refiner);
  Point* src = verts.data();
  for (int l = 1; l <= level; ++l) {
    Point* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, src, dst);
    src = dst;
  }

  const Far::TopologyLevel& last = refiner->GetLevel(level);
  std::vector<Point> on_limit;
  if (limit) {
    on_limit.resize(static_cast<std::size_t>(last.GetNumVertices()));
    Point* dst = on_limit.data();
    primvar.Limit(src, dst);
    src = on_limit.data();
  }
  QuadMesh out;
  out.vertices.resize(3 * static_cast<std::size_t>(last.GetNumVertices()));
  for (int i = 0; i < last.GetNumVertices(); ++i)
    for (int c = 0; c < 3; ++c) out.vertices[3 * i + c] = src[i].p[c];
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = last.GetFaceVertices(f);
    if (fv.size() != 4) {
      if (level == 0) continue;  // level 0 keeps only the cage's quads
      throw std::logic_error("Catmull-Clark produced a non-quad face");
    }
    for (int c = 0; c < 4; ++c) out.quads.push_back(fv[c]);
  }
  return out;
}

#define ROTKIT_STR2(x) #x
#define ROTKIT_STR(x) ROTKIT_STR2(x)
const char* opensubdiv_version() { return ROTKIT_STR(OPENSUBDIV_VERSION); }

}  // namespace rotkit
