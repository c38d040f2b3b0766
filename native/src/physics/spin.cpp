#include "rotkit/physics/spin.hpp"

#include <algorithm>
#include <cmath>

#include "rotkit/math/diagonalize.hpp"
#include "rotkit/math/quat.hpp"

namespace rotkit::physics {

using math::diagonalize;
using math::Eigen3;
using math::quat_conj;
using math::quat_from_axis_angle;
using math::quat_from_matrix;
using math::quat_normalize;
using math::quat_rotate;
using math::safe_norm;
using math::vec_normalize;

namespace {

constexpr double kSymmetryTol = 1e-12;
constexpr double kTriangleTol = 1e-12;
constexpr double kAxisymmetricTol = 1e-13;  // |I_i - I_j| / I_max below which two moments are one

InertiaProblem check_moments(const vec3& I) {
  if (!(I.x > 0.0 && I.y > 0.0 && I.z > 0.0)) return InertiaProblem::non_positive;
  const double top = std::max({I.x, I.y, I.z}), sum = I.x + I.y + I.z;
  if (top - (sum - top) > kTriangleTol * sum) return InertiaProblem::triangle;
  return InertiaProblem::none;
}

// (0, w) * q: the quaternion rate of q under world spin w is half of it.
quat spin_product(const vec3& w, const quat& q) { return quat(0.0, w.x, w.y, w.z) * q; }

// World spin R I^-1 R^T L of principal moments I at principal-to-world qp (unit).
vec3 spin_of(const vec3& I, const quat& qp, const vec3& L) {
  return quat_rotate(qp, quat_rotate(quat_conj(qp), L) / I);
}

// The rotation by |w| dt about w (world spin w held for dt).
quat exp_step(const vec3& w, double dt) {
  const double n = safe_norm(w.x, w.y, w.z);
  if (n == 0.0) return quat(1.0, 0.0, 0.0, 0.0);
  const double h = 0.5 * n * dt, s = std::sin(h) / n;
  return quat(std::cos(h), s * w.x, s * w.y, s * w.z);
}

// Cross-product matrix: skew(v) x = v x x (GLM: m[col][row]).
mat3 skew(const vec3& v) {
  mat3 S(0.0);
  S[1][0] = -v.z;
  S[2][0] = v.y;
  S[0][1] = v.z;
  S[2][1] = -v.x;
  S[0][2] = -v.y;
  S[1][2] = v.x;
  return S;
}

// True when (a, b, c) is a cyclic order of (0, 1, 2).
bool cyclic(int a, int b, int c) { return (a + 1) % 3 == b && (b + 1) % 3 == c; }

}  // namespace

InertiaProblem principal_from_moments(const vec3& moments, Principal* out) {
  const InertiaProblem p = check_moments(moments);
  if (p != InertiaProblem::none) return p;
  out->moments = moments;
  out->frame = quat(1.0, 0.0, 0.0, 0.0);
  return p;
}

InertiaProblem principal_from_tensor(const mat3& J, Principal* out) {
  double top = 0.0, asym = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      top = std::max(top, std::abs(J[c][r]));
      asym = std::max(asym, std::abs(J[c][r] - J[r][c]));
    }
  if (asym > kSymmetryTol * top) return InertiaProblem::not_symmetric;
  const Eigen3 e = diagonalize(J);
  const InertiaProblem p = check_moments(e.values);
  if (p != InertiaProblem::none) return p;
  out->moments = e.values;
  out->frame = e.orientation;
  return p;
}

// ---------------------------------------------------------------------------
// The exact solution. Principal frame, body momentum m = I w, |m| = G, 2E = sum
// m_i^2 / I_i. The axes are named by their role: d, the axis m circles (dn,
// never 0), e and s (cn and sn; s is always the intermediate moment). When
// G^2 > 2 E I_mid m circles the major axis (d = max, e = min), else the minor
// one (d = min, e = max); an axisymmetric body has (e, s) = the equal pair.
// With Y_j = |2 E I_j - G^2| (sums of terms of one sign, no cancellation):
//   m_e = B_e cn v, m_s = +-B_s sn v, m_d = +-B_d dn v, v = v0 + nu t,
//   B_e^2 = I_e Y_d / |I_d - I_e|, B_s^2 = I_s Y_d / |I_d - I_s|, B_d^2 = I_d Y_e / |I_d - I_e|,
//   nu^2 = |I_d - I_s| Y_e / (I_e I_s I_d), k^2 = |I_s - I_e| Y_d / (|I_d - I_s| Y_e),
//   k'^2 = |I_d - I_e| Y_s / (|I_d - I_s| Y_e)  (Y_s -> 0 at the separatrix).
// Orientation: Q(t) = Q0 A(0)^T R_z(psi) A(t), A(t) the rotation with rows
// (e x mu / |e x mu|, mu x that, mu), mu = m / G (A mu = z; mu is never along e).
// Then psi' = G (2E - m_e^2 / I_e) / (G^2 - m_e^2) and with N = B_e^2 / B_d^2,
//   psi = G t / I_d + G (I_d - I_e) / (I_e I_d nu) (Q(v) - Q(v0))   (I_d > I_e)
//   psi = G t / I_e + G (I_e - I_d) / (I_e I_d nu) (P(v) - P(v0))   (I_d < I_e)
// P(v) = int_0^v du / (1 + N sn^2 u), Q(v) = v - P(v): each of the two a sum of
// terms of one sign. Carlson: for |r| <= K,
//   Q(r) = N/3 sn^3 RJ(cn^2, dn^2, 1, 1 + N sn^2),
//   P(K + r) - P(K) = (r + N k'^2 / (3 (1 + N)) sn^3 RJ(cn^2, dn^2, 1, (dn^2 + N cn^2) / (1 + N))) / (1 + N)
// (the second from sn(r + K) = cd r, which turns P into a third-kind integral of
// characteristic (k^2 + N) / (1 + N) in (0, 1): no cancelling terms).
// Everything is computed with I and m scaled to [1, 2) by powers of two and
// mu = m / G (dimensionless), the time scale G / 2^ilogb(I_max) applied to nu
// and the rates.
// ---------------------------------------------------------------------------

TorqueFreeMotion::TorqueFreeMotion(const Principal& body, const quat& q0, const vec3& omega0) {
  frame_conj_ = quat_conj(body.frame);
  moments_ = body.moments;
  q0_ = quat_normalize(q0);
  omega0_ = omega0;
  const quat qp0 = quat_normalize(q0_ * body.frame);
  const vec3 m0 = body.moments * quat_rotate(quat_conj(qp0), omega0);
  G_ = safe_norm(m0.x, m0.y, m0.z);
  if (G_ == 0.0) return;  // at rest
  const vec3 mu0 = m0 / G_;
  // I and m scaled by powers of two (exactly), so that data on the separatrix
  // in binary (G^2 = 2 E I_b exactly) give xs = 0 and k = 1 exactly.
  const double top = std::max({moments_.x, moments_.y, moments_.z});
  const double to_unit = std::ldexp(1.0, -std::ilogb(top));
  const vec3 I = moments_ * to_unit;
  const vec3 ms = m0 * std::ldexp(1.0, -std::ilogb(G_));
  const double g2 = glm::dot(ms, ms);
  int idx[3] = {0, 1, 2};
  std::stable_sort(idx, idx + 3, [&](int a, int b) { return I[a] < I[b]; });
  const int a = idx[0], b = idx[1], c = idx[2];
  double xs = 0.0;  // (G^2 - 2 E I_b) / G^2: the side of the separatrix
  for (int i = 0; i < 3; ++i) xs += ms[i] * (ms[i] / I[i]) * (I[i] - I[b]);  // m_i w_i (I_i - I_b)
  xs /= g2;
  int d, e;
  // Moments equal to 1e-13 (a symmetric mesh's diagonalized tensor) count as
  // equal: an axisymmetric body, solved in closed form below.
  const double same = kAxisymmetricTol;
  if (I[b] - I[a] <= same) {
    d = c, e = a;
  } else if (I[c] - I[b] <= same) {
    d = a, e = c;
  } else if (xs >= 0.0) {
    d = c, e = a;
  } else {
    d = a, e = c;
  }
  const int s = b;
  double yd = 0.0, ye = 0.0;  // |2 E I_d - G^2| / G^2, |G^2 - 2 E I_e| / G^2
  for (int i = 0; i < 3; ++i) {
    yd += ms[i] * (ms[i] / I[i]) * std::abs(I[d] - I[i]);
    ye += ms[i] * (ms[i] / I[i]) * std::abs(I[i] - I[e]);
  }
  yd /= g2;
  ye /= g2;
  const double ys = std::abs(xs);
  // Steady rotation about a principal axis (also every spin of a sphere): m
  // in the eigenspace of I_d or of I_e, or exactly along the intermediate axis.
  if (yd == 0.0 || ye == 0.0 || (mu0[e] == 0.0 && mu0[d] == 0.0)) return;
  ie_ = e, is_ = s, id_ = d;
  if (std::abs(I[s] - I[e]) <= same) {
    // Axisymmetric (I_e = I_s = I_perp, axis d): steady precession,
    // Q(t) = exp(t |L| / I_perp about L) Q0 exp(-t W about e_d), W = (I_d - I_perp) w_d / I_perp,
    // and m(t) = exp(t W about e_d) m0. (The elliptic form would divide by its
    // phase rate, which vanishes as m_d -> 0: a coin tossed end over end.)
    kind_ = Kind::axisymmetric;
    const double Ip = 0.5 * (moments_[e] + moments_[s]);
    vec3 axis(0.0);
    axis[d] = 1.0;
    precession_axis_ = axis;
    spin_rate_ = (moments_[d] - Ip) * (m0[d] / moments_[d]) / Ip;
    const vec3 L = quat_rotate(qp0, m0);
    lhat_ = L / G_;
    precession_rate_ = G_ / Ip;
    m0_ = m0;
    c_ = qp0;
    return;
  }
  const double dde = std::abs(I[d] - I[e]), dds = std::abs(I[d] - I[s]), dse = std::abs(I[s] - I[e]);
  jac_ = JacobiElliptic(dse * yd / (dds * ye), dde * ys / (dds * ye));
  const double k2 = jac_.k2(), kp2 = jac_.kp2();
  const double time_scale = G_ * to_unit;  // 1/s
  const double nu = std::sqrt(dds * ye / (I[e] * I[s] * I[d]));
  nu_ = nu * time_scale;
  const double sigma = mu0[d] >= 0.0 ? 1.0 : -1.0;
  double chi = cyclic(e, s, d) ? 1.0 : -1.0;
  if (I[d] < I[s]) chi = -chi;
  be_ = std::sqrt(I[e] * yd / dde);
  bs_ = chi * sigma * std::sqrt(I[s] * yd / dds);
  bd_ = sigma * std::sqrt(I[d] * ye / dde);
  N_ = I[e] * yd / (I[d] * ye);
  double c0 = mu0[e] / be_, s0 = mu0[s] / bs_;
  const double h = std::sqrt(c0 * c0 + s0 * s0);
  c0 /= h;
  s0 /= h;
  q_form_ = I[d] > I[e];
  if (q_form_) {
    rate_ = time_scale / I[d];
    coef_ = (I[d] - I[e]) / (I[e] * I[d] * nu);
  } else {
    rate_ = time_scale / I[e];
    coef_ = (I[e] - I[d]) / (I[e] * I[d] * nu);
  }
  if (kp2 == 0.0) {
    // The separatrix: sn = tanh, cn = dn = sech > 0; m_e keeps its sign, which
    // the (e, s) sign flip (a symmetry of Euler's equations) makes positive.
    kind_ = Kind::separatrix;
    K_ = jac_.K();
    if (c0 < 0.0) {
      be_ = -be_;
      bs_ = -bs_;
      c0 = -c0;
      s0 = -s0;
    }
    v0_ = std::asinh(s0 / std::max(c0, 1e-300));
  } else {
    kind_ = Kind::elliptic;
    K_ = jac_.K();
    const double d0 = std::sqrt(kp2 + k2 * c0 * c0);
    const double rf = carlson_rf(c0 * c0, d0 * d0, 1.0);
    // F(phi0) for phi0 = atan2(s0, c0) in (-pi, pi]: F(pi - phi) = 2K - F(phi).
    v0_ = c0 >= 0.0 ? s0 * rf : std::copysign(2.0 * K_, s0) - s0 * rf;
    if (q_form_)
      xc_ = N_ / 3.0 * carlson_rj(0.0, kp2, 1.0, 1.0 + N_);
    else
      xc_ = (K_ + N_ * kp2 / (3.0 * (1.0 + N_)) * carlson_rj(0.0, kp2, 1.0, kp2 / (1.0 + N_))) / (1.0 + N_);
  }
  vec3 mu;
  x0_ = body_state(0.0, &mu);
  c_ = quat_normalize(qp0 * quat_conj(a_of(mu0)));
}

double TorqueFreeMotion::q_of(double s, double c, double d) const {
  return N_ / 3.0 * s * s * s * carlson_rj(c * c, d * d, 1.0, 1.0 + N_ * s * s);
}

double TorqueFreeMotion::body_state(double t, vec3* mu) const {
  const double v = v0_ + nu_ * t;
  double sn, cn, dn, x;
  if (kind_ == Kind::separatrix) {
    sn = std::tanh(v);
    cn = dn = 1.0 / std::cosh(v);
    if (std::abs(v) <= 4.0) {
      x = q_of(sn, cn, dn);
    } else {  // Q(v) = (N v - sqrt(N) atan(sqrt(N) tanh v)) / (1 + N), no cancellation here
      const double rn = std::sqrt(N_);
      x = (N_ * v - rn * std::atan(rn * sn)) / (1.0 + N_);
    }
  } else {
    // v = j K + w, |w| <= K/2: sn, cn, dn of w, not of v, so that near a
    // multiple of K (where cn or dn is small) none of them loses relative
    // precision; v's functions by the quarter-period shifts.
    const double j = std::nearbyint(v / K_);
    const double w = v - j * K_;
    double s, c, d;
    jac_.sncndn(w, &s, &c, &d);
    const double kp2 = jac_.kp2(), kp = std::sqrt(kp2);
    const bool odd = std::fmod(j, 2.0) != 0.0;
    const double n1 = 1.0 + N_;
    if (!odd) {
      // Q(w) = N/3 sn^3 RJ(cn^2, dn^2, 1, 1 + N sn^2); P(w) = w - Q(w).
      const double qw = q_of(s, c, d);
      x = j * xc_ + (q_form_ ? qw : w - qw);
      sn = s, cn = c, dn = d;
    } else {
      // About K: sn(K + u) = cd u turns both integrands into multiples of
      // cn^2 / (1 - n' sn^2) and 1 / (1 - n' sn^2), n' = (k^2 + N) / (1 + N):
      // P(K + w) - P(K) = (w + N k'^2 / (3 (1 + N)) s^3 RJ(c^2, d^2, 1, p)) / (1 + N),
      // Q(K + w) - Q(K) = N / (1 + N) (w - k'^2 / (3 (1 + N)) s^3 RJ(c^2, d^2, 1, p)),
      // p = (d^2 + N c^2) / (1 + N) = 1 - (k^2 + N) / (1 + N) s^2.
      const double rj = s * s * s * carlson_rj(c * c, d * d, 1.0, (d * d + N_ * c * c) / n1) / (3.0 * n1);
      x = j * xc_ + (q_form_ ? N_ / n1 * (w - kp2 * rj) : (w + N_ * kp2 * rj) / n1);
      // sn(K + w) = cn w / dn w, cn(K + w) = -k' sn w / dn w, dn(K + w) = k' / dn w.
      sn = c / d;
      cn = -kp * s / d;
      dn = kp / d;
    }
    // j mod 4 in {2, 3}: a further half period (sn, cn change sign).
    if (std::fmod(std::floor(j / 2.0), 2.0) != 0.0) sn = -sn, cn = -cn;
  }
  vec3 m(0.0);
  m[ie_] = be_ * cn;
  m[is_] = bs_ * sn;
  m[id_] = bd_ * dn;
  *mu = m / std::sqrt(glm::dot(m, m));  // |m| = 1 to rounding: no scaling needed
  return x;
}

quat TorqueFreeMotion::a_of(const vec3& mu) const {
  vec3 axis(0.0);
  axis[ie_] = 1.0;
  const vec3 a1 = vec_normalize(glm::cross(axis, mu));
  const vec3 a2 = glm::cross(mu, a1);
  mat3 A;  // rows a1, a2, mu (GLM: A[col][row])
  for (int col = 0; col < 3; ++col) {
    A[col][0] = a1[col];
    A[col][1] = a2[col];
    A[col][2] = mu[col];
  }
  return quat_from_matrix(A);
}

void TorqueFreeMotion::at(double t, quat* q, vec3* omega) const {
  if (kind_ == Kind::steady) {
    const double n = safe_norm(omega0_.x, omega0_.y, omega0_.z);
    *q = n == 0.0 ? q0_ : quat_normalize(quat_from_axis_angle(omega0_, n * t) * q0_);
    *omega = omega0_;
    return;
  }
  if (kind_ == Kind::axisymmetric) {
    const quat qp = quat_from_axis_angle(lhat_, precession_rate_ * t) * c_ *
                    quat_from_axis_angle(precession_axis_, -spin_rate_ * t);
    const vec3 m = quat_rotate(quat_from_axis_angle(precession_axis_, spin_rate_ * t), m0_);
    *q = quat_normalize(qp * frame_conj_);
    *omega = quat_rotate(qp, m / moments_);
    return;
  }
  vec3 mu;
  const double psi = rate_ * t + coef_ * (body_state(t, &mu) - x0_);
  const quat rz(std::cos(0.5 * psi), 0.0, 0.0, std::sin(0.5 * psi));
  const quat qp = c_ * rz * a_of(mu);
  *q = quat_normalize(qp * frame_conj_);
  *omega = quat_rotate(qp, G_ * mu / moments_);
}

// ---------------------------------------------------------------------------

void spin_integrate(const Principal& body, const quat& q0, const vec3& omega0, double dt, int steps,
                    SpinMethod method, double* q_out, double* omega_out) {
  const vec3 I = body.moments;
  const quat pc = quat_conj(body.frame);
  quat prev = quat_normalize(q0);
  quat_to_wxyz(prev, q_out);
  vec3_to(omega0, omega_out);
  // Row i: q (normalized, on prev's hemisphere) and omega.
  auto emit = [&](int i, const quat& q_in, const vec3& w) {
    quat q = quat_normalize(q_in);
    if (glm::dot(q, prev) < 0.0) q = -q;
    prev = q;
    quat_to_wxyz(q, q_out + 4 * static_cast<std::size_t>(i));
    vec3_to(w, omega_out + 3 * static_cast<std::size_t>(i));
  };
  if (method == SpinMethod::exact) {
    const TorqueFreeMotion motion(body, q0, omega0);
    quat q;
    vec3 w;
    for (int i = 1; i <= steps; ++i) {
      motion.at(static_cast<double>(i) * dt, &q, &w);
      emit(i, q, w);
    }
    return;
  }
  quat qp = quat_normalize(prev * body.frame);  // principal to world
  if (method == SpinMethod::implicit) {
    vec3 w = omega0;
    const mat3 Id(vec3(I.x, 0, 0), vec3(0, I.y, 0), vec3(0, 0, I.z));
    for (int i = 1; i <= steps; ++i) {
      // Bullet's implicit gyroscopic step: one Newton step on
      // f(w') = I (w' - w) + dt w' x I w' = 0 from w' = w, in the body frame.
      const vec3 wb = quat_rotate(quat_conj(qp), w);
      const vec3 Iw = I * wb;
      const vec3 f = dt * glm::cross(wb, Iw);
      const mat3 J = Id + dt * (skew(wb) * Id - skew(Iw));
      w = quat_rotate(qp, wb - glm::inverse(J) * f);
      qp = quat_normalize(exp_step(w, dt) * qp);
      emit(i, qp * pc, w);
    }
    return;
  }
  const vec3 L = quat_rotate(qp, I * quat_rotate(quat_conj(qp), omega0));
  auto rate = [&](const quat& q) { return 0.5 * spin_product(spin_of(I, quat_normalize(q), L), q); };
  for (int i = 1; i <= steps; ++i) {
    if (method == SpinMethod::euler) {
      qp = quat_normalize(qp + dt * rate(qp));
    } else {
      const quat k1 = rate(qp);
      const quat k2 = rate(qp + (0.5 * dt) * k1);
      const quat k3 = rate(qp + (0.5 * dt) * k2);
      const quat k4 = rate(qp + dt * k3);
      qp = quat_normalize(qp + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
    }
    emit(i, qp * pc, spin_of(I, qp, L));
  }
}

double spin_energy(const Principal& body, const quat& q, const vec3& omega) {
  const quat qp = quat_normalize(quat_normalize(q) * body.frame);
  const vec3 wb = quat_rotate(quat_conj(qp), omega);
  return 0.5 * glm::dot(wb, body.moments * wb);
}

vec3 spin_momentum(const Principal& body, const quat& q, const vec3& omega) {
  const quat qp = quat_normalize(quat_normalize(q) * body.frame);
  return quat_rotate(qp, body.moments * quat_rotate(quat_conj(qp), omega));
}

}  // namespace rotkit::physics
