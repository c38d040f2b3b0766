// The inner loop of mass_properties: the integrals of one block of triangles,
// written once over a SIMD width and compiled per instruction set
// (mass_kernel_*.cpp), chosen at run time by mass_kernel(). Private to
// src/geometry.
#pragma once

#include <cstddef>

namespace rotkit {
namespace detail {

// At most this many triangles per block.
constexpr std::size_t kMassBlock = 256;

// One block in structure-of-arrays form: soa[j][k] is coordinate j of
// triangle k, j = a.x a.y a.z b.x b.y b.z c.x c.y c.z (absolute positions),
// n triangles, padded with copies of ref up to a multiple of 8 (the padding
// adds nothing to the sums and is not counted degenerate).
struct MassBlockIn {
  alignas(64) double soa[9][kMassBlock];
  std::size_t n = 0;
  double ref[3] = {0.0, 0.0, 0.0};
};

// The block's sums about ref (x = p - ref), see mass_properties.cpp:
//   m[0] weight, m[1..3] weight * s, m[4..9] second moments, m[10] the other
//   measure, with weight = det(a, b, c) (solid) or 2 * area (shell);
// extent: max |x_i| over all corners; degenerate: triangles with
// |e1 x e2| <= 1e-12 |e1| |e2| (among the n).
struct MassBlockOut {
  double m[11];
  double extent;
  std::size_t degenerate;
};

using MassKernel = void (*)(const MassBlockIn& in, bool shell, MassBlockOut& out);

// The widest kernel this CPU runs (SSE2, AVX2 + FMA or AVX-512).
MassKernel mass_kernel();
// Its name, for benchmarks: "sse2", "avx2" or "avx512".
const char* mass_kernel_name();

// Per instruction set (defined in mass_kernel_<isa>.cpp).
void mass_block_sse2(const MassBlockIn& in, bool shell, MassBlockOut& out);
void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out);
void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out);

}  // namespace detail
}  // namespace rotkit
