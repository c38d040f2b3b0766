// Animation bindings: conversion and wiring only; the key checks are
// anim::fcurves_from_arrays.
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/anim/fcurve.hpp"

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
}

}  // namespace rotkit::bind
