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

#include "rotkit/parallel.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// The corner-angle weight: acos by a cubic polynomial in |x| times sqrt(1 - |x|) (absolute
// error below 5e-5 rad), reflected for x < 0. Blender's MikkTSpace weights with an approximation
// of this form, and these coefficients reproduce its tangents to float rounding (about 1e-7 rad on
// the meshes of tests/blender/test_mikktspace.py, against 1e-3 rad on nearly flat UV quads with
// std::acos); the weights are a smoothing choice, so nothing is lost by it.
constexpr float kAcos0 = 1.5707963267f, kAcos1 = -0.213300989f, kAcos2 = 0.077980478f, kAcos3 = -0.02164095f;
constexpr float kPi = 3.14159265358979f;
inline float weight_acos(float x) {
  const float f = std::fabs(x);
  const float a = std::sqrt(1.0f - f) * (kAcos0 + f * (kAcos1 + f * (kAcos2 + f * kAcos3)));
  return x < 0.0f ? kPi - a : a;
}

// The three corners' tangent `os` in the plane of each corner's normal n[i], and the corners'
// angles (weight_acos of the edges to the previous and next corner, both in that plane): the
// terms of the group sums. The three corners in SSE lanes where there is SSE2 (the same IEEE
// operations in the same order as the scalar code, so the same results), else one by one.
void corner_terms(const F3 p[3], const F3 n[3], F3 os, F3* out_os, float* out_angle) {
#if defined(__SSE2__)
  const __m128 nx = _mm_setr_ps(n[0].x, n[1].x, n[2].x, n[0].x), ny = _mm_setr_ps(n[0].y, n[1].y, n[2].y, n[0].y),
               nz = _mm_setr_ps(n[0].z, n[1].z, n[2].z, n[0].z);
  const __m128 sign = _mm_set1_ps(-0.0f), tiny = _mm_set1_ps(FLT_MIN);
  // a minus its part along n, normalized unless zero (in_plane).
  auto plane = [&](__m128 ax, __m128 ay, __m128 az, __m128* rx, __m128* ry, __m128* rz) {
    const __m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, ax), _mm_mul_ps(ny, ay)), _mm_mul_ps(nz, az));
    const __m128 px = _mm_sub_ps(ax, _mm_mul_ps(d, nx)), py = _mm_sub_ps(ay, _mm_mul_ps(d, ny)),
                 pz = _mm_sub_ps(az, _mm_mul_ps(d, nz));
    const __m128 nonzero = _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(_mm_andnot_ps(sign, px), tiny),
                                               _mm_cmpgt_ps(_mm_andnot_ps(sign, py), tiny)),
                                     _mm_cmpgt_ps(_mm_andnot_ps(sign, pz), tiny));
    const __m128 len =
        _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(px, px), _mm_mul_ps(py, py)), _mm_mul_ps(pz, pz)));
    const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), len);
    *rx = _mm_or_ps(_mm_and_ps(nonzero, _mm_mul_ps(inv, px)), _mm_andnot_ps(nonzero, px));
    *ry = _mm_or_ps(_mm_and_ps(nonzero, _mm_mul_ps(inv, py)), _mm_andnot_ps(nonzero, py));
    *rz = _mm_or_ps(_mm_and_ps(nonzero, _mm_mul_ps(inv, pz)), _mm_andnot_ps(nonzero, pz));
  };
  auto lanes = [](float a, float b, float c) { return _mm_setr_ps(a, b, c, a); };
  __m128 ox, oy, oz;
  plane(_mm_set1_ps(os.x), _mm_set1_ps(os.y), _mm_set1_ps(os.z), &ox, &oy, &oz);
  const __m128 cx = lanes(p[0].x, p[1].x, p[2].x), cy = lanes(p[0].y, p[1].y, p[2].y),
               cz = lanes(p[0].z, p[1].z, p[2].z);
  __m128 ax, ay, az, bx, by, bz;
  plane(_mm_sub_ps(lanes(p[2].x, p[0].x, p[1].x), cx), _mm_sub_ps(lanes(p[2].y, p[0].y, p[1].y), cy),
        _mm_sub_ps(lanes(p[2].z, p[0].z, p[1].z), cz), &ax, &ay, &az);
  plane(_mm_sub_ps(lanes(p[1].x, p[2].x, p[0].x), cx), _mm_sub_ps(lanes(p[1].y, p[2].y, p[0].y), cy),
        _mm_sub_ps(lanes(p[1].z, p[2].z, p[0].z), cz), &bx, &by, &bz);
  const __m128 cosine = _mm_min_ps(
      _mm_max_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx), _mm_mul_ps(ay, by)), _mm_mul_ps(az, bz)),
                 _mm_set1_ps(-1.0f)),
      _mm_set1_ps(1.0f));
  const __m128 f = _mm_andnot_ps(sign, cosine);
  const __m128 poly = _mm_add_ps(
      _mm_set1_ps(kAcos0),
      _mm_mul_ps(f, _mm_add_ps(_mm_set1_ps(kAcos1),
                               _mm_mul_ps(f, _mm_add_ps(_mm_set1_ps(kAcos2), _mm_mul_ps(f, _mm_set1_ps(kAcos3)))))));
  const __m128 half = _mm_mul_ps(_mm_sqrt_ps(_mm_sub_ps(_mm_set1_ps(1.0f), f)), poly);
  const __m128 negative = _mm_cmplt_ps(cosine, _mm_setzero_ps());
  const __m128 angle = _mm_or_ps(_mm_and_ps(negative, _mm_sub_ps(_mm_set1_ps(kPi), half)), _mm_andnot_ps(negative, half));
  alignas(16) float x[4], y[4], z[4], w[4];
  _mm_store_ps(x, ox);
  _mm_store_ps(y, oy);
  _mm_store_ps(z, oz);
  _mm_store_ps(w, angle);
  for (int i = 0; i < 3; ++i) {
    out_os[i] = F3{x[i], y[i], z[i]};
    out_angle[i] = w[i];
  }
#else
  for (int i = 0; i < 3; ++i) {
    out_os[i] = in_plane(os, n[i]);
    const F3 e1 = in_plane(p[i > 0 ? i - 1 : 2] - p[i], n[i]), e2 = in_plane(p[i < 2 ? i + 1 : 0] - p[i], n[i]);
    out_angle[i] = weight_acos(std::clamp(dot(e1, e2), -1.0f, 1.0f));
  }
#endif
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
  int counter = 0;
  bool orient = false;  // a corner nothing reaches: sign -1, as Blender gives it
};

// Triangles (or groups) from which the per-triangle loops take a second thread.
constexpr std::size_t kParallelTriangles = 1 << 13;

// The buffers of one call, kept per calling thread between calls: a mesh's arrays are several MB
// for 10^5 corners (about 120 bytes a corner), and memory fresh from the system costs a page fault
// per 4 KiB (about as much as the tangents themselves); a repeated build on the same thread reuses
// them. Kept only up to kKeepCorners corners (about 30 MB): a larger mesh's are freed after the call.
constexpr std::size_t kKeepCorners = std::size_t(1) << 18;
struct Workspace {
  std::vector<std::int32_t> weld, vrep, table, start, by_vertex, fill, tc, tv, tface, first, good, neighbor, edge,
      end, group, g_vert, g_start, g_faces, stack, first_good;
  std::vector<unsigned> flag;
  std::vector<unsigned char> g_orient;
  std::vector<F3> os, corner_os, tri_os;
  std::vector<float> uv_area, corner_angle;
  std::vector<TSpace> ts;
};

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

// v with n elements, values unspecified (each is written before it is read).
template <class T>
std::vector<T>& sized(std::vector<T>& v, std::size_t n) {
  v.resize(n);
  return v;
}

// v with n copies of x.
template <class T>
std::vector<T>& filled(std::vector<T>& v, std::size_t n, T x) {
  v.assign(n, x);
  return v;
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
  // Vertices first (a hash of the positions: vertices at one position are one), then the corners
  // of each such vertex (a counting sort) compared with each other.
  Workspace& w = workspace();
  auto& weld = sized(w.weld, corners);
  {
    auto& vrep = sized(w.vrep, nv);
    {
      const std::size_t size = table_size(nv), mask = size - 1;
      auto& table = filled(w.table, size, -1);
      for (std::size_t v = 0; v < nv; ++v) {
        const float* p = positions + 3 * v;
        const std::uint64_t h = mix(mix((std::uint64_t(bits(p[0])) << 32) ^ bits(p[1])) ^ bits(p[2]));
        for (std::size_t s = h & mask;; s = (s + 1) & mask) {
          const std::int32_t e = table[s];
          if (e < 0) {
            table[s] = static_cast<std::int32_t>(v);
            vrep[v] = static_cast<std::int32_t>(v);
            break;
          }
          const float* q = positions + 3 * static_cast<std::size_t>(e);
          if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) {
            vrep[v] = e;
            break;
          }
        }
      }
    }
    auto& start = filled(w.start, nv + 1, 0);
    auto& by_vertex = sized(w.by_vertex, corners);
    for (std::size_t c = 0; c < corners; ++c) ++start[static_cast<std::size_t>(vrep[static_cast<std::size_t>(corner_verts[c])]) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    {
      auto& fill = w.fill;
      fill.assign(start.begin(), start.end() - 1);
      for (std::size_t c = 0; c < corners; ++c)
        by_vertex[static_cast<std::size_t>(fill[static_cast<std::size_t>(vrep[static_cast<std::size_t>(corner_verts[c])])]++)] =
            static_cast<std::int32_t>(c);
    }
    for (std::size_t v = 0; v < nv; ++v) {
      const std::size_t lo = static_cast<std::size_t>(start[v]), hi = static_cast<std::size_t>(start[v + 1]);
      for (std::size_t k = lo; k < hi; ++k) {  // corners in order: the first of equals is the representative
        const std::int32_t c = by_vertex[k];
        const float* n = normals + 3 * static_cast<std::size_t>(c);
        const float* t = uvs + 2 * static_cast<std::size_t>(c);
        std::int32_t rep = c;
        for (std::size_t j = lo; j < k; ++j) {
          const std::int32_t o = by_vertex[j];
          if (weld[static_cast<std::size_t>(o)] != o) continue;
          const float* n2 = normals + 3 * static_cast<std::size_t>(o);
          const float* t2 = uvs + 2 * static_cast<std::size_t>(o);
          if (n[0] == n2[0] && n[1] == n2[1] && n[2] == n2[2] && t[0] == t2[0] && t[1] == t2[1]) {
            rep = o;
            break;
          }
        }
        weld[static_cast<std::size_t>(c)] = rep;
      }
    }
  }

  // --- Triangles: corners (tc), welded corners (tv), face, flags.
  auto& tc = sized(w.tc, 3 * tris);
  auto& tv = sized(w.tv, 3 * tris);
  auto& tface = sized(w.tface, tris);
  auto& first = sized(w.first, faces);
  auto& flag = filled(w.flag, tris, 0u);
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
  auto& good = w.good;
  good.clear();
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

  // --- First-order tangent space of each proper triangle: the direction vOs only (the bitangent
  // vOt and the magnitudes decide nothing in the tangents and signs but whether a triangle has a
  // UV direction, so they are not kept).
  auto& os = sized(w.os, tris);
  auto& corner_os = sized(w.corner_os, 3 * tris);
  auto& uv_area = filled(w.uv_area, tris, 0.0f);
  auto& corner_angle = filled(w.corner_angle, 3 * tris, 0.0f);
  split_in_two(good.size(), kParallelTriangles, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      const std::size_t t = static_cast<std::size_t>(good[k]);
      const std::int32_t a = tv[3 * t], b = tv[3 * t + 1], c = tv[3 * t + 2];
      const F3 v1 = m.position(a), v2 = m.position(b), v3 = m.position(c);
      const float t21x = m.u(b) - m.u(a), t21y = m.v(b) - m.v(a);
      const float t31x = m.u(c) - m.u(a), t31y = m.v(c) - m.v(a);
      const F3 d1 = v2 - v1, d2 = v3 - v1;
      const float area2 = t21x * t31y - t21y * t31x;
      F3 vos = t31y * d1 - t21y * d2;
      const F3 vot = (-t31x) * d1 + t21x * d2;
      unsigned fl = flag[t] | kGroupWithAny;
      if (area2 > 0.0f) fl |= kOrientPreserving;
      uv_area[t] = std::fabs(area2) * 0.5f;
      if (not_zero(area2)) {
        const float abs_area = std::fabs(area2);
        const float len_s = length(vos), len_t = length(vot);
        const float s = (fl & kOrientPreserving) ? 1.0f : -1.0f;
        if (not_zero(len_s)) vos = (s / len_s) * vos;
        if (not_zero(len_s / abs_area) && not_zero(len_t / abs_area)) fl &= ~kGroupWithAny;
      }
      os[t] = vos;
      flag[t] = fl;
      // Per corner: the tangent in the plane of the corner's normal, and the corner's angle
      // there (the weights of the group sums below).
      const F3 p[3] = {v1, v2, v3};
      const F3 n[3] = {m.normal(a), m.normal(b), m.normal(c)};
      corner_terms(p, n, vos, &corner_os[3 * t], &corner_angle[3 * t]);
    }
  });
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
  // it pairs with the first unpaired edge running the other way, in triangle order. The edges are
  // listed per starting (welded) corner, in triangle order: a counting sort, no hashing.
  auto& neighbor = filled(w.neighbor, 3 * tris, -1);
  {
    auto& start = filled(w.start, corners + 1, 0);
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) ++start[static_cast<std::size_t>(tv[3 * static_cast<std::size_t>(t) + i]) + 1];
    for (std::size_t c = 0; c < corners; ++c) start[c + 1] += start[c];
    auto& fill = w.fill;
    fill.assign(start.begin(), start.end() - 1);
    auto& edge = sized(w.edge, 3 * good.size());
    auto& end = sized(w.end, 3 * good.size());
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) {
        const std::size_t b = 3 * static_cast<std::size_t>(t);
        const std::size_t s = static_cast<std::size_t>(fill[static_cast<std::size_t>(tv[b + i])]++);
        edge[s] = 3 * t + i;
        end[s] = tv[b + (i + 1) % 3];
      }
    for (const std::int32_t t : good)
      for (int i = 0; i < 3; ++i) {
        const std::size_t b = 3 * static_cast<std::size_t>(t), e = b + static_cast<std::size_t>(i);
        if (neighbor[e] >= 0) continue;
        const std::int32_t from = tv[e], to = tv[b + (i + 1) % 3];
        const std::size_t s1 = static_cast<std::size_t>(start[static_cast<std::size_t>(to) + 1]);
        for (std::size_t s = static_cast<std::size_t>(start[static_cast<std::size_t>(to)]); s < s1; ++s) {
          const std::size_t o = static_cast<std::size_t>(edge[s]);
          if (end[s] == from && neighbor[o] < 0) {
            neighbor[e] = static_cast<std::int32_t>(o / 3);
            neighbor[o] = t;
            break;
          }
        }
      }
  }

  // --- Groups: triangles around a vertex joined across shared edges, of one orientation.
  auto& group = filled(w.group, 3 * tris, -1);
  auto& g_vert = w.g_vert;
  auto& g_start = w.g_start;
  auto& g_faces = w.g_faces;
  auto& g_orient = w.g_orient;
  g_vert.clear();
  g_start.clear();
  g_faces.clear();
  g_orient.clear();
  g_faces.reserve(3 * good.size());
  {
    auto& stack = w.stack;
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

  // --- Tangent spaces per group (and per subgroup where directions are exactly opposite), into
  // tri_os per triangle corner (the groups on two threads), then per face corner in group order.
  auto& tri_os = sized(w.tri_os, 3 * tris);
  const std::size_t n_groups = g_vert.size();
  const float thres_cos = -1.0f;  // cos(180 degrees)
  split_in_two(n_groups, kParallelTriangles / 2, [&](std::size_t g_lo, std::size_t g_hi) {
    std::vector<F3> g_os;
    std::vector<std::int32_t> g_t, order, members, sub_members, sub_start;
    std::vector<F3> sub_os;
    // The angle-weighted tangent of the group's faces idx[0..n) (indices into g_t) at vertex
    // `vert`, over those with a UV direction.
    auto eval = [&](const std::int32_t* idx, std::size_t n_idx, std::int32_t vert) {
      F3 r{};
      for (std::size_t q = 0; q < n_idx; ++q) {
        const std::size_t t = static_cast<std::size_t>(g_t[static_cast<std::size_t>(idx[q])]);
        if ((flag[t] & kGroupWithAny) != 0) continue;
        const std::size_t i = tv[3 * t] == vert ? 0 : (tv[3 * t + 1] == vert ? 1 : 2);
        r = r + corner_angle[3 * t + i] * corner_os[3 * t + i];
      }
      return not_zero(length(r)) ? normalized(r) : r;
    };
    // Faces j and k of the group are in one subgroup (with the 180 degree threshold: unless
    // their directions are exactly opposite).
    auto joined = [&](std::size_t k, std::size_t j) {
      const std::size_t a = static_cast<std::size_t>(g_t[k]), b = static_cast<std::size_t>(g_t[j]);
      return ((flag[a] | flag[b]) & kGroupWithAny) != 0 || tface[a] == tface[b] || dot(g_os[k], g_os[j]) > thres_cos;
    };
    // Indices into g_t sorted by triangle (an insertion sort: groups are small).
    auto sort_by_triangle = [&](std::vector<std::int32_t>& idx) {
      for (std::size_t a = 1; a < idx.size(); ++a) {
        const std::int32_t x = idx[a];
        std::size_t b = a;
        for (; b > 0 && g_t[static_cast<std::size_t>(idx[b - 1])] > g_t[static_cast<std::size_t>(x)]; --b)
          idx[b] = idx[b - 1];
        idx[b] = x;
      }
    };
    auto put = [&](std::size_t k, std::int32_t vert, F3 value) {
      const std::size_t t = static_cast<std::size_t>(g_t[k]);
      const std::size_t i = tv[3 * t] == vert ? 0 : (tv[3 * t + 1] == vert ? 1 : 2);
      tri_os[3 * t + i] = value;
    };
    for (std::size_t g = g_lo; g < g_hi; ++g) {
      const std::int32_t vert = g_vert[g];
      const std::size_t b = static_cast<std::size_t>(g_start[g]), e = static_cast<std::size_t>(g_start[g + 1]);
      const std::size_t count = e - b;
      g_t.assign(g_faces.begin() + static_cast<std::ptrdiff_t>(b), g_faces.begin() + static_cast<std::ptrdiff_t>(e));
      g_os.resize(count);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t t = static_cast<std::size_t>(g_t[k]);
        g_os[k] = corner_os[3 * t + (tv[3 * t] == vert ? 0 : (tv[3 * t + 1] == vert ? 1 : 2))];
      }
      bool all = true;
      for (std::size_t k = 0; k < count && all; ++k)
        for (std::size_t j = k + 1; j < count; ++j)
          if (!joined(k, j)) {
            all = false;
            break;
          }
      if (all) {  // one subgroup: every face's members are the whole group
        order.resize(count);
        for (std::size_t k = 0; k < count; ++k) order[k] = static_cast<std::int32_t>(k);
        sort_by_triangle(order);
        const F3 r = eval(order.data(), count, vert);
        for (std::size_t k = 0; k < count; ++k) put(k, vert, r);
        continue;
      }
      sub_members.clear();
      sub_start.assign(1, 0);
      sub_os.clear();
      for (std::size_t k = 0; k < count; ++k) {
        members.clear();
        for (std::size_t j = 0; j < count; ++j)
          if (j == k || joined(k, j)) members.push_back(static_cast<std::int32_t>(j));
        sort_by_triangle(members);
        std::size_t found = sub_os.size();
        for (std::size_t s = 0; s < sub_os.size(); ++s) {
          const std::size_t sb = static_cast<std::size_t>(sub_start[s]), se = static_cast<std::size_t>(sub_start[s + 1]);
          if (se - sb == members.size() &&
              std::equal(members.begin(), members.end(), sub_members.begin() + static_cast<std::ptrdiff_t>(sb))) {
            found = s;
            break;
          }
        }
        if (found == sub_os.size()) {
          sub_os.push_back(eval(members.data(), members.size(), vert));
          sub_members.insert(sub_members.end(), members.begin(), members.end());
          sub_start.push_back(static_cast<std::int32_t>(sub_members.size()));
        }
        put(k, vert, sub_os[found]);
      }
    }
  });
  // Per face corner: a quad's corner on both of its triangles averages their two tangents.
  auto& ts = w.ts;
  ts.assign(corners, TSpace{});
  for (std::size_t g = 0; g < n_groups; ++g) {
    const std::int32_t vert = g_vert[g];
    for (std::int32_t k = g_start[g]; k < g_start[g + 1]; ++k) {
      const std::size_t t = static_cast<std::size_t>(g_faces[static_cast<std::size_t>(k)]);
      const std::size_t i = tv[3 * t] == vert ? 0 : (tv[3 * t + 1] == vert ? 1 : 2);
      TSpace& out = ts[static_cast<std::size_t>(tc[3 * t + i])];
      const F3 value = tri_os[3 * t + i];
      if (out.counter == 1) {
        if (!same(out.os, value)) {
          const F3 sum = out.os + value;
          out.os = not_zero(sum) ? normalized(sum) : sum;
        }
        out.counter = 2;
      } else {
        out.os = value;
        out.counter = 1;
      }
      out.orient = g_orient[g] != 0;
    }
  }

  // --- Degenerate triangles take the tangent space of their vertex's first proper corner.
  {
    auto& first_good = filled(w.first_good, corners, -1);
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
  if (corners > kKeepCorners) w = Workspace{};
  return Status();
}

}  // namespace rotkit::geometry
