// Quaternion logarithm and exponential (general, not only unit quaternions).
// Conventions: rotkit/conventions.hpp.
#pragma once

#include "rotkit/conventions.hpp"

namespace rotkit::math {

// log q = (ln |q|, atan2(|v|, w) v / |v|) for q = (w, v), q != 0. For a unit q
// this is (0, (angle / 2) axis). Not canonicalized: log(-q) != log(q). A
// negative real q (v = 0, w < 0) gives (ln |w|, pi, 0, 0). Series near v = 0.
quat quat_log(const quat& q);

// exp p = e^a (cos |u|, sin(|u|) u / |u|) for p = (a, u); exact inverse of quat_log.
quat quat_exp(const quat& p);

}  // namespace rotkit::math
