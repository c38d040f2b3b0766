// Dual-quaternion bindings: conversion and wiring only.
#include <string>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/dualquat.hpp"
#include "rotkit/math/matrix_convert.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

Array dq_from_transform_py(ArrayLike q_obj, ArrayLike t_obj) {
  const char* fn = "dq_from_transform";
  Arg q = arg(q_obj, fn, "q", {4}), t = arg(t_obj, fn, "t", {3});
  auto out = run_batch<2, 1>(fn, {"q", "t"}, {&q, &t}, {Shape{8}}, [](const In2& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    dq_to_array(dq_from_transform(qq, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return out[0];
}

py::typing::Tuple<Array, Array> transform_from_dq_py(ArrayLike dq_obj) {
  const char* fn = "transform_from_dq";
  Arg d = arg(dq_obj, fn, "dq", {8});
  auto out = run_batch<1, 2>(fn, {"dq"}, {&d}, {Shape{4}, Shape{3}}, [](const In1& in, const Out2& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    const DualQuat u = dq_normalize(dq);
    quat_to_wxyz(u.real, o[0]);
    vec3_to(dq_translation(u), o[1]);
    return kOk;
  });
  return py::make_tuple(out[0], out[1]);
}

Array dq_from_matrix_py(ArrayLike m_obj) {
  const char* fn = "dq_from_matrix";
  Arg m = arg(m_obj, fn, "M", {4, 4});
  auto out = run_batch<1, 1>(fn, {"M"}, {&m}, {Shape{8}}, [](const In1& in, const Out1& o) {
    const Result<DualQuat> d = dq_from_matrix(mat4_from_rowmajor(in[0]));
    if (!d.ok()) return Fail{0, matrix_words(d.code())};
    dq_to_array(*d, o[0]);
    return kOk;
  });
  return out[0];
}

Array matrix_from_dq_py(ArrayLike dq_obj) {
  const char* fn = "matrix_from_dq";
  Arg d = arg(dq_obj, fn, "dq", {8});
  auto out = run_batch<1, 1>(fn, {"dq"}, {&d}, {Shape{4, 4}}, [](const In1& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    mat4_to_rowmajor(matrix_from_dq(dq), o[0]);
    return kOk;
  });
  return out[0];
}

Array dq_mul_py(ArrayLike a_obj, ArrayLike b_obj) {
  const char* fn = "dq_mul";
  Arg a = arg(a_obj, fn, "a", {8}), b = arg(b_obj, fn, "b", {8});
  auto out = run_batch<2, 1>(fn, {"a", "b"}, {&a, &b}, {Shape{8}}, [](const In2& in, const Out1& o) {
    dq_to_array(dq_mul(dq_from_array(in[0]), dq_from_array(in[1])), o[0]);
    return kOk;
  });
  return out[0];
}

Array dq_conj_py(ArrayLike d_obj) {
  const char* fn = "dq_conj";
  Arg d = arg(d_obj, fn, "dq", {8});
  auto out = run_batch<1, 1>(fn, {"dq"}, {&d}, {Shape{8}}, [](const In1& in, const Out1& o) {
    dq_to_array(dq_conj(dq_from_array(in[0])), o[0]);
    return kOk;
  });
  return out[0];
}

Array dq_apply_py(ArrayLike d_obj, ArrayLike p_obj) {
  const char* fn = "dq_apply";
  Arg d = arg(d_obj, fn, "dq", {8}), p = arg(p_obj, fn, "points", {3});
  auto out = run_batch<2, 1>(fn, {"dq", "points"}, {&d, &p}, {Shape{3}}, [](const In2& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    vec3_to(dq_apply(dq, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return out[0];
}

Array dq_normalize_py(ArrayLike d_obj) {
  const char* fn = "dq_normalize";
  Arg d = arg(d_obj, fn, "dq", {8});
  auto out = run_batch<1, 1>(fn, {"dq"}, {&d}, {Shape{8}}, [](const In1& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    dq_to_array(dq_normalize(dq), o[0]);
    return kOk;
  });
  return out[0];
}

}  // namespace

void bind_dualquat(py::module_& m) {
  m.def("dq_from_transform", &dq_from_transform_py, py::arg("q"), py::arg("t"),
        R"doc(Unit dual quaternion of the rigid transform p -> R(q) p + t.

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]
    Normalized first.
t : (..., 3) array_like
    Translation; leading shapes broadcast with q's.

Returns
-------
dq : (..., 8) ndarray of float64, [rw, rx, ry, rz, dw, dx, dy, dz]
    dual = 1/2 (0, t) q.)doc");
  m.def("transform_from_dq", &transform_from_dq_py, py::arg("dq"),
        R"doc(Rotation and translation of a dual quaternion (dq_normalize'd first).

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    With the sign of the real part.
t : (..., 3) ndarray of float64)doc");
  m.def("dq_from_matrix", &dq_from_matrix_py, py::arg("M"),
        R"doc(Dual quaternion of a 4x4 rigid transform.

Its 3x3 block goes through quat_from_matrix's rules (scale and shear removed by
the nearest rotation; reflections and singular blocks raise).

Parameters
----------
M : (..., 4, 4) array_like, row-major
    Affine (last row [0, 0, 0, 1]), translation in the last column.

Returns
-------
dq : (..., 8) ndarray of float64, [rw, rx, ry, rz, dw, dx, dy, dz]
    Real w >= 0.)doc");
  m.def("matrix_from_dq", &matrix_from_dq_py, py::arg("dq"),
        R"doc(4x4 rigid transform of a dual quaternion (dq_normalize'd first).

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]

Returns
-------
M : (..., 4, 4) ndarray of float64, row-major
    Translation in the last column.)doc");
  m.def("dq_mul", &dq_mul_py, py::arg("a"), py::arg("b"),
        R"doc(Dual-quaternion product a * b (the transform b first, then a).

Parameters
----------
a, b : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    Leading shapes broadcast.

Returns
-------
ab : (..., 8) ndarray of float64
    Not normalized.)doc");
  m.def("dq_conj", &dq_conj_py, py::arg("dq"),
        R"doc(Quaternion conjugate of both parts, [r*, d*]: the inverse of a unit dq.

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]

Returns
-------
dq_conj : (..., 8) ndarray of float64)doc");
  m.def("dq_apply", &dq_apply_py, py::arg("dq"), py::arg("points"),
        R"doc(Transform points: p' = R p + t of dq_normalize(dq).

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
points : (..., 3) array_like
    Leading shapes broadcast with dq's (one dq for many points: dq of shape
    (8,) and points (N, 3)).

Returns
-------
points_moved : (..., 3) ndarray of float64)doc");
  m.def("dq_normalize", &dq_normalize_py, py::arg("dq"),
        R"doc(Unit dual quaternion: real part unit AND real . dual = 0.

real / |real|; dual / |real| minus its component along the real part (dividing
by the real norm alone leaves real . dual != 0, which is no rigid transform).

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    Real part non-zero.

Returns
-------
dq_unit : (..., 8) ndarray of float64)doc");
}

}  // namespace rotkit::bind
