#include "rotkit/math/quat.hpp"

#include <cmath>

namespace rotkit {

mat3 matrix_from_quat(const quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  mat3 R;  // R[col][row]
  R[0][0] = 1 - 2 * (y * y + z * z);
  R[0][1] = 2 * (x * y + w * z);
  R[0][2] = 2 * (x * z - w * y);
  R[1][0] = 2 * (x * y - w * z);
  R[1][1] = 1 - 2 * (x * x + z * z);
  R[1][2] = 2 * (y * z + w * x);
  R[2][0] = 2 * (x * z + w * y);
  R[2][1] = 2 * (y * z - w * x);
  R[2][2] = 1 - 2 * (x * x + y * y);
  return R;
}

quat quat_from_matrix(const mat3& R) {
  // r(i, j): row i, column j.
  auto r = [&](int i, int j) { return R[j][i]; };
  const double tr = r(0, 0) + r(1, 1) + r(2, 2);
  quat q;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + tr);  // 4w
    q = quat(0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s);
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));  // 4x
    q = quat((r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s);
  } else if (r(1, 1) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 - r(0, 0) + r(1, 1) - r(2, 2));  // 4y
    q = quat((r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s);
  } else {
    const double s = 2.0 * std::sqrt(1.0 - r(0, 0) - r(1, 1) + r(2, 2));  // 4z
    q = quat((r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s);
  }
  return quat_canonical(glm::normalize(q));
}

}  // namespace rotkit
