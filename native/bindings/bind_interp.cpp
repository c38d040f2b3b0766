// Rotation interpolation bindings: conversion and wiring only.
#include <vector>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/slerp.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

template <quat (*F)(const quat&, const quat&, double)>
Array interp_py(const char* fn, ArrayLike a_obj, ArrayLike b_obj, ArrayLike t_obj) {
  Arg a = arg(a_obj, fn, "a", {4}), b = arg(b_obj, fn, "b", {4}), t = arg(t_obj, fn, "t", {});
  auto out = run_batch<3, 1>(fn, {"a", "b", "t"}, {&a, &b, &t}, {Shape{4}}, [](const In3& in, const Out1& o) {
    const quat qa = quat_from_wxyz(in[0]), qb = quat_from_wxyz(in[1]);
    if (!quat_is_nonzero(qa)) return Fail{0, kZeroQuat};
    if (!quat_is_nonzero(qb)) return Fail{1, kZeroQuat};
    quat_to_wxyz(F(qa, qb, *in[2]), o[0]);
    return kOk;
  });
  return out[0];
}

Array quat_continuity_py(ArrayLike q_obj) {
  const char* fn = "quat_continuity";
  Arg q = take(q_obj, fn, "q", {-1, 4});
  Array out = make_out(q.batch, q.core);
  const std::size_t n = static_cast<std::size_t>(q.core[0]);
  const std::size_t count = n ? static_cast<std::size_t>(q.array.size()) / (4 * n) : 0;
  const double* in = q.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    std::vector<quat> seq(n);
    for (std::size_t s = 0; s < count; ++s) {
      for (std::size_t i = 0; i < n; ++i) seq[i] = quat_from_wxyz(in + 4 * (s * n + i));
      quat_continuity(seq.data(), n);
      for (std::size_t i = 0; i < n; ++i) quat_to_wxyz(seq[i], o + 4 * (s * n + i));
    }
  }
  return out;
}

}  // namespace

void bind_interp(py::module_& m) {
  m.def(
      "quat_slerp",
      [](ArrayLike a, ArrayLike b, ArrayLike t) { return interp_py<quat_slerp>("quat_slerp", a, b, t); },
      py::arg("a"), py::arg("b"), py::arg("t"),
      R"doc(Spherical linear interpolation on the short path.

b is replaced by -b when a . b < 0. Exactly a at t = 0 and +-b (the short-path
sign) at t = 1; t outside [0, 1] extrapolates. Stable for nearly equal and
nearly opposite inputs (atan2 angle, series weights).

Parameters
----------
a, b : (..., 4) array_like, [w, x, y, z]
    Normalized first (zero raises).
t : (...) array_like
    Interpolation parameters. All three leading shapes broadcast like numpy
    (the Batches rule in docs/conventions.md): for N pairs at M times pass
    a[:, None], b[:, None] and t of shape (M,) to get (N, M, 4).

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit.)doc");
  m.def(
      "quat_nlerp",
      [](ArrayLike a, ArrayLike b, ArrayLike t) { return interp_py<quat_nlerp>("quat_nlerp", a, b, t); },
      py::arg("a"), py::arg("b"), py::arg("t"),
      R"doc(Normalized linear interpolation on the short path: normalize((1 - t) a + t b').

Parameters
----------
a, b : (..., 4) array_like, [w, x, y, z]
    Normalized first; b' = +-b with a . b' >= 0.
t : (...) array_like
    Interpolation parameters; shapes broadcast as in quat_slerp.

Returns
-------
q : (..., 4) ndarray of float64, [w, x, y, z]
    Unit.)doc");
  m.def("quat_continuity", &quat_continuity_py, py::arg("q"),
        R"doc(Flip signs along a sequence so that neighbours have a non-negative dot product.

Parameters
----------
q : (..., N, 4) array_like, [w, x, y, z]
    Each sequence runs along axis -2 (leading axes are independent
    sequences). q[..., 0, :] is kept; values are not normalized.

Returns
-------
q_continuous : (..., N, 4) ndarray of float64, [w, x, y, z]
    A new array (same rotations).)doc");
}

}  // namespace rotkit::bind
