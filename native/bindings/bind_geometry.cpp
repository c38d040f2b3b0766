// Geometry bindings: conversion and wiring only.
#include <string>

#include "array.hpp"
#include "bind.hpp"
#include "rotkit/geometry/principal_axes.hpp"

namespace rotkit::bind {

namespace {

struct PrincipalAxesPy {
  Array center, orientation, variances, box_center, box_size;
};

Array vec_out(const vec3& v) {
  Array a = make_out({}, {3});
  vec3_to(v, a.mutable_data());
  return a;
}

PrincipalAxesPy principal_axes_py(py::handle points_obj, py::handle weights_obj) {
  const char* fn = "principal_axes";
  if (!points_obj.is_none()) {  // one point set: say (n, 3) for any wrong shape (take() would say (..., n, 3))
    py::array probe = py::array::ensure(points_obj);
    if (probe && probe.size() > 0 && !(probe.ndim() == 2 && probe.shape(1) == 3))
      throw py::value_error(std::string(fn) + ": argument 'points' must have shape (n, 3), got " +
                            shape_str(Shape(probe.shape(), probe.shape() + probe.ndim())));
  }
  Arg pts = take(points_obj, fn, "points", {-1, 3});
  if (!pts.batch.empty())
    throw py::value_error(std::string(fn) + ": argument 'points' must have shape (n, 3), got " +
                          shape_str(Shape(pts.array.shape(), pts.array.shape() + pts.array.ndim())));
  const std::size_t n = static_cast<std::size_t>(pts.core[0]);
  if (n == 0) throw py::value_error(std::string(fn) + ": argument 'points' is empty (shape (0, 3))");
  Arg w;
  const double* wp = nullptr;
  if (!weights_obj.is_none()) {
    w = take(weights_obj, fn, "weights", {-1});
    if (!w.batch.empty() || static_cast<std::size_t>(w.core[0]) != n)
      throw py::value_error(std::string(fn) + ": argument 'weights' must have shape (" + std::to_string(n) +
                            ",) to match 'points', got " +
                            shape_str(Shape(w.array.shape(), w.array.shape() + w.array.ndim())));
    wp = w.data();
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (wp[i] < 0.0)
        throw py::value_error(std::string(fn) + ": argument 'weights' has a negative value at " + std::to_string(i));
      sum += wp[i];
    }
    if (!(sum > 0.0)) throw py::value_error(std::string(fn) + ": argument 'weights' sums to zero");
  }
  PrincipalAxes r;
  {
    py::gil_scoped_release nogil;
    r = principal_axes(pts.data(), wp, n);
  }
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

points: (n, 3) positions; weights: optional (n,) non-negative weights (sum > 0).
The covariance sum w (p - c)(p - c)^T / sum w about the weighted mean c is
diagonalized (see diagonalize); columns of R(orientation) are the long, medium
and short axes. Returns PrincipalAxes with center (3,), orientation (4,)
[w, x, y, z], variances (3,) descending, box_center (3,) and box_size (3,): the
box of all points in that frame. Raises ValueError for a wrong shape, no
points, NaN or inf, negative weights or a zero weight sum.)doc");
}

}  // namespace rotkit::bind
