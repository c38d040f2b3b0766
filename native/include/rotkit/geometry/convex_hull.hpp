// Convex hull of a point set in 3D (Quickhull, Barber et al. 1996).
// Conventions: rotkit/conventions.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rotkit/status.hpp"

namespace rotkit::geometry {

// points  #N by 3 row-major positions (finite)
// Returns the hull as #H by 3 vertex indices into points (flattened, 3 per
// triangle), oriented outwards (counter-clockwise seen from outside), closed
// and consistently oriented. Coplanar hull facets come out as several
// triangles. Points closer to the hull than the tolerance (1e-11 of the
// bounding-box diagonal) may be left out of it. The result does not depend on
// the scale or position of the points: they are taken about their bounding-box
// center and brought to unit size by a power of two (exact) first.
// Code::degenerate when there are fewer than 4 points, when they are (nearly)
// coincident, collinear or coplanar (the hull has no volume), or when the
// construction breaks down numerically (a non-simple horizon).
Result<std::vector<std::int32_t>> convex_hull(const double* points, std::size_t n);

}  // namespace rotkit::geometry
