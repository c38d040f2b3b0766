// Math bindings: conversion and wiring only; the math is in native/src/math.
#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "rotkit/math/diagonalize.hpp"

namespace rotkit::bind {

namespace {

py::tuple diagonalize_py(py::handle S_obj) {
  const char* fn = "diagonalize";
  Arg S = arg(S_obj, fn, "S", {3, 3});
  auto out = run_batch<1, 2>(fn, {"S"}, {&S}, {Shape{4}, Shape{3}},
                             [](const std::array<const double*, 1>& in, const std::array<double*, 2>& o) {
                               const Eigen3 e = diagonalize(mat3_from_rowmajor(in[0]));
                               quat_to_wxyz(e.orientation, o[0]);
                               vec3_to(e.values, o[1]);
                               return kOk;
                             });
  return py::make_tuple(out[0], out[1]);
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
