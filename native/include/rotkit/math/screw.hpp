// Screw motion: screw parameters and powers of dual quaternions.
// Conventions: rotkit/conventions.hpp and rotkit/math/dualquat.hpp.
//
// A unit dq with real part (cos h, sin h l), h = angle / 2, is a rotation by
// `angle` about the line {point + s l} followed by a slide of `displacement`
// along l. Everything here works from h = atan2(|v|, w) and the translation
// t = dq_translation, split into t_par = (t . l) l and t_perp; no formula
// divides by sin or tan of a small angle except the (inherently unbounded)
// point on the axis, which is only computed for sin h > kScrewMinSinHalf.
#pragma once

#include "rotkit/math/dualquat.hpp"

namespace rotkit::math {

// Below this sin(angle / 2) a dq counts as a pure translation in screw_from_dq.
constexpr double kScrewMinSinHalf = 1e-12;

struct Screw {
  vec3 axis{0.0, 0.0, 1.0};   // unit direction l
  vec3 point{0.0, 0.0, 0.0};  // the point of the axis nearest the origin
  double angle = 0.0;         // radians, in [0, pi]
  double displacement = 0.0;  // slide along axis
};

// Screw parameters of dq_normalize(d), taken with real w >= 0 (angle <= pi).
// Pure translation (sin(angle/2) <= kScrewMinSinHalf): angle 0, point 0, axis
// t / |t| (or (0, 0, 1) for the identity), displacement |t|.
Screw screw_from_dq(const DualQuat& d);

// Unit dq of a screw motion; axis is normalized (|axis| > 0); only the part of
// point perpendicular to the axis matters.
DualQuat dq_from_screw(const Screw& s);

// d^t: the screw motion of dq_normalize(d) (real w >= 0 representative, so the
// short way) with angle and displacement scaled by t. Closed form, smooth as the
// angle goes to 0 (pure translation: t * translation) and to pi.
DualQuat dq_pow(const DualQuat& d, double t);

}  // namespace rotkit::math
