#include "rotkit/math/sclerp.hpp"

#include "rotkit/math/screw.hpp"

namespace rotkit::math {

DualQuat dq_sclerp(const DualQuat& a_in, const DualQuat& b_in, double t) {
  const DualQuat a = dq_normalize(a_in);
  DualQuat b = dq_normalize(b_in);
  if (glm::dot(a.real, b.real) < 0.0) b = {-b.real, -b.dual};
  if (t == 0.0) return a;
  if (t == 1.0) return b;
  return dq_mul(a, dq_pow(dq_mul(dq_conj(a), b), t));
}

}  // namespace rotkit::math
