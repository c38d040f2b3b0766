// The mass kernel of every instruction set this CPU runs, against the
// integrals written out plainly in long double; and the two-thread path of
// mass_properties (meshes above 2^16 triangles) against a brute-force edge count.
#include "geometry/mass_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <map>
#include <random>
#include <utility>

#include "meshes.hpp"
#include "rotkit/geometry/mass_properties.hpp"
#include "testing.hpp"

namespace rotkit {
namespace {

using detail::MassBlockIn;
using detail::MassBlockOut;
using testing::Mesh;

struct Reference {
  long double m[11] = {};
  long double extent = 0;
  std::size_t degenerate = 0;
};

Reference reference(const MassBlockIn& in, bool shell) {
  Reference r;
  for (std::size_t k = 0; k < in.n; ++k) {
    long double p[3][3];
    for (int c = 0; c < 3; ++c)
      for (int j = 0; j < 3; ++j) {
        p[c][j] = static_cast<long double>(in.soa[3 * c + j][k]) - in.ref[j];
        r.extent = std::max(r.extent, std::fabs(p[c][j]));
      }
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
    r.degenerate += n2 <= 1e-24L * l1 * l2;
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

// n random triangles (one in eight collinear) around ref, padded as the kernel expects.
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
    for (int j = 0; j < 9; ++j) in.soa[j][k] = in.ref[j % 3];
  return in;
}

TEST(MassKernel, EveryInstructionSetMatchesThePlainIntegrals) {
  std::vector<std::pair<const char*, detail::MassKernel>> kernels = {{"sse2", detail::mass_block_sse2}};
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    kernels.push_back({"avx2", detail::mass_block_avx2});
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"))
    kernels.push_back({"avx512", detail::mass_block_avx512});
#endif
  std::mt19937_64 rng(7);
  for (std::size_t n : {std::size_t(1), std::size_t(5), std::size_t(8), std::size_t(131), detail::kMassBlock}) {
    const MassBlockIn in = random_block(rng, n);
    for (bool shell : {false, true}) {
      const Reference want = reference(in, shell);
      for (const auto& [name, kernel] : kernels) {
        MassBlockOut got;
        kernel(in, shell, got);
        for (int j = 0; j < 11; ++j) {
          // Each term is O(1); the sum's rounding is a few ulps per term.
          EXPECT_NEAR(got.m[j], static_cast<double>(want.m[j]), 1e-13 * static_cast<double>(n))
              << name << " n=" << n << " shell=" << shell << " m[" << j << "]";
        }
        EXPECT_EQ(got.extent, static_cast<double>(want.extent)) << name << " n=" << n;
        EXPECT_EQ(got.degenerate, want.degenerate) << name << " n=" << n;
      }
    }
  }
  EXPECT_STRNE(detail::mass_kernel_name(), "");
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
  std::mt19937_64 rng(11);
  std::vector<std::size_t> order(m.nt());
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
  std::shuffle(order.begin(), order.end(), rng);
  Mesh s = m;
  for (std::size_t t = 0; t < order.size(); ++t)
    std::copy(&m.T[3 * order[t]], &m.T[3 * order[t]] + 3, &s.T[3 * t]);
  const MassProperties whole = mass_properties(s.V.data(), s.nv(), s.T.data(), s.nt());
  EXPECT_TRUE(whole.diagnostics.closed);
  const MassProperties ordered = mass_properties(m.V.data(), m.nv(), m.T.data(), m.nt());
  EXPECT_NEAR(whole.volume, ordered.volume, 1e-13 * ordered.volume);

  // Defects spread over the array: holes, flips, fins, repeated indices.
  Mesh bad = s;
  for (std::size_t t = 100; t < bad.nt(); t += 9001) std::swap(bad.T[3 * t + 1], bad.T[3 * t + 2]);
  for (std::size_t t = 50; t < bad.nt(); t += 7919) bad.T.insert(bad.T.end(), {bad.T[3 * t], bad.T[3 * t + 1], 5});
  for (std::size_t t = 0; t < bad.nt(); t += 11111) bad.T[3 * t + 2] = bad.T[3 * t];
  bad.T.erase(bad.T.begin() + 3 * 45000, bad.T.begin() + 3 * 45004);
  for (auto* idx : {&bad}) {
    const MeshDiagnostics want = brute_force(*idx);
    const MeshDiagnostics got = mesh_diagnostics(idx->V.data(), idx->nv(), idx->T.data(), idx->nt());
    std::vector<std::int64_t> T64(idx->T.begin(), idx->T.end());
    const MeshDiagnostics got64 = mesh_diagnostics(idx->V.data(), idx->nv(), T64.data(), idx->nt());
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
  try {
    mass_properties(far.V.data(), far.nv(), far.T.data(), far.nt());
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle " + std::to_string(far.nt() - 3)), std::string::npos) << e.what();
  }
}

TEST(MassProperties, CoordinatesTooLargeToIntegrateAreAnErrorNotGarbage) {
  // Finite, but their products overflow; the box center alone would overflow as (l + u) / 2.
  const std::vector<double> V = {1e308, 0, 0, 1.7e308, 0, 0, 1e308, 1, 0, -1.7e308, 0, 1};
  const std::vector<std::int32_t> T = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
  for (MassMode mode : {MassMode::exact, MassMode::shell}) {
    try {
      mass_properties(V.data(), 4, T.data(), 4, 1.0, mode);
      ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
    }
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

}  // namespace
}  // namespace rotkit
