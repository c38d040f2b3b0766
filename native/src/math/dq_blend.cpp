#include "rotkit/math/dq_blend.hpp"

#include <algorithm>
#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit::math {

namespace {
Status cancelled() { return Status(Code::degenerate, "the blend has a zero real part (weights cancel)"); }
}  // namespace

Result<DualQuat> dq_blend(const DualQuat* dqs, const double* w, std::size_t n) {
  if (n == 0) return cancelled();
  std::size_t pivot = 0;
  double top = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (w[i] > w[pivot]) pivot = i;
    top = std::max(top, std::abs(w[i]));
  }
  if (!(top > 0.0)) return cancelled();
  // The blend does not depend on the weights' scale: bring them near 1 by a
  // power of two (exact, so ordinary weights give the same bits), so tiny or
  // huge ones neither underflow nor overflow the sums.
  const int e = std::ilogb(top);
  const quat pr = quat_normalize(dqs[pivot].real);
  quat r(0.0, 0.0, 0.0, 0.0), du(0.0, 0.0, 0.0, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    // dq_i at unit size (real part scaled by the power of two of its largest component; the
    // dual by the same), then weighted by w_i / |real|: the same terms, however large dq_i.
    int ei = 0;
    const quat t = quat_unit_scaled(dqs[i].real, &ei);
    const quat u = dqs[i].dual * std::ldexp(1.0, -ei);
    const double wi = std::ldexp(w[i], -e) / std::sqrt(glm::dot(t, t));
    const double s = glm::dot(pr, t) < 0.0 ? -wi : wi;
    r += s * t;
    du += s * u;
  }
  const DualQuat sum{r, du};
  if (!quat_is_nonzero(r)) return cancelled();
  return dq_normalize(sum);
}

}  // namespace rotkit::math
