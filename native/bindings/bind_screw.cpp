// Screw-motion bindings (screw parameters, powers, ScLERP, DLB): conversion and wiring only.
#include <string>
#include <vector>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/dq_blend.hpp"
#include "rotkit/math/sclerp.hpp"
#include "rotkit/math/screw.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

py::typing::Tuple<Array, Array, Real, Real> screw_from_dq_py(ArrayLike d_obj) {
  const char* fn = "screw_from_dq";
  Arg d = arg(d_obj, fn, "dq", {8});
  auto out = run_batch<1, 4>(fn, {"dq"}, {&d}, {Shape{3}, Shape{3}, Shape{}, Shape{}},
                             [](const In1& in, const Out4& o) {
                               const DualQuat dq = dq_from_array(in[0]);
                               if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
                               const Screw s = screw_from_dq(dq);
                               vec3_to(s.axis, o[0]);
                               vec3_to(s.point, o[1]);
                               *o[2] = s.angle;
                               *o[3] = s.displacement;
                               return kOk;
                             });
  return py::make_tuple(out[0], out[1], result(out[2]), result(out[3]));
}

Array dq_from_screw_py(ArrayLike axis_obj, ArrayLike point_obj, ArrayLike angle_obj, ArrayLike disp_obj) {
  const char* fn = "dq_from_screw";
  Arg axis = arg(axis_obj, fn, "axis", {3}), point = arg(point_obj, fn, "point", {3});
  Arg angle = arg(angle_obj, fn, "angle", {}), disp = arg(disp_obj, fn, "displacement", {});
  auto out = run_batch<4, 1>(fn, {"axis", "point", "angle", "displacement"}, {&axis, &point, &angle, &disp},
                             {Shape{8}}, [](const In4& in, const Out1& o) {
                               Screw s;
                               s.axis = vec3_from(in[0]);
                               if (!vec_is_nonzero(s.axis)) return Fail{0, kZeroAxis};
                               s.point = vec3_from(in[1]);
                               s.angle = *in[2];
                               s.displacement = *in[3];
                               dq_to_array(dq_from_screw(s), o[0]);
                               return kOk;
                             });
  return out[0];
}

Array dq_pow_py(ArrayLike d_obj, ArrayLike t_obj) {
  const char* fn = "dq_pow";
  Arg d = arg(d_obj, fn, "dq", {8}), t = arg(t_obj, fn, "t", {});
  auto out = run_batch<2, 1>(fn, {"dq", "t"}, {&d, &t}, {Shape{8}}, [](const In2& in, const Out1& o) {
    const DualQuat dq = dq_from_array(in[0]);
    if (!quat_is_nonzero(dq.real)) return Fail{0, kZeroReal};
    dq_to_array(dq_pow(dq, *in[1]), o[0]);
    return kOk;
  });
  return out[0];
}

Array dq_sclerp_py(ArrayLike a_obj, ArrayLike b_obj, ArrayLike t_obj) {
  const char* fn = "dq_sclerp";
  Arg a = arg(a_obj, fn, "a", {8}), b = arg(b_obj, fn, "b", {8}), t = arg(t_obj, fn, "t", {});
  auto out = run_batch<3, 1>(fn, {"a", "b", "t"}, {&a, &b, &t}, {Shape{8}}, [](const In3& in, const Out1& o) {
    const DualQuat da = dq_from_array(in[0]), db = dq_from_array(in[1]);
    if (!quat_is_nonzero(da.real)) return Fail{0, kZeroReal};
    if (!quat_is_nonzero(db.real)) return Fail{1, kZeroReal};
    dq_to_array(dq_sclerp(da, db, *in[2]), o[0]);
    return kOk;
  });
  return out[0];
}

Array dq_blend_py(ArrayLike d_obj, ArrayLike w_obj) {
  const char* fn = "dq_blend";
  Arg d = arg(d_obj, fn, "dqs", {-1, 8}), w = arg(w_obj, fn, "weights", {-1});
  const py::ssize_t k = d.core[0];
  if (k == 0) throw py::value_error(std::string(fn) + ": argument 'dqs' is empty (no dual quaternion to blend)");
  if (w.core[0] != k)
    throw py::value_error(std::string(fn) + ": argument 'weights' must have " + std::to_string(k) +
                          " entries in its last axis to match 'dqs', got " + std::to_string(w.core[0]));
  const std::size_t n = static_cast<std::size_t>(k);
  auto out = run_batch<2, 1>(fn, {"dqs", "weights"}, {&d, &w}, {Shape{8}}, [n](const In2& in, const Out1& o) {
    // Scratch per thread (run_batch may use two); kept between elements only when small.
    thread_local std::vector<DualQuat> kept;
    std::vector<DualQuat> big;
    std::vector<DualQuat>& buf = n <= 4096 ? kept : big;
    buf.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      buf[i] = dq_from_array(in[0] + 8 * i);
      if (!quat_is_nonzero(buf[i].real)) return Fail{0, kZeroReal};
    }
    const Result<DualQuat> r = dq_blend(buf.data(), in[1], n);
    if (!r.ok()) return Fail{1, "blend to a zero real part (weights cancel), which is no rigid transform"};
    dq_to_array(*r, o[0]);
    return kOk;
  });
  return out[0];
}

}  // namespace

void bind_screw(py::module_& m) {
  m.def("screw_from_dq", &screw_from_dq_py, py::arg("dq"),
        R"doc(Screw parameters of a rigid transform: rotate by angle about a line, slide along it.

Computed from atan2(|v|, w) and the translation split along / across the axis
(no division by sin or tan of a tiny angle). A pure translation (sin(angle/2)
<= 1e-12) gives angle 0, point 0, axis t/|t| ([0, 0, 1] for the identity) and
displacement |t|.

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    dq_normalize'd first and taken with real w >= 0.

Returns
-------
axis : (..., 3) ndarray of float64
    Unit direction.
point : (..., 3) ndarray of float64
    The point of the axis nearest the origin.
angle : (...) ndarray of float64 (a numpy float64 for a single dq)
    Radians, in [0, pi].
displacement : (...) ndarray of float64 (a numpy float64 for a single dq)
    Along axis.)doc");
  m.def("dq_from_screw", &dq_from_screw_py, py::arg("axis"), py::arg("point"), py::arg("angle"),
        py::arg("displacement"),
        R"doc(Unit dual quaternion of a screw motion (inverse of screw_from_dq).

Parameters
----------
axis : (..., 3) array_like
    Direction (normalized; zero raises).
point : (..., 3) array_like
    Any point on the axis.
angle : (...) array_like
    Radians.
displacement : (...) array_like
    Along axis. All four leading shapes broadcast.

Returns
-------
dq : (..., 8) ndarray of float64, [rw, rx, ry, rz, dw, dx, dy, dz])doc");
  m.def("dq_pow", &dq_pow_py, py::arg("dq"), py::arg("t"),
        R"doc(Power dq^t of a rigid transform: the same screw with angle and displacement times t.

Closed form without the axis point, smooth as the angle goes to 0 (pure
translation) and to pi.

Parameters
----------
dq : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    dq_normalize'd and taken with real w >= 0 (the short way round).
t : (...) array_like
    Exponents; shapes broadcast as in dq_sclerp.

Returns
-------
dq_t : (..., 8) ndarray of float64
    Unit.)doc");
  m.def("dq_sclerp", &dq_sclerp_py, py::arg("a"), py::arg("b"), py::arg("t"),
        R"doc(Screw linear interpolation a (a* b)^t on the short path.

b is replaced by -b when a.real . b.real < 0. Exactly a at t = 0 and +-b at
t = 1; smooth as the relative angle goes to 0 and to pi.

Parameters
----------
a, b : (..., 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    dq_normalize'd first.
t : (...) array_like
    Interpolation parameters. All three leading shapes broadcast like numpy
    (the Batches rule in docs/conventions.md): for N pairs at M times pass
    a[:, None], b[:, None] and t of shape (M,) -> (N, M, 8).

Returns
-------
dq : (..., 8) ndarray of float64
    Unit.)doc");
  m.def("dq_blend", &dq_blend_py, py::arg("dqs"), py::arg("weights"),
        R"doc(Dual-quaternion linear blending (DLB, Kavan et al. 2008).

Each dq is scaled to a unit real part, its sign flipped if its real part has a
negative dot with the pivot (the dq of largest weight, the first on ties), the
weighted sum is taken and fully normalized (dq_normalize).

Parameters
----------
dqs : (..., K, 8) array_like, [rw, rx, ry, rz, dw, dx, dy, dz]
    K >= 1 dual quaternions per blend.
weights : (..., K) array_like
    Leading shapes broadcast with dqs'; K must match.

Returns
-------
dq : (..., 8) ndarray of float64
    Unit.

Raises
------
ValueError
    If the weights cancel to a zero real part.)doc");
}

}  // namespace rotkit::bind
