#include "rotkit/math/dualquat.hpp"

#include <cfloat>
#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit::math {

DualQuat dq_from_transform(const quat& q_in, const vec3& t) {
  const quat q = quat_normalize(q_in);
  return {q, 0.5 * (quat(0.0, t.x, t.y, t.z) * q)};
}

DualQuat dq_normalize(const DualQuat& d) {
  const double n2 = glm::dot(d.real, d.real);
  const double rd = glm::dot(d.real, d.dual);
  // Unit to rounding already: keep it bit for bit (exact ScLERP endpoints).
  if (std::abs(n2 - 1.0) <= 4.0 * DBL_EPSILON && std::abs(rd) <= 4.0 * DBL_EPSILON * std::sqrt(glm::dot(d.dual, d.dual)))
    return d;
  if (!(n2 <= DBL_MAX)) {  // |real|^2 overflows: the same transform at unit size
    int e = 0;
    quat_unit_scaled(d.real, &e);
    return dq_normalize({d.real * std::ldexp(1.0, -e), d.dual * std::ldexp(1.0, -e)});
  }
  const double n = std::sqrt(n2);
  const quat r = d.real / n;
  quat du = d.dual / n;
  du -= glm::dot(r, du) * r;
  return {r, du};
}

vec3 dq_translation(const DualQuat& d) {
  const quat t = 2.0 * (d.dual * glm::conjugate(d.real));
  return vec3(t.x, t.y, t.z);
}

vec3 dq_apply(const DualQuat& d_in, const vec3& p) {
  const DualQuat d = dq_normalize(d_in);
  return quat_rotate(d.real, p) + dq_translation(d);
}

}  // namespace rotkit::math
