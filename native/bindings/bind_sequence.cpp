// Sequence bindings (values that depend on the previous element): conversion
// and wiring only; the unwrapping is math::euler_unwrap.
#include <string>
#include <vector>

#include "array.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/math/euler.hpp"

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
}

}  // namespace rotkit::bind
