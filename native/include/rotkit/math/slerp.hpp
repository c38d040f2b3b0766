// Interpolation of rotations on the short path, and sign continuity.
// Conventions: rotkit/conventions.hpp.
#pragma once

#include <cstddef>

#include "rotkit/conventions.hpp"

namespace rotkit::math {

// Spherical linear interpolation of a / |a| and b / |b| on the short path
// (b is replaced by -b when a . b < 0). The 4D angle is 2 atan2(|a - b|, |a + b|)
// and the weights sin((1 - t) h) / sin h, sin(t h) / sin h use series near
// h = 0, so nearly equal inputs interpolate smoothly. Exact at t = 0 (a / |a|)
// and t = 1 (+-b / |b|, the sign of the short path). t outside [0, 1] extrapolates.
quat quat_slerp(const quat& a, const quat& b, double t);

// Normalized linear interpolation on the short path: normalize((1 - t) a + t b'),
// with a, b normalized first and b' = +-b so that a . b' >= 0.
quat quat_nlerp(const quat& a, const quat& b, double t);

// Flips signs along q[0..n-1] so that q[i-1] . q[i] >= 0 for all i (q[0] kept).
void quat_continuity(quat* q, std::size_t n);

}  // namespace rotkit::math
