// The mass and edge kernels of every instruction set this CPU runs, against
// the integrals written out plainly in long double and a plain check of each
// vertex's edge entries; and the two-thread path of mass_properties (meshes
// above 2^16 triangles) against a brute-force edge count.
#include "geometry/mass_kernel.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <string>
#include <map>
#include <memory>
#include <random>
#include <thread>
#include <type_traits>
#include <vector>
#include <utility>

#include "meshes.hpp"
#include "rotkit/geometry/mass_properties.hpp"
#include "testing.hpp"

namespace rotkit::geometry {
namespace {

using detail::MassBlockIn;
using detail::MassBlockOut;
using testing::Mesh;

// mass_properties and mesh_diagnostics of inputs they must accept.
template <class I>
MassProperties props_of(const double* V, std::size_t nv, const I* T, std::size_t nt) {
  return testing::value_of(mass_properties(V, nv, T, nt));
}
template <class I>
MeshDiagnostics diagnostics_of(const double* V, std::size_t nv, const I* T, std::size_t nt) {
  return testing::value_of(mesh_diagnostics(V, nv, T, nt));
}

struct Reference {
  long double m[11] = {};
  double lo[3], hi[3];  // the box of the non-degenerate triangles' corners
  std::size_t degenerate = 0;
};

Reference reference(const MassBlockIn& in, bool shell) {
  Reference r;
  for (int j = 0; j < 3; ++j) {
    r.lo[j] = std::numeric_limits<double>::infinity();
    r.hi[j] = -r.lo[j];
  }
  for (std::size_t k = 0; k < in.n; ++k) {
    long double p[3][3];
    for (int c = 0; c < 3; ++c)
      for (int j = 0; j < 3; ++j) p[c][j] = (static_cast<long double>(in.soa[3 * c + j][k]) - in.ref[j]) * in.scale;
    long double e1[3], e2[3], n[3];
    for (int j = 0; j < 3; ++j) {
      e1[j] = p[1][j] - p[0][j];
      e2[j] = p[2][j] - p[0][j];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const long double n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    const long double l1 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
    const long double l2 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    const bool flat = n2 <= 1e-24L * l1 * l2;
    r.degenerate += flat;
    for (int c = 0; c < 3 && !flat; ++c)  // the box leaves the degenerate triangles out
      for (int j = 0; j < 3; ++j) {
        r.lo[j] = std::min(r.lo[j], in.soa[3 * c + j][k]);
        r.hi[j] = std::max(r.hi[j], in.soa[3 * c + j][k]);
      }
    const long double area2 = std::sqrt(n2), det = p[0][0] * n[0] + p[0][1] * n[1] + p[0][2] * n[2];
    const long double w = shell ? area2 : det;
    long double s[3];
    for (int j = 0; j < 3; ++j) s[j] = p[0][j] + p[1][j] + p[2][j];
    r.m[0] += w;
    for (int j = 0; j < 3; ++j) r.m[1 + j] += w * s[j];
    const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {2, 0}};
    for (int q = 0; q < 6; ++q) {
      const int i = pairs[q][0], j = pairs[q][1];
      r.m[4 + q] += w * (p[0][i] * p[0][j] + p[1][i] * p[1][j] + p[2][i] * p[2][j] + s[i] * s[j]);
    }
    r.m[10] += shell ? det : area2;
  }
  return r;
}

// n random triangles (one in eight collinear) around ref, padded as the kernel
// expects (triangles whose corners are all the first corner).
MassBlockIn random_block(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MassBlockIn in;
  in.n = n;
  in.ref[0] = 100.0;
  in.ref[1] = -50.0;
  in.ref[2] = 7.0;
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 9; ++j) in.soa[j][k] = in.ref[j % 3] + u(rng);
  for (std::size_t k = 0; k < n; k += 8)  // c = 2 b - a: collinear
    for (int j = 0; j < 3; ++j) in.soa[6 + j][k] = 2 * in.soa[3 + j][k] - in.soa[j][k];
  for (std::size_t k = n; k < std::min(detail::kMassBlock, (n + 7) / 8 * 8); ++k)
    for (int j = 0; j < 9; ++j) in.soa[j][k] = in.soa[j % 3][0];
  return in;
}

// The kernels of the instruction sets this CPU runs, by name.
template <class Kernel>
std::vector<std::pair<const char*, Kernel>> this_cpu(Kernel sse2, Kernel avx2, Kernel avx512) {
  std::vector<std::pair<const char*, Kernel>> kernels = {{"sse2", sse2}};
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) kernels.push_back({"avx2", avx2});
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) kernels.push_back({"avx512", avx512});
#else
  (void)avx2;
  (void)avx512;
#endif
  return kernels;
}

TEST(MassKernel, EveryInstructionSetMatchesThePlainIntegrals) {
  const auto kernels = this_cpu(detail::mass_block_sse2, detail::mass_block_avx2, detail::mass_block_avx512);
  std::mt19937_64 rng(7);
  for (std::size_t n : {std::size_t(1), std::size_t(5), std::size_t(8), std::size_t(131), detail::kMassBlock}) {
    MassBlockIn in = random_block(rng, n);
    for (const auto [shell, scale] : {std::pair{false, 1.0}, {true, 1.0}, {false, 0.125}, {true, 8.0}}) {
      in.scale = scale;  // the sums of a mesh 1/scale times as large (its terms scale, not their size)
      const Reference want = reference(in, shell);
      for (const auto& [name, kernel] : kernels) {
        MassBlockOut got;
        kernel(in, shell, got);
        for (int j = 0; j < 11; ++j) {
          // Each term is O(1); the sum's rounding is a few ulps per term.
          const double size = std::pow(scale, j == 0 || j == 10 ? 3 : j < 4 ? 4 : 5);  // a bound on a term
          EXPECT_NEAR(got.m[j], static_cast<double>(want.m[j]), 1e-13 * size * static_cast<double>(n))
              << name << " n=" << n << " shell=" << shell << " m[" << j << "]";
        }
        for (int j = 0; j < 3; ++j) {
          EXPECT_EQ(got.lo[j], want.lo[j]) << name << " n=" << n << " axis " << j;
          EXPECT_EQ(got.hi[j], want.hi[j]) << name << " n=" << n << " axis " << j;
        }
        EXPECT_EQ(got.degenerate, want.degenerate) << name << " n=" << n;
      }
    }
  }
  EXPECT_STRNE(detail::mass_kernel_name(), "");
}

// The sweep's edge entries of one triangle written out plainly: sorted, and
// the parity by whether (a, b, c) is a turn of (lo, mi, hi).
struct Entries {
  std::uint32_t lo, mi, e0, e1, e2;
};
template <class I>
Entries plain_entries(const I* t) {
  std::uint64_t v[3];
  for (int j = 0; j < 3; ++j) v[j] = static_cast<std::make_unsigned_t<I>>(t[j]);
  std::uint64_t s[3] = {v[0], v[1], v[2]};
  std::sort(s, s + 3);
  if (s[0] == s[1] || s[1] == s[2]) return {0xFFFFFFFFu, 0, 0, 0, 0};
  bool turn = false;
  for (int r = 0; r < 3; ++r) turn = turn || (v[r] == s[0] && v[(r + 1) % 3] == s[1] && v[(r + 2) % 3] == s[2]);
  const std::uint32_t par = turn ? 0u : 1u, mi = static_cast<std::uint32_t>(s[1]), hi = static_cast<std::uint32_t>(s[2]);
  return {static_cast<std::uint32_t>(s[0]), mi, mi << 1 | par, hi << 1 | (par ^ 1u), hi << 1 | par};
}

template <class I>
void check_fused_kernel(const char* name, detail::FusedKernel<I> fused) {
  SCOPED_TRACE(std::string(name) + (sizeof(I) == 4 ? " int32" : " int64"));
  ASSERT_NE(fused, nullptr);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t nv = 400;
  std::vector<double> V(3 * nv);
  const double ref[3] = {100.0, -50.0, 7.0};
  for (std::size_t i = 0; i < 3 * nv; ++i) V[i] = ref[i % 3] + u(rng);
  for (int j = 0; j < 3; ++j) V[3 * 2 + j] = 2 * V[3 * 1 + j] - V[j];  // vertices 0, 1, 2 collinear
  for (std::size_t n : {std::size_t(8), std::size_t(96), detail::kMassBlock}) {
    std::vector<I> T(3 * n);
    for (auto& x : T) x = static_cast<I>(rng() % nv);
    for (std::size_t k = 0; k < n; k += 7) T[3 * k + 1] = T[3 * k];          // a repeated index
    for (std::size_t k = 3; k < n; k += 11) T[3 * k + 2] = T[3 * k + 1];     // another
    for (std::size_t k = 5; k < n; k += 13) T[3 * k] = 2, T[3 * k + 1] = 0, T[3 * k + 2] = 1;  // collinear
    // The copy the other path makes, for the plain integrals.
    MassBlockIn in;
    in.n = n;
    for (int j = 0; j < 3; ++j) in.ref[j] = ref[j];
    for (std::size_t k = 0; k < n; ++k)
      for (int j = 0; j < 9; ++j) in.soa[j][k] = V[3 * static_cast<std::size_t>(T[3 * k + j / 3]) + j % 3];
    for (const auto [shell, scale] : {std::pair{false, 1.0}, {true, 1.0}, {false, 0.125}, {true, 8.0}}) {
      in.scale = scale;
      const Reference want = reference(in, shell);
      for (bool with_entries : {true, false}) {
        auto ent = std::make_unique<detail::EdgeEntries>();
        MassBlockOut got;
        ASSERT_TRUE(fused(V.data(), nv, T.data(), n, in, shell, got, with_entries ? ent.get() : nullptr));
        for (int j = 0; j < 11; ++j) {
          const double size = std::pow(scale, j == 0 || j == 10 ? 3 : j < 4 ? 4 : 5);
          EXPECT_NEAR(got.m[j], static_cast<double>(want.m[j]), 1e-13 * size * static_cast<double>(n))
              << "n=" << n << " shell=" << shell << " m[" << j << "]";
        }
        for (int j = 0; j < 3; ++j) {
          EXPECT_EQ(got.lo[j], want.lo[j]) << "n=" << n << " axis " << j;
          EXPECT_EQ(got.hi[j], want.hi[j]) << "n=" << n << " axis " << j;
        }
        EXPECT_EQ(got.degenerate, want.degenerate) << "n=" << n;
        if (!with_entries) continue;
        std::size_t repeated = 0;
        for (std::size_t k = 0; k < n; ++k) {
          const Entries e = plain_entries(&T[3 * k]);
          ASSERT_EQ(ent->lo[k], e.lo) << "triangle " << k;
          if (e.lo == 0xFFFFFFFFu) {
            ++repeated;
            continue;
          }
          EXPECT_EQ(ent->mi[k], e.mi) << "triangle " << k;
          EXPECT_EQ(ent->e01[k], std::uint64_t(e.e1) << 32 | e.e0) << "triangle " << k;
          EXPECT_EQ(ent->e2[k], e.e2) << "triangle " << k;
        }
        EXPECT_GE(repeated, n / 7);
      }
    }
    // An index out of range, past the end or negative, in any lane and corner.
    for (std::size_t at : {std::size_t(0), 3 * n - 1, 3 * (n / 2) + 1})
      for (I bad : {static_cast<I>(nv), static_cast<I>(-1)}) {
        std::vector<I> B = T;
        B[at] = bad;
        MassBlockOut got;
        auto ent = std::make_unique<detail::EdgeEntries>();
        EXPECT_FALSE(fused(V.data(), nv, B.data(), n, in, false, got, ent.get())) << "index " << at << " = " << bad;
      }
  }
}

// The fused kernels of one instruction set, for both index types.
template <class Fn32, class Fn64>
void check_fused_isa(const char* name, Fn32 f32, Fn64 f64) {
  check_fused_kernel<std::int32_t>(name, f32);
  check_fused_kernel<std::int64_t>(name, f64);
}

bool cpu_runs(const char* isa) {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (std::string(isa) == "avx2") return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (std::string(isa) == "avx512")
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("fma");
#endif
  return std::string(isa) == "sse2";
}

TEST(FusedKernel, Sse2MatchesThePlainIntegralsAndEntriesForBothIndexTypes) {
  check_fused_isa("sse2", static_cast<detail::FusedKernel<std::int32_t>>(detail::fused_block_sse2),
                  static_cast<detail::FusedKernel<std::int64_t>>(detail::fused_block_sse2));
}

TEST(FusedKernel, Avx2MatchesThePlainIntegralsAndEntriesForBothIndexTypes) {
  if (!cpu_runs("avx2")) GTEST_SKIP() << "skipped: this CPU has no AVX2 + FMA, so the AVX2 kernel cannot run here";
  check_fused_isa("avx2", static_cast<detail::FusedKernel<std::int32_t>>(detail::fused_block_avx2),
                  static_cast<detail::FusedKernel<std::int64_t>>(detail::fused_block_avx2));
}

TEST(FusedKernel, Avx512MatchesThePlainIntegralsAndEntriesForBothIndexTypes) {
  if (!cpu_runs("avx512"))
    GTEST_SKIP() << "skipped: this CPU has no AVX-512 F + DQ + VL, so the AVX-512 kernel cannot run here";
  check_fused_isa("avx512", static_cast<detail::FusedKernel<std::int32_t>>(detail::fused_block_avx512),
                  static_cast<detail::FusedKernel<std::int64_t>>(detail::fused_block_avx512));
}

TEST(FusedKernel, TheDispatchedOnesAreThoseOfTheChosenInstructionSet) {
  const std::string isa = detail::mass_kernel_name();
  const auto f64 = detail::fused_kernel<std::int64_t>();
  const auto f32 = detail::fused_kernel<std::int32_t>();
  using F64 = detail::FusedKernel<std::int64_t>;
  using F32 = detail::FusedKernel<std::int32_t>;
  const F64 want64 = isa == "avx512" ? static_cast<F64>(detail::fused_block_avx512)
                     : isa == "avx2" ? static_cast<F64>(detail::fused_block_avx2)
                                     : static_cast<F64>(detail::fused_block_sse2);
  const F32 want32 = isa == "avx512" ? static_cast<F32>(detail::fused_block_avx512)
                     : isa == "avx2" ? static_cast<F32>(detail::fused_block_avx2)
                                     : static_cast<F32>(detail::fused_block_sse2);
  EXPECT_EQ(f64, want64) << isa;
  EXPECT_EQ(f32, want32) << isa;
}

TEST(BoxKernel, EveryInstructionSetFindsTheBoxAndEveryNonFiniteCoordinate) {
  const auto kernels = this_cpu(detail::box_scan_sse2, detail::box_scan_avx2, detail::box_scan_avx512);
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  const std::size_t nv = 203;
  std::vector<double> V(3 * nv);
  for (auto& x : V) x = u(rng);
  for (const auto& [v0, v1] : {std::pair<std::size_t, std::size_t>{0, 1}, {0, 7}, {3, 20}, {0, nv}, {5, nv}}) {
    double want_lo[3], want_hi[3];
    for (int j = 0; j < 3; ++j) {
      want_lo[j] = want_hi[j] = V[3 * v0 + j];
      for (std::size_t v = v0; v < v1; ++v) {
        want_lo[j] = std::min(want_lo[j], V[3 * v + j]);
        want_hi[j] = std::max(want_hi[j], V[3 * v + j]);
      }
    }
    for (const auto& [name, scan] : kernels) {
      double lo[3], hi[3];
      bool finite = false;
      scan(V.data(), v0, v1, lo, hi, &finite);
      EXPECT_TRUE(finite) << name;
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(lo[j], want_lo[j]) << name << " [" << v0 << ", " << v1 << ") axis " << j;
        EXPECT_EQ(hi[j], want_hi[j]) << name << " [" << v0 << ", " << v1 << ") axis " << j;
      }
      // One coordinate NaN or infinite, anywhere in the range: found; outside it: not.
      for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
        for (std::size_t i : {3 * v0, 3 * v1 - 1, 3 * ((v0 + v1) / 2) + 1}) {
          std::vector<double> W = V;
          W[i] = bad;
          scan(W.data(), v0, v1, lo, hi, &finite);
          EXPECT_FALSE(finite) << name << " coordinate " << i << " = " << bad;
          if (v1 < nv) {
            W = V;
            W[3 * v1] = bad;
            scan(W.data(), v0, v1, lo, hi, &finite);
            EXPECT_TRUE(finite) << name << ": a coordinate past the range";
          }
        }
    }
  }
}

// The same mesh with its triangles in a random order.
Mesh shuffled_triangles(const Mesh& m, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> order(m.nt());
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
  std::shuffle(order.begin(), order.end(), rng);
  Mesh s = m;
  for (std::size_t t = 0; t < order.size(); ++t)
    std::copy(&m.T[3 * order[t]], &m.T[3 * order[t]] + 3, &s.T[3 * t]);
  return s;
}

// The same triangles with every quad's first triangle listed first and its
// second one after all the first ones (revolve lists them in pairs).
Mesh halves_in_turn(const Mesh& m) {
  Mesh h = m;
  std::size_t out = 0;
  for (std::size_t parity = 0; parity < 2; ++parity)
    for (std::size_t t = parity; t < m.nt(); t += 2, ++out) std::copy(&m.T[3 * t], &m.T[3 * t] + 3, &h.T[3 * out]);
  return h;
}

// Edge uses counted one edge at a time in a std::map.
MeshDiagnostics brute_force(const Mesh& m) {
  std::map<std::pair<std::int32_t, std::int32_t>, std::pair<int, int>> uses;  // (lo, hi) -> (lo->hi, hi->lo)
  MeshDiagnostics d;
  for (std::size_t t = 0; t < m.nt(); ++t) {
    const std::int32_t* v = &m.T[3 * t];
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;
    for (int e = 0; e < 3; ++e) {
      const std::int32_t a = v[e], b = v[(e + 1) % 3];
      auto& u = uses[{std::min(a, b), std::max(a, b)}];
      (a < b ? u.first : u.second) += 1;
    }
  }
  for (const auto& [edge, u] : uses) {
    const int n = u.first + u.second;
    d.boundary_edges += n == 1;
    d.nonmanifold_edges += n >= 3;
    d.misoriented_edges += n == 2 && (u.first == 2 || u.second == 2);
  }
  return d;
}

TEST(MassProperties, TwoThreadPathCountsEdgesLikeABruteForceCount) {
  // 2 * 300 * 150 = 90000 triangles (above the 2^16 threshold), shuffled so both
  // threads see every part of the vertex range.
  Mesh m = testing::torus(2.0, 0.5, 300, 150);
  Mesh s = shuffled_triangles(m, 11);
  const MassProperties whole = props_of(s.V.data(), s.nv(), s.T.data(), s.nt());
  EXPECT_TRUE(whole.diagnostics.closed);
  const MassProperties ordered = props_of(m.V.data(), m.nv(), m.T.data(), m.nt());
  EXPECT_NEAR(whole.volume, ordered.volume, 1e-13 * ordered.volume);

  // Defects spread over the array: holes, flips, fins, repeated indices; also in a mesh listing
  // its quads' first triangles, then their second ones: each thread's triangles then come from
  // both halves of the list.
  const auto with_defects = [](Mesh bad) {
    for (std::size_t t = 100; t < bad.nt(); t += 9001) std::swap(bad.T[3 * t + 1], bad.T[3 * t + 2]);
    for (std::size_t t = 50; t < bad.nt(); t += 7919) bad.T.insert(bad.T.end(), {bad.T[3 * t], bad.T[3 * t + 1], 5});
    for (std::size_t t = 0; t < bad.nt(); t += 11111) bad.T[3 * t + 2] = bad.T[3 * t];
    bad.T.erase(bad.T.begin() + 3 * 45000, bad.T.begin() + 3 * 45004);
    return bad;
  };
  const Mesh bad = with_defects(s), bad_halves = with_defects(halves_in_turn(m));
  const Mesh good_halves = halves_in_turn(m);
  const MassProperties halves = props_of(good_halves.V.data(), good_halves.nv(), good_halves.T.data(), good_halves.nt());
  EXPECT_TRUE(halves.diagnostics.closed);
  EXPECT_NEAR(halves.volume, ordered.volume, 1e-13 * ordered.volume);
  for (auto* idx : {&bad, &bad_halves}) {
    const MeshDiagnostics want = brute_force(*idx);
    const MeshDiagnostics got = diagnostics_of(idx->V.data(), idx->nv(), idx->T.data(), idx->nt());
    std::vector<std::int64_t> T64(idx->T.begin(), idx->T.end());
    const MeshDiagnostics got64 = diagnostics_of(idx->V.data(), idx->nv(), T64.data(), idx->nt());
    ASSERT_GT(want.boundary_edges, 0u);
    ASSERT_GT(want.nonmanifold_edges, 0u);
    ASSERT_GT(want.misoriented_edges, 0u);
    for (const MeshDiagnostics* g : {&got, &got64}) {
      EXPECT_EQ(g->boundary_edges, want.boundary_edges);
      EXPECT_EQ(g->nonmanifold_edges, want.nonmanifold_edges);
      EXPECT_EQ(g->misoriented_edges, want.misoriented_edges);
      EXPECT_FALSE(g->closed);
      EXPECT_GE(g->degenerate_triangles, 9u);  // the repeated-index ones, at least
    }
  }
  // An index out of range in the second thread's half is found and named.
  Mesh far = s;
  far.T[3 * (far.nt() - 3) + 1] = static_cast<std::int32_t>(far.nv());
  const Result<MassProperties> refused =
      geometry::mass_properties(far.V.data(), far.nv(), far.T.data(), far.nt());
  EXPECT_EQ(refused.code(), Code::out_of_range) << "no error";
  EXPECT_NE(refused.message().find("triangle " + std::to_string(far.nt() - 3)), std::string::npos)
      << refused.message();
}

TEST(RunsInVertexOrder, CoverEveryTriangleOnceAndKeepEachEndToItsOwnVertices) {
  // 2 * 300 * 150 = 90000 triangles in quad order, in halves (every vertex
  // reached from both halves of the list) and shuffled.
  const Mesh quads = testing::torus(2.0, 0.5, 300, 150);
  const Mesh halves = halves_in_turn(quads), shuffled = shuffled_triangles(quads, 5);
  for (const Mesh* m : {&quads, &halves, &shuffled}) {
    const std::vector<detail::TriangleRange> runs = detail::runs_in_vertex_order(m->T.data(), m->nt());
    // The two threads meeting half way: the runs before the middle (by triangles) and after it.
    std::vector<int> end_of(m->nt(), -1);
    std::size_t taken = 0;
    for (const auto& [t0, t1] : runs) {
      ASSERT_LT(t0, t1);
      ASSERT_LE(t1, m->nt());
      ASSERT_LE(t1 - t0, detail::kSplitChunk);
      for (std::size_t t = t0; t < t1; ++t) {
        ASSERT_EQ(end_of[t], -1) << "triangle " << t << " in two runs";
        end_of[t] = taken < m->nt() / 2 ? 0 : 1;
      }
      taken += t1 - t0;
    }
    ASSERT_EQ(taken, m->nt());  // with the check above: each triangle exactly once
    // The vertices under which both ends file edges (the smallest and middle corner of a triangle).
    std::vector<unsigned> filed_by(m->nv(), 0);
    for (std::size_t t = 0; t < m->nt(); ++t) {
      std::int32_t c[3] = {m->T[3 * t], m->T[3 * t + 1], m->T[3 * t + 2]};
      std::sort(c, c + 3);
      filed_by[c[0]] |= 1u << end_of[t];
      filed_by[c[1]] |= 1u << end_of[t];
    }
    const double both = std::count(filed_by.begin(), filed_by.end(), 3u) / static_cast<double>(m->nv());
    // In position order, the halves would share every vertex (and a shuffled
    // mesh has no order to follow): the test can tell. Where the ends meet is
    // ragged by a chunk (4096 triangles, here some 14 of the 150 rings).
    if (m == &shuffled)
      EXPECT_GT(both, 0.5);
    else
      EXPECT_LT(both, 0.12) << (m == &quads ? "quads" : "halves");
  }
}

TEST(MassProperties, LargeMeshesGiveTheSameBitsWhicheverThreadTakesWhichRun) {
  // The runs go to whichever thread gets to them first: calls one after the
  // other and four at once (so the threads' timing varies) must agree bit for bit.
  const Mesh m = halves_in_turn(testing::torus(2.0, 0.5, 300, 150));
  const MassProperties first = props_of(m.V.data(), m.nv(), m.T.data(), m.nt());
  const auto same = [&](const MassProperties& p) {
    bool eq = p.volume == first.volume && p.area == first.area && p.center_of_mass == first.center_of_mass;
    for (int i = 0; i < 3; ++i) eq = eq && p.inertia[i] == first.inertia[i];
    return eq;
  };
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(same(props_of(m.V.data(), m.nv(), m.T.data(), m.nt()))) << "call " << k;
  std::vector<std::thread> threads;
  int agree[4] = {0, 0, 0, 0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) agree[t] += same(props_of(m.V.data(), m.nv(), m.T.data(), m.nt()));
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(agree[t], 5) << "thread " << t;
}

TEST(MassProperties, EveryCornerOrderFilesTheSameEdges) {
  // The sweep sorts each triangle's corners and files its edges by the parity
  // of the sort: every triangle turned to start at a random corner (all three
  // rotations, so every sort case) must give the same volume and diagnostics,
  // and a reversed triangle (an odd order) must count as misoriented. Both the
  // one-thread (small) and the two-thread (large) paths.
  for (const auto& [M, N] : {std::pair<int, int>{40, 20}, std::pair<int, int>{300, 150}}) {
    const Mesh m = testing::torus(2.0, 0.5, M, N);
    Mesh r = shuffled_triangles(m, 17);
    std::mt19937_64 rng(23);
    for (std::size_t t = 0; t < r.nt(); ++t) std::rotate(&r.T[3 * t], &r.T[3 * t] + rng() % 3, &r.T[3 * t] + 3);
    const MassProperties ordered = props_of(m.V.data(), m.nv(), m.T.data(), m.nt());
    const MassProperties turned = props_of(r.V.data(), r.nv(), r.T.data(), r.nt());
    EXPECT_TRUE(turned.diagnostics.closed) << M;
    EXPECT_NEAR(turned.volume, ordered.volume, 1e-12 * ordered.volume) << M;
    Mesh bad = r;
    for (std::size_t t = 5; t < bad.nt(); t += 997) std::swap(bad.T[3 * t], bad.T[3 * t + 1 + rng() % 2]);
    const MeshDiagnostics want = brute_force(bad);
    const MeshDiagnostics got = diagnostics_of(bad.V.data(), bad.nv(), bad.T.data(), bad.nt());
    ASSERT_GT(want.misoriented_edges, 0u);
    EXPECT_EQ(got.misoriented_edges, want.misoriented_edges) << M;
    EXPECT_EQ(got.boundary_edges, want.boundary_edges) << M;
    EXPECT_EQ(got.nonmanifold_edges, want.nonmanifold_edges) << M;
  }
}

// Each edge used once in each direction: sorted, the entries are pairs
// (u << 1, u << 1 | 1) with u distinct.
bool valid_entries(std::vector<std::uint32_t> e) {
  std::sort(e.begin(), e.end());
  if (e.size() % 2) return false;
  for (std::size_t i = 0; i < e.size(); i += 2) {
    if ((e[i] & 1u) || e[i + 1] != (e[i] | 1u)) return false;
    if (i + 2 < e.size() && (e[i + 2] >> 1) == (e[i] >> 1)) return false;
  }
  return true;
}

TEST(EdgeKernel, EveryInstructionSetPassesExactlyTheValidVertices) {
  const auto kernels = this_cpu(detail::edge_check_sse2, detail::edge_check_avx2, detail::edge_check_avx512);
  constexpr std::size_t K = detail::kEdgeSlots;
  std::mt19937_64 rng(5);
  const std::size_t nv = 3001;
  // parts 3: two parts, each vertex's entries all in one of them (AVX2 loads
  // such runs as rows rather than gathering them).
  for (int parts : {1, 2, 3}) {
    // Unused slots hold garbage: large, or (parts 3) zero, which sorts before every entry.
    std::vector<std::uint32_t> slots(2 * K * nv, parts == 3 ? 0u : 0xDEADBEEFu), count0(nv), count1(nv);
    std::vector<std::vector<std::uint32_t>> all(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      // Mostly valid vertices (0 to 5 edges, each used both ways), the rest with
      // one defect: a third use, a use missing, a direction repeated, or too many.
      std::vector<std::uint32_t> e;
      const int edges = static_cast<int>(rng() % 6), defect = static_cast<int>(rng() % 10);
      for (int i = 0; i < edges; ++i) {
        const std::uint32_t u = static_cast<std::uint32_t>(v + 1 + rng() % 50 + 50 * i);  // distinct, > v
        e.push_back(u << 1);
        e.push_back(u << 1 | 1u);
      }
      if (defect == 0 && !e.empty()) e.push_back(e[0] ^ static_cast<std::uint32_t>(rng() % 2));
      if (defect == 1 && !e.empty()) e.pop_back();
      if (defect == 2 && !e.empty()) e.back() ^= 1u;
      if (defect == 3)
        for (std::uint32_t u = 0; u < 5; ++u) e.insert(e.end(), {(50000 + u) << 1, (50000 + u) << 1 | 1u});
      std::shuffle(e.begin(), e.end(), rng);
      // Split between the parts (at most K each in the slots; the kernel flags more anyway).
      const std::size_t first = parts == 1   ? e.size()
                                : parts == 2 ? std::min<std::size_t>(rng() % (e.size() + 1), K)
                                             : (rng() % 2 ? e.size() : 0);
      count0[v] = static_cast<std::uint32_t>(first);
      count1[v] = static_cast<std::uint32_t>(e.size() - first);
      for (std::size_t i = 0; i < std::min(first, K); ++i) slots[K * v + i] = e[i];
      for (std::size_t i = first; i < std::min(e.size(), first + K); ++i) slots[K * nv + K * v + i - first] = e[i];
      all[v] = e;
    }
    for (std::size_t v0 : {std::size_t(0), std::size_t(7)}) {
      detail::EdgeCheckIn in;
      in.slots = slots.data();
      in.stride = K * nv;
      in.count0 = count0.data();
      in.count1 = parts >= 2 ? count1.data() : nullptr;
      in.v0 = v0;
      in.v1 = nv;
      for (const auto& [name, kernel] : kernels) {
        std::vector<std::uint32_t> flagged(nv);
        const std::size_t nf = kernel(in, flagged.data());
        std::vector<bool> is_flagged(nv);
        for (std::size_t f = 0; f < nf; ++f) {
          ASSERT_GE(flagged[f], v0);
          ASSERT_LT(flagged[f], nv);
          is_flagged[flagged[f]] = true;
        }
        std::size_t passed = 0;
        for (std::size_t v = v0; v < nv; ++v) {
          const bool good = all[v].size() <= K && valid_entries(all[v]);
          if (!good) EXPECT_TRUE(is_flagged[v]) << name << " parts=" << parts << " v=" << v << ": a problem let through";
          passed += !is_flagged[v];
          // Only the few at the end that no full vector reaches may be flagged when good.
          if (good && is_flagged[v]) EXPECT_GE(v + 16, nv) << name << " v=" << v << ": a good vertex flagged";
        }
        EXPECT_GT(passed, nv / 3) << name;
      }
    }
  }
}

TEST(MassProperties, VerticesWithManyEdgesSpillAndAreCountedExactly) {
  // A cone of 40000 segments: 80000 triangles (two threads). Its base centre is
  // vertex 0, the smaller vertex of its 40000 edges: 80000 entries, far past the
  // slots; the triangles are shuffled so that both halves spill.
  const Mesh cone = testing::cone(1.0, 1.0, 40000);
  ASSERT_GE(cone.nt(), std::size_t(1) << 16);
  Mesh m = shuffled_triangles(cone, 3);
  const MassProperties r = props_of(m.V.data(), m.nv(), m.T.data(), m.nt());
  EXPECT_TRUE(r.diagnostics.closed);
  EXPECT_NEAR(r.volume, testing::kPi / 3.0, 1e-6);  // r^2 h pi / 3, less the polygon's shortfall
  Mesh bad = m;
  for (std::size_t t = 3; t < bad.nt(); t += 10007) std::swap(bad.T[3 * t + 1], bad.T[3 * t + 2]);
  bad.T.insert(bad.T.end(), {bad.T[0], bad.T[1], bad.T[2]});  // a third use of three edges
  const MeshDiagnostics want = brute_force(bad);
  const MeshDiagnostics got = diagnostics_of(bad.V.data(), bad.nv(), bad.T.data(), bad.nt());
  ASSERT_GT(want.nonmanifold_edges, 0u);
  ASSERT_GT(want.misoriented_edges, 0u);
  EXPECT_EQ(got.boundary_edges, want.boundary_edges);
  EXPECT_EQ(got.nonmanifold_edges, want.nonmanifold_edges);
  EXPECT_EQ(got.misoriented_edges, want.misoriented_edges);
}

TEST(MassProperties, ConcurrentCallsOfDifferentSizesShareNoScratch) {
  // The kept scratch block goes to one call at a time: calls on two threads at
  // once, large and small, in both orders, give what they give alone.
  const Mesh large = testing::torus(2.0, 0.5, 300, 150), small = testing::torus(1.0, 0.25, 40, 20);
  const MassProperties want_large = props_of(large.V.data(), large.nv(), large.T.data(), large.nt());
  const MassProperties want_small = props_of(small.V.data(), small.nv(), small.T.data(), small.nt());
  auto run = [](const Mesh& m, const MassProperties& want, int times, int* mismatches) {
    for (int i = 0; i < times; ++i) {
      const MassProperties r = props_of(m.V.data(), m.nv(), m.T.data(), m.nt());
      *mismatches += r.volume != want.volume || r.inertia != want.inertia || !r.diagnostics.closed;
    }
  };
  int bad_large = 0, bad_small = 0;
  std::thread other(run, std::cref(small), std::cref(want_small), 200, &bad_small);
  run(large, want_large, 20, &bad_large);
  other.join();
  EXPECT_EQ(bad_large, 0);
  EXPECT_EQ(bad_small, 0);
}

TEST(MassProperties, CoordinatesTooLargeToIntegrateAreAnErrorNotGarbage) {
  // Finite, but their products overflow; the box center alone would overflow as (l + u) / 2.
  const std::vector<double> V = {1e308, 0, 0, 1.7e308, 0, 0, 1e308, 1, 0, -1.7e308, 0, 1};
  const std::vector<std::int32_t> T = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
  for (MassMode mode : {MassMode::exact, MassMode::shell}) {
    const Result<MassProperties> r = geometry::mass_properties(V.data(), 4, T.data(), 4, 1.0, mode);
    EXPECT_EQ(r.code(), Code::overflow) << "no error";
    EXPECT_NE(r.message().find("too large"), std::string::npos) << r.message();
  }
  // A padded block whose lanes are not finite still counts only its own triangles.
  MassBlockIn in;
  in.n = 3;
  for (int j = 0; j < 3; ++j) in.ref[j] = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 8; ++k)
    for (int j = 0; j < 9; ++j) in.soa[j][k] = in.ref[j % 3];
  MassBlockOut out;
  detail::mass_kernel()(in, false, out);
  EXPECT_LE(out.degenerate, 3u);
}

TEST(MassProperties, FusedAndCopyingSweepsGiveTheSameResults) {
  ASSERT_NE(detail::fused_kernel<std::int64_t>(), nullptr) << "every instruction set has a fused kernel";
  // Two threads, parts whose blocks end off a multiple of 8 (a few triangles
  // cut), with defects (holes, flips, repeated indices) and a vertex whose
  // entries spill; int32 and int64 indices.
  Mesh m = shuffled_triangles(testing::torus(2.0, 0.5, 300, 150), 5);
  m.T.erase(m.T.begin() + 3 * 1000, m.T.begin() + 3 * 1005);
  for (std::size_t t = 7; t < m.nt(); t += 4999) std::swap(m.T[3 * t + 1], m.T[3 * t + 2]);
  for (std::size_t t = 0; t < m.nt(); t += 12345) m.T[3 * t + 2] = m.T[3 * t];
  for (std::size_t t = 0; t < 40; ++t) m.T.insert(m.T.end(), {0, static_cast<std::int32_t>(100 + t), 5});
  const Mesh closed = shuffled_triangles(testing::torus(1.0, 0.25, 400, 90), 9);
  for (const Mesh* mesh : {static_cast<const Mesh*>(&m), &closed}) {
    std::vector<std::int64_t> T64(mesh->T.begin(), mesh->T.end());
    MeshDiagnostics d[2][2];
    MassProperties r[2];
    for (int fused = 0; fused < 2; ++fused) {
      detail::set_fused_kernels(fused == 1);
      d[fused][0] = diagnostics_of(mesh->V.data(), mesh->nv(), mesh->T.data(), mesh->nt());
      d[fused][1] = diagnostics_of(mesh->V.data(), mesh->nv(), T64.data(), mesh->nt());
      if (mesh == &closed) r[fused] = props_of(mesh->V.data(), mesh->nv(), T64.data(), mesh->nt());
    }
    detail::set_fused_kernels(true);
    const MeshDiagnostics want = brute_force(*mesh);
    for (const auto& by_type : d)
      for (const MeshDiagnostics& g : by_type) {
        EXPECT_EQ(g.boundary_edges, want.boundary_edges);
        EXPECT_EQ(g.nonmanifold_edges, want.nonmanifold_edges);
        EXPECT_EQ(g.misoriented_edges, want.misoriented_edges);
        EXPECT_EQ(g.degenerate_triangles, d[0][0].degenerate_triangles);
        EXPECT_EQ(g.signed_volume, g.signed_volume);  // not NaN
        EXPECT_NEAR(g.signed_volume, d[0][0].signed_volume, 1e-13 * std::abs(d[0][0].signed_volume) + 1e-15);
      }
    if (mesh == &m) {
      EXPECT_GT(want.boundary_edges + want.misoriented_edges + want.nonmanifold_edges, 0u);
    } else {
      ASSERT_TRUE(r[0].diagnostics.closed);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          EXPECT_NEAR(r[1].inertia[i][j], r[0].inertia[i][j], 1e-12 * r[0].inertia[0][0]) << i << j;
    }
  }
}

TEST(MassKernelDispatch, PicksTheWidestKernelsThisCpuRuns) {
  // mass_kernel_dispatch.cpp's choice, against the CPU's own feature flags.
  std::string want = "sse2";
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl"))
    want = "avx512";
  else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    want = "avx2";
#endif
  // ROTKIT_MASS_ISA caps the choice (tests/native/CMakeLists.txt runs the sweep's tests again under sse2).
  if (const char* cap = std::getenv("ROTKIT_MASS_ISA")) {
    if (std::string(cap) == "sse2") want = "sse2";
    if (std::string(cap) == "avx2" && want == "avx512") want = "avx2";
  }
  EXPECT_EQ(detail::mass_kernel_name(), want);
  const detail::MassKernel mass = want == "avx512" ? detail::mass_block_avx512
                                  : want == "avx2" ? detail::mass_block_avx2
                                                   : detail::mass_block_sse2;
  const detail::EdgeKernel edge = want == "avx512" ? detail::edge_check_avx512
                                  : want == "avx2" ? detail::edge_check_avx2
                                                   : detail::edge_check_sse2;
  const detail::BoxKernel box = want == "avx512" ? detail::box_scan_avx512
                                : want == "avx2" ? detail::box_scan_avx2
                                                 : detail::box_scan_sse2;
  EXPECT_EQ(detail::mass_kernel(), mass);
  EXPECT_EQ(detail::edge_kernel(), edge);
  EXPECT_EQ(detail::box_kernel(), box);
  // The fused kernels on every instruction set, while enabled.
  EXPECT_NE(detail::fused_kernel<std::int32_t>(), nullptr);
  EXPECT_NE(detail::fused_kernel<std::int64_t>(), nullptr);
  detail::set_fused_kernels(false);
  EXPECT_EQ(detail::fused_kernel<std::int64_t>(), nullptr);
  detail::set_fused_kernels(true);
}

}  // namespace
}  // namespace rotkit::geometry
