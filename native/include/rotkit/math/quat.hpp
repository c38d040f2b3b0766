// Quaternion basics: products, rotation of vectors, matrices, axis-angle.
// Conventions: rotkit/conventions.hpp (Hamilton, active, q2 * q1 applies q1
// first, v' = q v q^-1). Functions that read a rotation from q use q / |q|;
// callers reject zero quaternions before calling.
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit::math {

// Hamilton product a * b (applies b first). Not normalized.
inline quat quat_mul(const quat& a, const quat& b) { return a * b; }

// Conjugate (w, -x, -y, -z); the inverse rotation of a unit quaternion.
inline quat quat_conj(const quat& q) { return glm::conjugate(q); }

// sqrt(x^2 + y^2 + z^2) without under/overflow (scaled by the largest |component|).
// Our own, not std::hypot: libm's hypot is a GLIBC_2.35 symbol, which would
// raise the wheel's manylinux tag.
double safe_norm(double x, double y, double z);

// v / |v| without under/overflow (scaled by its largest component); v != 0.
vec3 vec_normalize(const vec3& v);

// |q| without under/overflow (any finite q; inf only past DBL_MAX).
double quat_norm(const quat& q);

// q * 2^-e with e the exponent of q's largest |component| (exact; e = 0 for
// a zero or non-finite q): q at unit size, whatever its magnitude.
quat quat_unit_scaled(const quat& q, int* e);

// q / |q|; q itself when |q|^2 is 1 to within 4 ulp (so unit inputs pass
// through bit for bit). |q| must be > 0 (squared norm above DBL_MIN); any
// finite q above that, however large.
quat quat_normalize(const quat& q);

// True when q has a usable norm: |q|^2 above DBL_MIN (|q| > ~1.5e-154), finite.
bool quat_is_nonzero(const quat& q);

// q with w >= 0 (the same rotation: q and -q are one rotation).
inline quat quat_canonical(const quat& q) { return q.w < 0.0 ? -q : q; }

// R(q) v for the rotation of q / |q|.
vec3 quat_rotate(const quat& q, const vec3& v);

// Rotation matrix of q / |q| (columns are the rotated basis axes).
mat3 matrix_from_quat(const quat& q);

// Unit quaternion (w >= 0) of a proper rotation matrix R, by Shepperd's method
// (pivot on the largest of w^2, x^2, y^2, z^2, so no branch loses precision).
// R is assumed orthonormal with det +1 (see nearest_rotation otherwise).
quat quat_from_matrix(const mat3& R);

// Rotation by `angle` (radians, right-hand rule) about axis / |axis|; |axis| > 0.
quat quat_from_axis_angle(const vec3& axis, double angle);

// Axis (unit) and angle in [0, pi] of q / |q| (the w >= 0 representative);
// angle = 2 atan2(|v|, |w|). The identity gives axis (1, 0, 0), angle 0.
void axis_angle_from_quat(const quat& q, vec3* axis, double* angle);

// Rotation angle in [0, pi] of a^-1 b, i.e. between the rotations a and b
// (both normalized; insensitive to the sign of either). Uses atan2, not acos.
double quat_angle(const quat& a, const quat& b);

}  // namespace rotkit::math
