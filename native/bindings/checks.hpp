// Element checks shared by the math bindings (validation only, no math).
#pragma once

#include <cfloat>

#include "rotkit/conventions.hpp"
#include "rotkit/math/quat.hpp"

namespace rotkit::bind {

constexpr const char* kZeroQuat = "is a zero quaternion (norm 0), which is no rotation";
constexpr const char* kZeroAxis = "is a zero-length vector, which has no direction";
constexpr const char* kZeroReal = "has a zero real part (norm 0), which is no rigid transform";

inline bool vec_is_nonzero(const vec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; }

}  // namespace rotkit::bind
