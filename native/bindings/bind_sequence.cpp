// Sequence bindings (values that depend on the previous element): conversion
// and wiring only; the unwrapping is math::euler_unwrap.
#include <cstdint>
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/euler.hpp"
#include "rotkit/math/euler_filter.hpp"

namespace rotkit::bind {

namespace {

using namespace rotkit::math;

Array euler_sequence_from_quat_py(ArrayLike q_obj, const std::string& order_name,
                                  OptionalArrayLike start_obj) {
  const char* fn = "euler_sequence_from_quat";
  const EulerOrder order = take_order(fn, order_name, /*quoted=*/false);
  Arg q = take(q_obj, fn, "q", {-1, 4});
  const std::size_t n = static_cast<std::size_t>(q.core[0]);
  const std::size_t sequences = count(q.batch);
  Arg start;
  const bool has_start = !start_obj.is_none();
  if (has_start) start = take(start_obj, fn, "start", {3});
  // The sequences' leading shape and start's broadcast together; out_q[s] and
  // out_start[s] are output sequence s's sequence of q and row of start.
  Shape batch = q.batch;
  std::vector<std::size_t> out_q, out_start;
  if (has_start) {
    const Broadcast b = broadcast(fn, {{"q", &q}, {"start", &start}});
    batch = b.shape;
    BatchCursor cur(b);
    for (std::size_t s = 0; s < b.size; ++s, cur.next()) {
      out_q.push_back(cur.offset(0));
      out_start.push_back(cur.offset(1));
    }
  } else {
    for (std::size_t s = 0; s < sequences; ++s) out_q.push_back(s);
  }
  Array out = make_out(batch, {static_cast<py::ssize_t>(n), 3});
  double* o = out.mutable_data();
  const double* sp = has_start ? start.data() : nullptr;
  std::vector<double> first(3 * sequences * n), second(3 * sequences * n);
  raise_if_error(fn, without_gil([&] {
                   // The two solutions of every element once (the costly part), then the choice along each
                   // output sequence.
                   Status solved = euler_solutions_from_quats(q.data(), sequences * n, order, first.data(),
                                                              second.data());
                   if (solved.ok())
                     for (std::size_t s = 0; s < out_q.size(); ++s)
                       euler_unwrap(first.data() + 3 * n * out_q[s], second.data() + 3 * n * out_q[s], n,
                                    sp ? sp + 3 * out_start[s] : nullptr, o + 3 * n * s);
                   return solved;
                 }));
  return out;
}


using Int64Array = py::array_t<std::int64_t, py::array::c_style>;  // NDArray[int64]
using UInt8Array = py::array_t<std::uint8_t, py::array::c_style>;  // NDArray[uint8]

py::typing::Tuple<Array, Int64Array, UInt8Array> euler_filter_py(ArrayLike angles_obj, const std::string& order_name,
                                                                OptionalArrayLike start_obj) {
  const char* fn = "euler_filter";
  const EulerOrder order = take_order(fn, order_name, /*quoted=*/false);
  Arg a = take(angles_obj, fn, "angles", {-1, 3}, /*require_finite=*/true);
  const std::size_t n = static_cast<std::size_t>(a.core[0]);
  const std::size_t sequences = count(a.batch);
  std::vector<double> starts;
  if (!start_obj.is_none()) {
    // start's leading shape broadcasts to the sequences' (one row per sequence).
    Arg st = take(start_obj, fn, "start", {3}, /*require_finite=*/true);
    py::list want;
    for (auto d : a.batch) want.append(d);
    want.append(3);
    py::object full;
    try {
      full = py::module_::import("numpy").attr("broadcast_to")(st.array, py::tuple(want));
    } catch (py::error_already_set&) {
      throw py::value_error(std::string(fn) + ": argument 'start' of shape " +
                            py::str(py::tuple(st.array.attr("shape"))).cast<std::string>() +
                            " does not broadcast to " + py::str(py::tuple(want)).cast<std::string>() +
                            " (the sequences' leading shape, then 3)");
    }
    Array rows = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(full);
    starts.assign(rows.data(), rows.data() + 3 * sequences);
  }
  Array out = make_out(a.batch, {static_cast<py::ssize_t>(n), 3});
  Shape alt_shape = a.batch;
  alt_shape.push_back(static_cast<py::ssize_t>(n));
  UInt8Array alternate(alt_shape);
  Int64Array flips(a.batch);
  double* o = out.mutable_data();
  std::uint8_t* alt = alternate.mutable_data();
  std::int64_t* fl = flips.mutable_data();
  const double* in = a.data();
  const double* sp = starts.empty() ? nullptr : starts.data();
  without_gil([&] {
    euler_filter_sequences(in, sequences, n, order, sp, o, alt, fl);
    return 0;
  });
  return py::make_tuple(out, flips, alternate);
}

}  // namespace

void bind_sequence(py::module_& m) {
  m.def("euler_sequence_from_quat", &euler_sequence_from_quat_py, py::arg("q"), py::arg("order") = "XYZ",
        py::arg("start") = py::none(),
        R"doc(Euler angles of a sequence of rotations, continuous along the sequence.

Element i is euler_from_quat(q[i], order, compatible=result[i - 1]); the first
uses `start` as its compatible set, or none. No 360-degree jumps and no branch
flips between neighbours: what an F-curve needs.

Parameters
----------
q : (..., n, 4) array_like, [w, x, y, z]
    Normalized first; each sequence runs along axis -2. A zero quaternion
    raises, naming its element.
order : str
    As in quat_from_euler.
start : (..., 3) array_like, [x, y, z], optional
    E.g. the original angles; its leading shape broadcasts with q's
    sequences.

Returns
-------
angles : (..., n, 3) ndarray of float64, [x, y, z]
    Radians.)doc");
  m.def("euler_filter", &euler_filter_py, py::arg("angles"), py::arg("order") = "XYZ", py::arg("start") = py::none(),
        R"doc(Euler angle sequences made continuous, each frame the same rotation.

An Euler filter (as Blender's Discontinuity Filter, on every frame): frame i
becomes, of the input's two Euler sets for its rotation ((x_i, x_j, x_k) and
(x_i + pi, pi - x_j, x_k + pi) for the order's first, middle and last axes),
each moved by whole turns per angle toward filtered frame i - 1, the one
nearest to it (Euclidean distance of the triples; a tie keeps the previous
frame's set). The first frame stays as it is, or is moved toward `start`.
Both the 360-degree jumps and the branch flips go.

Parameters
----------
angles : (..., n, 3) array_like, [x, y, z]
    Radians, finite; each sequence runs along axis -2 (e.g. one bone's
    rotation_euler sampled at every frame).
order : str
    As in quat_from_euler.
start : (..., 3) array_like, [x, y, z], optional
    Angles the first frame of each sequence is moved toward; its leading
    shape broadcasts to the sequences'.

Returns
-------
angles : (..., n, 3) ndarray of float64, [x, y, z]
    The filtered angles, radians.
flips : (...) ndarray of int64
    Per sequence, the frames (from the second on) whose correction (the set,
    and the whole turns per angle) differs from the previous frame's: the
    discontinuities removed.
alternate : (..., n) ndarray of uint8
    1 where the filtered frame holds the input's other set, else 0 (it
    differs from the input by whole turns per angle only).)doc");
}

}  // namespace rotkit::bind
