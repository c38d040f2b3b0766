// Shared test helpers: seeded random rotations and tolerance-aware comparisons.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "rotkit/conventions.hpp"
#include "rotkit/status.hpp"

namespace rotkit::testing {

// Uniformly distributed unit quaternion (normalized 4D Gaussian).
inline quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return glm::normalize(quat(n(rng), n(rng), n(rng), n(rng)));
}

// Largest absolute element difference of two 3x3 matrices.
inline double max_abs_diff(const mat3& a, const mat3& b) {
  double d = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

// Distance between rotations, insensitive to q vs -q.
inline double quat_distance(const quat& a, const quat& b) {
  return std::min(glm::length(a - b), glm::length(a + b));
}

// Gaussian random vector with standard deviation `scale`.
inline vec3 random_vec(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  return vec3(n(rng), n(rng), n(rng));
}

// Rotation matrix by Rodrigues' formula, written out independently of rotkit:
// R = I + sin(a) K + (1 - cos(a)) K^2 for K the cross-product matrix of unit axis.
inline mat3 rodrigues(const vec3& axis, double angle) {
  const vec3 u = axis / std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z);
  mat3 K(0.0);  // K[col][row]
  K[1][0] = -u.z;
  K[2][0] = u.y;
  K[0][1] = u.z;
  K[2][1] = -u.x;
  K[0][2] = -u.y;
  K[1][2] = u.x;
  return mat3(1.0) + std::sin(angle) * K + (1.0 - std::cos(angle)) * (K * K);
}

inline double max_abs_diff(const vec3& a, const vec3& b) {
  return std::max(std::abs(a.x - b.x), std::max(std::abs(a.y - b.y), std::abs(a.z - b.z)));
}

// The value of a Result the test expects to be ok. An error throws, which
// fails the test with its code and message.
template <class T>
T value_of(Result<T> r) {
  if (!r.ok())
    throw std::runtime_error(std::string("expected ok, got ") + code_name(r.code()) + ": " + r.message());
  return std::move(r).value();
}

}  // namespace rotkit::testing

#define EXPECT_QUAT_NEAR(a, b, tol) EXPECT_LE(::rotkit::testing::quat_distance((a), (b)), (tol))
