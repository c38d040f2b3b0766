// Quaternion bindings: conversion and wiring only; the math is in native/src/math.
#include <string>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/matrix_convert.hpp"
#include "rotkit/math/quat.hpp"
#include "rotkit/math/quat_log.hpp"

namespace rotkit::bind {

namespace {

py::object quat_mul_py(py::handle a_obj, py::handle b_obj) {
  const char* fn = "quat_mul";
  Arg a = arg(a_obj, fn, "a", {4}), b = arg(b_obj, fn, "b", {4});
  auto out = run_batch<2, 1>(fn, {"a", "b"}, {&a, &b}, {Shape{4}}, [](const In2& in, const Out1& o) {
    quat_to_wxyz(quat_mul(quat_from_wxyz(in[0]), quat_from_wxyz(in[1])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object quat_conj_py(py::handle q_obj) {
  const char* fn = "quat_conj";
  Arg q = arg(q_obj, fn, "q", {4});
  auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {Shape{4}}, [](const In1& in, const Out1& o) {
    quat_to_wxyz(quat_conj(quat_from_wxyz(in[0])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object quat_rotate_py(py::handle q_obj, py::handle v_obj) {
  const char* fn = "quat_rotate";
  Arg q = arg(q_obj, fn, "q", {4}), v = arg(v_obj, fn, "v", {3});
  auto out = run_batch<2, 1>(fn, {"q", "v"}, {&q, &v}, {Shape{3}}, [](const In2& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    vec3_to(quat_rotate(qq, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object quat_from_matrix_py(py::handle m_obj) {
  const char* fn = "quat_from_matrix";
  Arg m = arg(m_obj, fn, "M", {-1, -1});
  const int n = static_cast<int>(m.core[0]);
  if (!((m.core[0] == 3 && m.core[1] == 3) || (m.core[0] == 4 && m.core[1] == 4)))
    throw py::value_error(std::string(fn) + ": argument 'M' must have shape (..., 3, 3) or (..., 4, 4), got " +
                          shape_str(Shape(m.array.shape(), m.array.shape() + m.array.ndim())));
  auto out = run_batch<1, 1>(fn, {"M"}, {&m}, {Shape{4}}, [n](const In1& in, const Out1& o) {
    mat3 M;
    if (n == 4) {
      const mat4 M4 = mat4_from_rowmajor(in[0]);
      if (check_affine(M4) != AffineIssue::ok) return Fail{0, "is not affine (last row must be [0, 0, 0, 1])"};
      M = mat3(M4);
    } else {
      M = mat3_from_rowmajor(in[0]);
    }
    quat q;
    switch (quat_from_matrix_any(M, &q)) {
      case MatrixIssue::singular: return Fail{0, "is singular (rank deficient), so it holds no rotation"};
      case MatrixIssue::reflection: return Fail{0, "has a negative determinant (a reflection), not a rotation"};
      case MatrixIssue::ok: break;
    }
    quat_to_wxyz(q, o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object matrix_from_quat_py(py::handle q_obj, int size) {
  const char* fn = "matrix_from_quat";
  if (size != 3 && size != 4)
    throw py::value_error(std::string(fn) + ": argument 'size' must be 3 or 4, got " + std::to_string(size));
  Arg q = arg(q_obj, fn, "q", {4});
  const py::ssize_t s = size;
  auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {Shape{s, s}}, [size](const In1& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    const mat3 R = matrix_from_quat(qq);
    if (size == 3)
      mat3_to_rowmajor(R, o[0]);
    else
      mat4_to_rowmajor(mat4(R), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object quat_from_axis_angle_py(py::handle axis_obj, py::handle angle_obj) {
  const char* fn = "quat_from_axis_angle";
  Arg axis = arg(axis_obj, fn, "axis", {3}), angle = arg(angle_obj, fn, "angle", {});
  auto out = run_batch<2, 1>(fn, {"axis", "angle"}, {&axis, &angle}, {Shape{4}}, [](const In2& in, const Out1& o) {
    const vec3 a = vec3_from(in[0]);
    if (!vec_is_nonzero(a)) return Fail{0, kZeroAxis};
    quat_to_wxyz(quat_from_axis_angle(a, *in[1]), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::tuple axis_angle_from_quat_py(py::handle q_obj) {
  const char* fn = "axis_angle_from_quat";
  Arg q = arg(q_obj, fn, "q", {4});
  auto out = run_batch<1, 2>(fn, {"q"}, {&q}, {Shape{3}, Shape{}}, [](const In1& in, const Out2& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    vec3 axis;
    axis_angle_from_quat(qq, &axis, o[1]);
    vec3_to(axis, o[0]);
    return kOk;
  });
  return py::make_tuple(result(out[0]), result(out[1]));
}

py::object quat_angle_py(py::handle a_obj, py::handle b_obj) {
  const char* fn = "quat_angle";
  Arg a = arg(a_obj, fn, "a", {4}), b = arg(b_obj, fn, "b", {4});
  auto out = run_batch<2, 1>(fn, {"a", "b"}, {&a, &b}, {Shape{}}, [](const In2& in, const Out1& o) {
    const quat qa = quat_from_wxyz(in[0]), qb = quat_from_wxyz(in[1]);
    if (!quat_is_nonzero(qa)) return Fail{0, kZeroQuat};
    if (!quat_is_nonzero(qb)) return Fail{1, kZeroQuat};
    *o[0] = quat_angle(qa, qb);
    return kOk;
  });
  return result(out[0]);
}

py::object quat_log_py(py::handle q_obj) {
  const char* fn = "quat_log";
  Arg q = arg(q_obj, fn, "q", {4});
  auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {Shape{4}}, [](const In1& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, "is a zero quaternion (norm 0), whose log is -inf"};
    quat_to_wxyz(quat_log(qq), o[0]);
    return kOk;
  });
  return result(out[0]);
}

py::object quat_exp_py(py::handle p_obj) {
  const char* fn = "quat_exp";
  Arg p = arg(p_obj, fn, "p", {4});
  auto out = run_batch<1, 1>(fn, {"p"}, {&p}, {Shape{4}}, [](const In1& in, const Out1& o) {
    if (in[0][0] > 709.0) return Fail{0, "has a real part above 709, whose exp overflows"};
    quat_to_wxyz(quat_exp(quat_from_wxyz(in[0])), o[0]);
    return kOk;
  });
  return result(out[0]);
}

}  // namespace

void bind_quat(py::module_& m) {
  m.def("quat_mul", &quat_mul_py, py::arg("a"), py::arg("b"),
        R"doc(Hamilton product a * b (applies b first, then a).

a, b: (..., 4) quaternions [w, x, y, z]; leading shapes broadcast.
Returns (..., 4) float64. Not normalized (it is plain algebra).)doc");
  m.def("quat_conj", &quat_conj_py, py::arg("q"),
        R"doc(Conjugate [w, -x, -y, -z]: the inverse rotation of a unit quaternion.

q: (..., 4) [w, x, y, z]. Returns (..., 4) float64. Not normalized.)doc");
  m.def("quat_rotate", &quat_rotate_py, py::arg("q"), py::arg("v"),
        R"doc(Rotate vectors: v' = R(q) v (active rotation, column vectors).

q: (..., 4) [w, x, y, z], normalized first (a zero quaternion raises);
v: (..., 3). Leading shapes broadcast. Returns (..., 3) float64.)doc");
  m.def("quat_from_matrix", &quat_from_matrix_py, py::arg("M"),
        R"doc(Quaternion of a rotation matrix, robust for every rotation (Shepperd's method).

M: (..., 3, 3) or (..., 4, 4) row-major (numpy / mathutils layout). A 4x4 must be
affine (last row [0, 0, 0, 1]); its translation is ignored. Scale and slight
non-orthogonality are removed: a matrix more than 1e-10 from orthonormal
(max |M^T M - I|) is replaced by its nearest rotation (the orthonormal polar
factor, which also strips uniform and non-uniform scale). Raises ValueError for
a reflection (det < 0) or a (nearly) singular matrix. Returns (..., 4) float64
[w, x, y, z], unit, w >= 0.)doc");
  m.def("matrix_from_quat", &matrix_from_quat_py, py::arg("q"), py::arg("size") = 3,
        R"doc(Rotation matrix of q (normalized first; a zero quaternion raises).

q: (..., 4) [w, x, y, z]; size: 3 or 4. Returns (..., 3, 3) or (..., 4, 4) float64,
row-major; the 4x4 has zero translation. Columns are the rotated basis axes.)doc");
  m.def("quat_from_axis_angle", &quat_from_axis_angle_py, py::arg("axis"), py::arg("angle"),
        R"doc(Rotation by angle (radians, right-hand rule) about axis.

axis: (..., 3), normalized first (zero length raises); angle: (...) radians.
Leading shapes broadcast. Returns (..., 4) float64 [w, x, y, z], unit.)doc");
  m.def("axis_angle_from_quat", &axis_angle_from_quat_py, py::arg("q"),
        R"doc(Axis and angle of q (normalized first; the w >= 0 representative).

q: (..., 4) [w, x, y, z]. Returns (axis (..., 3) unit, angle (...) in [0, pi]),
float64; angle = 2 atan2(|v|, |w|) (no acos). The identity gives axis [1, 0, 0]
and angle 0 (like mathutils). Unlike mathutils the angle never exceeds pi.)doc");
  m.def("quat_angle", &quat_angle_py, py::arg("a"), py::arg("b"),
        R"doc(Angle of the rotation between a and b: the angle of a^-1 b, in [0, pi].

a, b: (..., 4) [w, x, y, z], normalized first; q and -q give the same answer.
Computed from the chord between the unit quaternions (same hemisphere):
4 atan2(|a - b|, |a + b|), which keeps a small angle's relative precision; no acos.
Returns (...) float64.)doc");
  m.def("quat_log", &quat_log_py, py::arg("q"),
        R"doc(Quaternion logarithm: (ln|q|, atan2(|v|, w) v / |v|).

q: (..., 4) [w, x, y, z], any non-zero quaternion (not normalized, not
canonicalized: log(-q) != log(q)). For a unit q the result is
[0, (angle / 2) axis]. A negative real q gives [ln|w|, pi, 0, 0].
Returns (..., 4) float64; quat_exp(quat_log(q)) == q to rounding.)doc");
  m.def("quat_exp", &quat_exp_py, py::arg("p"),
        R"doc(Quaternion exponential: e^a (cos|u|, sin(|u|) u / |u|) for p = [a, u].

p: (..., 4) [w, x, y, z] (a pure quaternion [0, u] gives the unit rotation by
2|u| about u). Series near |u| = 0. Returns (..., 4) float64.)doc");
}

}  // namespace rotkit::bind
