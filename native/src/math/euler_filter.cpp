#include "rotkit/math/euler_filter.hpp"

#include <cmath>

#include "rotkit/parallel.hpp"

namespace rotkit::math {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// The middle (second applied) axis of each order, as EulerOrder lists them.
int middle_axis(EulerOrder o) {
  switch (o) {
    case EulerOrder::xyz:
    case EulerOrder::zyx:
      return 1;
    case EulerOrder::xzy:
    case EulerOrder::yzx:
      return 2;
    case EulerOrder::yxz:
    case EulerOrder::zxy:
      return 0;
  }
  return 1;
}

// e moved by whole turns per angle to within half a turn of `toward`; turns
// (integers, as doubles) into *turns.
vec3 unwrap_toward(const vec3& e, const vec3& toward, vec3* turns) {
  vec3 out;
  for (int c = 0; c < 3; ++c) {
    const double t = std::nearbyint((toward[c] - e[c]) / kTwoPi);
    (*turns)[c] = t;
    out[c] = e[c] + kTwoPi * t;
  }
  return out;
}

double distance2(const vec3& a, const vec3& b) {
  const vec3 d = a - b;
  return d.x * d.x + d.y * d.y + d.z * d.z;
}

}  // namespace

vec3 euler_alternate(const vec3& e, EulerOrder order) {
  const int j = middle_axis(order);
  vec3 out(e[0] + kPi, e[1] + kPi, e[2] + kPi);
  out[j] = kPi - e[j];
  return out;
}

std::size_t euler_filter(const double* angles, std::size_t n, EulerOrder order, const double* start, double* out,
                         std::uint8_t* alternate) {
  std::size_t flips = 0;
  vec3 prev, prev_turns(0.0);
  bool prev_alt = false;
  for (std::size_t f = 0; f < n; ++f) {
    const vec3 e = vec3_from(angles + 3 * f);
    vec3 chosen, turns(0.0);
    bool alt = false;
    if (f == 0 && !start) {
      chosen = e;
    } else {
      const vec3 toward = f == 0 ? vec3_from(start) : prev;
      vec3 t0, t1;
      const vec3 c0 = unwrap_toward(e, toward, &t0);
      const vec3 c1 = unwrap_toward(euler_alternate(e, order), toward, &t1);
      const double d0 = distance2(c0, toward), d1 = distance2(c1, toward);
      // A tie keeps the previous frame's set, so an exact tie never flips.
      alt = d1 < d0 || (d1 == d0 && prev_alt);
      chosen = alt ? c1 : c0;
      turns = alt ? t1 : t0;
    }
    if (f > 0 && (alt != prev_alt || turns != prev_turns)) ++flips;
    vec3_to(chosen, out + 3 * f);
    if (alternate) alternate[f] = alt ? 1 : 0;
    prev = chosen;
    prev_turns = turns;
    prev_alt = alt;
  }
  return flips;
}

void euler_filter_sequences(const double* angles, std::size_t count, std::size_t n, EulerOrder order,
                            const double* start, double* out, std::uint8_t* alternate, std::int64_t* flips) {
  const std::size_t min_sequences = n ? (kParallelItems + n - 1) / n : count + 1;
  split_in_two(count, min_sequences < 2 ? 2 : min_sequences, [&](std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s)
      flips[s] = static_cast<std::int64_t>(euler_filter(angles + 3 * n * s, n, order, start ? start + 3 * s : nullptr,
                                                        out + 3 * n * s, alternate ? alternate + n * s : nullptr));
  });
}

}  // namespace rotkit::math
