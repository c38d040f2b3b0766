// Evaluation of Blender F-curves from their keyframe arrays, without Blender.
// Matches Blender's keyframe evaluation for CONSTANT, LINEAR and BEZIER
// segments (handles corrected so the curve stays a function of time, as
// Blender does), with constant or linear extrapolation. Other interpolation
// modes (easing presets) and F-curve modifiers are not handled here: callers
// check `fcurve_supported` and fall back to Blender's own evaluation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rotkit/status.hpp"

namespace rotkit::anim {

// Blender's Keyframe.interpolation values as foreach_get returns them (DNA values).
enum class Interp : int { constant = 0, linear = 1, bezier = 2 };

enum class Extrapolation : int { constant = 0, linear = 1 };

// One F-curve's keyframes, all arrays #K long (points as (frame, value) pairs).
struct FCurveKeys {
  const double* co = nullptr;            // #K by 2 key points, frames ascending
  const double* handle_left = nullptr;   // #K by 2
  const double* handle_right = nullptr;  // #K by 2
  const int* interpolation = nullptr;    // #K, the mode of the segment starting at each key
  std::size_t count = 0;
  Extrapolation extrapolation = Extrapolation::constant;
};

// True when every segment uses a mode this evaluator implements.
bool fcurve_supported(const FCurveKeys& keys);

// Value of the curve at `frame`. Requires count >= 1 and fcurve_supported.
double fcurve_evaluate(const FCurveKeys& keys, double frame);

// Values at #M frames, ascending or not, into out (#M).
void fcurve_sample(const FCurveKeys& keys, const double* frames, std::size_t m, double* out);

// Whether two curves have their keys at the same frames: the same count, key
// and handle frames, interpolation and extrapolation (their values may differ).
bool same_frames(const FCurveKeys& a, const FCurveKeys& b);

// fcurve_sample of #nc curves with the same_frames at once, curve c's values into
// out[c] (#M): the segment search and the Bezier parameter solve (which depend on
// the frames alone) once per frame for all; the same values as fcurve_sample.
void fcurves_sample_same_frames(const FCurveKeys* const* curves, std::size_t nc, const double* frames, std::size_t m,
                                double* const* out);

// The slopes d(value)/d(frame) of #nc curves with the same_frames at #M ascending
// frames, arriving (left[c][i]) and leaving (right[c][i]): the same where the
// curve is smooth, each side's own at a key (within Blender's 1e-4 frames of it)
// and the extrapolation's beyond the keys (0 when constant). bad[i] = 1 where a
// curve's Bezier tangent is vertical in time there (no finite slope; its slope
// is then left 0).
void fcurves_slopes_same_frames(const FCurveKeys* const* curves, std::size_t nc, const double* frames, std::size_t m,
                                double* const* left, double* const* right, std::uint8_t* bad);

// #C curves whose keys are concatenated in order (#K keys in all), as Blender's
// foreach_get gives them, checked and cut into one FCurveKeys view per curve.
// co, handle_left, handle_right  #K by 2 (frame, value)
// interpolation                  #K Interp values
// key_counts                     #C keys per curve, summing to #K
// extrapolation                  #C Extrapolation values
// Code::invalid_argument naming the first problem, curve by curve: no keys or
// a negative count, counts past #K, an extrapolation other than 0 or 1, keys
// out of order, a mode fcurve_supported refuses; then counts short of #K.
Result<std::vector<FCurveKeys>> fcurves_from_arrays(const double* co, const double* handle_left,
                                                    const double* handle_right, const int* interpolation,
                                                    std::size_t num_keys, const int* key_counts,
                                                    const int* extrapolation, std::size_t num_curves);

// Every curve at the same #M frames: curve i's values into out[i * m .. (i + 1) * m).
// The frames are split over two threads from kParallelItems curve-frames on.
void fcurves_sample(const std::vector<FCurveKeys>& curves, const double* frames, std::size_t m, double* out);

}  // namespace rotkit::anim
