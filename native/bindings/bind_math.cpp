// Math bindings: conversion and wiring only; the math is in native/src/math.
#include "array.hpp"
#include "bind.hpp"
#include "rotkit/math/diagonalize.hpp"

namespace rotkit::bind {

namespace {

py::tuple diagonalize_py(py::handle S_obj) {
  const char* fn = "diagonalize";
  Arg S = take(S_obj, fn, "S", {3, 3});
  Array q = make_out(S.batch, {4});
  Array values = make_out(S.batch, {3});
  const std::size_t n = static_cast<std::size_t>(S.array.size()) / 9;
  const double* in = S.data();
  double* qo = q.mutable_data();
  double* vo = values.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen3 e = diagonalize(mat3_from_rowmajor(in + 9 * i));
      quat_to_wxyz(e.orientation, qo + 4 * i);
      vec3_to(e.values, vo + 3 * i);
    }
  }
  return py::make_tuple(q, values);
}

}  // namespace

void bind_math(py::module_& m) {
  m.def("diagonalize", &diagonalize_py, py::arg("S"),
        R"doc(Diagonalize symmetric 3x3 matrices by Jacobi rotations accumulated in a quaternion.

S: (..., 3, 3) row-major symmetric matrices (only (S + S^T)/2 is used).
Returns (q, eigenvalues): q (..., 4) unit quaternions [w, x, y, z] with w >= 0, and
eigenvalues (..., 3) sorted descending, such that S = R diag(eigenvalues) R^T with
R = matrix_from_quat(q) a right-handed rotation whose columns are the eigenvectors.
With repeated eigenvalues the axes of that eigenspace are arbitrary (orthonormal).
Raises ValueError for a wrong shape, a non-real dtype, NaN or inf.)doc");
}

}  // namespace rotkit::bind
