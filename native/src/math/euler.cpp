#include "rotkit/math/euler.hpp"

#include <cmath>

#include "rotkit/math/quat.hpp"
#include "rotkit/parallel.hpp"

namespace rotkit::math {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Axes in the order they are applied (first, second, third) and whether that
// permutation of (x, y, z) is odd (odd orders negate the angles of the even
// formula). XYZ, YZX, ZXY are cyclic (even).
struct OrderInfo {
  int i, j, k;
  bool odd;
};

OrderInfo info(EulerOrder o) {
  switch (o) {
    case EulerOrder::xyz:
      return {0, 1, 2, false};
    case EulerOrder::xzy:
      return {0, 2, 1, true};
    case EulerOrder::yxz:
      return {1, 0, 2, true};
    case EulerOrder::yzx:
      return {1, 2, 0, false};
    case EulerOrder::zxy:
      return {2, 0, 1, false};
    case EulerOrder::zyx:
      return {2, 1, 0, true};
  }
  return {0, 1, 2, false};
}

quat axis_quat(int axis, double angle) {
  double s, c;
  ::sincos(0.5 * angle, &s, &c);  // glibc: the same values as std::sin and std::cos, in one range reduction
  quat q(c, 0.0, 0.0, 0.0);
  q[axis] = s;  // glm::dquat operator[] indexes x, y, z, w
  return q;
}

// The two Euler solutions of rotation matrix R for order o.
void two_solutions(const mat3& R, EulerOrder o, vec3* e1, vec3* e2) {
  const OrderInfo f = info(o);
  const int i = f.i, j = f.j, k = f.k;
  auto r = [&](int row, int col) { return R[col][row]; };
  // For an even order R = R_k(c) R_j(b) R_i(a): r(k, i) = -sin b,
  // r(k, j) = cos b sin a, r(k, k) = cos b cos a, r(j, i) = cos b sin c,
  // r(i, i) = cos b cos c. An odd order is the mirror image (i, j, k is a left-
  // handed triple): the same formulas give the negated angles.
  // Only at exact gimbal lock (cos b = 0 to rounding) do we take the first
  // angle from the other pair and make the third 0, as Blender does. Blender
  // (float32) does so already for cos b < 16 FLT_EPSILON, which misplaces R by
  // up to ~cos b; we keep the general formula there, so both give the same
  // rotation but may split it differently between the first and third angle.
  const double cb = safe_norm(r(i, i), r(j, i), 0.0);
  const bool locked = !(cb > 1e-300);
  // The third angle from the first (Day's method), not from its own atan2, so
  // the angles reproduce R to rounding even next to gimbal lock. The first
  // angle's sine and cosine are those of the pair it is the atan2 of: the pair
  // scaled to unit length (no trig), or, locked or tiny, std::sin/std::cos.
  auto third = [&](double s1, double c1) {
    return std::atan2(s1 * r(i, k) - c1 * r(i, j), c1 * r(j, j) - s1 * r(j, k));
  };
  vec3 a, b;
  a[i] = locked ? std::atan2(-r(j, k), r(j, j)) : std::atan2(r(k, j), r(k, k));
  a[j] = std::atan2(-r(k, i), cb);
  const double h = locked ? 0.0 : std::sqrt(r(k, j) * r(k, j) + r(k, k) * r(k, k));  // entries are within [-1, 1]
  if (h > 1e-150)
    a[k] = third(r(k, j) / h, r(k, k) / h);
  else
    a[k] = third(std::sin(a[i]), std::cos(a[i]));
  if (locked) {
    b = a;
  } else {
    // The other solution, (a_i + pi, pi - a_j, a_k + pi) up to whole turns, as the
    // atan2 of the negated pairs gives it: atan2(-y, -x) = atan2(y, x) - copysign(pi, atan2(y, x)),
    // and atan2(y, -x) = copysign(pi, y) - atan2(y, x) for x > 0.
    b[i] = a[i] - std::copysign(kPi, a[i]);
    b[j] = std::copysign(kPi, -r(k, i)) - a[j];
    b[k] = a[k] - std::copysign(kPi, a[k]);
  }
  if (f.odd) {
    a = -a;
    b = -b;
  }
  *e1 = a;
  *e2 = b;
}

double l1(const vec3& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); }

// Moves e by whole turns (and, for one large axis, one more turn) toward old.
void make_compatible(vec3& e, const vec3& old) {
  const double two_pi = 2.0 * kPi;
  vec3 d;
  for (int i = 0; i < 3; ++i) {
    d[i] = e[i] - old[i];
    if (d[i] > kPi) {
      e[i] -= std::floor(d[i] / two_pi + 0.5) * two_pi;
      d[i] = e[i] - old[i];
    } else if (d[i] < -kPi) {
      e[i] += std::floor(-d[i] / two_pi + 0.5) * two_pi;
      d[i] = e[i] - old[i];
    }
  }
  // One axis more than ~180 degrees away while the others are close.
  for (int i = 0; i < 3; ++i) {
    const int p = (i + 1) % 3, q = (i + 2) % 3;
    if (std::abs(d[i]) > 3.2 && std::abs(d[p]) < 1.6 && std::abs(d[q]) < 1.6) e[i] += d[i] > 0.0 ? -two_pi : two_pi;
  }
}

}  // namespace

Result<EulerOrder> parse_euler_order(const std::string& name) {
  // Either case ('xyz' is 'XYZ', as the batch tool's --order takes it); not mixed case.
  static const char* names[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  static const char* lower[] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"};
  for (int n = 0; n < 6; ++n)
    if (name == names[n] || name == lower[n]) return static_cast<EulerOrder>(n);
  return Status(Code::invalid_argument,
                "order must be one of XYZ, XZY, YXZ, YZX, ZXY, ZYX (or lower case); got '" + name + "'");
}

quat quat_from_euler(const vec3& e, EulerOrder o) {
  const OrderInfo f = info(o);
  // R = R_k R_j R_i: the first axis i is applied first (rightmost).
  return axis_quat(f.k, e[f.k]) * axis_quat(f.j, e[f.j]) * axis_quat(f.i, e[f.i]);
}

vec3 euler_from_quat(const quat& q, EulerOrder o) {
  vec3 e1, e2;
  two_solutions(matrix_from_quat(q), o, &e1, &e2);
  return l1(e1) > l1(e2) ? e2 : e1;
}

vec3 euler_from_quat_compatible(const quat& q, EulerOrder o, const vec3& previous) {
  vec3 e2;
  const vec3 e1 = euler_solutions_from_quat(q, o, &e2);
  return euler_pick_compatible(e1, e2, previous);
}

vec3 euler_solutions_from_quat(const quat& q, EulerOrder o, vec3* second) {
  vec3 e1;
  two_solutions(matrix_from_quat(q), o, &e1, second);
  return e1;
}

vec3 euler_pick_compatible(vec3 e1, vec3 e2, const vec3& previous) {
  make_compatible(e1, previous);
  make_compatible(e2, previous);
  return l1(e1 - previous) > l1(e2 - previous) ? e2 : e1;
}

Status euler_solutions_from_quats(const double* q, std::size_t count, EulerOrder order, double* first,
                                  double* second) {
  for (std::size_t i = 0; i < count; ++i)
    if (!quat_is_nonzero(quat_from_wxyz(q + 4 * i)))
      return Status(Code::degenerate,
                    "argument 'q' has a zero quaternion (norm 0), which is no rotation, at element " +
                        std::to_string(i));
  split_in_two(count, kParallelItems, [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) {
      vec3 e2;
      vec3_to(euler_solutions_from_quat(quat_from_wxyz(q + 4 * i), order, &e2), first + 3 * i);
      vec3_to(e2, second + 3 * i);
    }
  });
  return Status();
}

void euler_unwrap(const double* first, const double* second, std::size_t n, const double* start,
                  double* out) {
  vec3 prev;
  for (std::size_t i = 0; i < n; ++i) {
    const vec3 e1 = vec3_from(first + 3 * i), e2 = vec3_from(second + 3 * i);
    vec3 e;
    if (i == 0 && !start)
      e = l1(e1) > l1(e2) ? e2 : e1;  // as euler_from_quat
    else
      e = euler_pick_compatible(e1, e2, i == 0 ? vec3_from(start) : prev);
    vec3_to(e, out + 3 * i);
    prev = e;
  }
}

}  // namespace rotkit::math
