// The inner loops of mass_properties: the integrals of one block of triangles
// and the edge check of a run of vertices, written once over a SIMD width
// (mass_kernel_body.hpp) and compiled per instruction set
// (mass_kernel_<isa>.cpp); mass_kernel_dispatch.cpp chooses among them at run
// time (mass_kernel(), edge_kernel(), ...). Private to src/geometry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace rotkit::geometry {
namespace detail {

// At most this many triangles per block.
constexpr std::size_t kMassBlock = 256;

// One block in structure-of-arrays form: soa[j][k] is coordinate j of
// triangle k, j = a.x a.y a.z b.x b.y b.z c.x c.y c.z (absolute positions),
// n >= 1 triangles, padded up to a multiple of 8 with triangles whose three
// corners are all the first triangle's first corner (the padding adds nothing
// to the sums or the bounding box and is not counted degenerate).
struct MassBlockIn {
  alignas(64) double soa[9][kMassBlock];
  std::size_t n = 0;
  double ref[3] = {0.0, 0.0, 0.0};
  double scale = 1.0;  // a power of two: x = (p - ref) * scale, so tiny or huge meshes neither under- nor overflow
};

// The block's sums about ref (x = (p - ref) * scale), see mass_properties.cpp:
//   m[0] weight, m[1..3] weight * s, m[4..9] second moments, m[10] the other
//   measure, with weight = det(a, b, c) (solid) or 2 * area (shell);
// lo, hi: the bounding box of the corners of the triangles that are not
// degenerate (absolute positions; lo = +inf, hi = -inf if none); degenerate:
// triangles with |e1 x e2| <= 1e-12 |e1| |e2| (among the n).
struct MassBlockOut {
  double m[11];
  double lo[3], hi[3];
  std::size_t degenerate;
};

using MassKernel = void (*)(const MassBlockIn& in, bool shell, MassBlockOut& out);

// Edge entries kept per vertex and part in the sweep's slot tables; a vertex's
// entries past these go to the part's overflow list.
constexpr std::size_t kEdgeSlots = 8;

// A run of vertices [v0, v1) for the edge check. An edge entry is
// (larger vertex << 1) | (1 if the edge runs larger -> smaller), filed under
// its smaller vertex v: part 0's at slots[8 v + i], part 1's at
// slots[stride + 8 v + i], for i below that part's count at v (at most
// kEdgeSlots of them). count1 is null when there is one part.
struct EdgeCheckIn {
  const std::uint32_t* slots = nullptr;
  std::size_t stride = 0;  // kEdgeSlots * (number of vertices); the highest index read < 2^31
  const std::uint32_t* count0 = nullptr;
  const std::uint32_t* count1 = nullptr;
  std::size_t v0 = 0, v1 = 0;
};

// Writes to flagged (room for v1 - v0) every vertex of the run whose entries
// are not exactly pairs (u << 1, u << 1 | 1) with u distinct -- each edge used
// once in each direction -- or which has more than kEdgeSlots entries, or which
// the vector part did not reach; returns how many. Unflagged vertices are known
// good; flagged ones are tallied one edge at a time by the caller.
using EdgeKernel = std::size_t (*)(const EdgeCheckIn& in, std::uint32_t* flagged);

// The sweep's edge entries of a block of triangles, as a fused kernel gives
// them (see mass_properties.cpp's gather_and_file for what each entry is): for
// triangle k, lo[k] and mi[k] its smallest and middle vertex index (lo[k] =
// 0xFFFFFFFF: an index repeats, no edges), e01[k] the two entries filed under
// lo (the low word first), e2[k] the one filed under mi.
struct EdgeEntries {
  alignas(64) std::uint32_t lo[kMassBlock], mi[kMassBlock], e2[kMassBlock];
  alignas(64) std::uint64_t e01[kMassBlock];
};

// A fused kernel: n triangles tb (n a multiple of 8, at most kMassBlock) read
// straight from the index and vertex arrays, with no copy between: the range
// check of every index (false at one out of range, the outputs then
// unspecified), the block's sums about in.ref at in.scale (in.soa and in.n
// unused) and, with ent, its edge entries. Needs 1 <= nv < 2^31 (as analyse
// ensures): the check compares the indices, as unsigned, with nv - 1.
template <class I>
using FusedKernel = bool (*)(const double* V, std::size_t nv, const I* tb, std::size_t n, const MassBlockIn& in,
                             bool shell, MassBlockOut& out, EdgeEntries* ent);
bool fused_block_sse2(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent);
bool fused_block_sse2(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent);
bool fused_block_avx2(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent);
bool fused_block_avx2(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                      bool shell, MassBlockOut& out, EdgeEntries* ent);
bool fused_block_avx512(const double* V, std::size_t nv, const std::int32_t* tb, std::size_t n, const MassBlockIn& in,
                        bool shell, MassBlockOut& out, EdgeEntries* ent);
bool fused_block_avx512(const double* V, std::size_t nv, const std::int64_t* tb, std::size_t n, const MassBlockIn& in,
                        bool shell, MassBlockOut& out, EdgeEntries* ent);

// The box of vertices [v0, v1) (v0 < v1) and whether all their coordinates are finite.
using BoxKernel = void (*)(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite);
void box_scan_sse2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite);
void box_scan_avx2(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite);
void box_scan_avx512(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite);

// A run of triangles [first, second).
using TriangleRange = std::pair<std::size_t, std::size_t>;

// Triangles per chunk of runs_in_vertex_order (a multiple of the block).
constexpr std::size_t kSplitChunk = 16 * kMassBlock;

// The runs of the two threads' sweep over nt >= 1 triangles T (mass_properties.cpp):
// chunks of kSplitChunk triangles in the order of where in the vertex array
// they lie (the smallest index of each chunk's middle triangle; ties by
// position). One thread takes them from the front, the other from the back
// (run_from_both_ends), so each files its edges under mostly its own vertices,
// in whatever order the triangles come: a mesh that lists all its quads'
// first triangles, then all their second ones, reaches every vertex from both
// halves of its list, and split by position each vertex would have entries in
// both threads' tables -- twice the table memory touched, and the check
// gathering each vertex's entries from two places. The chunks that share
// vertices come one after the other, filing into table rows still in cache;
// and where they meet depends on how fast each thread runs, not on a fixed
// half. Each run's sums are kept apart and combined in this order: the same
// on every machine, whichever thread took which run.
template <class I>
std::vector<TriangleRange> runs_in_vertex_order(const I* T, std::size_t nt);  // int32_t, int64_t

// The widest kernels this CPU runs (SSE2, AVX2 + FMA or AVX-512): mass_kernel_dispatch.cpp.
// The environment variable ROTKIT_MASS_ISA = sse2 or avx2, read once, caps
// the choice (benchmarks and tests of the narrower paths on a wider CPU).
MassKernel mass_kernel();
EdgeKernel edge_kernel();
BoxKernel box_kernel();
// The fused kernel for this index type and the chosen instruction set (SSE2,
// AVX2 or AVX-512), or null while turned off (set_fused_kernels): then the
// sweep copies each block (gather_and_file) for mass_kernel().
template <class I>
FusedKernel<I> fused_kernel();  // for std::int32_t and std::int64_t
// Tests: whether the sweep may use the fused kernels (default true), to run
// the copying path on a CPU that has them. Not for concurrent use.
void set_fused_kernels(bool enabled);
// Their name, for benchmarks: "sse2", "avx2" or "avx512".
const char* mass_kernel_name();

// Per instruction set (defined in mass_kernel_<isa>.cpp).
void mass_block_sse2(const MassBlockIn& in, bool shell, MassBlockOut& out);
void mass_block_avx2(const MassBlockIn& in, bool shell, MassBlockOut& out);
void mass_block_avx512(const MassBlockIn& in, bool shell, MassBlockOut& out);
std::size_t edge_check_sse2(const EdgeCheckIn& in, std::uint32_t* flagged);
std::size_t edge_check_avx2(const EdgeCheckIn& in, std::uint32_t* flagged);
std::size_t edge_check_avx512(const EdgeCheckIn& in, std::uint32_t* flagged);

}  // namespace detail
}  // namespace rotkit::geometry
