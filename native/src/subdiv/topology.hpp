// Internal to native/src/subdiv: cage validation and the OpenSubdiv refiner
// shared by refine.cpp and limit.cpp.
#pragma once

#include <memory>

#include <opensubdiv/far/topologyRefiner.h>

#include "rotkit/subdiv/refine.hpp"

namespace rotkit::detail {

// Throws std::invalid_argument naming the first problem (sizes, index ranges).
void validate_poly_mesh(const PolyMesh& mesh);

// An unrefined Catmull-Clark refiner of a validated cage, boundaries
// interpolating edges. Throws std::invalid_argument if OpenSubdiv rejects it.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> create_refiner(const PolyMesh& mesh);

}  // namespace rotkit::detail
