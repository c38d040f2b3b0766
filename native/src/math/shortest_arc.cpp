#include "rotkit/math/shortest_arc.hpp"

#include <algorithm>
#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit::math {

quat quat_between(const vec3& v0, const vec3& v1) {
  const vec3 u0 = vec_normalize(v0), u1 = vec_normalize(v1);
  vec3 c = glm::cross(u0, u1);
  const double d = glm::dot(u0, u1);
  const double sin_a = glm::length(c);
  const double angle = std::atan2(sin_a, d);
  if (sin_a == 0.0 && d > 0.0) return quat(1.0, 0.0, 0.0, 0.0);
  // Exactly perpendicular to u0, so R u0 does not pick up axis error.
  c -= glm::dot(c, u0) * u0;
  if (c.x == 0.0 && c.y == 0.0 && c.z == 0.0) {
    // Exactly antiparallel: any perpendicular axis; the one least aligned with u0.
    const vec3 e = std::abs(u0.x) <= std::abs(u0.y) && std::abs(u0.x) <= std::abs(u0.z) ? vec3(1, 0, 0)
                   : std::abs(u0.y) <= std::abs(u0.z)                                   ? vec3(0, 1, 0)
                                                                                         : vec3(0, 0, 1);
    c = glm::cross(u0, e);
    c -= glm::dot(c, u0) * u0;
  }
  const vec3 axis = vec_normalize(c);
  const double s = std::sin(0.5 * angle);
  return quat(std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z);
}

void swing_twist(const quat& q_in, const vec3& axis, quat* swing, quat* twist) {
  const quat q = quat_normalize(q_in);
  const vec3 a = vec_normalize(axis);
  const double p = q.x * a.x + q.y * a.y + q.z * a.z;
  const quat tw(q.w, p * a.x, p * a.y, p * a.z);
  *twist = quat_is_nonzero(tw) ? quat_normalize(tw) : quat(1.0, 0.0, 0.0, 0.0);
  *swing = q * glm::conjugate(*twist);
}

}  // namespace rotkit::math
