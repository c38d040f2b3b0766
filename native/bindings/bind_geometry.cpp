// Geometry bindings: conversion and wiring only.
#include <string>
#include <tuple>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/geometry/principal_axes.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::geometry;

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
}

}  // namespace rotkit::bind
