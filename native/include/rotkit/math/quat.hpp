// Quaternion basics. Conventions: rotkit/conventions.hpp.
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit {

// Rotation matrix of a unit quaternion q (columns are the rotated basis axes).
mat3 matrix_from_quat(const quat& q);

// Unit quaternion (w >= 0) of a proper rotation matrix R, by Shepperd's method
// (pivot on the largest of w^2, x^2, y^2, z^2, so no branch loses precision).
// R is assumed orthonormal with det +1.
quat quat_from_matrix(const mat3& R);

// q with w >= 0 (the same rotation: q and -q are one rotation).
inline quat quat_canonical(const quat& q) { return q.w < 0.0 ? -q : q; }

}  // namespace rotkit
