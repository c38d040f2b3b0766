// Evaluation of Blender F-curves from their keyframe arrays, without Blender.
// Matches Blender's keyframe evaluation for CONSTANT, LINEAR and BEZIER
// segments (handles corrected so the curve stays a function of time, as
// Blender does), with constant or linear extrapolation. Other interpolation
// modes (easing presets) and F-curve modifiers are not handled here: callers
// check `fcurve_supported` and fall back to Blender's own evaluation.
#pragma once

#include <cstddef>

namespace rotkit {

// Blender's Keyframe.interpolation values as foreach_get returns them (DNA values).
enum class Interp : int { Constant = 0, Linear = 1, Bezier = 2 };

enum class Extrapolation : int { Constant = 0, Linear = 1 };

// One F-curve's keyframes, all arrays #K long (points as (frame, value) pairs).
struct FCurveKeys {
  const double* co = nullptr;            // #K by 2 key points, frames ascending
  const double* handle_left = nullptr;   // #K by 2
  const double* handle_right = nullptr;  // #K by 2
  const int* interpolation = nullptr;    // #K, the mode of the segment starting at each key
  std::size_t count = 0;
  Extrapolation extrapolation = Extrapolation::Constant;
};

// True when every segment uses a mode this evaluator implements.
bool fcurve_supported(const FCurveKeys& keys);

// Value of the curve at `frame`. Requires count >= 1 and fcurve_supported.
double fcurve_evaluate(const FCurveKeys& keys, double frame);

// Values at #M frames, ascending or not, into out (#M).
void fcurve_sample(const FCurveKeys& keys, const double* frames, std::size_t m, double* out);

}  // namespace rotkit
