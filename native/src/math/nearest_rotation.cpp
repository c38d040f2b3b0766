#include "rotkit/math/nearest_rotation.hpp"

#include <algorithm>
#include <cmath>

namespace rotkit::math {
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

namespace {

// det X (|X|_F = 1), or singular or reflection: a QR factorization
// with column pivoting (Gram-Schmidt, each projection taken twice), det X =
// sign * r11 r22 r33. |r33| is within a small factor of the smallest singular
// value and known to a few ulps of r11, so its sign is reliable while |r33| is
// well above that. (The determinant from cofactors carries an error of a few
// ulps of |X|^3 = 1, so a threshold on it must sit far above 1e-16, and then
// rejects well-conditioned matrices with one large scale: diag(1e7, 1, 1)
// scaled to |X|_F = 1 has det X = 1e-14.)
Result<double> rank_and_sign(const mat3& X) {
  vec3 c[3] = {X[0], X[1], X[2]};
  bool flip = false;
  auto pivot = [&](int from) {
    int best = from;
    for (int j = from + 1; j < 3; ++j)
      if (glm::dot(c[j], c[j]) > glm::dot(c[best], c[best])) best = j;
    if (best != from) {
      std::swap(c[from], c[best]);
      flip = !flip;
    }
  };
  pivot(0);
  const double r11 = glm::length(c[0]);
  if (!(r11 > 0.0)) return Status(Code::singular);
  const vec3 q1 = c[0] / r11;
  for (int j = 1; j < 3; ++j)
    for (int pass = 0; pass < 2; ++pass) c[j] -= glm::dot(q1, c[j]) * q1;
  pivot(1);
  const double r22 = glm::length(c[1]);
  if (!(r22 > 1e-13 * r11)) return Status(Code::singular);
  const vec3 q2 = c[1] / r22;
  for (int pass = 0; pass < 2; ++pass) c[2] -= glm::dot(q2, c[2]) * q2 + glm::dot(q1, c[2]) * q1;
  const double r33 = glm::dot(glm::cross(q1, q2), c[2]);
  // Rank below 3 to working precision (cond >~ 1e13): the sign is noise.
  if (!(std::abs(r33) > 1e-13 * r11)) return Status(Code::singular);
  const double det = (flip ? -1.0 : 1.0) * r11 * r22 * r33;
  if (det < 0.0) return Status(Code::reflection);
  return det;
}

// det(X) X^-T, column by column.
mat3 cofactors(const mat3& X) { return mat3(glm::cross(X[1], X[2]), glm::cross(X[2], X[0]), glm::cross(X[0], X[1])); }

}  // namespace

Result<mat3> nearest_rotation(const mat3& M) {
  // Scaled by the largest entry first: |M|_F itself overflows past ~1e154
  // and underflows below ~1e-154.
  double top = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) top = std::max(top, std::abs(M[c][r]));
  if (!(top > 0.0) || !std::isfinite(top)) return Status(Code::singular);
  mat3 X = M / top;
  X /= frobenius(X);
  const Result<double> checked = rank_and_sign(X);
  if (!checked.ok()) return checked.status();
  const double det = *checked;
  for (int it = 0; it < 40; ++it) {
    // The first step with the determinant whose sign is known (the cofactor
    // one can have the wrong sign when X is ill-conditioned); after it the
    // condition number is about sqrt(cond X) / 2 and falls each step, and the
    // cofactor determinant is reliable.
    const mat3 Xit = it == 0 ? cofactors(X) / det : glm::transpose(glm::inverse(X));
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
  return X;
}

}  // namespace rotkit::math
