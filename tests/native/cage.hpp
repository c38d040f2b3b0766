// A polygon cage held in vectors, for the subdivision tests: mesh() is the
// PolyMesh view the refiner and the limit evaluator take.
#pragma once

#include <vector>

#include "rotkit/subdiv/refine.hpp"

namespace rotkit::testing {

struct Cage {
  std::vector<double> v;
  std::vector<int> sizes, idx;
  subdiv::PolyMesh mesh() const {
    subdiv::PolyMesh m;
    m.vertices = v.data();
    m.num_vertices = v.size() / 3;
    m.face_sizes = sizes.data();
    m.num_faces = sizes.size();
    m.face_indices = idx.data();
    m.num_indices = idx.size();
    return m;
  }
};

}  // namespace rotkit::testing
