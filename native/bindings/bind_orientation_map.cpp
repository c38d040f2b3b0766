// Orientation-map bake binding: conversion and wiring only; the rasterizer is in
// native/src/geometry/orientation_map.cpp.
#include <cstdint>
#include <string>
#include <tuple>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/geometry/orientation_map.hpp"

namespace rotkit::bind {

namespace {

namespace geo = rotkit::geometry;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style>;

// A per-corner array of shape (corners,) + core.
Arg take_corners(py::handle obj, const char* fn, const char* name, const Shape& core, py::ssize_t corners) {
  Arg a = take(obj, fn, name, core);
  if (a.batch.size() != 1 || (corners >= 0 && a.batch[0] != corners))
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape " +
                          (corners >= 0 ? "(" + std::to_string(corners) + (core.empty() ? "," : "") : std::string("(c")) +
                          (core.empty() ? "" : ", " + std::to_string(core[0])) + ") (one per corner), got " +
                          shape_str(shape_of(a.array)));
  return a;
}

std::tuple<FloatArray, ByteArray, std::size_t> orientation_map_bake_py(
    ArrayLike uvs_obj, ArrayLike tangents_obj, ArrayLike normals_obj, ArrayLike signs_obj, ArrayLike triangles_obj,
    int width, int height, int margin, const std::string& space, const std::string& encoding,
    OptionalArrayLike normal_map_obj) {
  const char* fn = "orientation_map_bake";
  geo::OrientationMapJob job;
  if (space == "object")
    job.space = geo::OrientationSpace::kObject;
  else if (space == "tangent")
    job.space = geo::OrientationSpace::kTangent;
  else
    throw py::value_error(std::string(fn) + ": argument 'space' must be 'object' or 'tangent', got '" + space + "'");
  if (encoding == "float")
    job.encoding = geo::TexelEncoding::kFloat;
  else if (encoding == "rgba8")
    job.encoding = geo::TexelEncoding::kRgba8;
  else
    throw py::value_error(std::string(fn) + ": argument 'encoding' must be 'float' or 'rgba8', got '" + encoding +
                          "'");
  Arg uv = take_corners(uvs_obj, fn, "uvs", {2}, -1);
  const py::ssize_t corners = uv.batch[0];
  Arg t = take_corners(tangents_obj, fn, "tangents", {3}, corners);
  Arg n = take_corners(normals_obj, fn, "normals", {3}, corners);
  Arg s = take_corners(signs_obj, fn, "signs", {}, corners);
  IntArray tri = take_ints(triangles_obj, fn, "triangles", 3);
  py::array_t<float, py::array::c_style | py::array::forcecast> nmap;
  if (!normal_map_obj.is_none()) {
    nmap = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(normal_map_obj);
    if (!nmap || nmap.ndim() != 3 || (nmap.shape(2) != 3 && nmap.shape(2) != 4))
      throw py::value_error(std::string(fn) +
                            ": argument 'normal_map' must be a (height, width, 3 or 4) float array, got " +
                            (nmap ? shape_str(shape_of(nmap)) : std::string("a non-array")));
    job.normal_map = nmap.data();
    job.normal_map_height = static_cast<int>(nmap.shape(0));
    job.normal_map_width = static_cast<int>(nmap.shape(1));
    job.normal_map_channels = static_cast<int>(nmap.shape(2));
  }
  job.uvs = uv.data();
  job.tangents = t.data();
  job.normals = n.data();
  job.signs = s.data();
  job.corners = static_cast<std::size_t>(corners);
  job.triangles = tri.data();
  job.triangle_count = static_cast<std::size_t>(tri.shape(0));
  job.width = width;
  job.height = height;
  job.margin = margin;
  const bool sized = width >= 1 && height >= 1 && width <= geo::kMaxOrientationMapSide &&
                     height <= geo::kMaxOrientationMapSide;
  FloatArray pixels({sized ? height : 0, sized ? width : 0, 4});
  ByteArray coverage({sized ? height : 0, sized ? width : 0});
  job.pixels = pixels.mutable_data();
  job.coverage = coverage.mutable_data();
  std::size_t zero_area = 0;
  job.zero_area_triangles = &zero_area;
  raise_if_error(fn, without_gil([&] { return job.Run(); }));
  return {pixels, coverage, zero_area};
}

}  // namespace

void bind_orientation_map(py::module_& m) {
  m.attr("ORIENTATION_MAP_EMPTY") = static_cast<int>(geo::kTexelEmpty);
  m.def("orientation_map_bake", &orientation_map_bake_py, py::arg("uvs"), py::arg("tangents"), py::arg("normals"),
        py::arg("signs"), py::arg("triangles"), py::arg("width"), py::arg("height"), py::kw_only(),
        py::arg("margin") = 16, py::arg("space") = "object", py::arg("encoding") = "float",
        py::arg("normal_map") = py::none(),
        R"doc(Bake a mesh's tangent frames into an orientation map (RGBA texels holding QTangents).

A UV-space rasterizer: the texel in column i, row j (row 0 at v = 0, Blender's
pixel order) is sampled at its centre ((i + 1/2) / width, (j + 1/2) / height).
Inside a UV triangle (barycentrics >= 0; on a shared edge the later triangle
wins) the corner tangents and normals are interpolated barycentrically, the
sign is the majority of the triangle's corners, and the frame is encoded as
qtangent_encode does (T made perpendicular to N) and stored as
RGBA = (x, y, z, w) / 2 + 1/2 of q = [w, x, y, z]. Texels no triangle covers
are filled from their neighbours for `margin` passes (each takes the first
of its 8 neighbours, order -x, +x, -y, +y, then diagonals, filled in an earlier
pass); the others hold the identity (0.5, 0.5, 0.5, 1.0). Triangles with zero
UV area are skipped and counted. Runs on two threads without the GIL.

Parameters
----------
uvs : (c, 2) array_like
    Texture coordinates per face corner; texels outside [0, 1]^2 are not drawn.
tangents : (c, 3) array_like
    Tangents per corner (any length; object space).
normals : (c, 3) array_like
    Normals per corner (any length; object space).
signs : (c,) array_like
    Bitangent signs per corner, each +1 or -1 (B = sign * cross(N, T)).
triangles : (f, 3) array_like of integers
    Corner indices of each triangle (Blender's loop_triangles' loops).
width, height : int
    Image size in texels, 1..16384 each.
margin : int, optional, keyword-only
    Padding passes around the UV islands, 0..254 (default 16).
space : str, optional, keyword-only
    'object' (default): the frame in the mesh's coordinates. 'tangent': the
    frame in the coordinates of the mesh's own (T, B, N), the identity unless
    a normal map perturbs it.
encoding : str, optional, keyword-only
    'float' (default): (x, y, z, w) / 2 + 1/2 exactly (float or half
    images). 'rgba8': the qtangent_quantize 'rgba8' codes / 255 (8-bit
    images store exactly these), reordered to (x, y, z, w).
normal_map : (h, w, 3 or 4) array_like, optional, keyword-only
    A tangent-space normal map (OpenGL, Y up), colours c in [0, 1] decoding
    to n = 2 c - 1, sampled bilinearly (repeat wrapping) at each texel's uv.
    It perturbs the normal: N' = normalize(n.x t + n.y b + n.z n0) with
    n0 = N / |N|, t = T made perpendicular to n0, b = sign * cross(n0, t); the
    tangent is then made perpendicular to N'.

Returns
-------
pixels : (height, width, 4) float32
    RGBA texels as described.
coverage : (height, width) uint8
    0 rasterized, k filled by margin pass k, ORIENTATION_MAP_EMPTY (255) left
    empty.
zero_area_triangles : int
    How many triangles had zero UV area (nothing drawn for them).

Raises
------
ValueError
    Wrong shapes, NaN or inf, a sign not +1 / -1, a corner index out of range,
    an image size or margin out of range, an unknown space or encoding.)doc");
}

}  // namespace rotkit::bind
