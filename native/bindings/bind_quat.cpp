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

using namespace rotkit::math;

Array quat_mul_py(ArrayLike a_obj, ArrayLike b_obj) {
  const char* fn = "quat_mul";
  Arg a = arg(a_obj, fn, "a", {4}), b = arg(b_obj, fn, "b", {4});
  auto out = run_batch<2, 1>(fn, {"a", "b"}, {&a, &b}, {Shape{4}}, [](const In2& in, const Out1& o) {
    quat_to_wxyz(quat_mul(quat_from_wxyz(in[0]), quat_from_wxyz(in[1])), o[0]);
    return kOk;
  });
  return out[0];
}

Array quat_conj_py(ArrayLike q_obj) {
  const char* fn = "quat_conj";
  Arg q = arg(q_obj, fn, "q", {4});
  auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {Shape{4}}, [](const In1& in, const Out1& o) {
    quat_to_wxyz(quat_conj(quat_from_wxyz(in[0])), o[0]);
    return kOk;
  });
  return out[0];
}

Array quat_rotate_py(ArrayLike q_obj, ArrayLike v_obj) {
  const char* fn = "quat_rotate";
  Arg q = arg(q_obj, fn, "q", {4}), v = arg(v_obj, fn, "v", {3});
  auto out = run_batch<2, 1>(fn, {"q", "v"}, {&q, &v}, {Shape{3}}, [](const In2& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    vec3_to(quat_rotate(qq, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return out[0];
}

Array quat_from_matrix_py(ArrayLike m_obj) {
  const char* fn = "quat_from_matrix";
  Arg m = arg(m_obj, fn, "M", {-1, -1});
  const int n = static_cast<int>(m.core[0]);
  if (!((m.core[0] == 3 && m.core[1] == 3) || (m.core[0] == 4 && m.core[1] == 4)))
    throw py::value_error(std::string(fn) +
                          ": argument 'M' must have shape (..., 3, 3) or (..., 4, 4), got " +
                          shape_str(shape_of(m.array)));
  auto out = run_batch<1, 1>(fn, {"M"}, {&m}, {Shape{4}}, [n](const In1& in, const Out1& o) {
    mat3 M;
    if (n == 4) {
      const mat4 M4 = mat4_from_rowmajor(in[0]);
      const Status affine = check_affine(M4);
      if (!affine.ok()) return Fail{0, matrix_words(affine.code())};
      M = mat3(M4);
    } else {
      M = mat3_from_rowmajor(in[0]);
    }
    const Result<quat> q = quat_from_matrix_any(M);
    if (!q.ok()) return Fail{0, matrix_words(q.code())};
    quat_to_wxyz(*q, o[0]);
    return kOk;
  });
  return out[0];
}

Array matrix_from_quat_py(ArrayLike q_obj, int size) {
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
  return out[0];
}

Array quat_from_axis_angle_py(ArrayLike axis_obj, ArrayLike angle_obj) {
  const char* fn = "quat_from_axis_angle";
  Arg axis = arg(axis_obj, fn, "axis", {3}), angle = arg(angle_obj, fn, "angle", {});
  auto out = run_batch<2, 1>(fn, {"axis", "angle"}, {&axis, &angle}, {Shape{4}}, [](const In2& in, const Out1& o) {
    const vec3 a = vec3_from(in[0]);
    if (!vec_is_nonzero(a)) return Fail{0, kZeroAxis};
    quat_to_wxyz(quat_from_axis_angle(a, *in[1]), o[0]);
    return kOk;
  });
  return out[0];
}

py::typing::Tuple<Array, Real> axis_angle_from_quat_py(ArrayLike q_obj) {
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
  return py::make_tuple(out[0], result(out[1]));
}

Real quat_angle_py(ArrayLike a_obj, ArrayLike b_obj) {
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

Array quat_log_py(ArrayLike q_obj) {
  const char* fn = "quat_log";
  Arg q = arg(q_obj, fn, "q", {4});
  auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {Shape{4}}, [](const In1& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, "is a zero quaternion (norm 0), whose log is -inf"};
    quat_to_wxyz(quat_log(qq), o[0]);
    return kOk;
  });
  return out[0];
}

Array quat_exp_py(ArrayLike p_obj) {
  const char* fn = "quat_exp";
  Arg p = arg(p_obj, fn, "p", {4});
  auto out = run_batch<1, 1>(fn, {"p"}, {&p}, {Shape{4}}, [](const In1& in, const Out1& o) {
    if (in[0][0] > 709.0) return Fail{0, "has a real part above 709, whose exp overflows"};
    quat_to_wxyz(quat_exp(quat_from_wxyz(in[0])), o[0]);
    return kOk;
  });
  return out[0];
}

}  // namespace

void bind_quat(py::module_& m) {
  m.def("quat_mul", &quat_mul_py, py::arg("a"), py::arg("b"),
        R"doc(Hamilton product a * b (applies b first, then a).

Parameters
----------
a, b : (..., 4) array_like, [w, x, y, z]
    Quaternions; leading shapes broadcast.

Returns
-------
ab : (..., 4) ndarray of float64, [w, x, y, z]
    Not normalized (it is plain algebra).)doc");
  m.def("quat_conj", &quat_conj_py, py::arg("q"),
        R"doc(Conjugate [w, -x, -y, -z]: the inverse rotation of a unit quaternion.

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]

Returns
-------
q_conj : (..., 4) ndarray of float64, [w, x, y, z]
    Not normalized.)doc");
  m.def("quat_rotate", &quat_rotate_py, py::arg("q"), py::arg("v"),
        R"doc(Rotate vectors: v' = R(q) v (active rotation, column vectors).

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]
    Normalized first; a zero quaternion raises.
v : (..., 3) array_like
    Vectors; leading shapes broadcast with q's.

Returns
-------
v_rotated : (..., 3) ndarray of float64)doc");
  m.def("quat_from_matrix", &quat_from_matrix_py, py::arg("M"),
        R"doc(Quaternion of a rotation matrix, robust for every rotation (Shepperd's method).

Scale and slight non-orthogonality are removed: a matrix more than 1e-10 from
orthonormal (max |M^T M - I|) is replaced by its nearest rotation (the
orthonormal polar factor, which also strips uniform and non-uniform scale).

Parameters
----------
M : (..., 3, 3) or (..., 4, 4) array_like, row-major
    numpy / mathutils layout. A 4x4 must be affine (last row [0, 0, 0, 1]);
    its translation is ignored.

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit, w >= 0.

Raises
------
ValueError
    For a reflection (det < 0), a (nearly) singular matrix or a 4x4 that is
    not affine, naming the element.)doc");
  m.def("matrix_from_quat", &matrix_from_quat_py, py::arg("q"), py::arg("size") = 3,
        R"doc(Rotation matrix of q (normalized first; a zero quaternion raises).

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]
size : int
    3 or 4.

Returns
-------
R : (..., 3, 3) or (..., 4, 4) ndarray of float64, row-major
    Columns are the rotated basis axes; the 4x4 has zero translation.)doc");
  m.def("quat_from_axis_angle", &quat_from_axis_angle_py, py::arg("axis"), py::arg("angle"),
        R"doc(Rotation by angle (radians, right-hand rule) about axis.

Parameters
----------
axis : (..., 3) array_like
    Normalized first; zero length raises.
angle : (...) array_like
    Radians; leading shapes broadcast with axis's.

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit.)doc");
  m.def("axis_angle_from_quat", &axis_angle_from_quat_py, py::arg("q"),
        R"doc(Axis and angle of q (normalized first; the w >= 0 representative).

angle = 2 atan2(|v|, |w|) (no acos). The identity gives axis [1, 0, 0] and
angle 0 (like mathutils). Unlike mathutils the angle never exceeds pi.

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]

Returns
-------
axis : (..., 3) ndarray of float64
    Unit.
angle : (...) ndarray of float64 (a numpy float64 for a single q)
    In [0, pi].)doc");
  m.def("quat_angle", &quat_angle_py, py::arg("a"), py::arg("b"),
        R"doc(Angle of the rotation between a and b: the angle of a^-1 b, in [0, pi].

Computed from the chord between the unit quaternions (same hemisphere):
4 atan2(|a - b|, |a + b|), which keeps a small angle's relative precision; no
acos. q and -q give the same answer.

Parameters
----------
a, b : (..., 4) array_like, [w, x, y, z]
    Normalized first; leading shapes broadcast.

Returns
-------
angle : (...) ndarray of float64 (a numpy float64 for a single pair)
    Radians, in [0, pi].)doc");
  m.def("quat_log", &quat_log_py, py::arg("q"),
        R"doc(Quaternion logarithm: (ln|q|, atan2(|v|, w) v / |v|).

For a unit q the result is [0, (angle / 2) axis]. A negative real q gives
[ln|w|, pi, 0, 0]. quat_exp(quat_log(q)) == q to rounding.

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]
    Any non-zero quaternion (not normalized, not canonicalized:
    log(-q) != log(q)).

Returns
-------
log_q : (..., 4) ndarray of float64, [w, x, y, z])doc");
  m.def("quat_exp", &quat_exp_py, py::arg("p"),
        R"doc(Quaternion exponential: e^a (cos|u|, sin(|u|) u / |u|) for p = [a, u].

A pure quaternion [0, u] gives the unit rotation by 2|u| about u. Series near
|u| = 0.

Parameters
----------
p : (..., 4) array_like, [w, x, y, z]
    Real part at most 709 (beyond, exp overflows and raises).

Returns
-------
exp_p : (..., 4) ndarray of float64, [w, x, y, z])doc");
}

}  // namespace rotkit::bind
