// Spin of a free rigid body (no torque): the orientation and angular velocity
// of one body over time from its inertia, by four methods (the talk's "Time
// Integration" and "Orientation Updates (Euler vs RK4)" slides).
// Conventions: rotkit/conventions.hpp. Here in particular:
//  * q is the body-to-world rotation [w, x, y, z]: v_world = R(q) v_body;
//  * omega is the WORLD-frame angular velocity (rad/s): dq/dt = 1/2 (0, omega) q;
//  * the inertia is about the center of mass, in body coordinates;
//  * angular momentum L = R J R^T omega (world), kinetic energy E = 1/2 omega . L.
// Equations (principal frame, moments I, body spin w, body momentum m = I w):
//   I dw/dt = (I w) x w (Euler's equations), and L = R(q) m is constant.
#pragma once

#include "rotkit/conventions.hpp"
#include "rotkit/physics/elliptic.hpp"

namespace rotkit::physics {

// How spin_integrate advances the state by one step dt.
enum class SpinMethod {
  euler,     // the slide's forward Euler, q += dt/2 (0, omega(q)) q, normalized, with
             // omega(q) = R I^-1 R^T L and L held fixed: |L| kept, energy rises
  rk4,       // classical Runge-Kutta on the same q' = 1/2 (0, omega(q)) q, normalized
  implicit,  // a gyroscopic-implicit step as physics engines use (Bullet's implicit
             // gyroscopic term): one Newton step on I (w' - w) + dt w' x I w' = 0 in
             // the body frame, then q <- exp(dt omega'/2) q; stable, loses energy
  exact,     // the closed-form torque-free solution (Jacobi elliptic functions for the
             // body spin, an elliptic integral of the third kind for the rotation
             // about L): exact to rounding at any dt
};

// A body's principal frame: J = R(frame) diag(moments) R(frame)^T in body coordinates.
struct Principal {
  vec3 moments{1.0};  // principal moments of inertia (kg m^2), all > 0
  quat frame{1.0, 0.0, 0.0, 0.0};  // unit: R(frame) maps principal to body coordinates
};

// Why an inertia is not a rigid body's (the binding words it).
enum class InertiaProblem {
  none,
  non_positive,   // a principal moment <= 0
  triangle,       // a moment exceeds the sum of the other two by more than 1e-12 relative
  not_symmetric,  // |J_ij - J_ji| > 1e-12 max |J|
};

// Principal frame of principal moments given along the body axes (frame = identity).
InertiaProblem principal_from_moments(const vec3& moments, Principal* out);

// Principal frame of a body-frame tensor J (about the center of mass) by
// rotkit::diagonalize (Jacobi rotations in a quaternion).
InertiaProblem principal_from_tensor(const mat3& J, Principal* out);

// The exact torque-free motion of one body, set up once and evaluated at any
// time t (seconds after the initial state): cost independent of t.
// After Celledoni, Fasso, Safstrom, Zanna (2008): the body spin from sn, cn, dn,
// the rotation as (the rotation taking the body's L direction to the world's)
// composed with the angle psi(t) about L, psi from Carlson's RJ.
class TorqueFreeMotion {
 public:
  // q0: body-to-world orientation (any nonzero norm; normalized), omega0: world spin (rad/s).
  TorqueFreeMotion(const Principal& body, const quat& q0, const vec3& omega0);

  // Orientation (unit, body-to-world) and world angular velocity at time t.
  void at(double t, quat* q, vec3* omega) const;

 private:
  enum class Kind { steady, axisymmetric, elliptic, separatrix };
  Kind kind_ = Kind::steady;
  quat frame_conj_;   // conj(body.frame): principal -> body
  quat q0_;           // normalized initial orientation (steady motion)
  vec3 omega0_;       // initial world spin (steady motion)
  vec3 moments_;      // principal moments
  int ie_ = 0, is_ = 1, id_ = 2;  // cn, sn, dn axes (d: the axis the body momentum circles)
  double be_ = 0, bs_ = 0, bd_ = 0;  // amplitudes of m along them (signs folded in)
  double nu_ = 0, v0_ = 0;           // phase v = v0 + nu t
  double N_ = 0;                     // m_e^2 amplitude over m_d^2 amplitude
  double G_ = 0;                     // |L|
  bool q_form_ = true;  // psi from Q (I_d > I_e) or from P (I_d < I_e); see spin.cpp
  double rate_ = 0, coef_ = 0;  // psi(t) = rate t + coef (X(v) - X(v0)), X = Q or P
  double x0_ = 0;               // X(v0)
  double xc_ = 0;               // X(K) (Q form) or P(K) (P form)
  double K_ = 0;                // K(k), +inf on the separatrix
  quat c_;                      // q0 (principal) * conj(A(m0)); axisymmetric: q0 (principal)
  vec3 lhat_, precession_axis_, m0_;  // axisymmetric: L / |L| (world), e_d, m(0) (principal)
  double spin_rate_ = 0;              // axisymmetric: W (rad/s) about e_d
  double precession_rate_ = 0;        // axisymmetric: |L| / I_perp (rad/s) about L
  JacobiElliptic jac_{0.0, 1.0};

  // mu = m / |m| at time t; returns X(v(t)) (Q or P of the phase).
  double body_state(double t, vec3* mu) const;
  double q_of(double sn, double cn, double dn) const;  // Q(r) for |r| <= K/2
  quat a_of(const vec3& m) const;
};

// q: (steps + 1) x 4 values [w, x, y, z], omega: (steps + 1) x 3 (world, rad/s):
// the state at t = i dt, i = 0..steps (row 0 is q0 / |q0|, omega0). Consecutive
// q lie on one hemisphere (dot >= 0). steps >= 1; q0 nonzero; dt finite.
void spin_integrate(const Principal& body, const quat& q0, const vec3& omega0, double dt, int steps,
                    SpinMethod method, double* q, double* omega);

// Kinetic energy 1/2 omega . J_world omega (J) of the body at orientation q, world spin omega.
double spin_energy(const Principal& body, const quat& q, const vec3& omega);

// World angular momentum J_world omega = R(q) J R(q)^T omega (kg m^2 / s).
vec3 spin_momentum(const Principal& body, const quat& q, const vec3& omega);

}  // namespace rotkit::physics
