// The mass, edge, box and fused kernels for AVX-512 F + DQ + VL (eight double lanes, sixteen 32-bit); this file
// alone is compiled with -mavx512f -mavx512dq -mavx512vl -mfma (native/CMakeLists.txt) and runs only where the
// CPU has them.
#if defined(__x86_64__)
#include <immintrin.h>

#include "mass_kernel_body.hpp"

namespace rotkit::geometry {
namespace detail {
namespace {

struct OpsAvx512 {
  using V = __m512d;
  static constexpr std::size_t width = 8;
  static V set1(double x) { return _mm512_set1_pd(x); }
  static V load(const double* p) { return _mm512_load_pd(p); }
  static void store(double* p, V v) { _mm512_store_pd(p, v); }
  static V sqrt(V v) { return _mm512_sqrt_pd(v); }
  static V min(V a, V b) { return _mm512_min_pd(a, b); }
  static V max(V a, V b) { return _mm512_max_pd(a, b); }
  static unsigned mask_le(V a, V b) { return static_cast<unsigned>(_mm512_cmp_pd_mask(a, b, _CMP_LE_OQ)); }
  // min(m, a <= b ? inf : v) and max(m, a <= b ? -inf : v), as masked operations
  static V min_unless_le(V m, V a, V b, V v) {
    return _mm512_mask_min_pd(m, _mm512_cmp_pd_mask(a, b, _CMP_NLE_UQ), m, v);
  }
  static V max_unless_le(V m, V a, V b, V v) {
    return _mm512_mask_max_pd(m, _mm512_cmp_pd_mask(a, b, _CMP_NLE_UQ), m, v);
  }
  static double sum(V v) { return lanes_sum<OpsAvx512>(v); }
  static double hmin(V v) { return lanes_min<OpsAvx512>(v); }
  static double hmax(V v) { return lanes_max<OpsAvx512>(v); }
  typedef std::uint32_t U __attribute__((vector_size(64)));
  typedef std::int32_t S __attribute__((vector_size(64)));
  static constexpr bool kRows = false;  // the edge check gathers (no row loads)
  static constexpr std::size_t lanes32 = 16;
  static U gather32(const std::uint32_t* base, U idx, S live) {
    const __mmask16 m = _mm512_test_epi32_mask(reinterpret_cast<__m512i>(live), reinterpret_cast<__m512i>(live));
    return reinterpret_cast<U>(
        _mm512_mask_i32gather_epi32(_mm512_set1_epi32(-1), m, reinterpret_cast<__m512i>(idx), base, 4));
  }
  static unsigned mask32(S m) {
    return _mm512_test_epi32_mask(reinterpret_cast<__m512i>(m), reinterpret_cast<__m512i>(m));
  }
};

// The indices of 8 triangles t[0..24) as three vectors of their corners a, b
// and c, as unsigned 64-bit lanes (a negative index becomes huge).
inline void load_indices(const std::int64_t* t, __m512i& a, __m512i& b, __m512i& c) {
  const __m512i r0 = _mm512_loadu_si512(t), r1 = _mm512_loadu_si512(t + 8), r2 = _mm512_loadu_si512(t + 16);
  // Lanes 0-5 (a) or 0-4 (b, c) from r0:r1, the rest from r2.
  const __m512i a01 = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), a2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i b01 = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), b2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i c01 = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), c2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  a = _mm512_permutex2var_epi64(_mm512_permutex2var_epi64(r0, a01, r1), a2, r2);
  b = _mm512_permutex2var_epi64(_mm512_permutex2var_epi64(r0, b01, r1), b2, r2);
  c = _mm512_permutex2var_epi64(_mm512_permutex2var_epi64(r0, c01, r1), c2, r2);
}
inline void load_indices(const std::int32_t* t, __m512i& a, __m512i& b, __m512i& c) {
  const __m512i r0 = _mm512_loadu_si512(t), r1 = _mm512_castsi256_si512(_mm256_loadu_si256(
                                                    reinterpret_cast<const __m256i*>(t + 16)));
  const auto pick = [&](int first) {  // t[first], t[first + 3], ..., zero-extended (as unsigned)
    const __m512i idx = _mm512_setr_epi32(first, first + 3, first + 6, first + 9, first + 12, first + 15, first + 18,
                                          first + 21, 0, 0, 0, 0, 0, 0, 0, 0);
    return _mm512_cvtepu32_epi64(_mm512_castsi512_si256(_mm512_permutex2var_epi32(r0, idx, r1)));
  };
  a = pick(0);
  b = pick(1);
  c = pick(2);
}

// The corners of 8 triangles from V, one triangle per lane: p[3 c + j] =
// coordinate j of corner c. Each corner is one masked load of its three
// doubles (never past them), and the 8 x 4 of a corner are transposed.
template <class I>
[[gnu::always_inline]] inline void load_corners(const double* V, const I* t, __m512d* p) {
  const __m512i xs = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), zs = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  for (int corner = 0; corner < 3; ++corner) {
    const auto at = [&](int lane) {
      return _mm256_maskz_loadu_pd(0x7, V + 3 * static_cast<std::size_t>(t[3 * lane + corner]));
    };
    const auto pair = [&](int lane) { return _mm512_insertf64x4(_mm512_castpd256_pd512(at(lane)), at(lane + 4), 1); };
    const __m512d q0 = pair(0), q1 = pair(1), q2 = pair(2), q3 = pair(3);  // (x y z 0) of lanes k, k + 4
    const __m512d lo01 = _mm512_unpacklo_pd(q0, q1), lo23 = _mm512_unpacklo_pd(q2, q3);  // x and z
    const __m512d hi01 = _mm512_unpackhi_pd(q0, q1), hi23 = _mm512_unpackhi_pd(q2, q3);  // y
    p[3 * corner] = _mm512_permutex2var_pd(lo01, xs, lo23);
    p[3 * corner + 1] = _mm512_permutex2var_pd(hi01, xs, hi23);
    p[3 * corner + 2] = _mm512_permutex2var_pd(lo01, zs, lo23);
  }
}

// The fused kernel (mass_kernel.hpp): per 8 triangles, the indices sorted
// (lo < mi < hi, as unsigned) in lanes with the parity of the sort, as
// gather_and_file does it one triangle at a time, then the corners and the
// integrals (add_triangles).
template <bool kShell, bool kScaled, class I>
bool fused_body512(const double* V, std::size_t nv, const I* tb, std::size_t n, const MassBlockIn& in, MassBlockOut& out,
                EdgeEntries* ent) {
  LaneSums<OpsAvx512> s;
  const __m512i last = _mm512_set1_epi64(static_cast<long long>(nv - 1));
  const __m256i one = _mm256_set1_epi32(1);
  for (std::size_t k = 0; k < n; k += 8) {
    const I* t = tb + 3 * k;
    __m512i a, b, c;
    load_indices(t, a, b, c);
    const __mmask8 s1 = _mm512_cmpgt_epu64_mask(a, b);
    const __m512i lo1 = _mm512_min_epu64(a, b), mi1 = _mm512_max_epu64(a, b);
    const __mmask8 s2 = _mm512_cmpgt_epu64_mask(mi1, c);
    const __m512i hi = _mm512_max_epu64(mi1, c), mi2 = _mm512_min_epu64(mi1, c);
    if (_mm512_cmpgt_epu64_mask(hi, last)) return false;
    if (ent) {
      const __mmask8 s3 = _mm512_cmpgt_epu64_mask(lo1, mi2);
      const __m512i lo = _mm512_min_epu64(lo1, mi2), mi = _mm512_max_epu64(lo1, mi2);
      const __mmask8 repeated = _mm512_cmpeq_epu64_mask(lo, mi) | _mm512_cmpeq_epu64_mask(mi, hi);
      const __m256i par = _mm256_maskz_mov_epi32(static_cast<__mmask8>(s1 ^ s2 ^ s3), one);
      const __m256i mi32 = _mm512_cvtepi64_epi32(mi);
      const __m256i m2 = _mm256_slli_epi32(mi32, 1), h2 = _mm256_slli_epi32(_mm512_cvtepi64_epi32(hi), 1);
      const __m512i e0 = _mm512_cvtepu32_epi64(_mm256_or_si256(m2, par));
      const __m512i e1 = _mm512_cvtepu32_epi64(_mm256_or_si256(h2, _mm256_xor_si256(par, one)));
      const __m256i lo32 = _mm256_mask_mov_epi32(_mm512_cvtepi64_epi32(lo), repeated, _mm256_set1_epi32(-1));
      _mm256_store_si256(reinterpret_cast<__m256i*>(ent->lo + k), lo32);
      _mm256_store_si256(reinterpret_cast<__m256i*>(ent->mi + k), mi32);
      _mm256_store_si256(reinterpret_cast<__m256i*>(ent->e2 + k), _mm256_or_si256(h2, par));
      _mm512_store_si512(ent->e01 + k, _mm512_or_si512(e0, _mm512_slli_epi64(e1, 32)));
    }
    __m512d p[9];
    load_corners(V, t, p);
    add_triangles<OpsAvx512, kShell, kScaled>(p, 0xFFu, in.ref, in.scale, s);
  }
  s.finish(out);
  return true;
}

template <class I>
bool fused_block512(const double* V, std::size_t nv, const I* tb, std::size_t n, const MassBlockIn& in, bool shell,
                 MassBlockOut& out, EdgeEntries* ent) {
  if (shell)
    return in.scale == 1.0 ? fused_body512<true, false>(V, nv, tb, n, in, out, ent)
                           : fused_body512<true, true>(V, nv, tb, n, in, out, ent);
  return in.scale == 1.0 ? fused_body512<false, false>(V, nv, tb, n, in, out, ent)
                         : fused_body512<false, true>(V, nv, tb, n, in, out, ent);
}

}  // namespace

bool fused_block_avx512(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                        bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block512(V, nv, tb, n, in, shell, out, ent);
}
bool fused_block_avx512(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                        bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block512(V, nv, tb, n, in, shell, out, ent);
}
void box_scan_avx512(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_body<8>(V, v0, v1, lo, hi, finite);  // 24 doubles: three AVX-512 registers a value
}

void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out) {
  mass_block<OpsAvx512>(in, shell, out);
}
std::size_t edge_check_avx512(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_body<OpsAvx512>(in, flagged);
}

}  // namespace detail
}  // namespace rotkit::geometry
#endif
