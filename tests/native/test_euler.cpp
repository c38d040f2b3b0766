#include <cmath>
#include <vector>

#include "rotkit/math/euler.hpp"
#include "rotkit/math/quat.hpp"
#include "rotkit/parallel.hpp"
#include "testing.hpp"

namespace rotkit::math {
namespace {

constexpr EulerOrder kOrders[] = {EulerOrder::xyz, EulerOrder::xzy, EulerOrder::yxz,
                                  EulerOrder::yzx, EulerOrder::zxy, EulerOrder::zyx};
const char* kNames[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

TEST(Euler, OrderNamesTheAxisAppliedFirst) {
  const vec3 e(0.3, -0.7, 1.1);
  for (int o = 0; o < 6; ++o) {
    const Result<EulerOrder> parsed = parse_euler_order(kNames[o]);
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, kOrders[o]);
    const vec3 ax[3] = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
    const int i = kNames[o][0] - 'X', j = kNames[o][1] - 'X', k = kNames[o][2] - 'X';
    const mat3 want = testing::rodrigues(ax[k], e[k]) * testing::rodrigues(ax[j], e[j]) * testing::rodrigues(ax[i], e[i]);
    EXPECT_LE(testing::max_abs_diff(matrix_from_quat(quat_from_euler(e, kOrders[o])), want), 1e-15 * 4) << kNames[o];
  }
  // Lower case names the same order (as the batch tool's --order takes it); mixed case does not.
  const char* lower[6] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"};
  for (int o = 0; o < 6; ++o) {
    const Result<EulerOrder> parsed = parse_euler_order(lower[o]);
    ASSERT_TRUE(parsed.ok()) << lower[o];
    EXPECT_EQ(*parsed, kOrders[o]) << lower[o];
  }
  EXPECT_EQ(parse_euler_order("xYz").code(), Code::invalid_argument);
  EXPECT_EQ(parse_euler_order("XYX").code(), Code::invalid_argument);
  EXPECT_EQ(parse_euler_order("xyx").code(), Code::invalid_argument);
}

TEST(Euler, RoundTripEverywhereIncludingGimbalLock) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  for (int o = 0; o < 6; ++o) {
    const int mid = kNames[o][1] - 'X';
    for (int i = 0; i < 3000; ++i) {
      vec3 e(u(rng), u(rng), u(rng));
      if (i % 3 == 1) e[mid] = 1.5707963267948966 + std::pow(10.0, -std::uniform_real_distribution<double>(0, 16)(rng));
      if (i % 3 == 2) e[mid] = -1.5707963267948966;
      const quat q = quat_from_euler(e, kOrders[o]);
      const vec3 back = euler_from_quat(q, kOrders[o]);
      EXPECT_QUAT_NEAR(quat_from_euler(back, kOrders[o]), q, 1e-15 * 4);
    }
  }
}

TEST(Euler, CompatibleStaysNearThePreviousSet) {
  const vec3 e(0.2, 0.4, 3.1);
  const quat q = quat_from_euler(e, EulerOrder::xyz);
  const vec3 prev(0.2 + 4 * 3.14159265358979323846, 0.4, -3.1);
  const vec3 got = euler_from_quat_compatible(q, EulerOrder::xyz, prev);
  EXPECT_LT(std::abs(got.x - prev.x) + std::abs(got.y - prev.y) + std::abs(got.z - prev.z), 0.1);
  EXPECT_QUAT_NEAR(quat_from_euler(got, EulerOrder::xyz), q, 1e-14);
}

TEST(Euler, BothSolutionsAreTheRotationAndDifferByTheHalfTurnIdentity) {
  // The second set is derived from the first (a + pi, pi - b, c + pi); it must be the same
  // rotation as the first, and, away from lock, the other branch of the middle angle.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  const double pi = 3.14159265358979323846;
  for (int o = 0; o < 6; ++o) {
    const int mid = kNames[o][1] - 'X';
    for (int n = 0; n < 3000; ++n) {
      vec3 e(u(rng), u(rng), u(rng));
      if (n % 3 == 1) e[mid] = 0.5 * pi - std::pow(10.0, -std::uniform_real_distribution<double>(1, 15)(rng));
      if (n % 3 == 2) e[mid] = (n % 2 ? 0.0 : -0.0);  // the signed-zero branches of atan2
      if (n % 7 == 3) e[(mid + 1) % 3] = 0.0;
      const quat q = quat_from_euler(e, kOrders[o]);
      vec3 e2;
      const vec3 e1 = euler_solutions_from_quat(q, kOrders[o], &e2);
      EXPECT_QUAT_NEAR(quat_from_euler(e1, kOrders[o]), q, 1e-15 * 4) << kNames[o];
      EXPECT_QUAT_NEAR(quat_from_euler(e2, kOrders[o]), q, 1e-15 * 4) << kNames[o];
      for (int c = 0; c < 3; ++c) {
        EXPECT_LE(std::abs(e1[c]), pi) << kNames[o];
        EXPECT_LE(std::abs(e2[c]), pi) << kNames[o];
      }
      // Middle angles: b and pi - b (mod 2 pi), so their sum is +-pi.
      EXPECT_NEAR(std::abs(e1[mid] + e2[mid]), pi, 1e-12) << kNames[o];
    }
  }
}

TEST(Euler, SecondSolutionMatchesTheNegatedPairsOnExactRotations) {
  // Half turns, quarter turns and axis rotations have exact zeros (of either sign) and +-1 in
  // their matrices: where atan2's branch cuts and copysign decide. The derived second solution
  // must equal, modulo 2 pi, the atan2 of the negated pairs it replaces (written out here).
  const double c[] = {0.0, -0.0, 0.5, -0.5, 0.7071067811865476, -0.7071067811865476, 1.0, -1.0};
  const double pi = 3.14159265358979323846;
  auto wrap = [pi](double a) { return std::remainder(a, 2.0 * pi); };
  int checked = 0;
  for (int o = 0; o < 6; ++o) {
    const int i = kNames[o][0] - 'X', j = kNames[o][1] - 'X', k = kNames[o][2] - 'X';
    const bool odd = (o == 1 || o == 2 || o == 5);
    for (double w : c)
      for (double x : c)
        for (double y : c)
          for (double z : c) {
            const double n = std::sqrt(w * w + x * x + y * y + z * z);
            if (n == 0.0) continue;
            const quat q(w / n, x / n, y / n, z / n);
            const mat3 R = matrix_from_quat(q);
            auto r = [&](int row, int col) { return R[col][row]; };
            const double cb = std::sqrt(r(i, i) * r(i, i) + r(j, i) * r(j, i));
            if (!(cb > 1e-300)) continue;  // locked: one solution
            vec3 e2;
            euler_solutions_from_quat(q, kOrders[o], &e2);
            vec3 want;
            want[i] = std::atan2(-r(k, j), -r(k, k));
            want[j] = std::atan2(-r(k, i), -cb);
            const double s1 = std::sin(want[i]), c1 = std::cos(want[i]);
            want[k] = std::atan2(s1 * r(i, k) - c1 * r(i, j), c1 * r(j, j) - s1 * r(j, k));
            if (odd) want = -want;
            for (int a = 0; a < 3; ++a) {
              EXPECT_NEAR(wrap(e2[a] - want[a]), 0.0, 1e-12) << kNames[o] << " q " << w << " " << x << " " << y
                                                            << " " << z << " angle " << a;
              EXPECT_LE(std::abs(e2[a]), pi) << kNames[o];
            }
            EXPECT_QUAT_NEAR(quat_from_euler(e2, kOrders[o]), q, 1e-15 * 4) << kNames[o];
            ++checked;
          }
  }
  EXPECT_GT(checked, 6 * 1000);
}

}  // namespace
}  // namespace rotkit::math

namespace rotkit::math {
namespace {

// The two solutions of each quaternion of q (flat [w, x, y, z]), through the batch function.
void solutions(const std::vector<double>& q, EulerOrder order, std::vector<double>& first,
               std::vector<double>& second) {
  first.assign(q.size() / 4 * 3, 0.0);
  second.assign(q.size() / 4 * 3, 0.0);
  ASSERT_TRUE(euler_solutions_from_quats(q.data(), q.size() / 4, order, first.data(), second.data()).ok());
}

std::vector<double> wxyz_of(const std::vector<quat>& qs) {
  std::vector<double> out(4 * qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i) quat_to_wxyz(qs[i], &out[4 * i]);
  return out;
}

TEST(EulerSequence, UnwrapsATurnAboutOneAxisToTheAnglesThatMadeIt) {
  // Rotations about X by 0, 0.1, ..., 4 pi: plain conversion wraps at +-pi, the
  // sequence gives back the angles themselves (analytic: x = angle, y = z = 0).
  std::vector<quat> qs;
  std::vector<double> angles;
  for (double a = 0.0; a <= 4.0 * 3.14159265358979323846; a += 0.1) {
    angles.push_back(a);
    qs.push_back(quat(std::cos(0.5 * a), std::sin(0.5 * a), 0.0, 0.0));
  }
  const std::vector<double> q = wxyz_of(qs);
  std::vector<double> first, second, out(3 * qs.size());
  solutions(q, EulerOrder::xyz, first, second);
  euler_unwrap(first.data(), second.data(), qs.size(), nullptr, out.data());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    EXPECT_NEAR(out[3 * i], angles[i], 1e-12) << i;
    EXPECT_NEAR(out[3 * i + 1], 0.0, 1e-12) << i;
    EXPECT_NEAR(out[3 * i + 2], 0.0, 1e-12) << i;
  }
  // Element 0 without a start is euler_from_quat's choice.
  const vec3 plain = euler_from_quat(qs[0], EulerOrder::xyz);
  EXPECT_EQ(vec3_from(out.data()), plain);
}

TEST(EulerSequence, StartsNearTheGivenAnglesAndStaysThere) {
  // The identity three times, started at (2 pi, 0, -4 pi): every element is that set.
  const double pi = 3.14159265358979323846;
  const std::vector<double> q = wxyz_of({quat(1, 0, 0, 0), quat(1, 0, 0, 0), quat(1, 0, 0, 0)});
  std::vector<double> first, second, out(9);
  solutions(q, EulerOrder::zyx, first, second);
  const double start[3] = {2 * pi, 0.0, -4 * pi};
  euler_unwrap(first.data(), second.data(), 3, start, out.data());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out[3 * i], 2 * pi, 1e-12);
    EXPECT_NEAR(out[3 * i + 1], 0.0, 1e-12);
    EXPECT_NEAR(out[3 * i + 2], -4 * pi, 1e-12);
  }
}

TEST(EulerSequence, ThroughGimbalLockTheMiddleAngleGoesOnInsteadOfFlipping) {
  // About Y (XYZ's middle axis) from 0 to pi: past pi/2 the plain solution
  // flips the other two angles by pi; along the sequence each element stays the
  // rotation and the step between neighbours stays the step of the input (0.01
  // rad here), so no angle jumps.
  std::vector<quat> qs;
  for (int i = 0; i <= 314; ++i) qs.push_back(quat(std::cos(0.005 * i), 0.0, std::sin(0.005 * i), 0.0));
  const std::vector<double> q = wxyz_of(qs);
  std::vector<double> first, second, out(3 * qs.size());
  solutions(q, EulerOrder::xyz, first, second);
  euler_unwrap(first.data(), second.data(), qs.size(), nullptr, out.data());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    EXPECT_QUAT_NEAR(quat_from_euler(vec3_from(&out[3 * i]), EulerOrder::xyz), qs[i], 1e-12) << i;
    if (i == 0) continue;
    const vec3 step = vec3_from(&out[3 * i]) - vec3_from(&out[3 * (i - 1)]);
    EXPECT_LT(std::abs(step.x) + std::abs(step.y) + std::abs(step.z), 0.02 + 1e-9) << i;
  }
}

TEST(EulerSequence, ZeroQuaternionIsNamedByItsElementAndNothingIsWritten) {
  const std::vector<double> q = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1e-170, 1e-170, 0, 0};
  std::vector<double> first(12, -7.0), second(12, -7.0);
  const Status s = euler_solutions_from_quats(q.data(), 4, EulerOrder::xyz, first.data(), second.data());
  EXPECT_EQ(s.code(), Code::degenerate);
  EXPECT_EQ(s.message(), "argument 'q' has a zero quaternion (norm 0), which is no rotation, at element 2");
  for (double v : first) EXPECT_EQ(v, -7.0);
}

TEST(EulerSequence, TwoThreadedSolutionsAreThoseOfEachElement) {
  // From kParallelItems on the solutions are split over two threads: each is
  // still exactly euler_solutions_from_quat of its element.
  std::mt19937_64 rng(31);
  std::vector<quat> qs(kParallelItems + 3);
  for (auto& x : qs) x = testing::random_quat(rng);
  const std::vector<double> q = wxyz_of(qs);
  std::vector<double> first, second;
  solutions(q, EulerOrder::yzx, first, second);
  for (std::size_t i = 0; i < qs.size(); i += 97) {
    vec3 e2;
    const vec3 e1 = euler_solutions_from_quat(qs[i], EulerOrder::yzx, &e2);
    EXPECT_EQ(vec3_from(&first[3 * i]), e1) << i;
    EXPECT_EQ(vec3_from(&second[3 * i]), e2) << i;
  }
}

}  // namespace
}  // namespace rotkit::math
