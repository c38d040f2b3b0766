// MikkTSpace tangents: see rotkit/geometry/mikktspace.hpp for the steps. Single precision
// throughout (the algorithm's own arithmetic: which triangles are degenerate, which way a UV area
// turns and which corners weld are decided on the float values), flat arrays, no allocation per
// corner. The passes: weld (a position hash, then a chain of welded vertices per vertex), the
// triangles with their first-order terms (faces in chunks on two threads), the proper triangles'
// corners listed per welded vertex (a counting sort), the edge pairing and the groups per welded
// vertex (in chunks on two threads), the outputs written directly.
#include "rotkit/geometry/mikktspace.hpp"

#include "rotkit/checksum.hpp"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <thread>
#include <type_traits>
#include <vector>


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

// The position hash's finalizer: checksum64's (one 64-bit mixer for the core).
inline std::uint64_t mix(std::uint64_t h) { return checksum_detail::fmix(h); }

std::size_t table_size(std::size_t n) {
  std::size_t s = 16;
  while (s < 2 * n) s <<= 1;
  return s;
}

// Triangles from which the per-triangle and per-vertex loops take a second thread.
constexpr std::size_t kParallelTriangles = 1 << 13;

// The work [0, n) in kChunks chunks, taken by this thread and a helper thread as each gets to
// them: where the helper is not scheduled soon (a busy machine), this thread does them all and
// waits only for chunks the helper has begun (a helper that starts late finds none left and
// ends: it never touches f then). f(lo, hi) must be safe to run at once on different chunks.
constexpr std::size_t kChunks = 32;
struct ChunkJob {
  std::atomic<std::size_t> next{0};
  std::atomic<int> active{0};  // chunks the helper has claimed and not finished
  std::atomic<bool> failed{false};
  std::size_t n = 0, chunks = 0;
  void* f = nullptr;  // read only by the holder of a claimed chunk
  void (*call)(void*, std::size_t, std::size_t) = nullptr;
  void run(std::size_t c) { call(f, c * n / chunks, (c + 1) * n / chunks); }
};

// With `first`: first() as one more chunk (taken first), beside f's.
struct NoTask {
  void operator()() const {}
};
template <class F, class G = NoTask>
void in_chunks(std::size_t n, std::size_t min_items, F&& f, G&& first = G()) {
  if (n < min_items || n < kChunks) {
    first();
    f(std::size_t(0), n);
    return;
  }
  constexpr bool with_first = !std::is_same_v<std::decay_t<G>, NoTask>;
  struct Both {
    std::remove_reference_t<F>* f;
    std::remove_reference_t<G>* first;
    std::size_t n;
  } both{&f, &first, n};
  auto job = std::make_shared<ChunkJob>();
  job->n = with_first ? kChunks + 1 : kChunks;  // chunk c: items [c, c + 1) of n chunks
  job->chunks = job->n;
  job->f = &both;
  job->call = [](void* p, std::size_t c, std::size_t) {
    Both& b = *static_cast<Both*>(p);
    if (with_first && c == 0) return (*b.first)();
    const std::size_t k = with_first ? c - 1 : c;
    (*b.f)(k * b.n / kChunks, (k + 1) * b.n / kChunks);
  };
  try {
    std::thread([job] {
      for (;;) {
        job->active.fetch_add(1);
        const std::size_t c = job->next.fetch_add(1);
        if (c < job->chunks) {
          try {
            job->run(c);
          } catch (...) {
            job->failed = true;
          }
        }
        job->active.fetch_sub(1);
        if (c >= job->chunks) return;
      }
    }).detach();
  } catch (const std::system_error&) {  // no thread: all chunks here
  }
  auto wait_for_helper = [&] {
    while (job->active.load() != 0) std::this_thread::yield();
  };
  try {
    for (std::size_t c; (c = job->next.fetch_add(1)) < job->chunks;) job->run(c);
  } catch (...) {
    job->next = job->chunks;
    wait_for_helper();
    throw;
  }
  wait_for_helper();
  if (job->failed) throw std::bad_alloc();
}

// The buffers of one call, kept per calling thread between calls: a mesh's arrays are several MB
// for 10^5 corners (about 120 bytes a corner), and memory fresh from the system costs a page fault
// per 4 KiB (about as much as the tangents themselves); a repeated build on the same thread reuses
// them. Kept only up to kKeepCorners corners (about 30 MB): a larger mesh's are freed after the call.
constexpr std::size_t kKeepCorners = std::size_t(1) << 18;
struct Workspace {
  std::vector<std::int32_t> wid, vrep, table, head, wcorner, wnext, start, count0, tc, tv, tface, first,
      neighbor, edge, end, group, g_start, g_faces, stack;
  std::vector<unsigned char> hits, mark;
  std::vector<unsigned> flag;
  std::vector<unsigned char> g_orient;
  std::vector<F3> corner_os;
  std::vector<float> uv_area, corner_angle;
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
  // --- Checks of the faces, and the triangle count (the corners are checked while welded).
  Workspace& w = workspace();
  auto& first = sized(w.first, faces);  // each face's first corner
  std::size_t sum = 0, tris = 0;
  for (std::size_t f = 0; f < faces; ++f) {
    first[f] = static_cast<std::int32_t>(sum);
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
  const Mesh m{positions, corner_verts, normals, uvs};

  // --- Weld: each corner's welded vertex wid (0 .. W-1, numbered in the order of their first
  // corners), one per distinct position + normal + UV. Vertices first (a hash of the positions:
  // Blender vertices at one position are one), then each corner against the welded vertices
  // already at its vertex (a chain per vertex: a few, each a normal and a UV compared).
  // Corner c's vertex out of range, or its position, normal or UV not finite: the error naming it.
  auto corner_problem = [&](std::size_t c) -> Status {
    const std::int32_t v = corner_verts[c];
    if (v < 0 || static_cast<std::size_t>(v) >= nv)
      return Status(Code::out_of_range, "corner " + std::to_string(c) + " has vertex " + std::to_string(v) +
                                            " (the mesh has " + std::to_string(nv) + ")");
    const float* p = positions + 3 * static_cast<std::size_t>(v);
    const float* n = normals + 3 * c;
    const float* t = uvs + 2 * c;
    if (!(std::isfinite(p[0] + p[1] + p[2]) && std::isfinite(n[0] + n[1] + n[2]) && std::isfinite(t[0] + t[1])))
      return Status(Code::non_finite, "corner " + std::to_string(c) + " has a NaN or infinite position, normal or UV");
    return Status();
  };
  // Every corner's vertex in range first: the triangles are read (beside the weld) from corner_verts.
  {
    std::int32_t lo = 0, hi = 0;
    for (std::size_t c = 0; c < corners; ++c) {
      lo = std::min(lo, corner_verts[c]);
      hi = std::max(hi, corner_verts[c]);
    }
    if (lo < 0 || (corners > 0 && static_cast<std::size_t>(hi) >= nv))
      for (std::size_t c = 0; c < corners; ++c) {
        const Status st = corner_problem(c);
        if (!st.ok()) return st;
      }
  }
  auto& wid = sized(w.wid, corners);
  std::size_t n_welded = 0;
  auto weld = [&]() -> Status {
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
    auto& head = filled(w.head, nv, -1);
    auto& wcorner = sized(w.wcorner, corners);
    auto& wnext = sized(w.wnext, corners);
    for (std::size_t c = 0; c < corners; ++c) {
      const Status st = corner_problem(c);
      if (!st.ok()) return st;
      const std::int32_t v = corner_verts[c];
      const float* n = normals + 3 * c;
      const float* t = uvs + 2 * c;
      std::int32_t& h = head[static_cast<std::size_t>(vrep[static_cast<std::size_t>(v)])];
      std::int32_t k = h;
      for (; k >= 0; k = wnext[static_cast<std::size_t>(k)]) {
        const std::size_t o = static_cast<std::size_t>(wcorner[static_cast<std::size_t>(k)]);
        const float* n2 = normals + 3 * o;
        const float* t2 = uvs + 2 * o;
        if (n[0] == n2[0] && n[1] == n2[1] && n[2] == n2[2] && t[0] == t2[0] && t[1] == t2[1]) break;
      }
      if (k < 0) {
        k = static_cast<std::int32_t>(n_welded++);
        wcorner[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(c);
        wnext[static_cast<std::size_t>(k)] = h;
        h = k;
      }
      wid[c] = k;
    }
    return Status();
  };

  // --- Triangles, face by face: corners (tc), welded vertices (tw), face, flags (degenerate: two
  // corners at one position; a quad's triangle whose partner is degenerate), and for the proper
  // ones the first-order tangent space: the direction vOs only (the bitangent vOt and the
  // magnitudes decide nothing in the tangents and signs but whether a triangle has a UV
  // direction, so they are not kept), and per corner that direction in the plane of the corner's
  // normal with the corner's angle there (the terms of the group sums below). The two proper
  // triangles of a quad get one orientation.
  auto& tc = sized(w.tc, 3 * tris);
  auto& tw = sized(w.tv, 3 * tris);
  auto& tface = sized(w.tface, tris);
  auto& flag = sized(w.flag, tris);
  auto& uv_area = sized(w.uv_area, tris);
  auto& corner_os = sized(w.corner_os, 3 * tris);
  auto& corner_angle = sized(w.corner_angle, 3 * tris);
  std::atomic<bool> any_without_direction{false};
  // Faces [f_lo, f_hi) (from triangle first[f_lo] - 2 f_lo: a face of n corners has n - 2).
  auto triangles = [&](std::size_t f_lo, std::size_t f_hi) {
    // Triangle t's corners, face, and whether it is degenerate; its first-order terms if not.
    auto add = [&](std::size_t t, std::size_t f, std::size_t a, std::size_t b, std::size_t c) {
      tc[3 * t] = static_cast<std::int32_t>(a);
      tc[3 * t + 1] = static_cast<std::int32_t>(b);
      tc[3 * t + 2] = static_cast<std::int32_t>(c);
      tface[t] = static_cast<std::int32_t>(f);
      const F3 p0 = m.position(static_cast<std::int32_t>(a)), p1 = m.position(static_cast<std::int32_t>(b)),
               p2 = m.position(static_cast<std::int32_t>(c));
      flag[t] = (same(p0, p1) || same(p0, p2) || same(p1, p2)) ? kDegenerate : 0u;
      uv_area[t] = 0.0f;
    };
    auto first_order = [&](std::size_t t) {
      const std::int32_t a = tc[3 * t], b = tc[3 * t + 1], c = tc[3 * t + 2];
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
      if ((fl & kGroupWithAny) != 0) any_without_direction.store(true, std::memory_order_relaxed);
      flag[t] = fl;
      const F3 p[3] = {v1, v2, v3};
      const F3 n[3] = {m.normal(a), m.normal(b), m.normal(c)};
      corner_terms(p, n, vos, &corner_os[3 * t], &corner_angle[3 * t]);
    };
    std::size_t c0 = f_lo < faces ? static_cast<std::size_t>(first[f_lo]) : 0, t = c0 - 2 * f_lo;
    for (std::size_t f = f_lo; f < f_hi; ++f) {
      if (face_sizes[f] == 3) {
        add(t, f, c0, c0 + 1, c0 + 2);
        if ((flag[t] & kDegenerate) == 0) first_order(t);
        ++t;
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
          add(t, f, c0, c0 + 1, c0 + 2);
          add(t + 1, f, c0, c0 + 2, c0 + 3);
        } else {
          add(t, f, c0, c0 + 1, c0 + 3);
          add(t + 1, f, c0 + 1, c0 + 2, c0 + 3);
        }
        if (((flag[t] ^ flag[t + 1]) & kDegenerate) != 0) {
          flag[t] |= kQuadOneDegenerate;
          flag[t + 1] |= kQuadOneDegenerate;
        }
        const bool g0 = (flag[t] & kDegenerate) == 0, g1 = (flag[t + 1] & kDegenerate) == 0;
        if (g0) first_order(t);
        if (g1) first_order(t + 1);
        if (g0 && g1) {
          const unsigned fa = flag[t], fb = flag[t + 1];
          if ((fa & kOrientPreserving) != (fb & kOrientPreserving)) {
            const bool first_wins = (fb & kGroupWithAny) != 0 || uv_area[t] >= uv_area[t + 1];
            const std::size_t win = first_wins ? t : t + 1, lose = first_wins ? t + 1 : t;
            flag[lose] = (flag[lose] & ~kOrientPreserving) | (flag[win] & kOrientPreserving);
          }
        }
        t += 2;
      }
      c0 += static_cast<std::size_t>(face_sizes[f]);
    }
  };
  // The weld beside the triangles (which read no welded vertex).
  Status weld_status;
  in_chunks(faces, kParallelTriangles / 2, triangles, [&] { weld_status = weld(); });
  if (!weld_status.ok()) return weld_status;
  const std::size_t W = n_welded;
  auto proper = [&](std::size_t t) { return (flag[t] & kDegenerate) == 0; };

  // --- The proper triangles' corners (slots 3 t + i) listed per welded vertex, in triangle
  // order (a counting sort), with the welded vertex each slot's edge (corner i to i + 1) runs to.
  auto& start = filled(w.start, W + 1, 0);
  std::size_t n_good = 0;
  for (std::size_t t = 0; t < tris; ++t) {
    const std::size_t b = 3 * t;
    for (std::size_t i = 0; i < 3; ++i) tw[b + i] = wid[static_cast<std::size_t>(tc[b + i])];
    if (!proper(t)) continue;
    ++n_good;
    for (std::size_t i = 0; i < 3; ++i) ++start[static_cast<std::size_t>(tw[b + i]) + 1];
  }
  for (std::size_t v = 0; v < W; ++v) start[v + 1] += start[v];
  auto& slots = sized(w.edge, 3 * n_good);
  auto& end = sized(w.end, 3 * n_good);
  {
    auto& cursor = w.count0;
    cursor.assign(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < tris; ++t) {
      if (!proper(t)) continue;
      const std::size_t b = 3 * t;
      for (int i = 0; i < 3; ++i) {
        const std::size_t q = static_cast<std::size_t>(cursor[static_cast<std::size_t>(tw[b + i])]++);
        slots[q] = static_cast<std::int32_t>(b) + i;
        end[q] = tw[b + (i + 1) % 3];
      }
    }
  }

  // --- Neighbours across edges: an edge pairs with the first unpaired edge running the other
  // way, in triangle order. Taken in triangle order, that pairs the k-th edge from a to b with
  // the k-th from b to a (each pairing takes the first unpaired edge of both lists), which each
  // welded vertex finds among its own slots and those of its neighbours (the vertices in chunks
  // on two threads, each writing only its own slots'): left[s], the slot at the same welded
  // vertex across the edge from s to the next corner (-1: none). Across the edge from the
  // previous corner to s is then the corner before left[prev(s)] (the edge's other triangle
  // runs it the other way): across_in(s).
  auto next = [](std::size_t s) { return s % 3 == 2 ? s - 2 : s + 1; };
  auto prev = [](std::size_t s) { return s % 3 == 0 ? s + 2 : s - 1; };
  auto& left = sized(w.neighbor, 3 * tris);
  in_chunks(W, kParallelTriangles / 2, [&](std::size_t v_lo, std::size_t v_hi) {
    for (std::size_t v = v_lo; v < v_hi; ++v) {
      const std::size_t q0 = static_cast<std::size_t>(start[v]), q1 = static_cast<std::size_t>(start[v + 1]);
      const auto vert = static_cast<std::int32_t>(v);
      for (std::size_t q = q0; q < q1; ++q) {
        const std::int32_t x = end[q];  // slot q's edge runs v -> x
        int k = 0;
        for (std::size_t q2 = q0; q2 < q; ++q2) k += end[q2] == x;
        std::int32_t across = -1;
        const std::size_t x1 = static_cast<std::size_t>(start[static_cast<std::size_t>(x) + 1]);
        for (std::size_t qx = static_cast<std::size_t>(start[static_cast<std::size_t>(x)]); qx < x1; ++qx)
          if (end[qx] == vert && k-- == 0) {  // the k-th edge x -> v
            across = static_cast<std::int32_t>(next(static_cast<std::size_t>(slots[qx])));
            break;
          }
        left[static_cast<std::size_t>(slots[q])] = across;
      }
    }
  });
  auto across_in = [&](std::size_t s) -> std::int32_t {
    const std::int32_t l = left[prev(s)];
    return l >= 0 ? static_cast<std::int32_t>(prev(static_cast<std::size_t>(l))) : -1;
  };

  // Corner tangents are written straight to the outputs; hits counts each corner's slots so far.
  auto& hits = filled(w.hits, corners, static_cast<unsigned char>(0));
  // Slot `slot` of a group of orientation `orient` gets tangent `value`: a quad's corner on both
  // of its triangles averages their two.
  auto put_corner = [&](std::size_t slot, F3 value, bool orient) {
    const std::size_t c = static_cast<std::size_t>(tc[slot]);
    float* out = tangents + 3 * c;
    if (hits[c] == 1) {
      const F3 old{out[0], out[1], out[2]};
      if (!same(old, value)) {
        const F3 s = old + value;
        value = not_zero(s) ? normalized(s) : s;
      }
      hits[c] = 2;
    } else {
      hits[c] = 1;
    }
    out[0] = value.x;
    out[1] = value.y;
    out[2] = value.z;
    signs[c] = orient ? 1.0f : -1.0f;
  };

  // Tangent spaces of one group: its slots g_s (in triangle order, all at one welded vertex), each
  // one's value into value[k] -- one angle-weighted sum over the group, or where directions are
  // exactly opposite (threshold 180 degrees) one per subgroup.
  struct GroupScratch {
    std::vector<F3> g_os, sub_os, value;
    std::vector<std::int32_t> g_s, members, sub_members, sub_start, stack;
  };
  const float thres_cos = -1.0f;  // cos(180 degrees)
  auto group_tangents = [&](GroupScratch& z) {
    const std::size_t count = z.g_s.size();
    auto tri = [&](std::size_t k) { return static_cast<std::size_t>(z.g_s[k]) / 3; };
    z.g_os.resize(count);
    z.value.resize(count);
    for (std::size_t k = 0; k < count; ++k) z.g_os[k] = corner_os[static_cast<std::size_t>(z.g_s[k])];
    // The angle-weighted tangent of the faces idx[0..n) (indices into g_s, in triangle order), over
    // those with a UV direction.
    auto eval = [&](const std::int32_t* idx, std::size_t n_idx) {
      F3 r{};
      for (std::size_t q = 0; q < n_idx; ++q) {
        const std::size_t k = static_cast<std::size_t>(idx[q]);
        if ((flag[tri(k)] & kGroupWithAny) != 0) continue;
        const std::size_t s = static_cast<std::size_t>(z.g_s[k]);
        r = r + corner_angle[s] * corner_os[s];
      }
      return not_zero(length(r)) ? normalized(r) : r;
    };
    // Faces j and k are in one subgroup unless their directions are exactly opposite.
    auto joined = [&](std::size_t k, std::size_t j) {
      const std::size_t a = tri(k), b = tri(j);
      return ((flag[a] | flag[b]) & kGroupWithAny) != 0 || tface[a] == tface[b] ||
             dot(z.g_os[k], z.g_os[j]) > thres_cos;
    };
    // All joined? Directions (of unit length or zero) all within 89.4 degrees of the first one's
    // are: two exactly opposite ones would sum to (nearly) zero, yet project on it by more than
    // 0.02 together. Else each pair is compared.
    bool all = true;
    {
      const F3 f = z.g_os[0];
      for (std::size_t k = 1; k < count && all; ++k)
        if (!(dot(z.g_os[k], f) > 0.01f)) all = false;
    }
    if (!all) {
      all = true;
      for (std::size_t k = 0; k < count && all; ++k)
        for (std::size_t j = k + 1; j < count; ++j)
          if (!joined(k, j)) {
            all = false;
            break;
          }
    }
    if (all) {
      z.members.resize(count);
      for (std::size_t k = 0; k < count; ++k) z.members[k] = static_cast<std::int32_t>(k);
      const F3 r = eval(z.members.data(), count);
      for (std::size_t k = 0; k < count; ++k) z.value[k] = r;
      return;
    }
    z.sub_members.clear();
    z.sub_start.assign(1, 0);
    z.sub_os.clear();
    for (std::size_t k = 0; k < count; ++k) {
      z.members.clear();
      for (std::size_t j = 0; j < count; ++j)
        if (j == k || joined(k, j)) z.members.push_back(static_cast<std::int32_t>(j));
      std::size_t found = z.sub_os.size();
      for (std::size_t s = 0; s < z.sub_os.size(); ++s) {
        const std::size_t sb = static_cast<std::size_t>(z.sub_start[s]), se = static_cast<std::size_t>(z.sub_start[s + 1]);
        if (se - sb == z.members.size() &&
            std::equal(z.members.begin(), z.members.end(), z.sub_members.begin() + static_cast<std::ptrdiff_t>(sb))) {
          found = s;
          break;
        }
      }
      if (found == z.sub_os.size()) {
        z.sub_os.push_back(eval(z.members.data(), z.members.size()));
        z.sub_members.insert(z.sub_members.end(), z.members.begin(), z.members.end());
        z.sub_start.push_back(static_cast<std::int32_t>(z.sub_members.size()));
      }
      z.value[k] = z.sub_os[found];
    }
  };
  // Slots in slot order, which is triangle order (an insertion sort: groups are small).
  auto sort_slots = [](std::vector<std::int32_t>& v) {
    for (std::size_t a = 1; a < v.size(); ++a) {
      const std::int32_t x = v[a];
      std::size_t b = a;
      for (; b > 0 && v[b - 1] > x; --b) v[b] = v[b - 1];
      v[b] = x;
    }
  };

  // --- Groups: triangles around a vertex joined across shared edges, of one orientation, each
  // found by a depth-first search from its first corner in triangle order.
  if (!any_without_direction) {
    // Every proper triangle has its orientation: the groups of a welded vertex are found among
    // its own slots (in triangle order), vertex by vertex, in the order the search over all
    // triangles would find them. The vertices in two halves on two threads (each writes only
    // its own slots' marks and corners).
    auto& mark = filled(w.mark, 3 * tris, static_cast<unsigned char>(0));
    in_chunks(W, kParallelTriangles / 2, [&](std::size_t v_lo, std::size_t v_hi) {
      GroupScratch z;
      auto& stack = z.stack;
      for (std::size_t v = v_lo; v < v_hi; ++v) {
      const std::size_t q0 = static_cast<std::size_t>(start[v]), q1 = static_cast<std::size_t>(start[v + 1]);
      if (q0 == q1) continue;
      {
        // The common case, one group of all the vertex's slots: the fan around it walked from its
        // first slot across outgoing edges (left) and then incoming ones (across_in, left's
        // inverse: each slot is met once) while the orientation stays the same reaches them all.
        // Its sum taken in triangle order while the directions are checked against the first
        // one's (as in group_tangents), nothing gathered.
        const std::size_t s0 = static_cast<std::size_t>(slots[q0]), n = q1 - q0;
        const unsigned orient_bit = flag[s0 / 3] & kOrientPreserving;
        std::size_t reached = 1;
        bool closed = false;
        for (std::int32_t s = left[s0]; s >= 0 && reached <= n; s = left[static_cast<std::size_t>(s)]) {
          if (static_cast<std::size_t>(s) == s0) {
            closed = true;
            break;
          }
          if ((flag[static_cast<std::size_t>(s) / 3] & kOrientPreserving) != orient_bit) break;
          ++reached;
        }
        if (!closed)
          for (std::int32_t s = across_in(s0); s >= 0 && reached <= n; s = across_in(static_cast<std::size_t>(s))) {
            if ((flag[static_cast<std::size_t>(s) / 3] & kOrientPreserving) != orient_bit) break;
            ++reached;
          }
        if (reached == n) {
          const bool orient = orient_bit != 0;
          const F3 f = corner_os[s0];
          F3 r{};
          bool all = true;
          for (std::size_t q = q0; q < q1; ++q) {
            const std::size_t sq = static_cast<std::size_t>(slots[q]);
            const F3 o = corner_os[sq];
            if (q > q0 && !(dot(o, f) > 0.01f)) all = false;
            r = r + corner_angle[sq] * o;
          }
          if (all) {
            r = not_zero(length(r)) ? normalized(r) : r;
            for (std::size_t q = q0; q < q1; ++q) put_corner(static_cast<std::size_t>(slots[q]), r, orient);
          } else {
            z.g_s.assign(slots.begin() + static_cast<std::ptrdiff_t>(q0), slots.begin() + static_cast<std::ptrdiff_t>(q1));
            group_tangents(z);
            for (std::size_t k = 0; k < n; ++k) put_corner(static_cast<std::size_t>(z.g_s[k]), z.value[k], orient);
          }
          continue;
        }
      }
      for (std::size_t k0 = q0; k0 < q1; ++k0) {
        const std::size_t s0 = static_cast<std::size_t>(slots[k0]);
        if (mark[s0] != 0) continue;
        const bool orient = (flag[s0 / 3] & kOrientPreserving) != 0;
        mark[s0] = 1;
        z.g_s.assign(1, static_cast<std::int32_t>(s0));
        stack.clear();
        if (const std::int32_t r = across_in(s0); r >= 0) stack.push_back(r);
        if (left[s0] >= 0) stack.push_back(left[s0]);
        while (!stack.empty()) {
          const auto s = static_cast<std::size_t>(stack.back());
          stack.pop_back();
          if (mark[s] != 0) continue;
          if (((flag[s / 3] & kOrientPreserving) != 0) != orient) continue;
          mark[s] = 1;
          z.g_s.push_back(static_cast<std::int32_t>(s));
          if (const std::int32_t r = across_in(s); r >= 0) stack.push_back(r);
          if (left[s] >= 0) stack.push_back(left[s]);
        }
        sort_slots(z.g_s);
        group_tangents(z);
        for (std::size_t k = 0; k < z.g_s.size(); ++k) put_corner(static_cast<std::size_t>(z.g_s[k]), z.value[k], orient);
      }
      }
    });
  } else {
    // Triangles without a UV direction take the orientation of the first group that reaches them
    // (their corners in no group yet): the groups are found in one search over all triangles.
    auto& group = filled(w.group, 3 * tris, -1);
    auto& g_start = w.g_start;
    auto& g_slots = w.g_faces;
    auto& g_orient = w.g_orient;
    g_start.clear();
    g_slots.clear();
    g_orient.clear();
    auto& stack = w.stack;
    for (std::size_t ci = 0; ci < 3 * tris; ++ci) {
      const std::size_t t = ci / 3;
      if (!proper(t) || (flag[t] & kGroupWithAny) != 0 || group[ci] >= 0) continue;
      const auto g = static_cast<std::int32_t>(g_orient.size());
      const bool orient = (flag[t] & kOrientPreserving) != 0;
      g_orient.push_back(orient);
      g_start.push_back(static_cast<std::int32_t>(g_slots.size()));
      group[ci] = g;
      g_slots.push_back(static_cast<std::int32_t>(ci));
      stack.clear();
      if (const std::int32_t r = across_in(ci); r >= 0) stack.push_back(r);
      if (left[ci] >= 0) stack.push_back(left[ci]);
      while (!stack.empty()) {
        const auto cj = static_cast<std::size_t>(stack.back());
        stack.pop_back();
        if (group[cj] >= 0) continue;  // in this group already, or in another
        unsigned& fu = flag[cj / 3];
        const std::size_t bu = cj - cj % 3;
        if ((fu & kGroupWithAny) != 0 && group[bu] < 0 && group[bu + 1] < 0 && group[bu + 2] < 0)
          fu = (fu & ~kOrientPreserving) | (orient ? kOrientPreserving : 0u);
        if (((fu & kOrientPreserving) != 0) != orient) continue;
        group[cj] = g;
        g_slots.push_back(static_cast<std::int32_t>(cj));
        if (const std::int32_t r = across_in(cj); r >= 0) stack.push_back(r);
        if (left[cj] >= 0) stack.push_back(left[cj]);
      }
    }
    g_start.push_back(static_cast<std::int32_t>(g_slots.size()));
    GroupScratch z;
    for (std::size_t g = 0; g < g_orient.size(); ++g) {
      z.g_s.assign(g_slots.begin() + g_start[g], g_slots.begin() + g_start[g + 1]);
      sort_slots(z.g_s);
      group_tangents(z);
      for (std::size_t k = 0; k < z.g_s.size(); ++k) put_corner(static_cast<std::size_t>(z.g_s[k]), z.value[k], g_orient[g] != 0);
    }
  }
  // A corner nothing reached: (1, 0, 0), sign -1.
  for (std::size_t c = 0; c < corners; ++c)
    if (hits[c] == 0) {
      tangents[3 * c] = 1.0f;
      tangents[3 * c + 1] = 0.0f;
      tangents[3 * c + 2] = 0.0f;
      signs[c] = -1.0f;
    }

  // --- Degenerate triangles take the tangent space of their vertex's first proper corner.
  auto copy_corner = [&](std::size_t dst, std::size_t src) {
    std::memcpy(tangents + 3 * dst, tangents + 3 * src, 3 * sizeof(float));
    signs[dst] = signs[src];
  };
  if (n_good < tris) {
    for (std::size_t t = 0; t < tris; ++t) {
      if ((flag[t] & kDegenerate) == 0 || (flag[t] & kQuadOneDegenerate) != 0) continue;
      for (int i = 0; i < 3; ++i) {
        const std::size_t v = static_cast<std::size_t>(tw[3 * t + static_cast<std::size_t>(i)]);
        if (start[v] < start[v + 1])  // the vertex's first proper slot, in triangle order
          copy_corner(static_cast<std::size_t>(tc[3 * t + static_cast<std::size_t>(i)]),
                      static_cast<std::size_t>(tc[static_cast<std::size_t>(slots[static_cast<std::size_t>(start[v])])]));
      }
    }
    // The corner a quad's one proper triangle misses: that of its corner at the same position.
    for (std::size_t t = 0; t < tris; ++t) {
      if (!proper(t) || (flag[t] & kQuadOneDegenerate) == 0) continue;
      const std::int32_t c0 = first[static_cast<std::size_t>(tface[t])];
      unsigned present = 0;
      for (int i = 0; i < 3; ++i) present |= 1u << (tc[3 * t + static_cast<std::size_t>(i)] - c0);
      const std::int32_t missing = (present & 2u) == 0 ? 1 : ((present & 4u) == 0 ? 2 : ((present & 8u) == 0 ? 3 : 0));
      const F3 dst = m.position(c0 + missing);
      for (int i = 0; i < 3; ++i) {
        const std::int32_t src = tc[3 * t + static_cast<std::size_t>(i)];
        if (same(m.position(src), dst)) {
          copy_corner(static_cast<std::size_t>(c0 + missing), static_cast<std::size_t>(src));
          break;
        }
      }
    }
  }
  if (corners > kKeepCorners) w = Workspace{};
  return Status();
}

}  // namespace rotkit::geometry
