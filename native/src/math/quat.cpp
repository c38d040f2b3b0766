#include "rotkit/math/quat.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace rotkit::math {

quat quat_unit_scaled(const quat& q, int* e) {
  const double m = std::max(std::max(std::abs(q.w), std::abs(q.x)), std::max(std::abs(q.y), std::abs(q.z)));
  *e = m > 0.0 && std::isfinite(m) ? std::ilogb(m) : 0;
  return quat(std::ldexp(q.w, -*e), std::ldexp(q.x, -*e), std::ldexp(q.y, -*e), std::ldexp(q.z, -*e));
}

double quat_norm(const quat& q) {
  const double n2 = glm::dot(q, q);
  if (n2 >= DBL_MIN && n2 <= DBL_MAX) return std::sqrt(n2);
  // |q|^2 under- or overflows: the norm at unit size, scaled back (inf past DBL_MAX).
  int e = 0;
  const quat t = quat_unit_scaled(q, &e);
  return std::ldexp(std::sqrt(glm::dot(t, t)), e);
}

bool quat_is_nonzero(const quat& q) {
  // |q|^2 overflowing (to inf) is a huge but usable quaternion; NaN or inf components are not.
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
         glm::dot(q, q) > DBL_MIN;
}

double safe_norm(double x, double y, double z) {
  const double m = std::max(std::abs(x), std::max(std::abs(y), std::abs(z)));
  if (!(m > 0.0)) return 0.0;
  const double a = x / m, b = y / m, c = z / m;
  return m * std::sqrt(a * a + b * b + c * c);
}

vec3 vec_normalize(const vec3& v) {
  const double m = std::max(std::abs(v.x), std::max(std::abs(v.y), std::abs(v.z)));
  const vec3 s = v / m;
  return s / glm::length(s);
}

quat quat_normalize(const quat& q) {
  const double n2 = glm::dot(q, q);
  if (std::abs(n2 - 1.0) <= 4.0 * DBL_EPSILON) return q;  // unit to rounding: keep it bit for bit
  if (n2 <= DBL_MAX) {
    const double inv = 1.0 / std::sqrt(n2);
    return quat(q.w * inv, q.x * inv, q.y * inv, q.z * inv);
  }
  int e = 0;  // |q|^2 overflows (|q| itself may too): normalize at unit size
  const quat t = quat_unit_scaled(q, &e);
  const double inv = 1.0 / std::sqrt(glm::dot(t, t));
  return quat(t.w * inv, t.x * inv, t.y * inv, t.z * inv);
}

vec3 quat_rotate(const quat& q_in, const vec3& v) {
  const quat q = quat_normalize(q_in);
  const vec3 u(q.x, q.y, q.z);
  // v' = v + 2 w (u x v) + 2 u x (u x v)
  const vec3 c = glm::cross(u, v);
  return v + 2.0 * (q.w * c + glm::cross(u, c));
}

mat3 matrix_from_quat(const quat& q_in) {
  const quat q = quat_normalize(q_in);
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  mat3 R;  // R[col][row]
  R[0][0] = 1 - 2 * (y * y + z * z);
  R[0][1] = 2 * (x * y + w * z);
  R[0][2] = 2 * (x * z - w * y);
  R[1][0] = 2 * (x * y - w * z);
  R[1][1] = 1 - 2 * (x * x + z * z);
  R[1][2] = 2 * (y * z + w * x);
  R[2][0] = 2 * (x * z + w * y);
  R[2][1] = 2 * (y * z - w * x);
  R[2][2] = 1 - 2 * (x * x + y * y);
  return R;
}

quat quat_from_matrix(const mat3& R) {
  // r(i, j): row i, column j.
  auto r = [&](int i, int j) { return R[j][i]; };
  const double tr = r(0, 0) + r(1, 1) + r(2, 2);
  quat q;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + tr);  // 4w
    q = quat(0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s);
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));  // 4x
    q = quat((r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s);
  } else if (r(1, 1) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 - r(0, 0) + r(1, 1) - r(2, 2));  // 4y
    q = quat((r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s);
  } else {
    const double s = 2.0 * std::sqrt(1.0 - r(0, 0) - r(1, 1) + r(2, 2));  // 4z
    q = quat((r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s);
  }
  return quat_canonical(quat_normalize(q));
}

quat quat_from_axis_angle(const vec3& axis, double angle) {
  const vec3 a = vec_normalize(axis);
  const double s = std::sin(0.5 * angle);
  return quat(std::cos(0.5 * angle), s * a.x, s * a.y, s * a.z);
}

void axis_angle_from_quat(const quat& q_in, vec3* axis, double* angle) {
  const quat q = quat_canonical(quat_normalize(q_in));
  const vec3 v(q.x, q.y, q.z);
  const double s = safe_norm(v.x, v.y, v.z);  // no underflow for tiny angles
  *angle = 2.0 * std::atan2(s, q.w);
  *axis = s > 0.0 ? v / s : vec3(1.0, 0.0, 0.0);
}

double quat_angle(const quat& a_in, const quat& b_in) {
  // From the chord between the two unit quaternions (same hemisphere):
  // |a - b| = 2 sin(angle / 4), |a + b| = 2 cos(angle / 4). The differences of
  // nearby components are exact, so a small angle keeps its relative
  // precision; the vector part of a^-1 b carries rounding of ~1e-16 absolute.
  const quat a = quat_normalize(a_in);
  quat b = quat_normalize(b_in);
  if (glm::dot(a, b) < 0.0) b = -b;
  const quat d = a - b, s = a + b;
  return 4.0 * std::atan2(std::sqrt(glm::dot(d, d)), std::sqrt(glm::dot(s, s)));
}

}  // namespace rotkit::math
