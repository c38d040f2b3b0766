#include "rotkit/geometry/principal_axes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "numeric.hpp"
#include "rotkit/math/diagonalize.hpp"
#include "rotkit/math/quat.hpp"

namespace rotkit::geometry {
namespace {

using detail::binary_exponent;
using detail::Neumaier;
using detail::Pow2;

// K sums over the points, terms(i, t) adding point i's terms to t[0..K): plain
// sums over blocks of kBlock points (cheap), compensated across the blocks, so
// the rounding error is that of kBlock additions however many points there are.
constexpr std::size_t kBlock = 64;

template <int K, class Terms>
std::array<double, K> block_sums(std::size_t n, const Terms& terms) {
  Neumaier total[K];
  for (std::size_t start = 0; start < n; start += kBlock) {
    double t[K] = {};
    const std::size_t end = std::min(n, start + kBlock);
    for (std::size_t i = start; i < end; ++i) terms(i, t);
    for (int k = 0; k < K; ++k) total[k].add(t[k]);
  }
  std::array<double, K> out;
  for (int k = 0; k < K; ++k) out[k] = total[k].value();
  return out;
}

}  // namespace

Result<PrincipalAxes> principal_axes(const double* points, const double* weights, std::size_t n, double tol) {
  if (n == 0) return Status(Code::invalid_argument, "no points");
  if (!(tol >= 0.0 && tol < 1.0))
    return Status(Code::invalid_argument, "argument 'tol' must be in [0, 1), got " + std::to_string(tol));
  if (weights) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (weights[i] < 0.0)
        return Status(Code::invalid_argument,
                      "argument 'weights' has a negative value at " + std::to_string(i));
      sum += weights[i];
    }
    if (!(sum > 0.0)) return Status(Code::invalid_argument, "argument 'weights' sums to zero");
  }
  // No axis at all: one point, or every point (that counts) at the same position. Exact
  // comparisons: distinct points always give a positive variance (the sums below run at unit size).
  if (n == 1) return Status(Code::invalid_argument, "a single point: no axis is defined (needs points that span a line)");
  {
    const double* first = nullptr;
    bool coincide = true;
    std::size_t counted = 0;
    for (std::size_t i = 0; i < n && coincide; ++i) {
      if (weights && weights[i] == 0.0) continue;
      const double* p = points + 3 * i;
      ++counted;
      if (!first) first = p;
      else coincide = p[0] == first[0] && p[1] == first[1] && p[2] == first[2];
    }
    if (coincide)
      return Status(Code::invalid_argument,
                    counted == 1 ? std::string("only one point has a positive weight: no axis is defined")
                                 : "all " + std::to_string(counted) + " points" + (weights ? " of positive weight" : "") +
                                       " are at the same position: no axis is defined");
  }
  PrincipalAxes out;
  // Deviations from a provisional center, the bounding-box center, at unit
  // size: a plain sum of raw coordinates far from the origin loses the digits
  // of the spread (1e5 points at 1e8 put the mean 70 ulp off), and products of
  // raw deviations overflow for a spread above ~1e154 (underflow below
  // ~1e-154), which made the orientation NaN though it does not depend on the
  // scale. The scale is a power of two, so exact; halves first, so that the
  // center cannot overflow (nor the deviations from it). The weights get a
  // power of two of their own (only their ratios matter).
  vec3 lo(std::numeric_limits<double>::infinity());
  vec3 hi(-std::numeric_limits<double>::infinity());
  double wmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const vec3 p = vec3_from(points + 3 * i);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    if (weights) wmax = std::max(wmax, weights[i]);
  }
  const vec3 ref = 0.5 * lo + 0.5 * hi;
  int e = binary_exponent(glm::max(hi - ref, ref - lo));
  if (e >= -100 && e <= 100) e = 0;  // ordinary sizes: nothing under- or overflows; no multiplications
  const Pow2 unit(-e), back(e);
  int ew = 0;
  if (weights) std::frexp(wmax, &ew);
  const Pow2 ws(-ew);
  // Deviation of point i from ref, at unit size (|d| < 1 per axis).
  const auto dev = [&](std::size_t i) {
    const vec3 d = vec3_from(points + 3 * i) - ref;
    return e ? unit(d) : d;
  };
  const auto weight = [&](std::size_t i) { return weights ? ws(weights[i]) : 1.0; };

  // The mean deviation first, then the covariance about it (not
  // E[d d^T] - m m^T, which cancels).
  const std::array<double, 4> m = block_sums<4>(n, [&](std::size_t i, double* t) {
    const double w = weight(i);
    const vec3 d = dev(i);
    t[0] += w;
    t[1] += w * d.x;
    t[2] += w * d.y;
    t[3] += w * d.z;
  });
  const double W = m[0];
  const vec3 mean = vec3(m[1], m[2], m[3]) / W;
  out.center = ref + back(mean);

  const std::array<double, 6> c = block_sums<6>(n, [&](std::size_t i, double* t) {
    const double w = weight(i);
    const vec3 d = dev(i) - mean;
    const vec3 wd = w * d;
    t[0] += wd.x * d.x;
    t[1] += wd.y * d.y;
    t[2] += wd.z * d.z;
    t[3] += wd.x * d.y;
    t[4] += wd.y * d.z;
    t[5] += wd.z * d.x;
  });
  mat3 cov;
  cov[0][0] = c[0] / W;
  cov[1][1] = c[1] / W;
  cov[2][2] = c[2] / W;
  cov[0][1] = cov[1][0] = c[3] / W;
  cov[1][2] = cov[2][1] = c[4] / W;
  cov[2][0] = cov[0][2] = c[5] / W;

  const math::Eigen3 eig = math::diagonalize(cov);
  out.orientation = eig.orientation;
  // Which axes the points determine, from the variances at unit size (finite even where the
  // variances in length^2 overflow). Descending, the largest positive (the points differ).
  {
    const double l0 = eig.values.x, l1 = eig.values.y, l2 = eig.values.z, t = tol * l0;
    if (!(l0 > 0.0))
      return Status(Code::invalid_argument,
                    "the points are at the same position to working precision: no axis is defined");
    const bool gap01 = l0 - l1 > t, gap12 = l1 - l2 > t;
    out.defined = {gap01, gap01 && gap12, gap12};
    out.dimension = l1 <= t ? 1 : l2 <= t ? 2 : 3;
  }
  // Back to length^2: inf where the variance itself is beyond the doubles.
  out.variances = vec3(std::ldexp(eig.values.x, 2 * e), std::ldexp(eig.values.y, 2 * e),
                       std::ldexp(eig.values.z, 2 * e));

  // The box of all points (whatever their weight), about ref.
  const mat3 R = math::matrix_from_quat(eig.orientation);
  const mat3 Rt = glm::transpose(R);
  vec3 blo(std::numeric_limits<double>::infinity());
  vec3 bhi(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    const vec3 local = Rt * dev(i);
    blo = glm::min(blo, local);
    bhi = glm::max(bhi, local);
  }
  out.box_size = back(bhi - blo);
  out.box_center = ref + back(R * (0.5 * (blo + bhi)));
  return out;
}

}  // namespace rotkit::geometry
