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

py::object dq_from_transform_py(py::handle q_obj, py::handle t_obj) {
  const char* fn = "dq_from_transform";
  Arg q = arg(q_obj, fn, "q", {4}), t = arg(t_obj, fn, "t", {3});
  auto out = run_batch<2, 1>(fn, {"q", "t"}, {&q, &t}, {Shape{8}}, [](const In2& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    dq_to_array(dq_from_transform(qq, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::tuple transform_from_dq_py(py::handle dq_obj) {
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
  return py::make_tuple(result(out[0]), result(out[1]));
}

py::object dq_from_matrix_py(py::handle m_obj) {
  const char* fn = "dq_from_matrix";
  Arg m = arg(m_obj, fn, "M", {4, 4});
  auto out = run_batch<1, 1>(fn, {"M"}, {&m}, {Shape{8}}, [](const In1& in, const Out1& o) {
    DualQuat d;
    switch (dq_from_matrix(mat4_from_rowmajor(in[0]), &d)) {
      case AffineIssue::not_affine: return Fail{0, "is not affine (last row must be [0, 0, 0, 1])"};
      case AffineIssue::singular: return Fail{0, "is singular (rank deficient), so it holds no rotation"};
      case AffineIssue::reflection: return Fail{0, "has a negative determinant (a reflection), not a rotation"};
      case AffineIssue::ok: break;
    }
    dq_to_array(d, o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object matrix_from_dq_py(py::handle dq_obj) {
  const char* fn = "matrix_from_dq";
  Arg d = arg(dq_obj, fn, "dq", {8});
  auto out = run_batch<1, 1>(fn, {"dq"}, {&d}, {Shape{4, 4}}, [](const In1& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    mat4_to_rowmajor(matrix_from_dq(dq), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object dq_mul_py(py::handle a_obj, py::handle b_obj) {
  const char* fn = "dq_mul";
  Arg a = arg(a_obj, fn, "a", {8}), b = arg(b_obj, fn, "b", {8});
  auto out = run_batch<2, 1>(fn, {"a", "b"}, {&a, &b}, {Shape{8}}, [](const In2& in, const Out1& o) {
    dq_to_array(dq_mul(dq_from_array(in[0]), dq_from_array(in[1])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object dq_conj_py(py::handle d_obj) {
  const char* fn = "dq_conj";
  Arg d = arg(d_obj, fn, "dq", {8});
  auto out = run_batch<1, 1>(fn, {"dq"}, {&d}, {Shape{8}}, [](const In1& in, const Out1& o) {
    dq_to_array(dq_conj(dq_from_array(in[0])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object dq_apply_py(py::handle d_obj, py::handle p_obj) {
  const char* fn = "dq_apply";
  Arg d = arg(d_obj, fn, "dq", {8}), p = arg(p_obj, fn, "points", {3});
  auto out = run_batch<2, 1>(fn, {"dq", "points"}, {&d, &p}, {Shape{3}}, [](const In2& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    vec3_to(dq_apply(dq, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object dq_normalize_py(py::handle d_obj) {
  const char* fn = "dq_normalize";
  Arg d = arg(d_obj, fn, "dq", {8});
  auto out = run_batch<1, 1>(fn, {"dq"}, {&d}, {Shape{8}}, [](const In1& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    dq_to_array(dq_normalize(dq), o[0]);
    return kOk;
  });
  return result(out[0]);
}

}  // namespace

void bind_dualquat(py::module_& m) {
  m.def("dq_from_transform", &dq_from_transform_py, py::arg("q"), py::arg("t"),
        R"doc(Unit dual quaternion of the rigid transform p -> R(q) p + t.

q: (..., 4) [w, x, y, z], normalized first; t: (..., 3); shapes broadcast.
Returns (..., 8) float64 [rw, rx, ry, rz, dw, dx, dy, dz], dual = 1/2 (0, t) q.)doc");
  m.def("transform_from_dq", &transform_from_dq_py, py::arg("dq"),
        R"doc(Rotation and translation of a dual quaternion (dq_normalize'd first).

dq: (..., 8) [rw, rx, ry, rz, dw, dx, dy, dz]. Returns (q (..., 4) [w, x, y, z]
with the sign of the real part, t (..., 3)), float64.)doc");
  m.def("dq_from_matrix", &dq_from_matrix_py, py::arg("M"),
        R"doc(Dual quaternion of a 4x4 rigid transform.

M: (..., 4, 4) row-major, affine (last row [0, 0, 0, 1]), translation in the
last column. Its 3x3 block goes through quat_from_matrix's rules (scale and
shear removed by the nearest rotation; reflections and singular blocks raise).
Returns (..., 8) float64, real w >= 0.)doc");
  m.def("matrix_from_dq", &matrix_from_dq_py, py::arg("dq"),
        R"doc(4x4 rigid transform of a dual quaternion (dq_normalize'd first).

dq: (..., 8). Returns (..., 4, 4) float64, row-major, translation in the last column.)doc");
  m.def("dq_mul", &dq_mul_py, py::arg("a"), py::arg("b"),
        R"doc(Dual-quaternion product a * b (the transform b first, then a).

a, b: (..., 8); shapes broadcast. Returns (..., 8) float64; not normalized.)doc");
  m.def("dq_conj", &dq_conj_py, py::arg("dq"),
        R"doc(Quaternion conjugate of both parts, [r*, d*]: the inverse of a unit dq.

dq: (..., 8). Returns (..., 8) float64.)doc");
  m.def("dq_apply", &dq_apply_py, py::arg("dq"), py::arg("points"),
        R"doc(Transform points: p' = R p + t of dq_normalize(dq).

dq: (..., 8); points: (..., 3); shapes broadcast (one dq for many points:
dq of shape (8,) and points (N, 3)). Returns (..., 3) float64.)doc");
  m.def("dq_normalize", &dq_normalize_py, py::arg("dq"),
        R"doc(Unit dual quaternion: real part unit AND real . dual = 0.

dq: (..., 8), real part non-zero. real / |real|; dual / |real| minus its
component along the real part (dividing by the real norm alone leaves
real . dual != 0, which is no rigid transform). Returns (..., 8) float64.)doc");
}

}  // namespace rotkit::bind
