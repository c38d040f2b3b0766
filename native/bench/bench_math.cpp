// Plain C++ loops over the same core functions the Python bindings call, on the
// same data (raw float64 files written by scripts/bench_math.py). Prints JSON:
// best-of-R seconds per whole batch for each operation.
// Usage: rotkit_bench DIR N K R
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "rotkit/math/diagonalize.hpp"
#include "rotkit/math/dq_blend.hpp"
#include "rotkit/math/sclerp.hpp"
#include "rotkit/math/slerp.hpp"

namespace {

std::vector<double> load(const std::string& path, std::size_t count) {
  std::vector<double> v(count);
  std::ifstream f(path, std::ios::binary);
  if (!f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(double)))) {
    std::fprintf(stderr, "rotkit_bench: cannot read %zu doubles from %s\n", count, path.c_str());
    std::exit(2);
  }
  return v;
}

template <class F>
double best_of(int reps, F&& f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rotkit;
  using namespace rotkit::math;
  if (argc != 5) {
    std::fprintf(stderr, "usage: rotkit_bench DIR N K R\n");
    return 2;
  }
  const std::string dir = argv[1];
  const std::size_t n = std::strtoull(argv[2], nullptr, 10), k = std::strtoull(argv[3], nullptr, 10);
  const int reps = std::atoi(argv[4]);
  const auto a = load(dir + "/a.f64", n * 8), b = load(dir + "/b.f64", n * 8), t = load(dir + "/t.f64", n);
  const auto dqs = load(dir + "/dqs.f64", n * k * 8), w = load(dir + "/w.f64", n * k);
  const auto S = load(dir + "/S.f64", n * 9);
  std::vector<double> out(n * 8);
  double sink = 0.0;

  const double t_sclerp = best_of(reps, [&] {
    for (std::size_t i = 0; i < n; ++i)
      dq_to_array(dq_sclerp(dq_from_array(&a[8 * i]), dq_from_array(&b[8 * i]), t[i]), &out[8 * i]);
    sink += out[0];
  });
  const double t_slerp = best_of(reps, [&] {
    for (std::size_t i = 0; i < n; ++i)
      quat_to_wxyz(quat_slerp(quat_from_wxyz(&a[8 * i]), quat_from_wxyz(&b[8 * i]), t[i]), &out[4 * i]);
    sink += out[0];
  });
  std::vector<DualQuat> buf(k);
  const double t_blend = best_of(reps, [&] {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < k; ++j) buf[j] = dq_from_array(&dqs[8 * (i * k + j)]);
      const Result<DualQuat> r = dq_blend(buf.data(), &w[i * k], k);
      if (r.ok()) dq_to_array(*r, &out[8 * i]);
    }
    sink += out[0];
  });
  std::vector<double> values(n * 3);
  const double t_diag = best_of(reps, [&] {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen3 e = diagonalize(mat3_from_rowmajor(&S[9 * i]));
      quat_to_wxyz(e.orientation, &out[4 * i]);
      vec3_to(e.values, &values[3 * i]);
    }
    sink += out[0] + values[0];
  });
  std::printf("{\"n\": %zu, \"k\": %zu, \"dq_sclerp\": %.6g, \"quat_slerp\": %.6g, \"dq_blend\": %.6g, "
              "\"diagonalize\": %.6g, \"sink\": %.3g}\n",
              n, k, t_sclerp, t_slerp, t_blend, t_diag, sink);
  return 0;
}
