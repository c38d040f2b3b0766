// The core's one error style. A function that can fail on its input returns a
// Status, or a Result<T> (its value or a Status); none throws for bad input.
//
//  * Code says what is wrong, for a caller to put in its own words (the
//    bindings turn codes into ValueError and MeshError messages); message()
//    says it in the core's words, with the detail (which index, which value).
//  * What the core checks: the values of its inputs (indices in range, key
//    counts, parameters in their domain, finiteness where it scans anyway).
//    What it leaves to the caller, as stated preconditions: the elementwise
//    math's (a non-zero quaternion, axis or real part; quat_exp's real part at
//    most 709), which the bindings' batch loop checks per element.
//  * Exceptions are left for what is not the input's fault: std::bad_alloc,
//    and std::logic_error for a broken internal invariant (a bug).
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace rotkit {

enum class Code : unsigned char {
  ok = 0,
  invalid_argument,  // a parameter outside its domain: a level, a density, dt, an order name, a key count
  out_of_range,      // an index past its array: a vertex, a face
  non_finite,        // NaN or inf where a finite number is needed
  overflow,          // a result beyond the double range
  singular,          // a matrix of rank below 3: it holds no rotation
  reflection,        // a matrix with a negative determinant: a reflection, not a rotation
  not_affine,        // a 4x4 matrix whose last row is not (0, 0, 0, 1)
  degenerate,        // no result exists for this input: a zero quaternion, weights that cancel
  bad_topology,      // faces or edges that do not form a mesh the operation can use
  unsuitable_mesh,   // a valid mesh the requested mass-property mode cannot apply to (open, no volume, ...)
};

// The name of a code ("out_of_range"), for logs and test output.
inline const char* code_name(Code code) {
  switch (code) {
    case Code::ok:
      return "ok";
    case Code::invalid_argument:
      return "invalid_argument";
    case Code::out_of_range:
      return "out_of_range";
    case Code::non_finite:
      return "non_finite";
    case Code::overflow:
      return "overflow";
    case Code::singular:
      return "singular";
    case Code::reflection:
      return "reflection";
    case Code::not_affine:
      return "not_affine";
    case Code::degenerate:
      return "degenerate";
    case Code::bad_topology:
      return "bad_topology";
    case Code::unsuitable_mesh:
      return "unsuitable_mesh";
  }
  return "?";
}

class [[nodiscard]] Status {
 public:
  Status() = default;  // ok
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  explicit Status(Code code) : code_(code), message_(code_name(code)) {}

  bool ok() const { return code_ == Code::ok; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Code code_ = Code::ok;
  std::string message_;
};

// A value, or the Status that says why there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}       // NOLINT: implicit, so `return value;` works
  Result(Status error) : status_(std::move(error)) {  // NOLINT: implicit, so `return Status(...);` works
    if (status_.ok())
      status_ = Status(Code::invalid_argument, "Result made from an ok Status without a value");
  }

  bool ok() const { return status_.ok(); }
  Code code() const { return status_.code(); }
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }

  // The value; calling these on an error is a bug (std::bad_optional_access).
  const T& value() const& { return value_.value(); }
  T& value() & { return value_.value(); }
  T&& value() && { return std::move(value_.value()); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace rotkit
