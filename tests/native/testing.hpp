// Shared test helpers: seeded random rotations and tolerance-aware comparisons.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rotkit/conventions.hpp"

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

}  // namespace rotkit::testing

#define EXPECT_QUAT_NEAR(a, b, tol) EXPECT_LE(::rotkit::testing::quat_distance((a), (b)), (tol))
