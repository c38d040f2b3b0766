// Quaternion tangent frames (QTangents): a tangent frame (T, B, N) packed as
// one unit quaternion, handedness in the sign of w, and the compact encodings
// a vertex buffer or an orientation map stores it in. Conventions:
// rotkit/conventions.hpp; the derivations and the error table: docs/qtangent.md.
//
// The encoding:
//  * T is made perpendicular to N (Gram-Schmidt), both unit length.
//  * q is the rotation whose matrix has columns (T, N x T, N); for a
//    right-handed frame (sign +1) that is (T, B, N) with B = N x T.
//  * Right-handed: w >= kQTangentBias. Mirrored (sign -1, B = -(N x T)): the
//    same rotation with w <= -kQTangentBias (q and -q are one rotation, so the
//    sign of w is free to carry the handedness). A rotation whose w is below
//    the bias gets w = bias and its vector part scaled to keep |q| = 1, which
//    turns the frame by at most 2 asin(kQTangentBias) = 6.1e-5 rad.
//  * Decoding: sign = -1 if w < 0 else +1 (w = -0.0 reads +1); T and N are
//    columns 0 and 2 of R(q); B = sign (N x T).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rotkit/conventions.hpp"

namespace rotkit::geometry {

// |w| of every encoded frame is at least this: one snorm16 step (1 / 32767),
// so w quantizes to a non-zero int16 code and to an RGBA8 code on its own side
// of 127.5, and the handedness survives both.
inline constexpr double kQTangentBias = 1.0 / 32767.0;

// The tangent falls back when its part perpendicular to N is below this
// fraction of |T| (T within 1e-6 rad of +N or -N), or T is zero or not finite.
inline constexpr double kTangentParallelSine = 1e-6;

// Which inputs of a frame were replaced by a fallback (a bit set; 0 = none).
enum FrameFallback : unsigned {
  kFallbackNone = 0,
  kFallbackTangent = 1,  // T zero, not finite or parallel to N: T = a unit vector perpendicular to N
  kFallbackNormal = 2,   // N zero or not finite: N = +Z (0, 0, 1)
};

// A decoded tangent frame: unit T and N and the bitangent sign (B = sign N x T).
struct TangentFrame {
  vec3 tangent;
  vec3 normal;
  double sign;  // +1 right-handed, -1 mirrored
};

// The unit vector perpendicular to unit n used as the fallback tangent:
// continuous in n except where n.z changes sign; (1, 0, 0) for n = +Z.
vec3 perpendicular_unit(const vec3& n);

// Orthonormal (t, n) from a raw tangent and normal: n = N / |N|, t = T minus
// its N part, normalized; falls back as FrameFallback says (never NaN).
// Returns the FrameFallback bits.
unsigned orthonormal_tangent_frame(const vec3& tangent, const vec3& normal, vec3* t, vec3* n);

// q with the handedness of `sign` (< 0: mirrored) and |w| >= kQTangentBias:
// the w >= 0 representative of q / |q|, w raised to the bias if below it, then
// negated for sign < 0. q must be non-zero.
quat qtangent_with_sign(const quat& q, double sign);

// The QTangent of a frame: tangent, normal any length (see
// orthonormal_tangent_frame), sign < 0 mirrored, else right-handed.
// Writes the unit q [w, x, y, z] and returns the FrameFallback bits.
unsigned qtangent_encode(const vec3& tangent, const vec3& normal, double sign, quat* q);

// qtangent_encode over `count` frames in flat arrays (the job the bindings run):
//   tangents, normals  #count by 3;  signs  #count (each +1 or -1)
//   q  #count by 4 [w, x, y, z] out;  fallback  #count FrameFallback bits out (or nullptr)
// Two frames at a time in SSE2 lanes where they take the regular path (the
// rest one by one); the results are those of qtangent_encode, bit for bit.
void qtangent_encode_n(const double* tangents, const double* normals, const double* signs, std::size_t count,
                       double* q, std::uint8_t* fallback);

// The frame of a QTangent q (any non-zero length): T, N columns 0 and 2 of
// R(q / |q|), sign -1 if q.w < 0 else +1.
TangentFrame qtangent_decode(const quat& q);

// --- Quantizers. Each reads a unit q (normalized first) and rounds to nearest.

// 4 x snorm16 [w, x, y, z]: code = round(32767 clamp(c, -1, 1)), so the
// component error is at most 1 / 65534. Keeps the sign of w (the handedness)
// when |w| >= kQTangentBias.
void qtangent_to_int16(const quat& q, std::int16_t code[4]);
// code / 32767 (-32768 reads -1), normalized; q must not be all zero.
quat qtangent_from_int16(const std::int16_t code[4]);

// 4 x unorm8 [w, x, y, z] (an RGBA8 texel): code = round(255 (c / 2 + 1/2)),
// component error at most 1 / 255. w >= bias gives a code >= 128, w <= -bias a
// code <= 127, so the handedness survives.
void qtangent_to_rgba8(const quat& q, std::uint8_t code[4]);
// 2 code / 255 - 1 per component, normalized.
quat qtangent_from_rgba8(const std::uint8_t code[4]);

// 10-10-10-2 "smallest three" in one 32-bit word: bits 30-31 the index
// (0 w, 1 x, 2 y, 3 z) of the largest |component| (the first of equals), made
// positive by the choice of q or -q and dropped; the other three in order,
// each times sqrt(2) (they lie in [-1/sqrt(2), 1/sqrt(2)]) as a 10-bit unorm
// round(1023 (s + 1) / 2), in bits 0-9, 10-19, 20-29. The choice of q or -q is
// spent on the dropped component, so this format CANNOT carry the handedness:
// the code of q equals the code of -q. The sign travels separately.
std::uint32_t qtangent_to_smallest3(const quat& q);
// The rotation of `code` (dropped component sqrt(max(0, 1 - sum of squares))),
// given the handedness `sign` the format does not store: qtangent_with_sign.
quat qtangent_from_smallest3(std::uint32_t code, double sign);

// --- Octahedral normal + tangent (the Godot 4 approach, for comparison).

// Octahedral map of a unit vector onto [-1, 1]^2: v / |v|_1, the lower
// hemisphere folded over the diagonals (the sign of 0 counts as +).
void octahedral_from_unit(const vec3& v, double* u, double* w);
// Its inverse, normalized: a unit vector for any (u, w) in [-1, 1]^2.
vec3 unit_from_octahedral(double u, double w);

// Largest bits per octahedral coordinate: 4 x 15 bits and a sign bit in 64.
inline constexpr int kOctahedralMaxBits = 15;

// Frame -> 4 x uint16 [N_u, N_v, T_u, T_v | sign]: T and N made orthonormal
// as in orthonormal_tangent_frame, each octahedral coordinate a `bits`-bit
// unorm round((2^bits - 1) (c + 1) / 2) (2 <= bits <= 15), and bit 15 of the
// last word set for a mirrored frame (sign < 0). Returns the FrameFallback bits.
unsigned octahedral_frame_encode(const vec3& tangent, const vec3& normal, double sign, int bits,
                                 std::uint16_t code[4]);
// The inverse: unit T and N as stored (T is not re-orthogonalized, so T . N is
// of the order of the quantization error), sign from bit 15. Bits of code[3]
// between `bits` and 14 are ignored (callers validate them).
TangentFrame octahedral_frame_decode(const std::uint16_t code[4], int bits);

}  // namespace rotkit::geometry
