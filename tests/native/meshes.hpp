// Test meshes with known analytic mass properties (closed, outward oriented).
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace rotkit::testing {

struct Mesh {
  std::vector<double> V;        // #V by 3
  std::vector<std::int32_t> T;  // #T by 3
  std::size_t nv() const { return V.size() / 3; }
  std::size_t nt() const { return T.size() / 3; }
};

constexpr double kPi = 3.14159265358979323846;

// Surface of revolution about z of the profile (r_k, z_k), M segments. Rings
// with r = 0 collapse to one pole vertex. The profile must run so that the
// outside is on its right when seen with z up (outer walls going up); with
// `periodic` the last point connects back to the first (torus).
inline Mesh revolve(const std::vector<std::pair<double, double>>& profile, int M, bool periodic = false) {
  Mesh m;
  const int K = static_cast<int>(profile.size());
  std::vector<int> first(K);
  for (int k = 0; k < K; ++k) {
    first[k] = static_cast<int>(m.nv());
    const auto [r, z] = profile[k];
    const int count = r == 0.0 ? 1 : M;
    for (int j = 0; j < count; ++j) {
      const double th = 2.0 * kPi * j / M;
      m.V.insert(m.V.end(), {r * std::cos(th), r * std::sin(th), z});
    }
  }
  auto at = [&](int k, int j) { return profile[k].first == 0.0 ? first[k] : first[k] + (j % M); };
  const int rings = periodic ? K : K - 1;
  for (int k = 0; k < rings; ++k) {
    const int k1 = (k + 1) % K;
    for (int j = 0; j < M; ++j) {
      const int A = at(k, j), B = at(k, j + 1), C = at(k1, j + 1), D = at(k1, j);
      if (profile[k].first != 0.0) m.T.insert(m.T.end(), {A, B, C});
      if (profile[k1].first != 0.0) m.T.insert(m.T.end(), {A, C, D});
    }
  }
  return m;
}

inline Mesh uv_sphere(double R, int M) {
  std::vector<std::pair<double, double>> p;
  const int K = M / 2;
  for (int k = 0; k <= K; ++k) {
    const double phi = kPi * k / K;
    p.push_back({k == 0 || k == K ? 0.0 : R * std::sin(phi), -R * std::cos(phi)});
  }
  return revolve(p, M);
}

inline Mesh cylinder(double r, double h, int M) { return revolve({{0, 0}, {r, 0}, {r, h}, {0, h}}, M); }
inline Mesh cone(double r, double h, int M) { return revolve({{0, 0}, {r, 0}, {0, h}}, M); }

inline Mesh torus(double R, double r, int M, int N) {
  std::vector<std::pair<double, double>> p;
  for (int k = 0; k < N; ++k) {
    const double phi = 2.0 * kPi * k / N;
    p.push_back({R + r * std::cos(phi), r * std::sin(phi)});
  }
  return revolve(p, M, true);
}

// Box [0, a] x [0, b] x [0, c], every face an n x n grid of quads split in two
// (12 n^2 triangles), vertices welded on the lattice.
inline Mesh grid_box(double a, double b, double c, int n) {
  Mesh m;
  std::map<std::int64_t, int> index;
  const std::int64_t s = n + 1;
  auto vert = [&](int i, int j, int k) {
    const std::int64_t key = (i * s + j) * s + k;
    auto [it, fresh] = index.emplace(key, static_cast<int>(m.nv()));
    if (fresh) m.V.insert(m.V.end(), {a * i / n, b * j / n, c * k / n});
    return it->second;
  };
  // Face with fixed axis `ax` at lattice value `fix`; (u, v) are the other two
  // axes in cyclic order, so u x v points along +ax; flip for the low face.
  for (int ax = 0; ax < 3; ++ax)
    for (int side = 0; side < 2; ++side) {
      const int fix = side ? n : 0;
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v) {
          auto P = [&](int du, int dv) {
            int c3[3];
            c3[ax] = fix;
            c3[(ax + 1) % 3] = u + du;
            c3[(ax + 2) % 3] = v + dv;
            return vert(c3[0], c3[1], c3[2]);
          };
          int q[4] = {P(0, 0), P(1, 0), P(1, 1), P(0, 1)};
          if (!side) std::swap(q[1], q[3]);
          m.T.insert(m.T.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        }
    }
  return m;
}

}  // namespace rotkit::testing
