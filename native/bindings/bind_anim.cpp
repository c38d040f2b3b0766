// Animation bindings: conversion and wiring only; the key checks are
// anim::fcurves_from_arrays.
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/anim/fcurve.hpp"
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
  if (mode == "QUATERNION") {
    ch.mode = ChannelMode::quaternion;
  } else if (mode == "AXIS_ANGLE") {
    ch.mode = ChannelMode::axis_angle;
  } else {
    const Result<math::EulerOrder> order = math::parse_euler_order(mode);
    if (!order.ok())
      throw py::value_error(std::string(fn) + ": argument 'mode' must be 'QUATERNION', 'AXIS_ANGLE' or an Euler "
                            "order ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX'), got '" + mode + "'");
    ch.mode = ChannelMode::euler;
    ch.order = *order;
  }
  const std::size_t want = ch.mode == ChannelMode::euler ? 3 : 4;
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
}

}  // namespace rotkit::bind
