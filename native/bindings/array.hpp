// Array conversion and batch broadcasting for the bindings: no math here.
//
// Every rotkit function takes numpy arrays (float64 or float32, or anything
// numpy turns into a real array) with a fixed trailing "core" shape and any
// leading batch shape. Leading shapes broadcast against each other like numpy.
// float64 C-contiguous inputs are used in place (no copy); others are
// converted once (long double rounded to float64 like float16 and float32
// are widened). Results are float64.
//
// The dtypes each kind of argument accepts, declared once (here, and nowhere
// in a binding):
//   real arrays   take()          floating (long double rounded to nearest) or any integer -> float64
//   int arrays    take_ints()     any integer whose values all fit an int -> int32
//   index arrays  take_indices()  any integer (or an empty list) -> int32 or int64, used in place
// and the Python types the signatures, and so the generated stubs, show for
// them: an argument is ArrayLike (numpy.typing.ArrayLike), a result Array
// (NDArray[float64]), Real (a float64 that is a numpy scalar when 0-d) or
// one of the other array types below.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/typing.h>

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rotkit::bind {

namespace py = pybind11;
using Shape = std::vector<py::ssize_t>;
using Array = py::array_t<double, py::array::c_style>;      // NDArray[float64]
using FloatArray = py::array_t<float, py::array::c_style>;  // NDArray[float32]
using Int32Array = py::array_t<std::int32_t>;               // NDArray[int32]

inline bool accept_any(PyObject*) { return true; }

// An argument take() and its kin convert: anything numpy makes an array of.
class ArrayLike : public py::object {
  PYBIND11_OBJECT_DEFAULT(ArrayLike, object, accept_any)
};
// The same, or None (an optional argument).
class OptionalArrayLike : public py::object {
  PYBIND11_OBJECT_DEFAULT(OptionalArrayLike, object, accept_any)
};
// A float64 result with core shape (): a numpy float64 when the result is 0-d, else an array.
class Real : public py::object {
  PYBIND11_OBJECT_DEFAULT(Real, object, accept_any)
};
// An array of either dtype (limit_surface_frames' dict: int32 faces, float64 the rest).
class Int32OrFloat64Array : public py::object {
  PYBIND11_OBJECT_DEFAULT(Int32OrFloat64Array, object, accept_any)
};
// Integer codes of a dtype the format picks (qtangent_quantize: int16, uint8 or uint32).
class IntegerArray : public py::object {
  PYBIND11_OBJECT_DEFAULT(IntegerArray, object, accept_any)
};
// A float64 result, or (result, uint8 flags) when asked for the degenerate-input flags.
class RealOrFlagged : public py::object {
  PYBIND11_OBJECT_DEFAULT(RealOrFlagged, object, accept_any)
};
// uint16 codes, or (codes, uint8 flags) when asked for the degenerate-input flags.
class CodesOrFlagged : public py::object {
  PYBIND11_OBJECT_DEFAULT(CodesOrFlagged, object, accept_any)
};

}  // namespace rotkit::bind

namespace pybind11::detail {
template <>
struct handle_type_name<rotkit::bind::ArrayLike> {
  static constexpr auto name = const_name("numpy.typing.ArrayLike");
};
template <>
struct handle_type_name<rotkit::bind::OptionalArrayLike> {
  static constexpr auto name = const_name("numpy.typing.ArrayLike | None");
};
template <>
struct handle_type_name<rotkit::bind::Real> {
  static constexpr auto name = const_name("numpy.float64 | numpy.typing.NDArray[numpy.float64]");
};
template <>
struct handle_type_name<rotkit::bind::Int32OrFloat64Array> {
  static constexpr auto name =
      const_name("numpy.typing.NDArray[numpy.int32] | numpy.typing.NDArray[numpy.float64]");
};
template <>
struct handle_type_name<rotkit::bind::IntegerArray> {
  static constexpr auto name = const_name("numpy.typing.NDArray[numpy.integer]");
};
template <>
struct handle_type_name<rotkit::bind::RealOrFlagged> {
  static constexpr auto name = const_name(
      "numpy.typing.NDArray[numpy.float64] | tuple[numpy.typing.NDArray[numpy.float64], "
      "numpy.typing.NDArray[numpy.uint8]]");
};
template <>
struct handle_type_name<rotkit::bind::CodesOrFlagged> {
  static constexpr auto name = const_name(
      "numpy.typing.NDArray[numpy.uint16] | tuple[numpy.typing.NDArray[numpy.uint16], "
      "numpy.typing.NDArray[numpy.uint8]]");
};
}  // namespace pybind11::detail

namespace rotkit::bind {

// The accepted dtype kinds: real arrays take floating and integer dtypes (not
// bool, complex, strings or objects), int and index arrays integer ones.
inline bool is_real_kind(const py::dtype& d) {
  const char k = d.kind();
  return k == 'f' || k == 'i' || k == 'u';
}
inline bool is_integer_kind(const py::dtype& d) {
  const char k = d.kind();
  return k == 'i' || k == 'u';
}

inline std::string shape_str(const Shape& s) {
  std::string out = "(";
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i) out += ", ";
    out += std::to_string(s[i]);
  }
  if (s.size() == 1) out += ",";
  return out + ")";
}

inline std::string core_str(const Shape& core) {
  std::string out = "(...";
  for (auto d : core) out += ", " + (d < 0 ? std::string("n") : std::to_string(d));
  return out + ")";
}

// True when none of p[0..n-1] is NaN or inf: a branch-free test of the exponent
// bits (all ones <=> not finite) that the compiler vectorizes.
inline bool all_finite(const double* p, std::size_t n) {
  std::uint64_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, p + i, sizeof bits);
    bad |= (bits & 0x7FF0000000000000ull) + 0x0010000000000000ull;  // bit 63 set iff exponent all ones
  }
  return (bad >> 63) == 0;
}

// Flat index i of an array of shape `full` as its numpy index: "2, 1", or "4," in one dimension.
inline std::string numpy_index(const Shape& full, py::ssize_t i) {
  std::string where;
  for (std::size_t d = full.size(); d-- > 0;) {
    const py::ssize_t len = full[d] > 0 ? full[d] : 1;
    where = std::to_string(i % len) + (where.empty() ? "" : ", " + where);
    i /= len;
  }
  if (full.size() == 1) where += ",";
  return where;
}

// An int array, C-contiguous (converted once if it is not).
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

// The first value of `a` (read as integers of type T) that does not fit an int: ValueError
// naming it by its numpy index.
template <class T>
void require_ints_fit(const py::array& a, const char* fn, const char* name) {
  const auto w = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  const T* p = w.data();
  const Shape shape(a.shape(), a.shape() + a.ndim());
  for (py::ssize_t i = 0; i < w.size(); ++i) {
    bool fits = p[i] <= static_cast<T>(INT_MAX);
    if constexpr (std::is_signed_v<T>) fits = fits && p[i] >= INT_MIN;
    if (!fits)
      throw py::value_error(std::string(fn) + ": argument '" + name + "' has " + std::to_string(p[i]) +
                            " at index (" + numpy_index(shape, i) + "), outside the 32-bit int range");
  }
}

// Argument `name` of `fn` as an int array (C order): 1-D, or with `width` > 0
// of shape (c, width). ValueError unless it is such an integer array whose
// values all fit an int (a cast would wrap them: 2**32 + 1 would read as 1).
inline IntArray take_ints(py::handle obj, const char* fn, const char* name, py::ssize_t width = 0) {
  py::array any = py::array::ensure(obj);
  const bool shaped = any && (width ? any.ndim() == 2 && any.shape(1) == width : any.ndim() == 1);
  if (!any || !is_integer_kind(any.dtype()) || !shaped)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must be a " +
                          (width ? "(c, " + std::to_string(width) + ")" : std::string("1-D")) +
                          " integer array");
  if (any.dtype().kind() == 'u' && any.itemsize() >= static_cast<py::ssize_t>(sizeof(int)))
    require_ints_fit<std::uint64_t>(any, fn, name);
  else if (any.itemsize() > static_cast<py::ssize_t>(sizeof(int)))
    require_ints_fit<std::int64_t>(any, fn, name);
  return IntArray::ensure(any);
}

// One validated argument: a float64 C-contiguous array and its batch shape.
struct Arg {
  Array array;
  Shape batch;  // leading dimensions (before the core shape)
  Shape core;   // trailing dimensions as received
  std::size_t core_size = 1;
  const double* data() const { return array.data(); }
};

// Raises ValueError naming the first NaN or inf of an argument by its numpy index.
inline void require_all_finite(const Arg& a, const char* fn, const char* name) {
  const double* p = a.data();
  const py::ssize_t n = a.array.size();
  if (!all_finite(p, static_cast<std::size_t>(n)))  // the fast test first; the search only on failure
    for (py::ssize_t i = 0; i < n; ++i)
      if (!std::isfinite(p[i])) {
        // The numpy index of the first bad value in the argument as given: (vertex, axis) for a
        // mesh's (n, 3) vertices, (sequence, element, component) for a batch of sequences.
        Shape full(a.batch);
        full.insert(full.end(), a.core.begin(), a.core.end());
        throw py::value_error(std::string(fn) + ": argument '" + name + "' contains " +
                              (std::isnan(p[i]) ? "NaN" : "inf") + " at index (" + numpy_index(full, i) + ")");
      }
}

// A long double array (numpy's longdouble, 80-bit extended on x86-64) read as
// float64, each value rounded to nearest as numpy's cast does. A finite value
// beyond float64's range (it would read as inf) raises ValueError naming it;
// NaN and inf stay what they are, for the finiteness check.
inline Array from_long_double(const py::array& any, const char* fn, const char* name) {
  const auto src = py::array_t<long double, py::array::c_style | py::array::forcecast>::ensure(any);
  if (!src)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' (dtype " + std::string(py::str(any.dtype())) +
                          ") could not be read as float64");
  const Shape shape(any.shape(), any.shape() + any.ndim());
  Array out(shape);
  const long double* p = src.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < src.size(); ++i) {
    o[i] = static_cast<double>(p[i]);
    if (std::isinf(o[i]) && std::isfinite(p[i])) {
      char value[64];
      std::snprintf(value, sizeof value, "%.6Lg", p[i]);
      throw py::value_error(std::string(fn) + ": argument '" + name + "' has " + value + " at index (" +
                            numpy_index(shape, i) + "), too large for float64 (at most 1.8e308)");
    }
  }
  return out;
}

// Takes argument `name` of function `fn` with trailing dimensions `core`
// (-1 = any length). Raises ValueError naming the argument and the problem.
inline Arg take(py::handle obj, const char* fn, const char* name, const Shape& core,
                bool require_finite = true) {
  if (obj.is_none())
    throw py::value_error(std::string(fn) + ": argument '" + name + "' is None; expected an array of shape " +
                          core_str(core));
  py::array any = py::array::ensure(obj);
  if (!any)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' is not convertible to an array");
  const char kind = any.dtype().kind();
  if (!is_real_kind(any.dtype()))
    throw py::value_error(std::string(fn) + ": argument '" + name +
                          "' must be a real-valued array (a float or integer dtype), got dtype " +
                          std::string(py::str(any.dtype())));
  Shape shape(any.shape(), any.shape() + any.ndim());
  const std::size_t nc = core.size();
  bool ok = shape.size() >= nc;
  for (std::size_t i = 0; ok && i < nc; ++i) {
    const auto want = core[i], got = shape[shape.size() - nc + i];
    if (want >= 0 && want != got) ok = false;
  }
  if (!ok)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape " + core_str(core) +
                          ", got " + shape_str(shape));
  Arg a;
  // numpy refuses the long double -> float64 cast as unsafe; it is done here instead.
  const bool long_double = kind == 'f' && any.itemsize() == static_cast<py::ssize_t>(sizeof(long double)) &&
                           any.dtype().num() == py::dtype::of<long double>().num();
  a.array = long_double ? from_long_double(any, fn, name) : Array::ensure(any);
  if (!a.array)  // (ensure() cleared numpy's error)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' (dtype " + std::string(py::str(any.dtype())) +
                          ") could not be read as float64");
  a.batch.assign(shape.begin(), shape.end() - nc);
  a.core.assign(shape.end() - nc, shape.end());
  for (auto d : a.core) a.core_size *= static_cast<std::size_t>(d);
  if (require_finite) require_all_finite(a, fn, name);
  return a;
}

inline Shape shape_of(const py::array& a) { return Shape(a.shape(), a.shape() + a.ndim()); }

// An optional affine transform: null for None, else the 16 doubles (row-major) of one finite
// (4, 4) array kept alive by `keep`; a batch of them or another shape is named as such.
inline const double* take_transform(py::handle obj, const char* fn, Arg& keep) {
  if (obj.is_none()) return nullptr;
  keep = take(obj, fn, "transform", {4, 4});  // finite, or named where it is not
  if (!keep.batch.empty())
    throw py::value_error(std::string(fn) + ": argument 'transform' must have shape (4, 4), got " +
                          shape_str(shape_of(keep.array)));
  return keep.data();
}

// One set of points, (n, 3) with n >= 1 (no batch): any other shape is named
// as (n, 3) followed by `note` (take() would say (..., n, 3)), then an empty
// set as such. Finite unless require_finite is false.
inline Arg take_points(py::handle obj, const char* fn, const char* name, const char* note = "",
                       bool require_finite = true) {
  if (!obj.is_none()) {
    py::array probe = py::array::ensure(obj);
    if (probe && probe.size() > 0 && !(probe.ndim() == 2 && probe.shape(1) == 3))
      throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (n, 3)" + note +
                            ", got " + shape_str(shape_of(probe)));
  }
  Arg v = take(obj, fn, name, {-1, 3}, require_finite);
  if (!v.batch.empty())
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (n, 3), got " +
                          shape_str(shape_of(v.array)));
  if (v.core[0] == 0)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' is empty (shape (0, 3))");
  return v;
}

// Index arrays: (n, width) integers, or an empty list (numpy makes it
// float64: no indices). int32 and int64 C-contiguous arrays are used in place,
// every other integer dtype converted once to int64. A uint64 value past
// INT64_MAX would read as a negative index: if the first value >= `bound` is
// one of those, beyond(flat position, value) is called, and must throw (the
// caller names it in the words of its own range check, which finds the rest).
struct IndexArray {
  py::array array;
  bool is32 = false;  // int32, else int64
  std::size_t rows = 0;
  const std::int32_t* data32() const { return static_cast<const std::int32_t*>(array.data()); }
  const std::int64_t* data64() const { return static_cast<const std::int64_t*>(array.data()); }
};

template <class Beyond>
IndexArray take_indices(py::handle obj, const char* fn, const char* name, py::ssize_t width,
                        std::uint64_t bound, Beyond&& beyond) {
  const std::string arg = std::string(fn) + ": argument '" + name + "'";
  const std::string shape = "(n, " + std::to_string(width) + ")";
  if (obj.is_none()) throw py::value_error(arg + " is None; expected shape " + shape);
  py::array any = py::array::ensure(obj);
  if (!any) throw py::value_error(arg + " is not convertible to an array");
  if (!is_integer_kind(any.dtype()) && any.size() != 0)
    throw py::value_error(arg + " must be an integer array, got dtype " + std::string(py::str(any.dtype())));
  const Shape s = shape_of(any);
  if (!(s.size() == 2 && s[1] == width) && any.size() != 0)
    throw py::value_error(arg + " must have shape " + shape + ", got " + shape_str(s));
  IndexArray t;
  t.rows = static_cast<std::size_t>(any.size() / width);
  if (any.dtype().is(py::dtype::of<std::int32_t>())) {
    t.array = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(any);
    t.is32 = true;
  } else {
    if (any.dtype().kind() == 'u' && any.itemsize() >= 8) {
      const auto u = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(any);
      const std::uint64_t* p = u.data();
      for (py::ssize_t i = 0; i < u.size(); ++i)
        if (p[i] >= bound) {
          if (p[i] > static_cast<std::uint64_t>(INT64_MAX)) beyond(static_cast<std::size_t>(i), p[i]);
          break;
        }
    }
    t.array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(any);
  }
  if (!t.array)  // (ensure() cleared numpy's error)
    throw py::value_error(arg + " (dtype " + std::string(py::str(any.dtype())) +
                          ") could not be read as int64");
  return t;
}

// Leading shapes of several arguments broadcast together (numpy rules), and
// for each argument the element stride (in core blocks) of every broadcast
// dimension (0 where it is broadcast).
struct Broadcast {
  Shape shape;
  std::size_t size = 1;
  std::vector<std::vector<std::size_t>> strides;
};

inline Broadcast broadcast(const char* fn, const std::vector<std::pair<const char*, const Arg*>>& args) {
  Broadcast b;
  std::size_t nd = 0;
  for (auto& [n, a] : args) nd = std::max(nd, a->batch.size());
  b.shape.assign(nd, 1);
  for (auto& [n, a] : args) {
    const std::size_t off = nd - a->batch.size();
    for (std::size_t i = 0; i < a->batch.size(); ++i) {
      const auto d = a->batch[i];
      auto& out = b.shape[off + i];
      if (d == out || d == 1) continue;
      if (out == 1) {
        out = d;
        continue;
      }
      std::string msg = std::string(fn) + ": leading shapes do not broadcast:";
      for (auto& [n2, a2] : args) msg += std::string(" '") + n2 + "' " + shape_str(a2->batch);
      throw py::value_error(msg);
    }
  }
  for (auto d : b.shape) b.size *= static_cast<std::size_t>(d);
  for (auto& [n, a] : args) {
    std::vector<std::size_t> st(nd, 0);
    const std::size_t off = nd - a->batch.size();
    std::size_t s = 1;
    for (std::size_t i = a->batch.size(); i-- > 0;) {
      st[off + i] = a->batch[i] == 1 ? 0 : s;
      s *= static_cast<std::size_t>(a->batch[i]);
    }
    b.strides.push_back(std::move(st));
  }
  return b;
}

// Walks the broadcast batch in C order, keeping each argument's block offset.
class BatchCursor {
 public:
  explicit BatchCursor(const Broadcast& b) : b_(b), idx_(b.shape.size(), 0), off_(b.strides.size(), 0) {}
  std::size_t offset(std::size_t arg) const { return off_[arg]; }
  void next() {
    for (std::size_t d = idx_.size(); d-- > 0;) {
      if (++idx_[d] < static_cast<std::size_t>(b_.shape[d])) {
        for (std::size_t a = 0; a < off_.size(); ++a) off_[a] += b_.strides[a][d];
        return;
      }
      for (std::size_t a = 0; a < off_.size(); ++a) off_[a] -= b_.strides[a][d] * (idx_[d] - 1);
      idx_[d] = 0;
    }
  }

 private:
  const Broadcast& b_;
  std::vector<std::size_t> idx_;
  std::vector<std::size_t> off_;
};

// A new float64 array of shape batch + core.
inline Array make_out(const Shape& batch, const Shape& core) {
  Shape s = batch;
  s.insert(s.end(), core.begin(), core.end());
  return Array(s);
}

// The number of elements of a batch shape.
inline std::size_t count(const Shape& batch) {
  std::size_t n = 1;
  for (auto d : batch) n *= static_cast<std::size_t>(d);
  return n;
}

}  // namespace rotkit::bind
