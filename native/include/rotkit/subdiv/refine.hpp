// Catmull-Clark subdivision. OpenSubdiv is wrapped here and in
// native/src/subdiv/ only: no OpenSubdiv type appears in any rotkit header.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace rotkit {

struct PolyMesh {
  const double* vertices = nullptr;  // #V by 3, row-major
  std::size_t num_vertices = 0;
  const int* face_sizes = nullptr;  // #F corner counts (each >= 3)
  std::size_t num_faces = 0;
  const int* face_indices = nullptr;  // sum(face_sizes) vertex indices, faces in order
  std::size_t num_indices = 0;
};

struct QuadMesh {
  std::vector<double> vertices;  // #V' by 3, row-major
  std::vector<int> quads;        // #Q by 4 vertex indices
};

// Uniform Catmull-Clark refinement to `level` (0 returns the cage's vertices
// and, for quads only, its faces). Boundaries interpolate edges
// (like Blender's Subdivision Surface modifier with Boundary Smooth = All).
// Throws std::invalid_argument for bad topology (sizes, index ranges).
QuadMesh subdivide_uniform(const PolyMesh& mesh, int level);

// The OpenSubdiv version this build links, e.g. "v3_5_0".
const char* opensubdiv_version();

}  // namespace rotkit
