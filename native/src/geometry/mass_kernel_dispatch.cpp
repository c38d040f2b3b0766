// The run-time choice of mass_properties' kernels: which instruction set this
// CPU runs (once, on first use), and so which of mass_kernel_<isa>.cpp's
// kernels the sweep calls. Compiled for the x86-64 baseline like the rest of
// the core; only the kernels themselves are built with -mavx2 / -mavx512*.
// A new kernel (say a fused AVX2 one) is declared in mass_kernel.hpp, defined
// in its mass_kernel_<isa>.cpp and chosen here.
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "mass_kernel.hpp"

namespace rotkit::geometry {
namespace detail {
namespace {

enum class Isa { sse2, avx2, avx512 };

Isa choose() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl"))
    return Isa::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Isa::avx2;
#endif
  return Isa::sse2;
}

Isa isa() {
  static const Isa i = choose();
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
void box_scan_avx2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_sse2(V, v0, v1, lo, hi, finite);
}
void box_scan_avx512(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  box_scan_sse2(V, v0, v1, lo, hi, finite);
}
#endif

}  // namespace detail
}  // namespace rotkit::geometry
