#include "rotkit/anim/fcurve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rotkit/math/fast_trig_many.hpp"
#include "rotkit/parallel.hpp"

namespace rotkit::anim {
namespace {

struct P2 {
  double x, y;
};

P2 at(const double* a, std::size_t i) { return {a[2 * i], a[2 * i + 1]}; }

// The cubic Bernstein weights at parameter t into w (products grouped left to right, as bezier() used them).
void bernstein(double t, double* w) {
  const double s = 1.0 - t;
  w[0] = s * s * s, w[1] = 3.0 * s * s * t, w[2] = 3.0 * s * t * t, w[3] = t * t * t;
}

// The curve of weights w at points p0..p3.
double weighted(const double* w, double p0, double p1, double p2, double p3) {
  return w[0] * p0 + w[1] * p1 + w[2] * p2 + w[3] * p3;
}

// Cubic Bezier coordinate at parameter t.
double bezier(double p0, double p1, double p2, double p3, double t) {
  double w[4];
  bernstein(t, w);
  return weighted(w, p0, p1, p2, p3);
}

// Blender's handle correction (since 2.91): neither handle may reach past the
// other key in time; each too-long handle is shortened on its own, which keeps
// x(t) monotonic. The factors depend on the frames alone.
void correct_handles(const P2& v1, P2& v2, P2& v3, const P2& v4) {
  const double len = v4.x - v1.x;
  const double len1 = std::abs(v1.x - v2.x), len2 = std::abs(v4.x - v3.x);
  if (len1 > len) {
    const double fac = len / len1;
    v2 = {v1.x - fac * (v1.x - v2.x), v1.y - fac * (v1.y - v2.y)};
  }
  if (len2 > len) {
    const double fac = len / len2;
    v3 = {v4.x - fac * (v4.x - v3.x), v4.y - fac * (v4.y - v3.y)};
  }
}

using math::bezier_parameter;  // the solve, shared with its four-lane form (math::bezier_parameters)

// Value of the Bezier segment from key a (with right handle) to key b (with
// left handle) at frame x, a.x <= x <= b.x.
double bezier_segment(P2 v1, P2 v2, P2 v3, P2 v4, double x) {
  correct_handles(v1, v2, v3, v4);
  return bezier(v1.y, v2.y, v3.y, v4.y, bezier_parameter(v1.x, v2.x, v3.x, v4.x, x));
}

}  // namespace

// Blender's binary search treats a frame this close to a key as that key.
constexpr double kKeyThreshold = 1e-4;

// Value at `frame` inside segment [lo, lo + 1] (a.x <= frame < b.x).
double evaluate_segment(const FCurveKeys& k, std::size_t lo, double frame);

bool fcurve_supported(const FCurveKeys& k) {
  for (std::size_t i = 0; i + 1 < k.count; ++i)
    if (k.interpolation[i] < 0 || k.interpolation[i] > 2) return false;
  return k.count > 0;
}

double fcurve_evaluate(const FCurveKeys& k, double frame) {
  const std::size_t n = k.count;
  const P2 first = at(k.co, 0), last = at(k.co, n - 1);
  // Linear extrapolation (as Blender): constant past a CONSTANT end key, toward
  // the neighbour key past a LINEAR one, along the handle past any other
  // (so a single Bezier key still extrapolates along its handles).
  const bool bez_first = k.interpolation[0] != static_cast<int>(Interp::linear);
  const bool bez_last = k.interpolation[n - 1] != static_cast<int>(Interp::linear);
  if (n == 1 && (!bez_first || k.interpolation[0] == static_cast<int>(Interp::constant) ||
                 k.extrapolation == Extrapolation::constant || frame == first.x))
    return first.y;
  if (frame <= first.x) {
    if (frame == first.x || k.extrapolation == Extrapolation::constant ||
        k.interpolation[0] == static_cast<int>(Interp::constant))
      return first.y;
    // Linear extrapolation: along the handle for Bezier keys, else toward the next key.
    P2 dir;
    if (bez_first) {
      const P2 h = at(k.handle_left, 0);
      dir = {first.x - h.x, first.y - h.y};
    } else {
      const P2 b = at(k.co, 1);
      dir = {b.x - first.x, b.y - first.y};
    }
    return dir.x != 0.0 ? first.y + (frame - first.x) * dir.y / dir.x : first.y;
  }
  if (frame >= last.x) {
    if (frame == last.x || k.extrapolation == Extrapolation::constant ||
        k.interpolation[n - 1] == static_cast<int>(Interp::constant))
      return last.y;
    P2 dir;
    if (bez_last) {
      const P2 h = at(k.handle_right, n - 1);
      dir = {h.x - last.x, h.y - last.y};
    } else {
      const P2 a = at(k.co, n - 2);
      dir = {last.x - a.x, last.y - a.y};
    }
    return dir.x != 0.0 ? last.y + (frame - last.x) * dir.y / dir.x : last.y;
  }
  // Segment [i, i + 1] containing frame: the last key with x <= frame.
  std::size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (k.co[2 * mid] <= frame) lo = mid; else hi = mid;
  }
  return evaluate_segment(k, lo, frame);
}

double evaluate_segment(const FCurveKeys& k, std::size_t lo, double frame) {
  const P2 a = at(k.co, lo), b = at(k.co, lo + 1);
  // Like Blender, a frame within 1e-4 of a key takes that key's value.
  if (std::abs(frame - a.x) < kKeyThreshold) return a.y;
  if (std::abs(b.x - frame) < kKeyThreshold) return b.y;
  switch (static_cast<Interp>(k.interpolation[lo])) {
    case Interp::constant:
      return a.y;
    case Interp::linear:
      return a.y + (b.y - a.y) * (frame - a.x) / (b.x - a.x);
    case Interp::bezier:
    default:
      return bezier_segment(a, at(k.handle_right, lo), at(k.handle_left, lo + 1), b, frame);
  }
}

void fcurve_sample(const FCurveKeys& keys, const double* frames, std::size_t m, double* out) {
  // Ascending frames inside the keyed range walk the segments once (O(m + k))
  // instead of searching for each frame; anything else goes through fcurve_evaluate.
  const std::size_t n = keys.count;
  std::size_t seg = 0;
  double prev = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    const double f = frames[i];
    if (n < 2 || !(f > keys.co[0] && f < keys.co[2 * (n - 1)]) || f < prev) {
      out[i] = fcurve_evaluate(keys, f);
      seg = 0;
      prev = -std::numeric_limits<double>::infinity();
      continue;
    }
    while (seg + 2 < n && keys.co[2 * (seg + 1)] <= f) ++seg;
    out[i] = evaluate_segment(keys, seg, f);
    prev = f;
  }
}

Result<std::vector<FCurveKeys>> fcurves_from_arrays(const double* co, const double* hl, const double* hr,
                                                    const int* interp, std::size_t k, const int* counts,
                                                    const int* extrap, std::size_t c) {
  const auto bad = [](std::string message) { return Status(Code::invalid_argument, std::move(message)); };
  std::vector<FCurveKeys> curves(c);
  std::size_t offset = 0;
  for (std::size_t i = 0; i < c; ++i) {
    const int n = counts[i];
    if (n < 1)
      return bad("curve " + std::to_string(i) +
                 (n == 0 ? std::string(" has no keyframes")
                         : " has a negative key count (" + std::to_string(n) + " in 'key_counts')"));
    if (offset + static_cast<std::size_t>(n) > k)
      return bad("'key_counts' sum past the " + std::to_string(k) + " keys");
    FCurveKeys& fc = curves[i];
    fc.co = co + 2 * offset;
    fc.handle_left = hl + 2 * offset;
    fc.handle_right = hr + 2 * offset;
    fc.interpolation = interp + offset;
    fc.count = static_cast<std::size_t>(n);
    const int e = extrap[i];
    if (e != 0 && e != 1)
      return bad("curve " + std::to_string(i) + " has extrapolation " + std::to_string(e) +
                 " (0 = constant, 1 = linear)");
    fc.extrapolation = static_cast<Extrapolation>(e);
    for (int j = 1; j < n; ++j)
      if (fc.co[2 * j] < fc.co[2 * (j - 1)])
        return bad("curve " + std::to_string(i) + " has keyframes out of order");
    if (!fcurve_supported(fc))
      return bad("curve " + std::to_string(i) +
                 " uses an interpolation mode other than CONSTANT, LINEAR or BEZIER");
    offset += static_cast<std::size_t>(n);
  }
  if (offset != k)
    return bad("'key_counts' sum to " + std::to_string(offset) + " but there are " + std::to_string(k) +
               " keys");
  return curves;
}

void fcurves_sample(const std::vector<FCurveKeys>& curves, const double* frames, std::size_t m, double* out) {
  // Frames split between two threads; each evaluates every curve on its half.
  split_in_two_shared(m, kParallelItems / std::max<std::size_t>(curves.size(), 1),
               [&](std::size_t f0, std::size_t f1) {
                 for (std::size_t i = 0; i < curves.size(); ++i)
                   fcurve_sample(curves[i], frames + f0, f1 - f0, out + i * m + f0);
               });
}

bool same_frames(const FCurveKeys& a, const FCurveKeys& b) {
  if (a.count != b.count || a.extrapolation != b.extrapolation) return false;
  for (std::size_t i = 0; i < a.count; ++i)
    if (a.co[2 * i] != b.co[2 * i] || a.handle_left[2 * i] != b.handle_left[2 * i] ||
        a.handle_right[2 * i] != b.handle_right[2 * i] || a.interpolation[i] != b.interpolation[i])
      return false;
  return true;
}

void fcurves_sample_same_frames(const FCurveKeys* const* curves, std::size_t nc, const double* frames, std::size_t m,
                                double* const* out) {
  if (nc == 0) return;
  const FCurveKeys& k0 = *curves[0];
  const std::size_t n = k0.count;
  // Bezier samples wait in a batch of up to kBatch for their parameter solves (math::bezier_parameters, four
  // lanes at a time), each with its segment's corrected values (a slot of ys, kept for the batch).
  constexpr std::size_t kBatch = 64;
  double bx[5][kBatch], bt[kBatch], ys[kBatch][4][4];
  std::size_t sample_of[kBatch], slot_of[kBatch];
  std::size_t nb = 0, slots = 0;
  auto flush = [&]() {
    if (nb == 0) return;
    math::bezier_parameters(bx[0], bx[1], bx[2], bx[3], bx[4], nb, bt);
    for (std::size_t j = 0; j < nb; ++j) {  // the weights once for all the curves
      double w[4];
      bernstein(bt[j], w);
      const double(*y)[4] = ys[slot_of[j]];
      for (std::size_t c = 0; c < nc; ++c) out[c][sample_of[j]] = weighted(w, y[c][0], y[c][1], y[c][2], y[c][3]);
    }
    nb = 0, slots = 0;
  };
  std::size_t seg = 0, cached = std::numeric_limits<std::size_t>::max();
  double xs[4] = {0.0, 0.0, 0.0, 0.0};
  double prev = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    const double f = frames[i];
    if (n < 2 || !(f > k0.co[0] && f < k0.co[2 * (n - 1)]) || f < prev) {
      for (std::size_t c = 0; c < nc; ++c) out[c][i] = fcurve_evaluate(*curves[c], f);
      seg = 0;
      prev = -std::numeric_limits<double>::infinity();
      continue;
    }
    prev = f;
    while (seg + 2 < n && k0.co[2 * (seg + 1)] <= f) ++seg;
    const double ax = k0.co[2 * seg], bx_ = k0.co[2 * (seg + 1)];
    const int mode = k0.interpolation[seg];
    // As evaluate_segment, the frames' part once for all the curves.
    const bool at_a = std::abs(f - ax) < kKeyThreshold, at_b = !at_a && std::abs(bx_ - f) < kKeyThreshold;
    if (at_b) {
      for (std::size_t c = 0; c < nc; ++c) out[c][i] = curves[c]->co[2 * (seg + 1) + 1];
      continue;
    }
    if (at_a || mode == static_cast<int>(Interp::constant)) {
      for (std::size_t c = 0; c < nc; ++c) out[c][i] = curves[c]->co[2 * seg + 1];
      continue;
    }
    if (mode == static_cast<int>(Interp::linear)) {
      for (std::size_t c = 0; c < nc; ++c) {
        const double ay = curves[c]->co[2 * seg + 1], by = curves[c]->co[2 * (seg + 1) + 1];
        out[c][i] = ay + (by - ay) * (f - ax) / (bx_ - ax);
      }
      continue;
    }
    if (nb == kBatch) flush(), cached = std::numeric_limits<std::size_t>::max();
    if (cached != seg) {  // the segment's corrected handles, once for its samples in the batch
      for (std::size_t c = 0; c < nc; ++c) {
        const FCurveKeys& k = *curves[c];
        P2 v1 = at(k.co, seg), v2 = at(k.handle_right, seg), v3 = at(k.handle_left, seg + 1), v4 = at(k.co, seg + 1);
        correct_handles(v1, v2, v3, v4);
        xs[0] = v1.x, xs[1] = v2.x, xs[2] = v3.x, xs[3] = v4.x;
        ys[slots][c][0] = v1.y, ys[slots][c][1] = v2.y, ys[slots][c][2] = v3.y, ys[slots][c][3] = v4.y;
      }
      cached = seg;
      ++slots;
    }
    for (int q = 0; q < 4; ++q) bx[q][nb] = xs[q];
    bx[4][nb] = f, sample_of[nb] = i, slot_of[nb] = slots - 1;
    ++nb;
  }
  flush();
}

namespace {

// The slope of a curve beyond its first (before = true) or last key, as fcurve_evaluate extrapolates.
double extrapolation_slope(const FCurveKeys& k, bool before) {
  const std::size_t n = k.count, e = before ? 0 : n - 1;
  const int mode = k.interpolation[e];
  if (k.extrapolation == Extrapolation::constant || mode == static_cast<int>(Interp::constant)) return 0.0;
  const P2 key = at(k.co, e);
  P2 dir;
  if (mode != static_cast<int>(Interp::linear)) {
    const P2 h = before ? at(k.handle_left, 0) : at(k.handle_right, n - 1);
    dir = before ? P2{key.x - h.x, key.y - h.y} : P2{h.x - key.x, h.y - key.y};
  } else {
    if (n < 2) return 0.0;
    const P2 o = at(k.co, before ? 1 : n - 2);
    dir = before ? P2{o.x - key.x, o.y - key.y} : P2{key.x - o.x, key.y - o.y};
  }
  return dir.x != 0.0 ? dir.y / dir.x : 0.0;
}

// d(value)/d(frame) of segment `seg` at its parameter t (Bezier; its frame for the others); false where
// a Bezier tangent is vertical in time (no finite slope).
bool segment_slope(const FCurveKeys& k, std::size_t seg, double t, double* slope) {
  const P2 a = at(k.co, seg), b = at(k.co, seg + 1);
  switch (static_cast<Interp>(k.interpolation[seg])) {
    case Interp::constant:
      *slope = 0.0;
      return true;
    case Interp::linear:
      *slope = (b.y - a.y) / (b.x - a.x);
      return true;
    case Interp::bezier:
    default: {
      P2 v1 = a, v2 = at(k.handle_right, seg), v3 = at(k.handle_left, seg + 1), v4 = b;
      correct_handles(v1, v2, v3, v4);
      const double s = 1.0 - t;
      const double dx = 3.0 * (s * s * (v2.x - v1.x) + 2.0 * s * t * (v3.x - v2.x) + t * t * (v4.x - v3.x));
      const double dy = 3.0 * (s * s * (v2.y - v1.y) + 2.0 * s * t * (v3.y - v2.y) + t * t * (v4.y - v3.y));
      if (!(dx > 1e-9 * (v4.x - v1.x))) return false;
      *slope = dy / dx;
      return true;
    }
  }
}

}  // namespace

void fcurves_slopes_same_frames(const FCurveKeys* const* curves, std::size_t nc, const double* frames, std::size_t m,
                                double* const* left, double* const* right, std::uint8_t* bad) {
  if (nc == 0) return;
  const FCurveKeys& k0 = *curves[0];
  const std::size_t n = k0.count;
  std::size_t seg = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double f = frames[i];
    bad[i] = 0;
    auto each = [&](auto&& fn) {
      for (std::size_t c = 0; c < nc; ++c) {
        double l = 0.0, r = 0.0;
        if (!fn(*curves[c], &l, &r)) bad[i] = 1;
        left[c][i] = l, right[c][i] = r;
      }
    };
    const double x0 = k0.co[0], xn = k0.co[2 * (n - 1)];
    if (n == 1) {
      // As fcurve_evaluate: a lone key extrapolates along its handles when linear (and not CONSTANT/LINEAR).
      each([&](const FCurveKeys& k, double* l, double* r) {
        const bool along = k.extrapolation == Extrapolation::linear &&
                           k.interpolation[0] == static_cast<int>(Interp::bezier);
        *l = along && f <= x0 ? extrapolation_slope(k, true) : 0.0;
        *r = along && f >= x0 ? extrapolation_slope(k, false) : 0.0;
        if (along && f < x0) *r = *l;
        if (along && f > x0) *l = *r;
        return true;
      });
      continue;
    }
    if (f < x0 - kKeyThreshold || f > xn + kKeyThreshold) {
      const bool before = f < x0;
      each([&](const FCurveKeys& k, double* l, double* r) {
        *l = *r = extrapolation_slope(k, before);
        return true;
      });
      continue;
    }
    if (f < k0.co[2 * seg]) seg = 0;
    while (seg + 2 < n && k0.co[2 * (seg + 1)] <= f) ++seg;
    const double ax = k0.co[2 * seg], bx = k0.co[2 * (seg + 1)];
    // At a key (within Blender's threshold): the slope arriving from the segment (or extrapolation) before
    // and the one leaving into the segment (or extrapolation) after it.
    std::size_t key = n;
    if (std::abs(f - ax) < kKeyThreshold) key = seg;
    else if (std::abs(bx - f) < kKeyThreshold) key = seg + 1;
    if (key < n) {
      each([&](const FCurveKeys& k, double* l, double* r) {
        bool ok = true;
        if (key == 0) *l = extrapolation_slope(k, true);
        else ok = segment_slope(k, key - 1, 1.0, l) && ok;
        if (key == n - 1) *r = extrapolation_slope(k, false);
        else ok = segment_slope(k, key, 0.0, r) && ok;
        return ok;
      });
      continue;
    }
    double t = 0.0;
    if (k0.interpolation[seg] == static_cast<int>(Interp::bezier)) {
      P2 v1 = at(k0.co, seg), v2 = at(k0.handle_right, seg), v3 = at(k0.handle_left, seg + 1), v4 = at(k0.co, seg + 1);
      correct_handles(v1, v2, v3, v4);
      t = bezier_parameter(v1.x, v2.x, v3.x, v4.x, f);
    }
    each([&](const FCurveKeys& k, double* l, double* r) {
      const bool ok = segment_slope(k, seg, t, l);
      *r = *l;
      return ok;
    });
  }
}

}  // namespace rotkit::anim
