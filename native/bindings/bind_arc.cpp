// Shortest-arc and swing-twist bindings: conversion and wiring only.
#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/shortest_arc.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

Array quat_between_py(ArrayLike v0_obj, ArrayLike v1_obj) {
  const char* fn = "quat_between";
  Arg v0 = arg(v0_obj, fn, "v0", {3}), v1 = arg(v1_obj, fn, "v1", {3});
  auto out = run_batch<2, 1>(fn, {"v0", "v1"}, {&v0, &v1}, {Shape{4}}, [](const In2& in, const Out1& o) {
    const vec3 a = vec3_from(in[0]), b = vec3_from(in[1]);
    if (!vec_is_nonzero(a)) return Fail{0, kZeroAxis};
    if (!vec_is_nonzero(b)) return Fail{1, kZeroAxis};
    quat_to_wxyz(quat_between(a, b), o[0]);
    return kOk;
  });
  return out[0];
}

py::typing::Tuple<Array, Array> swing_twist_py(ArrayLike q_obj, ArrayLike axis_obj) {
  const char* fn = "swing_twist";
  Arg q = arg(q_obj, fn, "q", {4}), axis = arg(axis_obj, fn, "axis", {3});
  auto out = run_batch<2, 2>(fn, {"q", "axis"}, {&q, &axis}, {Shape{4}, Shape{4}}, [](const In2& in, const Out2& o) {
    const quat qq = quat_from_wxyz(in[0]);
    const vec3 a = vec3_from(in[1]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    if (!vec_is_nonzero(a)) return Fail{1, kZeroAxis};
    quat swing, twist;
    swing_twist(qq, a, &swing, &twist);
    quat_to_wxyz(swing, o[0]);
    quat_to_wxyz(twist, o[1]);
    return kOk;
  });
  return py::make_tuple(out[0], out[1]);
}

}  // namespace

void bind_arc(py::module_& m) {
  m.def("quat_between", &quat_between_py, py::arg("v0"), py::arg("v1"),
        R"doc(Shortest-arc rotation taking direction v0 to direction v1.

Angle from atan2(|u0 x u1|, u0 . u1); near antiparallel the axis is the cross
product made exactly perpendicular to v0; exactly antiparallel gives a half
turn about v0 x e, e the basis axis least aligned with v0.

Parameters
----------
v0, v1 : (..., 3) array_like
    Any non-zero length (normalized first; zero raises); leading shapes
    broadcast.

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit, with R v0/|v0| = v1/|v1| to rounding.)doc");
  m.def("swing_twist", &swing_twist_py, py::arg("q"), py::arg("axis"),
        R"doc(Split q into swing * twist, twist a rotation about axis (applied first).

twist = normalize([w, (v . a) a]) keeps the sign of q; swing turns about an
axis perpendicular to `axis`. If q is a half turn about an axis perpendicular
to `axis`, twist is the identity.

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]
    Normalized first.
axis : (..., 3) array_like
    Normalized first; leading shapes broadcast with q's.

Returns
-------
swing : (..., 4) ndarray of float64, [w, x, y, z]
twist : (..., 4) ndarray of float64, [w, x, y, z]
    q/|q| = swing * twist.)doc");
}

}  // namespace rotkit::bind
