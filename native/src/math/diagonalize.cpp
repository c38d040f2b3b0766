#include "rotkit/math/diagonalize.hpp"

#include <algorithm>
#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit {
namespace {

constexpr int kMaxRotations = 64;
constexpr double kPi = 3.14159265358979323846;

// D = R^T S R for R = matrix_from_quat(q).
mat3 rotate_into_frame(const mat3& S, const quat& q) {
  const mat3 R = matrix_from_quat(q);
  return glm::transpose(R) * S * R;
}

}  // namespace

Eigen3 diagonalize(const mat3& S_in) {
  const mat3 S = 0.5 * (S_in + glm::transpose(S_in));
  double scale = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) scale = std::max(scale, std::abs(S[c][r]));

  Eigen3 out;
  quat q(1.0, 0.0, 0.0, 0.0);
  int rotations = 0;
  if (scale > 0.0) {
    for (; rotations < kMaxRotations; ++rotations) {
      const mat3 D = rotate_into_frame(S, q);
      // Off-diagonal element paired with each rotation axis k: D(k1, k2).
      const double off[3] = {D[2][1], D[0][2], D[1][0]};
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(off[i]) > std::abs(off[k])) k = i;
      // Stopping rule: the largest off-diagonal is at rounding level of S.
      if (std::abs(off[k]) <= 1e-17 * scale) break;
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const double a = D[k1][k1], d = D[k2][k2], b = off[k];
      // Rotation by phi about axis k zeroes D(k1, k2) when tan(2 phi) = 2b / (a - d).
      // atan2 avoids the half-angle cancellation of sqrt((1 - cos) / 2).
      double phi = 0.5 * std::atan2(2.0 * b, a - d);
      if (phi > 0.25 * kPi) phi -= 0.5 * kPi;
      if (phi < -0.25 * kPi) phi += 0.5 * kPi;
      const double s = std::sin(0.5 * phi);
      if (s == 0.0) break;
      quat jr(std::cos(0.5 * phi), 0.0, 0.0, 0.0);
      jr[k] = s;  // glm::dquat operator[] indexes x, y, z, w
      q = glm::normalize(q * jr);
    }
  }

  // Sort axes by eigenvalue, descending, keeping the frame right-handed.
  const mat3 D = rotate_into_frame(S, q);
  const mat3 R = matrix_from_quat(q);
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return D[i][i] > D[j][j]; });
  mat3 P;
  for (int c = 0; c < 3; ++c) P[c] = R[order[c]];
  if (glm::determinant(P) < 0.0) P[2] = -P[2];
  out.orientation = quat_from_matrix(P);
  const mat3 Dsorted = rotate_into_frame(S, out.orientation);
  out.values = vec3(Dsorted[0][0], Dsorted[1][1], Dsorted[2][2]);
  out.sweeps = rotations;
  return out;
}

}  // namespace rotkit
