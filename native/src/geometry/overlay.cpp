#include "rotkit/geometry/overlay.hpp"

#include <cmath>
#include <string>

#include "rotkit/math/quat.hpp"

namespace rotkit::geometry {
namespace {

// Writes segment a -> b in color rgba at vertex index v (two vertices).
inline void segment(const vec3& a, const vec3& b, const float* rgba, std::size_t v, float* pos, float* col) {
  float* p = pos + 3 * v;
  p[0] = static_cast<float>(a.x);
  p[1] = static_cast<float>(a.y);
  p[2] = static_cast<float>(a.z);
  p[3] = static_cast<float>(b.x);
  p[4] = static_cast<float>(b.y);
  p[5] = static_cast<float>(b.z);
  float* c = col + 4 * v;
  for (int k = 0; k < 4; ++k) c[k] = c[4 + k] = rgba[k];
}

// v / |v|, or zero for a zero vector (so it draws nothing rather than NaN).
inline vec3 unit_or_zero(const vec3& v) {
  const double len = glm::length(v);
  return len > 0.0 ? v / len : vec3(0.0);
}

Result<quat> unit_quat(const double* q_wxyz, std::size_t i, const char* what) {
  const quat q = quat_from_wxyz(q_wxyz);
  const double len = glm::length(q);
  if (!(len > 0.0))
    return Status(Code::degenerate,
                  std::string(what) + " at element " + std::to_string(i) + " has zero length");
  return q / len;
}

Result<mat3> rotation_of(const double* q_wxyz, std::size_t i, const char* what) {
  const Result<quat> q = unit_quat(q_wxyz, i, what);
  if (!q.ok()) return q.status();
  return math::matrix_from_quat(*q);
}

// Rotation vector (axis * angle) of a unit quaternion, angle in [0, pi]: atan2
// of the vector and scalar parts, so it stays precise near 0 and near pi.
vec3 rotation_vector(quat q) {
  if (q.w < 0.0) q = -q;  // the shorter way round
  const vec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s < 1e-12) return (2.0 / q.w) * v;  // series: angle ~ 2 s / w
  return (2.0 * std::atan2(s, q.w) / s) * v;
}

}  // namespace

AxisColors default_axis_colors() {
  return {{{1.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f, 1.0f}}};
}

AxisColors default_left_handed_colors() {
  return {{{1.0f, 0.55f, 0.0f, 1.0f}, {0.0f, 0.9f, 0.9f, 1.0f}, {0.55f, 0.55f, 1.0f, 1.0f}}};
}

void triad_lines_from_matrices(const double* matrices, std::size_t n, Strided sizes, bool normalize_axes,
                               const AxisColors& colors, float* positions, float* out_colors) {
  for (std::size_t i = 0; i < n; ++i) {
    const mat4 m = mat4_from_rowmajor(matrices + 16 * i);
    const vec3 origin(m[3]);
    const double s = sizes[i];
    for (int a = 0; a < 3; ++a) {
      const vec3 axis(m[a]);
      const vec3 d = normalize_axes ? unit_or_zero(axis) : axis;
      segment(origin, origin + s * d, colors.rgba[a], kTriadVertices * i + 2 * a, positions, out_colors);
    }
  }
}

Status triad_lines_from_quats(const double* origins, const double* quats, std::size_t n, Strided sizes,
                              const AxisColors& colors, float* positions, float* out_colors) {
  for (std::size_t i = 0; i < n; ++i) {
    const Result<mat3> R = rotation_of(quats + 4 * i, i, "quaternion");
    if (!R.ok()) return R.status();
    const vec3 origin = vec3_from(origins + 3 * i);
    const double s = sizes[i];
    for (int a = 0; a < 3; ++a)
      segment(origin, origin + s * (*R)[a], colors.rgba[a], kTriadVertices * i + 2 * a, positions,
              out_colors);
  }
  return Status();
}

namespace {

template <class T>
inline vec3 load3(const T* p) {
  return vec3(static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2]));
}

// tangent_frame_lines on double or float frames (widened to double as they are read).
template <class T>
void frame_lines(const T* points, const T* tangents, const T* signs, const T* normals, std::size_t n,
                 Strided sizes, const AxisColors& colors, const AxisColors& left_colors, float* positions,
                 float* out_colors, const double* transform) {
  mat3 L(1.0), Ln(1.0);  // glm: column-major, L[c][r]
  vec3 shift(0.0);
  double flip = 1.0;
  if (transform) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) L[c][r] = transform[4 * r + c];
      shift[r] = transform[4 * r + 3];
    }
    const double det = glm::determinant(L);
    Ln = std::abs(det) > 1e-30 ? glm::transpose(glm::inverse(L)) : L;
    if (det < 0.0) flip = -1.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    vec3 p = load3(points + 3 * i);
    vec3 t = load3(tangents + 3 * i);
    vec3 nrm = load3(normals + 3 * i);
    if (transform) {
      p = L * p + shift;
      t = L * t;
      nrm = Ln * nrm;
    }
    t = unit_or_zero(t);
    nrm = unit_or_zero(nrm);
    const bool left = flip * static_cast<double>(signs[i]) < 0.0;
    const vec3 b = (left ? -1.0 : 1.0) * unit_or_zero(glm::cross(nrm, t));
    const AxisColors& c = left ? left_colors : colors;
    const double s = sizes[i];
    const std::size_t v = kTriadVertices * i;
    segment(p, p + s * t, c.rgba[0], v, positions, out_colors);
    segment(p, p + s * b, c.rgba[1], v + 2, positions, out_colors);
    segment(p, p + s * nrm, c.rgba[2], v + 4, positions, out_colors);
  }
}

}  // namespace

void tangent_frame_lines(const double* points, const double* tangents, const double* signs,
                         const double* normals, std::size_t n, Strided sizes, const AxisColors& colors,
                         const AxisColors& left_colors, float* positions, float* out_colors,
                         const double* transform) {
  frame_lines(points, tangents, signs, normals, n, sizes, colors, left_colors, positions, out_colors, transform);
}

void tangent_frame_lines(const float* points, const float* tangents, const float* signs, const float* normals,
                         std::size_t n, Strided sizes, const AxisColors& colors, const AxisColors& left_colors,
                         float* positions, float* out_colors, const double* transform) {
  frame_lines(points, tangents, signs, normals, n, sizes, colors, left_colors, positions, out_colors, transform);
}

Status box_lines(const double* centers, const double* quats, const double* sizes, std::size_t n,
                 const AxisColors& colors, float* positions, float* out_colors) {
  for (std::size_t i = 0; i < n; ++i) {
    const Result<mat3> rotation = rotation_of(quats + 4 * i, i, "quaternion");
    if (!rotation.ok()) return rotation.status();
    const mat3& R = *rotation;
    const vec3 c = vec3_from(centers + 3 * i);
    const vec3 half = 0.5 * vec3_from(sizes + 3 * i);
    std::size_t v = kBoxVertices * i;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, d = (a + 2) % 3;  // the two other axes
      for (int sb = -1; sb <= 1; sb += 2)
        for (int sd = -1; sd <= 1; sd += 2) {
          vec3 lo(0.0);
          lo[b] = sb * half[b];
          lo[d] = sd * half[d];
          vec3 hi = lo;
          lo[a] = -half[a];
          hi[a] = half[a];
          segment(c + R * lo, c + R * hi, colors.rgba[a], v, positions, out_colors);
          v += 2;
        }
    }
  }
  return Status();
}

Status angular_velocity_lines(const double* origins, const double* before, const double* after, std::size_t n,
                              double dt, double scale, const float rgba[4], float* positions,
                              float* out_colors) {
  if (!(dt > 0.0)) return Status(Code::invalid_argument, "dt must be positive, got " + std::to_string(dt));
  for (std::size_t i = 0; i < n; ++i) {
    const Result<quat> q0 = unit_quat(before + 4 * i, i, "'before' quaternion");
    if (!q0.ok()) return q0.status();
    const Result<quat> q1 = unit_quat(after + 4 * i, i, "'after' quaternion");
    if (!q1.ok()) return q1.status();
    const vec3 omega = rotation_vector(*q1 * glm::conjugate(*q0)) / dt;
    const vec3 o = vec3_from(origins + 3 * i);
    const vec3 shaft = scale * omega;
    const vec3 tip = o + shaft;
    // Head: two strokes back from the tip, a quarter of the shaft long, in a plane through the shaft.
    const vec3 d = unit_or_zero(shaft);
    const vec3 side = unit_or_zero(glm::cross(d, std::abs(d.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0)));
    const double len = glm::length(shaft);
    const vec3 back = -0.25 * len * d, spread = 0.12 * len * side;
    const std::size_t v = kArrowVertices * i;
    segment(o, tip, rgba, v, positions, out_colors);
    segment(tip, tip + back + spread, rgba, v + 2, positions, out_colors);
    segment(tip, tip + back - spread, rgba, v + 4, positions, out_colors);
  }
  return Status();
}

Status check_line_tubes(double radius, int sides) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    return Status(Code::invalid_argument, "radius must be positive, got " + std::to_string(radius));
  if (sides < 3 || sides > 64)
    return Status(Code::invalid_argument, "sides must be in 3..64, got " + std::to_string(sides));
  return Status();
}

Status line_tubes(const float* positions, std::size_t segments, double radius, int sides, float* out_vertices,
                  int* out_quads) {
  Status checked = check_line_tubes(radius, sides);
  if (!checked.ok()) return checked;
  const double two_pi = 6.283185307179586;
  for (std::size_t s = 0; s < segments; ++s) {
    const vec3 a(positions[6 * s], positions[6 * s + 1], positions[6 * s + 2]);
    const vec3 b(positions[6 * s + 3], positions[6 * s + 4], positions[6 * s + 5]);
    const vec3 d = unit_or_zero(b - a);
    // Any unit vector not parallel to d, then an orthonormal pair (e1, e2) with e1 x e2 = d.
    const vec3 helper = std::abs(d.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
    const vec3 e1 = unit_or_zero(glm::cross(d, helper));
    const vec3 e2 = glm::cross(d, e1);
    const std::size_t base = 2 * static_cast<std::size_t>(sides) * s;
    for (int k = 0; k < sides; ++k) {
      const double t = two_pi * k / sides;
      const vec3 off = radius * (std::cos(t) * e1 + std::sin(t) * e2);
      for (int end = 0; end < 2; ++end) {
        const vec3 p = (end ? b : a) + off;
        float* v = out_vertices + 3 * (base + end * sides + k);
        v[0] = static_cast<float>(p.x);
        v[1] = static_cast<float>(p.y);
        v[2] = static_cast<float>(p.z);
      }
      const int k1 = (k + 1) % sides;
      int* q = out_quads + 4 * (static_cast<std::size_t>(sides) * s + k);
      // start k -> start k+1 -> end k+1 -> end k: counter-clockwise seen from outside.
      q[0] = static_cast<int>(base + k);
      q[1] = static_cast<int>(base + k1);
      q[2] = static_cast<int>(base + sides + k1);
      q[3] = static_cast<int>(base + sides + k);
    }
  }
  return Status();
}

}  // namespace rotkit::geometry
