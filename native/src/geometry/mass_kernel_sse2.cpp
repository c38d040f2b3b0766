// The mass kernel for the x86-64 baseline (SSE2, two lanes), plus the run-time
// choice of kernel. Elsewhere: one lane, plain doubles.
#include <cmath>

#include "mass_kernel_body.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace rotkit {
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
  static V max(V a, V b) { return _mm_max_pd(a, b); }
  static V abs(V v) { return _mm_andnot_pd(_mm_set1_pd(-0.0), v); }
  static unsigned mask_le(V a, V b) { return static_cast<unsigned>(_mm_movemask_pd(_mm_cmple_pd(a, b))); }
  static double sum(V v) { return lanes_sum<OpsSse2>(v); }
  static double hmax(V v) { return lanes_max<OpsSse2>(v); }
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
  static V max(V a, V b) { return a < b ? b : a; }
  static V abs(V v) { return std::abs(v); }
  static unsigned mask_le(V a, V b) { return a <= b; }
  static double sum(V v) { return v; }
  static double hmax(V v) { return v; }
};
using OpsBase = OpsScalar;
#endif

MassKernel choose() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return mass_block_avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return mass_block_avx2;
#endif
  return mass_block_sse2;
}

}  // namespace

void mass_block_sse2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block<OpsBase>(in, shell, out); }

MassKernel mass_kernel() {
  static const MassKernel k = choose();
  return k;
}

const char* mass_kernel_name() {
  const MassKernel k = mass_kernel();
  return k == mass_block_avx512 ? "avx512" : k == mass_block_avx2 ? "avx2" : "sse2";
}

#if !defined(__x86_64__)
void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block_sse2(in, shell, out); }
void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block_sse2(in, shell, out); }
#endif

}  // namespace detail
}  // namespace rotkit
