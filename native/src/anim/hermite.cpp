#include "rotkit/anim/hermite.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "rotkit/math/fast_trig.hpp"
#include "rotkit/math/fast_trig_many.hpp"
#include "rotkit/math/quat.hpp"
#include "rotkit/parallel.hpp"

namespace rotkit::anim {
namespace {

// The last key index i with key_times[i] <= t, clamped to [0, K - 2] (K >= 2).
std::size_t segment_of(const double* kt, std::size_t n, double t) {
  const double* it = std::upper_bound(kt, kt + n, t);
  const std::ptrdiff_t i = (it - kt) - 1;
  return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(n) - 2));
}

double round32(double v) { return static_cast<double>(static_cast<float>(v)); }

// The channel values at time t into v (#k), for times mostly ascending: they walk the segments (anything else
// searches), each segment's float32 key values and slopes kept from one sample to the next.
struct SegmentCoefficients {
  std::size_t seg = 0, cached = std::numeric_limits<std::size_t>::max();
  double a[4], b[4], r[4], l[4], t0 = 0.0, h = 1.0;

  void at(const HermiteChannels& ch, double t, double* v) {
    const std::size_t n = ch.keys;
    if (n < 2) {
      for (std::size_t c = 0; c < ch.channels; ++c) v[c] = round32(ch.values[c * n]);
      return;
    }
    const double* kt = ch.key_times;
    if (!(t >= kt[seg] && (seg + 2 >= n || t < kt[seg + 1]))) {
      if (t >= kt[seg] && seg + 2 < n && t < kt[seg + 2])
        ++seg;
      else
        seg = segment_of(kt, n, t);
    }
    const std::size_t i = seg;
    if (cached != i) {
      for (std::size_t c = 0; c < ch.channels; ++c) {
        const double* vv = ch.values + c * n;
        a[c] = round32(vv[i]), b[c] = round32(vv[i + 1]), r[c] = ch.right[c * n + i], l[c] = ch.left[c * n + i + 1];
      }
      t0 = kt[i], h = kt[i + 1] - kt[i], cached = i;
    }
    const double u = std::clamp((t - t0) / h, 0.0, 1.0);
    const double u2 = u * u, u3 = u2 * u;
    const double b0 = 2 * u3 - 3 * u2 + 1, b1 = -2 * u3 + 3 * u2, b2 = (u3 - 2 * u2 + u) * h, b3 = (u3 - u2) * h;
    for (std::size_t c = 0; c < ch.channels; ++c) v[c] = b0 * a[c] + b1 * b[c] + b2 * r[c] + b3 * l[c];
  }
};

}  // namespace

Status hermite_angles(const HermiteChannels& ch, const double* times, std::size_t count, const quat& delta,
                      const double* original, double* angles) {
  std::atomic<std::size_t> zero{std::numeric_limits<std::size_t>::max()};
  auto note_zero = [&](std::size_t s) {
    std::size_t prev = zero.load();
    while (s < prev && !zero.compare_exchange_weak(prev, s)) {
    }
  };
  // Euler and quaternion channels: evaluated a block at a time, their rotations and angles by
  // math::check_angles (four lanes with AVX2); axis-angle sample by sample.
  constexpr std::size_t kBlock = 64;
  split_in_two_shared(count, kParallelItems, [&](std::size_t s0, std::size_t s1) {
    SegmentCoefficients coef;
    double v[4] = {0.0, 0.0, 0.0, 0.0};
    if (ch.mode != ChannelMode::axis_angle) {
      const bool quaternion = ch.mode == ChannelMode::quaternion;
      double block[4][kBlock];
      const double* rows[4] = {block[0], block[1], block[2], block[3]};
      for (std::size_t s = s0; s < s1; s += kBlock) {
        const std::size_t m = std::min(kBlock, s1 - s);
        for (std::size_t j = 0; j < m; ++j) {
          coef.at(ch, times[s + j], v);
          for (std::size_t c = 0; c < ch.channels; ++c) block[c][j] = v[c];
        }
        const std::size_t z = math::check_angles(quaternion, ch.order, rows, m, delta, original + 4 * s, angles + s);
        if (z < m) note_zero(s + z);
      }
      return;
    }
    for (std::size_t s = s0; s < s1; ++s) {
      coef.at(ch, times[s], v);
      const vec3 axis(v[1], v[2], v[3]);
      const quat q = std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z) > 0.0
                         ? math::quat_from_axis_angle(axis, v[0])
                         : quat(1.0, 0.0, 0.0, 0.0);
      angles[s] = math::angle_to(math::quat_mul(delta, q), original + 4 * s);
    }
  });
  const std::size_t bad = zero.load();
  if (bad != std::numeric_limits<std::size_t>::max())
    return Status(Code::degenerate, "the quaternion channels are zero at sample " + std::to_string(bad) +
                                        " (time " + std::to_string(times[bad]) + ")");
  return Status();
}

}  // namespace rotkit::anim
