// Matrices that may carry scale or shear -> rotations and dual quaternions, and back.
// Conventions: rotkit/conventions.hpp (4x4: translation in the last column).
#pragma once

#include "rotkit/math/dualquat.hpp"
#include "rotkit/math/nearest_rotation.hpp"

namespace rotkit {

// Matrices within this of orthonormal (max |M^T M - I|) go straight to
// Shepperd's method; others are orthonormalized by nearest_rotation first.
constexpr double kOrthonormalTolerance = 1e-10;

enum class AffineIssue { ok, singular, reflection, not_affine };

// q (w >= 0) of the rotation nearest to M (scale and shear removed).
MatrixIssue quat_from_matrix_any(const mat3& M, quat* q);

// Upper-left 3x3 of a 4x4 matrix; `not_affine` unless the last row is
// (0, 0, 0, 1) to within 1e-12.
AffineIssue check_affine(const mat4& M);

// Rotation nearest to M's 3x3 block (as quat_from_matrix_any), translation
// M's last column. M must be affine.
AffineIssue dq_from_matrix(const mat4& M, DualQuat* d);

// 4x4 rigid transform of dq_normalize(d).
mat4 matrix_from_dq(const DualQuat& d);

}  // namespace rotkit
