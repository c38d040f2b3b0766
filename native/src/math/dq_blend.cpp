#include "rotkit/math/dq_blend.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit {

bool dq_blend(const DualQuat* dqs, const double* w, std::size_t n, DualQuat* out) {
  if (n == 0) return false;
  std::size_t pivot = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (w[i] > w[pivot]) pivot = i;
  const quat pr = quat_normalize(dqs[pivot].real);
  quat r(0.0, 0.0, 0.0, 0.0), du(0.0, 0.0, 0.0, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double inv = 1.0 / std::sqrt(glm::dot(dqs[i].real, dqs[i].real));
    const double s = glm::dot(pr, dqs[i].real) < 0.0 ? -w[i] * inv : w[i] * inv;
    r += s * dqs[i].real;
    du += s * dqs[i].dual;
  }
  const DualQuat sum{r, du};
  if (!quat_is_nonzero(r)) return false;
  *out = dq_normalize(sum);
  return true;
}

}  // namespace rotkit
