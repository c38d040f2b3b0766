// Geometry bindings: conversion and wiring only.
#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/checksum.hpp"
#include "rotkit/geometry/mikktspace.hpp"
#include "rotkit/geometry/principal_axes.hpp"
#include "rotkit/geometry/quads.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::geometry;

using Int32In = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;
using Float32In = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A flat int32 array of corners: (4Q,) or (Q, 4), for `fn`'s argument `name`.
std::size_t corner_count(const Int32In& a, const char* fn, const char* name) {
  if (!((a.ndim() == 1) || (a.ndim() == 2 && a.shape(1) == 4)) || a.size() % 4 != 0)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (4Q,) or (Q, 4), got " +
                          shape_str(shape_of(a)));
  return static_cast<std::size_t>(a.size());
}

Int32Array split_quads_py(const Int32In& corner_verts, const Float32In& positions) {
  const char* fn = "split_quads";
  const std::size_t corners = corner_count(corner_verts, fn, "corner_verts");
  if (positions.ndim() != 2 || positions.shape(1) != 3)
    throw py::value_error(std::string(fn) + ": argument 'positions' must have shape (V, 3), got " +
                          shape_str(shape_of(positions)));
  const std::size_t quads = corners / 4, nv = static_cast<std::size_t>(positions.shape(0));
  Int32Array out({static_cast<py::ssize_t>(2 * quads), py::ssize_t(3)});
  std::int32_t* o = out.mutable_data();
  const std::int32_t* c = corner_verts.data();
  const float* p = positions.data();
  raise_if_error(fn, without_gil([&] { return split_quads(c, quads, p, nv, o); }));
  return out;
}

Int32Array face_sizes_py(const Int32In& corner_verts, const Int32In& corner_edges, const Int32In& edge_verts) {
  const char* fn = "face_sizes";
  if (corner_verts.ndim() != 1 || corner_edges.ndim() != 1 || corner_edges.size() != corner_verts.size())
    throw py::value_error(std::string(fn) + ": 'corner_verts' and 'corner_edges' must be (L,) arrays of one length, "
                          "got " + shape_str(shape_of(corner_verts)) + " and " + shape_str(shape_of(corner_edges)));
  if (edge_verts.size() % 2 != 0)
    throw py::value_error(std::string(fn) + ": argument 'edge_verts' must hold vertex pairs, got " +
                          std::to_string(edge_verts.size()) + " values");
  const std::size_t corners = static_cast<std::size_t>(corner_verts.size());
  const std::size_t edges = static_cast<std::size_t>(edge_verts.size()) / 2;
  std::vector<std::int32_t> sizes(corners / 3 + 1);
  const std::int32_t *v = corner_verts.data(), *e = corner_edges.data(), *ev = edge_verts.data();
  const Result<std::size_t> r =
      without_gil([&] { return face_sizes_from_edges(v, e, corners, ev, edges, sizes.data()); });
  raise_if_error(fn, r.status());
  Int32Array out(static_cast<py::ssize_t>(*r));
  std::copy(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(*r), out.mutable_data());
  return out;
}

bool corners_form_quads_py(const Int32In& corner_verts, const Int32In& corner_edges, const Int32In& edge_verts) {
  const char* fn = "corners_form_quads";
  const std::size_t corners = corner_count(corner_verts, fn, "corner_verts");
  if (static_cast<std::size_t>(corner_edges.size()) != corners)
    throw py::value_error(std::string(fn) + ": argument 'corner_edges' must have one edge per corner (" +
                          std::to_string(corners) + "), got " + std::to_string(corner_edges.size()));
  if (edge_verts.size() % 2 != 0)
    throw py::value_error(std::string(fn) + ": argument 'edge_verts' must hold vertex pairs, got " +
                          std::to_string(edge_verts.size()) + " values");
  const std::int32_t *v = corner_verts.data(), *e = corner_edges.data(), *ev = edge_verts.data();
  const std::size_t edges = static_cast<std::size_t>(edge_verts.size()) / 2;
  return without_gil([&] { return corners_form_quads(v, e, corners, ev, edges); });
}

std::tuple<FloatArray, FloatArray> mikktspace_tangents_py(const Float32In& positions, const Int32In& corner_verts,
                                                         const Int32In& face_sizes, const Float32In& corner_normals,
                                                         const Float32In& corner_uvs) {
  const char* fn = "mikktspace_tangents";
  if (positions.ndim() != 2 || positions.shape(1) != 3)
    throw py::value_error(std::string(fn) + ": argument 'positions' must have shape (V, 3), got " +
                          shape_str(shape_of(positions)));
  if (corner_verts.ndim() != 1 || face_sizes.ndim() != 1)
    throw py::value_error(std::string(fn) + ": 'corner_verts' and 'face_sizes' must be 1-D, got " +
                          shape_str(shape_of(corner_verts)) + " and " + shape_str(shape_of(face_sizes)));
  const auto corners = static_cast<py::ssize_t>(corner_verts.size());
  if (corner_normals.ndim() != 2 || corner_normals.shape(0) != corners || corner_normals.shape(1) != 3)
    throw py::value_error(std::string(fn) + ": argument 'corner_normals' must have shape (" + std::to_string(corners) +
                          ", 3), got " + shape_str(shape_of(corner_normals)));
  if (corner_uvs.ndim() != 2 || corner_uvs.shape(0) != corners || corner_uvs.shape(1) != 2)
    throw py::value_error(std::string(fn) + ": argument 'corner_uvs' must have shape (" + std::to_string(corners) +
                          ", 2), got " + shape_str(shape_of(corner_uvs)));
  FloatArray tangents({corners, py::ssize_t(3)});
  FloatArray signs(corners);
  const float *p = positions.data(), *n = corner_normals.data(), *uv = corner_uvs.data();
  const std::int32_t *cv = corner_verts.data(), *fs = face_sizes.data();
  float *t = tangents.mutable_data(), *s = signs.mutable_data();
  const std::size_t nv = static_cast<std::size_t>(positions.shape(0)), faces = static_cast<std::size_t>(face_sizes.size());
  raise_if_error(fn, without_gil([&] {
                   return mikktspace_tangents(p, nv, cv, static_cast<std::size_t>(corners), fs, faces, n, uv, t, s);
                 }));
  return {tangents, signs};
}

// checksum64 of an array's bytes in C order (a non-contiguous array is copied first), from seed.
std::uint64_t checksum_py(ArrayLike data, std::uint64_t seed) {
  py::array a = py::array::ensure(data, py::array::c_style);
  if (!a) throw py::value_error("checksum: argument 'data' is not convertible to an array");
  return without_gil([&] { return checksum64(a.data(), static_cast<std::size_t>(a.nbytes()), seed); });
}

struct PrincipalAxesPy {
  Array center, orientation, variances, box_center, box_size;
  std::tuple<bool, bool, bool> defined{true, true, true};
  int dimension = 3;
};

Array vec_out(const vec3& v) {
  Array a = make_out({}, {3});
  vec3_to(v, a.mutable_data());
  return a;
}

PrincipalAxesPy principal_axes_py(ArrayLike points_obj, OptionalArrayLike weights_obj, double tol) {
  const char* fn = "principal_axes";
  Arg pts = take_points(points_obj, fn, "points");
  const std::size_t n = static_cast<std::size_t>(pts.core[0]);
  Arg w;
  const double* wp = nullptr;
  if (!weights_obj.is_none()) {
    w = take(weights_obj, fn, "weights", {-1});
    if (!w.batch.empty() || static_cast<std::size_t>(w.core[0]) != n)
      throw py::value_error(std::string(fn) + ": argument 'weights' must have shape (" + std::to_string(n) +
                            ",) to match 'points', got " + shape_str(shape_of(w.array)));
    wp = w.data();
  }
  const PrincipalAxes r = value_or_raise(fn, without_gil([&] { return principal_axes(pts.data(), wp, n, tol); }));
  PrincipalAxesPy out;
  out.center = vec_out(r.center);
  out.orientation = make_out({}, {4});
  quat_to_wxyz(r.orientation, out.orientation.mutable_data());
  out.variances = vec_out(r.variances);
  out.box_center = vec_out(r.box_center);
  out.box_size = vec_out(r.box_size);
  out.defined = {r.defined[0], r.defined[1], r.defined[2]};
  out.dimension = r.dimension;
  return out;
}

}  // namespace

void bind_geometry(py::module_& m) {
  py::class_<PrincipalAxesPy>(m, "PrincipalAxes",
                              "Result of principal_axes: the frame of a point cloud and its oriented box.")
      .def_readonly("center", &PrincipalAxesPy::center, "(3,) weighted mean of the points")
      .def_readonly("orientation", &PrincipalAxesPy::orientation,
                    "(4,) [w, x, y, z], w >= 0: R's columns are the long, medium and short axes")
      .def_readonly("variances", &PrincipalAxesPy::variances,
                    "(3,) covariance eigenvalues along those axes, descending (length^2)")
      .def_readonly("box_center", &PrincipalAxesPy::box_center, "(3,) center of the oriented bounding box")
      .def_readonly("box_size", &PrincipalAxesPy::box_size, "(3,) full side lengths of that box along the axes")
      .def_readonly("defined", &PrincipalAxesPy::defined,
                    "(long, medium, short): whether the points determine each axis (False where its "
                    "variance equals another's within tol: the axis given there is an arbitrary choice)")
      .def_readonly("dimension", &PrincipalAxesPy::dimension,
                    "1 (collinear), 2 (coplanar) or 3: the dimensions the points span")
      .def("__repr__", [](const PrincipalAxesPy& p) {
        return "PrincipalAxes(center=" + std::string(py::repr(p.center)) +
               ", orientation=" + std::string(py::repr(p.orientation)) +
               ", variances=" + std::string(py::repr(p.variances)) +
               ", defined=" + std::string(py::repr(py::cast(p.defined))) + ", dimension=" + std::to_string(p.dimension) + ")";
      });

  m.def("principal_axes", &principal_axes_py, py::arg("points"), py::arg("weights") = py::none(), py::kw_only(),
        py::arg("tol") = kPrincipalAxesTol,
        R"doc(Principal axes of a point cloud (orientation from its covariance).

The covariance sum w (p - c)(p - c)^T / sum w about the weighted mean c is
diagonalized (see diagonalize); columns of R(orientation) are the long, medium
and short axes.

An axis is undefined where its variance equals another's (within tol of the
largest variance): any rotation within that plane fits the points as well, so
the axis returned there is an arbitrary (deterministic, right-handed) choice,
and `defined` says so. Collinear points (two points, an edge loop on a line):
only the long axis is defined. Coplanar points: all three if the in-plane
variances differ (the short axis is the plane's normal; box_size[2] is 0),
only the short axis for a regular polygon. A cube's corners: none.

Parameters
----------
points : (n, 3) array_like
    Positions, n >= 2, not all at one position.
weights : (n,) array_like, optional
    Non-negative weights with a positive sum; all ones when None. Points of
    zero weight count for the box only.
tol : float, keyword-only
    Relative to the largest variance, in [0, 1) (default 1e-6): variances
    closer than tol * largest count as equal, smaller ones as zero.

Returns
-------
PrincipalAxes
    center (3,), orientation (4,) [w, x, y, z], variances (3,) descending,
    box_center (3,) and box_size (3,): the box of all points in that frame;
    defined, a tuple of 3 bools (long, medium, short axis), and dimension
    (1 collinear, 2 coplanar, 3).

Raises
------
ValueError
    For a wrong shape, no points, a single point, all points (of positive
    weight) at one position (no axis is defined; the message says which),
    NaN or inf, negative weights, a zero weight sum or tol outside [0, 1).)doc");

  m.def("split_quads", &split_quads_py, py::arg("corner_verts"), py::arg("positions"),
        R"doc(The two triangles of each quad, split the way Blender tessellates quads.

Each quad (v0, v1, v2, v3) gives (v0, v1, v2), (v0, v2, v3), or (v0, v1, v3),
(v1, v2, v3) where the first split folds over: dot((v1 - v0) x (v2 - v0),
(v3 - v0) x (v2 - v0)) > 0 in float32, Blender's own test
(is_quad_flip_v3_first_third_fast), so the triangles are Blender's loop
triangles. One pass at memory speed.

Parameters
----------
corner_verts : (4Q,) or (Q, 4) array_like of int32
    The quads' vertex indices, 4 per quad (e.g. Blender's '.corner_vert').
positions : (V, 3) array_like of float32
    Vertex positions (float32 as Blender stores them; other types are cast).

Returns
-------
triangles : (2Q, 3) ndarray of int32
    Each quad's two triangles together, in quad order.

Raises
------
ValueError
    For a wrong shape or a vertex index out of range (naming the corner).)doc");
  m.def("checksum", &checksum_py, py::arg("data"), py::arg("seed") = 0,
        R"doc(A 64-bit checksum of an array's bytes, for telling whether data changed.

At memory speed (several GB/s: a few tenths of a ms for a 10^5-corner mesh's
positions, corners, normals and UVs), for cache keys; not for security. The
bytes in C order (dtype and shape are not part of it: equal bytes give equal
checksums). Several arrays: each one's checksum the seed of the next, e.g.
checksum(b, checksum(a)), so their order counts.

Parameters
----------
data : (...) array_like
    Any dtype.
seed : int
    The checksum of the data before (0 for none), 0 <= seed < 2**64.

Returns
-------
int
    The checksum, 0 <= value < 2**64.)doc");
  m.def("mikktspace_tangents", &mikktspace_tangents_py, py::arg("positions"), py::arg("corner_verts"),
        py::arg("face_sizes"), py::arg("corner_normals"), py::arg("corner_uvs"),
        R"doc(MikkTSpace tangents and bitangent signs of a mesh's face corners.

The tangent space Blender's Mesh.calc_tangents (and glTF, most engines) use,
computed natively from arrays: quads split along their shorter UV diagonal,
corners with one position, normal and UV welded, per-triangle tangents from
positions and UVs, grouped per vertex by UV orientation across shared edges,
each corner's tangent the corner-angle weighted sum of its group's, projected
into the plane of its normal (Blender's 180 degree threshold and its angle
weights). Corners of degenerate triangles (two corners at one position) take
the tangent of their vertex's first proper corner. Matches Blender's
loop.tangent and loop.bitangent_sign to float rounding (about 1e-7 rad;
tests/blender/test_mikktspace.py).

Parameters
----------
positions : (V, 3) array_like of float32
    Vertex positions.
corner_verts : (L,) array_like of int32
    Each face corner's vertex, face after face ('.corner_vert').
face_sizes : (F,) array_like of int32
    Corners per face, each 3 or 4, summing to L (rotkit.face_sizes).
corner_normals : (L, 3) array_like of float32
    Unit normal per corner (Mesh.corner_normals: smooth, flat, custom).
corner_uvs : (L, 2) array_like of float32
    The UV map's coordinates per corner.

Returns
-------
tangents : (L, 3) ndarray of float32
    Unit tangent per corner, perpendicular to its normal; (1, 0, 0) with
    sign -1 (as Blender gives it) for a corner no proper triangle reaches
    (a face whose UVs are all one point, not welded to a neighbour).
signs : (L,) ndarray of float32
    +1 or -1: bitangent = sign * cross(normal, tangent).

Raises
------
ValueError
    For wrong shapes, a face of fewer than 3 or more than 4 corners (MikkTSpace
    takes triangles and quads; naming the face), face sizes that do not sum to
    L, a vertex index out of range or a NaN or infinite input (naming the
    corner).)doc");
  m.def("face_sizes", &face_sizes_py, py::arg("corner_verts"), py::arg("corner_edges"), py::arg("edge_verts"),
        R"doc(Each face's corner count, from a mesh's corner arrays alone (no face offsets).

Blender stores a mesh's corners face after face; corner i's edge joins its
vertex to the next corner's in its face, and the last corner's back to the
face's first vertex. A face ends where its edge returns to its first vertex
(a valid face passes each vertex once), so the sizes follow from the corners'
vertices and edges in one pass, where Blender's Python API gives face offsets
only item by item (polygons.foreach_get('loop_total')).

Parameters
----------
corner_verts : (L,) array_like of int32
    Each corner's vertex ('.corner_vert').
corner_edges : (L,) array_like of int32
    Each corner's edge ('.corner_edge').
edge_verts : (E, 2) or (2E,) array_like of int32
    Each edge's two vertices ('.edge_verts').

Returns
-------
sizes : (F,) ndarray of int32
    Corners per face, in face order (they sum to L).

Raises
------
ValueError
    For wrong shapes, or corners whose edges do not close into faces (an
    edge out of range or not at its corner's vertex, one that leads neither
    to the next corner nor back to the face's first vertex, corners left
    over), naming the corner.)doc");
  m.def("corners_form_quads", &corners_form_quads_py, py::arg("corner_verts"), py::arg("corner_edges"),
        py::arg("edge_verts"),
        R"doc(Whether corners read 4 by 4 are quads, from the corners' edges alone.

For a mesh with 4 corners per face on average (corners = 4 faces) without
reading its face offsets: each corner's edge must join the corner's vertex and
the next corner's in its group of 4, with two distinct vertices, and each
group's opposite corners must differ. A triangle or a longer face anywhere
breaks this at the first such face.

Parameters
----------
corner_verts : (4Q,) or (Q, 4) array_like of int32
    Each corner's vertex ('.corner_vert').
corner_edges : (4Q,) array_like of int32
    Each corner's edge, to the next corner ('.corner_edge').
edge_verts : (E, 2) or (2E,) array_like of int32
    Each edge's two vertices ('.edge_verts').

Returns
-------
bool
    False also for an edge index out of range.

Raises
------
ValueError
    For a wrong shape or length.)doc");
}

}  // namespace rotkit::bind
