// The mass, edge, box and fused kernels for the x86-64 baseline (SSE2, two double
// lanes, four 32-bit). Elsewhere: one lane, plain doubles. Which kernels run is
// chosen in mass_kernel_dispatch.cpp.
#include <cmath>

#include "mass_kernel_body.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace rotkit::geometry {
namespace detail {
namespace {

#if defined(__x86_64__)
struct OpsSse2 {
  using V = __m128d;
  static constexpr std::size_t width = 2;
  static V set1(double x) { return _mm_set1_pd(x); }
  static V load(const double* p) { return _mm_load_pd(p); }
  static void store(double* p, V v) { _mm_store_pd(p, v); }
  static V sqrt(V v) { return _mm_sqrt_pd(v); }
  static V min(V a, V b) { return _mm_min_pd(a, b); }
  static V max(V a, V b) { return _mm_max_pd(a, b); }
  static unsigned mask_le(V a, V b) { return static_cast<unsigned>(_mm_movemask_pd(_mm_cmple_pd(a, b))); }
  // min(m, a <= b ? inf : v) and max(m, a <= b ? -inf : v)
  static V min_unless_le(V m, V a, V b, V v) { return _mm_min_pd(m, select_le(a, b, _mm_set1_pd(__builtin_inf()), v)); }
  static V max_unless_le(V m, V a, V b, V v) { return _mm_max_pd(m, select_le(a, b, _mm_set1_pd(-__builtin_inf()), v)); }
  static V select_le(V a, V b, V x, V y) {
    const V m = _mm_cmple_pd(a, b);
    return _mm_or_pd(_mm_and_pd(m, x), _mm_andnot_pd(m, y));
  }
  static double sum(V v) { return lanes_sum<OpsSse2>(v); }
  static double hmin(V v) { return lanes_min<OpsSse2>(v); }
  static double hmax(V v) { return lanes_max<OpsSse2>(v); }
  typedef std::uint32_t U __attribute__((vector_size(16)));
  typedef std::int32_t S __attribute__((vector_size(16)));
  static constexpr bool kRows = false;  // the edge check gathers (no row loads)
  static constexpr std::size_t lanes32 = 4;
  static U gather32(const std::uint32_t* base, U idx, S live) { return gather32_lanes<OpsSse2>(base, idx, live); }
  static unsigned mask32(S m) {
    return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(reinterpret_cast<__m128i>(m))));
  }
  template <class I>
  static bool index_pass(const I* tb, std::size_t n, std::size_t nv, EdgeEntries* ent) {
    return index_pass_scalar(tb, n, nv, ent);
  }
  // The corners of 2 triangles t[0..6) from V (see OpsAvx2::corners).
  template <class I>
  [[gnu::always_inline]] static void corners(const double* Vx, const I* t, V* p) {
    for (int c = 0; c < 3; ++c) {
      const double* q0 = vertex_at(Vx, t[c]);
      const double* q1 = vertex_at(Vx, t[3 + c]);
      const V a = _mm_loadu_pd(q0), b = _mm_loadu_pd(q1);
      p[3 * c] = _mm_unpacklo_pd(a, b);
      p[3 * c + 1] = _mm_unpackhi_pd(a, b);
      p[3 * c + 2] = _mm_loadh_pd(_mm_load_sd(q0 + 2), q1 + 2);
    }
  }
};
using OpsBase = OpsSse2;
#else
struct OpsScalar {
  using V = double;
  static constexpr std::size_t width = 1;
  static V set1(double x) { return x; }
  static V load(const double* p) { return *p; }
  static void store(double* p, V v) { *p = v; }
  static V sqrt(V v) { return std::sqrt(v); }
  static V min(V a, V b) { return b < a ? b : a; }
  static V max(V a, V b) { return a < b ? b : a; }
  static unsigned mask_le(V a, V b) { return a <= b; }
  static V min_unless_le(V m, V a, V b, V v) { return a <= b ? m : min(m, v); }
  static V max_unless_le(V m, V a, V b, V v) { return a <= b ? m : max(m, v); }
  static double sum(V v) { return v; }
  static double hmin(V v) { return v; }
  static double hmax(V v) { return v; }
  typedef std::uint32_t U __attribute__((vector_size(16)));  // GCC's generic vectors
  typedef std::int32_t S __attribute__((vector_size(16)));
  static constexpr bool kRows = false;  // the edge check gathers (no row loads)
  static constexpr std::size_t lanes32 = 4;
  static U gather32(const std::uint32_t* base, U idx, S live) { return gather32_lanes<OpsScalar>(base, idx, live); }
  static unsigned mask32(S m) { return mask32_lanes<OpsScalar>(m); }
  template <class I>
  static bool index_pass(const I* tb, std::size_t n, std::size_t nv, EdgeEntries* ent) {
    return index_pass_scalar(tb, n, nv, ent);
  }
  template <class I>
  static void corners(const double* Vx, const I* t, V* p) {
    for (int j = 0; j < 9; ++j) p[j] = vertex_at(Vx, t[j / 3])[j % 3];
  }
};
using OpsBase = OpsScalar;
#endif

}  // namespace

bool fused_block_sse2(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block<OpsBase>(V, nv, tb, n, in, shell, out, ent);
}
bool fused_block_sse2(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block<OpsBase>(V, nv, tb, n, in, shell, out, ent);
}

void mass_block_sse2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block<OpsBase>(in, shell, out); }

std::size_t edge_check_sse2(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_body<OpsBase>(in, flagged);
}

void box_scan_sse2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_body<2>(V, v0, v1, lo, hi, finite);  // six doubles: three SSE2 registers a value
}

}  // namespace detail
}  // namespace rotkit::geometry
