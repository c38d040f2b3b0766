#include "rotkit/geometry/mass_properties.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <thread>
#include <type_traits>

#include "rotkit/geometry/convex_hull.hpp"
#include "rotkit/math/diagonalize.hpp"

namespace rotkit {
namespace {

// Neumaier's compensated sum (Kahan-Babuska).
struct Neumaier {
  double sum = 0.0, comp = 0.0;
  void add(double x) {
    const double t = sum + x;
    comp += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + comp; }
};

// Triangles per block of plain additions; each block total goes into a
// Neumaier sum, so the error is that of a 256-term sum whatever #T is.
constexpr std::size_t kBlock = 256;
// Above this many triangles the edge checks run on a second thread.
constexpr std::size_t kThreadedTriangles = 1 << 16;

// The integrals against the reference point r (positions x = p - r):
//   [0]      weight sum: 6 V (solid) or 2 A (shell)
//   [1..3]   weight * (a + b + c)
//   [4..9]   weight * (aa + bb + cc + ss) for xx, yy, zz, xy, yz, zx (s = a + b + c)
//   [10]     the other measure: 2 A (solid) or 6 V (shell)
// with weight = det(a, b, c) (solid) or |(b - a) x (c - a)| (shell).
struct Sums {
  double m[11] = {};
  std::size_t degenerate = 0;
};

template <bool kShell, class I>
Sums integrate(const double* V, const I* T, std::size_t nt, const vec3& ref) {
  Neumaier total[11];
  Sums out;
  for (std::size_t b0 = 0; b0 < nt; b0 += kBlock) {
    double acc[11] = {};
    const std::size_t b1 = std::min(nt, b0 + kBlock);
    for (std::size_t t = b0; t < b1; ++t) {
      const I* tri = T + 3 * t;
      const vec3 a = vec3_from(V + 3 * tri[0]) - ref;
      const vec3 b = vec3_from(V + 3 * tri[1]) - ref;
      const vec3 c = vec3_from(V + 3 * tri[2]) - ref;
      const vec3 e1 = b - a, e2 = c - a;
      const vec3 cr = glm::cross(e1, e2);
      const double cr2 = glm::dot(cr, cr);
      out.degenerate += cr2 <= 1e-24 * glm::dot(e1, e1) * glm::dot(e2, e2);
      const double area2 = std::sqrt(cr2);
      const double det = glm::dot(a, cr);  // = det(a, b, c)
      const double w = kShell ? area2 : det;
      const vec3 s = a + b + c;
      acc[0] += w;
      acc[1] += w * s.x;
      acc[2] += w * s.y;
      acc[3] += w * s.z;
      acc[4] += w * (a.x * a.x + b.x * b.x + c.x * c.x + s.x * s.x);
      acc[5] += w * (a.y * a.y + b.y * b.y + c.y * c.y + s.y * s.y);
      acc[6] += w * (a.z * a.z + b.z * b.z + c.z * c.z + s.z * s.z);
      acc[7] += w * (a.x * a.y + b.x * b.y + c.x * c.y + s.x * s.y);
      acc[8] += w * (a.y * a.z + b.y * b.z + c.y * c.z + s.y * s.z);
      acc[9] += w * (a.z * a.x + b.z * b.x + c.z * c.x + s.z * s.x);
      acc[10] += kShell ? det : area2;
    }
    for (int k = 0; k < 11; ++k) total[k].add(acc[k]);
  }
  for (int k = 0; k < 11; ++k) out.m[k] = total[k].value();
  return out;
}

template <class I>
void check_indices(const I* T, std::size_t nt, std::size_t nv) {
  // One vectorizable max over the indices as unsigned (negatives become huge);
  // the slow search for the culprit only on failure.
  using U = std::make_unsigned_t<I>;
  U hi = 0;
  for (std::size_t i = 0; i < 3 * nt; ++i) hi = std::max(hi, static_cast<U>(T[i]));
  if (static_cast<std::uint64_t>(hi) < nv) return;
  for (std::size_t i = 0; i < 3 * nt; ++i)
    if (T[i] < 0 || static_cast<std::size_t>(T[i]) >= nv)
      throw std::invalid_argument("triangle " + std::to_string(i / 3) + " has vertex index " +
                                  std::to_string(static_cast<long long>(T[i])) + " (corner " +
                                  std::to_string(i % 3) + "), out of range for " + std::to_string(nv) +
                                  " vertices");
}

// Edge use counts by a counting sort on each edge's smaller vertex, then a
// small sort inside every vertex's bucket: O(#T), no hash table.
template <class I>
void edge_topology(const I* T, std::size_t nt, std::size_t nv, MeshDiagnostics& d) {
  if (3 * nt >= std::numeric_limits<std::uint32_t>::max() || nv >= (std::size_t(1) << 31))
    throw std::invalid_argument("too many triangles or vertices for the edge check");
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const I a = T[3 * t], b = T[3 * t + 1], c = T[3 * t + 2];
    if (a == b || b == c || c == a) continue;  // degenerate: no edges
    ++start[static_cast<std::size_t>(std::min(a, b)) + 1];
    ++start[static_cast<std::size_t>(std::min(b, c)) + 1];
    ++start[static_cast<std::size_t>(std::min(c, a)) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  // entry = (larger vertex << 1) | (1 if the edge runs larger -> smaller)
  std::unique_ptr<std::uint32_t[]> entries(new std::uint32_t[start[nv]]);
  auto put = [&](I a, I b) {
    const bool back = a > b;
    const auto lo = static_cast<std::size_t>(back ? b : a);
    entries[start[lo]++] = (static_cast<std::uint32_t>(back ? a : b) << 1) | static_cast<std::uint32_t>(back);
  };
  for (std::size_t t = 0; t < nt; ++t) {
    const I a = T[3 * t], b = T[3 * t + 1], c = T[3 * t + 2];
    if (a == b || b == c || c == a) continue;
    put(a, b);
    put(b, c);
    put(c, a);
  }
  // After the scatter, start[v] is the end of bucket v (and the start of v + 1).
  std::size_t boundary = 0, nonmanifold = 0, misoriented = 0;
  std::uint32_t begin = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    std::uint32_t* first = entries.get() + begin;
    std::uint32_t* last = entries.get() + start[v];
    begin = start[v];
    if (last - first <= 32) {
      for (std::uint32_t* p = first + 1; p < last; ++p) {  // insertion sort: buckets are small
        const std::uint32_t x = *p;
        std::uint32_t* q = p;
        for (; q > first && q[-1] > x; --q) *q = q[-1];
        *q = x;
      }
    } else {
      std::sort(first, last);  // a high-valence vertex (fan apex)
    }
    for (std::uint32_t* p = first; p < last;) {
      const std::uint32_t key = *p >> 1;
      if (p + 1 < last && (p[1] >> 1) == key) {
        if (p + 2 < last && (p[2] >> 1) == key) {  // three or more uses
          std::uint32_t* q = p + 3;
          while (q < last && (*q >> 1) == key) ++q;
          ++nonmanifold;
          p = q;
          continue;
        }
        misoriented += (p[0] & 1u) == (p[1] & 1u);  // twice, same direction
        p += 2;
      } else {
        ++boundary;
        ++p;
      }
    }
  }
  d.boundary_edges = boundary;
  d.nonmanifold_edges = nonmanifold;
  d.misoriented_edges = misoriented;
}

void bounding_box(const double* V, std::size_t nv, vec3& lo, vec3& hi) {
  lo = vec3(std::numeric_limits<double>::infinity());
  hi = vec3(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < nv; ++i) {
    const vec3 p = vec3_from(V + 3 * i);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
}

void finish_topology(MeshDiagnostics& d) {
  const bool manifold = d.nonmanifold_edges == 0;
  d.consistently_oriented = manifold && d.misoriented_edges == 0;
  d.closed = d.consistently_oriented && d.boundary_edges == 0 && d.num_triangles > d.degenerate_triangles;
}

// Diagnostics and integrals of one triangle set; the edge checks run on a
// second thread for large meshes.
template <bool kShell, class I>
Sums analyse(const double* V, std::size_t nv, const I* T, std::size_t nt, const vec3& ref, MeshDiagnostics& d) {
  d.num_vertices = nv;
  d.num_triangles = nt;
  Sums s;
  if (nt >= kThreadedTriangles) {
    std::exception_ptr err;
    std::thread topo([&] {
      try {
        edge_topology(T, nt, nv, d);
      } catch (...) {
        err = std::current_exception();
      }
    });
    s = integrate<kShell>(V, T, nt, ref);
    topo.join();
    if (err) std::rethrow_exception(err);
  } else {
    edge_topology(T, nt, nv, d);
    s = integrate<kShell>(V, T, nt, ref);
  }
  d.degenerate_triangles = s.degenerate;
  d.signed_volume = (kShell ? s.m[10] : s.m[0]) / 6.0;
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
MassProperties finish(const Sums& s, bool shell, const vec3& ref, double density) {
  MassProperties r;
  const double measure = shell ? s.m[0] / 2.0 : s.m[0] / 6.0;
  const double first_scale = shell ? 1.0 / 6.0 : 1.0 / 24.0;    // integral of x = weight-sum * scale
  const double second_scale = shell ? 1.0 / 24.0 : 1.0 / 120.0;  // integral of x x^T likewise
  if (shell) {
    r.area = measure;
  } else {
    r.volume = measure;
    r.area = s.m[10] / 2.0;
  }
  r.mass = density * measure;
  const vec3 c = vec3(s.m[1], s.m[2], s.m[3]) * (first_scale / measure);  // relative to ref
  r.center_of_mass = ref + c;
  // Second moments C = density * integral of x x^T about ref, moved to the
  // center of mass (C_com = C - m c c^T), then I = tr(C) E - C.
  const double k = density * second_scale;
  mat3 C;
  C[0][0] = k * s.m[4];
  C[1][1] = k * s.m[5];
  C[2][2] = k * s.m[6];
  C[1][0] = C[0][1] = k * s.m[7];
  C[2][1] = C[1][2] = k * s.m[8];
  C[0][2] = C[2][0] = k * s.m[9];
  C -= r.mass * glm::outerProduct(c, c);
  const double tr = C[0][0] + C[1][1] + C[2][2];
  r.inertia = mat3(tr) - C;
  const Eigen3 e = diagonalize(r.inertia);
  r.principal_moments = e.values;
  r.principal_orientation = e.orientation;
  r.box_size = inertia_box_size(r.mass, r.principal_moments, &r.box_clamped);
  r.box_center = r.center_of_mass;
  return r;
}

template <class I>
MassProperties mass_properties_impl(const double* V, std::size_t nv, const I* T, std::size_t nt, double density,
                                    MassMode mode) {
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("density must be positive and finite, got " + std::to_string(density));
  if (nv == 0) throw std::invalid_argument("the mesh has no vertices");
  if (nt == 0 && mode != MassMode::convex) throw MeshError("the mesh has no triangles");
  check_indices(T, nt, nv);
  vec3 lo, hi;
  bounding_box(V, nv, lo, hi);
  const vec3 ref = 0.5 * (lo + hi);
  const double diag = glm::length(hi - lo);

  MeshDiagnostics d;
  MassProperties r;
  if (mode == MassMode::shell) {
    const Sums s = analyse<true>(V, nv, T, nt, ref, d);
    if (!(s.m[0] > 0.0)) throw MeshError("the mesh has zero surface area (all triangles degenerate)");
    r = finish(s, true, ref, density);
    r.volume = d.closed ? std::abs(d.signed_volume) : std::numeric_limits<double>::quiet_NaN();
  } else if (mode == MassMode::exact) {
    Sums s = analyse<false>(V, nv, T, nt, ref, d);
    if (!d.closed) throw MeshError(suggest(d));
    const double area = s.m[10] / 2.0;
    if (!(std::abs(d.signed_volume) > 1e-12 * area * diag))
      throw MeshError("the mesh encloses zero volume (flat or self-cancelling); use mode='shell' for a thin surface");
    if (d.inverted)  // every normal points inwards: integrate the flipped mesh
      for (int k = 0; k < 10; ++k) s.m[k] = -s.m[k];
    r = finish(s, false, ref, density);
  } else {
    if (nt) analyse<false>(V, nv, T, nt, ref, d);
    d.num_vertices = nv;
    std::vector<std::int32_t> hull;
    try {
      hull = convex_hull(V, nv);
    } catch (const std::invalid_argument& e) {
      throw MeshError(std::string("mode 'convex': ") + e.what());
    }
    MeshDiagnostics hd;
    const std::size_t nh = hull.size() / 3;
    const Sums s = analyse<false>(V, nv, hull.data(), nh, ref, hd);
    if (!hd.closed || !(hd.signed_volume > 0.0))
      throw MeshError("mode 'convex': the hull came out invalid (numerical breakdown)");
    r = finish(s, false, ref, density);
    r.hull_triangles = nh;
  }
  r.mode = mode;
  r.diagnostics = d;
  return r;
}

template <class I>
MeshDiagnostics mesh_diagnostics_impl(const double* V, std::size_t nv, const I* T, std::size_t nt) {
  if (nv == 0) throw std::invalid_argument("the mesh has no vertices");
  check_indices(T, nt, nv);
  vec3 lo, hi;
  bounding_box(V, nv, lo, hi);
  MeshDiagnostics d;
  analyse<false>(V, nv, T, nt, 0.5 * (lo + hi), d);
  return d;
}

}  // namespace

vec3 inertia_box_size(double mass, const vec3& I, bool* clamped) {
  vec3 size(0.0);
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    const double others = I[(i + 1) % 3] + I[(i + 2) % 3];
    const double sq = 6.0 / mass * (others - I[i]);
    if (sq < -1e-9 * 6.0 / mass * others) any = true;  // beyond rounding: not a solid's tensor
    size[i] = std::sqrt(std::max(sq, 0.0));
  }
  if (clamped) *clamped = any;
  return size;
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

MassProperties mass_properties(const double* V, std::size_t nv, const std::int32_t* T, std::size_t nt, double density,
                               MassMode mode) {
  return mass_properties_impl(V, nv, T, nt, density, mode);
}
MassProperties mass_properties(const double* V, std::size_t nv, const std::int64_t* T, std::size_t nt, double density,
                               MassMode mode) {
  return mass_properties_impl(V, nv, T, nt, density, mode);
}
MeshDiagnostics mesh_diagnostics(const double* V, std::size_t nv, const std::int32_t* T, std::size_t nt) {
  return mesh_diagnostics_impl(V, nv, T, nt);
}
MeshDiagnostics mesh_diagnostics(const double* V, std::size_t nv, const std::int64_t* T, std::size_t nt) {
  return mesh_diagnostics_impl(V, nv, T, nt);
}

}  // namespace rotkit
