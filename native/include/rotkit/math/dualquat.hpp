// Dual quaternions for rigid transforms: dq = real + eps dual, with
// dual = 1/2 (0, t) real for rotation `real` followed by translation t.
// Conventions: rotkit/conventions.hpp; array layout [rw, rx, ry, rz, dw, dx, dy, dz].
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit::math {

struct DualQuat {
  quat real{1.0, 0.0, 0.0, 0.0};  // rotation
  quat dual{0.0, 0.0, 0.0, 0.0};  // 1/2 (0, t) * real
};

// dq from an [rw, rx, ry, rz, dw, dx, dy, dz] array, and back.
inline DualQuat dq_from_array(const double* p) { return {quat_from_wxyz(p), quat_from_wxyz(p + 4)}; }
inline void dq_to_array(const DualQuat& d, double* p) {
  quat_to_wxyz(d.real, p);
  quat_to_wxyz(d.dual, p + 4);
}

// The transform p -> R(q) p + t, with q normalized.
DualQuat dq_from_transform(const quat& q, const vec3& t);

// Dual quaternion product a * b (applies b first). Not normalized.
inline DualQuat dq_mul(const DualQuat& a, const DualQuat& b) {
  return {a.real * b.real, a.real * b.dual + a.dual * b.real};
}

// Quaternion conjugate of both parts (r*, d*): the inverse of a unit dq.
inline DualQuat dq_conj(const DualQuat& d) { return {glm::conjugate(d.real), glm::conjugate(d.dual)}; }

// Unit dual quaternion: real / |real|, then the dual part divided by |real| and
// made orthogonal to the real part (real . dual = 0). |real| must be > 0.
// A dq that is unit to rounding (4 ulp) is returned bit for bit.
DualQuat dq_normalize(const DualQuat& d);

// Translation t = 2 (dual real*) of a unit dq (the vector part).
vec3 dq_translation(const DualQuat& unit);

// p' = R p + t of dq_normalize(d).
vec3 dq_apply(const DualQuat& d, const vec3& p);

}  // namespace rotkit::math
