#include "rotkit/math/slerp.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "rotkit/math/series.hpp"

namespace rotkit::math {

quat quat_slerp(const quat& a_in, const quat& b_in, double t) {
  const quat a = quat_normalize(a_in);
  quat b = quat_normalize(b_in);
  if (glm::dot(a, b) < 0.0) b = -b;
  if (t == 0.0) return a;
  if (t == 1.0) return b;
  // Half the 4D angle between a and b, from chord lengths (no acos).
  const double h = std::atan2(glm::length(a - b), glm::length(a + b));
  const double theta = 2.0 * h;  // 4D angle, in [0, pi/2]
  const double wa = sin_ratio(1.0 - t, theta), wb = sin_ratio(t, theta);
  return quat_normalize(quat(wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z));
}

quat quat_nlerp(const quat& a_in, const quat& b_in, double t) {
  const quat a = quat_normalize(a_in);
  quat b = quat_normalize(b_in);
  if (glm::dot(a, b) < 0.0) b = -b;
  if (t == 0.0) return a;
  if (t == 1.0) return b;
  const double u = 1.0 - t;
  return quat_normalize(quat(u * a.w + t * b.w, u * a.x + t * b.x, u * a.y + t * b.y, u * a.z + t * b.z));
}

void quat_continuity(quat* q, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i)
    if (glm::dot(q[i - 1], q[i]) < 0.0) q[i] = -q[i];
}

}  // namespace rotkit::math
