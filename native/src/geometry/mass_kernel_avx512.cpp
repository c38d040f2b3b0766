// The mass and edge kernels for AVX-512 F + DQ (eight double lanes, sixteen 32-bit); this file alone is compiled
// with -mavx512f -mavx512dq -mfma (native/CMakeLists.txt) and runs only where the CPU has them.
#if defined(__x86_64__)
#include <immintrin.h>

#include "mass_kernel_body.hpp"

namespace rotkit {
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
  static V select_le(V a, V b, V x, V y) { return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_LE_OQ), y, x); }
  static double sum(V v) { return lanes_sum<OpsAvx512>(v); }
  static double hmin(V v) { return lanes_min<OpsAvx512>(v); }
  static double hmax(V v) { return lanes_max<OpsAvx512>(v); }
  typedef std::uint32_t U __attribute__((vector_size(64)));
  typedef std::int32_t S __attribute__((vector_size(64)));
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

}  // namespace

void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out) {
  mass_block<OpsAvx512>(in, shell, out);
}
std::size_t edge_check_avx512(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_body<OpsAvx512>(in, flagged);
}

}  // namespace detail
}  // namespace rotkit
#endif
