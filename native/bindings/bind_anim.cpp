// Animation bindings: conversion and wiring only; the key checks are
// anim::fcurves_from_arrays.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/anim/fcurve.hpp"
#include "rotkit/anim/fitted.hpp"
#include "rotkit/anim/hermite.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::anim;

Array fcurves_sample_py(ArrayLike co_obj, ArrayLike hl_obj, ArrayLike hr_obj, ArrayLike interp_obj,
                        ArrayLike counts_obj, ArrayLike extrap_obj, ArrayLike frames_obj) {
  const char* fn = "fcurves_sample";
  Arg co = take(co_obj, fn, "co", {-1, 2});
  Arg hl = take(hl_obj, fn, "handle_left", {-1, 2});
  Arg hr = take(hr_obj, fn, "handle_right", {-1, 2});
  Arg frames = take(frames_obj, fn, "frames", {-1});
  IntArray interp = take_ints(interp_obj, fn, "interpolation");
  IntArray counts = take_ints(counts_obj, fn, "key_counts");
  IntArray extrap = take_ints(extrap_obj, fn, "extrapolation");
  const py::ssize_t k = co.core[0];
  if (!co.batch.empty() || !frames.batch.empty())
    throw py::value_error(std::string(fn) + ": 'co' must be (k, 2) and 'frames' (m,)");
  if (hl.core[0] != k || hr.core[0] != k || interp.size() != k || !hl.batch.empty() || !hr.batch.empty())
    throw py::value_error(std::string(fn) + ": 'handle_left', 'handle_right' and 'interpolation' must have " +
                          std::to_string(k) + " keys like 'co'");
  const py::ssize_t c = counts.size();
  if (extrap.size() != c)
    throw py::value_error(std::string(fn) + ": 'extrapolation' must have one entry per curve (" +
                          std::to_string(c) + "), got " + std::to_string(extrap.size()));
  const std::vector<FCurveKeys> curves = value_or_raise(
      fn, fcurves_from_arrays(co.data(), hl.data(), hr.data(), interp.data(), static_cast<std::size_t>(k),
                              counts.data(), extrap.data(), static_cast<std::size_t>(c)));
  const std::size_t m = static_cast<std::size_t>(frames.core[0]);
  Array out = make_out({c}, {static_cast<py::ssize_t>(m)});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    fcurves_sample(curves, frames.data(), m, o);
  }
  return out;
}


RotationMode take_mode(const char* fn, const char* name, const std::string& mode) {
  RotationMode m;
  if (mode == "QUATERNION") {
    m.kind = ChannelMode::quaternion;
  } else if (mode == "AXIS_ANGLE") {
    m.kind = ChannelMode::axis_angle;
  } else {
    const Result<math::EulerOrder> order = math::parse_euler_order(mode);
    if (!order.ok())
      throw py::value_error(std::string(fn) + ": argument '" + name + "' must be 'QUATERNION', 'AXIS_ANGLE' or an "
                            "Euler order ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX'), got '" + mode + "'");
    m.kind = ChannelMode::euler;
    m.order = *order;
  }
  return m;
}

Array hermite_angles_py(ArrayLike kt_obj, ArrayLike values_obj, ArrayLike left_obj, ArrayLike right_obj,
                        ArrayLike times_obj, const std::string& mode, ArrayLike delta_obj, ArrayLike original_obj) {
  const char* fn = "hermite_angles";
  Arg kt = take(kt_obj, fn, "key_times", {-1});
  Arg values = take(values_obj, fn, "values", {-1, -1});
  Arg left = take(left_obj, fn, "left", {-1, -1});
  Arg right = take(right_obj, fn, "right", {-1, -1});
  Arg times = take(times_obj, fn, "times", {-1});
  Arg delta = take(delta_obj, fn, "delta", {4});
  Arg original = take(original_obj, fn, "original", {-1, 4});
  if (!kt.batch.empty() || !times.batch.empty() || !values.batch.empty() || !left.batch.empty() ||
      !right.batch.empty() || !delta.batch.empty() || !original.batch.empty())
    throw py::value_error(std::string(fn) + ": 'key_times' and 'times' must be (K,) and (S,), 'values', 'left' "
                          "and 'right' (k, K), 'delta' (4,) and 'original' (S, 4)");
  HermiteChannels ch;
  ch.keys = static_cast<std::size_t>(kt.core[0]);
  ch.channels = static_cast<std::size_t>(values.core[0]);
  const RotationMode m = take_mode(fn, "mode", mode);
  ch.mode = m.kind;
  ch.order = m.order;
  const std::size_t want = m.channels();
  if (ch.channels != want)
    throw py::value_error(std::string(fn) + ": " + mode + " has " + std::to_string(want) + " channels, 'values' has " +
                          std::to_string(ch.channels));
  if (ch.keys < 1) throw py::value_error(std::string(fn) + ": 'key_times' is empty (at least one key)");
  for (const Arg* a : {&values, &left, &right})
    if (a->core[0] != values.core[0] || a->core[1] != kt.core[0])
      throw py::value_error(std::string(fn) + ": 'values', 'left' and 'right' must be (" +
                            std::to_string(ch.channels) + ", " + std::to_string(ch.keys) + ") like 'values' and "
                            "'key_times'");
  for (std::size_t i = 1; i < ch.keys; ++i)
    if (!(kt.data()[i] > kt.data()[i - 1]))
      throw py::value_error(std::string(fn) + ": 'key_times' must be strictly ascending (index " +
                            std::to_string(i) + ")");
  const std::size_t s = static_cast<std::size_t>(times.core[0]);
  if (static_cast<std::size_t>(original.core[0]) != s)
    throw py::value_error(std::string(fn) + ": 'original' must have one rotation per time (" + std::to_string(s) +
                          "), got " + std::to_string(original.core[0]));
  ch.key_times = kt.data();
  ch.values = values.data();
  ch.left = left.data();
  ch.right = right.data();
  const quat d = quat_from_wxyz(delta.data());
  Array out = make_out({}, {static_cast<py::ssize_t>(s)});
  double* o = out.mutable_data();
  const Status st = without_gil([&] { return hermite_angles(ch, times.data(), s, d, original.data(), o); });
  raise_if_error(fn, st);
  return out;
}


// The grid and settings arguments both fitted conversions share, checked; kinks_store keeps the mask.
struct FitArgs {
  Arg every;
  std::vector<std::uint8_t> kinks;
  FitGrid grid;
  FitSettings settings;
};

FitArgs take_fit_args(const char* fn, ArrayLike every_obj, ArrayLike kinks_obj, int subframes,
                      const std::string& source_mode, const std::string& mode, ArrayLike delta_source_obj,
                      ArrayLike delta_target_obj) {
  FitArgs a;
  a.every = take(every_obj, fn, "every", {-1});
  if (!a.every.batch.empty()) throw py::value_error(std::string(fn) + ": 'every' must be (F,)");
  const std::size_t f = static_cast<std::size_t>(a.every.core[0]);
  if (f < 1) throw py::value_error(std::string(fn) + ": 'every' is empty (at least one frame)");
  for (std::size_t i = 1; i < f; ++i)
    if (!(a.every.data()[i] > a.every.data()[i - 1]))
      throw py::value_error(std::string(fn) + ": 'every' must be strictly ascending (index " + std::to_string(i) +
                            ")");
  IntArray kinks = take_ints(kinks_obj, fn, "kinks");
  if (static_cast<std::size_t>(kinks.size()) != f)
    throw py::value_error(std::string(fn) + ": 'kinks' must have one entry per frame of 'every' (" +
                          std::to_string(f) + "), got " + std::to_string(kinks.size()));
  a.kinks.resize(f);
  for (std::size_t i = 0; i < f; ++i) a.kinks[i] = kinks.data()[i] != 0;
  if (subframes < 1)
    throw py::value_error(std::string(fn) + ": 'subframes' must be at least 1, got " + std::to_string(subframes));
  Arg ds = take(delta_source_obj, fn, "delta_source", {4});
  Arg dt = take(delta_target_obj, fn, "delta_target", {4});
  if (!ds.batch.empty() || !dt.batch.empty())
    throw py::value_error(std::string(fn) + ": 'delta_source' and 'delta_target' must be (4,)");
  a.grid.every = a.every.data();
  a.grid.kinks = a.kinks.data();
  a.grid.frames = f;
  a.grid.subframes = static_cast<std::size_t>(subframes);
  a.settings.source = take_mode(fn, "source_mode", source_mode);
  a.settings.target = take_mode(fn, "mode", mode);
  a.settings.delta_source = quat_from_wxyz(ds.data());
  a.settings.delta_target = quat_from_wxyz(dt.data());
  return a;
}

// Runs f(FitOutput) into new arrays and returns them by name.
template <class F>
py::typing::Dict<py::str, Array> fit_results(const char* fn, const FitArgs& a, bool dense, bool check, F&& f) {
  const py::ssize_t k = static_cast<py::ssize_t>(a.settings.target.channels());
  const py::ssize_t nf = static_cast<py::ssize_t>(a.grid.frames);
  const py::ssize_t s = static_cast<py::ssize_t>(fit_check_size(a.grid));
  const py::ssize_t t = static_cast<py::ssize_t>(fit_grid_size(a.grid));
  Array values = make_out({}, {k, nf}), left = make_out({}, {k, nf}), right = make_out({}, {k, nf});
  Array original = make_out({}, {s, 4}), times = make_out({}, {s});
  Array angles = make_out({}, {check ? s : 0}), dense_out = make_out({}, {k, dense ? t : 0});
  FitOutput out;
  out.values = values.mutable_data();
  out.left = left.mutable_data();
  out.right = right.mutable_data();
  out.original = original.mutable_data();
  out.dense = dense ? dense_out.mutable_data() : nullptr;
  out.angles = check ? angles.mutable_data() : nullptr;
  double* tp = times.mutable_data();
  const Status st = without_gil([&] {
    fit_check_times(a.grid, tp);
    return f(out);
  });
  raise_if_error(fn, st);
  py::typing::Dict<py::str, Array> r;
  r["values"] = values;
  r["left"] = left;
  r["right"] = right;
  r["original"] = original;
  r["check_times"] = times;
  if (check) r["angles"] = angles;
  if (dense) r["dense"] = dense_out;
  return r;
}

py::typing::Dict<py::str, Array> fitted_conversion_py(ArrayLike co_obj, ArrayLike hl_obj, ArrayLike hr_obj,
                                                     ArrayLike interp_obj, ArrayLike counts_obj,
                                                     ArrayLike extrap_obj, ArrayLike rows_obj, ArrayLike held_obj,
                                                     ArrayLike every_obj, ArrayLike kinks_obj, int subframes,
                                                     const std::string& source_mode, const std::string& mode,
                                                     ArrayLike delta_source_obj, ArrayLike delta_target_obj,
                                                     bool check) {
  const char* fn = "fitted_conversion";
  const FitArgs a = take_fit_args(fn, every_obj, kinks_obj, subframes, source_mode, mode, delta_source_obj,
                                  delta_target_obj);
  Arg co = take(co_obj, fn, "co", {-1, 2});
  Arg hl = take(hl_obj, fn, "handle_left", {-1, 2});
  Arg hr = take(hr_obj, fn, "handle_right", {-1, 2});
  IntArray interp = take_ints(interp_obj, fn, "interpolation");
  IntArray counts = take_ints(counts_obj, fn, "key_counts");
  IntArray extrap = take_ints(extrap_obj, fn, "extrapolation");
  IntArray rows = take_ints(rows_obj, fn, "rows");
  Arg held = take(held_obj, fn, "held", {-1});
  const py::ssize_t k = co.core[0];
  if (!co.batch.empty() || hl.core[0] != k || hr.core[0] != k || interp.size() != k || !hl.batch.empty() ||
      !hr.batch.empty())
    throw py::value_error(std::string(fn) + ": 'co', 'handle_left', 'handle_right' must be (k, 2) and "
                          "'interpolation' (k,), the same k");
  const py::ssize_t c = counts.size();
  if (extrap.size() != c || rows.size() != c)
    throw py::value_error(std::string(fn) + ": 'extrapolation' and 'rows' must have one entry per curve (" +
                          std::to_string(c) + ")");
  const std::size_t ks = a.settings.source.channels();
  if (!held.batch.empty() || static_cast<std::size_t>(held.core[0]) != ks)
    throw py::value_error(std::string(fn) + ": 'held' must have one value per source channel (" +
                          std::to_string(ks) + " for " + source_mode + ")");
  for (py::ssize_t i = 0; i < c; ++i)
    if (rows.data()[i] < 0 || static_cast<std::size_t>(rows.data()[i]) >= ks)
      throw py::value_error(std::string(fn) + ": 'rows' must name source channels 0 .. " + std::to_string(ks - 1) +
                            ", got " + std::to_string(rows.data()[i]) + " at index " + std::to_string(i));
  const std::vector<FCurveKeys> curves = value_or_raise(
      fn, fcurves_from_arrays(co.data(), hl.data(), hr.data(), interp.data(), static_cast<std::size_t>(k),
                              counts.data(), extrap.data(), static_cast<std::size_t>(c)));
  return fit_results(fn, a, false, check, [&](const FitOutput& out) {
    return fit_conversion_from_curves(curves, rows.data(), held.data(), a.grid, a.settings, out);
  });
}

py::typing::Dict<py::str, Array> fitted_conversion_of_samples_py(ArrayLike src_obj, ArrayLike every_obj,
                                                                ArrayLike kinks_obj, int subframes,
                                                                const std::string& source_mode,
                                                                const std::string& mode, ArrayLike delta_source_obj,
                                                                ArrayLike delta_target_obj, bool dense, bool check) {
  const char* fn = "fitted_conversion_of_samples";
  const FitArgs a = take_fit_args(fn, every_obj, kinks_obj, subframes, source_mode, mode, delta_source_obj,
                                  delta_target_obj);
  Arg src = take(src_obj, fn, "src", {-1, -1});
  const std::size_t ks = a.settings.source.channels(), t = fit_grid_size(a.grid);
  if (!src.batch.empty() || static_cast<std::size_t>(src.core[0]) != ks ||
      static_cast<std::size_t>(src.core[1]) != t)
    throw py::value_error(std::string(fn) + ": 'src' must be (" + std::to_string(ks) + ", " + std::to_string(t) +
                          "): " + source_mode + "'s channels at the grid's " + std::to_string(t) + " times, got (" +
                          std::to_string(src.core[0]) + ", " + std::to_string(src.core[1]) + ")");
  return fit_results(fn, a, dense, check, [&](const FitOutput& out) {
    return fit_conversion(src.data(), a.grid, a.settings, out);
  });
}

Array fit_grid_times_py(ArrayLike every_obj, ArrayLike kinks_obj, int subframes) {
  const char* fn = "fit_grid_times";
  const FitArgs a = take_fit_args(fn, every_obj, kinks_obj, subframes, "XYZ", "XYZ",
                                  py::array_t<double>(4, std::array<double, 4>{1, 0, 0, 0}.data()),
                                  py::array_t<double>(4, std::array<double, 4>{1, 0, 0, 0}.data()));
  Array out = make_out({}, {static_cast<py::ssize_t>(fit_grid_size(a.grid))});
  fit_grid_times(a.grid, out.mutable_data());
  return out;
}

}  // namespace

void bind_anim(py::module_& m) {
  m.def("fcurves_sample", &fcurves_sample_py, py::arg("co"), py::arg("handle_left"), py::arg("handle_right"),
        py::arg("interpolation"), py::arg("key_counts"), py::arg("extrapolation"), py::arg("frames"),
        R"doc(Evaluate many Blender F-curves at the same frames, from their keyframe arrays.

The keys of C curves are concatenated in order, as foreach_get returns them.
Bezier segments get Blender's handle correction, so results match
FCurve.evaluate to Blender's float32 precision.

Parameters
----------
co, handle_left, handle_right : (k, 2) array_like, (frame, value)
    Key points and their handles.
interpolation : (k,) array_like of int
    Blender's Keyframe.interpolation values: 0 CONSTANT, 1 LINEAR, 2 BEZIER;
    others are rejected (evaluate those curves in Blender).
key_counts : (C,) array_like of int
    Keys per curve, each at least 1, summing to k.
extrapolation : (C,) array_like of int
    0 constant, 1 linear.
frames : (m,) array_like

Returns
-------
values : (C, m) ndarray of float64
    Curve i's values at the frames in row i.

Raises
------
ValueError
    Naming the curve and the problem: no keys, keys out of order, an
    unsupported mode or extrapolation, counts that do not add up to k.)doc");

  m.def("hermite_angles", &hermite_angles_py, py::arg("key_times"), py::arg("values"), py::arg("left"),
        py::arg("right"), py::arg("times"), py::arg("mode"), py::arg("delta"), py::arg("original"),
        R"doc(Angles between rotation channels made of cubic Hermite segments and an original motion.

The sub-frame check of a fitted conversion in one pass: each channel is, between
neighbouring keys, the cubic Hermite curve in time through the keys' values
(rounded to float32, as Blender stores them) with the given slopes (what Bezier
keys with handles at 1/3 of their intervals evaluate to), constant outside the
keys. At each time the channels are read as a rotation in `mode`, rotated by
`delta` (delta @ rotation, as Blender applies a delta rotation) and compared
with the original rotation there.

Parameters
----------
key_times : (K,) array_like
    Key times, strictly ascending, K >= 1.
values, left, right : (k, K) array_like
    Per channel: the key values and the slopes arriving at (left) and leaving
    (right) each key, per frame. k is 4 for 'QUATERNION' ([w, x, y, z]) and
    'AXIS_ANGLE' ([angle, x, y, z]), 3 for Euler orders ([x, y, z]).
times : (S,) array_like
    Where to compare; ascending is fastest, any order works.
mode : str
    'QUATERNION' (normalized), 'AXIS_ANGLE' (a zero axis is no rotation) or an
    Euler order 'XYZ' ... 'ZYX'.
delta : (4,) array_like, [w, x, y, z]
    Applied on the left of the channels' rotation.
original : (S, 4) array_like, [w, x, y, z]
    Unit quaternions to compare with, one per time.

Returns
-------
angles : (S,) ndarray of float64
    Radians in [0, pi]: 4 atan2(|p - q|, |p + q|) with q on p's hemisphere.

Raises
------
ValueError
    Shapes that do not match, key times not ascending, an unknown mode, NaN
    or inf anywhere, or quaternion channels that are zero at a time (named).)doc");
  m.def("fitted_conversion", &fitted_conversion_py, py::arg("co"), py::arg("handle_left"), py::arg("handle_right"),
        py::arg("interpolation"), py::arg("key_counts"), py::arg("extrapolation"), py::arg("rows"), py::arg("held"),
        py::arg("every"), py::arg("kinks"), py::arg("subframes"), py::arg("source_mode"), py::arg("mode"),
        py::arg("delta_source"), py::arg("delta_target"), py::arg("check") = true,
        R"doc(Convert F-curve rotation channels to another mode with keys fitted to the motion, in one pass.

The source curves (keys as for fcurves_sample) are sampled at the check samples
of the frames `every` (`subframes` per frame interval; see check_times below),
turned into rotations (delta_source @ rotation), and converted into channels of
`mode` (delta_target removed) that are continuous along them: each sample's
quaternion sign, Euler solution and turns nearest the one before, so fast spins
keep their turns. At every frame: the slopes of those channels, from the curves'
own slopes there (arriving and leaving: apart at their keys) carried through the
angular velocity and the inverse Jacobian of `mode` (finite differences at +-eps
and +-2 eps, as fitted_conversion_of_samples takes them, where that is singular:
Euler gimbal lock, axis-angle at no rotation, a vertical Bezier tangent), and the
key values from the source rounded to float32 (as Blender holds it), each the
set nearest the continuous channels there.

Parameters
----------
co, handle_left, handle_right : (k, 2) array_like, (frame, value)
    The source curves' keys, concatenated curve after curve.
interpolation : (k,) array_like of int
    0 CONSTANT, 1 LINEAR, 2 BEZIER.
key_counts : (C,) array_like of int
    Keys per curve.
extrapolation : (C,) array_like of int
    0 constant, 1 linear.
rows : (C,) array_like of int
    The source channel each curve animates.
held : (ks,) array_like
    The value of each source channel no curve animates (ks: 4 for 'QUATERNION'
    and 'AXIS_ANGLE', 3 for Euler orders).
every : (F,) array_like
    The frames that can get keys, strictly ascending, F >= 1.
kinks : (F,) array_like of int
    Nonzero where the source may have a kink (its keys): one-sided differences
    there where finite differences are taken.
subframes : int
    Check samples per frame interval, at least 1.
source_mode, mode : str
    'QUATERNION', 'AXIS_ANGLE' or an Euler order 'XYZ' ... 'ZYX'.
delta_source, delta_target : (4,) array_like, [w, x, y, z]
    The delta rotations Blender applies in the source and the new mode.
check : bool
    Also measure keys on every frame (hermite_angles at the check samples).

Returns
-------
result : dict of str to ndarray
    'values', 'left', 'right' (kn, F): the new channels at the frames and their
    slopes arriving at and leaving each (per frame); 'original' (S, 4): the
    original rotations at the S check samples (from the float32 source where a
    non-quaternion source channel exceeds 4 radians); 'check_times' (S,); with
    `check`, 'angles' (S,): radians between keys on every frame with those slopes
    and the original.

Raises
------
ValueError
    Shapes that do not match, frames not ascending, an unknown mode, curves
    fcurves_sample refuses, a source that is NaN or inf, or a quaternion source
    whose channels are zero (as float32) at a time (named).)doc");

  m.def("fitted_conversion_of_samples", &fitted_conversion_of_samples_py, py::arg("src"), py::arg("every"),
        py::arg("kinks"), py::arg("subframes"), py::arg("source_mode"), py::arg("mode"), py::arg("delta_source"),
        py::arg("delta_target"), py::arg("dense") = false, py::arg("check") = false,
        R"doc(fitted_conversion of source channels already sampled on the grid.

Parameters
----------
src : (ks, T) array_like
    The source channels at the T times of fit_grid_times(every, kinks, subframes).
every : (F,) array_like
    The frames that can get keys, strictly ascending, F >= 1.
kinks : (F,) array_like of int
    Nonzero where the source may have a kink.
subframes : int
    Check samples per frame interval, at least 1.
source_mode, mode : str
    'QUATERNION', 'AXIS_ANGLE' or an Euler order 'XYZ' ... 'ZYX'.
delta_source, delta_target : (4,) array_like, [w, x, y, z]
    The delta rotations Blender applies in the source and the new mode.
dense : bool
    Also return 'dense' (kn, T): the new channels on the whole grid.
check : bool
    Also return 'angles' (S,), as fitted_conversion.

Returns
-------
result : dict of str to ndarray
    As fitted_conversion, with 'dense' if asked.

Raises
------
ValueError
    As fitted_conversion.)doc");

  m.def("fit_grid_times", &fit_grid_times_py, py::arg("every"), py::arg("kinks"), py::arg("subframes"),
        R"doc(The sub-frame grid of a fitted conversion, in time order.

Frame by frame: (f - 2 eps where kinked), f - eps, f, f + eps, (f + 2 eps where
kinked), then the interval's check samples f + gap j / subframes (0 < j <
subframes); eps = 1e-3 min(1, subframes * smallest gap) frames.

Parameters
----------
every : (F,) array_like
    Frames, strictly ascending, F >= 1.
kinks : (F,) array_like of int
    Nonzero where the grid adds +-2 eps.
subframes : int
    Check samples per frame interval, at least 1.

Returns
-------
times : (T,) ndarray of float64

Raises
------
ValueError
    Frames not ascending, shapes that do not match.)doc");
}

}  // namespace rotkit::bind
