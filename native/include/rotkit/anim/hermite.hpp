// The sub-frame check of a fitted conversion in one pass: rotation channels
// made of cubic Hermite segments in time (what Bezier keys with handles at 1/3
// of their intervals evaluate to), turned into rotations and compared with
// the original motion, sample by sample, without intermediate arrays.
#pragma once

#include <cstddef>

#include "rotkit/conventions.hpp"
#include "rotkit/math/euler.hpp"
#include "rotkit/status.hpp"

namespace rotkit::anim {

// How channel values are read as a rotation (Blender's rotation modes).
enum class ChannelMode { quaternion, axis_angle, euler };

// #k channels (4 for quaternion and axis-angle [angle, x, y, z], 3 for Euler
// [x, y, z]) with keys at #K ascending times.
struct HermiteChannels {
  const double* key_times = nullptr;  // #K
  const double* values = nullptr;     // #k by #K (row per channel); rounded to float32 first, as Blender stores them
  const double* left = nullptr;       // #k by #K: slope arriving at each key
  const double* right = nullptr;      // #k by #K: slope leaving each key
  std::size_t keys = 0;               // #K >= 1
  std::size_t channels = 0;           // #k: 4 or 3
  ChannelMode mode = ChannelMode::euler;
  math::EulerOrder order = math::EulerOrder::xyz;  // for ChannelMode::euler
};

// Value of channel c at time t: segment i, the last key with key_times[i] <= t
// (clamped to [0, K - 2]), u = (t - t_i) / h clamped to [0, 1], and
// (2u^3 - 3u^2 + 1) v_i + (-2u^3 + 3u^2) v_{i+1} + (u^3 - 2u^2 + u) h r_i + (u^3 - u^2) h l_{i+1};
// a single key holds its value.
//
// angles[s] = the angle (radians, [0, pi]) between delta * R(channels at
// times[s]) and original[s] (#S by 4, unit [w, x, y, z]), as
// 4 atan2(|p - q|, |p + q|) with q on p's hemisphere. R: the quaternion
// normalized; axis-angle with a zero axis the identity; Euler in its order.
// Code::degenerate (naming the sample) where a quaternion's channels are zero.
// Split over two threads from kParallelItems samples on.
Status hermite_angles(const HermiteChannels& ch, const double* times, std::size_t count, const quat& delta,
                      const double* original, double* angles);

}  // namespace rotkit::anim
