// Quaternion tangent frame bindings: conversion and wiring only; the encoding
// and the quantizers are in native/src/geometry/qtangent.cpp.
#include <array>
#include <cstdint>
#include <string>

#include "array.hpp"
#include "batch.hpp"
#include "bind.hpp"
#include "checks.hpp"
#include "rotkit/parallel.hpp"
#include "rotkit/geometry/qtangent.hpp"

namespace rotkit::bind {

namespace {

using Out3 = std::array<double*, 3>;
namespace geo = rotkit::geometry;

constexpr const char* kNotSign = "is not +1 or -1 (the bitangent sign: B = sign * cross(N, T))";
constexpr const char* kZeroCodes = "is all zero, which is no rotation";

enum class Format { int16, rgba8, smallest3 };

Format take_format(const std::string& name, const char* fn) {
  if (name == "int16") return Format::int16;
  if (name == "rgba8") return Format::rgba8;
  if (name == "smallest3_1010102") return Format::smallest3;
  throw py::value_error(std::string(fn) + ": argument 'format' must be one of 'int16', 'rgba8', " +
                        "'smallest3_1010102'; got '" + name + "'");
}

int take_bits(int bits, const char* fn) {
  if (bits < 2 || bits > geo::kOctahedralMaxBits)
    throw py::value_error(std::string(fn) + ": argument 'bits' must be in 2..15, got " +
                          std::to_string(bits));
  return bits;
}

// Codes must come as integers: a float array here is most likely a quaternion passed by mistake.
void require_integer_dtype(py::handle obj, const char* fn, const char* name) {
  py::array any = py::array::ensure(obj);
  if (!any || (any.dtype().kind() != 'i' && any.dtype().kind() != 'u'))
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must be an integer array, got " +
                          (any ? "dtype " + std::string(py::str(any.dtype())) : std::string("a non-array")));
}

// A float64 array of exact integer codes as `dtype` (a 0-d result as a numpy scalar).
py::object as_codes(const Array& a, const char* dtype) {
  py::object r = a.attr("astype")(py::dtype(dtype));
  return a.ndim() == 0 ? py::object(r[py::tuple()]) : r;
}

bool in_range(const double* c, int n, double lo, double hi) {
  for (int i = 0; i < n; ++i)
    if (!(c[i] >= lo && c[i] <= hi)) return false;
  return true;
}

bool is_sign(double s) { return s == 1.0 || s == -1.0; }

void write_frame(const geo::TangentFrame& f, const Out3& o) {
  vec3_to(f.tangent, o[0]);
  vec3_to(f.normal, o[1]);
  *o[2] = f.sign;
}

// The three frame arguments, taken (shape and dtype checked) once.
struct FrameArgs {
  Arg t, n, s;
  FrameArgs(const char* fn, py::handle t_obj, py::handle n_obj, py::handle s_obj)
      : t(arg(t_obj, fn, "tangents", {3})),
        n(arg(n_obj, fn, "normals", {3})),
        s(arg(s_obj, fn, "signs", {})) {}
};

// Runs encode(T, N, sign, out) -> FrameFallback bits over the broadcast frames:
// the codes, and the fallback mask as uint8 when asked for (else not even stored).
template <class Encode>
py::object encode_frames(const char* fn, const FrameArgs& a, bool return_degenerate, const char* dtype,
                         Encode encode) {
  const Arg &t = a.t, &n = a.n, &s = a.s;
  const std::array<const char*, 3> names = {"tangents", "normals", "signs"};
  const std::array<const Arg*, 3> args = {&t, &n, &s};
  if (!return_degenerate) {
    auto out = run_batch<3, 1>(fn, names, args, {Shape{4}}, [&encode](const In3& in, const Out1& o) {
      if (!is_sign(*in[2])) return Fail{2, kNotSign};
      encode(vec3_from(in[0]), vec3_from(in[1]), *in[2], o[0]);
      return kOk;
    });
    return dtype ? as_codes(out[0], dtype) : result(out[0]);
  }
  auto out = run_batch<3, 2>(fn, names, args, {Shape{4}, Shape{}}, [&encode](const In3& in, const Out2& o) {
    if (!is_sign(*in[2])) return Fail{2, kNotSign};
    *o[1] = encode(vec3_from(in[0]), vec3_from(in[1]), *in[2], o[0]);
    return kOk;
  });
  return py::make_tuple(dtype ? as_codes(out[0], dtype) : result(out[0]), as_codes(out[1], "uint8"));
}

// The fast path of qtangent_encode: tangents, normals and signs of one batch
// shape (no broadcasting), all finite, every sign +-1 (checked here in one
// pass); the core's two-lane job then runs on two threads. Returns None when
// these do not hold, and the caller takes run_batch, which names the problem.
py::object qtangent_encode_job(const FrameArgs& a, bool return_degenerate) {
  if (a.t.batch != a.n.batch || a.t.batch != a.s.batch) return py::none();
  const std::size_t count = static_cast<std::size_t>(a.s.array.size());
  const double *tp = a.t.data(), *np = a.n.data(), *sp = a.s.data();
  bool valid = all_finite(tp, 3 * count) && all_finite(np, 3 * count);
  for (std::size_t i = 0; valid && i < count; ++i) valid = is_sign(sp[i]);
  if (!valid) return py::none();
  Array q = make_out(a.s.batch, {4});
  py::array_t<std::uint8_t> flags;
  if (return_degenerate) flags = py::array_t<std::uint8_t>(a.s.batch);
  double* qp = q.mutable_data();
  std::uint8_t* fp = return_degenerate ? flags.mutable_data() : nullptr;
  {
    py::gil_scoped_release nogil;
    split_in_two(count, kParallelItems, [&](std::size_t i0, std::size_t i1) {
      geo::qtangent_encode_n(tp + 3 * i0, np + 3 * i0, sp + i0, i1 - i0, qp + 4 * i0, fp ? fp + i0 : nullptr);
    });
  }
  if (!return_degenerate) return result(q);
  return py::make_tuple(result(q), flags.ndim() == 0 ? py::object(flags[py::tuple()]) : py::object(flags));
}

RealOrFlagged qtangent_encode_py(ArrayLike t_obj, ArrayLike n_obj, ArrayLike s_obj, bool return_degenerate) {
  const char* fn = "qtangent_encode";
  const FrameArgs a(fn, t_obj, n_obj, s_obj);
  py::object fast = qtangent_encode_job(a, return_degenerate);
  if (!fast.is_none()) return RealOrFlagged(fast);
  auto encode = [](const vec3& t, const vec3& n, double sign, double* out) {
    quat q;
    const unsigned flags = geo::qtangent_encode(t, n, sign, &q);
    quat_to_wxyz(q, out);
    return flags;
  };
  return RealOrFlagged(encode_frames(fn, a, return_degenerate, nullptr, encode));
}

std::tuple<Real, Real, Real> qtangent_decode_py(ArrayLike q_obj) {
  const char* fn = "qtangent_decode";
  Arg q = arg(q_obj, fn, "q", {4});
  const std::array<Shape, 3> cores = {Shape{3}, Shape{3}, Shape{}};
  auto out = run_batch<1, 3>(fn, {"q"}, {&q}, cores, [](const In1& in, const Out3& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!math::quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    write_frame(geo::qtangent_decode(qq), o);
    return kOk;
  });
  return {result(out[0]), result(out[1]), result(out[2])};
}

IntegerArray qtangent_quantize_py(ArrayLike q_obj, const std::string& format) {
  const char* fn = "qtangent_quantize";
  const Format f = take_format(format, fn);
  Arg q = arg(q_obj, fn, "q", {4});
  const Shape core = f == Format::smallest3 ? Shape{} : Shape{4};
  auto out = run_batch<1, 1>(fn, {"q"}, {&q}, {core}, [f](const In1& in, const Out1& o) {
    const quat qq = quat_from_wxyz(in[0]);
    if (!math::quat_is_nonzero(qq)) return Fail{0, kZeroQuat};
    if (f == Format::int16) {
      std::int16_t c[4];
      geo::qtangent_to_int16(qq, c);
      for (int i = 0; i < 4; ++i) o[0][i] = c[i];
    } else if (f == Format::rgba8) {
      std::uint8_t c[4];
      geo::qtangent_to_rgba8(qq, c);
      for (int i = 0; i < 4; ++i) o[0][i] = c[i];
    } else {
      *o[0] = geo::qtangent_to_smallest3(qq);
    }
    return kOk;
  });
  return IntegerArray(as_codes(out[0], f == Format::int16 ? "int16" : f == Format::rgba8 ? "uint8" : "uint32"));
}

Real qtangent_dequantize_py(ArrayLike codes_obj, const std::string& format, OptionalArrayLike signs_obj) {
  const char* fn = "qtangent_dequantize";
  const Format f = take_format(format, fn);
  require_integer_dtype(codes_obj, fn, "codes");
  if (f == Format::smallest3) {
    if (signs_obj.is_none())
      throw py::value_error(std::string(fn) +
                            ": argument 'signs' is required for format 'smallest3_1010102', which does not "
                            "store the handedness (pass the bitangent signs, or 1 for right-handed frames)");
    Arg c = arg(codes_obj, fn, "codes", {}), s = arg(signs_obj, fn, "signs", {});
    auto body = [](const In2& in, const Out1& o) {
      if (!in_range(in[0], 1, 0.0, 4294967295.0)) return Fail{0, "has a code outside 0..2**32 - 1"};
      if (!is_sign(*in[1])) return Fail{1, kNotSign};
      quat_to_wxyz(geo::qtangent_from_smallest3(static_cast<std::uint32_t>(*in[0]), *in[1]), o[0]);
      return kOk;
    };
    return result(run_batch<2, 1>(fn, {"codes", "signs"}, {&c, &s}, {Shape{4}}, body)[0]);
  }
  if (!signs_obj.is_none())
    throw py::value_error(std::string(fn) + ": argument 'signs' is only for format 'smallest3_1010102'; '" +
                          format + "' stores the handedness in the sign of w");
  Arg c = arg(codes_obj, fn, "codes", {4});
  auto out = run_batch<1, 1>(fn, {"codes"}, {&c}, {Shape{4}}, [f](const In1& in, const Out1& o) {
    if (f == Format::int16) {
      if (!in_range(in[0], 4, -32768.0, 32767.0)) return Fail{0, "has a code outside -32768..32767"};
      const std::int16_t c16[4] = {static_cast<std::int16_t>(in[0][0]), static_cast<std::int16_t>(in[0][1]),
                                   static_cast<std::int16_t>(in[0][2]), static_cast<std::int16_t>(in[0][3])};
      if (!(c16[0] || c16[1] || c16[2] || c16[3])) return Fail{0, kZeroCodes};
      quat_to_wxyz(geo::qtangent_from_int16(c16), o[0]);
    } else {
      if (!in_range(in[0], 4, 0.0, 255.0)) return Fail{0, "has a code outside 0..255"};
      const std::uint8_t c8[4] = {static_cast<std::uint8_t>(in[0][0]), static_cast<std::uint8_t>(in[0][1]),
                                  static_cast<std::uint8_t>(in[0][2]), static_cast<std::uint8_t>(in[0][3])};
      quat_to_wxyz(geo::qtangent_from_rgba8(c8), o[0]);
    }
    return kOk;
  });
  return result(out[0]);
}

CodesOrFlagged octahedral_encode_py(ArrayLike t_obj, ArrayLike n_obj, ArrayLike s_obj, int bits,
                                bool return_degenerate) {
  const char* fn = "octahedral_encode";
  take_bits(bits, fn);
  return CodesOrFlagged(encode_frames(fn, FrameArgs(fn, t_obj, n_obj, s_obj), return_degenerate, "uint16",
                       [bits](const vec3& t, const vec3& n, double sign, double* out) {
                         std::uint16_t c[4];
                         const unsigned flags = geo::octahedral_frame_encode(t, n, sign, bits, c);
                         for (int i = 0; i < 4; ++i) out[i] = c[i];
                         return flags;
                       }));
}

std::tuple<Real, Real, Real> octahedral_decode_py(ArrayLike codes_obj, int bits) {
  const char* fn = "octahedral_decode";
  take_bits(bits, fn);
  require_integer_dtype(codes_obj, fn, "codes");
  Arg c = arg(codes_obj, fn, "codes", {4});
  const double top = static_cast<double>((1u << bits) - 1u);
  constexpr const char* kOutside = "has a code outside 0..2**bits - 1 (the last word: plus the sign bit 15)";
  const std::array<Shape, 3> cores = {Shape{3}, Shape{3}, Shape{}};
  auto out = run_batch<1, 3>(fn, {"codes"}, {&c}, cores, [bits, top](const In1& in, const Out3& o) {
    if (!in_range(in[0], 3, 0.0, top) || !in_range(in[0] + 3, 1, 0.0, 65535.0)) return Fail{0, kOutside};
    const std::uint16_t c16[4] = {static_cast<std::uint16_t>(in[0][0]), static_cast<std::uint16_t>(in[0][1]),
                                  static_cast<std::uint16_t>(in[0][2]), static_cast<std::uint16_t>(in[0][3])};
    if ((c16[3] & 0x7FFFu) > static_cast<unsigned>(top)) return Fail{0, kOutside};
    write_frame(geo::octahedral_frame_decode(c16, bits), o);
    return kOk;
  });
  return {result(out[0]), result(out[1]), result(out[2])};
}

}  // namespace

void bind_qtangent(py::module_& m) {
  m.def("qtangent_encode", &qtangent_encode_py, py::arg("tangents"), py::arg("normals"), py::arg("signs"),
        py::arg("return_degenerate") = false,
        R"doc(Tangent frames as quaternion tangent frames (QTangents), handedness in the sign of w.

T is made perpendicular to N (Gram-Schmidt); q is the unit quaternion whose
rotation matrix has columns (T, N x T, N), which is (T, B, N) for a
right-handed frame (B = sign * cross(N, T), Blender's and glTF's convention).
Right-handed frames get w >= QTANGENT_BIAS (1/32767, one int16 step, so w never
quantizes to 0); mirrored frames (sign -1) the same rotation with
w <= -QTANGENT_BIAS. A rotation whose |w| is below the bias is moved to it,
which turns the frame by at most 2 asin(QTANGENT_BIAS) = 6.1e-5 rad.

Degenerate frames never give NaN: a zero normal becomes +Z [0, 0, 1]; a zero
tangent, or one within 1e-6 rad of +-N, becomes a unit vector perpendicular to
N ([1, 0, 0] for N = +Z). Which elements fell back is reported with
return_degenerate=True.

Parameters
----------
tangents : (..., 3) array_like
    Tangents T, any non-zero length.
normals : (..., 3) array_like
    Normals N, any non-zero length.
signs : (...) array_like
    Bitangent signs, each exactly +1 or -1 (Blender's bitangent_sign, glTF's
    TANGENT.w). Leading shapes of the three broadcast.
return_degenerate : bool, optional
    Also return the fallback mask (default False).

Returns
-------
q : (..., 4) float64
    Unit quaternions [w, x, y, z], sign(w) = sign, |w| >= QTANGENT_BIAS.
degenerate : (...) uint8, only with return_degenerate=True
    Bit set per frame: QTANGENT_FALLBACK_TANGENT (1) the tangent was replaced,
    QTANGENT_FALLBACK_NORMAL (2) the normal was replaced; 0 none.

Raises
------
ValueError
    A wrong shape, NaN or inf, or a sign other than +1 / -1, naming the
    argument and the index.)doc");
  m.def("qtangent_decode", &qtangent_decode_py, py::arg("q"),
        R"doc(Tangent frames of quaternion tangent frames (the inverse of qtangent_encode).

Parameters
----------
q : (..., 4) array_like
    QTangents [w, x, y, z], any non-zero length (normalized first).

Returns
-------
tangents : (..., 3) float64
    T = column 0 of R(q), unit.
normals : (..., 3) float64
    N = column 2 of R(q), unit, perpendicular to T.
signs : (...) float64
    -1.0 where w < 0 (mirrored), else +1.0 (w = 0 and -0.0 read +1). The
    bitangent is signs * cross(normals, tangents).

Raises
------
ValueError
    A wrong shape, NaN or inf, or a zero quaternion, naming the index.)doc");
  m.def("qtangent_quantize", &qtangent_quantize_py, py::arg("q"), py::arg("format"),
        R"doc(Quantize quaternion tangent frames into a compact format (round to nearest).

Formats (error bounds and measurements: docs/qtangent.md):

- 'int16': (..., 4) int16 [w, x, y, z], round(32767 c); keeps the sign of w.
- 'rgba8': (..., 4) uint8 [w, x, y, z], round(255 (c / 2 + 1/2)) (an RGBA8
  texel); w >= QTANGENT_BIAS gives a w code >= 128, w <= -QTANGENT_BIAS <= 127,
  so the handedness survives.
- 'smallest3_1010102': (...) uint32; bits 30-31 the index (0 w, 1 x, 2 y, 3 z)
  of the largest |component|, made positive (q or -q) and dropped; the other
  three in order, times sqrt(2), as 10-bit unorms round(1023 (s + 1) / 2) in
  bits 0-9, 10-19, 20-29. This format does NOT store the handedness (q and -q
  give the same code): keep the signs separately and pass them to
  qtangent_dequantize.

Parameters
----------
q : (..., 4) array_like
    Quaternions [w, x, y, z] (from qtangent_encode; normalized first).
format : str
    'int16', 'rgba8' or 'smallest3_1010102'.

Returns
-------
codes : (..., 4) int16, (..., 4) uint8 or (...) uint32
    As listed above.

Raises
------
ValueError
    An unknown format, a wrong shape, NaN or inf, or a zero quaternion.)doc");
  m.def("qtangent_dequantize", &qtangent_dequantize_py, py::arg("codes"), py::arg("format"),
        py::arg("signs") = py::none(),
        R"doc(Quaternion tangent frames from quantized codes (the inverse of qtangent_quantize).

Parameters
----------
codes : (..., 4) or (...) array_like of integers
    As qtangent_quantize returns for `format` (any integer dtype; values in
    the format's range).
format : str
    'int16', 'rgba8' or 'smallest3_1010102'.
signs : (...) array_like, required for 'smallest3_1010102' only
    The handedness the format does not store, each +1 or -1; broadcasts
    against codes. Refused for the other formats (they store it in w).

Returns
-------
q : (..., 4) float64
    Unit quaternions [w, x, y, z]; for 'int16' and 'rgba8' sign(w) is the
    stored handedness; for 'smallest3_1010102' |w| >= QTANGENT_BIAS with the
    sign of `signs`, as qtangent_encode makes them.

Raises
------
ValueError
    An unknown format, non-integer codes, a code out of range, all-zero int16
    codes, signs missing (or given where not used), or a sign not +1 / -1.)doc");
  m.def("octahedral_encode", &octahedral_encode_py, py::arg("tangents"), py::arg("normals"), py::arg("signs"),
        py::arg("bits") = 15, py::arg("return_degenerate") = false,
        R"doc(Tangent frames as two octahedral unit vectors and a sign bit (as Godot 4 stores them).

T and N are made orthonormal exactly as in qtangent_encode (same fallbacks),
each mapped to the octahedron [-1, 1]^2 (v / |v|_1, the lower half folded) and
each coordinate stored as a `bits`-bit unorm round((2^bits - 1) (c + 1) / 2).
Budget 4 * bits + 1 bits in four uint16 words; bits = 15 fills 64 bits, the
size of an int16 QTangent.

Parameters
----------
tangents : (..., 3) array_like
    Tangents T, any non-zero length.
normals : (..., 3) array_like
    Normals N, any non-zero length.
signs : (...) array_like
    Bitangent signs, each +1 or -1. Leading shapes broadcast.
bits : int, optional
    Bits per octahedral coordinate, 2..15 (default 15).
return_degenerate : bool, optional
    Also return the fallback mask, as qtangent_encode (default False).

Returns
-------
codes : (..., 4) uint16
    [N_u, N_v, T_u, T_v], bit 15 of the last word set for mirrored frames.
degenerate : (...) uint8, only with return_degenerate=True
    As qtangent_encode.

Raises
------
ValueError
    bits outside 2..15, a wrong shape, NaN or inf, or a sign not +1 / -1.)doc");
  m.def("octahedral_decode", &octahedral_decode_py, py::arg("codes"), py::arg("bits") = 15,
        R"doc(Tangent frames from octahedral codes (the inverse of octahedral_encode).

Parameters
----------
codes : (..., 4) array_like of integers
    [N_u, N_v, T_u, T_v | sign bit 15], each coordinate in 0..2^bits - 1.
bits : int, optional
    Bits per coordinate, as encoded (default 15).

Returns
-------
tangents : (..., 3) float64
    Unit T as stored: not re-orthogonalized against N, so T . N is of the
    order of the quantization error.
normals : (..., 3) float64
    Unit N.
signs : (...) float64
    -1.0 where bit 15 of the last word is set, else +1.0.

Raises
------
ValueError
    bits outside 2..15, non-integer codes or a code out of range.)doc");
  m.attr("QTANGENT_BIAS") = geo::kQTangentBias;
  m.attr("QTANGENT_FALLBACK_TANGENT") = static_cast<int>(geo::kFallbackTangent);
  m.attr("QTANGENT_FALLBACK_NORMAL") = static_cast<int>(geo::kFallbackNormal);
}

}  // namespace rotkit::bind
