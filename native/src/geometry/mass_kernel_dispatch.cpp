// The run-time choice of mass_properties' kernels: which instruction set this
// CPU runs (once, on first use), and so which of mass_kernel_<isa>.cpp's
// kernels the sweep calls. Compiled for the x86-64 baseline like the rest of
// the core; only the kernels themselves are built with -mavx2 / -mavx512*.
// A new kernel is declared in mass_kernel.hpp, defined
// in its mass_kernel_<isa>.cpp and chosen here.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "mass_kernel.hpp"

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace rotkit::geometry {
namespace detail {
namespace {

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

// The CPU's choice, capped by ROTKIT_MASS_ISA (sse2 or avx2; anything else: no cap).
Isa capped(Isa i) {
  const char* cap = std::getenv("ROTKIT_MASS_ISA");
  if (!cap) return i;
  if (std::strcmp(cap, "sse2") == 0) return Isa::sse2;
  if (std::strcmp(cap, "avx2") == 0 && i == Isa::avx512) return Isa::avx2;
  return i;
}

Isa isa() {
  static const Isa i = capped(choose());
  return i;
}

std::atomic<bool> fused_enabled{true};

}  // namespace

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

void set_fused_kernels(bool enabled) { fused_enabled = enabled; }

template <class I>
FusedKernel<I> fused_kernel() {
#if defined(__x86_64__)
  if (!fused_enabled) return nullptr;
  const Isa i = isa();
  if (i == Isa::avx512) return fused_block_avx512;  // the overload for I
  if (i == Isa::avx2) return fused_block_avx2;
#endif
  return fused_enabled ? static_cast<FusedKernel<I>>(fused_block_sse2) : nullptr;
}
template FusedKernel<std::int32_t> fused_kernel<std::int32_t>();
template FusedKernel<std::int64_t> fused_kernel<std::int64_t>();

const char* mass_kernel_name() {
  const Isa i = isa();
  return i == Isa::avx512 ? "avx512" : i == Isa::avx2 ? "avx2" : "sse2";
}

// Off x86-64 the wider kernels' names (which tests call directly) are the
// baseline kernel, and isa() never picks them.
#if !defined(__x86_64__)
void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out) {
  mass_block_sse2(in, shell, out);
}
void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out) {
  mass_block_sse2(in, shell, out);
}
std::size_t edge_check_avx2(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_sse2(in, flagged);
}
std::size_t edge_check_avx512(const EdgeCheckIn& in, std::uint32_t* flagged) {
  return edge_check_sse2(in, flagged);
}
bool fused_block_avx2(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block_sse2(V, nv, tb, n, in, shell, out, ent);
}
bool fused_block_avx2(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block_sse2(V, nv, tb, n, in, shell, out, ent);
}
bool fused_block_avx512(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                        bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block_sse2(V, nv, tb, n, in, shell, out, ent);
}
bool fused_block_avx512(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                        bool shell, MassBlockOut& out, EdgeEntries* ent) {
  return fused_block_sse2(V, nv, tb, n, in, shell, out, ent);
}
void box_scan_avx2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_sse2(V, v0, v1, lo, hi, finite);
}
void box_scan_avx512(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_sse2(V, v0, v1, lo, hi, finite);
}
#endif

}  // namespace detail
}  // namespace rotkit::geometry
