#include "rotkit/anim/fitted.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "rotkit/math/fast_trig.hpp"
#include "rotkit/math/fast_trig_many.hpp"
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
      return math::quat_from_euler_fast(vec3(v[0], v[1], v[2]), m.order);
  }
}

// The rotations (source delta on: delta * rotation_of) of n channel samples (#channels rows of n) into wxyz
// (n by 4): Euler and quaternion channels four lanes at a time (quats_from_euler_fast, quats_normalized:
// rotation_of's values, bit for bit).
void rotations_of(const double* ch, std::size_t n, const RotationMode& m, const quat& delta, double* wxyz) {
  if (n == 0) return;
  if (m.kind == ChannelMode::euler) {
    math::quats_from_euler_fast(ch, ch + n, ch + 2 * n, n, m.order, wxyz);
  } else if (m.kind == ChannelMode::quaternion) {
    math::quats_normalized(ch, ch + n, ch + 2 * n, ch + 3 * n, n, wxyz);
  } else {
    for (std::size_t j = 0; j < n; ++j) {
      double v[4];
      for (std::size_t c = 0; c < 4; ++c) v[c] = ch[c * n + j];
      quat_to_wxyz(rotation_of(v, m), &wxyz[4 * j]);
    }
  }
  for (std::size_t j = 0; j < n; ++j) quat_to_wxyz(math::quat_mul(delta, quat_from_wxyz(&wxyz[4 * j])), &wxyz[4 * j]);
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
  thread_local std::vector<double> buffers[11];
  std::vector<double>& b = buffers[which];
  if (b.size() < size) b.resize(size);
  return b;
}

std::vector<std::uint8_t>& scratch_bytes(std::size_t size) {
  thread_local std::vector<std::uint8_t> b;
  if (b.size() < size) b.resize(size);
  return b;
}

// Skipping an interval's inner samples (see fit_conversion): the most the Euler angles may move across it
// in all (L1, radians), and the most turn it is tried for.
constexpr double kSkipMove = 2.5;
constexpr double kSkipTurn = 0.6;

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

// The axes of an Euler order, first applied to last: R = A_k(e_k) A_j(e_j) A_i(e_i) (as quat_from_euler).
void order_axes(math::EulerOrder o, int* i, int* j, int* k) {
  static const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int* a = axes[static_cast<int>(o)];
  *i = a[0], *j = a[1], *k = a[2];
}

vec3 unit_axis(int axis) {
  vec3 u(0.0, 0.0, 0.0);
  u[axis] = 1.0;
  return u;
}

vec3 rotated(const quat& q, const vec3& v) {
  const quat r = math::quat_mul(math::quat_mul(q, quat(0.0, v.x, v.y, v.z)), math::quat_conj(q));
  return vec3(r.x, r.y, r.z);
}

// The columns of d(rotation)/d(angles) of Euler angles e as angular velocities (world frame): the first
// axis turned by the other two, the second by the third, the third; in axis order into m[axis].
// With b = e_j, c = e_k and Rodrigues' formula for axes at right angles (A_k u = u cos c + u_k x u sin c;
// u_j x u_i is along u_k, which A_k keeps): m_k = u_k, m_j = u_j cos c + (u_k x u_j) sin c,
// m_i = cos b (u_i cos c + (u_k x u_i) sin c) + (u_j x u_i) sin b.
void euler_rate_axes(const double* e, math::EulerOrder o, vec3* m) {
  int i, j, k;
  order_axes(o, &i, &j, &k);
  const vec3 ui = unit_axis(i), uj = unit_axis(j), uk = unit_axis(k);
  double sb, cb, sc, cc;
  math::fast_sincos(e[j], &sb, &cb);
  math::fast_sincos(e[k], &sc, &cc);
  m[k] = uk;
  m[j] = uj * cc + glm::cross(uk, uj) * sc;
  m[i] = (ui * cc + glm::cross(uk, ui) * sc) * cb + glm::cross(uj, ui) * sb;
}

// The angular velocity (world frame: dq/dt = w q / 2) of source channels v moving at dv in mode m.
vec3 source_velocity(const double* v, const double* dv, const RotationMode& m) {
  switch (m.kind) {
    case ChannelMode::quaternion: {
      const double nn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      const quat q(v[0] / nn, v[1] / nn, v[2] / nn, v[3] / nn), d(dv[0] / nn, dv[1] / nn, dv[2] / nn, dv[3] / nn);
      const double along = q.w * d.w + q.x * d.x + q.y * d.y + q.z * d.z;
      const quat dq(d.w - along * q.w, d.x - along * q.x, d.y - along * q.y, d.z - along * q.z);
      const quat w = math::quat_mul(dq, math::quat_conj(q));
      return vec3(2.0 * w.x, 2.0 * w.y, 2.0 * w.z);
    }
    case ChannelMode::axis_angle: {
      const vec3 a(v[1], v[2], v[3]), da(dv[1], dv[2], dv[3]);
      const double len = std::sqrt(glm::dot(a, a));
      if (!(len > 0.0)) return vec3(0.0, 0.0, 0.0);  // no rotation while the axis is zero
      const vec3 n = a / len, dn = (da - n * glm::dot(n, da)) / len;
      // Turning by dv[0] about n, and n itself turning: w = dv[0] n + sin(angle) dn + (1 - cos(angle)) n x dn.
      return n * dv[0] + dn * std::sin(v[0]) + glm::cross(n, dn) * (1.0 - std::cos(v[0]));
    }
    case ChannelMode::euler:
    default: {
      vec3 m3[3];
      euler_rate_axes(v, m.order, m3);
      return m3[0] * dv[0] + m3[1] * dv[1] + m3[2] * dv[2];
    }
  }
}

// d(target channels)/dt at a frame from the source channels v (double) moving at dv, the target channels
// there being e (their branch: the Euler solution, the quaternion's sign, the axis-angle's sign): the
// angular velocity carried through the deltas and the inverse Jacobian of the target parametrisation.
// False where that is singular (Euler gimbal lock, axis-angle at no rotation).
// qsrc: the rotation of v with the source delta on (w, x, y, z: the pass's sample rotation).
bool channel_rates(const double* v, const double* dv, const double* qsrc, const double* e, const FitSettings& s,
                   bool same, double* out) {
  if (same) {
    for (int c = 0; c < 3; ++c) out[c] = dv[c];
    return true;
  }
  const quat to_target = math::quat_conj(s.delta_target), none(1.0, 0.0, 0.0, 0.0);
  vec3 w = source_velocity(v, dv, s.source);
  if (!(s.delta_source == none)) w = rotated(s.delta_source, w);  // (identity deltas: the same vector)
  if (!(to_target == none)) w = rotated(to_target, w);
  switch (s.target.kind) {
    case ChannelMode::euler: {
      vec3 m[3];
      euler_rate_axes(e, s.target.order, m);
      const double det = glm::dot(m[0], glm::cross(m[1], m[2]));
      if (!(std::abs(det) > 1e-6)) return false;
      out[0] = glm::dot(w, glm::cross(m[1], m[2])) / det;
      out[1] = glm::dot(m[0], glm::cross(w, m[2])) / det;
      out[2] = glm::dot(m[0], glm::cross(m[1], w)) / det;
      break;
    }
    case ChannelMode::quaternion:
    case ChannelMode::axis_angle:
    default: {
      const quat q = math::quat_mul(to_target, quat_from_wxyz(qsrc));
      const quat dq = math::quat_mul(quat(0.0, 0.5 * w.x, 0.5 * w.y, 0.5 * w.z), q);
      if (s.target.kind == ChannelMode::quaternion) {
        const double sg = q.w * e[0] + q.x * e[1] + q.y * e[2] + q.z * e[3] < 0.0 ? -1.0 : 1.0;
        out[0] = sg * dq.w, out[1] = sg * dq.x, out[2] = sg * dq.y, out[3] = sg * dq.z;
        break;
      }
      // [angle, axis] of sg q: angle 2 atan2(|u|, w), axis u / |u|, sg the sign whose channels e are.
      const double half = 0.5 * e[0], sh = std::sin(half), ch = std::cos(half);
      const double sg = ch * q.w + sh * (e[1] * q.x + e[2] * q.y + e[3] * q.z) < 0.0 ? -1.0 : 1.0;
      const double qw = sg * q.w, dw = sg * dq.w;
      const vec3 u(sg * q.x, sg * q.y, sg * q.z), du(sg * dq.x, sg * dq.y, sg * dq.z);
      const double len = std::sqrt(glm::dot(u, u));
      if (!(len > 1e-9)) return false;
      const double dlen = glm::dot(u, du) / len;
      const vec3 n = u / len, dn = (du - n * glm::dot(n, du)) / len;
      out[0] = 2.0 * (qw * dlen - len * dw) / (qw * qw + len * len);
      out[1] = dn.x, out[2] = dn.y, out[3] = dn.z;
      break;
    }
  }
  for (std::size_t c = 0; c < s.target.channels(); ++c)
    if (!std::isfinite(out[c])) return false;
  return true;
}

// The finite-difference slopes of fit_conversion at one frame (the fallback of channel_rates): the
// target channels at f +- eps (and +- 2 eps at a kink), each nearest the one nearer the frame (e there).
void fd_rates(double f, bool kink_here, double eps, const double* e, const FitSettings& s, bool same,
              const std::function<void(double, double*)>& sample, double* left, double* right) {
  const std::size_t k = s.target.channels(), ks = s.source.channels();
  const quat to_target = math::quat_conj(s.delta_target);
  double ch[4][4];  // -2, -1, +1, +2
  const double at[4] = {f - 2.0 * eps, f - eps, f + eps, f + 2.0 * eps};
  for (int side = 0; side < 2; ++side) {
    const double* ref = e;
    for (int step = 0; step < 2; ++step) {
      const int slot = side == 0 ? 1 - step : 2 + step;
      double v[4];
      sample(at[slot], v);
      if (same) {
        for (std::size_t c = 0; c < 3; ++c) ch[slot][c] = v[c];
      } else {
        (void)ks;
        const quat q = math::quat_mul(to_target, math::quat_mul(s.delta_source, rotation_of(v, s.source)));
        nearest_channels(q, s.target, ref, ch[slot]);
      }
      ref = ch[slot];
    }
  }
  const double inv2 = 1.0 / (2.0 * eps);
  for (std::size_t c = 0; c < k; ++c) {
    const double v = e[c], a1 = ch[1][c], b1 = ch[2][c];
    double l = (b1 - a1) * inv2, r = l;
    if (kink_here) {
      l = (3.0 * v - 4.0 * a1 + ch[0][c]) * inv2;
      r = (-3.0 * v + 4.0 * b1 - ch[3][c]) * inv2;
    }
    left[c] = l, right[c] = r;
  }
}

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

namespace {

// What the analytic pass (fit_conversion_from_curves) gives fit_pass besides the samples: the source
// channels' slopes at the frames and a way to sample the source anywhere (for the frames whose slopes
// fall back to finite differences).
struct SourceSlopes {
  const double* left = nullptr;   // #ks by #F: d(source channel)/dt arriving at each frame
  const double* right = nullptr;  // ... leaving it
  const std::uint8_t* bad = nullptr;  // #F: 1 where a slope has no finite value (finite differences there)
  std::function<void(double, double*)> sample;  // the #ks source channels at a time
};

Status fit_pass(const double* src, const FitGrid& g, const FitSettings& s, const FitOutput& out,
                const SourceSlopes* an);

}  // namespace

Status fit_conversion(const double* src, const FitGrid& g, const FitSettings& s, const FitOutput& out) {
  return fit_pass(src, g, s, out, nullptr);
}

namespace {

// The grid of a pass: the finite-difference grid (fit_grid_times), or with analytic slopes the check
// samples alone (fit_check_times).
std::size_t pass_size(const FitGrid& g, bool analytic) { return analytic ? fit_check_size(g) : fit_grid_size(g); }

std::string pass_time(const FitGrid& g, bool analytic, std::size_t t) {
  if (!analytic) return time_of(g, t);
  std::vector<double> times(fit_check_size(g));
  fit_check_times(g, times.data());
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", times[t]);
  return buf;
}

Status fit_pass(const double* src, const FitGrid& g, const FitSettings& s, const FitOutput& out,
                const SourceSlopes* an) {
  const bool analytic = an != nullptr;
  const std::size_t T = pass_size(g, analytic), S = fit_check_size(g), F = g.frames;
  const std::size_t ks = s.source.channels(), k = s.target.channels();
  const double eps = fit_grid_eps(g);
  const bool target_euler = s.target.kind == ChannelMode::euler;
  const bool same_delta = s.delta_source == s.delta_target || s.delta_source == -s.delta_target;
  const bool same = target_euler && s.source.kind == ChannelMode::euler && s.source.order == s.target.order &&
                    same_delta;
  const quat to_target = math::quat_conj(s.delta_target);

  // 1. Checks, then every sample's rotation (source delta on) and, for an Euler target, its two solutions
  //    (the costly part, on two threads).
  //    The first time that fails is named: NaN or inf in any channel, or (a quaternion source) channels zero
  //    as float32. The largest magnitude (`held` below) row by row, in four independent maxima.
  double largest = 0.0;
  bool finite = true;
  for (std::size_t c = 0; c < ks; ++c) {
    const double* row = src + c * T;
    double m[4] = {0.0, 0.0, 0.0, 0.0};
    unsigned bad = 0;
    std::size_t t = 0;
    for (; t + 4 <= T; t += 4)
      for (int l = 0; l < 4; ++l) {
        const double a = std::abs(row[t + l]);
        bad |= !(a <= std::numeric_limits<double>::max());
        m[l] = a > m[l] ? a : m[l];
      }
    for (; t < T; ++t) {
      const double a = std::abs(row[t]);
      bad |= !(a <= std::numeric_limits<double>::max());
      m[0] = a > m[0] ? a : m[0];
    }
    finite = finite && bad == 0;
    largest = std::max({largest, m[0], m[1], m[2], m[3]});
  }
  std::size_t first_bad = T, first_zero = T;
  if (!finite)
    for (std::size_t t = 0; t < T && first_bad == T; ++t)
      for (std::size_t c = 0; c < ks; ++c)
        if (!std::isfinite(src[c * T + t])) first_bad = t;
  if (s.source.kind == ChannelMode::quaternion)
    for (std::size_t t = 0; t < first_bad; ++t)
      if (static_cast<float>(src[t]) == 0.0f && static_cast<float>(src[T + t]) == 0.0f &&
          static_cast<float>(src[2 * T + t]) == 0.0f && static_cast<float>(src[3 * T + t]) == 0.0f) {
        first_zero = t;
        break;
      }
  if (first_zero < first_bad)
    return Status(Code::degenerate, "the quaternion channels are zero at time " + pass_time(g, analytic, first_zero));
  if (first_bad < T)
    return Status(Code::invalid_argument, "the source is NaN or inf at time " + pass_time(g, analytic, first_bad));
  std::vector<double>& qd = scratch(0, 4 * T);    // T by 4: the rotations
  std::vector<double>& e1 = scratch(1, 3 * T);    // T by 3: an Euler target's two solutions
  std::vector<double>& e2 = scratch(2, 3 * T);
  std::vector<double>& dense = scratch(3, k * T);  // T by k: the new channels, continuous
  // The check samples inside the frame intervals (kind 3): an Euler target's solutions there only keep the
  // channels continuous from frame to frame, and are skipped where that is certain without them (below).
  std::vector<std::uint8_t>& inner = scratch_bytes(T);
  const std::size_t n_sub = std::max<std::size_t>(1, g.subframes);
  if (analytic) {
    for (std::size_t t = 0, j = 0; t < T; ++t) {
      inner[t] = j != 0;
      if (++j == n_sub) j = 0;
    }
  } else {
    std::size_t t = 0;
    walk_grid(g, eps, [&](double, int kind) { inner[t++] = kind == 3; }, [](std::size_t, const FrameSlots&) {});
  }
  const bool euler_solutions = target_euler && !same;
  const bool may_skip = euler_solutions && out.dense == nullptr;
  const bool source_euler = s.source.kind == ChannelMode::euler;
  const bool source_quat = s.source.kind == ChannelMode::quaternion;
  split_in_two_shared(T, kParallelItems, [&](std::size_t t0, std::size_t t1) {
    double v[4];
    // rotation_of's Euler and quaternion cases, four lanes at a time: the same values.
    if (source_euler)
      math::quats_from_euler_fast(src + t0, src + T + t0, src + 2 * T + t0, t1 - t0, s.source.order, &qd[4 * t0]);
    else if (source_quat)
      math::quats_normalized(src + t0, src + T + t0, src + 2 * T + t0, src + 3 * T + t0, t1 - t0, &qd[4 * t0]);
    for (std::size_t t = t0; t < t1; ++t) {
      quat q;
      if (source_euler || source_quat) {
        q = math::quat_mul(s.delta_source, quat_from_wxyz(&qd[4 * t]));
      } else {
        for (std::size_t c = 0; c < ks; ++c) v[c] = src[c * T + t];
        q = math::quat_mul(s.delta_source, rotation_of(v, s.source));
      }
      quat_to_wxyz(q, &qd[4 * t]);
      if (euler_solutions && !(may_skip && inner[t])) solutions_at(qd, t, to_target, s.target.order, e1, e2);
    }
  });

  // 2. The new channels along the grid: each sample's nearest the one before.
  if (same) {
    for (std::size_t t = 0; t < T; ++t)
      for (std::size_t c = 0; c < 3; ++c) dense[3 * t + c] = src[c * T + t];
  } else if (target_euler) {
    // Frame by frame; an interval's inner samples are left out where the Euler angles provably move less
    // than kSkipMove (L1) across it: with a turn tau across it (chords between its samples, an upper bound
    // of the angles) the middle angle b stays within B = max(|b| at the ends) + tau of 0 along it, the Euler
    // rates are at most 1, (1 + tan B) and 1 / cos B times the angular speed, so the angles move at most
    // tau (2 + tan B + 1 / cos B) < kSkipMove < pi, while the other solution stays at least 2 pi - kSkipMove
    // (L1) away (its first and last angles half a turn off): the first sample after the interval takes the
    // same solution and turns from the last one before it as from the inner samples, to the bit. (The rule
    // before issue 20's speed-up, tau <= 0.3 and |b| <= 0.9 at both ends, is a case of it.)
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
      const std::size_t frame_samples = analytic ? 1 : kink(g, i) ? 5 : 3;
      for (std::size_t j = 0; j < frame_samples; ++j) pick(t++);
      if (i + 1 == F) break;
      const std::size_t a = t, b = t + (std::max<std::size_t>(1, g.subframes) - 1);  // inner samples [a, b)
      bool skip = may_skip;
      if (skip) {
        double turn = 0.0;
        for (std::size_t u = a; u <= b && turn <= kSkipTurn; ++u) turn += 2.2 * chord(&qd[4 * (u - 1)], &qd[4 * u]);
        const double big_b = std::max(std::abs(e1[3 * (a - 1) + mid]), std::abs(e1[3 * b + mid])) + turn;
        skip = turn <= kSkipTurn && big_b < 1.5 &&
               turn * (2.0 + std::tan(big_b) + 1.0 / std::cos(big_b)) < kSkipMove;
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
    const bool no_delta = to_target == quat(1.0, 0.0, 0.0, 0.0);
    for (std::size_t t = 0; t < T; ++t) {
      quat q = quat_from_wxyz(&qd[4 * t]);
      if (!no_delta) q = math::quat_mul(to_target, q);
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
  // The source as Blender's float32 properties hold it: the rotations (source delta on) of its channels
  // rounded to float32 at the frames' samples `ats` (the key values come from them), and where `held` at
  // every sample (the original rotations then), in one batch (rotations_of).
  std::vector<std::size_t> ats(F);
  if (analytic)
    for (std::size_t i = 0; i < F; ++i) ats[i] = i * n;  // the check samples alone: n a frame interval
  else
    walk_grid(g, eps, [](double, int) {}, [&](std::size_t i, const FrameSlots& slots) { ats[i] = slots.at; });
  const std::size_t R = held ? T : same ? 0 : F;  // rotations of the rounded source: all samples, or the frames'
  std::vector<double>& rounded = scratch(9, ks * R);
  std::vector<double>& held_rot = scratch(10, 4 * R);
  for (std::size_t c = 0; c < ks; ++c)
    for (std::size_t j = 0; j < R; ++j) rounded[c * R + j] = round32(src[c * T + (held ? j : ats[j])]);
  rotations_of(rounded.data(), R, s.source, s.delta_source, held_rot.data());
  auto key_rotation = [&](std::size_t i) { return &held_rot[4 * (held ? ats[i] : i)]; };
  auto original_at = [&](std::size_t ti, std::size_t si) {
    const double* r = held ? &held_rot[4 * ti] : &qd[4 * ti];
    for (int c = 0; c < 4; ++c) out.original[4 * si + c] = r[c];
  };
  // Frame i's key values (from the source as Blender's float32 properties hold it, the target's
  // channels nearest the continuous ones at sample `at`) and the original rotations at its check
  // samples, which follow `at` up to the next frame.
  auto key_and_originals = [&](std::size_t i, std::size_t at) {
    double ref[4], nv[4];
    if (same) {
      for (std::size_t c = 0; c < 3; ++c) out.values[c * F + i] = round32(src[c * T + at]);
    } else {
      const double* kr = key_rotation(i);
      for (std::size_t c = 0; c < k; ++c) ref[c] = dense[k * at + c];
      if (euler_solutions && std::memcmp(kr, &qd[4 * at], 4 * sizeof(double)) == 0) {
        // The float32 source is the source here (keys on frames): the rotation's solutions are step 1's.
        vec3_to(math::euler_pick_compatible(vec3_from(&e1[3 * at]), vec3_from(&e2[3 * at]), vec3_from(ref)), nv);
      } else {
        nearest_channels(math::quat_mul(to_target, quat_from_wxyz(kr)), s.target, ref, nv);
      }
      for (std::size_t c = 0; c < k; ++c) out.values[c * F + i] = nv[c];
    }
    original_at(at, check++);
    if (i + 1 < F)
      for (std::size_t j = 1; j < n; ++j) original_at(t++, check++);
  };
  for (std::size_t i = 0; i < F; ++i) {
    const bool kk = kink(g, i);
    if (analytic) {
      const std::size_t at = t++;
      double v[4] = {0.0, 0.0, 0.0, 0.0}, dl[4] = {0.0, 0.0, 0.0, 0.0}, dr[4] = {0.0, 0.0, 0.0, 0.0}, outl[4], outr[4];
      for (std::size_t c = 0; c < ks; ++c)
        v[c] = src[c * T + at], dl[c] = an->left[c * F + i], dr[c] = an->right[c * F + i];
      const double* e = &dense[k * at];
      bool ok = !an->bad[i] && channel_rates(v, dl, &qd[4 * at], e, s, same, outl);
      bool same_sides = ok;
      for (std::size_t c = 0; c < ks; ++c) same_sides = same_sides && dl[c] == dr[c];
      if (same_sides) {
        for (std::size_t c = 0; c < k; ++c) outr[c] = outl[c];  // bit for bit: ALIGNED handles
      } else {
        ok = ok && channel_rates(v, dr, &qd[4 * at], e, s, same, outr);
      }
      if (!ok) fd_rates(g.every[i], kk, eps, e, s, same, an->sample, outl, outr);
      for (std::size_t c = 0; c < k; ++c) out.left[c * F + i] = outl[c], out.right[c * F + i] = outr[c];
      key_and_originals(i, at);
      continue;
    }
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
    key_and_originals(i, at);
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

}  // namespace

Status fit_conversion_from_curves(const std::vector<FCurveKeys>& curves, const int* rows, const double* held,
                                  const FitGrid& g, const FitSettings& s, const FitOutput& out) {
  // The source sampled at the check samples alone; its slopes at the frames from the curves themselves
  // (fcurves_slopes_same_frames), carried into the new channels analytically (channel_rates).
  const std::size_t T = fit_check_size(g), F = g.frames, ks = s.source.channels();
  std::vector<double>& times = scratch(5, T);
  fit_check_times(g, times.data());
  std::vector<double>& src = scratch(6, ks * T);  // a reference: the second thread below writes this thread's
  for (std::size_t c = 0; c < ks; ++c) std::fill(src.begin() + c * T, src.begin() + (c + 1) * T, held[c]);
  for (std::size_t c = 0; c < curves.size(); ++c)
    if (rows[c] < 0 || static_cast<std::size_t>(rows[c]) >= ks)
      return Status(Code::invalid_argument, "curve " + std::to_string(c) + " has row " + std::to_string(rows[c]) +
                                                " (the source has " + std::to_string(ks) + " channels)");
  // Curves keyed at the same frames (same_frames: the usual X, Y, Z keyed together) sampled together, which
  // solves each Bezier parameter once for all; on two threads, each on its half of the samples.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const std::vector<std::size_t>& m) {
                             return m.size() < 4 && same_frames(curves[m[0]], curves[c]);
                           });
    if (it == groups.end()) groups.push_back({c}); else it->push_back(c);
  }
  std::vector<double>& dl = scratch(7, ks * F);
  std::vector<double>& dr = scratch(8, ks * F);
  std::fill(dl.begin(), dl.begin() + ks * F, 0.0);
  std::fill(dr.begin(), dr.begin() + ks * F, 0.0);
  std::vector<std::uint8_t> bad(F, 0), bad_c(F, 0);
  split_in_two_shared(T, kParallelItems / std::max<std::size_t>(curves.size(), 1), [&](std::size_t t0, std::size_t t1) {
    const FCurveKeys* members[4];
    double* outs[4];
    for (const auto& m : groups) {
      for (std::size_t j = 0; j < m.size(); ++j)
        members[j] = &curves[m[j]], outs[j] = src.data() + static_cast<std::size_t>(rows[m[j]]) * T + t0;
      fcurves_sample_same_frames(members, m.size(), times.data() + t0, t1 - t0, outs);
    }
  });
  for (const auto& m : groups) {
    const FCurveKeys* members[4];
    double *ls[4], *rs[4];
    for (std::size_t j = 0; j < m.size(); ++j) {
      const std::size_t row = static_cast<std::size_t>(rows[m[j]]);
      members[j] = &curves[m[j]], ls[j] = dl.data() + row * F, rs[j] = dr.data() + row * F;
    }
    fcurves_slopes_same_frames(members, m.size(), g.every, F, ls, rs, bad_c.data());
    for (std::size_t i = 0; i < F; ++i) bad[i] |= bad_c[i];
  }
  SourceSlopes an;
  an.left = dl.data();
  an.right = dr.data();
  an.bad = bad.data();
  an.sample = [&](double t, double* v) {
    for (std::size_t c = 0; c < ks; ++c) v[c] = held[c];
    for (std::size_t c = 0; c < curves.size(); ++c) v[rows[c]] = fcurve_evaluate(curves[c], t);
  };
  return fit_pass(src.data(), g, s, out, &an);
}

}  // namespace rotkit::anim
