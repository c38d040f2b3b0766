// Animation bindings: conversion and wiring only.
#include <algorithm>
#include <string>
#include <vector>

#include "array.hpp"
#include "parallel.hpp"
#include "bind.hpp"
#include "rotkit/anim/fcurve.hpp"

namespace rotkit::bind {

namespace {

Array fcurves_sample_py(py::handle co_obj, py::handle hl_obj, py::handle hr_obj, py::handle interp_obj,
                        py::handle counts_obj, py::handle extrap_obj, py::handle frames_obj) {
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
  std::vector<FCurveKeys> curves(static_cast<std::size_t>(c));
  py::ssize_t offset = 0;
  for (py::ssize_t i = 0; i < c; ++i) {
    const int n = counts.data()[i];
    if (n < 1)
      throw py::value_error(std::string(fn) + ": curve " + std::to_string(i) +
                            (n == 0 ? std::string(" has no keyframes")
                                    : " has a negative key count (" + std::to_string(n) + " in 'key_counts')"));
    if (offset + n > k)
      throw py::value_error(std::string(fn) + ": 'key_counts' sum past the " + std::to_string(k) + " keys");
    FCurveKeys& fc = curves[static_cast<std::size_t>(i)];
    fc.co = co.data() + 2 * offset;
    fc.handle_left = hl.data() + 2 * offset;
    fc.handle_right = hr.data() + 2 * offset;
    fc.interpolation = interp.data() + offset;
    fc.count = static_cast<std::size_t>(n);
    const int e = extrap.data()[i];
    if (e != 0 && e != 1)
      throw py::value_error(std::string(fn) + ": curve " + std::to_string(i) + " has extrapolation " +
                            std::to_string(e) + " (0 = constant, 1 = linear)");
    fc.extrapolation = static_cast<Extrapolation>(e);
    for (int j = 1; j < n; ++j)
      if (fc.co[2 * j] < fc.co[2 * (j - 1)])
        throw py::value_error(std::string(fn) + ": curve " + std::to_string(i) + " has keyframes out of order");
    if (!fcurve_supported(fc))
      throw py::value_error(std::string(fn) + ": curve " + std::to_string(i) +
                            " uses an interpolation mode other than CONSTANT, LINEAR or BEZIER");
    offset += n;
  }
  if (offset != k)
    throw py::value_error(std::string(fn) + ": 'key_counts' sum to " + std::to_string(offset) + " but there are " +
                          std::to_string(k) + " keys");
  const std::size_t m = static_cast<std::size_t>(frames.core[0]);
  Array out = make_out({c}, {static_cast<py::ssize_t>(m)});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    // Frames split between two threads; each evaluates every curve on its half.
    split_in_two(m, kParallelItems / std::max<std::size_t>(curves.size(), 1), [&](std::size_t f0, std::size_t f1) {
      for (std::size_t i = 0; i < curves.size(); ++i)
        fcurve_sample(curves[i], frames.data() + f0, f1 - f0, o + i * m + f0);
    });
  }
  return out;
}

}  // namespace

void bind_anim(py::module_& m) {
  m.def("fcurves_sample", &fcurves_sample_py, py::arg("co"), py::arg("handle_left"), py::arg("handle_right"),
        py::arg("interpolation"), py::arg("key_counts"), py::arg("extrapolation"), py::arg("frames"),
        R"doc(Evaluate many Blender F-curves at the same frames, from their keyframe arrays.

The keys of C curves are concatenated in order: co, handle_left, handle_right
(k, 2) as (frame, value); interpolation (k,) Blender's Keyframe.interpolation
values as foreach_get returns them (0 CONSTANT, 1 LINEAR, 2 BEZIER; others are
rejected: evaluate those curves in Blender); key_counts (C,) keys per curve;
extrapolation (C,) 0 constant, 1 linear; frames (m,). Returns (C, m) float64.
Bezier segments get Blender's handle correction, so results match
FCurve.evaluate to Blender's float32 precision.)doc");
}

}  // namespace rotkit::bind
