// A rotation-mode conversion with handles fitted to the source motion, in one
// native pass per target: the source channels sampled on the sub-frame grid,
// turned into rotations, converted into the new mode's channels continuously
// along the whole grid (turns kept), their slopes at the frames (the source's
// angular velocity in the new parametrisation), the key values from the source
// as Blender holds it (float32), the original rotations at the check samples
// and, if asked, the sub-frame check of keys on every frame (hermite_angles).
//
// The grid over the frames `every` (#F ascending, F >= 1; whole frames and
// keys): n check samples per frame interval (every[i] + gap_i * j / n, j < n,
// and the last frame), and every frame's neighbours at +-eps (+-2 eps too where
// `kinks`: the source's keys, where the slopes left and right may differ),
// eps = 1e-3 * min(1, n * smallest gap) frames. In time order, frame by frame:
// [-2 eps], -eps, the frame, +eps, [+2 eps], then the interval's check samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rotkit/anim/fcurve.hpp"
#include "rotkit/anim/hermite.hpp"
#include "rotkit/conventions.hpp"
#include "rotkit/math/euler.hpp"
#include "rotkit/status.hpp"

namespace rotkit::anim {

// Blender's rotation mode of a set of channels: a ChannelMode, and the order when Euler.
struct RotationMode {
  ChannelMode kind = ChannelMode::euler;
  math::EulerOrder order = math::EulerOrder::xyz;
  std::size_t channels() const { return kind == ChannelMode::euler ? 3 : 4; }
};

// The sub-frame grid of a fitted conversion (see above).
struct FitGrid {
  const double* every = nullptr;         // #F ascending frames
  const std::uint8_t* kinks = nullptr;   // #F: 1 where the source may have a kink (null: everywhere)
  std::size_t frames = 0;                // #F >= 1
  std::size_t subframes = 8;             // n >= 1
};

// The grid's eps (frames).
double fit_grid_eps(const FitGrid& g);
// #T grid samples, #S check samples ((F - 1) n + 1).
std::size_t fit_grid_size(const FitGrid& g);
std::size_t fit_check_size(const FitGrid& g);
// The grid's times (#T) in time order.
void fit_grid_times(const FitGrid& g, double* times);
// The check sample times (#S).
void fit_check_times(const FitGrid& g, double* times);

struct FitSettings {
  RotationMode source;
  RotationMode target;
  quat delta_source{1.0, 0.0, 0.0, 0.0};  // the delta rotation Blender applies in the source mode
  quat delta_target{1.0, 0.0, 0.0, 0.0};  // ... in the target mode
  // Above this many radians of a source (non-quaternion) channel anywhere on the grid, the original
  // rotations at the check samples come from the source rounded to float32 (as Blender holds it).
  double held_exact = 4.0;
};

// What a fitted conversion gives (arrays owned by the caller, row per channel).
struct FitOutput {
  double* values = nullptr;    // #k by #F: the new channels at the frames (from the float32 source)
  double* left = nullptr;      // #k by #F: d(new channels)/dt arriving at each frame
  double* right = nullptr;     // #k by #F: ... leaving it
  double* original = nullptr;  // #S by 4: the original rotations (source delta on) at the check samples
  double* dense = nullptr;     // #k by #T, or null: the new channels on the whole grid (continuous)
  double* angles = nullptr;    // #S, or null: the check of keys on every frame (hermite_angles)
};

// The conversion of source channels `src` (#ks by #T, row per channel: sampled on the grid in time
// order, double precision). Code::invalid_argument for NaN or inf in src (naming the time),
// Code::degenerate where a quaternion source's channels, as float32, are zero (naming the time);
// nothing else fails. The source frames' slopes: central differences (+-eps) of the continuous new
// channels, second-order one-sided ones at kinks; the same Euler order and delta keep the angles.
Status fit_conversion(const double* src, const FitGrid& grid, const FitSettings& s, const FitOutput& out);

// The same, with the source sampled from F-curves first (fcurves_sample): curve c gives source channel
// rows[c]; the channels no curve gives hold held[channel] (#ks values).
Status fit_conversion_from_curves(const std::vector<FCurveKeys>& curves, const int* rows, const double* held,
                                  const FitGrid& grid, const FitSettings& s, const FitOutput& out);

}  // namespace rotkit::anim
