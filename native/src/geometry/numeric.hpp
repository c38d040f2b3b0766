// Small numeric helpers shared by the geometry sources compiled for the
// baseline instruction set (not the per-ISA mass kernels, whose inline copies
// must not mix with these). Private to src/geometry.
#pragma once

#include <algorithm>
#include <cmath>

#include "rotkit/conventions.hpp"

namespace rotkit::geometry {
namespace detail {

// Neumaier's compensated sum (Kahan-Babuska).
struct Neumaier {
  double sum = 0.0, comp = 0.0;
  void add(double x) {
    const double t = sum + x;
    comp += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + comp; }
};

// e with max(v) < 2^e (0 for a zero vector); v >= 0 and finite.
inline int binary_exponent(const vec3& v) {
  int e = 0;
  std::frexp(std::max({v.x, v.y, v.z}), &e);
  return e;
}

// Multiplication by 2^k, k in [-1074, 2046]: exact unless the result under-
// or overflows. 2^k is one factor or, beyond the largest double, two (two
// multiplications are cheaper than std::ldexp in the passes over the points).
struct Pow2 {
  double a = 1.0, b = 1.0;
  explicit Pow2(int k) {
    if (k > 1023) {
      a = std::ldexp(1.0, k / 2);
      b = std::ldexp(1.0, k - k / 2);
    } else {
      a = std::ldexp(1.0, k);
    }
  }
  double operator()(double x) const { return x * a * b; }
  vec3 operator()(const vec3& v) const { return v * a * b; }
};

}  // namespace detail
}  // namespace rotkit::geometry
