// MikkTSpace tangents: see rotkit/geometry/mikktspace.hpp for the steps. Single precision
// throughout (the algorithm's own arithmetic: which triangles are degenerate, which way a UV area
// turns and which corners weld are decided on the float values), flat arrays, two hash tables
// (corner welding, edge matching), no allocation per corner.
#include "rotkit/geometry/mikktspace.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace rotkit::geometry {

namespace {

struct F3 {
  float x = 0.0f, y = 0.0f, z = 0.0f;
};
inline F3 operator+(F3 a, F3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline F3 operator-(F3 a, F3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline F3 operator*(float s, F3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline float dot(F3 a, F3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float length(F3 a) { return std::sqrt(dot(a, a)); }
inline bool same(F3 a, F3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
inline bool not_zero(float x) { return std::fabs(x) > FLT_MIN; }
inline bool not_zero(F3 a) { return not_zero(a.x) || not_zero(a.y) || not_zero(a.z); }
inline F3 normalized(F3 a) { return (1.0f / length(a)) * a; }
// a minus its part along unit n, normalized unless it is zero.
inline F3 in_plane(F3 a, F3 n) {
  const F3 p = a - dot(n, a) * n;
  return not_zero(p) ? normalized(p) : p;
}

constexpr unsigned kDegenerate = 1;        // two corners at one position
constexpr unsigned kQuadOneDegenerate = 2;  // a quad's triangle whose partner is degenerate
constexpr unsigned kGroupWithAny = 4;       // no UV direction: joins any group's orientation
constexpr unsigned kOrientPreserving = 8;   // positive UV area

// Bits of a float with -0 read as +0 (the weld compares with ==).
inline std::uint32_t bits(float f) {
  f += 0.0f;  // -0 + 0 = +0
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

inline std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

std::size_t table_size(std::size_t n) {
  std::size_t s = 16;
  while (s < 2 * n) s <<= 1;
  return s;
}

// One corner's tangent space while it is built.
struct TSpace {
  F3 os{1.0f, 0.0f, 0.0f};
  float mag_s = 1.0f;
  F3 ot{0.0f, 1.0f, 0.0f};
  float mag_t = 1.0f;
  int counter = 0;
  bool orient = true;
};

TSpace average(const TSpace& a, const TSpace& b) {
  TSpace r = a;
  if (a.mag_s == b.mag_s && a.mag_t == b.mag_t && same(a.os, b.os) && same(a.ot, b.ot)) return r;
  r.mag_s = 0.5f * (a.mag_s + b.mag_s);
  r.mag_t = 0.5f * (a.mag_t + b.mag_t);
  r.os = a.os + b.os;
  r.ot = a.ot + b.ot;
  if (not_zero(r.os)) r.os = normalized(r.os);
  if (not_zero(r.ot)) r.ot = normalized(r.ot);
  return r;
}

struct Mesh {
  const float* positions;
  const std::int32_t* corner_verts;
  const float* normals;
  const float* uvs;
  F3 position(std::int32_t c) const {
    const float* p = positions + 3 * static_cast<std::size_t>(corner_verts[c]);
    return {p[0], p[1], p[2]};
  }
  F3 normal(std::int32_t c) const {
    const float* n = normals + 3 * static_cast<std::size_t>(c);
    return {n[0], n[1], n[2]};
  }
  float u(std::int32_t c) const { return uvs[2 * static_cast<std::size_t>(c)]; }
  float v(std::int32_t c) const { return uvs[2 * static_cast<std::size_t>(c) + 1]; }
  bool same_corner(std::int32_t a, std::int32_t b) const {
    return same(position(a), position(b)) && same(normal(a), normal(b)) && u(a) == u(b) && v(a) == v(b);
  }
};

}  // namespace

Status mikktspace_tangents(const float* positions, std::size_t nv, const std::int32_t* corner_verts,
                           std::size_t corners, const std::int32_t* face_sizes, std::size_t faces,
                           const float* normals, const float* uvs, float* tangents, float* signs) {
  // --- Checks, and the triangle count.
  std::size_t sum = 0, tris = 0;
  for (std::size_t f = 0; f < faces; ++f) {
    const std::int32_t n = face_sizes[f];
    if (n < 3 || n > 4)
      return Status(Code::bad_topology, "face " + std::to_string(f) + " has " + std::to_string(n) +
                                            " corners (MikkTSpace takes triangles and quads)");
    sum += static_cast<std::size_t>(n);
    tris += static_cast<std::size_t>(n) - 2;
  }
  if (sum != corners)
    return Status(Code::invalid_argument, "face sizes sum to " + std::to_string(sum) + " corners, the mesh has " +
                                              std::to_string(corners));
  if (corners > static_cast<std::size_t>(INT32_MAX) / 2)
    return Status(Code::invalid_argument, "too many corners (" + std::to_string(corners) + ")");
  for (std::size_t c = 0; c < corners; ++c) {
    const std::int32_t v = corner_verts[c];
    if (v < 0 || static_cast<std::size_t>(v) >= nv)
      return Status(Code::out_of_range, "corner " + std::to_string(c) + " has vertex " + std::to_string(v) +
                                            " (the mesh has " + std::to_string(nv) + ")");
    const float* p = positions + 3 * static_cast<std::size_t>(v);
    const float* n = normals + 3 * c;
    const float* t = uvs + 2 * c;
    if (!(std::isfinite(p[0] + p[1] + p[2]) && std::isfinite(n[0] + n[1] + n[2]) && std::isfinite(t[0] + t[1])))
      return Status(Code::non_finite, "corner " + std::to_string(c) + " has a NaN or infinite position, normal or UV");
  }
  const Mesh m{positions, corner_verts, normals, uvs};

  // --- Weld: each corner's representative, the first corner with its position, normal and UV.
  std::vector<std::int32_t> weld(corners);
  {
    const std::size_t size = table_size(corners), mask = size - 1;
    std::vector<std::int32_t> table(size, -1);
    for (std::size_t c = 0; c < corners; ++c) {
      const F3 p = m.position(static_cast<std::int32_t>(c)), n = m.normal(static_cast<std::int32_t>(c));
      std::uint64_t h = mix((std::uint64_t(bits(p.x)) << 32) ^ bits(p.y));
      h = mix(h ^ ((std::uint64_t(bits(p.z)) << 32) ^ bits(n.x)));
      h = mix(h ^ ((std::uint64_t(bits(n.y)) << 32) ^ bits(n.z)));
      h = mix(h ^ ((std::uint64_t(bits(uvs[2 * c])) << 32) ^ bits(uvs[2 * c + 1])));
      std::size_t s = h & mask;
      while (true) {
        const std::int32_t e = table[s];
        if (e < 0) {
          table[s] = static_cast<std::int32_t>(c);
          weld[c] = static_cast<std::int32_t>(c);
          break;
        }
        if (m.same_corner(e, static_cast<std::int32_t>(c))) {
          weld[c] = e;
          break;
        }
        s = (s + 1) & mask;
      }
    }
  }

  // --- Triangles: corners (tc), welded corners (tv), face, flags.
  std::vector<std::int32_t> tc(3 * tris), tv(3 * tris), tface(tris), first(faces);
  std::vector<unsigned> flag(tris, 0);
  {
    std::size_t t = 0, c0 = 0;
    auto add = [&](std::size_t f, std::size_t a, std::size_t b, std::size_t c) {
      tc[3 * t] = static_cast<std::int32_t>(a);
      tc[3 * t + 1] = static_cast<std::int32_t>(b);
      tc[3 * t + 2] = static_cast<std::int32_t>(c);
      tface[t] = static_cast<std::int32_t>(f);
      ++t;
    };
    for (std::size_t f = 0; f < faces; ++f) {
      first[f] = static_cast<std::int32_t>(c0);
      if (face_sizes[f] == 3) {
        add(f, c0, c0 + 1, c0 + 2);
      } else {
        const auto i0 = static_cast<std::int32_t>(c0), i1 = i0 + 1, i2 = i0 + 2, i3 = i0 + 3;
        const float du02 = m.u(i2) - m.u(i0), dv02 = m.v(i2) - m.v(i0);
        const float du13 = m.u(i3) - m.u(i1), dv13 = m.v(i3) - m.v(i1);
        const float uv02 = du02 * du02 + dv02 * dv02, uv13 = du13 * du13 + dv13 * dv13;
        bool diag02;
        if (uv02 < uv13) {
          diag02 = true;
        } else if (uv13 < uv02) {
          diag02 = false;
        } else {
          const F3 d02 = m.position(i2) - m.position(i0), d13 = m.position(i3) - m.position(i1);
          diag02 = !(dot(d13, d13) < dot(d02, d02));
        }
        if (diag02) {
          add(f, c0, c0 + 1, c0 + 2);
          add(f, c0, c0 + 2, c0 + 3);
        } else {
          add(f, c0, c0 + 1, c0 + 3);
          add(f, c0 + 1, c0 + 2, c0 + 3);
        }
      }
      c0 += static_cast<std::size_t>(face_sizes[f]);
    }
    for (std::size_t k = 0; k < 3 * tris; ++k) tv[k] = weld[static_cast<std::size_t>(tc[k])];
  }

  // --- Degenerate triangles; quads with one degenerate triangle; the proper triangles in order.
  std::vector<std::int32_t> good;
  good.reserve(tris);
  for (std::size_t t = 0; t < tris; ++t) {
    const F3 p0 = m.position(tv[3 * t]), p1 = m.position(tv[3 * t + 1]), p2 = m.position(tv[3 * t + 2]);
    if (same(p0, p1) || same(p0, p2) || same(p1, p2))
      flag[t] |= kDegenerate;
    else
      good.push_back(static_cast<std::int32_t>(t));
  }
  for (std::size_t t = 0; t + 1 < tris; ++t) {
    if (tface[t] != tface[t + 1]) continue;
    if (((flag[t] ^ flag[t + 1]) & kDegenerate) != 0) {
      flag[t] |= kQuadOneDegenerate;
      flag[t + 1] |= kQuadOneDegenerate;
    }
    ++t;
  }

  // --- First-order tangent space of each proper triangle.
  std::vector<F3> os(tris), ot(tris);
  std::vector<float> mag_s(tris, 0.0f), mag_t(tris, 0.0f), uv_area(tris, 0.0f);
  for (const std::int32_t ti : good) {
    const std::size_t t = static_cast<std::size_t>(ti);
    const std::int32_t a = tv[3 * t], b = tv[3 * t + 1], c = tv[3 * t + 2];
    const F3 v1 = m.position(a), v2 = m.position(b), v3 = m.position(c);
    const float t21x = m.u(b) - m.u(a), t21y = m.v(b) - m.v(a);
    const float t31x = m.u(c) - m.u(a), t31y = m.v(c) - m.v(a);
    const F3 d1 = v2 - v1, d2 = v3 - v1;
    const float area2 = t21x * t31y - t21y * t31x;
    F3 vos = t31y * d1 - t21y * d2;
    F3 vot = (-t31x) * d1 + t21x * d2;
    unsigned fl = flag[t] | kGroupWithAny;
    if (area2 > 0.0f) fl |= kOrientPreserving;
    uv_area[t] = std::fabs(area2) * 0.5f;
    if (not_zero(area2)) {
      const float abs_area = std::fabs(area2);
      const float len_s = length(vos), len_t = length(vot);
      const float s = (fl & kOrientPreserving) ? 1.0f : -1.0f;
      if (not_zero(len_s)) vos = (s / len_s) * vos;
      if (not_zero(len_t)) vot = (s / len_t) * vot;
      mag_s[t] = len_s / abs_area;
      mag_t[t] = len_t / abs_area;
      if (not_zero(mag_s[t]) && not_zero(mag_t[t])) fl &= ~kGroupWithAny;
    }
    os[t] = vos;
    ot[t] = vot;
    flag[t] = fl;
  }
  // The two proper triangles of a quad get one orientation.
  for (std::size_t k = 0; k + 1 < good.size(); ++k) {
    const std::int32_t ta = good[k], tb = good[k + 1];
    if (tface[static_cast<std::size_t>(ta)] != tface[static_cast<std::size_t>(tb)]) continue;
    const unsigned fa = flag[static_cast<std::size_t>(ta)], fb = flag[static_cast<std::size_t>(tb)];
    if ((fa & kOrientPreserving) != (fb & kOrientPreserving)) {
      const bool first_wins =
          (fb & kGroupWithAny) != 0 || uv_area[static_cast<std::size_t>(ta)] >= uv_area[static_cast<std::size_t>(tb)];
      const std::int32_t win = first_wins ? ta : tb, lose = first_wins ? tb : ta;
      unsigned& fl = flag[static_cast<std::size_t>(lose)];
      fl = (fl & ~kOrientPreserving) | (flag[static_cast<std::size_t>(win)] & kOrientPreserving);
    }
    ++k;
  }

  // --- Neighbours across edges: edge i of triangle t runs from corner i to corner i + 1 (welded);
  // it pairs with the first unpaired edge running the other way, in triangle order.
  std::vector<std::int32_t> neighbor(3 * tris, -1);
  {
    const std::size_t n_edges = 3 * good.size();
    const std::size_t size = table_size(n_edges), mask = size - 1;
    std::vector<std::int32_t> table(size, -1);
    auto key = [&](std::int32_t e) {
      const std::size_t t = static_cast<std::size_t>(e) / 3, i = static_cast<std::size_t>(e) % 3;
      return (std::uint64_t(std::uint32_t(tv[3 * t + i])) << 32) | std::uint32_t(tv[3 * t + (i + 1) % 3]);
    };
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) {
        const std::int32_t e = 3 * t + i;
        std::size_t s = mix(key(e)) & mask;
        while (table[s] >= 0) s = (s + 1) & mask;
        table[s] = e;
      }
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) {
        const std::int32_t e = 3 * t + i;
        if (neighbor[static_cast<std::size_t>(e)] >= 0) continue;
        const std::uint64_t k = key(e), want = (k << 32) | (k >> 32);
        for (std::size_t s = mix(want) & mask; table[s] >= 0; s = (s + 1) & mask) {
          const std::int32_t o = table[s];
          if (neighbor[static_cast<std::size_t>(o)] < 0 && key(o) == want) {
            neighbor[static_cast<std::size_t>(e)] = o / 3;
            neighbor[static_cast<std::size_t>(o)] = t;
            break;
          }
        }
      }
  }

  // --- Groups: triangles around a vertex joined across shared edges, of one orientation.
  std::vector<std::int32_t> group(3 * tris, -1);
  std::vector<std::int32_t> g_vert, g_start, g_faces;
  std::vector<unsigned char> g_orient;
  g_faces.reserve(3 * good.size());
  {
    std::vector<std::int32_t> stack;
    auto corner_of = [&](std::int32_t t, std::int32_t vert) {
      const std::size_t b = 3 * static_cast<std::size_t>(t);
      return tv[b] == vert ? 0 : (tv[b + 1] == vert ? 1 : 2);
    };
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) {
        const std::size_t ci = 3 * static_cast<std::size_t>(t) + static_cast<std::size_t>(i);
        if ((flag[static_cast<std::size_t>(t)] & kGroupWithAny) != 0 || group[ci] >= 0) continue;
        const auto g = static_cast<std::int32_t>(g_vert.size());
        const std::int32_t vert = tv[ci];
        const bool orient = (flag[static_cast<std::size_t>(t)] & kOrientPreserving) != 0;
        g_vert.push_back(vert);
        g_orient.push_back(orient);
        g_start.push_back(static_cast<std::int32_t>(g_faces.size()));
        group[ci] = g;
        g_faces.push_back(t);
        stack.clear();
        const std::int32_t left = neighbor[ci], right = neighbor[3 * static_cast<std::size_t>(t) + (i > 0 ? i - 1 : 2)];
        if (right >= 0) stack.push_back(right);
        if (left >= 0) stack.push_back(left);
        while (!stack.empty()) {
          const std::int32_t u = stack.back();
          stack.pop_back();
          const int j = corner_of(u, vert);
          const std::size_t cj = 3 * static_cast<std::size_t>(u) + static_cast<std::size_t>(j);
          if (group[cj] >= 0) continue;  // in this group already, or in another
          unsigned& fu = flag[static_cast<std::size_t>(u)];
          const std::size_t bu = 3 * static_cast<std::size_t>(u);
          if ((fu & kGroupWithAny) != 0 && group[bu] < 0 && group[bu + 1] < 0 && group[bu + 2] < 0)
            fu = (fu & ~kOrientPreserving) | (orient ? kOrientPreserving : 0u);
          if (((fu & kOrientPreserving) != 0) != orient) continue;
          group[cj] = g;
          g_faces.push_back(u);
          const std::int32_t l2 = neighbor[cj], r2 = neighbor[bu + static_cast<std::size_t>(j > 0 ? j - 1 : 2)];
          if (r2 >= 0) stack.push_back(r2);
          if (l2 >= 0) stack.push_back(l2);
        }
      }
    g_start.push_back(static_cast<std::int32_t>(g_faces.size()));
  }

  // --- Tangent spaces per group (and per subgroup where directions are exactly opposite).
  std::vector<TSpace> ts(corners);
  {
    const float thres_cos = -1.0f;  // cos(180 degrees)
    std::vector<F3> g_os, g_ot;
    std::vector<std::int32_t> members, sub_members, sub_start;
    std::vector<TSpace> sub_ts;
    const std::size_t n_groups = g_vert.size();
    for (std::size_t g = 0; g < n_groups; ++g) {
      const std::int32_t vert = g_vert[g];
      const F3 n = m.normal(vert);
      const std::size_t b = static_cast<std::size_t>(g_start[g]), e = static_cast<std::size_t>(g_start[g + 1]);
      const std::size_t count = e - b;
      g_os.resize(count);
      g_ot.resize(count);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t t = static_cast<std::size_t>(g_faces[b + k]);
        g_os[k] = in_plane(os[t], n);
        g_ot[k] = in_plane(ot[t], n);
      }
      sub_members.clear();
      sub_start.assign(1, 0);
      sub_ts.clear();
      for (std::size_t k = 0; k < count; ++k) {
        const std::int32_t f = g_faces[b + k];
        members.clear();
        for (std::size_t j = 0; j < count; ++j) {
          const std::int32_t t = g_faces[b + j];
          const bool any = ((flag[static_cast<std::size_t>(f)] | flag[static_cast<std::size_t>(t)]) & kGroupWithAny) != 0;
          const bool same_face = tface[static_cast<std::size_t>(f)] == tface[static_cast<std::size_t>(t)];
          if (any || same_face || (dot(g_os[k], g_os[j]) > thres_cos && dot(g_ot[k], g_ot[j]) > thres_cos))
            members.push_back(static_cast<std::int32_t>(j));
        }
        std::sort(members.begin(), members.end(),
                  [&](std::int32_t x, std::int32_t y) { return g_faces[b + x] < g_faces[b + y]; });
        std::size_t found = sub_ts.size();
        for (std::size_t s = 0; s < sub_ts.size(); ++s) {
          const std::size_t sb = static_cast<std::size_t>(sub_start[s]), se = static_cast<std::size_t>(sub_start[s + 1]);
          if (se - sb == members.size() && std::equal(members.begin(), members.end(), sub_members.begin() + sb)) {
            found = s;
            break;
          }
        }
        if (found == sub_ts.size()) {
          // The angle-weighted sum over the subgroup's triangles with a UV direction.
          TSpace r;
          r.os = F3{};
          r.ot = F3{};
          r.mag_s = 0.0f;
          r.mag_t = 0.0f;
          float angle_sum = 0.0f;
          for (const std::int32_t j : members) {
            const std::size_t t = static_cast<std::size_t>(g_faces[b + j]);
            if ((flag[t] & kGroupWithAny) != 0) continue;
            const int i = tv[3 * t] == vert ? 0 : (tv[3 * t + 1] == vert ? 1 : 2);
            const F3 p0 = m.position(tv[3 * t + (i > 0 ? i - 1 : 2)]);
            const F3 p1 = m.position(tv[3 * t + i]);
            const F3 p2 = m.position(tv[3 * t + (i < 2 ? i + 1 : 0)]);
            const F3 e1 = in_plane(p0 - p1, n), e2 = in_plane(p2 - p1, n);
            const float c = std::clamp(dot(e1, e2), -1.0f, 1.0f);
            const float angle = std::acos(c);
            r.os = r.os + angle * g_os[static_cast<std::size_t>(j)];
            r.ot = r.ot + angle * g_ot[static_cast<std::size_t>(j)];
            r.mag_s += angle * mag_s[t];
            r.mag_t += angle * mag_t[t];
            angle_sum += angle;
          }
          if (not_zero(length(r.os))) r.os = normalized(r.os);
          if (not_zero(length(r.ot))) r.ot = normalized(r.ot);
          if (angle_sum > 0.0f) {
            r.mag_s /= angle_sum;
            r.mag_t /= angle_sum;
          }
          sub_ts.push_back(r);
          sub_members.insert(sub_members.end(), members.begin(), members.end());
          sub_start.push_back(static_cast<std::int32_t>(sub_members.size()));
        }
        const std::size_t tf = static_cast<std::size_t>(f);
        const int i = group[3 * tf] == static_cast<std::int32_t>(g) ? 0 : (group[3 * tf + 1] == static_cast<std::int32_t>(g) ? 1 : 2);
        TSpace& out = ts[static_cast<std::size_t>(tc[3 * tf + static_cast<std::size_t>(i)])];
        if (out.counter == 1) {
          out = average(out, sub_ts[found]);
          out.counter = 2;
        } else {
          out = sub_ts[found];
          out.counter = 1;
        }
        out.orient = g_orient[g] != 0;
      }
    }
  }

  // --- Degenerate triangles take the tangent space of their vertex's first proper corner.
  {
    std::vector<std::int32_t> first_good(corners, -1);
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) {
        const std::size_t k = 3 * static_cast<std::size_t>(t) + static_cast<std::size_t>(i);
        std::int32_t& fg = first_good[static_cast<std::size_t>(tv[k])];
        if (fg < 0) fg = tc[k];
      }
    for (std::size_t t = 0; t < tris; ++t) {
      if ((flag[t] & kDegenerate) == 0 || (flag[t] & kQuadOneDegenerate) != 0) continue;
      for (int i = 0; i < 3; ++i) {
        const std::int32_t src = first_good[static_cast<std::size_t>(tv[3 * t + static_cast<std::size_t>(i)])];
        if (src >= 0) ts[static_cast<std::size_t>(tc[3 * t + static_cast<std::size_t>(i)])] = ts[static_cast<std::size_t>(src)];
      }
    }
    // The corner a quad's one proper triangle misses: that of its corner at the same position.
    for (const std::int32_t ti : good) {
      const std::size_t t = static_cast<std::size_t>(ti);
      if ((flag[t] & kQuadOneDegenerate) == 0) continue;
      const std::int32_t c0 = first[static_cast<std::size_t>(tface[t])];
      unsigned present = 0;
      for (int i = 0; i < 3; ++i) present |= 1u << (tc[3 * t + static_cast<std::size_t>(i)] - c0);
      const std::int32_t missing = (present & 2u) == 0 ? 1 : ((present & 4u) == 0 ? 2 : ((present & 8u) == 0 ? 3 : 0));
      const F3 dst = m.position(c0 + missing);
      for (int i = 0; i < 3; ++i) {
        const std::int32_t src = tc[3 * t + static_cast<std::size_t>(i)];
        if (same(m.position(src), dst)) {
          ts[static_cast<std::size_t>(c0 + missing)] = ts[static_cast<std::size_t>(src)];
          break;
        }
      }
    }
  }

  for (std::size_t c = 0; c < corners; ++c) {
    tangents[3 * c] = ts[c].os.x;
    tangents[3 * c + 1] = ts[c].os.y;
    tangents[3 * c + 2] = ts[c].os.z;
    signs[c] = ts[c].orient ? 1.0f : -1.0f;
  }
  return Status();
}

}  // namespace rotkit::geometry
