// Sequence bindings (values that depend on the previous element): wiring only.
#include <cmath>
#include <string>
#include <vector>

#include "array.hpp"
#include "parallel.hpp"
#include "bind.hpp"
#include "rotkit/math/euler.hpp"
#include "rotkit/math/quat.hpp"

namespace rotkit::bind {

namespace {

double l1(const vec3& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); }

Array euler_sequence_from_quat_py(py::handle q_obj, const std::string& order_name, py::handle start_obj) {
  const char* fn = "euler_sequence_from_quat";
  EulerOrder order;
  if (!parse_euler_order(order_name, &order))
    throw py::value_error(std::string(fn) + ": argument 'order' must be one of XYZ, XZY, YXZ, YZX, ZXY, ZYX; got '" +
                          order_name + "'");
  Arg q = take(q_obj, fn, "q", {-1, 4});
  const std::size_t n = static_cast<std::size_t>(q.core[0]);
  std::size_t sequences = 1;
  for (auto d : q.batch) sequences *= static_cast<std::size_t>(d);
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
  const double* qp = q.data();
  for (std::size_t i = 0; i < sequences * n; ++i)
    if (!quat_is_nonzero(quat_from_wxyz(qp + 4 * i)))
      throw py::value_error(std::string(fn) + ": argument 'q' has a zero quaternion (norm 0), which is no rotation, " +
                            "at element " + std::to_string(i));
  Shape core{static_cast<py::ssize_t>(n), 3};
  Array out = make_out(batch, core);
  double* o = out.mutable_data();
  const double* sp = has_start ? start.data() : nullptr;
  {
    py::gil_scoped_release nogil;
    // The two solutions of every element (the costly part) on two threads, then
    // the choice in order along each sequence.
    const std::size_t total = sequences * n;
    std::vector<double> first(3 * total), second(3 * total);
    split_in_two(total, kParallelItems, [&](std::size_t i0, std::size_t i1) {
      for (std::size_t i = i0; i < i1; ++i) {
        vec3 e2;
        vec3_to(euler_solutions_from_quat(quat_from_wxyz(qp + 4 * i), order, &e2), first.data() + 3 * i);
        vec3_to(e2, second.data() + 3 * i);
      }
    });
    for (std::size_t s = 0; s < out_q.size(); ++s) {
      double* os = o + 3 * n * s;
      const double* fs = first.data() + 3 * n * out_q[s];
      const double* ss = second.data() + 3 * n * out_q[s];
      vec3 prev;
      for (std::size_t i = 0; i < n; ++i) {
        const vec3 e1 = vec3_from(fs + 3 * i), e2 = vec3_from(ss + 3 * i);
        vec3 e;
        if (i == 0 && !sp)
          e = l1(e1) > l1(e2) ? e2 : e1;  // as euler_from_quat
        else
          e = euler_pick_compatible(e1, e2, i == 0 ? vec3_from(sp + 3 * out_start[s]) : prev);
        vec3_to(e, os + 3 * i);
        prev = e;
      }
    }
  }
  return out;
}

}  // namespace

void bind_sequence(py::module_& m) {
  m.def("euler_sequence_from_quat", &euler_sequence_from_quat_py, py::arg("q"), py::arg("order") = "XYZ",
        py::arg("start") = py::none(),
        R"doc(Euler angles of a sequence of rotations, continuous along the sequence.

q: (..., n, 4) [w, x, y, z] (normalized first); each sequence runs along axis -2.
order as in quat_from_euler. Element i is euler_from_quat(q[i], order,
compatible=result[i - 1]); the first uses `start` ((..., 3), e.g. the original
angles; its leading shape broadcasts with q's sequences) as its compatible set,
or none. No 360-degree jumps and no branch flips
between neighbours: what an F-curve needs. Returns (..., n, 3) float64.)doc");
}

}  // namespace rotkit::bind
