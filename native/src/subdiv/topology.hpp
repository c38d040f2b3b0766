// Internal to native/src/subdiv: cage validation and the OpenSubdiv refiner
// shared by refine.cpp and limit.cpp.
#pragma once

#include <opensubdiv/far/topologyRefiner.h>

#include <memory>

#include "rotkit/status.hpp"
#include "rotkit/subdiv/refine.hpp"

namespace rotkit::subdiv::detail {

// The first problem of the cage (sizes, index ranges), or ok.
Status validate_poly_mesh(const PolyMesh& mesh);

// An unrefined Catmull-Clark refiner of a validated cage, boundaries
// interpolating edges. Code::bad_topology if OpenSubdiv rejects it.
Result<std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>> create_refiner(const PolyMesh& mesh);

}  // namespace rotkit::subdiv::detail
