// Small-angle-safe trigonometric ratios (series near 0, never sin(x)/x at tiny x).
#pragma once

namespace rotkit::math {

// sin(x) / x, 1 at x = 0 (Taylor series for |x| < 1e-3: error < 1e-20).
double sinc(double x);

// sin(t h) / sin(h) for h in [0, pi/2 + small]: t at h = 0, smooth in h.
double sin_ratio(double t, double h);

// atan2(s, c) / s for s >= 0: the factor that maps the vector part of a
// quaternion (s = its length, c = w) to its log. 1 / c at s = 0 when c > 0.
double atan2_over(double s, double c);

}  // namespace rotkit::math
