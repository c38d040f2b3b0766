// Screw linear interpolation (ScLERP) of dual quaternions.
// Conventions: rotkit/conventions.hpp and rotkit/math/dualquat.hpp.
#pragma once

#include "rotkit/math/dualquat.hpp"

namespace rotkit::math {

// ScLERP a (a* b)^t on the short path (inputs normalized first). Exactly
// a at t = 0 and +-b at t = 1 (the sign of the short path).
DualQuat dq_sclerp(const DualQuat& a, const DualQuat& b, double t);

}  // namespace rotkit::math
