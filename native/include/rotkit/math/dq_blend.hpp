// Dual-quaternion linear blending (DLB) of several rigid transforms.
// Conventions: rotkit/conventions.hpp and rotkit/math/dualquat.hpp.
#pragma once

#include <cstddef>

#include "rotkit/math/dualquat.hpp"
#include "rotkit/status.hpp"

namespace rotkit::math {

// Dual-quaternion linear blending (DLB, Kavan et al.): each dq scaled to a unit real part, its
// sign flipped where its real part has a negative dot with the pivot (the dq of
// largest weight, the first one on ties), weighted sum, then dq_normalize.
// Code::degenerate when the blended real part is zero (weights that cancel,
// all zero, or none).
Result<DualQuat> dq_blend(const DualQuat* dqs, const double* weights, std::size_t n);

}  // namespace rotkit::math
