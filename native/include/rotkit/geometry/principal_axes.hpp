// Orientation of a point cloud: covariance, diagonalized (long, medium, short
// axes), plus the oriented box of the points in that frame.
// Conventions: rotkit/conventions.hpp.
#pragma once

#include <cstddef>

#include "rotkit/conventions.hpp"
#include "rotkit/status.hpp"

namespace rotkit::geometry {

struct PrincipalAxes {
  vec3 center;       // weighted mean of the points
  quat orientation;  // columns of R(orientation): long, medium, short axis; w >= 0
  vec3 variances;    // covariance eigenvalues, descending (units: length^2)
  vec3 box_center;   // center of the oriented bounding box, world coordinates
  vec3 box_size;     // full side lengths of that box along the three axes
};

// points   #N by 3, row-major (x, y, z per point), finite, N >= 1
// weights  #N non-negative weights with a positive sum, or nullptr for all ones
// Code::invalid_argument for no points, a negative weight (the first, by
// index) or a zero weight sum. Sums run over deviations from the bounding-box center, compensated and at
// unit size (a power of two), so the center is within about an ulp however
// far the cloud is from the origin, and the orientation and box do not depend
// on its scale; a variance beyond the largest double comes out inf.
Result<PrincipalAxes> principal_axes(const double* points, const double* weights, std::size_t n);

}  // namespace rotkit::geometry
