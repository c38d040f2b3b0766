#include "rotkit/physics/elliptic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rotkit::physics {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// RC(1, 1 + e) = atan(sqrt(e)) / sqrt(e) (e > 0), atanh(sqrt(-e)) / sqrt(-e)
// (-1 < e < 0), by its series near e = 0 (where the quotients cancel).
double rc_one(double e) {
  if (std::abs(e) < 1e-3) {
    // 1 - e/3 + e^2/5 - e^3/7 + ... ; |e|^6 / 13 < 1e-19.
    return 1.0 + e * (-1.0 / 3 + e * (1.0 / 5 + e * (-1.0 / 7 + e * (1.0 / 9 + e * (-1.0 / 11)))));
  }
  if (e > 0.0) {
    const double r = std::sqrt(e);
    return std::atan(r) / r;
  }
  const double r = std::sqrt(-e);
  return std::atanh(r) / r;
}

}  // namespace

double elliptic_k(double kp2) {
  if (!(kp2 > 0.0)) return std::numeric_limits<double>::infinity();
  double a = 1.0, b = std::sqrt(kp2);
  for (int i = 0; i < 64 && std::abs(a - b) > 2.0 * kEps * a; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return kPi / (a + b);  // pi / (2 AGM), AGM ~ (a + b) / 2
}

JacobiElliptic::JacobiElliptic(double k2, double kp2) {
  k2 = std::max(k2, 0.0);
  kp2 = std::max(kp2, 0.0);
  const double sum = k2 + kp2;
  k2_ = k2 / sum;
  kp2_ = kp2 / sum;
  if (kp2_ == 0.0) {
    K_ = std::numeric_limits<double>::infinity();
    return;
  }
  // a_0 = 1, b_0 = k', c_0 = k; a_{n+1} = (a_n + b_n) / 2, b_{n+1} = sqrt(a_n b_n),
  // c_{n+1} = (a_n - b_n) / 2, until c_N is negligible against a_N.
  double a = 1.0, b = std::sqrt(kp2_), c = std::sqrt(k2_);
  while (n_ < kMaxTerms && c > 0.5 * kEps * a) {
    const double an = 0.5 * (a + b);
    c = 0.5 * (a - b);
    complement_[n_] = b / an;
    b = std::sqrt(a * b);
    a = an;
    ratio_[n_++] = c / a;
  }
  aN_ = a;
  K_ = kPi / (2.0 * a);
}

void JacobiElliptic::sncndn_reduced(double u, double* sn, double* cn, double* dn) const {
  // phi_N = 2^N a_N u; phi_{n-1} = (phi_n + asin((c_n / a_n) sin phi_n)) / 2.
  double phi = std::ldexp(aN_ * u, n_);
  for (int n = n_; n-- > 0;) {
    const double x = ratio_[n] * std::sin(phi);
    double y;  // asin x
    if (std::abs(x) <= 0.97) {  // (asin's error there: at most 4 ulp of its argument's)
      y = std::asin(x);
    } else {
      // Near |x| = 1 (k -> 1, phi near pi/2 + j pi) asin amplifies the rounding
      // of x: 1 -+ x from the complement of the ratio and 1 -+ sin phi =
      // 2 sin^2(pi/4 -+ phi/2), each without cancellation; asin = atan2.
      const double h = std::sin(kPi / 4 - std::copysign(0.5, x) * phi);
      const double near = complement_[n] + ratio_[n] * 2.0 * h * h;  // 1 - |x|
      y = std::atan2(x, std::sqrt(near * (2.0 - near)));
    }
    phi = 0.5 * (phi + y);
  }
  *sn = std::sin(phi);
  *cn = std::cos(phi);
  *dn = std::sqrt(kp2_ + k2_ * (*cn) * (*cn));
}

void JacobiElliptic::sncndn(double u, double* sn, double* cn, double* dn) const {
  if (kp2_ == 0.0) {  // k = 1: the separatrix functions
    const double t = std::tanh(u);
    const double s = 1.0 / std::cosh(u);
    *sn = t;
    *cn = s;
    *dn = s;
    return;
  }
  // u = 2 j K + r with r in [-K, K): sn, cn change sign with j, dn does not.
  const double j = std::floor((u + K_) / (2.0 * K_));
  const double r = u - 2.0 * K_ * j;
  sncndn_reduced(r, sn, cn, dn);
  if (std::fmod(j, 2.0) != 0.0) {
    *sn = -*sn;
    *cn = -*cn;
  }
}

double carlson_rf(double x, double y, double z) {
  // Duplication x <- (x + lambda) / 4 (the same for y, z) until the three agree
  // to ~1e-3 relative, then Carlson's fifth-order series (error ~ 1e-3^6).
  const double A0 = (x + y + z) / 3.0;
  const double dx0 = A0 - x, dy0 = A0 - y;
  double A = A0, Q = std::max({std::abs(A0 - x), std::abs(A0 - y), std::abs(A0 - z)}) * 1e3;
  double f = 1.0;  // 4^-m
  for (int m = 0; m < 100 && f * Q >= std::abs(A); ++m) {
    const double sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z);
    const double lam = sx * sy + sx * sz + sy * sz;
    x = 0.25 * (x + lam);
    y = 0.25 * (y + lam);
    z = 0.25 * (z + lam);
    A = 0.25 * (A + lam);
    f *= 0.25;
  }
  const double X = dx0 * f / A, Y = dy0 * f / A, Z = -(X + Y);
  const double E2 = X * Y - Z * Z, E3 = X * Y * Z;
  return (1.0 - E2 / 10.0 + E3 / 14.0 + E2 * E2 / 24.0 - 3.0 * E2 * E3 / 44.0) / std::sqrt(A);
}

double carlson_rj(double x, double y, double z, double p) {
  const double A0 = (x + y + z + 2.0 * p) / 5.0;
  const double dx0 = A0 - x, dy0 = A0 - y, dz0 = A0 - z;
  const double delta = (p - x) * (p - y) * (p - z);
  double A = A0;
  const double Q = std::max({std::abs(dx0), std::abs(dy0), std::abs(dz0), std::abs(A0 - p)}) * 1e3;
  double f = 1.0;    // 4^-m
  double f3 = 1.0;   // 4^-3m
  double sum = 0.0;  // sum_m 4^-m RC(1, 1 + e_m) / d_m
  for (int m = 0; m < 100 && f * Q >= std::abs(A); ++m) {
    const double sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z), sp = std::sqrt(p);
    const double lam = sx * sy + sx * sz + sy * sz;
    const double d = (sp + sx) * (sp + sy) * (sp + sz);
    const double e = f3 * delta / (d * d);
    sum += f * rc_one(e) / d;
    x = 0.25 * (x + lam);
    y = 0.25 * (y + lam);
    z = 0.25 * (z + lam);
    p = 0.25 * (p + lam);
    A = 0.25 * (A + lam);
    f *= 0.25;
    f3 *= 1.0 / 64.0;
  }
  const double X = dx0 * f / A, Y = dy0 * f / A, Z = dz0 * f / A, P = -0.5 * (X + Y + Z);
  const double XYZ = X * Y * Z;
  const double E2 = X * Y + X * Z + Y * Z - 3.0 * P * P;
  const double E3 = XYZ + 2.0 * E2 * P + 4.0 * P * P * P;
  const double E4 = (2.0 * XYZ + E2 * P + 3.0 * P * P * P) * P;
  const double E5 = XYZ * P * P;
  const double series = 1.0 - 3.0 * E2 / 14.0 + E3 / 6.0 + 9.0 * E2 * E2 / 88.0 - 3.0 * E4 / 22.0 -
                        9.0 * E2 * E3 / 52.0 + 3.0 * E5 / 26.0;
  return f * series / (A * std::sqrt(A)) + 6.0 * sum;
}

}  // namespace rotkit::physics
