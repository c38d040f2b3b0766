// The shortest-arc rotation between two directions, and swing-twist.
// Conventions: rotkit/conventions.hpp.
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit::math {

// Unit quaternion of the smallest rotation taking v0 / |v0| to v1 / |v1|
// (|v0|, |v1| > 0). Angle atan2(|u0 x u1|, u0 . u1) (no acos, no 1 + dot), axis
// the cross product made exactly perpendicular to u0, so near-antiparallel
// inputs still give a unit q with R u0 = u1 to rounding. Exactly antiparallel
// (cross = 0): a half turn about u0 x e, e the basis axis least aligned with u0.
quat quat_between(const vec3& v0, const vec3& v1);

// q / |q| = swing * twist, twist a rotation about axis / |axis| (applied first),
// swing a rotation about an axis perpendicular to it. twist = normalize(w, (v.a) a)
// with the sign of q; when that is zero (a half turn about an axis
// perpendicular to a) twist is the identity.
void swing_twist(const quat& q, const vec3& axis, quat* swing, quat* twist);

}  // namespace rotkit::math
