// The one elementwise loop every math binding uses: broadcast the leading
// shapes of the inputs, allocate the outputs, release the GIL, run a body per
// element, and turn the first failure into a ValueError that names the
// argument, the problem and the batch index. No math here.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "array.hpp"
#include "rotkit/parallel.hpp"

namespace rotkit::bind {

// What a loop body returns: ok, or which input (index into the inputs) is bad and why.
struct Fail {
  int arg = -1;
  const char* what = nullptr;
};
inline constexpr Fail kOk{};

inline std::string index_str(const Shape& shape, std::size_t flat) {
  if (shape.empty()) return "";
  Shape idx(shape.size());
  for (std::size_t d = shape.size(); d-- > 0;) {
    idx[d] = static_cast<py::ssize_t>(flat % static_cast<std::size_t>(shape[d]));
    flat /= static_cast<std::size_t>(shape[d]);
  }
  std::string s = " at index (";
  for (std::size_t d = 0; d < idx.size(); ++d) s += (d ? ", " : "") + std::to_string(idx[d]);
  return s + (idx.size() == 1 ? ",)" : ")");
}

// An argument for run_batch: validated for dtype and shape now; NaN and inf are
// checked inside the loop, element by element (one pass over memory, not two).
inline Arg arg(py::handle obj, const char* fn, const char* name, const Shape& core) {
  return take(obj, fn, name, core, /*require_finite=*/false);
}

// A result with core shape (): a numpy float64 scalar when 0-d, else the array.
inline Real result(const Array& a) {
  return Real(a.ndim() == 0 ? py::object(a[py::tuple()]) : py::object(a));
}

// Element pointers handed to run_batch bodies: NI inputs, NO outputs.
using In1 = std::array<const double*, 1>;
using In2 = std::array<const double*, 2>;
using In3 = std::array<const double*, 3>;
using In4 = std::array<const double*, 4>;
using Out1 = std::array<double*, 1>;
using Out2 = std::array<double*, 2>;
using Out4 = std::array<double*, 4>;

// Inputs `args` (named `names`, taken with arg()) broadcast over their leading
// shapes; outputs have the broadcast shape + out_cores[o]. Each element of each
// input is checked for NaN / inf, then body(in, out) gets pointers to one
// element of each input and output and returns kOk or a Fail.
template <std::size_t NI, std::size_t NO, class Body>
std::array<Array, NO> run_batch(const char* fn, const std::array<const char*, NI>& names,
                                const std::array<const Arg*, NI>& args, const std::array<Shape, NO>& out_cores,
                                Body&& body) {
  std::vector<std::pair<const char*, const Arg*>> named;
  for (std::size_t a = 0; a < NI; ++a) named.emplace_back(names[a], args[a]);
  const Broadcast b = broadcast(fn, named);
  std::array<Array, NO> outs;
  std::array<std::size_t, NO> out_size{};
  std::array<double*, NO> out_base{};
  for (std::size_t o = 0; o < NO; ++o) {
    outs[o] = make_out(b.shape, out_cores[o]);
    out_size[o] = 1;
    for (auto d : out_cores[o]) out_size[o] *= static_cast<std::size_t>(d);
    out_base[o] = outs[o].mutable_data();
  }
  std::array<const double*, NI> in_base{};
  std::array<std::size_t, NI> in_size{};
  bool simple = true;  // every input is either full size or a single element
  for (std::size_t a = 0; a < NI; ++a) {
    in_base[a] = args[a]->data();
    in_size[a] = args[a]->core_size;
    const std::size_t n = static_cast<std::size_t>(args[a]->array.size()) / std::max<std::size_t>(in_size[a], 1);
    if (n != b.size && n != 1) simple = false;
    if (n == 1 && b.size != 1) in_size[a] = 0;  // repeat the single element
  }
  std::array<std::size_t, NI> check{};  // values per element of each input
  for (std::size_t a = 0; a < NI; ++a) check[a] = args[a]->core_size;
  // The first failure of a range of elements: its index (or the range's end),
  // what failed, and for NaN / inf the component.
  struct Failure {
    std::size_t at;
    Fail fail;
    std::size_t component = 0;
    bool not_finite = false;
  };
  auto finite = [&](const std::array<const double*, NI>& in, Failure& f) {
    for (std::size_t a = 0; a < NI; ++a) {
      if (all_finite(in[a], check[a])) continue;
      for (std::size_t c = 0; c < check[a]; ++c)
        if (!std::isfinite(in[a][c])) {
          f.component = c;
          f.not_finite = true;
          return Fail{static_cast<int>(a), std::isnan(in[a][c]) ? "contains NaN" : "contains inf"};
        }
    }
    return kOk;
  };
  // Element i with inputs `in`: checked, then computed; false (and f filled in) if it fails.
  auto step = [&](std::size_t i, const std::array<const double*, NI>& in, Failure& f) {
    std::array<double*, NO> out{};
    for (std::size_t o = 0; o < NO; ++o) out[o] = out_base[o] + i * out_size[o];
    Fail fail = finite(in, f);
    if (fail.arg < 0) fail = body(in, out);
    if (fail.arg < 0) return true;
    f.at = i;
    f.fail = fail;
    return false;
  };
  // Elements [i0, i1) of the simple layout (every input full size or single).
  auto run_simple = [&](std::size_t i0, std::size_t i1) {
    Failure f{i1, kOk};
    std::array<const double*, NI> in{};
    for (std::size_t i = i0; i < i1; ++i) {
      for (std::size_t a = 0; a < NI; ++a) in[a] = in_base[a] + i * in_size[a];
      if (!step(i, in, f)) break;
    }
    return f;
  };
  Failure first{b.size, kOk};
  {
    py::gil_scoped_release nogil;
    if (simple && b.size >= kParallelItems) {  // from this many elements on: two threads
      // Two halves on two threads (every body is a pure function of its element);
      // the lower half's failure, if any, is the first.
      const std::size_t mid = b.size / 2;
      Failure upper{b.size, kOk};
      run_two(true, [&](int part) {
        if (part)
          upper = run_simple(mid, b.size);
        else
          first = run_simple(0, mid);
      });
      if (first.at == mid) first = upper;
    } else if (simple) {
      first = run_simple(0, b.size);
    } else {
      std::array<const double*, NI> in{};
      BatchCursor cur(b);
      for (std::size_t i = 0; i < b.size; ++i, cur.next()) {
        for (std::size_t a = 0; a < NI; ++a) in[a] = in_base[a] + cur.offset(a) * args[a]->core_size;
        if (!step(i, in, first)) break;
      }
    }
  }
  const std::size_t bad = first.at;
  const Fail fail = first.fail;
  const bool not_finite = first.not_finite;
  const std::size_t bad_component = first.component;
  if (bad < b.size) {
    std::string msg = std::string(fn) + ": argument '" + names[fail.arg] + "' " + fail.what + index_str(b.shape, bad);
    if (not_finite && args[fail.arg]->core_size > 1)
      msg += (b.shape.empty() ? " at component " : ", component ") + std::to_string(bad_component);
    throw py::value_error(msg);
  }
  return outs;
}

}  // namespace rotkit::bind
