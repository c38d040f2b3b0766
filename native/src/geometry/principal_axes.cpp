#include "rotkit/geometry/principal_axes.hpp"

#include <algorithm>
#include <limits>

#include "rotkit/math/diagonalize.hpp"
#include "rotkit/math/quat.hpp"

namespace rotkit {

PrincipalAxes principal_axes(const double* points, const double* weights, std::size_t n) {
  PrincipalAxes out;
  // Two passes: the mean first, then the covariance of centred points, so a
  // cloud far from the origin keeps its precision.
  double wsum = 0.0;
  vec3 sum(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    sum += w * vec3_from(points + 3 * i);
    wsum += w;
  }
  out.center = sum / wsum;

  mat3 cov(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    const vec3 d = vec3_from(points + 3 * i) - out.center;
    cov += w * glm::outerProduct(d, d);
  }
  cov /= wsum;

  const Eigen3 eig = diagonalize(cov);
  out.orientation = eig.orientation;
  out.variances = eig.values;

  const mat3 R = matrix_from_quat(eig.orientation);
  const mat3 Rt = glm::transpose(R);
  vec3 lo(std::numeric_limits<double>::infinity());
  vec3 hi(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    const vec3 local = Rt * (vec3_from(points + 3 * i) - out.center);
    lo = glm::min(lo, local);
    hi = glm::max(hi, local);
  }
  out.box_size = hi - lo;
  out.box_center = out.center + R * (0.5 * (lo + hi));
  return out;
}

}  // namespace rotkit
