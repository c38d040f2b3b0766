// Overlay geometry bindings: conversion and wiring only.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/geometry/overlay.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::geometry;

using Lines = std::pair<FloatArray, FloatArray>;  // positions (v, 3), colors (v, 4)

// Every argument after the first must have the first one's leading shape.
void same_batch(const char* fn, const std::vector<std::pair<const char*, const Arg*>>& args) {
  for (auto& [name, a] : args)
    if (a->batch != args.front().second->batch)
      throw py::value_error(std::string(fn) + ": argument '" + name + "' has leading shape " + shape_str(a->batch) +
                            " but '" + args.front().first + "' has " + shape_str(args.front().second->batch));
}

// size: a scalar or one value per element (the elements' leading shape).
Strided take_size(ArrayLike obj, const char* fn, const Shape& batch, Arg& keep) {
  keep = take(obj, fn, "size", {});
  if (keep.batch.empty()) return Strided{keep.data(), 0};
  if (keep.batch != batch)
    throw py::value_error(std::string(fn) + ": argument 'size' must be a scalar or have shape " + shape_str(batch) +
                          ", got " + shape_str(keep.batch));
  return Strided{keep.data(), 1};
}

AxisColors take_colors(OptionalArrayLike obj, const char* fn, const char* name, const AxisColors& fallback) {
  if (obj.is_none()) return fallback;
  Arg a = take(obj, fn, name, {3, 4});
  if (!a.batch.empty())
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (3, 4), got leading shape " +
                          shape_str(a.batch));
  AxisColors c;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) c.rgba[i][k] = static_cast<float>(a.data()[4 * i + k]);
  return c;
}

Lines make_lines(std::size_t vertices) {
  const auto v = static_cast<py::ssize_t>(vertices);
  return {FloatArray({v, py::ssize_t(3)}), FloatArray({v, py::ssize_t(4)})};
}

Lines triad_lines_py(ArrayLike matrices_obj, ArrayLike size_obj, bool normalize,
                     OptionalArrayLike colors_obj) {
  const char* fn = "triad_lines";
  Arg m = take(matrices_obj, fn, "matrices", {4, 4});
  Arg size_keep;
  const Strided size = take_size(size_obj, fn, m.batch, size_keep);
  const AxisColors colors = take_colors(colors_obj, fn, "colors", default_axis_colors());
  const std::size_t n = count(m.batch);
  Lines out = make_lines(kTriadVertices * n);
  float* p = out.first.mutable_data();
  float* c = out.second.mutable_data();
  without_gil([&] { triad_lines_from_matrices(m.data(), n, size, normalize, colors, p, c); });
  return out;
}

Lines triad_lines_from_quats_py(ArrayLike origins_obj, ArrayLike quats_obj, ArrayLike size_obj,
                                OptionalArrayLike colors_obj) {
  const char* fn = "triad_lines_from_quats";
  Arg o = take(origins_obj, fn, "origins", {3});
  Arg q = take(quats_obj, fn, "quaternions", {4});
  same_batch(fn, {{"origins", &o}, {"quaternions", &q}});
  Arg size_keep;
  const Strided size = take_size(size_obj, fn, o.batch, size_keep);
  const AxisColors colors = take_colors(colors_obj, fn, "colors", default_axis_colors());
  const std::size_t n = count(o.batch);
  Lines out = make_lines(kTriadVertices * n);
  float* p = out.first.mutable_data();
  float* c = out.second.mutable_data();
  raise_if_error(
      fn, without_gil([&] { return triad_lines_from_quats(o.data(), q.data(), n, size, colors, p, c); }));
  return out;
}

// The frames as float32 arrays used in place: points, tangents, normals C-contiguous float32 of
// shape (n, 3) and signs of shape (n,) (what mikktspace_tangents gives), each checked finite as
// take() checks; false (nothing read) for any other dtype, layout or shape.
bool take_float_frames(py::handle points, py::handle tangents, py::handle signs, py::handle normals, const char* fn,
                       std::vector<py::array_t<float>>& out) {
  py::handle all[4] = {points, tangents, signs, normals};
  const char* names[4] = {"points", "tangents", "bitangent_signs", "normals"};
  out.clear();
  py::ssize_t n = -1;
  for (int k = 0; k < 4; ++k) {
    if (!py::isinstance<py::array_t<float>>(all[k])) return false;
    auto a = py::reinterpret_borrow<py::array>(all[k]);
    if (!(a.flags() & py::array::c_style) || a.dtype().kind() != 'f' || a.itemsize() != 4) return false;
    const bool vec = k != 2;
    if (a.ndim() != (vec ? 2 : 1) || (vec && a.shape(1) != 3)) return false;
    if (n < 0) n = a.shape(0);
    if (a.shape(0) != n) return false;
    out.push_back(py::reinterpret_borrow<py::array_t<float>>(a));
  }
  for (int k = 0; k < 4; ++k) {
    const float* p = out[static_cast<std::size_t>(k)].data();
    const py::ssize_t size = out[static_cast<std::size_t>(k)].size();
    std::uint32_t bad = 0;
    for (py::ssize_t i = 0; i < size; ++i) {
      std::uint32_t bits;
      std::memcpy(&bits, p + i, sizeof bits);
      bad |= (bits & 0x7F800000u) + 0x00800000u;  // bit 31 set iff the exponent is all ones
    }
    if ((bad >> 31) != 0)
      for (py::ssize_t i = 0; i < size; ++i)
        if (!std::isfinite(p[i]))
          throw py::value_error(std::string(fn) + ": argument '" + names[k] + "' contains " +
                                (std::isnan(p[i]) ? "NaN" : "inf") + " at index (" +
                                numpy_index(shape_of(out[static_cast<std::size_t>(k)]), i) + ")");
  }
  return true;
}

Lines tangent_frame_lines_py(ArrayLike points_obj, ArrayLike tangents_obj, ArrayLike signs_obj,
                             ArrayLike normals_obj, ArrayLike size_obj, OptionalArrayLike colors_obj,
                             OptionalArrayLike left_obj, OptionalArrayLike transform_obj) {
  const char* fn = "tangent_frame_lines";
  Arg m;
  const double* M = take_transform(transform_obj, fn, m);
  std::vector<py::array_t<float>> f32;
  if (take_float_frames(points_obj, tangents_obj, signs_obj, normals_obj, fn, f32)) {
    const Shape batch{static_cast<py::ssize_t>(f32[2].size())};
    Arg size_keep;
    const Strided size = take_size(size_obj, fn, batch, size_keep);
    const AxisColors colors = take_colors(colors_obj, fn, "colors", default_axis_colors());
    const AxisColors left = take_colors(left_obj, fn, "left_colors", default_left_handed_colors());
    const std::size_t n = static_cast<std::size_t>(batch[0]);
    Lines out = make_lines(kTriadVertices * n);
    float* p = out.first.mutable_data();
    float* c = out.second.mutable_data();
    without_gil([&] {
      tangent_frame_lines(f32[0].data(), f32[1].data(), f32[2].data(), f32[3].data(), n, size, colors, left, p, c, M);
    });
    return out;
  }
  Arg pts = take(points_obj, fn, "points", {3});
  Arg tan = take(tangents_obj, fn, "tangents", {3});
  Arg sg = take(signs_obj, fn, "bitangent_signs", {});
  Arg nrm = take(normals_obj, fn, "normals", {3});
  same_batch(fn, {{"points", &pts}, {"tangents", &tan}, {"bitangent_signs", &sg}, {"normals", &nrm}});
  Arg size_keep;
  const Strided size = take_size(size_obj, fn, pts.batch, size_keep);
  const AxisColors colors = take_colors(colors_obj, fn, "colors", default_axis_colors());
  const AxisColors left = take_colors(left_obj, fn, "left_colors", default_left_handed_colors());
  const std::size_t n = count(pts.batch);
  Lines out = make_lines(kTriadVertices * n);
  float* p = out.first.mutable_data();
  float* c = out.second.mutable_data();
  without_gil([&] {
    tangent_frame_lines(pts.data(), tan.data(), sg.data(), nrm.data(), n, size, colors, left, p, c, M);
  });
  return out;
}

Lines box_lines_py(ArrayLike centers_obj, ArrayLike quats_obj, ArrayLike sizes_obj,
                   OptionalArrayLike colors_obj) {
  const char* fn = "box_lines";
  Arg ctr = take(centers_obj, fn, "centers", {3});
  Arg q = take(quats_obj, fn, "quaternions", {4});
  Arg sz = take(sizes_obj, fn, "sizes", {3});
  same_batch(fn, {{"centers", &ctr}, {"quaternions", &q}, {"sizes", &sz}});
  const AxisColors colors = take_colors(colors_obj, fn, "colors", default_axis_colors());
  const std::size_t n = count(ctr.batch);
  Lines out = make_lines(kBoxVertices * n);
  float* p = out.first.mutable_data();
  float* c = out.second.mutable_data();
  raise_if_error(fn,
                 without_gil([&] { return box_lines(ctr.data(), q.data(), sz.data(), n, colors, p, c); }));
  return out;
}

Lines angular_velocity_lines_py(ArrayLike origins_obj, ArrayLike before_obj, ArrayLike after_obj, double dt,
                                double scale, OptionalArrayLike color_obj) {
  const char* fn = "angular_velocity_lines";
  Arg o = take(origins_obj, fn, "origins", {3});
  Arg b = take(before_obj, fn, "before", {4});
  Arg a = take(after_obj, fn, "after", {4});
  same_batch(fn, {{"origins", &o}, {"before", &b}, {"after", &a}});
  float rgba[4] = {1.0f, 0.85f, 0.0f, 1.0f};
  if (!color_obj.is_none()) {
    Arg c = take(color_obj, fn, "color", {4});
    if (!c.batch.empty()) throw py::value_error(std::string(fn) + ": argument 'color' must have shape (4,)");
    for (int k = 0; k < 4; ++k) rgba[k] = static_cast<float>(c.data()[k]);
  }
  const std::size_t n = count(o.batch);
  Lines out = make_lines(kArrowVertices * n);
  float* p = out.first.mutable_data();
  float* c = out.second.mutable_data();
  raise_if_error(fn, without_gil([&] {
                   return angular_velocity_lines(o.data(), b.data(), a.data(), n, dt, scale, rgba, p, c);
                 }));
  return out;
}

py::typing::Tuple<FloatArray, Int32Array> line_tubes_py(ArrayLike positions_obj, double radius, int sides) {
  const char* fn = "line_tubes";
  Arg pos = take(positions_obj, fn, "positions", {-1, 3});
  if (!pos.batch.empty() || pos.core[0] % 2 != 0)
    throw py::value_error(std::string(fn) + ": argument 'positions' must have shape (2S, 3): segment ends in pairs");
  raise_if_error(fn, check_line_tubes(radius, sides));  // before the buffers, which `sides` sizes
  const std::size_t segments = static_cast<std::size_t>(pos.core[0]) / 2;
  std::vector<float> ends(pos.data(), pos.data() + 6 * segments);
  FloatArray vertices({static_cast<py::ssize_t>(2 * sides * segments), py::ssize_t(3)});
  Int32Array quads({static_cast<py::ssize_t>(sides * segments), py::ssize_t(4)});
  float* v = vertices.mutable_data();
  int* q = quads.mutable_data();
  raise_if_error(fn, without_gil([&] { return line_tubes(ends.data(), segments, radius, sides, v, q); }));
  return py::make_tuple(vertices, quads);
}

Array colors_array(const AxisColors& c) {
  Array a = make_out({}, {3, 4});
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) a.mutable_data()[4 * i + k] = c.rgba[i][k];
  return a;
}

}  // namespace

void bind_overlay(py::module_& m) {
  m.def("triad_lines", &triad_lines_py, py::arg("matrices"), py::arg("size") = 1.0,
        py::arg("normalize") = true, py::arg("colors") = py::none(),
        R"doc(Orientation triads as line segments, from 4x4 transforms.

Per frame the segments origin->X, origin->Y, origin->Z.

Parameters
----------
matrices : (..., 4, 4) array_like, row-major
    Affine matrices (mathutils.Matrix layout): origin = column 3, local X/Y/Z
    = columns 0/1/2.
size : () or (...) array_like
    A scalar, or one per matrix.
normalize : bool
    True draws each axis size world units long; False draws size times the
    matrix's own (scaled) column.
colors : (3, 4) array_like, RGBA, optional
    For X, Y, Z (default red, green, blue).

Returns
-------
positions : (6N, 3) ndarray of float32
    N = number of matrices.
colors : (6N, 4) ndarray of float32)doc");
  m.def("triad_lines_from_quats", &triad_lines_from_quats_py, py::arg("origins"), py::arg("quaternions"),
        py::arg("size") = 1.0, py::arg("colors") = py::none(),
        R"doc(Orientation triads as line segments, from positions and rotations.

Parameters
----------
origins : (..., 3) array_like
quaternions : (..., 4) array_like, [w, x, y, z]
    Normalized here; the same leading shape as origins.
size : () or (...) array_like
    World units: a scalar, or one per frame.
colors : (3, 4) array_like, RGBA, optional
    For X, Y, Z (default red, green, blue).

Returns
-------
positions : (6N, 3) ndarray of float32
    As triad_lines.
colors : (6N, 4) ndarray of float32

Raises
------
ValueError
    Naming the element, for a zero quaternion.)doc");
  m.def("tangent_frame_lines", &tangent_frame_lines_py, py::arg("points"), py::arg("tangents"),
        py::arg("bitangent_signs"), py::arg("normals"), py::arg("size") = 0.1, py::arg("colors") = py::none(),
        py::arg("left_colors") = py::none(), py::arg("transform") = py::none(),
        R"doc(Tangent frames as line segments (Blender's MikkTSpace data).

Per frame the segments along unit(tangent), sign * unit(cross(normal,
tangent)) (Blender's bitangent) and unit(normal), each size long. Frames with
sign < 0 (left-handed, mirrored UVs) are drawn in left_colors instead of
colors.

Parameters
----------
points, tangents, normals : (..., 3) array_like
    All the same leading shape (e.g. per face corner from
    Mesh.calc_tangents()).
bitangent_signs : (...) array_like
    The same leading shape.
size : () or (...) array_like
    A scalar, or one per frame.
colors : (3, 4) array_like, RGBA, optional
    Right-handed frames (default red, green, blue).
left_colors : (3, 4) array_like, RGBA, optional
    Left-handed frames (default orange, cyan, pale blue).
transform : (4, 4) array_like, optional
    An affine matrix (row-major, column vectors, e.g. an object's
    matrix_world) the frames are moved by first, in the same pass: points by
    it, tangents by its linear part L, normals by L's inverse transpose; a
    mirroring L (det < 0) negates the signs, so each bitangent keeps its
    direction.

Returns
-------
positions : (6N, 3) ndarray of float32
colors : (6N, 4) ndarray of float32

Raises
------
ValueError
    For a transform that is not (4, 4) or has a non-finite element.)doc");
  m.def("box_lines", &box_lines_py, py::arg("centers"), py::arg("quaternions"), py::arg("sizes"),
        py::arg("colors") = py::none(),
        R"doc(Oriented boxes as line segments: 12 edges per box.

Per box the 4 edges parallel to local X (in colors[0]), then Y, then Z.

Parameters
----------
centers : (..., 3) array_like
quaternions : (..., 4) array_like, [w, x, y, z]
sizes : (..., 3) array_like
    Full side lengths along the box's local X, Y, Z; all three the same
    leading shape.
colors : (3, 4) array_like, RGBA, optional

Returns
-------
positions : (24N, 3) ndarray of float32
colors : (24N, 4) ndarray of float32)doc");
  m.def("angular_velocity_lines", &angular_velocity_lines_py, py::arg("origins"), py::arg("before"),
        py::arg("after"), py::arg("dt"), py::arg("scale") = 1.0, py::arg("color") = py::none(),
        R"doc(Angular velocity arrows by finite differences of two rotations.

omega = 2 log(after * before^-1) / dt (rad per unit of dt, world axes), the
shorter way round (q and -q are one rotation; atan2, so exact near 0 and pi).
Per arrow a shaft from the origin to origin + scale * omega and two head
strokes.

Parameters
----------
origins : (..., 3) array_like
before, after : (..., 4) array_like, [w, x, y, z]
    World rotations dt apart (normalized here); the same leading shape as
    origins.
dt : float
    > 0.
scale : float
color : (4,) array_like, RGBA, optional
    Default amber.

Returns
-------
positions : (6N, 3) ndarray of float32
colors : (6N, 4) ndarray of float32)doc");
  m.def("line_tubes", &line_tubes_py, py::arg("positions"), py::arg("radius"), py::arg("sides") = 6,
        R"doc(Thin tubes around line segments (for rendering overlay lines).

Per segment a ring of `sides` vertices at its start, then one at its end, and
`sides` outward-facing side quads.

Parameters
----------
positions : (2S, 3) array_like
    Segment ends in pairs, as the *_lines functions return.
radius : float
    > 0, world units.
sides : int
    3..64.

Returns
-------
vertices : (2 * sides * S, 3) ndarray of float32
quads : (sides * S, 4) ndarray of int32)doc");
  m.attr("DEFAULT_AXIS_COLORS") = colors_array(default_axis_colors());
  m.attr("DEFAULT_LEFT_HANDED_COLORS") = colors_array(default_left_handed_colors());
}

}  // namespace rotkit::bind
