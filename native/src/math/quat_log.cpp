#include "rotkit/math/quat_log.hpp"

#include <cfloat>
#include <cmath>

#include "rotkit/math/quat.hpp"
#include "rotkit/math/series.hpp"

namespace rotkit::math {

quat quat_log(const quat& q_in) {
  // At unit size (an exact power of two) where |q| itself would overflow: ln|q| = ln|t| + e ln 2,
  // and the vector part is scale-free.
  int e = 0;
  const bool huge = !(glm::dot(q_in, q_in) <= DBL_MAX);
  const quat q = huge ? quat_unit_scaled(q_in, &e) : q_in;
  const double s = safe_norm(q.x, q.y, q.z);  // no underflow for tiny vector parts
  const double n = safe_norm(safe_norm(q.w, q.x, 0.0), q.y, q.z);
  const double a = std::log(n) + e * 0.69314718055994530942;
  if (s == 0.0) return q.w >= 0.0 ? quat(a, 0.0, 0.0, 0.0) : quat(a, 3.14159265358979323846, 0.0, 0.0);
  const double f = atan2_over(s, q.w);  // atan2(s, w) / s, scale-free in (s, w)
  return quat(a, f * q.x, f * q.y, f * q.z);
}

quat quat_exp(const quat& p) {
  const double s = safe_norm(p.x, p.y, p.z);  // no overflow for huge vector parts
  const double e = std::exp(p.w);
  const double f = e * sinc(s);
  return quat(e * std::cos(s), f * p.x, f * p.y, f * p.z);
}

}  // namespace rotkit::math
