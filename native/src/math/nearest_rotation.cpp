#include "rotkit/math/nearest_rotation.hpp"

#include <algorithm>
#include <cmath>

namespace rotkit {
namespace {

double frobenius(const mat3& m) {
  double s = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) s += m[c][r] * m[c][r];
  return std::sqrt(s);
}

}  // namespace

double orthonormality_error(const mat3& M) {
  const mat3 G = glm::transpose(M) * M;
  double e = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) e = std::max(e, std::abs(G[c][r] - (r == c ? 1.0 : 0.0)));
  return e;
}

MatrixIssue nearest_rotation(const mat3& M, mat3* R) {
  const double scale = frobenius(M);
  if (!(scale > 0.0)) return MatrixIssue::singular;
  mat3 X = M / scale;
  const double det = glm::determinant(X);
  if (det < 0.0) return MatrixIssue::reflection;
  // det of the scaled matrix vs the product of its singular values: a rank
  // deficient M has det ~ 0 relative to |M|^3.
  if (!(det > 1e-12)) return MatrixIssue::singular;
  for (int it = 0; it < 40; ++it) {
    const mat3 Xit = glm::transpose(glm::inverse(X));
    const double g = std::sqrt(frobenius(Xit) / frobenius(X));
    const mat3 next = 0.5 * (g * X + Xit / g);
    double change = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) change = std::max(change, std::abs(next[c][r] - X[c][r]));
    X = next;
    if (change < 1e-15) break;
  }
  // One unscaled step to land on the orthonormal factor to rounding.
  X = 0.5 * (X + glm::transpose(glm::inverse(X)));
  *R = X;
  return MatrixIssue::ok;
}

}  // namespace rotkit
