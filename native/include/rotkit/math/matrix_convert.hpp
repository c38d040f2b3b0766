// Matrices that may carry scale or shear -> rotations and dual quaternions, and back.
// Conventions: rotkit/conventions.hpp (4x4: translation in the last column).
#pragma once

#include "rotkit/math/dualquat.hpp"
#include "rotkit/math/nearest_rotation.hpp"

namespace rotkit::math {

// Matrices within this of orthonormal (max |M^T M - I|) go straight to
// Shepperd's method; others are orthonormalized by nearest_rotation first.
constexpr double kOrthonormalTolerance = 1e-10;

// q (w >= 0) of the rotation nearest to M (scale and shear removed);
// Code::singular or Code::reflection as nearest_rotation.
Result<quat> quat_from_matrix_any(const mat3& M);

// Code::not_affine unless the last row of M is (0, 0, 0, 1) to within 1e-12.
Status check_affine(const mat4& M);

// Rotation nearest to M's 3x3 block (as quat_from_matrix_any), translation
// M's last column. Code::not_affine (checked first), singular or reflection.
Result<DualQuat> dq_from_matrix(const mat4& M);

// 4x4 rigid transform of dq_normalize(d).
mat4 matrix_from_dq(const DualQuat& d);

}  // namespace rotkit::math
