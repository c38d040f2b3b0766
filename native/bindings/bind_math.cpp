// Math bindings: conversion and wiring only; the math is in native/src/math.
#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "rotkit/math/diagonalize.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

py::typing::Tuple<Array, Array> diagonalize_py(ArrayLike S_obj) {
  const char* fn = "diagonalize";
  Arg S = arg(S_obj, fn, "S", {3, 3});
  auto out = run_batch<1, 2>(fn, {"S"}, {&S}, {Shape{4}, Shape{3}}, [](const In1& in, const Out2& o) {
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

S = R diag(eigenvalues) R^T with R = matrix_from_quat(q) a right-handed
rotation whose columns are the eigenvectors. With repeated eigenvalues the axes
of that eigenspace are arbitrary (orthonormal).

Parameters
----------
S : (..., 3, 3) array_like, row-major
    Symmetric matrices (only (S + S^T)/2 is used).

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit, w >= 0.
eigenvalues : (..., 3) ndarray of float64
    Sorted descending.

Raises
------
ValueError
    For a wrong shape, a non-real dtype, NaN or inf.)doc");
}

}  // namespace rotkit::bind
