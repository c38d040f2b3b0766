#include "rotkit/math/quat_log.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "rotkit/math/series.hpp"

namespace rotkit {

quat quat_log(const quat& q) {
  const double s = safe_norm(q.x, q.y, q.z);  // no underflow for tiny vector parts
  const double n = safe_norm(safe_norm(q.w, q.x, 0.0), q.y, q.z);
  const double a = std::log(n);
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

}  // namespace rotkit
