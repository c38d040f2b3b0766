#include "rotkit/subdiv/refine.hpp"

#include <memory>
#include <string>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/version.h>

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

void validate(const PolyMesh& m, int level) {
  if (level < 0 || level > 8)
    throw std::invalid_argument("level must be in 0..8, got " + std::to_string(level));
  if (m.num_vertices == 0) throw std::invalid_argument("mesh has no vertices");
  if (m.num_faces == 0) throw std::invalid_argument("mesh has no faces");
  std::size_t total = 0;
  for (std::size_t f = 0; f < m.num_faces; ++f) {
    if (m.face_sizes[f] < 3)
      throw std::invalid_argument("face " + std::to_string(f) + " has " +
                                  std::to_string(m.face_sizes[f]) + " corners (needs >= 3)");
    total += static_cast<std::size_t>(m.face_sizes[f]);
  }
  if (total != m.num_indices)
    throw std::invalid_argument("face_sizes sum to " + std::to_string(total) + " but there are " +
                                std::to_string(m.num_indices) + " face indices");
  for (std::size_t i = 0; i < m.num_indices; ++i)
    if (m.face_indices[i] < 0 || static_cast<std::size_t>(m.face_indices[i]) >= m.num_vertices)
      throw std::invalid_argument("face index " + std::to_string(m.face_indices[i]) + " at position " +
                                  std::to_string(i) + " is out of range for " +
                                  std::to_string(m.num_vertices) + " vertices");
}

}  // namespace

QuadMesh subdivide_uniform(const PolyMesh& mesh, int level) {
  validate(mesh, level);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(mesh.num_vertices);
  desc.numFaces = static_cast<int>(mesh.num_faces);
  desc.numVertsPerFace = mesh.face_sizes;
  desc.vertIndicesPerFace = mesh.face_indices;

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) throw std::invalid_argument("OpenSubdiv rejected the mesh topology");
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(level));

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
