// Spin bindings: conversion and wiring only; the integration is in
// native/src/physics/spin.cpp.
#include <climits>
#include <cmath>
#include <string>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/physics/spin.hpp"

namespace rotkit::bind {

namespace {

using physics::InertiaProblem;
using physics::Principal;
using physics::SpinMethod;

const char* inertia_words(InertiaProblem p) {
  switch (p) {
    case InertiaProblem::non_positive: return "has a principal moment <= 0, which no rigid body has";
    case InertiaProblem::triangle:
      return "violates the triangle inequality (a principal moment exceeds the sum of the other two), "
             "which no rigid body does";
    case InertiaProblem::not_symmetric: return "is not a symmetric tensor";
    case InertiaProblem::none: break;
  }
  return "is not a rigid body's inertia";
}

SpinMethod take_method(const char* fn, const std::string& name) {
  if (name == "euler") return SpinMethod::euler;
  if (name == "rk4") return SpinMethod::rk4;
  if (name == "implicit") return SpinMethod::implicit;
  if (name == "exact") return SpinMethod::exact;
  throw py::value_error(std::string(fn) +
                        ": argument 'method' must be 'euler', 'rk4', 'implicit' or 'exact', got '" + name +
                        "'");
}

// Inertia: (..., 3, 3) body-frame tensors when the last two dimensions are 3 x 3, else (..., 3) moments.
Arg take_inertia(py::handle obj, const char* fn, bool* tensor) {
  py::array probe = obj.is_none() ? py::array() : py::array::ensure(obj);
  const py::ssize_t nd = probe ? probe.ndim() : 0;
  *tensor = nd >= 2 && probe.shape(nd - 1) == 3 && probe.shape(nd - 2) == 3;
  return arg(obj, fn, "inertia", *tensor ? Shape{3, 3} : Shape{3});
}

// The principal frame of one element of inertia, or the reason it has none.
InertiaProblem principal_of(const double* p, bool tensor, Principal* out) {
  return tensor ? physics::principal_from_tensor(mat3_from_rowmajor(p), out)
                : physics::principal_from_moments(vec3_from(p), out);
}

std::tuple<Array, Array> spin_integrate_py(ArrayLike inertia_obj, ArrayLike q0_obj, ArrayLike omega0_obj, double dt,
                            long long steps, const std::string& method_name) {
  const char* fn = "spin_integrate";
  const SpinMethod method = take_method(fn, method_name);
  if (steps < 1 || steps >= INT_MAX)
    throw py::value_error(std::string(fn) +
                          ": argument 'steps' must be at least 1 (and below 2**31 - 1), got " +
                          std::to_string(steps));
  if (!std::isfinite(dt))
    throw py::value_error(std::string(fn) + ": argument 'dt' must be finite, got " +
                          std::string(py::repr(py::float_(dt))));
  bool tensor = false;
  Arg inertia = take_inertia(inertia_obj, fn, &tensor);
  Arg q0 = arg(q0_obj, fn, "q0", {4}), omega0 = arg(omega0_obj, fn, "omega0", {3});
  const int n = static_cast<int>(steps);
  const py::ssize_t rows = static_cast<py::ssize_t>(steps) + 1;
  auto out = run_batch<3, 2>(fn, {"inertia", "q0", "omega0"}, {&inertia, &q0, &omega0},
                             {Shape{rows, 4}, Shape{rows, 3}}, [&](const In3& in, const Out2& o) {
                               Principal body;
                               const InertiaProblem p = principal_of(in[0], tensor, &body);
                               if (p != InertiaProblem::none) return Fail{0, inertia_words(p)};
                               const quat q = quat_from_wxyz(in[1]);
                               if (!math::quat_is_nonzero(q)) return Fail{1, kZeroQuat};
                               physics::spin_integrate(body, q, vec3_from(in[2]), dt, n, method, o[0], o[1]);
                               return kOk;
                             });
  return {out[0], out[1]};
}

// spin_energy (NO = 1, core ()) and spin_momentum (core (3,)) share the checks.
template <bool Momentum>
Real spin_quantity_py(ArrayLike inertia_obj, ArrayLike q_obj, ArrayLike omega_obj) {
  const char* fn = Momentum ? "spin_momentum" : "spin_energy";
  bool tensor = false;
  Arg inertia = take_inertia(inertia_obj, fn, &tensor);
  Arg q = arg(q_obj, fn, "q", {4}), omega = arg(omega_obj, fn, "omega", {3});
  auto out = run_batch<3, 1>(fn, {"inertia", "q", "omega"}, {&inertia, &q, &omega},
                             {Momentum ? Shape{3} : Shape{}}, [&](const In3& in, const Out1& o) {
                               Principal body;
                               const InertiaProblem p = principal_of(in[0], tensor, &body);
                               if (p != InertiaProblem::none) return Fail{0, inertia_words(p)};
                               const quat qq = quat_from_wxyz(in[1]);
                               if (!math::quat_is_nonzero(qq)) return Fail{1, kZeroQuat};
                               if constexpr (Momentum)
                                 vec3_to(physics::spin_momentum(body, qq, vec3_from(in[2])), o[0]);
                               else
                                 o[0][0] = physics::spin_energy(body, qq, vec3_from(in[2]));
                               return kOk;
                             });
  return result(out[0]);
}

}  // namespace

void bind_spin(py::module_& m) {
  m.def("spin_integrate", &spin_integrate_py, py::arg("inertia"), py::arg("q0"), py::arg("omega0"),
        py::arg("dt"), py::arg("steps"), py::arg("method") = "rk4",
        R"doc(Spin of free rigid bodies (no torque) from their inertia, over `steps` steps of `dt`.

Conventions: q is the body-to-world rotation [w, x, y, z] (v_world = R(q) v_body);
omega is the WORLD-frame angular velocity in rad/s (dq/dt = 1/2 (0, omega) q); the
inertia is about the center of mass in body coordinates. Angular momentum
L = R J R^T omega is conserved, and so is the kinetic energy 1/2 omega . L.

Parameters
----------
inertia : (..., 3) or (..., 3, 3) array_like
    Principal moments along the body axes (kg m^2, > 0, obeying the triangle
    inequality), or the symmetric body-frame inertia tensor (diagonalized here).
    An array whose last two dimensions are 3 x 3 is read as tensors.
q0 : (..., 4) array_like
    Initial body-to-world orientations [w, x, y, z], nonzero (normalized here).
omega0 : (..., 3) array_like
    Initial world-frame angular velocities (rad/s).
dt : float
    Time step (s), finite.
steps : int
    Number of steps, >= 1.
method : {'rk4', 'euler', 'implicit', 'exact'}
    'euler': the talk's forward Euler, q += dt/2 (0, omega(q)) q with omega(q) =
    R I^-1 R^T L and L held fixed (|L| kept; the energy rises and the spin drifts
    toward the axis of least moment). 'rk4': classical Runge-Kutta on the same
    equation (energy drift O(dt^4)). 'implicit': a gyroscopic-implicit step as
    physics engines use (Bullet's: one Newton step on the body-frame Euler
    equation, then q <- exp(dt omega / 2) q; stable, loses energy). 'exact': the
    closed-form torque-free solution (Jacobi elliptic functions, Carlson's RJ),
    accurate to rounding for any dt.

Returns
-------
q : ndarray, shape (..., steps + 1, 4)
    Orientations at t = 0, dt, ..., steps dt (row 0 is q0 / |q0|); consecutive
    rows on one hemisphere (dot >= 0).
omega : ndarray, shape (..., steps + 1, 3)
    World-frame angular velocities at the same times.

Raises
------
ValueError
    Naming the argument: non-positive or triangle-violating moments, a
    non-symmetric tensor, NaN or inf anywhere, a zero quaternion, steps < 1, a
    non-finite dt, an unknown method, a wrong shape or leading shapes that do not
    broadcast.)doc");

  m.def("spin_energy", &spin_quantity_py<false>, py::arg("inertia"), py::arg("q"), py::arg("omega"),
        R"doc(Kinetic energy of rotation, 1/2 omega . (R J R^T omega), in joules.

Parameters
----------
inertia : (..., 3) or (..., 3, 3) array_like
    Principal moments along the body axes, or the body-frame tensor (as in spin_integrate).
q : (..., 4) array_like
    Body-to-world orientations [w, x, y, z], nonzero.
omega : (..., 3) array_like
    World-frame angular velocities (rad/s).

Returns
-------
energy : ndarray, shape (...)
    Broadcast over the leading shapes (a float for single inputs).)doc");

  m.def("spin_momentum", &spin_quantity_py<true>, py::arg("inertia"), py::arg("q"), py::arg("omega"),
        R"doc(World-frame angular momentum L = R J R^T omega (kg m^2 / s).

Parameters
----------
inertia : (..., 3) or (..., 3, 3) array_like
    Principal moments along the body axes, or the body-frame tensor (as in spin_integrate).
q : (..., 4) array_like
    Body-to-world orientations [w, x, y, z], nonzero.
omega : (..., 3) array_like
    World-frame angular velocities (rad/s).

Returns
-------
L : ndarray, shape (..., 3)
    Broadcast over the leading shapes.)doc");
}

}  // namespace rotkit::bind
