// Dual-quaternion linear blending (DLB) of several rigid transforms.
// Conventions: rotkit/conventions.hpp and rotkit/math/dualquat.hpp.
#pragma once

#include <cstddef>

#include "rotkit/math/dualquat.hpp"

namespace rotkit {

// Dual-quaternion linear blending (DLB, Kavan et al.): each dq scaled to a unit real part, its
// sign flipped where its real part has a negative dot with the pivot (the dq of
// largest weight, the first one on ties), weighted sum, then dq_normalize.
// Returns false (out unchanged) when the blended real part is zero.
bool dq_blend(const DualQuat* dqs, const double* weights, std::size_t n, DualQuat* out);

}  // namespace rotkit
