// The mass, edge, box and fused kernels for AVX2 + FMA (four double lanes, eight 32-bit); this file alone is compiled
// with -mavx2 -mfma (native/CMakeLists.txt) and runs only where the CPU has them.
#if defined(__x86_64__)
#include <immintrin.h>

#include "mass_kernel_body.hpp"

namespace rotkit::geometry {
namespace detail {
namespace {

// The indices of 8 triangles, t[0..24) in three registers r0 r1 r2 of eight
// 32-bit values, as the vectors of their corners a, b and c.
inline void split_corners(__m256i r0, __m256i r1, __m256i r2, __m256i& a, __m256i& b, __m256i& c) {
  // a: t0 t3 t6 (r0 0 3 6) | t9 t12 t15 (r1 1 4 7) | t18 t21 (r2 2 5)
  const __m256i a0 = _mm256_permutevar8x32_epi32(r0, _mm256_setr_epi32(0, 3, 6, 0, 0, 0, 0, 0));
  const __m256i a1 = _mm256_permutevar8x32_epi32(r1, _mm256_setr_epi32(0, 0, 0, 1, 4, 7, 0, 0));
  const __m256i a2 = _mm256_permutevar8x32_epi32(r2, _mm256_setr_epi32(0, 0, 0, 0, 0, 0, 2, 5));
  a = _mm256_blend_epi32(_mm256_blend_epi32(a0, a1, 0x38), a2, 0xC0);
  // b: t1 t4 t7 (r0 1 4 7) | t10 t13 (r1 2 5) | t16 t19 t22 (r2 0 3 6)
  const __m256i b0 = _mm256_permutevar8x32_epi32(r0, _mm256_setr_epi32(1, 4, 7, 0, 0, 0, 0, 0));
  const __m256i b1 = _mm256_permutevar8x32_epi32(r1, _mm256_setr_epi32(0, 0, 0, 2, 5, 0, 0, 0));
  const __m256i b2 = _mm256_permutevar8x32_epi32(r2, _mm256_setr_epi32(0, 0, 0, 0, 0, 0, 3, 6));
  b = _mm256_blend_epi32(_mm256_blend_epi32(b0, b1, 0x18), b2, 0xE0);
  // c: t2 t5 (r0 2 5) | t8 t11 t14 (r1 0 3 6) | t17 t20 t23 (r2 1 4 7)
  const __m256i c0 = _mm256_permutevar8x32_epi32(r0, _mm256_setr_epi32(2, 5, 0, 0, 0, 0, 0, 0));
  const __m256i c1 = _mm256_permutevar8x32_epi32(r1, _mm256_setr_epi32(0, 0, 0, 3, 6, 0, 0, 0));
  const __m256i c2 = _mm256_permutevar8x32_epi32(r2, _mm256_setr_epi32(0, 0, 0, 0, 0, 1, 4, 7));
  c = _mm256_blend_epi32(_mm256_blend_epi32(c0, c1, 0x1C), c2, 0xE0);
}

// 24 indices t[0..24) as three registers of eight 32-bit values; false if any
// has bits past the low 32 (negative or >= 2^32: out of range, as nv < 2^31).
inline bool load24(const std::int32_t* t, __m256i& r0, __m256i& r1, __m256i& r2) {
  r0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t));
  r1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t + 8));
  r2 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t + 16));
  return true;
}
inline bool load24(const std::int64_t* t, __m256i& r0, __m256i& r1, __m256i& r2) {
  __m256i q[6];
  for (int i = 0; i < 6; ++i) q[i] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t + 4 * i));
  const __m256i high = _mm256_set1_epi64x(static_cast<long long>(0xFFFFFFFF00000000ull));
  const __m256i any = _mm256_or_si256(_mm256_or_si256(_mm256_or_si256(q[0], q[1]), _mm256_or_si256(q[2], q[3])),
                                      _mm256_or_si256(q[4], q[5]));
  if (!_mm256_testz_si256(any, high)) return false;
  const __m256i lows = _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0);
  const auto pack = [&](__m256i x, __m256i y) {
    return _mm256_permute2x128_si256(_mm256_permutevar8x32_epi32(x, lows), _mm256_permutevar8x32_epi32(y, lows),
                                     0x20);
  };
  r0 = pack(q[0], q[1]);
  r1 = pack(q[2], q[3]);
  r2 = pack(q[4], q[5]);
  return true;
}

// The index pass (index_pass_scalar's results) 8 triangles at a time, in
// 32-bit lanes: the unsigned sort by min/max, the comparisons' parity, the
// entries.
template <class I>
bool index_pass_avx2(const I* tb, std::size_t n, std::size_t nv, EdgeEntries* ent) {
  const __m256i sign = _mm256_set1_epi32(static_cast<int>(0x80000000u));
  const auto gt = [&](__m256i x, __m256i y) {  // x > y as unsigned
    return _mm256_cmpgt_epi32(_mm256_xor_si256(x, sign), _mm256_xor_si256(y, sign));
  };
  const __m256i last = _mm256_set1_epi32(static_cast<int>(nv - 1));  // nv < 2^31
  const __m256i one = _mm256_set1_epi32(1);
  __m256i bad = _mm256_setzero_si256();
  for (std::size_t k = 0; k < n; k += 8) {
    __m256i r0, r1, r2, a, b, c;
    if (!load24(tb + 3 * k, r0, r1, r2)) return false;
    split_corners(r0, r1, r2, a, b, c);
    const __m256i lo1 = _mm256_min_epu32(a, b), mi1 = _mm256_max_epu32(a, b);
    const __m256i hi = _mm256_max_epu32(mi1, c), mi2 = _mm256_min_epu32(mi1, c);
    bad = _mm256_or_si256(bad, gt(hi, last));
    if (!ent) continue;
    const __m256i s1 = gt(a, b), s2 = gt(mi1, c), s3 = gt(lo1, mi2);
    const __m256i lo = _mm256_min_epu32(lo1, mi2), mi = _mm256_max_epu32(lo1, mi2);
    const __m256i repeated = _mm256_or_si256(_mm256_cmpeq_epi32(lo, mi), _mm256_cmpeq_epi32(mi, hi));
    const __m256i par = _mm256_and_si256(_mm256_xor_si256(_mm256_xor_si256(s1, s2), s3), one);
    const __m256i m2 = _mm256_slli_epi32(mi, 1), h2 = _mm256_slli_epi32(hi, 1);
    const __m256i e0 = _mm256_or_si256(m2, par), e1 = _mm256_or_si256(h2, _mm256_xor_si256(par, one));
    _mm256_store_si256(reinterpret_cast<__m256i*>(ent->lo + k), _mm256_or_si256(lo, repeated));
    _mm256_store_si256(reinterpret_cast<__m256i*>(ent->mi + k), mi);
    _mm256_store_si256(reinterpret_cast<__m256i*>(ent->e2 + k), _mm256_or_si256(h2, par));
    const __m256i l = _mm256_unpacklo_epi32(e0, e1), h = _mm256_unpackhi_epi32(e0, e1);  // 0 1 4 5, 2 3 6 7
    _mm256_store_si256(reinterpret_cast<__m256i*>(ent->e01 + k), _mm256_permute2x128_si256(l, h, 0x20));
    _mm256_store_si256(reinterpret_cast<__m256i*>(ent->e01 + k + 4), _mm256_permute2x128_si256(l, h, 0x31));
  }
  return _mm256_testz_si256(bad, bad);
}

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
  // The edge check's rows: 8 entries each of 8 vertices, transposed so x[j]
  // holds entry j of every vertex (mass_kernel_body.hpp's edge_check_body).
  static constexpr bool kRows = true;
  static void rows(const std::uint32_t* const* row, U* x) {
    __m256i r[8], t[8], u[8];
    for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row[i]));
    for (int i = 0; i < 8; i += 2) {
      t[i] = _mm256_unpacklo_epi32(r[i], r[i + 1]);
      t[i + 1] = _mm256_unpackhi_epi32(r[i], r[i + 1]);
    }
    for (int i = 0; i < 8; i += 4) {
      u[i] = _mm256_unpacklo_epi64(t[i], t[i + 2]);
      u[i + 1] = _mm256_unpackhi_epi64(t[i], t[i + 2]);
      u[i + 2] = _mm256_unpacklo_epi64(t[i + 1], t[i + 3]);
      u[i + 3] = _mm256_unpackhi_epi64(t[i + 1], t[i + 3]);
    }
    for (int j = 0; j < 4; ++j) {
      x[j] = reinterpret_cast<U>(_mm256_permute2x128_si256(u[j], u[j + 4], 0x20));
      x[j + 4] = reinterpret_cast<U>(_mm256_permute2x128_si256(u[j], u[j + 4], 0x31));
    }
  }
  static U gather32(const std::uint32_t* base, U idx, S live) {
    return reinterpret_cast<U>(_mm256_mask_i32gather_epi32(_mm256_set1_epi32(-1), reinterpret_cast<const int*>(base),
                                                           reinterpret_cast<__m256i>(idx),
                                                           reinterpret_cast<__m256i>(live), 4));
  }
  static unsigned mask32(S m) {
    return static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(reinterpret_cast<__m256i>(m))));
  }
  template <class I>
  static bool index_pass(const I* tb, std::size_t n, std::size_t nv, EdgeEntries* ent) {
    return index_pass_avx2(tb, n, nv, ent);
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
