#include "rotkit/math/series.hpp"

#include <cmath>

namespace rotkit::math {

double sinc(double x) {
  const double x2 = x * x;
  if (std::abs(x) < 1e-3) return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0);
  return std::sin(x) / x;
}

double sin_ratio(double t, double h) { return t * sinc(t * h) / sinc(h); }

double atan2_over(double s, double c) {
  // For s <= 1e-3 |c| with c > 0: atan(s/c)/s = (1/c)(1 - r^2/3 + r^4/5), r = s/c.
  if (c > 0.0 && s <= 1e-3 * c) {
    const double r = s / c, r2 = r * r;
    return (1.0 - r2 * (1.0 / 3.0 - r2 / 5.0)) / c;
  }
  return std::atan2(s, c) / s;
}

}  // namespace rotkit::math
