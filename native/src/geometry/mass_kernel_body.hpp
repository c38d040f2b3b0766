// The bodies of the mass and edge kernels, included by each mass_kernel_<isa>.cpp
// with its own Ops (vector types, widths and the few operations without
// operators; +, -, *, comparisons and ?: are GCC's vector-extension
// operators). Internal linkage only: every file gets its own copy compiled for
// its instruction set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "mass_kernel.hpp"

namespace rotkit::geometry {
namespace detail {
namespace {

// The running sums of a kernel over its blocks of Ops::width triangles, in
// lanes (reduced at the end by finish).
template <class Ops>
struct LaneSums {
  using V = typename Ops::V;
  V acc[11];
  V lo[3], hi[3];
  std::size_t degenerate = 0;
  LaneSums() {
    for (auto& a : acc) a = Ops::set1(0.0);
    for (int j = 0; j < 3; ++j) {
      lo[j] = Ops::set1(__builtin_inf());
      hi[j] = Ops::set1(-__builtin_inf());
    }
  }
  void finish(MassBlockOut& out) const {
    for (int j = 0; j < 11; ++j) out.m[j] = Ops::sum(acc[j]);
    for (int j = 0; j < 3; ++j) {
      out.lo[j] = Ops::hmin(lo[j]);
      out.hi[j] = Ops::hmax(hi[j]);
    }
    out.degenerate = degenerate;
  }
};

// Adds Ops::width triangles to s: p[3 c + j] is coordinate j of corner c
// (absolute), one triangle per lane; live marks the lanes that count
// (padding lanes, a corner thrice, add zero but are not counted degenerate).
template <class Ops, bool kShell, bool kScaled>
[[gnu::always_inline]] inline void add_triangles(const typename Ops::V* p, unsigned live, const double* ref,
                                                 double scale, LaneSums<Ops>& s) {
  using V = typename Ops::V;
  V x[9];  // about ref, at unit size where scaled
  for (int j = 0; j < 9; ++j) {
    x[j] = p[j] - Ops::set1(ref[j % 3]);
    if (kScaled) x[j] *= Ops::set1(scale);
  }
  const V ax = x[0], ay = x[1], az = x[2];
  const V bx = x[3], by = x[4], bz = x[5];
  const V cx = x[6], cy = x[7], cz = x[8];
  const V e1x = bx - ax, e1y = by - ay, e1z = bz - az;
  const V e2x = cx - ax, e2y = cy - ay, e2z = cz - az;
  const V nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
  const V cr2 = nx * nx + ny * ny + nz * nz;
  const V l1 = e1x * e1x + e1y * e1y + e1z * e1z, l2 = e2x * e2x + e2y * e2y + e2z * e2z;
  // Only live lanes count: padding (a corner thrice) is a zero triangle only
  // while that corner minus ref is finite (not where it overflows).
  const V flat_at = Ops::set1(1e-24) * l1 * l2;
  const unsigned flat = Ops::mask_le(cr2, flat_at);
  s.degenerate += static_cast<std::size_t>(__builtin_popcount(flat & live));
  // The box of the corners of the non-degenerate triangles (the padding is
  // degenerate): a degenerate one adds nothing to the sums, and its corners
  // may be anywhere (a repeated index with one far vertex). Lanes masked only
  // where some lane is degenerate (rare but for the padding).
  for (int j = 0; j < 3; ++j) {
    const V lo = Ops::min(Ops::min(p[j], p[3 + j]), p[6 + j]), hi = Ops::max(Ops::max(p[j], p[3 + j]), p[6 + j]);
    s.lo[j] = __builtin_expect(flat == 0, 1) ? Ops::min(s.lo[j], lo) : Ops::min_unless_le(s.lo[j], cr2, flat_at, lo);
    s.hi[j] = __builtin_expect(flat == 0, 1) ? Ops::max(s.hi[j], hi) : Ops::max_unless_le(s.hi[j], cr2, flat_at, hi);
  }
  const V area2 = Ops::sqrt(cr2);
  const V det = ax * nx + ay * ny + az * nz;
  const V w = kShell ? area2 : det;
  const V sx = ax + bx + cx, sy = ay + by + cy, sz = az + bz + cz;
  s.acc[0] += w;
  s.acc[1] += w * sx;
  s.acc[2] += w * sy;
  s.acc[3] += w * sz;
  s.acc[4] += w * (ax * ax + bx * bx + cx * cx + sx * sx);
  s.acc[5] += w * (ay * ay + by * by + cy * cy + sy * sy);
  s.acc[6] += w * (az * az + bz * bz + cz * cz + sz * sz);
  s.acc[7] += w * (ax * ay + bx * by + cx * cy + sx * sy);
  s.acc[8] += w * (ay * az + by * bz + cy * cz + sy * sz);
  s.acc[9] += w * (az * ax + bz * bx + cz * cx + sz * sx);
  s.acc[10] += kShell ? det : area2;
}

template <class Ops, bool kShell, bool kScaled>
void mass_block_body(const MassBlockIn& in, MassBlockOut& out) {
  using V = typename Ops::V;
  constexpr std::size_t W = Ops::width;
  LaneSums<Ops> s;
  const std::size_t n = (in.n + W - 1) / W * W;  // padding lanes: a corner thrice, zero contributions
  for (std::size_t k = 0; k < n; k += W) {
    V p[9];
    for (int j = 0; j < 9; ++j) p[j] = Ops::load(in.soa[j] + k);
    const unsigned live = k + W <= in.n ? (1u << W) - 1u : (1u << (in.n - k)) - 1u;
    add_triangles<Ops, kShell, kScaled>(p, live, in.ref, in.scale, s);
  }
  s.finish(out);
}

// The index pass of a fused kernel, one triangle at a time: each triangle's
// indices sorted (lo < mi < hi, as unsigned: a negative one becomes huge,
// branch-free, as gather_and_file in mass_properties.cpp does it), the range
// check on hi and, with ent, the edge entries. False at an index out of range.
template <class I>
bool index_pass_scalar(const I* tb, std::size_t n, std::size_t nv, EdgeEntries* ent) {
  using U = std::make_unsigned_t<I>;
  const U last = static_cast<U>(nv - 1);
  if (!ent) {
    U top = 0;
    for (std::size_t i = 0; i < 3 * n; ++i) {
      const U x = static_cast<U>(tb[i]);
      top = x > top ? x : top;
    }
    return top <= last;
  }
  bool bad = false;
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
    bad |= hi > last;
    const std::uint32_t par = static_cast<std::uint32_t>(s1 ^ s2 ^ s3);
    const std::uint32_t m2 = static_cast<std::uint32_t>(mi) << 1, h2 = static_cast<std::uint32_t>(hi) << 1;
    const bool repeated = lo == mi || mi == hi;
    ent->lo[k] = repeated ? 0xFFFFFFFFu : static_cast<std::uint32_t>(lo);
    ent->mi[k] = static_cast<std::uint32_t>(mi);
    ent->e2[k] = h2 | par;
    ent->e01[k] = static_cast<std::uint64_t>(m2 | par) | static_cast<std::uint64_t>(h2 | (par ^ 1u)) << 32;
  }
  return !bad;
}

// A fused kernel (mass_kernel.hpp) over Ops: first one pass over the block's
// indices (Ops::index_pass: the range check and, with ent, the edge entries,
// as index_pass_scalar gives them) -- then,
// with every index known good and the indices in cache, the corners straight
// from V, Ops::width triangles a step (Ops::corners), into add_triangles. No
// copy of the corners between. n is a multiple of 8 (so of the width).
template <class Ops, bool kShell, bool kScaled, class I>
bool fused_body(const double* V, std::size_t nv, const I* tb, std::size_t n, const MassBlockIn& in, MassBlockOut& out,
                EdgeEntries* ent) {
  using Vec = typename Ops::V;
  constexpr std::size_t W = Ops::width;
  if (!Ops::index_pass(tb, n, nv, ent)) return false;
  LaneSums<Ops> s;
  // The next block's indices (tb + 3 n on, the usual caller's next call),
  // fetched while this block's integrals run: the index pass reads a block in
  // a burst that outruns the hardware's prefetch. Past the array's end a
  // prefetch does nothing.
  const std::uintptr_t next = reinterpret_cast<std::uintptr_t>(tb + 3 * n);
  for (std::size_t k = 0; k < n; k += W) {
    const std::uintptr_t ahead = next + 3 * k * sizeof(I);
    __builtin_prefetch(reinterpret_cast<const void*>(ahead));
    if (3 * W * sizeof(I) > 64) __builtin_prefetch(reinterpret_cast<const void*>(ahead + 64));
    Vec p[9];
    Ops::corners(V, tb + 3 * k, p);
    add_triangles<Ops, kShell, kScaled>(p, (1u << W) - 1u, in.ref, in.scale, s);
  }
  s.finish(out);
  return true;
}

template <class Ops, class I>
bool fused_block(const double* V, std::size_t nv, const I* tb, std::size_t n, const MassBlockIn& in, bool shell,
                 MassBlockOut& out, EdgeEntries* ent) {
  if (shell)
    return in.scale == 1.0 ? fused_body<Ops, true, false>(V, nv, tb, n, in, out, ent)
                           : fused_body<Ops, true, true>(V, nv, tb, n, in, out, ent);
  return in.scale == 1.0 ? fused_body<Ops, false, false>(V, nv, tb, n, in, out, ent)
                         : fused_body<Ops, false, true>(V, nv, tb, n, in, out, ent);
}

// The vertex an index names (checked in range before).
template <class I>
inline const double* vertex_at(const double* V, I i) {
  return V + 3 * static_cast<std::size_t>(static_cast<std::make_unsigned_t<I>>(i));
}

// The vertices' bounding box over [v0, v1) (v0 < v1) and whether every
// coordinate is finite (x - x is 0 for a finite x, NaN otherwise), kStep
// vertices a step, each coordinate of them in its own running value so the
// loop vectorizes and the chains of min, max and sum run side by side.
template <int kStep>
void box_scan_body(const double* V, std::size_t v0, std::size_t v1, double* lo, double* hi, bool* finite) {
  constexpr int n = 3 * kStep;
  double l[n], u[n], z[n] = {};
  for (int j = 0; j < n; ++j) l[j] = u[j] = V[3 * v0 + j % 3];
  std::size_t v = v0;
  for (; v + kStep <= v1; v += kStep) {
    const double* p = V + 3 * v;
    for (int j = 0; j < n; ++j) {
      l[j] = p[j] < l[j] ? p[j] : l[j];
      u[j] = p[j] > u[j] ? p[j] : u[j];
      z[j] += p[j] - p[j];
    }
  }
  for (; v < v1; ++v)
    for (int j = 0; j < 3; ++j) {
      const double x = V[3 * v + j];
      l[j] = x < l[j] ? x : l[j];
      u[j] = x > u[j] ? x : u[j];
      z[j] += x - x;
    }
  bool f = true;
  for (int j = 0; j < 3; ++j) {
    lo[j] = l[j];
    hi[j] = u[j];
  }
  for (int j = 0; j < n; ++j) {
    lo[j % 3] = l[j] < lo[j % 3] ? l[j] : lo[j % 3];
    hi[j % 3] = u[j] > hi[j % 3] ? u[j] : hi[j % 3];
    f = f && z[j] == 0.0;
  }
  *finite = f;
}

template <class Ops>
void mass_block(const MassBlockIn& in, bool shell, MassBlockOut& out) {
  if (shell)
    in.scale == 1.0 ? mass_block_body<Ops, true, false>(in, out) : mass_block_body<Ops, true, true>(in, out);
  else
    in.scale == 1.0 ? mass_block_body<Ops, false, false>(in, out) : mass_block_body<Ops, false, true>(in, out);
}

// The edge check over Ops::lanes32 vertices at a time, each vertex in one lane:
// its up to 8 entries gathered from the slot tables (part 0's, then part 1's;
// missing ones 0xFFFFFFFF, which sort last), sorted by a branch-free network
// (Batcher's, 19 compare-exchanges) and tested for the valid pattern: pairs
// (u << 1, u << 1 | 1) with u increasing.
template <class Ops>
std::size_t edge_check_body(const EdgeCheckIn& in, std::uint32_t* flagged) {
  using U = typename Ops::U;  // std::uint32_t lanes
  using S = typename Ops::S;  // the matching signed lanes: comparison results
  constexpr std::size_t L = Ops::lanes32;
  const auto all = [](std::uint32_t x) { return U{} + x; };
  U lane;
  for (std::size_t i = 0; i < L; ++i) lane[i] = static_cast<std::uint32_t>(i);
  const U stride = all(static_cast<std::uint32_t>(in.stride));
  const auto cx = [](U& a, U& b) {
    const S lt = a < b;
    const U lo = lt ? a : b, hi = lt ? b : a;
    a = lo;
    b = hi;
  };
  std::size_t nf = 0, v = in.v0;
  // The slot rows kAhead vertices on, fetched ahead: the gathers below do not
  // start the hardware's stride prefetch as plain loads do, and each of their
  // first touches of a row would wait for memory.
  constexpr std::size_t kAhead = 8 * L;
  for (; v + L <= in.v1; v += L) {
    if (v + kAhead + L <= in.v1) {  // only a part's rows that hold entries (its counts say)
      const std::size_t w = v + kAhead;
      U c0, c1 = U{};
      __builtin_memcpy(&c0, in.count0 + w, sizeof c0);
      if (in.count1) __builtin_memcpy(&c1, in.count1 + w, sizeof c1);
      const std::uint32_t* r0 = in.slots + 8 * w;
      const bool any0 = Ops::mask32(c0 != 0u) != 0, any1 = Ops::mask32(c1 != 0u) != 0;
      for (std::size_t b = 0; b < 8 * L; b += 16) {
        if (any0) __builtin_prefetch(r0 + b);
        if (any1) __builtin_prefetch(r0 + in.stride + b);
      }
    }
    U k0, k1 = U{};
    __builtin_memcpy(&k0, in.count0 + v, sizeof k0);
    if (in.count1) __builtin_memcpy(&k1, in.count1 + v, sizeof k1);
    const U k = k0 + k1;
    const U base = (lane + static_cast<std::uint32_t>(v)) * 8u;
    U x[8];
    bool loaded = false;
    if constexpr (Ops::kRows) {
      // Where every vertex of the run has its entries in one part (the usual
      // case: a part's triangles use their own vertices), each vertex's up to
      // 8 entries are one contiguous row: 8 plain loads and a transpose, no
      // gather; the entries past the count are masked out after.
      if (Ops::mask32((k0 == 0u) | (k1 == 0u)) == (1u << L) - 1u) {
        const std::uint32_t* row[L];
        for (std::size_t i = 0; i < L; ++i)
          row[i] = in.slots + (k0[i] == 0u && k1[i] != 0u ? in.stride : 0) + 8 * (v + i);
        Ops::rows(row, x);
        for (std::uint32_t j = 0; j < 8; ++j) x[j] = all(j) < k ? x[j] : all(0xFFFFFFFFu);
        loaded = true;
      }
    }
    if (!loaded)
      for (std::uint32_t j = 0; j < 8; ++j) {
        const U jj = all(j);
        const U idx = jj < k0 ? base + jj : base + stride + jj - k0;
        x[j] = Ops::gather32(in.slots, idx, jj < k);
      }
    cx(x[0], x[1]), cx(x[2], x[3]), cx(x[4], x[5]), cx(x[6], x[7]);
    cx(x[0], x[2]), cx(x[1], x[3]), cx(x[4], x[6]), cx(x[5], x[7]);
    cx(x[1], x[2]), cx(x[5], x[6]), cx(x[0], x[4]), cx(x[1], x[5]);
    cx(x[2], x[6]), cx(x[3], x[7]), cx(x[2], x[4]), cx(x[3], x[5]);
    cx(x[1], x[2]), cx(x[3], x[4]), cx(x[5], x[6]);
    // Sorted, each live pair must be (u << 1, u << 1 | 1); then no u repeats: a
    // pair after (2u, 2u + 1) starting at 2u + 1 would need 2u next, out of order.
    S bad = ((k & 1u) != 0u) | (k > 8u);
    for (std::uint32_t i = 0; i < 8; i += 2) bad |= (k > all(i)) & ((x[i] ^ x[i + 1]) != 1u);
    for (unsigned m = Ops::mask32(bad); m; m &= m - 1) flagged[nf++] = static_cast<std::uint32_t>(v + __builtin_ctz(m));
  }
  for (; v < in.v1; ++v) flagged[nf++] = static_cast<std::uint32_t>(v);
  return nf;
}

// The gather and the lane mask without vector instructions for them.
template <class Ops>
typename Ops::U gather32_lanes(const std::uint32_t* base, typename Ops::U idx, typename Ops::S live) {
  typename Ops::U r;
  for (std::size_t i = 0; i < Ops::lanes32; ++i) r[i] = live[i] ? base[idx[i]] : 0xFFFFFFFFu;
  return r;
}
template <class Ops>
unsigned mask32_lanes(typename Ops::S m) {
  unsigned r = 0;
  for (std::size_t i = 0; i < Ops::lanes32; ++i) r |= static_cast<unsigned>(m[i] != 0) << i;
  return r;
}

// Lane reductions shared by the Ops (through a store to memory).
template <class Ops>
double lanes_sum(typename Ops::V v) {
  alignas(64) double x[Ops::width];
  Ops::store(x, v);
  double s = 0.0;
  for (std::size_t i = 0; i < Ops::width; ++i) s += x[i];
  return s;
}
template <class Ops>
double lanes_min(typename Ops::V v) {
  alignas(64) double x[Ops::width];
  Ops::store(x, v);
  double m = x[0];
  for (std::size_t i = 1; i < Ops::width; ++i) m = x[i] < m ? x[i] : m;
  return m;
}
template <class Ops>
double lanes_max(typename Ops::V v) {
  alignas(64) double x[Ops::width];
  Ops::store(x, v);
  double m = x[0];
  for (std::size_t i = 1; i < Ops::width; ++i) m = m < x[i] ? x[i] : m;
  return m;
}

}  // namespace
}  // namespace detail
}  // namespace rotkit::geometry
