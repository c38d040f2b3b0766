// The mass kernel for AVX2 + FMA (four lanes); this file alone is compiled
// with -mavx2 -mfma (native/CMakeLists.txt) and runs only where the CPU has them.
#if defined(__x86_64__)
#include <immintrin.h>

#include "mass_kernel_body.hpp"

namespace rotkit {
namespace detail {
namespace {

struct OpsAvx2 {
  using V = __m256d;
  static constexpr std::size_t width = 4;
  static V set1(double x) { return _mm256_set1_pd(x); }
  static V load(const double* p) { return _mm256_load_pd(p); }
  static void store(double* p, V v) { _mm256_store_pd(p, v); }
  static V sqrt(V v) { return _mm256_sqrt_pd(v); }
  static V max(V a, V b) { return _mm256_max_pd(a, b); }
  static V abs(V v) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), v); }
  static unsigned mask_le(V a, V b) { return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LE_OQ))); }
  static double sum(V v) { return lanes_sum<OpsAvx2>(v); }
  static double hmax(V v) { return lanes_max<OpsAvx2>(v); }
};

}  // namespace

void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block<OpsAvx2>(in, shell, out); }

}  // namespace detail
}  // namespace rotkit
#endif
