// quats_from_euler_fast four lanes at a time (built with -mavx2, no -mfma: each multiply and add rounds on
// its own, as in the scalar fast_sincos and glm's quaternion product, so the lanes give the scalar results
// bit for bit). Lanes whose angle is out of fast_sincos's range (|x| > 1e5, not finite) take the scalar
// function, as does the tail.
#include <immintrin.h>

#include <cmath>

#include "rotkit/math/fast_trig.hpp"
#include "rotkit/math/fast_trig_many.hpp"
#include "rotkit/math/quat.hpp"

namespace rotkit::math::detail {
namespace {

struct Q4 {
  __m256d w, x, y, z;
};

// fast_sincos of four lanes (all within range).
void sincos4(__m256d x, __m256d* s, __m256d* c) {
  const __m256d two_over_pi = _mm256_set1_pd(6.36619772367581382433e-01);
  const __m256d p1 = _mm256_set1_pd(1.57079632673412561417e+00), p2 = _mm256_set1_pd(6.07710050630396597660e-11),
                p3 = _mm256_set1_pd(2.02226624879595063154e-21);
  const __m256d k = _mm256_round_pd(_mm256_mul_pd(x, two_over_pi), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  const __m256d r = _mm256_sub_pd(_mm256_sub_pd(_mm256_sub_pd(x, _mm256_mul_pd(k, p1)), _mm256_mul_pd(k, p2)),
                                  _mm256_mul_pd(k, p3));
  const __m256d z = _mm256_mul_pd(r, r);
  auto c1 = [](double v) { return _mm256_set1_pd(v); };
  auto madd = [](__m256d a, __m256d zz, __m256d b) { return _mm256_add_pd(a, _mm256_mul_pd(zz, b)); };
  // sr = r + r z (-1/6 + z (1/120 + ...)), innermost first as the scalar's parentheses.
  __m256d ps = madd(c1(1.0 / 6227020800.0), z,
                    madd(c1(-1.0 / 1307674368000.0), z, c1(1.0 / 355687428096000.0)));
  ps = madd(c1(-1.0 / 39916800), z, ps);
  ps = madd(c1(1.0 / 362880), z, ps);
  ps = madd(c1(-1.0 / 5040), z, ps);
  ps = madd(c1(1.0 / 120), z, ps);
  ps = madd(c1(-1.0 / 6), z, ps);
  const __m256d sr = _mm256_add_pd(r, _mm256_mul_pd(_mm256_mul_pd(r, z), ps));
  __m256d pc = madd(c1(1.0 / 20922789888000.0), z, c1(-1.0 / 6402373705728000.0));
  pc = madd(c1(-1.0 / 87178291200.0), z, pc);
  pc = madd(c1(1.0 / 479001600.0), z, pc);
  pc = madd(c1(-1.0 / 3628800), z, pc);
  pc = madd(c1(1.0 / 40320), z, pc);
  pc = madd(c1(-1.0 / 720), z, pc);
  pc = madd(c1(1.0 / 24), z, pc);
  pc = madd(c1(-0.5), z, pc);
  const __m256d cr = madd(c1(1.0), z, pc);
  // The quadrant k & 3: 1 and 3 swap sine and cosine; 2, 3 negate the sine; 1, 2 the cosine.
  const __m256i q = _mm256_and_si256(_mm256_cvtepi32_epi64(_mm256_cvtpd_epi32(k)), _mm256_set1_epi64x(3));
  const __m256d odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(q, _mm256_set1_epi64x(1)),
                                                             _mm256_set1_epi64x(1)));
  const __m256d neg_s = _mm256_castsi256_pd(_mm256_cmpgt_epi64(q, _mm256_set1_epi64x(1)));
  const __m256d neg_c = _mm256_castsi256_pd(_mm256_or_si256(_mm256_cmpeq_epi64(q, _mm256_set1_epi64x(1)),
                                                            _mm256_cmpeq_epi64(q, _mm256_set1_epi64x(2))));
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d s0 = _mm256_blendv_pd(sr, cr, odd), c0 = _mm256_blendv_pd(cr, sr, odd);
  *s = _mm256_xor_pd(s0, _mm256_and_pd(neg_s, sign));
  *c = _mm256_xor_pd(c0, _mm256_and_pd(neg_c, sign));
}

// glm's p * q, term by term in its order.
Q4 mul(const Q4& p, const Q4& q) {
  auto m = [](__m256d a, __m256d b) { return _mm256_mul_pd(a, b); };
  Q4 r;
  r.w = _mm256_sub_pd(_mm256_sub_pd(_mm256_sub_pd(m(p.w, q.w), m(p.x, q.x)), m(p.y, q.y)), m(p.z, q.z));
  r.x = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(m(p.w, q.x), m(p.x, q.w)), m(p.y, q.z)), m(p.z, q.y));
  r.y = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(m(p.w, q.y), m(p.y, q.w)), m(p.z, q.x)), m(p.x, q.z));
  r.z = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(m(p.w, q.z), m(p.z, q.w)), m(p.x, q.y)), m(p.y, q.x));
  return r;
}

// Four lanes' Euler rotations (angles e[a[j]] of each axis in order), false where a half angle is out of
// fast_sincos's range (the caller takes the scalar path then).
bool euler4(const double* const* e, const int* a, std::size_t i, Q4* out) {
  const __m256d half = _mm256_set1_pd(0.5), limit = _mm256_set1_pd(1e5), zero = _mm256_setzero_pd();
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  Q4 qs[3];
  for (int j = 0; j < 3; ++j) {
    const __m256d h = _mm256_mul_pd(half, _mm256_loadu_pd(e[a[j]] + i));
    // Not (|h| <= 1e5): out of range or NaN, as fast_sincos tests it.
    if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_and_pd(h, abs_mask), limit, _CMP_LE_OQ)) != 0xf) return false;
    __m256d sn, cs;
    sincos4(h, &sn, &cs);
    Q4& q = qs[j];
    q.w = cs, q.x = zero, q.y = zero, q.z = zero;
    (a[j] == 0 ? q.x : a[j] == 1 ? q.y : q.z) = sn;
  }
  *out = mul(mul(qs[2], qs[1]), qs[0]);
  return true;
}

const int kAxes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

}  // namespace

std::size_t check_angles_avx2(bool quaternion, EulerOrder o, const double* const* c, std::size_t n,
                              const quat& delta, const double* original, double* angles) {
  const int* a = kAxes[static_cast<int>(o)];
  const Q4 d = {_mm256_set1_pd(delta.w), _mm256_set1_pd(delta.x), _mm256_set1_pd(delta.y), _mm256_set1_pd(delta.z)};
  const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d small = _mm256_set1_pd(1e-6), four = _mm256_set1_pd(4.0), third = _mm256_set1_pd(1.0 / 3.0),
                fifth = _mm256_set1_pd(1.0 / 5.0);
  std::size_t first_zero = n;
  std::size_t i = 0;
  auto scalar = [&](std::size_t at, std::size_t m) {
    const double* cc[4] = {c[0] + at, c[1] + at, c[2] + at, quaternion ? c[3] + at : nullptr};
    const std::size_t z = check_angles_scalar(quaternion, o, cc, m, delta, original + 4 * at, angles + at);
    if (z < m && first_zero == n) first_zero = at + z;
  };
  for (; i + 4 <= n; i += 4) {
    Q4 q;
    if (quaternion) {
      const __m256d v0 = _mm256_loadu_pd(c[0] + i), v1 = _mm256_loadu_pd(c[1] + i), v2 = _mm256_loadu_pd(c[2] + i),
                    v3 = _mm256_loadu_pd(c[3] + i);
      const __m256d nn = _mm256_sqrt_pd(_mm256_add_pd(
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(v0, v0), _mm256_mul_pd(v1, v1)), _mm256_mul_pd(v2, v2)),
          _mm256_mul_pd(v3, v3)));
      if (_mm256_movemask_pd(_mm256_cmp_pd(nn, zero, _CMP_GT_OQ)) != 0xf) {  // a zero quaternion: named
        scalar(i, 4);
        continue;
      }
      const __m256d inv = _mm256_div_pd(one, nn);
      q = {_mm256_mul_pd(v0, inv), _mm256_mul_pd(v1, inv), _mm256_mul_pd(v2, inv), _mm256_mul_pd(v3, inv)};
    } else if (!euler4(c, a, i, &q)) {
      scalar(i, 4);
      continue;
    }
    const Q4 p = mul(d, q);
    // The originals of the four samples, rows (w, x, y, z) turned into lanes.
    const __m256d r0 = _mm256_loadu_pd(original + 4 * i), r1 = _mm256_loadu_pd(original + 4 * i + 4),
                  r2 = _mm256_loadu_pd(original + 4 * i + 8), r3 = _mm256_loadu_pd(original + 4 * i + 12);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1), t2 = _mm256_unpacklo_pd(r2, r3),
                  t3 = _mm256_unpackhi_pd(r2, r3);
    __m256d w = _mm256_permute2f128_pd(t0, t2, 0x20), x = _mm256_permute2f128_pd(t1, t3, 0x20),
            y = _mm256_permute2f128_pd(t0, t2, 0x31), z = _mm256_permute2f128_pd(t1, t3, 0x31);
    const __m256d dot = _mm256_add_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(p.w, w), _mm256_mul_pd(p.x, x)), _mm256_mul_pd(p.y, y)),
        _mm256_mul_pd(p.z, z));
    const __m256d flip = _mm256_and_pd(_mm256_cmp_pd(dot, zero, _CMP_LT_OQ), sign);
    w = _mm256_xor_pd(w, flip), x = _mm256_xor_pd(x, flip), y = _mm256_xor_pd(y, flip), z = _mm256_xor_pd(z, flip);
    auto sum_sq = [](__m256d e0, __m256d e1, __m256d e2, __m256d e3) {
      return _mm256_add_pd(
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(e0, e0), _mm256_mul_pd(e1, e1)), _mm256_mul_pd(e2, e2)),
          _mm256_mul_pd(e3, e3));
    };
    const __m256d d2 = sum_sq(_mm256_sub_pd(p.w, w), _mm256_sub_pd(p.x, x), _mm256_sub_pd(p.y, y),
                              _mm256_sub_pd(p.z, z));
    const __m256d s2 = sum_sq(_mm256_add_pd(p.w, w), _mm256_add_pd(p.x, x), _mm256_add_pd(p.y, y),
                              _mm256_add_pd(p.z, z));
    const int series = _mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(small, s2), _CMP_LT_OQ));
    const __m256d x2 = _mm256_div_pd(d2, s2), xs = _mm256_sqrt_pd(x2);
    const __m256d ser = _mm256_mul_pd(
        _mm256_mul_pd(four, xs),
        _mm256_sub_pd(one, _mm256_mul_pd(x2, _mm256_sub_pd(third, _mm256_mul_pd(x2, fifth)))));
    _mm256_storeu_pd(angles + i, ser);
    if (series != 0xf) {
      alignas(32) double dd[4], ss[4];
      _mm256_store_pd(dd, d2);
      _mm256_store_pd(ss, s2);
      for (int l = 0; l < 4; ++l)
        if (!(series & (1 << l))) angles[i + l] = quarter_angle_times_4(dd[l], ss[l]);
    }
  }
  if (i < n) scalar(i, n - i);
  return first_zero;
}

void bezier_parameters_avx2(const double* x1, const double* x2, const double* x3, const double* x4,
                            const double* x, std::size_t n, double* t) {
  auto c = [](double v) { return _mm256_set1_pd(v); };
  const __m256d zero = _mm256_setzero_pd(), one = c(1.0), three = c(3.0), two = c(2.0), half = c(0.5),
                quarter = c(0.25), tiny = c(1e-15);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d a = _mm256_loadu_pd(x1 + i), b = _mm256_loadu_pd(x2 + i), cc = _mm256_loadu_pd(x3 + i),
                  d4 = _mm256_loadu_pd(x4 + i), xx = _mm256_loadu_pd(x + i);
    // As the scalar: len, c0 .. c3 with the same parentheses.
    const __m256d len = _mm256_sub_pd(d4, a);
    const __m256d c0 = _mm256_sub_pd(a, xx), c1 = _mm256_mul_pd(three, _mm256_sub_pd(b, a));
    const __m256d c2 = _mm256_mul_pd(three, _mm256_add_pd(_mm256_sub_pd(a, _mm256_mul_pd(two, b)), cc));
    const __m256d c3 = _mm256_add_pd(len, _mm256_mul_pd(three, _mm256_sub_pd(b, cc)));
    const __m256d c3x3 = _mm256_mul_pd(three, c3), c2x2 = _mm256_mul_pd(two, c2);
    // t = len > 0 ? clamp((x - x1) / len, 0, 1) : 0 (std::clamp: v < lo ? lo : hi < v ? hi : v).
    __m256d t0 = _mm256_div_pd(_mm256_sub_pd(xx, a), len);
    t0 = _mm256_blendv_pd(t0, one, _mm256_cmp_pd(one, t0, _CMP_LT_OQ));
    t0 = _mm256_blendv_pd(t0, zero, _mm256_cmp_pd(t0, zero, _CMP_LT_OQ));
    __m256d tt = _mm256_and_pd(t0, _mm256_cmp_pd(len, zero, _CMP_GT_OQ));
    __m256d lo = zero, hi = one;
    __m256d active = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    for (int it = 0; it < 100 && _mm256_movemask_pd(active) != 0; ++it) {
      const __m256d f = _mm256_add_pd(
          _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(c3, tt), c2), tt), c1), tt), c0);
      active = _mm256_andnot_pd(_mm256_cmp_pd(f, zero, _CMP_EQ_OQ), active);  // f == 0: done, t kept
      const __m256d neg = _mm256_cmp_pd(f, zero, _CMP_LT_OQ);
      lo = _mm256_blendv_pd(lo, tt, _mm256_and_pd(active, neg));
      hi = _mm256_blendv_pd(hi, tt, _mm256_andnot_pd(neg, active));
      const __m256d dd = _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(c3x3, tt), c2x2), tt), c1);
      const __m256d mid = _mm256_mul_pd(half, _mm256_add_pd(lo, hi));
      __m256d next = _mm256_blendv_pd(mid, _mm256_sub_pd(tt, _mm256_div_pd(f, dd)), _mm256_cmp_pd(dd, zero, _CMP_GT_OQ));
      const __m256d inside = _mm256_and_pd(_mm256_cmp_pd(next, lo, _CMP_GT_OQ), _mm256_cmp_pd(next, hi, _CMP_LT_OQ));
      const __m256d far = _mm256_cmp_pd(_mm256_and_pd(_mm256_sub_pd(next, tt), abs_mask),
                                        _mm256_mul_pd(quarter, _mm256_sub_pd(hi, lo)), _CMP_GT_OQ);
      next = _mm256_blendv_pd(next, mid, _mm256_or_pd(_mm256_xor_pd(inside, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))), far));
      const __m256d step = _mm256_and_pd(_mm256_sub_pd(next, tt), abs_mask);
      tt = _mm256_blendv_pd(tt, next, active);
      const __m256d done = _mm256_or_pd(_mm256_cmp_pd(step, tiny, _CMP_LT_OQ),
                                        _mm256_cmp_pd(_mm256_sub_pd(hi, lo), tiny, _CMP_LT_OQ));
      active = _mm256_andnot_pd(done, active);
    }
    _mm256_storeu_pd(t + i, tt);
  }
  if (i < n) bezier_parameters_scalar(x1 + i, x2 + i, x3 + i, x4 + i, x + i, n - i, t + i);
}

void quats_normalized_avx2(const double* w, const double* x, const double* y, const double* z, std::size_t n,
                           double* wxyz) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d vw = _mm256_loadu_pd(w + i), vx = _mm256_loadu_pd(x + i), vy = _mm256_loadu_pd(y + i),
                  vz = _mm256_loadu_pd(z + i);
    const __m256d nn = _mm256_sqrt_pd(_mm256_add_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(vw, vw), _mm256_mul_pd(vx, vx)), _mm256_mul_pd(vy, vy)),
        _mm256_mul_pd(vz, vz)));
    // Lanes (w, x, y, z) of samples into rows: the 4 x 4 transpose.
    const __m256d a = _mm256_div_pd(vw, nn), b = _mm256_div_pd(vx, nn), c = _mm256_div_pd(vy, nn),
                  d = _mm256_div_pd(vz, nn);
    const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b), t2 = _mm256_unpacklo_pd(c, d),
                  t3 = _mm256_unpackhi_pd(c, d);
    _mm256_storeu_pd(wxyz + 4 * i, _mm256_permute2f128_pd(t0, t2, 0x20));
    _mm256_storeu_pd(wxyz + 4 * i + 4, _mm256_permute2f128_pd(t1, t3, 0x20));
    _mm256_storeu_pd(wxyz + 4 * i + 8, _mm256_permute2f128_pd(t0, t2, 0x31));
    _mm256_storeu_pd(wxyz + 4 * i + 12, _mm256_permute2f128_pd(t1, t3, 0x31));
  }
  if (i < n) quats_normalized_scalar(w + i, x + i, y + i, z + i, n - i, wxyz + 4 * i);
}

void quats_from_euler_fast_avx2(const double* ex, const double* ey, const double* ez, std::size_t n,
                                EulerOrder o, double* wxyz) {
  static const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int* a = axes[static_cast<int>(o)];
  const double* e[3] = {ex, ey, ez};
  const __m256d half = _mm256_set1_pd(0.5), limit = _mm256_set1_pd(1e5), zero = _mm256_setzero_pd();
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Q4 qs[3];
    bool in_range = true;
    for (int j = 0; j < 3 && in_range; ++j) {
      const __m256d h = _mm256_mul_pd(half, _mm256_loadu_pd(e[a[j]] + i));
      // Not (|h| <= 1e5): out of range or NaN, as fast_sincos tests it.
      in_range = _mm256_movemask_pd(_mm256_cmp_pd(_mm256_and_pd(h, abs_mask), limit, _CMP_LE_OQ)) == 0xf;
      __m256d sn, cs;
      sincos4(h, &sn, &cs);
      Q4& q = qs[j];
      q.w = cs, q.x = zero, q.y = zero, q.z = zero;
      (a[j] == 0 ? q.x : a[j] == 1 ? q.y : q.z) = sn;
    }
    if (!in_range) {
      quats_from_euler_fast_scalar(ex + i, ey + i, ez + i, 4, o, wxyz + 4 * i);
      continue;
    }
    const Q4 r = mul(mul(qs[2], qs[1]), qs[0]);
    alignas(32) double w[4], x[4], y[4], z[4];
    _mm256_store_pd(w, r.w);
    _mm256_store_pd(x, r.x);
    _mm256_store_pd(y, r.y);
    _mm256_store_pd(z, r.z);
    for (int l = 0; l < 4; ++l) {
      double* out = wxyz + 4 * (i + l);
      out[0] = w[l], out[1] = x[l], out[2] = y[l], out[3] = z[l];
    }
  }
  if (i < n) quats_from_euler_fast_scalar(ex + i, ey + i, ez + i, n - i, o, wxyz + 4 * i);
}

}  // namespace rotkit::math::detail
