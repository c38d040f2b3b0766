#include "rotkit/math/diagonalize.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit::math {
namespace {

constexpr int kMaxRotations = 64;

// Quaternion of the signed permutation whose columns are e_order[0..2], with
// the last column negated when that permutation is odd (so det = +1).
quat permutation_quat(const int order[3]) {
  // Index the 6 permutations by (first, second): 3 * first + second.
  static const std::array<quat, 9> table = [] {
    std::array<quat, 9> t{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        if (a == b) continue;
        mat3 P(0.0);
        P[0][a] = 1.0;
        P[1][b] = 1.0;
        P[2][3 - a - b] = 1.0;
        if (glm::determinant(P) < 0.0) P[2] = -P[2];
        t[3 * a + b] = quat_from_matrix(P);
      }
    return t;
  }();
  return table[3 * order[0] + order[1]];
}

}  // namespace

Eigen3 diagonalize(const mat3& S_in) {
  // Taken at unit size by a power of two (exact: no bits change), so entries
  // near the double range neither overflow in S + S^T and a - d nor lose the
  // eigenvalues; scaled back at the end.
  double top = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) top = std::max(top, std::abs(S_in[c][r]));
  const int e = top > 0.0 && std::isfinite(top) ? std::ilogb(top) : 0;
  mat3 U;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) U[c][r] = std::ldexp(S_in[c][r], -e);
  const mat3 S = 0.5 * (U + glm::transpose(U));
  double scale = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) scale = std::max(scale, std::abs(S[c][r]));

  Eigen3 out;
  quat q(1.0, 0.0, 0.0, 0.0);
  int rotations = 0;
  // D = R(q)^T S R(q), kept up to date by each Jacobi rotation (symmetric,
  // d[i][j] = D(i, j)) instead of being recomputed from q.
  double d[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d[i][j] = S[j][i];
  if (scale > 0.0) {
    for (; rotations < kMaxRotations; ++rotations) {
      // Off-diagonal element paired with each rotation axis k: D(k1, k2).
      const double off[3] = {d[1][2], d[2][0], d[0][1]};
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(off[i]) > std::abs(off[k])) k = i;
      // Stopping rule: the largest off-diagonal is at rounding level of S.
      if (std::abs(off[k]) <= 1e-17 * scale) break;
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const double a = d[k1][k1], dd = d[k2][k2], b = off[k];
      // Rotation by phi about axis k zeroes D(k1, k2) when tan(2 phi) = 2b / (a - d):
      // t = tan(phi) is the smaller root of t^2 + 2 theta t - 1 = 0 (|phi| <= pi/4).
      const double theta = (a - dd) / (2.0 * b);
      const double t = std::abs(theta) > 1e150 ? 0.5 / theta
                                               : 1.0 / (theta + std::copysign(std::sqrt(theta * theta + 1.0), theta));
      double c, s, ch, sh;
      if (std::abs(t) < 1e-8) {
        // Final, tiny rotations: cos = 1 - O(t^2) is 1 in double; no square roots.
        c = 1.0;
        s = t;
        ch = 1.0;
        sh = 0.5 * t;
      } else {
        c = 1.0 / std::sqrt(t * t + 1.0);
        s = t * c;
        // Half angle for the quaternion without the cancellation of sqrt((1 - c) / 2):
        // cos(phi/2) = sqrt((1 + c) / 2) >= 0.92, sin(phi/2) = sin(phi) / (2 cos(phi/2)).
        ch = std::sqrt(0.5 * (1.0 + c));
        sh = s / (2.0 * ch);
      }
      // q = q * (ch + sh e_k), written out (the rotation has one vector component);
      // q stays unit to rounding and is normalized once at the end.
      const quat p = q;
      switch (k) {
        case 0: q = quat(ch * p.w - sh * p.x, ch * p.x + sh * p.w, ch * p.y + sh * p.z, ch * p.z - sh * p.y); break;
        case 1: q = quat(ch * p.w - sh * p.y, ch * p.x - sh * p.z, ch * p.y + sh * p.w, ch * p.z + sh * p.x); break;
        default: q = quat(ch * p.w - sh * p.z, ch * p.x + sh * p.y, ch * p.y - sh * p.x, ch * p.z + sh * p.w); break;
      }
      // D' = J^T D J, J the rotation about axis k (in the (k1, k2) plane).
      const double dk1 = d[k][k1], dk2 = d[k][k2];
      const double nk1 = c * dk1 + s * dk2, nk2 = -s * dk1 + c * dk2;
      d[k1][k1] = c * c * a + 2.0 * c * s * b + s * s * dd;
      d[k2][k2] = s * s * a - 2.0 * c * s * b + c * c * dd;
      d[k1][k2] = d[k2][k1] = 0.0;
      d[k][k1] = d[k1][k] = nk1;
      d[k][k2] = d[k2][k] = nk2;
    }
  }

  // Sort axes by eigenvalue, descending, keeping the frame right-handed: R' =
  // R P for a signed permutation P (det +1), i.e. q' = q p with p exact.
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return d[i][i] > d[j][j]; });
  out.orientation = quat_canonical(quat_normalize(q * permutation_quat(order)));
  for (int i = 0; i < 3; ++i) out.values[i] = std::ldexp(d[order[i]][order[i]], e);
  out.sweeps = rotations;
  return out;
}

}  // namespace rotkit::math
