#include "rotkit/math/screw.hpp"

#include <cfloat>
#include <cmath>

#include "rotkit/math/quat.hpp"
#include "rotkit/math/series.hpp"

namespace rotkit::math {
namespace {

// A unit dq with real w >= 0, split into what every screw formula needs.
struct Parts {
  quat real;        // w >= 0
  double h;         // angle / 2 in [0, pi/2]
  double sin_h;     // |vector part of real|
  vec3 axis;        // l (arbitrary, (0, 0, 1), when sin_h underflows)
  vec3 t;           // translation
};

Parts split(const DualQuat& d_in) {
  DualQuat d = dq_normalize(d_in);
  if (d.real.w < 0.0) d = {-d.real, -d.dual};
  Parts p;
  p.real = d.real;
  const vec3 v(d.real.x, d.real.y, d.real.z);
  p.sin_h = glm::length(v);
  p.h = std::atan2(p.sin_h, d.real.w);
  p.axis = p.sin_h > 1e-150 ? v / p.sin_h : vec3(0.0, 0.0, 1.0);
  p.t = dq_translation(d);
  return p;
}

}  // namespace

Screw screw_from_dq(const DualQuat& d) {
  const Parts p = split(d);
  Screw s;
  if (p.sin_h <= kScrewMinSinHalf) {
    const double n = glm::length(p.t);
    s.axis = n > 0.0 ? p.t / n : vec3(0.0, 0.0, 1.0);
    s.displacement = n;
    return s;
  }
  s.axis = p.axis;
  s.angle = 2.0 * p.h;
  s.displacement = glm::dot(p.t, p.axis);
  const vec3 u = p.t - s.displacement * p.axis;  // t_perp = (I - R) point
  // point = 1/2 (u + cot(h) l x u), perpendicular to l.
  s.point = 0.5 * (u + (p.real.w / p.sin_h) * glm::cross(p.axis, u));
  return s;
}

DualQuat dq_from_screw(const Screw& s) {
  const vec3 l = vec_normalize(s.axis);
  const vec3 p = s.point - glm::dot(s.point, l) * l;
  const double h = 0.5 * s.angle;
  const double sh = std::sin(h), ch = std::cos(h);
  const quat r(ch, sh * l.x, sh * l.y, sh * l.z);
  // t = (I - R) p + d l, with (I - R) p = 2 sin^2 h p - sin(2h) l x p for p _|_ l.
  const vec3 t = 2.0 * sh * sh * p - 2.0 * sh * ch * glm::cross(l, p) + s.displacement * l;
  return {r, 0.5 * (quat(0.0, t.x, t.y, t.z) * r)};
}

DualQuat dq_pow(const DualQuat& d, double t) {
  const Parts p = split(d);
  // Rotation part: (cos th, f v) with f = sin(th) / sin(h), never dividing by sin h.
  const double f = sin_ratio(t, p.h);
  const double th = t * p.h;
  const quat r(std::cos(th), f * p.real.x, f * p.real.y, f * p.real.z);
  // Translation: t along the axis scales by t; the perpendicular part u
  // becomes f (cos((1 - t) h) u - sin((1 - t) h) l x u) (the chord of the
  // circle about the axis, written without the point on the axis).
  const double along = glm::dot(p.t, p.axis);
  const vec3 u = p.t - along * p.axis;
  const double g = (1.0 - t) * p.h;
  const vec3 tt = t * along * p.axis + f * (std::cos(g) * u - std::sin(g) * glm::cross(p.axis, u));
  return {r, 0.5 * (quat(0.0, tt.x, tt.y, tt.z) * r)};
}

}  // namespace rotkit::math
