// The mass and edge kernels for the x86-64 baseline (SSE2, two double lanes,
// four 32-bit), plus the run-time choice of kernels. Elsewhere: one lane, plain doubles.
#include <atomic>
#include <cmath>

#include "mass_kernel_body.hpp"

#if defined(__x86_64__)
#include <cpuid.h>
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
  static constexpr std::size_t lanes32 = 4;
  static U gather32(const std::uint32_t* base, U idx, S live) { return gather32_lanes<OpsSse2>(base, idx, live); }
  static unsigned mask32(S m) {
    return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(reinterpret_cast<__m128i>(m))));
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
  static constexpr std::size_t lanes32 = 4;
  static U gather32(const std::uint32_t* base, U idx, S live) { return gather32_lanes<OpsScalar>(base, idx, live); }
  static unsigned mask32(S m) { return mask32_lanes<OpsScalar>(m); }
};
using OpsBase = OpsScalar;
#endif

enum class Isa { sse2, avx2, avx512 };

// The instruction sets the CPU has and the OS saves the registers of, read with
// CPUID and XGETBV directly: __builtin_cpu_supports needs libgcc's __cpu_model,
// which the runtime of zig's clang (the manylinux_2_28 wheels) does not provide.
Isa choose() {
#if defined(__x86_64__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return Isa::sse2;
  const bool fma = c & (1u << 12), osxsave = c & (1u << 27), avx = c & (1u << 28);
  if (!osxsave || !avx) return Isa::sse2;
  unsigned xcr0 = 0, xcr0_hi = 0;
  __asm__("xgetbv" : "=a"(xcr0), "=d"(xcr0_hi) : "c"(0));
  if ((xcr0 & 0x6u) != 0x6u || !__get_cpuid_count(7, 0, &a, &b, &c, &d)) return Isa::sse2;  // XMM, YMM state
  const bool avx2 = b & (1u << 5), avx512f = b & (1u << 16), avx512dq = b & (1u << 17), avx512vl = b & (1u << 31);
  const bool zmm_state = (xcr0 & 0xe0u) == 0xe0u;  // opmask, upper ZMM0-15, ZMM16-31
  if (zmm_state && avx512f && avx512dq && avx512vl && fma) return Isa::avx512;
  if (avx2 && fma) return Isa::avx2;
#endif
  return Isa::sse2;
}

Isa isa() {
  static const Isa i = choose();
  return i;
}

}  // namespace

void mass_block_sse2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block<OpsBase>(in, shell, out); }

std::size_t edge_check_sse2(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_body<OpsBase>(in, flagged);
}

void box_scan_sse2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_body<2>(V, v0, v1, lo, hi, finite);  // six doubles: three SSE2 registers a value
}

MassKernel mass_kernel() {
  const Isa i = isa();
  return i == Isa::avx512 ? mass_block_avx512 : i == Isa::avx2 ? mass_block_avx2 : mass_block_sse2;
}

EdgeKernel edge_kernel() {
  const Isa i = isa();
  return i == Isa::avx512 ? edge_check_avx512 : i == Isa::avx2 ? edge_check_avx2 : edge_check_sse2;
}

BoxKernel box_kernel() {
  const Isa i = isa();
  return i == Isa::avx512 ? box_scan_avx512 : i == Isa::avx2 ? box_scan_avx2 : box_scan_sse2;
}

namespace {
std::atomic<bool> fused_enabled{true};
}  // namespace

void set_fused_kernels(bool enabled) { fused_enabled = enabled; }

template <class I>
FusedKernel<I> fused_kernel() {
#if defined(__x86_64__)
  if (isa() == Isa::avx512 && fused_enabled) return fused_block_avx512;  // the overload for I
#endif
  return nullptr;
}
template FusedKernel<std::int32_t> fused_kernel<std::int32_t>();
template FusedKernel<std::int64_t> fused_kernel<std::int64_t>();

const char* mass_kernel_name() {
  const Isa i = isa();
  return i == Isa::avx512 ? "avx512" : i == Isa::avx2 ? "avx2" : "sse2";
}

#if !defined(__x86_64__)
void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block_sse2(in, shell, out); }
void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out) { mass_block_sse2(in, shell, out); }
std::size_t edge_check_avx2(const EdgeCheckIn& in, std::uint32_t* flagged) { return edge_check_sse2(in, flagged); }
std::size_t edge_check_avx512(const EdgeCheckIn& in, std::uint32_t* flagged) { return edge_check_sse2(in, flagged); }
void box_scan_avx2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_sse2(V, v0, v1, lo, hi, finite);
}
void box_scan_avx512(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_sse2(V, v0, v1, lo, hi, finite);
}
#endif

}  // namespace detail
}  // namespace rotkit
