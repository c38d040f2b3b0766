#include "rotkit/math/matrix_convert.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"

namespace rotkit::math {

Result<quat> quat_from_matrix_any(const mat3& M) {
  if (orthonormality_error(M) <= kOrthonormalTolerance) {
    if (glm::determinant(M) < 0.0) return Status(Code::reflection);
    return quat_from_matrix(M);
  }
  const Result<mat3> R = nearest_rotation(M);
  if (!R.ok()) return R.status();
  return quat_from_matrix(*R);
}

Status check_affine(const mat4& M) {
  // Row 3 is M[c][3].
  if (std::abs(M[0][3]) > 1e-12 || std::abs(M[1][3]) > 1e-12 || std::abs(M[2][3]) > 1e-12 ||
      std::abs(M[3][3] - 1.0) > 1e-12)
    return Status(Code::not_affine);
  return Status();
}

Result<DualQuat> dq_from_matrix(const mat4& M) {
  Status affine = check_affine(M);
  if (!affine.ok()) return affine;
  const Result<quat> q = quat_from_matrix_any(mat3(M));
  if (!q.ok()) return q.status();
  return dq_from_transform(*q, vec3(M[3]));
}

mat4 matrix_from_dq(const DualQuat& d_in) {
  const DualQuat d = dq_normalize(d_in);
  const mat3 R = matrix_from_quat(d.real);
  mat4 M(R);
  const vec3 t = dq_translation(d);
  M[3] = glm::dvec4(t, 1.0);
  return M;
}

}  // namespace rotkit::math
