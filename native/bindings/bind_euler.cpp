// Euler-angle bindings: conversion and wiring only.
#include <string>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/euler.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

Array quat_from_euler_py(ArrayLike angles_obj, const std::string& order_name) {
  const char* fn = "quat_from_euler";
  const EulerOrder order = take_order(fn, order_name);
  Arg e = arg(angles_obj, fn, "angles", {3});
  auto out = run_batch<1, 1>(fn, {"angles"}, {&e}, {Shape{4}}, [order](const In1& in, const Out1& o) {
    quat_to_wxyz(quat_from_euler(vec3_from(in[0]), order), o[0]);
    return kOk;
  });
  return out[0];
}

Array euler_from_quat_py(ArrayLike q_obj, const std::string& order_name, OptionalArrayLike compatible_obj) {
  const char* fn = "euler_from_quat";
  const EulerOrder order = take_order(fn, order_name);
  Arg q = arg(q_obj, fn, "q", {4});
  if (compatible_obj.is_none()) {
    auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {Shape{3}}, [order](const In1& in, const Out1& o) {
      const quat qq = quat_from_wxyz(in[0]);
      if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
      vec3_to(euler_from_quat(qq, order), o[0]);
      return kOk;
    });
    return out[0];
  }
  Arg c = arg(compatible_obj, fn, "compatible", {3});
  auto out = run_batch<2, 1>(fn, {"q", "compatible"}, {&q, &c}, {Shape{3}}, [order](const In2& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    vec3_to(euler_from_quat_compatible(qq, order, vec3_from(in[1])), o[0]);
    return kOk;
  });
  return out[0];
}

}  // namespace

void bind_euler(py::module_& m) {
  m.def("quat_from_euler", &quat_from_euler_py, py::arg("angles"), py::arg("order") = "XYZ",
        R"doc(Quaternion of Euler angles, with exactly Blender's rotation orders.

Matches mathutils.Euler(angles, order).to_quaternion() up to sign.

Parameters
----------
angles : (..., 3) array_like, [x, y, z]
    Radians: the angle about each axis, like mathutils.Euler, whatever the
    order.
order : str
    'XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY' or 'ZYX', the axis applied first
    leftmost: 'XYZ' is R = Rz(z) Ry(y) Rx(x). Lower case names the same
    order ('zxy' is 'ZXY'; SciPy's lower-case, extrinsic 'zxy' is this
    rotation too); mixed case is refused.

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit.)doc");
  m.def("euler_from_quat", &euler_from_quat_py, py::arg("q"), py::arg("order") = "XYZ",
        py::arg("compatible") = py::none(),
        R"doc(Euler angles [x, y, z] of q for a Blender rotation order.

Like mathutils Quaternion.to_euler(order[, compatible]): without `compatible`,
the solution with the smallest sum of |angles|; with it, each of the two
solutions is wrapped by whole turns toward `compatible` and the closer one is
returned (keeps F-curves free of 360-degree jumps).

Parameters
----------
q : (..., 4) array_like, [w, x, y, z]
    Normalized first.
order : str
    As in quat_from_euler.
compatible : (..., 3) array_like, [x, y, z], optional
    Previous Euler angles, radians; leading shapes broadcast with q's.

Returns
-------
angles : (..., 3) ndarray of float64, [x, y, z]
    Radians.)doc");
}

}  // namespace rotkit::bind
