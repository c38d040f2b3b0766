// Jacobi elliptic functions and Carlson's symmetric elliptic integrals, for the
// exact torque-free rigid body (rotkit/physics/spin.hpp). Our own code: the
// arithmetic-geometric mean (descending Landen) for sn, cn, dn and K (Abramowitz
// & Stegun 16.4, 17.6), Carlson's duplication algorithms for RF and RJ
// (B. C. Carlson, "Numerical computation of real or complex elliptic
// integrals", Numer. Algorithms 10, 1995).
//
// The modulus is given twice, as k^2 and as the complementary k'^2 = 1 - k^2,
// each accurate in its own right: near k = 1 (k' -> 0) 1 - k^2 would lose all
// of k' to cancellation.
#pragma once

namespace rotkit::physics {

// The AGM sequence of one modulus, computed once and shared by every
// evaluation of sn, cn, dn at that modulus.
class JacobiElliptic {
 public:
  // k2 = k^2 in [0, 1], kp2 = k'^2 = 1 - k^2 (both >= 0; their sum is taken as 1).
  JacobiElliptic(double k2, double kp2);

  double k2() const { return k2_; }    // k^2
  double kp2() const { return kp2_; }  // k'^2
  // Complete elliptic integral of the first kind K(k) = pi / (2 AGM(1, k'));
  // +inf for k = 1.
  double K() const { return K_; }

  // sn, cn, dn of u (any real u; reduced by the period 4K first, for k = 1
  // sn = tanh u, cn = dn = sech u). Accurate to a few ulp of 1 in absolute
  // terms for |u| <= K; dn = sqrt(k'^2 + k^2 cn^2) has no cancellation.
  void sncndn(double u, double* sn, double* cn, double* dn) const;

 private:
  static constexpr int kMaxTerms = 16;
  double k2_, kp2_, K_;
  double aN_ = 1.0;  // the AGM a_N
  int n_ = 0;        // terms of the descending Landen sequence
  double ratio_[kMaxTerms] = {};       // c_n / a_n, n = 1..N
  double complement_[kMaxTerms] = {};  // 1 - c_n / a_n = b_{n-1} / a_n (no cancellation)
  void sncndn_reduced(double u, double* sn, double* cn, double* dn) const;
};

// K(k) from k'^2 = 1 - k^2 (the complementary parameter, exact near k = 1).
double elliptic_k(double kp2);

// Carlson's RF(x, y, z) = 1/2 int_0^inf dt / sqrt((t+x)(t+y)(t+z)); x, y, z >= 0,
// at most one of them 0. Relative error a few ulp.
double carlson_rf(double x, double y, double z);

// Carlson's RJ(x, y, z, p) = 3/2 int_0^inf dt / ((t+p) sqrt((t+x)(t+y)(t+z)));
// x, y, z >= 0 with at most one 0, p > 0. Relative error a few ulp.
double carlson_rj(double x, double y, double z, double p);

}  // namespace rotkit::physics
