#include "rotkit/anim/fitted.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "rotkit/math/quat.hpp"
#include "rotkit/parallel.hpp"

namespace rotkit::anim {
namespace {

constexpr double kEps = 1e-3;  // frames
constexpr double kTwoPi = 6.28318530717958647692;

double round32(double v) { return static_cast<double>(static_cast<float>(v)); }

bool kink(const FitGrid& g, std::size_t i) { return g.kinks == nullptr || g.kinks[i] != 0; }

// Where frame i's samples sit on the grid: m2 (or npos), m1, at, p1, p2 (or npos).
struct FrameSlots {
  std::size_t m2, m1, at, p1, p2;
};
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// The grid in time order, frame by frame: calls sample(time, kind) for each (kind: -2, -1, 0, 1, 2 the
// frame's neighbours, 3 a check sample inside an interval) and frame(i, slots) once a frame's are placed.
template <class Sample, class Frame>
void walk_grid(const FitGrid& g, double eps, Sample&& sample, Frame&& frame) {
  const std::size_t n = std::max<std::size_t>(1, g.subframes);
  std::size_t t = 0;
  for (std::size_t i = 0; i < g.frames; ++i) {
    const double f = g.every[i];
    FrameSlots s{kNone, kNone, kNone, kNone, kNone};
    const bool k = kink(g, i);
    if (k) sample(f - 2.0 * eps, -2), s.m2 = t++;
    sample(f - eps, -1), s.m1 = t++;
    sample(f, 0), s.at = t++;
    sample(f + eps, 1), s.p1 = t++;
    if (k) sample(f + 2.0 * eps, 2), s.p2 = t++;
    frame(i, s);
    if (i + 1 < g.frames) {
      const double gap = g.every[i + 1] - f;
      for (std::size_t j = 1; j < n; ++j, ++t) sample(f + gap * (static_cast<double>(j) / static_cast<double>(n)), 3);
    }
  }
}

// The rotation of source channels v in mode m (quaternion normalized; axis-angle with a zero axis none).
quat rotation_of(const double* v, const RotationMode& m) {
  switch (m.kind) {
    case ChannelMode::quaternion: {
      const double nn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      return quat(v[0] / nn, v[1] / nn, v[2] / nn, v[3] / nn);
    }
    case ChannelMode::axis_angle: {
      const vec3 axis(v[1], v[2], v[3]);
      return std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z) > 0.0
                 ? math::quat_from_axis_angle(axis, v[0])
                 : quat(1.0, 0.0, 0.0, 0.0);
    }
    case ChannelMode::euler:
    default:
      return math::quat_from_euler(vec3(v[0], v[1], v[2]), m.order);
  }
}

// Axis-angle channels [angle, x, y, z] of a unit quaternion: angle 2 atan2(|v|, w), the axis v / |v|
// (`fallback` where v is zero).
void axis_angle_of(const quat& q, const double* fallback, double* out) {
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  out[0] = 2.0 * std::atan2(s, q.w);
  if (s > 0.0) {
    out[1] = q.x / s, out[2] = q.y / s, out[3] = q.z / s;
  } else {
    out[1] = fallback[0], out[2] = fallback[1], out[3] = fallback[2];
  }
}

// The channels in mode m of the rotation q nearest ref (#k): the quaternion's sign, the axis-angle's sign
// and turn, the compatible Euler solution.
void nearest_channels(const quat& q, const RotationMode& m, const double* ref, double* out) {
  switch (m.kind) {
    case ChannelMode::quaternion: {
      const double d = q.w * ref[0] + q.x * ref[1] + q.y * ref[2] + q.z * ref[3];
      const double sg = d < 0.0 ? -1.0 : 1.0;
      out[0] = sg * q.w, out[1] = sg * q.x, out[2] = sg * q.y, out[3] = sg * q.z;
      return;
    }
    case ChannelMode::axis_angle: {
      axis_angle_of(q, ref + 1, out);
      if (out[1] * ref[1] + out[2] * ref[2] + out[3] * ref[3] < 0.0)
        for (int c = 0; c < 4; ++c) out[c] = -out[c];
      out[0] += kTwoPi * std::nearbyint((ref[0] - out[0]) / kTwoPi);
      return;
    }
    case ChannelMode::euler:
    default:
      vec3_to(math::euler_from_quat_compatible(q, m.order, vec3_from(ref)), out);
      return;
  }
}

// Scratch arrays that keep their memory from one call to the next on the same thread (fresh pages cost
// more than the arithmetic here). Bind the result to a reference before a second thread uses it: the name
// would be that thread's own.
std::vector<double>& scratch(int which, std::size_t size) {
  thread_local std::vector<double> buffers[7];
  std::vector<double>& b = buffers[which];
  if (b.size() < size) b.resize(size);
  return b;
}

std::vector<std::uint8_t>& scratch_bytes(std::size_t size) {
  thread_local std::vector<std::uint8_t> b;
  if (b.size() < size) b.resize(size);
  return b;
}

// Skipping an interval's inner samples (see fit_conversion): at most this turn (radians) across it, and
// the middle angle within this of 0 (radians) at both ends.
constexpr double kSkipTurn = 0.3;
constexpr double kSkipMiddle = 0.9;

// The middle axis of an order (the angle that meets +-90 degrees at gimbal lock): XYZ's Y.
int middle_axis(math::EulerOrder o) {
  switch (o) {
    case math::EulerOrder::xyz:
    case math::EulerOrder::zyx:
      return 1;
    case math::EulerOrder::xzy:
    case math::EulerOrder::yzx:
      return 2;
    default:
      return 0;
  }
}

double l1(const vec3& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); }

// |p - q| with q on p's hemisphere: 2 sin(angle / 4) of the angle between them (angle <= 2.2 |p - q| for
// angles under 1.4 rad).
double chord(const double* p, const double* q) {
  double d = 0.0, s = 0.0;
  for (int c = 0; c < 4; ++c) d += (p[c] - q[c]) * (p[c] - q[c]), s += (p[c] + q[c]) * (p[c] + q[c]);
  return std::sqrt(std::min(d, s));
}

// The two Euler solutions of sample t's rotation (target delta removed) into e1, e2.
void solutions_at(const std::vector<double>& qd, std::size_t t, const quat& to_target, math::EulerOrder order,
                  std::vector<double>& e1, std::vector<double>& e2) {
  vec3 b;
  vec3_to(math::euler_solutions_from_quat(math::quat_mul(to_target, quat_from_wxyz(&qd[4 * t])), order, &b),
          &e1[3 * t]);
  vec3_to(b, &e2[3 * t]);
}

// Grid sample t's time, as text.
std::string time_of(const FitGrid& g, std::size_t t);

}  // namespace

double fit_grid_eps(const FitGrid& g) {
  if (g.frames < 2) return kEps;
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < g.frames; ++i) gap = std::min(gap, g.every[i] - g.every[i - 1]);
  return kEps * std::min(1.0, gap * static_cast<double>(std::max<std::size_t>(1, g.subframes)));
}

std::size_t fit_grid_size(const FitGrid& g) {
  std::size_t kinks = 0;
  for (std::size_t i = 0; i < g.frames; ++i) kinks += kink(g, i) ? 1 : 0;
  return fit_check_size(g) + 2 * g.frames + 2 * kinks;
}

std::size_t fit_check_size(const FitGrid& g) {
  return g.frames ? (g.frames - 1) * std::max<std::size_t>(1, g.subframes) + 1 : 0;
}

void fit_grid_times(const FitGrid& g, double* times) {
  std::size_t t = 0;
  walk_grid(g, fit_grid_eps(g), [&](double x, int) { times[t++] = x; }, [](std::size_t, const FrameSlots&) {});
}

void fit_check_times(const FitGrid& g, double* times) {
  std::size_t s = 0;
  walk_grid(g, fit_grid_eps(g), [&](double x, int kind) {
    if (kind == 0 || kind == 3) times[s++] = x;
  }, [](std::size_t, const FrameSlots&) {});
}

namespace {
std::string time_of(const FitGrid& g, std::size_t t) {
  std::vector<double> times(fit_grid_size(g));
  fit_grid_times(g, times.data());
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", times[t]);
  return buf;
}
}  // namespace

Status fit_conversion(const double* src, const FitGrid& g, const FitSettings& s, const FitOutput& out) {
  const std::size_t T = fit_grid_size(g), S = fit_check_size(g), F = g.frames;
  const std::size_t ks = s.source.channels(), k = s.target.channels();
  const double eps = fit_grid_eps(g);
  const bool target_euler = s.target.kind == ChannelMode::euler;
  const bool same_delta = s.delta_source == s.delta_target || s.delta_source == -s.delta_target;
  const bool same = target_euler && s.source.kind == ChannelMode::euler && s.source.order == s.target.order &&
                    same_delta;
  const quat to_target = math::quat_conj(s.delta_target);

  // 1. Checks, then every sample's rotation (source delta on) and, for an Euler target, its two solutions
  //    (the costly part, on two threads).
  double largest = 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    bool zero = s.source.kind == ChannelMode::quaternion;
    for (std::size_t c = 0; c < ks; ++c) {
      const double v = src[c * T + t];
      if (!std::isfinite(v)) return Status(Code::invalid_argument, "the source is NaN or inf at time " + time_of(g, t));
      largest = std::max(largest, std::abs(v));
      zero = zero && static_cast<float>(v) == 0.0f;
    }
    if (zero) return Status(Code::degenerate, "the quaternion channels are zero at time " + time_of(g, t));
  }
  std::vector<double>& qd = scratch(0, 4 * T);    // T by 4: the rotations
  std::vector<double>& e1 = scratch(1, 3 * T);    // T by 3: an Euler target's two solutions
  std::vector<double>& e2 = scratch(2, 3 * T);
  std::vector<double>& dense = scratch(3, k * T);  // T by k: the new channels, continuous
  // The check samples inside the frame intervals (kind 3): an Euler target's solutions there only keep the
  // channels continuous from frame to frame, and are skipped where that is certain without them (below).
  std::vector<std::uint8_t>& inner = scratch_bytes(T);
  {
    std::size_t t = 0;
    walk_grid(g, eps, [&](double, int kind) { inner[t++] = kind == 3; }, [](std::size_t, const FrameSlots&) {});
  }
  const bool euler_solutions = target_euler && !same;
  const bool may_skip = euler_solutions && out.dense == nullptr;
  split_in_two(T, kParallelItems, [&](std::size_t t0, std::size_t t1) {
    double v[4];
    for (std::size_t t = t0; t < t1; ++t) {
      for (std::size_t c = 0; c < ks; ++c) v[c] = src[c * T + t];
      const quat q = math::quat_mul(s.delta_source, rotation_of(v, s.source));
      quat_to_wxyz(q, &qd[4 * t]);
      if (euler_solutions && !(may_skip && inner[t])) solutions_at(qd, t, to_target, s.target.order, e1, e2);
    }
  });

  // 2. The new channels along the grid: each sample's nearest the one before.
  if (same) {
    for (std::size_t t = 0; t < T; ++t)
      for (std::size_t c = 0; c < 3; ++c) dense[3 * t + c] = src[c * T + t];
  } else if (target_euler) {
    // Frame by frame; an interval's inner samples are left out where the rotation turns less than kSkipTurn
    // across it (chords between its samples, an upper bound of the angles) and the middle angle b stays
    // within kSkipMiddle of 0 at both ends: then |b| < 1.2 along it, the Euler rates are at most
    // (1 + tan |b|) and 1 / cos |b| times the angular speed, so the first and last angles move less than
    // 1.1 rad and the middle one 0.3 rad across the interval while the other solution stays more than 4.3
    // rad (L1) away: the first sample after the interval takes the same solution and turns from the last
    // one before it as from the inner samples, to the bit.
    const int mid = middle_axis(s.target.order);
    vec3 prev;
    std::size_t t = 0;
    auto pick = [&](std::size_t u) {
      const vec3 a = vec3_from(&e1[3 * u]), b = vec3_from(&e2[3 * u]);
      const vec3 e = u == 0 ? (l1(a) > l1(b) ? b : a) : math::euler_pick_compatible(a, b, prev);
      vec3_to(e, &dense[3 * u]);
      prev = e;
    };
    for (std::size_t i = 0; i < F; ++i) {
      const std::size_t frame_samples = kink(g, i) ? 5 : 3;
      for (std::size_t j = 0; j < frame_samples; ++j) pick(t++);
      if (i + 1 == F) break;
      const std::size_t a = t, b = t + (std::max<std::size_t>(1, g.subframes) - 1);  // inner samples [a, b)
      bool skip = may_skip && std::abs(e1[3 * (a - 1) + mid]) <= kSkipMiddle && std::abs(e1[3 * b + mid]) <= kSkipMiddle;
      if (skip) {
        double turn = 0.0;
        for (std::size_t u = a; u <= b && turn <= kSkipTurn; ++u) turn += 2.2 * chord(&qd[4 * (u - 1)], &qd[4 * u]);
        skip = turn <= kSkipTurn;
      }
      if (skip) {
        t = b;
        continue;
      }
      for (std::size_t u = a; u < b; ++u) {
        if (may_skip) solutions_at(qd, u, to_target, s.target.order, e1, e2);
        pick(u);
      }
      t = b;
    }
  } else {
    quat prev;
    for (std::size_t t = 0; t < T; ++t) {
      quat q = math::quat_mul(to_target, quat_from_wxyz(&qd[4 * t]));
      if (t > 0 && glm::dot(prev, q) < 0.0) q = -q;
      prev = q;
      if (s.target.kind == ChannelMode::quaternion) {
        quat_to_wxyz(q, &dense[4 * t]);
      } else {
        static const double y_axis[3] = {0.0, 1.0, 0.0};
        axis_angle_of(q, y_axis, &dense[4 * t]);
      }
    }
  }
  if (out.dense)
    for (std::size_t t = 0; t < T; ++t)
      for (std::size_t c = 0; c < k; ++c) out.dense[c * T + t] = dense[k * t + c];

  // 3. At every frame: the slopes (central, one-sided at kinks), the key values from the float32 source
  //    nearest the continuous channels; at the check samples the original rotations.
  const bool held = s.source.kind != ChannelMode::quaternion && largest > s.held_exact;
  const double inv2 = 1.0 / (2.0 * eps);
  std::size_t t = 0, check = 0;
  const std::size_t n = std::max<std::size_t>(1, g.subframes);
  auto original_at = [&](std::size_t ti, std::size_t si) {
    double* o = out.original + 4 * si;
    if (!held) {
      for (int c = 0; c < 4; ++c) o[c] = qd[4 * ti + c];
      return;
    }
    double v[4];
    for (std::size_t c = 0; c < ks; ++c) v[c] = round32(src[c * T + ti]);
    quat_to_wxyz(math::quat_mul(s.delta_source, rotation_of(v, s.source)), o);
  };
  for (std::size_t i = 0; i < F; ++i) {
    const bool kk = kink(g, i);
    const std::size_t m2 = kk ? t++ : kNone, m1 = t++, at = t++, p1 = t++, p2 = kk ? t++ : kNone;
    for (std::size_t c = 0; c < k; ++c) {
      const double v = dense[k * at + c], a1 = dense[k * m1 + c], b1 = dense[k * p1 + c];
      double l = (b1 - a1) * inv2, r = l;
      if (kk) {
        l = (3.0 * v - 4.0 * a1 + dense[k * m2 + c]) * inv2;
        r = (-3.0 * v + 4.0 * b1 - dense[k * p2 + c]) * inv2;
      }
      out.left[c * F + i] = l;
      out.right[c * F + i] = r;
    }
    // The key values: from the source as Blender's float32 properties hold it.
    double hv[4], ref[4], nv[4];
    for (std::size_t c = 0; c < ks; ++c) hv[c] = round32(src[c * T + at]);
    if (same) {
      for (std::size_t c = 0; c < 3; ++c) out.values[c * F + i] = hv[c];
    } else {
      const quat q = math::quat_mul(to_target, math::quat_mul(s.delta_source, rotation_of(hv, s.source)));
      for (std::size_t c = 0; c < k; ++c) ref[c] = dense[k * at + c];
      nearest_channels(q, s.target, ref, nv);
      for (std::size_t c = 0; c < k; ++c) out.values[c * F + i] = nv[c];
    }
    original_at(at, check++);
    if (i + 1 < F)
      for (std::size_t j = 1; j < n; ++j) original_at(t++, check++);
  }

  // 4. The check of keys on every frame.
  if (out.angles) {
    std::vector<double>& ct = scratch(4, S);
    fit_check_times(g, ct.data());
    HermiteChannels ch;
    ch.key_times = g.every;
    ch.values = out.values;
    ch.left = out.left;
    ch.right = out.right;
    ch.keys = F;
    ch.channels = k;
    ch.mode = s.target.kind;
    ch.order = s.target.order;
    const Status st = hermite_angles(ch, ct.data(), S, s.delta_target, out.original, out.angles);
    if (!st.ok()) return st;
  }
  return Status();
}

Status fit_conversion_from_curves(const std::vector<FCurveKeys>& curves, const int* rows, const double* held,
                                  const FitGrid& g, const FitSettings& s, const FitOutput& out) {
  const std::size_t T = fit_grid_size(g), ks = s.source.channels();
  std::vector<double>& times = scratch(5, T);
  fit_grid_times(g, times.data());
  std::vector<double>& src = scratch(6, ks * T);  // a reference: the second thread below writes this thread's
  for (std::size_t c = 0; c < ks; ++c) std::fill(src.begin() + c * T, src.begin() + (c + 1) * T, held[c]);
  for (std::size_t c = 0; c < curves.size(); ++c)
    if (rows[c] < 0 || static_cast<std::size_t>(rows[c]) >= ks)
      return Status(Code::invalid_argument, "curve " + std::to_string(c) + " has row " + std::to_string(rows[c]) +
                                                " (the source has " + std::to_string(ks) + " channels)");
  // The curves on two threads, each on its half of the grid.
  split_in_two(T, kParallelItems / std::max<std::size_t>(curves.size(), 1), [&](std::size_t t0, std::size_t t1) {
    for (std::size_t c = 0; c < curves.size(); ++c)
      fcurve_sample(curves[c], times.data() + t0, t1 - t0, src.data() + static_cast<std::size_t>(rows[c]) * T + t0);
  });
  return fit_conversion(src.data(), g, s, out);
}

}  // namespace rotkit::anim
