// Elliptic functions against identities and tabulated analytic values; the
// spin methods against conservation laws and closed forms (the oracle
// comparisons with SciPy are in tests/python/test_spin.py).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rotkit/math/quat.hpp"
#include "rotkit/physics/elliptic.hpp"
#include "rotkit/physics/spin.hpp"
#include "testing.hpp"

namespace rotkit::physics {

using math::quat_conj;
using math::quat_from_axis_angle;
using math::quat_rotate;
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

// Gamma(1/4)^2 / (4 sqrt(pi)) = K(1/sqrt 2), the lemniscatic case.
double lemniscate_k() { return std::tgamma(0.25) * std::tgamma(0.25) / (4.0 * std::sqrt(kPi)); }

TEST(Elliptic, CompleteIntegralAtAnalyticValues) {
  EXPECT_DOUBLE_EQ(elliptic_k(1.0), kPi / 2);  // K(0)
  EXPECT_NEAR(elliptic_k(0.5), lemniscate_k(), 4e-16 * lemniscate_k());
  EXPECT_NEAR(JacobiElliptic(0.5, 0.5).K(), lemniscate_k(), 4e-16 * lemniscate_k());
  // K(sqrt(2) - 1) ... via the singular value k_2: K(k'= sqrt2 - 1 complement) has
  // K'/K = sqrt 2; check the Landen relation K(k) = (1 + k1) K(k1), k1 = (1 - k') / (1 + k').
  for (double kp : {0.9, 0.5, 0.1, 1e-3, 1e-8}) {
    const double k1 = (1 - kp) / (1 + kp), kp1 = 2 * std::sqrt(kp) / (1 + kp);
    EXPECT_NEAR(elliptic_k(kp * kp), (1 + k1) * elliptic_k(kp1 * kp1), 1e-15 * elliptic_k(kp * kp)) << kp;
  }
  // Near k = 1: K = ln(4/k') + k'^2/4 (ln(4/k') - 1) + O(k'^4 ln k').
  for (double kp : {1e-5, 1e-8, 1e-12}) {
    const double L = std::log(4 / kp);
    EXPECT_NEAR(elliptic_k(kp * kp), L + kp * kp / 4 * (L - 1), 1e-15 * L) << kp;
  }
  EXPECT_TRUE(std::isinf(elliptic_k(0.0)));
}

TEST(Elliptic, JacobiIdentitiesAndSpecialPoints) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (double kp2 : {1.0, 0.75, 0.5, 0.1, 1e-4, 1e-10, 1e-16}) {
    const double k2 = 1.0 - kp2;
    const JacobiElliptic J(k2, kp2);
    const double K = J.K(), kp = std::sqrt(kp2);
    double s, c, d;
    J.sncndn(K, &s, &c, &d);
    EXPECT_NEAR(s, 1.0, 2e-16);
    EXPECT_NEAR(c, 0.0, 4e-16);
    EXPECT_NEAR(d, kp, 4e-16);
    J.sncndn(K / 2, &s, &c, &d);  // sn(K/2) = 1/sqrt(1 + k'), dn(K/2) = sqrt(k')
    EXPECT_NEAR(s, 1.0 / std::sqrt(1.0 + kp), 4e-16) << kp2;
    // (Near u = K/2 as k -> 1 the Landen steps take asin near 1; a plain asin
    // of the rounded argument would be off by eps / sqrt(k'): 8e-14 at k' = 1e-8.)
    EXPECT_NEAR(d, std::sqrt(kp), 4e-16) << kp2;
    EXPECT_NEAR(c, std::sqrt(kp / (1.0 + kp)), 4e-16) << kp2;
    for (int i = 0; i < 200; ++i) {
      const double u = (u01(rng) - 0.5) * 8.0 * K;
      J.sncndn(u, &s, &c, &d);
      EXPECT_NEAR(s * s + c * c, 1.0, 4e-16);
      EXPECT_NEAR(k2 * s * s + d * d, 1.0, 4e-16);
      // Addition theorem for sn(u + v) against sn at the sum (v fixed).
      const double v = 0.3 * K;
      double sv, cv, dv, ss, cs, ds;
      J.sncndn(v, &sv, &cv, &dv);
      J.sncndn(u + v, &ss, &cs, &ds);
      const double den = 1.0 - k2 * s * s * sv * sv;
      // (u and u + v carry rounding of |u| ulp, the reduction by 2K as much again.)
      const double tol = 2e-15 * (4.0 + std::abs(u)) / den;
      EXPECT_NEAR(ss, (s * cv * dv + sv * c * d) / den, tol) << kp2 << " " << u << " " << den;
      EXPECT_NEAR(cs, (c * cv - s * sv * d * dv) / den, tol) << kp2 << " " << u << " " << den;
      // Period 4K.
      double s4, c4, d4;
      J.sncndn(u + 4.0 * K, &s4, &c4, &d4);
      EXPECT_NEAR(s4, s, 1e-15 * (4.0 + std::abs(u)));
    }
  }
  // k = 0: sin and cos; k = 1: tanh and sech.
  const JacobiElliptic circ(0.0, 1.0), hyp(1.0, 0.0);
  double s, c, d;
  circ.sncndn(0.7, &s, &c, &d);
  EXPECT_DOUBLE_EQ(s, std::sin(0.7));
  EXPECT_DOUBLE_EQ(c, std::cos(0.7));
  EXPECT_DOUBLE_EQ(d, 1.0);
  hyp.sncndn(0.7, &s, &c, &d);
  EXPECT_DOUBLE_EQ(s, std::tanh(0.7));
  EXPECT_DOUBLE_EQ(c, 1.0 / std::cosh(0.7));
  EXPECT_TRUE(std::isinf(hyp.K()));
}

TEST(Elliptic, CarlsonAgainstTabulatedAndAnalyticValues) {
  // Carlson (1995), table of test values.
  EXPECT_NEAR(carlson_rf(1, 2, 0), 1.3110287771461, 1e-13);
  EXPECT_NEAR(carlson_rf(2, 3, 4), 0.58408284167715, 1e-13);
  EXPECT_NEAR(carlson_rj(0, 1, 2, 3), 0.77688623778582, 1e-13);
  EXPECT_NEAR(carlson_rj(2, 3, 4, 5), 0.14297579667157, 1e-13);
  // RF(0, 1, 2) = Gamma(1/4)^2 / (4 sqrt(2 pi)); RF(x, x, x) = x^-1/2; RJ(x, x, x, x) = x^-3/2.
  EXPECT_NEAR(carlson_rf(0, 1, 2), lemniscate_k() / std::sqrt(2.0), 4e-16);
  for (double x : {1e-6, 0.3, 1.0, 7.0, 1e5}) {
    EXPECT_NEAR(carlson_rf(x, x, x), 1 / std::sqrt(x), 4e-16 / std::sqrt(x));
    EXPECT_NEAR(carlson_rj(x, x, x, x), std::pow(x, -1.5), 6e-16 * std::pow(x, -1.5));
  }
  // K = RF(0, k'^2, 1); RJ(x, y, y, y) = RD(x, y, y) with RD(0, y, y) = 3 pi / (4 y^1.5).
  for (double kp2 : {0.9, 0.5, 1e-6})
    EXPECT_NEAR(carlson_rf(0, kp2, 1), elliptic_k(kp2), 1e-15 * elliptic_k(kp2));
  EXPECT_NEAR(carlson_rj(0, 2, 2, 2), 3 * kPi / (4 * std::pow(2.0, 1.5)), 1e-15);
  // RC limits: RJ(x, y, z, p) for p -> one of the others is smooth (the e_m series).
  EXPECT_NEAR(carlson_rj(1, 2, 3, 3 * (1 + 1e-12)), carlson_rj(1, 2, 3, 3), 1e-11);
}

// Principal moments (1, 2, 3)-like bodies, random orientations and spins.
struct Case {
  vec3 moments;
  quat q0;
  vec3 omega0;
};

std::vector<Case> random_cases(int n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(1.0, 2.0);
  std::vector<Case> out;
  for (int i = 0; i < n; ++i)
    out.push_back({vec3(u(rng), u(rng), u(rng)), testing::random_quat(rng), testing::random_vec(rng, 2.0)});
  return out;
}

double energy(const Principal& b, const double* q, const double* w) {
  return spin_energy(b, quat_from_wxyz(q), vec3_from(w));
}
vec3 momentum(const Principal& b, const double* q, const double* w) {
  return spin_momentum(b, quat_from_wxyz(q), vec3_from(w));
}

TEST(Spin, ExactConservesEnergyAndMomentumOver1e5Steps) {
  const int steps = 100000;
  std::vector<double> q(4 * (steps + 1)), w(3 * (steps + 1));
  for (const Case& c : random_cases(4)) {
    Principal b;
    ASSERT_EQ(principal_from_moments(c.moments, &b), InertiaProblem::none);
    spin_integrate(b, c.q0, c.omega0, 1e-3, steps, SpinMethod::exact, q.data(), w.data());
    const double E0 = energy(b, q.data(), w.data());
    const vec3 L0 = momentum(b, q.data(), w.data());
    double dE = 0, dL = 0;
    for (int i = 0; i <= steps; i += 7) {
      dE = std::max(dE, std::abs(energy(b, &q[4 * i], &w[3 * i]) / E0 - 1));
      dL = std::max(dL, glm::length(momentum(b, &q[4 * i], &w[3 * i]) - L0) / glm::length(L0));
    }
    EXPECT_LT(dE, 1e-13);
    EXPECT_LT(dL, 1e-13);
  }
}

TEST(Spin, EulerGainsEnergyRk4KeepsItImplicitLosesIt) {
  const int steps = 2000;
  std::vector<double> q(4 * (steps + 1)), w(3 * (steps + 1));
  for (const Case& c : random_cases(4)) {
    Principal b;
    ASSERT_EQ(principal_from_moments(c.moments, &b), InertiaProblem::none);
    double drift[3];
    const SpinMethod methods[3] = {SpinMethod::euler, SpinMethod::rk4, SpinMethod::implicit};
    for (int m = 0; m < 3; ++m) {
      spin_integrate(b, c.q0, c.omega0, 1e-2, steps, methods[m], q.data(), w.data());
      drift[m] = energy(b, &q[4 * steps], &w[3 * steps]) / energy(b, q.data(), w.data()) - 1;
      if (m < 2)  // L is held fixed by euler and rk4
        EXPECT_LT(glm::length(momentum(b, &q[4 * steps], &w[3 * steps]) - momentum(b, q.data(), w.data())),
                  1e-13 * glm::length(momentum(b, q.data(), w.data())));
    }
    EXPECT_GT(drift[0], 1e-4);
    EXPECT_LT(std::abs(drift[1]), 1e-8);
    EXPECT_LT(drift[2], -1e-4);
  }
}

TEST(Spin, SteadyRotationAboutPrincipalAxesAndSphere) {
  std::mt19937_64 rng(3);
  const int steps = 50;
  std::vector<double> q(4 * (steps + 1)), w(3 * (steps + 1));
  for (int axis = 0; axis < 3; ++axis)
    for (const vec3& I : {vec3(1, 2, 3), vec3(2, 2, 2), vec3(1, 1, 1.5)}) {
      Principal b;
      ASSERT_EQ(principal_from_moments(I, &b), InertiaProblem::none);
      // (About the intermediate axis of (1, 2, 3) the rotation is unstable: the
      // rounding of a random q0 is a perturbation that grows like e^(t), and the
      // exact solution follows it. The identity puts the spin on the axis exactly.)
      const bool unstable = axis == 1 && I.x != I.y && I.y != I.z;
      const quat q0 = unstable ? quat(1, 0, 0, 0) : testing::random_quat(rng);
      vec3 wb(0.0);
      wb[axis] = 1.7;
      const vec3 w0 = quat_rotate(q0, wb);
      spin_integrate(b, q0, w0, 0.3, steps, SpinMethod::exact, q.data(), w.data());
      for (int i = 0; i <= steps; ++i) {
        const double angle = 1.7 * 0.3 * i, tol = 4e-15 * (1.0 + angle);
        EXPECT_LT(testing::max_abs_diff(vec3_from(&w[3 * i]), w0), tol);
        EXPECT_QUAT_NEAR(quat_from_wxyz(&q[4 * i]), quat_from_axis_angle(w0, angle) * q0, tol)
            << axis << " " << i;
      }
    }
}

TEST(Spin, AxisymmetricBodyPrecessesSteadily) {
  // I1 = I2 = a, I3 = c: body spin (w_perp cos(W t), w_perp sin(W t), w3), W = (c - a) w3 / a;
  // q(t) = exp(|L| t / a about L) q0 exp(-W t about e3).
  const double a = 1.0, c = 1.8, wp = 0.6, w3 = 2.0;
  Principal b;
  ASSERT_EQ(principal_from_moments(vec3(a, a, c), &b), InertiaProblem::none);
  std::mt19937_64 rng(5);
  const quat q0 = testing::random_quat(rng);
  const vec3 w0 = quat_rotate(q0, vec3(wp, 0, w3));
  const vec3 L = quat_rotate(q0, vec3(a * wp, 0, c * w3));
  const double W = (c - a) * w3 / a, rate = glm::length(L) / a;
  const int steps = 40;
  std::vector<double> q(4 * (steps + 1)), w(3 * (steps + 1));
  spin_integrate(b, q0, w0, 0.25, steps, SpinMethod::exact, q.data(), w.data());
  for (int i = 0; i <= steps; ++i) {
    const double t = 0.25 * i;
    const quat want = quat_from_axis_angle(L, rate * t) * q0 * quat_from_axis_angle(vec3(0, 0, 1), -W * t);
    EXPECT_QUAT_NEAR(quat_from_wxyz(&q[4 * i]), want, 1e-13) << t;
    const vec3 wb = quat_rotate(quat_conj(want), vec3_from(&w[3 * i]));
    EXPECT_LT(testing::max_abs_diff(wb, vec3(wp * std::cos(W * t), wp * std::sin(W * t), w3)), 1e-13) << t;
  }
}

TEST(Spin, ExactIsIndependentOfTheStep) {
  for (const Case& c : random_cases(3)) {
    Principal b;
    ASSERT_EQ(principal_from_moments(c.moments, &b), InertiaProblem::none);
    std::vector<double> q1(8), w1(6), qn(4 * 10001), wn(3 * 10001);
    spin_integrate(b, c.q0, c.omega0, 10.0, 1, SpinMethod::exact, q1.data(), w1.data());
    spin_integrate(b, c.q0, c.omega0, 1e-3, 10000, SpinMethod::exact, qn.data(), wn.data());
    EXPECT_QUAT_NEAR(quat_from_wxyz(&q1[4]), quat_from_wxyz(&qn[40000]), 1e-13);
    EXPECT_LT(testing::max_abs_diff(vec3_from(&w1[3]), vec3_from(&wn[30000])), 1e-13);
  }
}

TEST(Spin, InertiaChecks) {
  Principal b;
  EXPECT_EQ(principal_from_moments(vec3(1, 0, 1), &b), InertiaProblem::non_positive);
  EXPECT_EQ(principal_from_moments(vec3(1, -1, 1), &b), InertiaProblem::non_positive);
  EXPECT_EQ(principal_from_moments(vec3(1, 1, 2.1), &b), InertiaProblem::triangle);
  EXPECT_EQ(principal_from_moments(vec3(1, 1, 2), &b), InertiaProblem::none);  // a flat plate
  mat3 J(1.0);
  J[1][0] = 0.1;  // not mirrored
  EXPECT_EQ(principal_from_tensor(J, &b), InertiaProblem::not_symmetric);
  J[0][1] = 0.1;
  EXPECT_EQ(principal_from_tensor(J, &b), InertiaProblem::none);
  EXPECT_NEAR(b.moments.x, 1.1, 1e-15);  // descending, from diagonalize
  EXPECT_NEAR(b.moments.y, 1.0, 1e-15);
  EXPECT_NEAR(b.moments.z, 0.9, 1e-15);
}

}  // namespace
}  // namespace rotkit::physics
