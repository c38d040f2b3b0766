// The mass, edge, box and fused kernels for AVX2 + FMA (four double lanes, eight 32-bit); this file alone is compiled
// with -mavx2 -mfma (native/CMakeLists.txt) and runs only where the CPU has them.
#if defined(__x86_64__)
#include <immintrin.h>

#include "mass_kernel_body.hpp"

namespace rotkit::geometry {
namespace detail {
namespace {

struct OpsAvx2 {
  using V = __m256d;
  static constexpr std::size_t width = 4;
  static V set1(double x) { return _mm256_set1_pd(x); }
  static V load(const double* p) { return _mm256_load_pd(p); }
  static void store(double* p, V v) { _mm256_store_pd(p, v); }
  static V sqrt(V v) { return _mm256_sqrt_pd(v); }
  static V min(V a, V b) { return _mm256_min_pd(a, b); }
  static V max(V a, V b) { return _mm256_max_pd(a, b); }
  static unsigned mask_le(V a, V b) { return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LE_OQ))); }
  // min(m, a <= b ? inf : v) and max(m, a <= b ? -inf : v)
  static V min_unless_le(V m, V a, V b, V v) { return _mm256_min_pd(m, select_le(a, b, _mm256_set1_pd(__builtin_inf()), v)); }
  static V max_unless_le(V m, V a, V b, V v) { return _mm256_max_pd(m, select_le(a, b, _mm256_set1_pd(-__builtin_inf()), v)); }
  static V select_le(V a, V b, V x, V y) { return _mm256_blendv_pd(y, x, _mm256_cmp_pd(a, b, _CMP_LE_OQ)); }
  static double sum(V v) { return lanes_sum<OpsAvx2>(v); }
  static double hmin(V v) { return lanes_min<OpsAvx2>(v); }
  static double hmax(V v) { return lanes_max<OpsAvx2>(v); }
  typedef std::uint32_t U __attribute__((vector_size(32)));
  typedef std::int32_t S __attribute__((vector_size(32)));
  static constexpr std::size_t lanes32 = 8;
  static U gather32(const std::uint32_t* base, U idx, S live) {
    return reinterpret_cast<U>(_mm256_mask_i32gather_epi32(_mm256_set1_epi32(-1), reinterpret_cast<const int*>(base),
                                                           reinterpret_cast<__m256i>(idx),
                                                           reinterpret_cast<__m256i>(live), 4));
  }
  static unsigned mask32(S m) {
    return static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(reinterpret_cast<__m256i>(m))));
  }
  // The corners of 4 triangles t[0..12) from V, one triangle per lane:
  // p[3 c + j] = coordinate j of corner c. Each vertex is read as its (x, y)
  // pair and its z (never past its three doubles); lanes 0, 2 and 1, 3 are
  // paired in the two 128-bit halves, and one unpack per coordinate makes the
  // lanes 0 1 2 3.
  template <class I>
  [[gnu::always_inline]] static void corners(const double* Vx, const I* t, V* p) {
    for (int c = 0; c < 3; ++c) {
      const double* q0 = vertex_at(Vx, t[c]);
      const double* q1 = vertex_at(Vx, t[3 + c]);
      const double* q2 = vertex_at(Vx, t[6 + c]);
      const double* q3 = vertex_at(Vx, t[9 + c]);
      const V xy02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q0)), _mm_loadu_pd(q2), 1);
      const V xy13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q1)), _mm_loadu_pd(q3), 1);
      const V z02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_sd(q0 + 2)), _mm_load_sd(q2 + 2), 1);
      const V z13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_sd(q1 + 2)), _mm_load_sd(q3 + 2), 1);
      p[3 * c] = _mm256_unpacklo_pd(xy02, xy13);
      p[3 * c + 1] = _mm256_unpackhi_pd(xy02, xy13);
      p[3 * c + 2] = _mm256_unpacklo_pd(z02, z13);
    }
  }
};

}  // namespace

bool fused_block_avx2(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block<OpsAvx2>(V, nv, tb, n, in, shell, out, ent);
}
bool fused_block_avx2(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block<OpsAvx2>(V, nv, tb, n, in, shell, out, ent);
}
void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block<OpsAvx2>(in, shell, out); }
void box_scan_avx2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_body<4>(V, v0, v1, lo, hi, finite);  // twelve doubles: three AVX2 registers a value
}
std::size_t edge_check_avx2(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_body<OpsAvx2>(in, flagged);
}

}  // namespace detail
}  // namespace rotkit::geometry
#endif
