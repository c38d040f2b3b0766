// Diagonalization of symmetric 3x3 matrices by Jacobi rotations accumulated
// directly in a quaternion (Melax, "Working With 3D Rotations").
// Conventions: rotkit/conventions.hpp.
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit::math {

struct Eigen3 {
  quat orientation;  // unit, w >= 0; columns of R(orientation) are the eigenvectors
  vec3 values;       // eigenvalues, sorted descending, values[i] belongs to column i
  int sweeps = 0;    // Jacobi rotations applied
};

// S = R diag(values) R^T with R = matrix_from_quat(orientation), R right-handed.
// Only the symmetric part of S is used ((S + S^T) / 2). Repeated eigenvalues
// are fine: the axes are then any orthonormal basis of the eigenspace.
Eigen3 diagonalize(const mat3& S);

}  // namespace rotkit::math
