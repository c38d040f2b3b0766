// How problems reach Python: the bindings' words for the element checks of the
// batch loop and for the core's codes, and a core Status raised as ValueError
// ("fn: message"). Validation words only, no math and no checks of values the
// core checks itself.
#pragma once

#include <string>
#include <utility>

#include "array.hpp"
#include "rotkit/conventions.hpp"
#include "rotkit/math/euler.hpp"
#include "rotkit/math/quat.hpp"
#include "rotkit/status.hpp"

namespace rotkit::bind {

// Preconditions of the elementwise math (rotkit/status.hpp): the batch loop checks them per element
// (quat_log's and quat_exp's own words are in bind_quat.cpp).
constexpr const char* kZeroQuat = "is a zero quaternion (norm 0), which is no rotation";
constexpr const char* kZeroAxis = "is a zero-length vector, which has no direction";
constexpr const char* kZeroReal = "has a zero real part (norm 0), which is no rigid transform";

inline bool vec_is_nonzero(const vec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; }

// A matrix the core refuses (quat_from_matrix_any, check_affine, dq_from_matrix), per code.
inline const char* matrix_words(Code code) {
  switch (code) {
    case Code::not_affine:
      return "is not affine (last row must be [0, 0, 0, 1])";
    case Code::singular:
      return "is singular (rank deficient), so it holds no rotation";
    case Code::reflection:
      return "has a negative determinant (a reflection), not a rotation";
    default:
      return "could not be read as a rotation";
  }
}

// A core error as ValueError, "fn: message".
[[noreturn]] inline void raise(const char* fn, const Status& s) {
  throw py::value_error(std::string(fn) + ": " + s.message());
}
inline void raise_if_error(const char* fn, const Status& s) {
  if (!s.ok()) raise(fn, s);
}
template <class T>
T value_or_raise(const char* fn, Result<T> r) {
  if (!r.ok()) raise(fn, r.status());
  return std::move(r).value();
}

// f() with the GIL released (f must not touch Python objects); its result once the GIL is back.
template <class F>
auto without_gil(F&& f) {
  py::gil_scoped_release nogil;
  return f();
}

// The 'order' argument (parse_euler_order). euler_sequence_from_quat lists the
// names unquoted, the others quoted: two wordings, kept as they are.
inline math::EulerOrder take_order(const char* fn, const std::string& name, bool quoted = true) {
  const Result<math::EulerOrder> order = math::parse_euler_order(name);
  if (order.ok()) return *order;
  throw py::value_error(
      std::string(fn) + ": argument 'order' must be one of " +
      (quoted ? "'XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX' (or lower case), got '"
              : "XYZ, XZY, YXZ, YZX, ZXY, ZYX (or lower case); got '") +
      name + "'");
}

}  // namespace rotkit::bind
