// Geometry bindings: conversion and wiring only.
#include <string>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/geometry/principal_axes.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::geometry;

struct PrincipalAxesPy {
  Array center, orientation, variances, box_center, box_size;
};

Array vec_out(const vec3& v) {
  Array a = make_out({}, {3});
  vec3_to(v, a.mutable_data());
  return a;
}

PrincipalAxesPy principal_axes_py(ArrayLike points_obj, OptionalArrayLike weights_obj) {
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
  const PrincipalAxes r = value_or_raise(fn, without_gil([&] { return principal_axes(pts.data(), wp, n); }));
  PrincipalAxesPy out;
  out.center = vec_out(r.center);
  out.orientation = make_out({}, {4});
  quat_to_wxyz(r.orientation, out.orientation.mutable_data());
  out.variances = vec_out(r.variances);
  out.box_center = vec_out(r.box_center);
  out.box_size = vec_out(r.box_size);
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
      .def("__repr__", [](const PrincipalAxesPy& p) {
        return "PrincipalAxes(center=" + std::string(py::repr(p.center)) +
               ", orientation=" + std::string(py::repr(p.orientation)) +
               ", variances=" + std::string(py::repr(p.variances)) + ")";
      });

  m.def("principal_axes", &principal_axes_py, py::arg("points"), py::arg("weights") = py::none(),
        R"doc(Principal axes of a point cloud (orientation from its covariance).

The covariance sum w (p - c)(p - c)^T / sum w about the weighted mean c is
diagonalized (see diagonalize); columns of R(orientation) are the long, medium
and short axes.

Parameters
----------
points : (n, 3) array_like
    Positions, n >= 1.
weights : (n,) array_like, optional
    Non-negative weights with a positive sum; all ones when None.

Returns
-------
PrincipalAxes
    center (3,), orientation (4,) [w, x, y, z], variances (3,) descending,
    box_center (3,) and box_size (3,): the box of all points in that frame.

Raises
------
ValueError
    For a wrong shape, no points, NaN or inf, negative weights or a zero
    weight sum.)doc");
}

}  // namespace rotkit::bind
