#include "rotkit/math/matrix_convert.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit {

MatrixIssue quat_from_matrix_any(const mat3& M, quat* q) {
  if (orthonormality_error(M) <= kOrthonormalTolerance) {
    if (glm::determinant(M) < 0.0) return MatrixIssue::reflection;
    *q = quat_from_matrix(M);
    return MatrixIssue::ok;
  }
  mat3 R;
  const MatrixIssue issue = nearest_rotation(M, &R);
  if (issue == MatrixIssue::ok) *q = quat_from_matrix(R);
  return issue;
}

AffineIssue check_affine(const mat4& M) {
  // Row 3 is M[c][3].
  if (std::abs(M[0][3]) > 1e-12 || std::abs(M[1][3]) > 1e-12 || std::abs(M[2][3]) > 1e-12 ||
      std::abs(M[3][3] - 1.0) > 1e-12)
    return AffineIssue::not_affine;
  return AffineIssue::ok;
}

AffineIssue dq_from_matrix(const mat4& M, DualQuat* d) {
  const AffineIssue a = check_affine(M);
  if (a != AffineIssue::ok) return a;
  quat q;
  switch (quat_from_matrix_any(mat3(M), &q)) {
    case MatrixIssue::singular: return AffineIssue::singular;
    case MatrixIssue::reflection: return AffineIssue::reflection;
    case MatrixIssue::ok: break;
  }
  *d = dq_from_transform(q, vec3(M[3]));
  return AffineIssue::ok;
}

mat4 matrix_from_dq(const DualQuat& d_in) {
  const DualQuat d = dq_normalize(d_in);
  const mat3 R = matrix_from_quat(d.real);
  mat4 M(R);
  const vec3 t = dq_translation(d);
  M[3] = glm::dvec4(t, 1.0);
  return M;
}

}  // namespace rotkit
