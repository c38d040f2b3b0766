// Catmull-Clark subdivision. OpenSubdiv is wrapped here and in
// native/src/subdiv/ only: no OpenSubdiv type appears in any rotkit header.
#pragma once

#include <cstddef>
#include <vector>

#include "rotkit/status.hpp"

namespace rotkit::subdiv {

struct PolyMesh {
  const double* vertices = nullptr;  // #V by 3, row-major
  std::size_t num_vertices = 0;
  const int* face_sizes = nullptr;  // #F corner counts (each >= 3)
  std::size_t num_faces = 0;
  const int* face_indices = nullptr;  // sum(face_sizes) vertex indices, faces in order
  std::size_t num_indices = 0;
  const int* crease_edges = nullptr;         // #C by 2 vertex index pairs of creased edges
  const float* crease_sharpness = nullptr;   // #C OpenSubdiv sharpness (0 smooth .. 10 infinitely sharp)
  std::size_t num_creases = 0;
};

// Blender's edge crease (0..1, the "crease_edge" attribute) as OpenSubdiv sharpness: c^2 * 10.
inline float crease_to_sharpness(float crease) {
  const float c = crease < 0.0f ? 0.0f : (crease > 1.0f ? 1.0f : crease);
  return c * c * 10.0f;
}

// #C Blender crease values as OpenSubdiv sharpness (crease_to_sharpness of
// each, as float), for PolyMesh::crease_sharpness. Code::invalid_argument
// naming the first value outside [0, 1] (or NaN) by its index.
Result<std::vector<float>> sharpness_from_creases(const double* creases, std::size_t n);

struct QuadMesh {
  std::vector<double> vertices;  // #V' by 3, row-major
  std::vector<int> quads;        // #Q by 4 vertex indices
};

// Uniform Catmull-Clark refinement to `level` (0 returns the cage itself, which
// must then be all quads). Boundaries interpolate edges
// (like Blender's Subdivision Surface modifier with Boundary Smooth = All);
// creased edges follow their sharpness. limit = true moves every vertex of the
// last level onto the limit surface (like the modifier's Use Limit Surface,
// on by default in Blender): a watertight mesh whose vertices lie on the limit
// surface (exactly, except next to creases still sharper than the levels
// refined, where the crease rule places them). Code::invalid_argument for a
// level outside 0..8 and at level 0 for a cage with a face that is not a quad;
// the cage's first problem otherwise: Code::bad_topology (face sizes, what
// OpenSubdiv rejects), Code::out_of_range (an index), Code::invalid_argument
// (no vertices or faces, a negative sharpness).
Result<QuadMesh> subdivide_uniform(const PolyMesh& mesh, int level, bool limit = false);

// The OpenSubdiv version this build links, e.g. "v3_5_0".
const char* opensubdiv_version();

}  // namespace rotkit::subdiv
