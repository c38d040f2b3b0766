#include "rotkit/geometry/qtangent.hpp"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "rotkit/math/quat.hpp"

namespace rotkit::geometry {

using math::matrix_from_quat;
using math::quat_canonical;
using math::quat_normalize;
using math::vec_normalize;

namespace {

// Dot products written out, so the two-lane path below does the same operations in the same order.
double dot3(const vec3& a, const vec3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
double dot4(const quat& a) { return (a.w * a.w + a.x * a.x) + (a.y * a.y + a.z * a.z); }

// Finite and not zero.
bool usable(const vec3& v) {
  const bool finite = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  return finite && (v.x != 0.0 || v.y != 0.0 || v.z != 0.0);
}

// Quaternion (any sign, unit to rounding) of an orthonormal R with det +1, by
// Shepperd's method with selects instead of quat_from_matrix's 4-way branch
// (random frames mispredict it every other time; this is the encoder's inner
// loop, about a third faster so): with d = (4w^2, 4x^2, 4y^2, 4z^2) from the
// diagonal, row k of the symmetric table below is 4 q_k q, and the largest
// d_k gives q = row_k / (2 sqrt(d_k)) with no small divisor.
quat shepperd(const mat3& R) {
  auto r = [&](int i, int j) { return R[j][i]; };  // row i, column j
  const double d0 = 1.0 + r(0, 0) + r(1, 1) + r(2, 2), d1 = 1.0 + r(0, 0) - r(1, 1) - r(2, 2);
  const double d2 = 1.0 - r(0, 0) + r(1, 1) - r(2, 2), d3 = 1.0 - r(0, 0) - r(1, 1) + r(2, 2);
  const double wx = r(2, 1) - r(1, 2), wy = r(0, 2) - r(2, 0), wz = r(1, 0) - r(0, 1);  // 4wx, 4wy, 4wz
  const double xy = r(0, 1) + r(1, 0), xz = r(0, 2) + r(2, 0), yz = r(1, 2) + r(2, 1);  // 4xy, 4xz, 4yz
  // Rows (d0, wx, wy, wz), (wx, d1, xy, xz), (wy, xy, d2, yz), (wz, xz, yz, d3): pick the
  // largest diagonal's by selects.
  const bool a1 = d1 > d0, b3 = d3 > d2;
  const double da = a1 ? d1 : d0, db = b3 ? d3 : d2;
  const bool hi = db > da;
  const double dk = hi ? db : da;
  const double ra0 = a1 ? wx : d0, ra1 = a1 ? d1 : wx, ra2 = a1 ? xy : wy, ra3 = a1 ? xz : wz;
  const double rb0 = b3 ? wz : wy, rb1 = b3 ? xz : xy, rb2 = b3 ? yz : d2, rb3 = b3 ? d3 : yz;
  const double h = 0.5 / std::sqrt(dk);
  return quat((hi ? rb0 : ra0) * h, (hi ? rb1 : ra1) * h, (hi ? rb2 : ra2) * h, (hi ? rb3 : ra3) * h);
}

// +1 for x >= 0 (and -0.0), -1 below: the octahedral fold's sign.
double sign_not_zero(double x) { return x < 0.0 ? -1.0 : 1.0; }

// Round to nearest, halves up, of `scale` (c + 1) / 2 for c clamped to [-1, 1]: a unorm code.
unsigned unorm(double c, double scale) {
  const double x = std::floor(scale * (0.5 * std::clamp(c, -1.0, 1.0) + 0.5) + 0.5);
  return static_cast<unsigned>(std::clamp(x, 0.0, scale));
}

// The inverse of unorm: 2 code / scale - 1.
double from_unorm(unsigned code, double scale) { return 2.0 * static_cast<double>(code) / scale - 1.0; }

constexpr double kSqrt2 = 1.41421356237309504880;

}  // namespace

vec3 perpendicular_unit(const vec3& n) {
  // Duff et al. 2017, "Building an orthonormal basis, revisited": the first
  // basis vector of their branchless frame (unit and perpendicular to n).
  const double s = std::copysign(1.0, n.z);
  const double a = -1.0 / (s + n.z);
  const double b = n.x * n.y * a;
  return vec_normalize(vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x));
}

unsigned orthonormal_tangent_frame(const vec3& tangent, const vec3& normal, vec3* t, vec3* n) {
  unsigned flags = kFallbackNone;
  vec3 nv = normal;
  if (!usable(nv)) {
    nv = vec3(0.0, 0.0, 1.0);
    flags |= kFallbackNormal;
  }
  double n2 = dot3(nv, nv);
  if (!(n2 >= 1e-100 && n2 <= 1e100)) {  // far from 1: to unit length first (no under/overflow below)
    nv = vec_normalize(nv);
    n2 = dot3(nv, nv);
  }
  *n = nv * (1.0 / std::sqrt(n2));
  if (usable(tangent)) {
    vec3 u = tangent;
    double u2 = dot3(u, u);
    if (!(u2 >= 1e-100 && u2 <= 1e100)) {
      u = vec_normalize(u);
      u2 = dot3(u, u);
    }
    // T minus its N part, times |N|^2 (no division): p = T |N|^2 - (T . N) N.
    const vec3 p = u * n2 - dot3(u, nv) * nv;
    const double p2 = dot3(p, p), scale2 = u2 * n2 * n2;  // |p|^2 = sin^2(T, N) scale2
    if (p2 > kTangentParallelSine * kTangentParallelSine * scale2) {
      const vec3 p1 = p * (1.0 / std::sqrt(p2));
      if (p2 >= 0.25 * scale2) {
        *t = p1;  // the N part left by rounding is a few ulp
        return flags;
      }
      // T was near N: a second Gram-Schmidt pass removes the N part the first left (~ulp / sin).
      const vec3 p3 = p1 - dot3(p1, *n) * *n;
      *t = p3 * (1.0 / std::sqrt(dot3(p3, p3)));
      return flags;
    }
  }
  *t = perpendicular_unit(*n);
  return flags | kFallbackTangent;
}

quat qtangent_with_sign(const quat& q, double sign) {
  quat r = quat_canonical(quat_normalize(q));
  if (!(r.w >= kQTangentBias)) {
    // Raise w to the bias and shrink the vector part to keep |r| = 1 (it is
    // non-zero: |v|^2 = 1 - w^2 > 1 - bias^2).
    const double v2 = r.x * r.x + r.y * r.y + r.z * r.z;
    const double s = std::sqrt((1.0 - kQTangentBias * kQTangentBias) / v2);
    r = quat(kQTangentBias, r.x * s, r.y * s, r.z * s);
  }
  return r * (sign < 0.0 ? -1.0 : 1.0);
}

unsigned qtangent_encode(const vec3& tangent, const vec3& normal, double sign, quat* q) {
  vec3 t, n;
  const unsigned flags = orthonormal_tangent_frame(tangent, normal, &t, &n);
  // Columns (T, N x T, N): a proper rotation for either handedness; the sign goes into w.
  const mat3 R(t, glm::cross(n, t), n);
  quat r = shepperd(R);  // unit to a few ulp: one Newton step for 1 / |r| (no sqrt, no division)
  r = r * ((1.5 - 0.5 * dot4(r)) * std::copysign(1.0, r.w));  // and w >= 0 by a multiply
  if (!(r.w >= kQTangentBias)) r = qtangent_with_sign(r, 1.0);
  *q = r * (sign < 0.0 ? -1.0 : 1.0);
  return flags;
}

#if defined(__SSE2__)
namespace {

// m ? a : b per lane (m all ones or all zeros).
inline __m128d select(__m128d m, __m128d a, __m128d b) {
  return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b));
}

// Lane k of (a, b, c) loaded from three consecutive vec3 of two frames: x, y, z of frames 0 and 1.
inline void load_xyz(const double* p, __m128d* x, __m128d* y, __m128d* z) {
  const __m128d a = _mm_loadu_pd(p), b = _mm_loadu_pd(p + 2), c = _mm_loadu_pd(p + 4);
  *x = _mm_shuffle_pd(a, b, 2);
  *y = _mm_shuffle_pd(a, c, 1);
  *z = _mm_shuffle_pd(b, c, 2);
}

// Frames i and i + 1 by qtangent_encode's regular path, operation for operation
// (so bit for bit the same); false in a lane whose frame needs a fallback or the bias.
inline int encode_two(const double* t, const double* n, const double* s, double* q) {
  __m128d tx, ty, tz, nx, ny, nz;
  load_xyz(t, &tx, &ty, &tz);
  load_xyz(n, &nx, &ny, &nz);
  const __m128d one = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5);
  const __m128d lo = _mm_set1_pd(1e-100), hi = _mm_set1_pd(1e100);
  auto dot = [](__m128d ax, __m128d ay, __m128d az, __m128d bx, __m128d by, __m128d bz) {
    return _mm_add_pd(_mm_add_pd(_mm_mul_pd(ax, bx), _mm_mul_pd(ay, by)), _mm_mul_pd(az, bz));
  };
  const __m128d n2 = dot(nx, ny, nz, nx, ny, nz), u2 = dot(tx, ty, tz, tx, ty, tz);
  const __m128d tn = dot(tx, ty, tz, nx, ny, nz);
  const __m128d px = _mm_sub_pd(_mm_mul_pd(tx, n2), _mm_mul_pd(tn, nx));
  const __m128d py = _mm_sub_pd(_mm_mul_pd(ty, n2), _mm_mul_pd(tn, ny));
  const __m128d pz = _mm_sub_pd(_mm_mul_pd(tz, n2), _mm_mul_pd(tn, nz));
  const __m128d p2 = dot(px, py, pz, px, py, pz), scale2 = _mm_mul_pd(_mm_mul_pd(u2, n2), n2);
  __m128d ok = _mm_and_pd(_mm_and_pd(_mm_cmpge_pd(n2, lo), _mm_cmple_pd(n2, hi)),
                          _mm_and_pd(_mm_cmpge_pd(u2, lo), _mm_cmple_pd(u2, hi)));
  ok = _mm_and_pd(ok, _mm_cmpge_pd(p2, _mm_mul_pd(_mm_set1_pd(0.25), scale2)));
  const __m128d inv_n = _mm_div_pd(one, _mm_sqrt_pd(n2)), inv_p = _mm_div_pd(one, _mm_sqrt_pd(p2));
  nx = _mm_mul_pd(nx, inv_n), ny = _mm_mul_pd(ny, inv_n), nz = _mm_mul_pd(nz, inv_n);
  tx = _mm_mul_pd(px, inv_p), ty = _mm_mul_pd(py, inv_p), tz = _mm_mul_pd(pz, inv_p);
  // B = N x T; Shepperd on the columns (T, B, N) as shepperd() does.
  const __m128d bx = _mm_sub_pd(_mm_mul_pd(ny, tz), _mm_mul_pd(ty, nz));
  const __m128d by = _mm_sub_pd(_mm_mul_pd(nz, tx), _mm_mul_pd(tz, nx));
  const __m128d bz = _mm_sub_pd(_mm_mul_pd(nx, ty), _mm_mul_pd(tx, ny));
  const __m128d d0 = _mm_add_pd(_mm_add_pd(_mm_add_pd(one, tx), by), nz);
  const __m128d d1 = _mm_sub_pd(_mm_sub_pd(_mm_add_pd(one, tx), by), nz);
  const __m128d d2 = _mm_sub_pd(_mm_add_pd(_mm_sub_pd(one, tx), by), nz);
  const __m128d d3 = _mm_add_pd(_mm_sub_pd(_mm_sub_pd(one, tx), by), nz);
  const __m128d wx = _mm_sub_pd(bz, ny), wy = _mm_sub_pd(nx, tz), wz = _mm_sub_pd(ty, bx);
  const __m128d xy = _mm_add_pd(bx, ty), xz = _mm_add_pd(nx, tz), yz = _mm_add_pd(ny, bz);
  const __m128d a1 = _mm_cmpgt_pd(d1, d0), b3 = _mm_cmpgt_pd(d3, d2);
  const __m128d da = select(a1, d1, d0), db = select(b3, d3, d2);
  const __m128d up = _mm_cmpgt_pd(db, da);
  const __m128d h = _mm_div_pd(half, _mm_sqrt_pd(select(up, db, da)));
  __m128d qw = _mm_mul_pd(select(up, select(b3, wz, wy), select(a1, wx, d0)), h);
  __m128d qx = _mm_mul_pd(select(up, select(b3, xz, xy), select(a1, d1, wx)), h);
  __m128d qy = _mm_mul_pd(select(up, select(b3, yz, d2), select(a1, xy, wy)), h);
  __m128d qz = _mm_mul_pd(select(up, select(b3, d3, yz), select(a1, xz, wz)), h);
  // One Newton step for 1 / |q|, times copysign(1, w); then the handedness.
  const __m128d q2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(qw, qw), _mm_mul_pd(qx, qx)),
                                _mm_add_pd(_mm_mul_pd(qy, qy), _mm_mul_pd(qz, qz)));
  const __m128d sign_bit = _mm_set1_pd(-0.0);
  const __m128d f = _mm_mul_pd(_mm_sub_pd(_mm_set1_pd(1.5), _mm_mul_pd(half, q2)),
                               _mm_or_pd(_mm_and_pd(qw, sign_bit), one));
  qw = _mm_mul_pd(qw, f), qx = _mm_mul_pd(qx, f), qy = _mm_mul_pd(qy, f), qz = _mm_mul_pd(qz, f);
  ok = _mm_and_pd(ok, _mm_cmpge_pd(qw, _mm_set1_pd(kQTangentBias)));
  const __m128d g = select(_mm_cmplt_pd(_mm_loadu_pd(s), _mm_setzero_pd()), _mm_set1_pd(-1.0), one);
  qw = _mm_mul_pd(qw, g), qx = _mm_mul_pd(qx, g), qy = _mm_mul_pd(qy, g), qz = _mm_mul_pd(qz, g);
  _mm_storeu_pd(q, _mm_unpacklo_pd(qw, qx));
  _mm_storeu_pd(q + 2, _mm_unpacklo_pd(qy, qz));
  _mm_storeu_pd(q + 4, _mm_unpackhi_pd(qw, qx));
  _mm_storeu_pd(q + 6, _mm_unpackhi_pd(qy, qz));
  return _mm_movemask_pd(ok);
}

}  // namespace
#endif

void qtangent_encode_n(const double* t, const double* n, const double* s, std::size_t count, double* q,
                       std::uint8_t* fallback) {
  auto one = [&](std::size_t i) {
    quat r;
    const unsigned f = qtangent_encode(vec3_from(t + 3 * i), vec3_from(n + 3 * i), s[i], &r);
    quat_to_wxyz(r, q + 4 * i);
    if (fallback) fallback[i] = static_cast<std::uint8_t>(f);
  };
  std::size_t i = 0;
#if defined(__SSE2__)
  for (; i + 2 <= count; i += 2) {
    const int ok = encode_two(t + 3 * i, n + 3 * i, s + i, q + 4 * i);
    if (fallback) fallback[i] = fallback[i + 1] = kFallbackNone;
    if (!(ok & 1)) one(i);  // rare: a fallback frame or the bias
    if (!(ok & 2)) one(i + 1);
  }
#endif
  for (; i < count; ++i) one(i);
}

TangentFrame qtangent_decode(const quat& q) {
  const mat3 R = matrix_from_quat(q);
  return TangentFrame{R[0], R[2], q.w < 0.0 ? -1.0 : 1.0};
}

void qtangent_to_int16(const quat& q, std::int16_t code[4]) {
  const quat u = quat_normalize(q);
  const double c[4] = {u.w, u.x, u.y, u.z};
  for (int i = 0; i < 4; ++i)
    code[i] = static_cast<std::int16_t>(std::lround(std::clamp(c[i], -1.0, 1.0) * 32767.0));
}

quat qtangent_from_int16(const std::int16_t code[4]) {
  double c[4];
  for (int i = 0; i < 4; ++i) c[i] = std::max(static_cast<double>(code[i]) / 32767.0, -1.0);
  return quat_normalize(quat(c[0], c[1], c[2], c[3]));
}

void qtangent_to_rgba8(const quat& q, std::uint8_t code[4]) {
  const quat u = quat_normalize(q);
  const double c[4] = {u.w, u.x, u.y, u.z};
  for (int i = 0; i < 4; ++i) code[i] = static_cast<std::uint8_t>(unorm(c[i], 255.0));
}

quat qtangent_from_rgba8(const std::uint8_t code[4]) {
  double c[4];
  for (int i = 0; i < 4; ++i) c[i] = from_unorm(code[i], 255.0);
  return quat_normalize(quat(c[0], c[1], c[2], c[3]));
}

std::uint32_t qtangent_to_smallest3(const quat& q) {
  const quat u = quat_normalize(q);
  double c[4] = {u.w, u.x, u.y, u.z};
  int big = 0;
  for (int i = 1; i < 4; ++i)
    if (std::abs(c[i]) > std::abs(c[big])) big = i;
  const double flip = c[big] < 0.0 ? -1.0 : 1.0;  // q or -q: the dropped component positive
  std::uint32_t code = static_cast<std::uint32_t>(big) << 30;
  int slot = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == big) continue;
    code |= static_cast<std::uint32_t>(unorm(flip * c[i] * kSqrt2, 1023.0)) << (10 * slot);
    ++slot;
  }
  return code;
}

quat qtangent_from_smallest3(std::uint32_t code, double sign) {
  const int big = static_cast<int>(code >> 30);
  double c[4];
  double sum = 0.0;
  int slot = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == big) continue;
    c[i] = from_unorm((code >> (10 * slot)) & 1023u, 1023.0) / kSqrt2;
    sum += c[i] * c[i];
    ++slot;
  }
  c[big] = std::sqrt(std::max(0.0, 1.0 - sum));
  return qtangent_with_sign(quat(c[0], c[1], c[2], c[3]), sign);
}

void octahedral_from_unit(const vec3& v, double* u, double* w) {
  const double l1 = std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
  double x = v.x / l1, y = v.y / l1;
  if (v.z < 0.0) {  // fold the lower half over the diagonals
    const double fx = (1.0 - std::abs(y)) * sign_not_zero(x);
    y = (1.0 - std::abs(x)) * sign_not_zero(y);
    x = fx;
  }
  *u = x;
  *w = y;
}

vec3 unit_from_octahedral(double u, double w) {
  vec3 p(u, w, 1.0 - std::abs(u) - std::abs(w));
  if (p.z < 0.0) {  // unfold (|p|_1 stays 1)
    const double x = (1.0 - std::abs(p.y)) * sign_not_zero(p.x);
    p.y = (1.0 - std::abs(p.x)) * sign_not_zero(p.y);
    p.x = x;
  }
  return p / glm::length(p);
}

unsigned octahedral_frame_encode(const vec3& tangent, const vec3& normal, double sign, int bits,
                                 std::uint16_t code[4]) {
  vec3 t, n;
  const unsigned flags = orthonormal_tangent_frame(tangent, normal, &t, &n);
  const double scale = std::ldexp(1.0, bits) - 1.0;
  double c[4];
  octahedral_from_unit(n, &c[0], &c[1]);
  octahedral_from_unit(t, &c[2], &c[3]);
  for (int i = 0; i < 4; ++i) code[i] = static_cast<std::uint16_t>(unorm(c[i], scale));
  if (sign < 0.0) code[3] = static_cast<std::uint16_t>(code[3] | 0x8000u);
  return flags;
}

TangentFrame octahedral_frame_decode(const std::uint16_t code[4], int bits) {
  const double scale = std::ldexp(1.0, bits) - 1.0;
  const unsigned mask = (1u << bits) - 1u;
  double c[4];
  for (int i = 0; i < 4; ++i) c[i] = from_unorm(code[i] & mask, scale);
  return TangentFrame{unit_from_octahedral(c[2], c[3]), unit_from_octahedral(c[0], c[1]),
                      (code[3] & 0x8000u) ? -1.0 : 1.0};
}

}  // namespace rotkit::geometry
