#include "topology.hpp"

#include <string>

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

namespace rotkit::subdiv::detail {

using namespace OpenSubdiv;

Status validate_poly_mesh(const PolyMesh& m) {
  if (m.num_vertices == 0) return Status(Code::invalid_argument, "mesh has no vertices");
  if (m.num_faces == 0) return Status(Code::invalid_argument, "mesh has no faces");
  std::size_t total = 0;
  for (std::size_t f = 0; f < m.num_faces; ++f) {
    if (m.face_sizes[f] < 3)
      return Status(Code::bad_topology, "face " + std::to_string(f) + " has " +
                                            std::to_string(m.face_sizes[f]) + " corners (needs >= 3)");
    total += static_cast<std::size_t>(m.face_sizes[f]);
  }
  if (total != m.num_indices)
    return Status(Code::bad_topology, "face_sizes sum to " + std::to_string(total) + " but there are " +
                                          std::to_string(m.num_indices) + " face indices");
  for (std::size_t i = 0; i < m.num_indices; ++i)
    if (m.face_indices[i] < 0 || static_cast<std::size_t>(m.face_indices[i]) >= m.num_vertices)
      return Status(Code::out_of_range, "face index " + std::to_string(m.face_indices[i]) + " at position " +
                                            std::to_string(i) + " is out of range for " +
                                            std::to_string(m.num_vertices) + " vertices");
  for (std::size_t i = 0; i < 2 * m.num_creases; ++i)
    if (m.crease_edges[i] < 0 || static_cast<std::size_t>(m.crease_edges[i]) >= m.num_vertices)
      return Status(Code::out_of_range, "crease edge " + std::to_string(i / 2) + " names vertex " +
                                            std::to_string(m.crease_edges[i]) + ", out of range for " +
                                            std::to_string(m.num_vertices) + " vertices");
  for (std::size_t i = 0; i < m.num_creases; ++i)
    if (!(m.crease_sharpness[i] >= 0.0f))
      return Status(Code::invalid_argument,
                    "crease " + std::to_string(i) + " has a negative or NaN sharpness");
  return Status();
}

Result<std::unique_ptr<Far::TopologyRefiner>> create_refiner(const PolyMesh& mesh) {
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(mesh.num_vertices);
  desc.numFaces = static_cast<int>(mesh.num_faces);
  desc.numVertsPerFace = mesh.face_sizes;
  desc.vertIndicesPerFace = mesh.face_indices;
  desc.numCreases = static_cast<int>(mesh.num_creases);
  desc.creaseVertexIndexPairs = mesh.crease_edges;
  desc.creaseWeights = mesh.crease_sharpness;
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) return Status(Code::bad_topology, "OpenSubdiv rejected the mesh topology");
  return refiner;
}

}  // namespace rotkit::subdiv::detail
