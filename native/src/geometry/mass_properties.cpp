#include "rotkit/geometry/mass_properties.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mass_kernel.hpp"
#include "numeric.hpp"
#include "rotkit/geometry/convex_hull.hpp"
#include "rotkit/kept_memory.hpp"
#include "rotkit/math/diagonalize.hpp"
#include "rotkit/parallel.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace rotkit::geometry {
namespace {

using detail::Neumaier;

// Above this many triangles the work is split between two threads.
constexpr std::size_t kThreadedTriangles = 1 << 16;

// The integrals against the reference point r (positions x = p - r):
//   [0]      weight sum: 6 V (solid) or 2 A (shell)
//   [1..3]   weight * (a + b + c)
//   [4..9]   weight * (aa + bb + cc + ss) for xx, yy, zz, xy, yz, zx (s = a + b + c)
//   [10]     the other measure: 2 A (solid) or 6 V (shell)
// with weight = det(a, b, c) (solid) or |(b - a) x (c - a)| (shell).
// The reference point is the center of the bounding box of the triangles'
// corners, so |x| stays within the mesh's extent however far the mesh is from
// the origin (DESIGN.md's trap "mass properties about the world origin"), and
// a mesh symmetric about that center gets sums
// symmetric to rounding (an axis-aligned box's tensor comes out exactly
// diagonal, its principal frame the identity). It is found without a pass of
// its own: the integrals are taken about the center of all the vertices' box
// (one pass over the vertices, which also checks them finite), and again about
// the corners' box center only where the two differ by more than a quarter of
// the corners' half size -- where loose vertices lie well outside the
// triangles' box, and could lie far away. The AVX2 and AVX-512
// kernels use FMA, so the last bits can differ between CPUs.
// From the sums to the integrals: measure (V or A) = m[0] / divisor, integral of
// x = m[1..3] * first, integral of x x^T = m[4..9] * second.
struct MomentScales {
  double divisor, first, second;
};
constexpr MomentScales moment_scales(bool shell) {
  return shell ? MomentScales{2.0, 1.0 / 6.0, 1.0 / 24.0} : MomentScales{6.0, 1.0 / 24.0, 1.0 / 120.0};
}

struct Sums {
  double m[11] = {};
  std::size_t degenerate = 0;
  vec3 ref{0.0};
  double extent = 0.0;  // max |p - ref| per axis over the non-degenerate triangles' corners
  vec3 lo{0.0}, hi{0.0};  // the bounding box of the non-degenerate triangles' corners
};

Status index_error(std::size_t i, const std::string& value, std::size_t nv) {
  return Status(Code::out_of_range, "triangle " + std::to_string(i / 3) + " has vertex index " + value +
                                        " (corner " + std::to_string(i % 3) + "), out of range for " +
                                        std::to_string(nv) + " vertices");
}

// The first index out of range, which the sweep found there is.
template <class I>
Status bad_index(const I* T, std::size_t nt, std::size_t nv) {
  for (std::size_t i = 0; i < 3 * nt; ++i)
    if (T[i] < 0 || static_cast<std::size_t>(T[i]) >= nv)
      return index_error(i, std::to_string(static_cast<long long>(T[i])), nv);
  throw std::logic_error("bad_index: no index out of range");
}

using detail::TriangleRange;

// The sums of one run of triangles (one item of the sweep).
struct alignas(64) RunSums {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Neumaier total[11];
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};  // the non-degenerate triangles' corners' box (lo > hi: none)
  std::size_t degenerate = 0;
  bool bad_index = false;
  // Adds sums m (a block's, or another run's) and their box and degenerate count.
  void add(const double* m, const double* l, const double* h, std::size_t degenerates) {
    for (int j = 0; j < 11; ++j) total[j].add(m[j]);
    for (int j = 0; j < 3; ++j) {
      lo[j] = std::min(lo[j], l[j]);
      hi[j] = std::max(hi[j], h[j]);
    }
    degenerate += degenerates;
  }
};

// One thread's edge tables: its edge entries filed under their smaller vertex v,
// the first kEdgeSlots at slots[kEdgeSlots v ..], the rest in overflow as
// (v << 32) | entry. Aligned so the two threads' never share a cache line.
struct alignas(64) Part {
  std::uint32_t* count = nullptr;  // entries per vertex (cleared by the thread before its first run)
  std::uint32_t* slots = nullptr;
  std::vector<std::uint64_t> overflow;
  bool filed = false;  // whether the thread took any run (and cleared count)
};

// Files entry e under vertex v (the edge's smaller one): in v's next slot, or
// past kEdgeSlots in the overflow list (out of line, so the sweep's loop keeps
// its registers). Given the sweep's own pointers: what it changes is seen
// through them.
[[gnu::noinline]] void spill(std::vector<std::uint64_t>& overflow, std::size_t v, std::uint32_t e) {
  overflow.push_back((static_cast<std::uint64_t>(v) << 32) | e);
}
inline void file(std::uint32_t* cnt, std::uint32_t* slots, std::vector<std::uint64_t>& overflow, std::size_t v,
                 std::uint32_t e) {
  const std::uint32_t r = cnt[v]++;
  if (__builtin_expect(r < detail::kEdgeSlots, 1))
    slots[detail::kEdgeSlots * v + r] = e;
  else
    spill(overflow, v, e);
}

// One block of n triangles tb: gathers their corners into soa and files their
// edge entries in one pass over the indices. Each triangle's indices are
// sorted first (lo < mi < hi, as unsigned: a negative one becomes huge), which
// gives the range check (hi) before anything is read, and its edges: with par
// the parity of the sort (0 if (a, b, c) is a turn of (lo, mi, hi), 1 if of
// (lo, hi, mi)), the entries (mi << 1 | par) and (hi << 1 | !par) go under lo,
// (hi << 1 | par) under mi. The sort is branch-free: which corner is the
// smallest varies from triangle to triangle in most meshes (branches on it cost
// a quarter more time where it does). Returns false, with nothing filed past
// the triangle, at an index out of range. Without kFile, only the gather (and
// the range check).
template <bool kFile, class I>
bool gather_and_file(const double* __restrict V, std::size_t nv, const I* __restrict tb, std::size_t n,
                     double (*__restrict soa)[detail::kMassBlock], Part& p) {
  using U = std::make_unsigned_t<I>;
  constexpr std::size_t K = detail::kEdgeSlots;
  std::uint32_t* __restrict cnt = p.count;
  std::uint32_t* __restrict slots = p.slots;
  const U last = static_cast<U>(nv - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const U ua = static_cast<U>(tb[3 * k]), ub = static_cast<U>(tb[3 * k + 1]), uc = static_cast<U>(tb[3 * k + 2]);
    const bool s1 = ua > ub;
    U lo = s1 ? ub : ua, mi = s1 ? ua : ub;
    const bool s2 = mi > uc;
    const U hi = s2 ? mi : uc;
    mi = s2 ? uc : mi;
    const bool s3 = lo > mi;
    const U t = s3 ? mi : lo;
    mi = s3 ? lo : mi;
    lo = t;
    if (__builtin_expect(hi > last, 0)) return false;
    const double* pa = V + 3 * static_cast<std::size_t>(ua);
    const double* pb = V + 3 * static_cast<std::size_t>(ub);
    const double* pc = V + 3 * static_cast<std::size_t>(uc);
    for (int j = 0; j < 3; ++j) {
      soa[j][k] = pa[j];
      soa[3 + j][k] = pb[j];
      soa[6 + j][k] = pc[j];
    }
    if (!kFile || __builtin_expect(lo == mi || mi == hi, 0)) continue;  // a repeated index: degenerate, no edges
    const std::uint32_t par = static_cast<std::uint32_t>(s1 ^ s2 ^ s3);
    const std::uint32_t m2 = static_cast<std::uint32_t>(mi) << 1, h2 = static_cast<std::uint32_t>(hi) << 1;
    const std::uint32_t r = cnt[lo];
    if (__builtin_expect(r + 2 <= K, 1)) {
      cnt[lo] = r + 2;
      slots[K * lo + r] = m2 | par;
      slots[K * lo + r + 1] = h2 | (par ^ 1u);
    } else {
      file(cnt, slots, p.overflow, lo, m2 | par);
      file(cnt, slots, p.overflow, lo, h2 | (par ^ 1u));
    }
    file(cnt, slots, p.overflow, mi, h2 | par);
  }
  return true;
}

// Files a fused kernel's entries of triangles [k, n) as long as each
// triangle's three fit in its vertices' slots; returns the first triangle
// whose entries do not fit (or n), with none of them filed. Out of line and
// without calls, so the loop keeps its pointers in registers.
[[gnu::noinline]] std::size_t file_fast(const detail::EdgeEntries& ent, std::size_t k, std::size_t n,
                                        std::uint32_t* __restrict cnt, std::uint32_t* __restrict slots) {
  constexpr std::uint32_t K = detail::kEdgeSlots;
  for (; k < n; ++k) {
    const std::uint32_t lo = ent.lo[k];
    if (__builtin_expect(lo == 0xFFFFFFFFu, 0)) continue;  // a repeated index: no edges
    const std::uint32_t mi = ent.mi[k];
    const std::uint32_t r = cnt[lo], q = cnt[mi];  // lo != mi
    if (__builtin_expect(r + 2 > K || q >= K, 0)) return k;
    cnt[lo] = r + 2;
    cnt[mi] = q + 1;
    __builtin_memcpy(slots + K * lo + r, &ent.e01[k], sizeof(std::uint64_t));  // r + 2 <= K: within lo's slots
    slots[K * mi + q] = ent.e2[k];
  }
  return n;
}

// Files a fused kernel's entries of n triangles: file_fast, and past the slots
// one entry at a time.
void file_entries(const detail::EdgeEntries& ent, std::size_t n, Part& p) {
  std::size_t k = 0;
  while ((k = file_fast(ent, k, n, p.count, p.slots)) < n) {
    file(p.count, p.slots, p.overflow, ent.lo[k], static_cast<std::uint32_t>(ent.e01[k]));
    file(p.count, p.slots, p.overflow, ent.lo[k], static_cast<std::uint32_t>(ent.e01[k] >> 32));
    file(p.count, p.slots, p.overflow, ent.mi[k], ent.e2[k]);
    ++k;
  }
}

// The sweep of a run of triangles, block by block, for one thread (side 0 or
// 1: its block buffers and, with file_edges, its edge tables). With a fused
// kernel (every ISA; off only in tests): the block's leading multiple of 8
// triangles straight from the arrays, its edge entries filed after
// (file_entries). Otherwise, and for the rest of a block: the range check, the
// gather of the block into a structure-of-arrays copy and (with file_edges) the
// filing of its edge entries (gather_and_file), then the integrals (the SIMD
// kernel) on it. Either way the triangles are read once, while the block is in
// cache.
template <class I>
class Sweep {
 public:
  Sweep(const double* V, std::size_t nv, const I* T, const vec3& ref, int e, bool shell, bool file_edges)
      : V_(V), nv_(nv), T_(T), ref_(ref), scale_(std::ldexp(1.0, -e)), shell_(shell), file_edges_(file_edges) {}

  void run(int side, const TriangleRange& r, Part& p, RunSums& s) {
    detail::MassBlockIn& in = block_in(side);
    detail::EdgeEntries* entries = file_edges_ && fused_ ? &edge_entries(side) : nullptr;
    s = RunSums{};
    if (file_edges_ && !p.filed) {
      std::fill(p.count, p.count + nv_, 0u);  // here, on the thread's own core
      p.filed = true;
    }
    const auto add = [&s](const detail::MassBlockOut& out) { s.add(out.m, out.lo, out.hi, out.degenerate); };
    for (std::size_t b0 = r.first; b0 < r.second; b0 += detail::kMassBlock) {
      const std::size_t end = std::min(b0 + detail::kMassBlock, r.second);
      std::size_t k0 = b0;  // the copying path from here
      if (fused_ && end - b0 >= 8) {
        const std::size_t n = (end - b0) / 8 * 8;
        detail::MassBlockOut out;
        if (!fused_(V_, nv_, T_ + 3 * b0, n, in, shell_, out, entries)) {
          s.bad_index = true;
          return;
        }
        if (entries) file_entries(*entries, n, p);
        add(out);
        k0 = b0 + n;
      }
      if (k0 == end) continue;
      const std::size_t n = end - k0;
      if (!(file_edges_ ? gather_and_file<true>(V_, nv_, T_ + 3 * k0, n, in.soa, p)
                        : gather_and_file<false>(V_, nv_, T_ + 3 * k0, n, in.soa, p))) {
        s.bad_index = true;
        return;
      }
      const std::size_t padded = std::min(detail::kMassBlock, (n + 7) / 8 * 8);
      for (std::size_t k = n; k < padded; ++k)
        for (int j = 0; j < 9; ++j) in.soa[j][k] = in.soa[j % 3][0];
      in.n = n;
      detail::MassBlockOut out;
      kernel_(in, shell_, out);
      add(out);
    }
  }

 private:
  detail::MassBlockIn& block_in(int side) {
    if (!in_[side]) {
      in_[side] = std::make_unique<detail::MassBlockIn>();
      in_[side]->ref[0] = ref_.x;
      in_[side]->ref[1] = ref_.y;
      in_[side]->ref[2] = ref_.z;
      in_[side]->scale = scale_;
    }
    return *in_[side];
  }
  detail::EdgeEntries& edge_entries(int side) {
    if (!entries_[side]) entries_[side] = std::make_unique<detail::EdgeEntries>();
    return *entries_[side];
  }

  const double* V_;
  std::size_t nv_;
  const I* T_;
  vec3 ref_;
  double scale_;
  bool shell_, file_edges_;
  detail::MassKernel kernel_ = detail::mass_kernel();
  detail::FusedKernel<I> fused_ = detail::fused_kernel<I>();
  std::unique_ptr<detail::MassBlockIn> in_[2];
  std::unique_ptr<detail::EdgeEntries> entries_[2];
};

struct EdgeCounts {
  std::size_t boundary = 0, nonmanifold = 0, misoriented = 0;
};

// Adds the uses of the edges of one sorted bucket: equal neighbours are one edge.
void tally(const std::uint32_t* first, const std::uint32_t* last, EdgeCounts& e) {
  for (const std::uint32_t* p = first; p < last;) {
    const std::uint32_t key = *p >> 1;
    if (p + 1 < last && (p[1] >> 1) == key) {
      if (p + 2 < last && (p[2] >> 1) == key) {  // three or more uses
        const std::uint32_t* q = p + 3;
        while (q < last && (*q >> 1) == key) ++q;
        ++e.nonmanifold;
        p = q;
        continue;
      }
      e.misoriented += (p[0] & 1u) == (p[1] & 1u);  // twice, same direction
      p += 2;
    } else {
      ++e.boundary;
      ++p;
    }
  }
}

// The uses of every edge filed under vertices [v0, v1): the edge kernel
// passes the vertices whose entries are valid (the usual case), and the
// rest -- problems, vertices with more than kEdgeSlots entries, a few left at
// the end of the run -- are tallied here one edge at a time, from both parts'
// slots and overflow (sorted).
EdgeCounts count_uses(const Part* parts, int np, std::size_t nv, std::size_t v0, std::size_t v1) {
  constexpr std::size_t K = detail::kEdgeSlots, kRun = 4096;
  EdgeCounts e;
  const std::size_t stride = K * nv;
  detail::EdgeCheckIn in;
  in.slots = parts[0].slots;
  in.stride = stride;
  in.count0 = parts[0].count;
  in.count1 = np > 1 ? parts[1].count : nullptr;
  // The vector gather takes 32-bit indices; past them every vertex is tallied.
  const detail::EdgeKernel kernel = np * stride < (std::size_t(1) << 31) ? detail::edge_kernel() : nullptr;
  std::vector<std::uint32_t> flagged(kRun), entries;
  for (std::size_t r0 = v0; r0 < v1; r0 += kRun) {
    in.v0 = r0;
    in.v1 = std::min(v1, r0 + kRun);
    std::size_t nf = 0;
    if (kernel)
      nf = kernel(in, flagged.data());
    else
      for (std::size_t v = in.v0; v < in.v1; ++v) flagged[nf++] = static_cast<std::uint32_t>(v);
    for (std::size_t f = 0; f < nf; ++f) {
      const std::size_t v = flagged[f];
      entries.clear();
      for (int k = 0; k < np; ++k) {
        const Part& p = parts[k];
        const std::uint32_t n = p.count[v];
        entries.insert(entries.end(), p.slots + K * v, p.slots + K * v + std::min<std::size_t>(n, K));
        if (n <= K) continue;
        auto q = std::lower_bound(p.overflow.begin(), p.overflow.end(), static_cast<std::uint64_t>(v) << 32);
        for (; q != p.overflow.end() && (*q >> 32) == v; ++q) entries.push_back(static_cast<std::uint32_t>(*q));
      }
      std::sort(entries.begin(), entries.end());
      tally(entries.data(), entries.data() + entries.size(), e);
    }
  }
  return e;
}

void finish_topology(MeshDiagnostics& d) {
  const bool manifold = d.nonmanifold_edges == 0;
  d.consistently_oriented = manifold && d.misoriented_edges == 0;
  d.closed = d.consistently_oriented && d.boundary_edges == 0 && d.num_triangles > d.degenerate_triangles;
}

Status too_large() {
  return Status(Code::overflow, "the vertex coordinates are too large to integrate (the sums overflow)");
}

// The first coordinate that is not finite, which the box scan found there is.
Status non_finite(const double* V, std::size_t nv) {
  for (std::size_t i = 0; i < 3 * nv; ++i)
    if (!std::isfinite(V[i]))
      return Status(Code::non_finite, "vertex " + std::to_string(i / 3) + " has " +
                                          (std::isnan(V[i]) ? "NaN" : "inf") + " as coordinate " +
                                          std::to_string(i % 3));
  throw std::logic_error("non_finite: every coordinate is finite");
}

struct Box {
  vec3 center, half_size;
};

// The center of the vertices' bounding box, and the check that every
// coordinate is finite, in one pass (box_kernel); on two threads when large.
Result<Box> bounding_box(const double* V, std::size_t nv) {
  // Runs of vertices taken from both ends by two threads when large (the box
  // and the finiteness do not depend on who took which).
  struct alignas(64) SideBox {
    double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
    double hi[3] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                    -std::numeric_limits<double>::infinity()};
    bool finite = true;
  } side_box[2];
  constexpr std::size_t kRun = std::size_t(1) << 14;
  const bool threaded = nv >= (std::size_t(1) << 16);
  const detail::BoxKernel scan = detail::box_kernel();
  run_from_both_ends(threaded, (nv + kRun - 1) / kRun, [&](int side, std::size_t r) {
    double l[3], u[3];
    bool f;
    scan(V, r * kRun, std::min(nv, (r + 1) * kRun), l, u, &f);
    SideBox& b = side_box[side];
    for (int j = 0; j < 3; ++j) {
      b.lo[j] = std::min(b.lo[j], l[j]);
      b.hi[j] = std::max(b.hi[j], u[j]);
    }
    b.finite = b.finite && f;
  });
  if (!side_box[0].finite || !side_box[1].finite) return non_finite(V, nv);
  vec3 c, size;
  for (int j = 0; j < 3; ++j) {
    const double l = std::min(side_box[0].lo[j], side_box[1].lo[j]), u = std::max(side_box[0].hi[j], side_box[1].hi[j]);
    c[j] = 0.5 * l + 0.5 * u;  // (l + u) could overflow
    size[j] = 0.5 * u - 0.5 * l;
  }
  return Box{c, size};
}

// The power of two 2^-e by which the integrals take the coordinates, chosen
// from the box's half sizes: its largest brought near 1, so the products of up
// to five coordinates of a tiny or huge mesh neither under- nor overflow --
// but never so far that its smallest (non-zero) one falls below 2^-200, where
// its digits would start to go (a box of 1e308 by 1: then the sums overflow and
// say so). Exact, and not used between 2^-100 and 2^100, where nothing
// under- or overflows.
int unit_exponent(const vec3& half) {
  double top = 0.0, low = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 3; ++j) {
    top = std::max(top, half[j]);
    if (half[j] > 0.0) low = std::min(low, half[j]);
  }
  if (!(top > 0.0) || !std::isfinite(top)) return 0;
  const int e = std::min(std::ilogb(top), std::ilogb(low) + 200);
  if (e >= -100 && e <= 100) return 0;  // ordinary sizes: no scaling at all (the kernel's faster path)
  return std::max(e, -1000);  // a subnormal box: 2^-e stays a finite double
}

// Scratch memory for the edge tables, which the sweep writes at scattered
// places: 2 MiB-aligned and, on Linux, advised for transparent huge pages
// (under a hypervisor a TLB miss is a two-level page walk). One block of up
// to 64 MiB (0.9 M vertices at 72 bytes) is kept for the next call
// (KeptMemory).
class Scratch {
 public:
  explicit Scratch(std::size_t bytes)
      : block_(kept().take(bytes, [](const KeptMemory::Block& b) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
          madvise(b.data, b.bytes, MADV_HUGEPAGE);  // advice only: a failure changes nothing
#else
          (void)b;
#endif
        })) {}
  ~Scratch() { kept().give(block_); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::uint32_t* words() const { return static_cast<std::uint32_t*>(block_.data); }

 private:
  static KeptMemory& kept() {
    static KeptMemory k(std::size_t(64) << 20, std::size_t(2) << 20);
    return k;
  }
  KeptMemory::Block block_;
};

// Diagnostics and integrals of one triangle set. Edge uses: the sweep files
// each edge entry under the edge's smaller vertex (a table of kEdgeSlots slots
// per vertex and part, spilling to a list), then every vertex's few entries
// are sorted and checked: O(#T), no hash table, no second pass over the
// triangles. Large meshes split the work between two threads: triangles for
// the sweep (chunks in vertex order, detail::runs_in_vertex_order, taken from
// both ends), vertices for the check.
template <class I>
Result<Sums> analyse(const double* V, std::size_t nv, const I* T, std::size_t nt, bool shell,
                     MeshDiagnostics& d) {
  d.num_vertices = nv;
  d.num_triangles = nt;
  Sums s;
  const Result<Box> box = bounding_box(V, nv);  // also the finiteness check, triangles or not
  if (!box.ok()) return box.status();
  s.ref = box->center;
  if (nt == 0) return s;
  int scale_exp = unit_exponent(box->half_size);
  if (3 * nt >= std::numeric_limits<std::uint32_t>::max() || nv >= (std::size_t(1) << 31))
    return Status(Code::invalid_argument, "too many triangles or vertices for the edge check");

  const bool threaded = nt >= kThreadedTriangles;
  const int np = threaded ? 2 : 1;
  // The runs: a small mesh's triangles in one, a large one's in chunks in
  // vertex order, taken from both ends by the two threads (run_from_both_ends).
  const std::vector<TriangleRange> runs =
      threaded ? detail::runs_in_vertex_order(T, nt) : std::vector<TriangleRange>{{0, nt}};
  std::vector<RunSums> run_sums(runs.size());
  Part parts[2];
  // The slots need no clearing: only the counted ones are read.
  const std::size_t stride = detail::kEdgeSlots * nv;
  Scratch scratch(np * (stride + nv) * sizeof(std::uint32_t));
  for (int k = 0; k < np; ++k) {
    parts[k].slots = scratch.words() + k * stride;
    parts[k].count = scratch.words() + np * stride + k * nv;
  }
  // The sweep over every run; the runs' sums combined in run order, so the
  // same whichever thread took which run.
  RunSums all;
  const auto sweep_all = [&](bool file_edges) {
    Sweep<I> sweep(V, nv, T, s.ref, scale_exp, shell, file_edges);
    run_from_both_ends(threaded, runs.size(), [&](int side, std::size_t c) {
      sweep.run(side, runs[c], parts[side], run_sums[c]);
    });
    all = RunSums{};
    for (const RunSums& r : run_sums) {
      double m[11];
      for (int j = 0; j < 11; ++j) m[j] = r.total[j].value();
      all.add(m, r.lo, r.hi, r.degenerate);
      all.bad_index = all.bad_index || r.bad_index;
    }
  };
  sweep_all(true);
  if (all.bad_index) return bad_index(T, nt, nv);
  for (int j = 0; j < 3; ++j) {
    s.lo[j] = all.lo[j];
    s.hi[j] = all.hi[j];
  }
  // Vertices outside the box of the (non-degenerate) triangles' corners moved
  // the center: the integrals again, about that box's center (the same
  // formula as bounding_box, so equal boxes give equal centers). No such
  // triangle at all: nothing to integrate, ref stays.
  const vec3 center = 0.5 * s.lo + 0.5 * s.hi, corner_half = 0.5 * s.hi - 0.5 * s.lo;
  const bool any = s.lo.x <= s.hi.x;
  if (!any) s.lo = s.hi = s.ref;
  // Only where it matters: ref off the corners' center by more than a quarter
  // of their half size costs at most (1.25)^2 in the rounding of the moments.
  const vec3 shift = glm::abs(center - s.ref);
  const double off = std::max({shift.x, shift.y, shift.z});
  if (any && off > 0.25 * std::max({corner_half.x, corner_half.y, corner_half.z})) {
    s.ref = center;
    scale_exp = unit_exponent(corner_half);
    sweep_all(false);
  }
  // The sums back at the mesh's scale: each is of some degree in x.
  static constexpr int kSolidDegree[11] = {3, 4, 4, 4, 5, 5, 5, 5, 5, 5, 2};
  static constexpr int kShellDegree[11] = {2, 3, 3, 3, 4, 4, 4, 4, 4, 4, 3};
  auto collect = [&] {
    for (int j = 0; j < 11; ++j)
      s.m[j] = std::ldexp(all.total[j].value(), (shell ? kShellDegree[j] : kSolidDegree[j]) * scale_exp);
    s.extent = 0.0;
    for (int j = 0; j < 3; ++j) s.extent = std::max({s.extent, s.hi[j] - s.ref[j], s.ref[j] - s.lo[j]});
    s.degenerate = all.degenerate;
  };
  collect();

  // The edge tables of the threads that took runs (both, unless one thread
  // took them all: it started late or the other ran fast).
  Part* filed = parts[0].filed ? parts : parts + 1;
  const int nf = parts[0].filed && parts[1].filed ? 2 : 1;
  // (A second thread costs ~50 us to start: only for long lists.)
  std::size_t spilled = 0;
  for (int k = 0; k < nf; ++k) spilled += filed[k].overflow.size();
  const bool long_lists = nf > 1 && spilled >= (std::size_t(1) << 16);
  run_two(long_lists, [&](int h) {
    for (int k = 0; k < nf; ++k)
      if (!long_lists || k == h) std::sort(filed[k].overflow.begin(), filed[k].overflow.end());
  });
  // The check over runs of vertices, taken from both ends (the counts do not
  // depend on who took which).
  constexpr std::size_t kCheckRun = std::size_t(1) << 14;
  struct alignas(64) SideCounts {
    EdgeCounts e;
  } e[2];
  run_from_both_ends(threaded, (nv + kCheckRun - 1) / kCheckRun, [&](int side, std::size_t r) {
    const EdgeCounts c = count_uses(filed, nf, nv, r * kCheckRun, std::min(nv, (r + 1) * kCheckRun));
    e[side].e.boundary += c.boundary;
    e[side].e.nonmanifold += c.nonmanifold;
    e[side].e.misoriented += c.misoriented;
  });
  d.boundary_edges = e[0].e.boundary + e[1].e.boundary;
  d.nonmanifold_edges = e[0].e.nonmanifold + e[1].e.nonmanifold;
  d.misoriented_edges = e[0].e.misoriented + e[1].e.misoriented;

  // The second moments about ref carry rounding of about eps * extent^2 per
  // unit of mass, the inertia about the center of mass is mass * rho^2 (rho the
  // radius of gyration). Where a small piece far from the rest (beyond 100 rho)
  // stretches the box, ref sits far from the mass: once more about the center
  // of mass found. Ordinary meshes have extent / rho of 1.5 to 4; rho^2 found
  // zero or negative is all digits lost, the same case. Only where the center
  // means something: a closed solid of more than rounding's volume (or a
  // surface), the center inside the corners' box.
  const MomentScales ms = moment_scales(shell);
  const double measure = s.m[0] / ms.divisor;
  const bool closed = d.nonmanifold_edges == 0 && d.misoriented_edges == 0 && d.boundary_edges == 0 &&
                      s.degenerate < nt;
  const bool meaningful =
      shell ? measure > 0.0 : closed && std::abs(measure) > 1e-12 * (s.m[10] / 2.0) * 2.0 * s.extent;
  if (meaningful && std::isfinite(measure)) {
    const vec3 c = vec3(s.m[1], s.m[2], s.m[3]) * (ms.first / measure);
    const double rho2 = ((s.m[4] + s.m[5] + s.m[6]) * ms.second) / measure - glm::dot(c, c);
    const vec3 at = s.ref + c;
    const bool inside = glm::all(glm::greaterThanEqual(at, s.lo)) && glm::all(glm::lessThanEqual(at, s.hi));
    if (!(rho2 > 1e-4 * s.extent * s.extent) && inside) {
      s.ref = at;
      sweep_all(false);
      collect();
    }
  }

  // The diagnostics need the volume and the area only; the other sums are
  // checked where they are used (finish).
  if (!std::isfinite(s.m[0]) || !std::isfinite(s.m[10])) return too_large();
  d.degenerate_triangles = s.degenerate;
  d.signed_volume = (shell ? s.m[10] : s.m[0]) / 6.0;
  finish_topology(d);
  d.inverted = d.closed && d.signed_volume < 0.0;
  return s;
}

std::string suggest(const MeshDiagnostics& d) {
  std::string problems;
  auto add = [&](const std::string& p) { problems += (problems.empty() ? "" : "; ") + p; };
  if (d.num_triangles == d.degenerate_triangles) add("all " + std::to_string(d.num_triangles) + " triangles are degenerate");
  if (d.boundary_edges)
    add("it is open (" + std::to_string(d.boundary_edges) + " boundary edges used by one triangle only)");
  if (d.nonmanifold_edges)
    add("it is non-manifold (" + std::to_string(d.nonmanifold_edges) + " edges used by three or more triangles)");
  if (d.misoriented_edges)
    add("it is not consistently oriented (" + std::to_string(d.misoriented_edges) +
        " edges used twice in the same direction)");
  return "mode 'exact' needs a closed, consistently oriented mesh, but " + problems +
         ". Use mode='shell' for a thin surface or mode='convex' for its solid convex hull";
}

// Mass properties from the sums about ref; volume_like = V (solid) or A (shell).
Result<MassProperties> finish(const Sums& s, bool shell, const vec3& ref, double density) {
  for (double m : s.m)
    if (!std::isfinite(m)) return too_large();
  MassProperties r;
  const MomentScales ms = moment_scales(shell);
  const double measure = s.m[0] / ms.divisor;
  if (shell) {
    r.area = measure;
  } else {
    r.volume = measure;
    r.area = s.m[10] / 2.0;
  }
  r.mass = density * measure;
  const vec3 c = vec3(s.m[1], s.m[2], s.m[3]) * (ms.first / measure);  // relative to ref
  r.center_of_mass = ref + c;
  // Second moments C = density * integral of x x^T about ref, moved to the
  // center of mass (C_com = C - m c c^T), then I = tr(C) E - C.
  const double k = density * ms.second;
  mat3 C;
  C[0][0] = k * s.m[4];
  C[1][1] = k * s.m[5];
  C[2][2] = k * s.m[6];
  C[1][0] = C[0][1] = k * s.m[7];
  C[2][1] = C[1][2] = k * s.m[8];
  C[0][2] = C[2][0] = k * s.m[9];
  C -= r.mass * glm::outerProduct(c, c);
  // I = tr(C) E - C, its diagonal summed from the other two (tr(C) - C_xx
  // would cancel the large term of a long object).
  r.inertia = -C;
  for (int i = 0; i < 3; ++i) r.inertia[i][i] = C[(i + 1) % 3][(i + 1) % 3] + C[(i + 2) % 3][(i + 2) % 3];
  const math::Eigen3 e = math::diagonalize(r.inertia);
  r.principal_moments = e.values;
  r.principal_orientation = e.orientation;
  const InertiaBox box = inertia_box(r.mass, r.principal_moments);
  r.box_size = box.size;
  r.box_clamped = box.clamped;
  r.box_center = r.center_of_mass;
  return r;
}

template <class P>
Status load_points_impl(const P* src, std::size_t n, const double* M, double* out) {
  if (M) {
    for (int i = 0; i < 16; ++i)
      if (!std::isfinite(M[i])) return Status(Code::invalid_argument, "the transform has a NaN or inf entry");
    if (M[12] != 0.0 || M[13] != 0.0 || M[14] != 0.0 || M[15] != 1.0)
      return Status(Code::invalid_argument, "the transform is not affine (its last row must be 0 0 0 1)");
  }
  const bool threaded = n >= (std::size_t(1) << 16);
  run_two(threaded, [&](int h) {
    const std::size_t i0 = h ? n / 2 : 0, i1 = threaded && !h ? n / 2 : n;
    if (!M) {
      for (std::size_t i = 3 * i0; i < 3 * i1; ++i) out[i] = static_cast<double>(src[i]);
      return;
    }
    const double m00 = M[0], m01 = M[1], m02 = M[2], m03 = M[3], m10 = M[4], m11 = M[5], m12 = M[6], m13 = M[7],
                 m20 = M[8], m21 = M[9], m22 = M[10], m23 = M[11];
    for (std::size_t i = i0; i < i1; ++i) {
      const double x = src[3 * i], y = src[3 * i + 1], z = src[3 * i + 2];
      out[3 * i] = m00 * x + m01 * y + m02 * z + m03;
      out[3 * i + 1] = m10 * x + m11 * y + m12 * z + m13;
      out[3 * i + 2] = m20 * x + m21 * y + m22 * z + m23;
    }
  });
  return Status();
}

Status unsuitable(std::string message) { return Status(Code::unsuitable_mesh, std::move(message)); }

template <class I>
Result<MassProperties> mass_properties_impl(const double* V, std::size_t nv, const I* T, std::size_t nt,
                                            double density, MassMode mode) {
  Status dens = check_density(density);
  if (!dens.ok()) return dens;
  if (nv == 0) return Status(Code::invalid_argument, "the mesh has no vertices");
  if (nt == 0 && mode != MassMode::convex) {
    const Result<Box> box = bounding_box(V, nv);  // a NaN is named before the missing triangles
    if (!box.ok()) return box.status();
    return unsuitable("the mesh has no triangles");
  }
  MeshDiagnostics d;
  Result<MassProperties> r = Status(Code::invalid_argument, "unknown mode");  // each branch sets it
  if (mode == MassMode::shell) {
    const Result<Sums> s = analyse(V, nv, T, nt, true, d);
    if (!s.ok()) return s.status();
    if (!(s->m[0] > 0.0)) return unsuitable("the mesh has zero surface area (all triangles degenerate)");
    r = finish(*s, true, s->ref, density);
    if (r.ok()) r->volume = d.closed ? std::abs(d.signed_volume) : std::numeric_limits<double>::quiet_NaN();
  } else if (mode == MassMode::exact) {
    Result<Sums> s = analyse(V, nv, T, nt, false, d);
    if (!s.ok()) return s.status();
    if (!d.closed) return unsuitable(suggest(d));
    const double area = s->m[10] / 2.0;
    const double size = 2.0 * s->extent;  // the mesh's extent: every corner is within s.extent of s.ref
    if (!(std::abs(d.signed_volume) > 1e-12 * area * size))
      return unsuitable(
          "the mesh encloses zero volume (flat or self-cancelling); use mode='shell' for a thin surface");
    if (d.inverted)  // every normal points inwards: integrate the flipped mesh
      for (int k = 0; k < 10; ++k) s->m[k] = -s->m[k];
    r = finish(*s, false, s->ref, density);
  } else {
    const Result<Sums> checked = analyse(V, nv, T, nt, false, d);
    if (!checked.ok()) return checked.status();
    d.num_vertices = nv;
    const Result<std::vector<std::int32_t>> hull = convex_hull(V, nv);
    if (!hull.ok()) return unsuitable("mode 'convex': " + hull.message());
    MeshDiagnostics hd;
    const std::size_t nh = hull->size() / 3;
    const Result<Sums> s = analyse(V, nv, hull->data(), nh, false, hd);
    if (!s.ok()) return s.status();
    if (!hd.closed || !(hd.signed_volume > 0.0))
      return unsuitable("mode 'convex': the hull came out invalid (numerical breakdown)");
    r = finish(*s, false, s->ref, density);
    if (r.ok()) r->hull_triangles = nh;
  }
  if (!r.ok()) return r;
  bool finite = std::isfinite(r->mass);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) finite = finite && std::isfinite(r->inertia[i][j]);
  if (!finite) {
    std::ostringstream msg;
    msg << "the mass or inertia overflows at density " << density << " (density * size^5 is beyond the double range)";
    return Status(Code::overflow, msg.str());
  }
  r->mode = mode;
  r->diagnostics = d;
  return r;
}

template <class I>
Result<MeshDiagnostics> mesh_diagnostics_impl(const double* V, std::size_t nv, const I* T, std::size_t nt) {
  if (nv == 0) return Status(Code::invalid_argument, "the mesh has no vertices");
  MeshDiagnostics d;
  const Result<Sums> s = analyse(V, nv, T, nt, false, d);
  if (!s.ok()) return s.status();
  return d;
}

}  // namespace

Status load_points(const float* points, std::size_t num_points, const double* M, double* out) {
  return load_points_impl(points, num_points, M, out);
}
Status load_points(const double* points, std::size_t num_points, const double* M, double* out) {
  return load_points_impl(points, num_points, M, out);
}

namespace detail {

template <class I>
std::vector<TriangleRange> runs_in_vertex_order(const I* T, std::size_t nt) {
  using U = std::make_unsigned_t<I>;
  const std::size_t nc = (nt + kSplitChunk - 1) / kSplitChunk;
  std::vector<std::pair<U, std::size_t>> order(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t t = (c * kSplitChunk + std::min(nt, (c + 1) * kSplitChunk)) / 2;
    const U a = static_cast<U>(T[3 * t]), b = static_cast<U>(T[3 * t + 1]), d = static_cast<U>(T[3 * t + 2]);
    order[c] = {std::min({a, b, d}), c};  // as unsigned: an index out of range only moves its chunk
  }
  std::sort(order.begin(), order.end());
  std::vector<TriangleRange> runs(nc);
  for (std::size_t i = 0; i < nc; ++i) {
    const std::size_t t0 = order[i].second * kSplitChunk;
    runs[i] = {t0, std::min(nt, t0 + kSplitChunk)};
  }
  return runs;
}
template std::vector<TriangleRange> runs_in_vertex_order(const std::int32_t*, std::size_t);
template std::vector<TriangleRange> runs_in_vertex_order(const std::int64_t*, std::size_t);

}  // namespace detail

const char* mass_kernel_isa() { return detail::mass_kernel_name(); }

Status check_density(double density) {
  if (!(density > 0.0) || !std::isfinite(density))
    return Status(Code::invalid_argument,
                  "density must be positive and finite, got " + std::to_string(density));
  return Status();
}

Status triangle_index_error(std::size_t position, std::uint64_t value, std::size_t num_vertices) {
  return index_error(position, std::to_string(value), num_vertices);
}

InertiaBox inertia_box(double mass, const vec3& I) {
  InertiaBox box;
  for (int i = 0; i < 3; ++i) {
    const double others = I[(i + 1) % 3] + I[(i + 2) % 3];
    const double sq = 6.0 / mass * (others - I[i]);
    if (sq < -1e-9 * 6.0 / mass * others) box.clamped = true;  // beyond rounding: not a solid's tensor
    box.size[i] = std::sqrt(std::max(sq, 0.0));
  }
  return box;
}

const char* mass_mode_name(MassMode mode) {
  switch (mode) {
    case MassMode::exact:
      return "exact";
    case MassMode::shell:
      return "shell";
    case MassMode::convex:
      return "convex";
  }
  return "?";
}

Result<MassMode> parse_mass_mode(const std::string& name) {
  for (MassMode m : {MassMode::exact, MassMode::shell, MassMode::convex})
    if (name == mass_mode_name(m)) return m;
  return Status(Code::invalid_argument, "mode must be 'exact', 'shell' or 'convex', got '" + name + "'");
}

Result<MassProperties> mass_properties(const double* V, std::size_t nv, const std::int32_t* T, std::size_t nt,
                                       double density, MassMode mode) {
  return mass_properties_impl(V, nv, T, nt, density, mode);
}
Result<MassProperties> mass_properties(const double* V, std::size_t nv, const std::int64_t* T, std::size_t nt,
                                       double density, MassMode mode) {
  return mass_properties_impl(V, nv, T, nt, density, mode);
}
Result<MeshDiagnostics> mesh_diagnostics(const double* V, std::size_t nv, const std::int32_t* T,
                                         std::size_t nt) {
  return mesh_diagnostics_impl(V, nv, T, nt);
}
Result<MeshDiagnostics> mesh_diagnostics(const double* V, std::size_t nv, const std::int64_t* T,
                                         std::size_t nt) {
  return mesh_diagnostics_impl(V, nv, T, nt);
}

}  // namespace rotkit::geometry
