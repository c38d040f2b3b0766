// Orientation of a point cloud: covariance, diagonalized (long, medium, short
// axes), plus the oriented box of the points in that frame.
// Conventions: rotkit/conventions.hpp.
#pragma once

#include <array>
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
  // Whether each axis (long, medium, short) is determined by the points. An axis is
  // undefined where its variance equals another's (within tol of the largest): any
  // rotation of the axes within that plane fits the points equally well, so the axis
  // returned there is an arbitrary (deterministic, orthonormal, right-handed) choice.
  // Collinear points: only the long axis (the line) is defined; coplanar points with
  // distinct in-plane variances: all three (the short axis is the plane's normal); a
  // regular polygon: only the short axis; a cube's corners: none.
  std::array<bool, 3> defined = {true, true, true};
  // The number of dimensions the points span: 1 collinear, 2 coplanar, 3 otherwise
  // (a variance within tol of the largest counts as zero).
  int dimension = 3;
};

// Default relative tolerance of PrincipalAxes::defined and ::dimension.
inline constexpr double kPrincipalAxesTol = 1e-6;

// points   #N by 3, row-major (x, y, z per point), finite, N >= 1
// weights  #N non-negative weights with a positive sum, or nullptr for all ones
// tol      relative to the largest variance, in [0, 1): variances closer than
//          tol * largest count as equal (axes undefined), variances below it as zero
// Code::invalid_argument for no points, a single point or all points (of
// positive weight) at one position (no axis is defined: the message says which),
// a negative weight (the first, by index), a zero weight sum or a bad tol. Sums run over deviations from the bounding-box center, compensated and at
// unit size (a power of two), so the center is within about an ulp however
// far the cloud is from the origin, and the orientation and box do not depend
// on its scale; a variance beyond the largest double comes out inf.
Result<PrincipalAxes> principal_axes(const double* points, const double* weights, std::size_t n,
                                     double tol = kPrincipalAxesTol);

}  // namespace rotkit::geometry
