"""Quaternion tangent frames and their quantizers (docs/qtangent.md).

Oracles: SciPy's Rotation.from_matrix of the frame's columns, mathutils, numpy
re-implementations of each code layout, and the error bounds derived in
docs/qtangent.md, written out again here.
"""

import math

import bpy  # noqa: F401  (mathutils comes with the bpy module)
import mathutils
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit

BIAS = 1.0 / 32767.0
BIAS_ANGLE = 2 * math.asin(BIAS)  # how far the bias may turn a frame


def frames(rng, n):
    """n random orthonormal frames (T, N) (uniform rotations) and random signs, half mirrored."""
    R = Rotation.random(n, random_state=rng).as_matrix()
    signs = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    return R[:, :, 0], R[:, :, 2], signs


def angle(a, b):
    """Angle between rows of a and b (atan2 form)."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...i,...i", a, b))


def reference_quats(t, n):
    """[w, x, y, z] of the rotation with columns (T, N x T, N), by SciPy (scalar last), w >= 0."""
    q = np.roll(Rotation.from_matrix(np.stack([t, np.cross(n, t), n], axis=-1)).as_quat(), 1, axis=-1)
    return np.where(q[:, :1] < 0, -q, q)


def quantization_bounds():
    """Worst angle (rad) of T and N from the frame of the encoded q to the frame after each
    format, as docs/qtangent.md derives them."""
    e3 = 1 / (1023 * math.sqrt(2))  # smallest three: half a step of a stored component
    r = math.sqrt(0.75) + math.sqrt(3) * e3
    return {
        "int16": 2 * math.asin(2 * 0.5 / 32767),
        "rgba8": 2 * math.asin(2 / 255),
        # plus the bias applied again on the way back (w may land below it)
        "smallest3_1010102": BIAS_ANGLE + 2 * math.sqrt(3) * e3 / math.sqrt(1 - r * r),
    }


def bounds():
    """... and from the input frame: the encoding's bias on top."""
    return {k: BIAS_ANGLE + v for k, v in quantization_bounds().items()}


def octahedral_bound(bits):
    return math.asin(3 * math.sqrt(2) / (2**bits - 1))


def test_encode_matches_scipy_with_w_carrying_the_handedness(rng):
    t, n, s = frames(rng, 100000)
    tilt = rng.uniform(-3, 3, size=(len(t), 1))
    q = rotkit.qtangent_encode(4 * (t + tilt * n), 0.1 * n, s)  # not unit, not perpendicular
    ref = reference_quats(t, n)
    assert q.shape == (len(t), 4) and q.dtype == np.float64
    assert np.allclose(np.linalg.norm(q, axis=-1), 1, atol=1e-15)
    assert np.array_equal(np.sign(q[:, 0]), s)
    assert np.all(np.abs(q[:, 0]) >= BIAS)
    far = ref[:, 0] > 2 * BIAS  # not moved by the bias
    assert np.abs(q[far] * s[far, None] - ref[far]).max() < 1e-14
    # the few within the bias of a half turn: moved by at most asin(bias) on the unit sphere
    assert np.linalg.norm(q[~far] * s[~far, None] - ref[~far], axis=-1).max(initial=0) <= 2 * BIAS


def test_encode_matches_a_mathutils_loop(rng):
    t, n, s = frames(rng, 500)
    q = rotkit.qtangent_encode(t, n, s)
    for i in range(len(t)):
        T, N = mathutils.Vector(t[i]), mathutils.Vector(n[i])
        B = N.cross(T)  # the stored rotation's middle column, whatever the sign
        m = mathutils.Quaternion(mathutils.Matrix((T, B, N)).transposed().to_quaternion())
        ref = np.array(m) * (1 if m.w >= 0 else -1) * s[i]
        tol = 1e-6 if abs(m.w) > 2 * BIAS else 3 * BIAS  # mathutils computes in float32; the bias
        assert np.abs(q[i] - ref).max() < tol


def test_decode_round_trips_frames_and_bitangents(rng):
    t, n, s = frames(rng, 100000)
    tt, nn, ss = rotkit.qtangent_decode(rotkit.qtangent_encode(t, n, s))
    assert np.array_equal(ss, s)
    assert max(angle(tt, t).max(), angle(nn, n).max()) <= BIAS_ANGLE
    b = s[:, None] * np.cross(n, t)
    assert np.abs(ss[:, None] * np.cross(nn, tt) - b).max() < 2 * BIAS_ANGLE
    assert np.abs(np.einsum("ij,ij->i", tt, nn)).max() < 1e-15


def test_half_turns_get_exactly_the_bias(rng):
    axes = rng.normal(size=(1000, 3))
    R = Rotation.from_rotvec(np.pi * axes / np.linalg.norm(axes, axis=-1, keepdims=True)).as_matrix()
    for sign in (1.0, -1.0):
        q = rotkit.qtangent_encode(R[:, :, 0], R[:, :, 2], sign)
        assert np.all(np.abs(q[:, 0]) == BIAS) and np.all(np.sign(q[:, 0]) == sign)
        tt, nn, ss = rotkit.qtangent_decode(q)
        assert np.all(ss == sign)
        assert angle(tt, R[:, :, 0]).max() <= BIAS_ANGLE + 1e-15
        assert angle(nn, R[:, :, 2]).max() <= BIAS_ANGLE + 1e-15


def test_degenerate_frames_fall_back_never_nan_and_are_reported():
    n = np.array([0.3, -0.4, 0.866])
    t = np.array([[0, 0, 0], 2 * n, -n, [1, 0, 0], [0, 0, 5], [0, 0, 0], [1, 0, 0]], dtype=float)
    nrm = np.array([n, n, n, [0, 0, 0], [0, 0, 0], [0, 0, 0], n])
    q, bad = rotkit.qtangent_encode(t, nrm, -1.0, return_degenerate=True)
    assert bad.dtype == np.uint8
    T, N = rotkit.QTANGENT_FALLBACK_TANGENT, rotkit.QTANGENT_FALLBACK_NORMAL
    assert bad.tolist() == [T, T, T, N, N | T, N | T, 0]
    assert np.all(np.isfinite(q)) and np.all(q[:, 0] <= -BIAS)
    tt, nn, ss = rotkit.qtangent_decode(q)
    assert np.all(ss == -1)
    unit_n = n / np.linalg.norm(n)
    assert angle(nn[[0, 1, 2, 6]], unit_n).max() < 1e-4
    assert angle(nn[3:6], [0, 0, 1]).max() < 1e-4  # a zero normal becomes +Z
    assert angle(tt[3], [1, 0, 0]) < 1e-4  # ... keeping a usable tangent
    assert np.abs(np.einsum("ij,ij->i", tt, nn)).max() < 1e-15
    # the mask is the same for the octahedral encoding
    _, bad8 = rotkit.octahedral_encode(t, nrm, 1.0, bits=8, return_degenerate=True)
    assert np.array_equal(bad8, bad)


def _numpy_int16(q):
    return np.round(np.clip(q, -1, 1) * 32767).astype(np.int16)


def _numpy_rgba8(q, levels=255):
    return np.floor(levels * (np.clip(q, -1, 1) * 0.5 + 0.5) + 0.5)


def _numpy_smallest3(q, levels=1023):
    """(index, three unorm codes) of smallest three, written out independently."""
    big = np.argmax(np.abs(q), axis=-1)
    flip = np.where(np.take_along_axis(q, big[:, None], 1)[:, 0] < 0, -1.0, 1.0)
    rest = np.array([[j for j in range(4) if j != i] for i in range(4)])[big]
    three = np.take_along_axis(q, rest, 1) * flip[:, None] * math.sqrt(2)
    return big, np.floor(levels * (np.clip(three, -1, 1) * 0.5 + 0.5) + 0.5).astype(np.int64), rest


def _numpy_from_smallest3(big, codes, rest, levels=1023):
    three = (2 * codes / levels - 1) / math.sqrt(2)
    q = np.zeros((len(big), 4))
    np.put_along_axis(q, rest, three, 1)
    np.put_along_axis(q, big[:, None], np.sqrt(np.maximum(0, 1 - (three**2).sum(-1)))[:, None], 1)
    return q


def _errors(t, n, q):
    tt, nn, _ = rotkit.qtangent_decode(q)
    return angle(tt, t).max(), angle(nn, n).max()


def test_codes_match_numpy_layouts(rng):
    t, n, s = frames(rng, 100000)
    q = rotkit.qtangent_encode(t, n, s)
    c16 = rotkit.qtangent_quantize(q, "int16")
    assert c16.dtype == np.int16 and np.array_equal(c16, _numpy_int16(q))
    c8 = rotkit.qtangent_quantize(q, "rgba8")
    assert c8.dtype == np.uint8 and np.array_equal(c8, _numpy_rgba8(q))
    c3 = rotkit.qtangent_quantize(q, "smallest3_1010102")
    big, codes, _ = _numpy_smallest3(q)
    big, codes = big.astype(np.uint64), codes.astype(np.uint64)
    packed = (big << 30) | codes[:, 0] | (codes[:, 1] << 10) | (codes[:, 2] << 20)
    assert c3.dtype == np.uint32 and c3.shape == (len(q),) and np.array_equal(c3, packed)


@pytest.mark.parametrize("fmt", ["int16", "rgba8", "smallest3_1010102"])
def test_quantization_error_within_its_bound_and_handedness(rng, fmt):
    t, n, s = frames(rng, 300000)
    q = rotkit.qtangent_encode(t, n, s)
    codes = rotkit.qtangent_quantize(q, fmt)
    signs = s if fmt == "smallest3_1010102" else None
    back = rotkit.qtangent_dequantize(codes, fmt, signs)
    assert np.array_equal(np.sign(back[:, 0]), s)  # handedness survives (given for smallest three)
    assert np.all(np.abs(back[:, 0]) > 0)
    # from the encoded frame: the quantization alone, against a bound it comes close to
    tq, nq, _ = rotkit.qtangent_decode(q)
    worst = max(_errors(tq, nq, back))
    assert 0.5 * quantization_bounds()[fmt] < worst <= quantization_bounds()[fmt], worst
    # from the input frame: the bias on top
    assert max(_errors(t, n, back)) <= bounds()[fmt]


def test_smallest3_cannot_carry_handedness(rng):
    t, n, s = frames(rng, 1000)
    q = rotkit.qtangent_encode(t, n, s)
    assert np.array_equal(
        rotkit.qtangent_quantize(q, "smallest3_1010102"), rotkit.qtangent_quantize(-q, "smallest3_1010102")
    )
    back = rotkit.qtangent_dequantize(rotkit.qtangent_quantize(q, "smallest3_1010102"), "smallest3_1010102", -1)
    assert np.all(back[:, 0] <= -BIAS)


def test_coarser_quantizers_break_the_bounds(rng):
    # The measurement resolves the bounds: one bit fewer (numpy quantizers with
    # the same layout) exceeds each bound, so a quantizer that rounded badly would fail.
    t, n, s = frames(rng, 300000)
    q = rotkit.qtangent_encode(t, n, s)
    tq, nq, _ = rotkit.qtangent_decode(q)
    b = quantization_bounds()
    q15 = np.round(q * 16383) / 16383
    assert max(_errors(tq, nq, q15)) > b["int16"]
    q7 = 2 * _numpy_rgba8(q, levels=127) / 127 - 1
    assert max(_errors(tq, nq, q7)) > b["rgba8"]
    big, codes, rest = _numpy_smallest3(q, levels=511)
    q9 = _numpy_from_smallest3(big, codes, rest, levels=511)
    assert max(_errors(tq, nq, q9)) > b["smallest3_1010102"]
    # and the 10-bit numpy version of the same code is within it
    big, codes, rest = _numpy_smallest3(q)
    assert max(_errors(tq, nq, _numpy_from_smallest3(big, codes, rest))) <= b["smallest3_1010102"]


@pytest.mark.parametrize("bits", [8, 12, 15])
def test_octahedral_within_its_bound_with_the_sign_bit(rng, bits):
    t, n, s = frames(rng, 300000)
    codes = rotkit.octahedral_encode(t, n, s, bits=bits)
    assert codes.dtype == np.uint16 and codes.shape == (len(t), 4)
    assert np.array_equal(codes[:, 3] >> 15, (s < 0).astype(np.uint16))
    assert (codes[:, :3].max() < 2**bits) and ((codes[:, 3] & 0x7FFF).max() < 2**bits)
    tt, nn, ss = rotkit.octahedral_decode(codes, bits=bits)
    assert np.array_equal(ss, s)
    worst = max(angle(tt, t).max(), angle(nn, n).max())
    assert 0.3 * octahedral_bound(bits) < worst <= octahedral_bound(bits)
    if bits > 8:  # one bit fewer breaks this bound
        tt, nn, _ = rotkit.octahedral_decode(rotkit.octahedral_encode(t, n, s, bits=bits - 1), bits=bits - 1)
        assert max(angle(tt, t).max(), angle(nn, n).max()) > octahedral_bound(bits)


def test_octahedral_codes_match_a_numpy_octahedral_map(rng):
    t, n, s = frames(rng, 10000)

    def oct_numpy(v):
        p = v / np.abs(v).sum(-1, keepdims=True)
        sx, sy = np.where(p[:, 0] < 0, -1.0, 1.0), np.where(p[:, 1] < 0, -1.0, 1.0)
        u = np.where(p[:, 2] < 0, (1 - np.abs(p[:, 1])) * sx, p[:, 0])
        w = np.where(p[:, 2] < 0, (1 - np.abs(p[:, 0])) * sy, p[:, 1])
        return np.floor(4095 * (np.stack([u, w], -1) * 0.5 + 0.5) + 0.5)

    codes = rotkit.octahedral_encode(t, n, s, bits=12)
    assert np.array_equal(codes[:, :2], oct_numpy(n))
    assert np.array_equal(codes[:, 2:] & 0x7FFF, oct_numpy(t))


def test_shapes_broadcast_and_single_values():
    q = rotkit.qtangent_encode([1.0, 0, 0], [0, 0, 1.0], 1.0)
    assert q.shape == (4,) and np.allclose(q, [1, 0, 0, 0])
    t, n, s = rotkit.qtangent_decode(q)
    assert t.shape == (3,) and n.shape == (3,) and isinstance(s, np.float64) and s == 1
    code = rotkit.qtangent_quantize(q, "smallest3_1010102")
    assert isinstance(code, np.uint32)
    assert rotkit.qtangent_dequantize(code, "smallest3_1010102", 1).shape == (4,)
    # signs broadcast over a (2, 3) batch of frames
    tb = np.broadcast_to([1.0, 0, 0], (2, 3, 3))
    qb = rotkit.qtangent_encode(tb, [0, 0, 1.0], [1.0, -1.0, 1.0])
    assert qb.shape == (2, 3, 4) and np.array_equal(np.sign(qb[..., 0]), [[1, -1, 1]] * 2)
    assert rotkit.qtangent_quantize(qb, "int16").shape == (2, 3, 4)
    assert rotkit.qtangent_quantize(qb, "smallest3_1010102").shape == (2, 3)
    assert rotkit.octahedral_encode(tb, [0, 0, 1.0], 1.0).shape == (2, 3, 4)
    assert rotkit.qtangent_encode(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)).shape == (0, 4)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: rotkit.qtangent_encode([1, 0], [0, 0, 1], 1), r"qtangent_encode: argument 'tangents' must have shape"),
        (lambda: rotkit.qtangent_encode([1, 0, 0], [0, np.nan, 1], 1), r"argument 'normals' contains NaN"),
        (
            lambda: rotkit.qtangent_encode([[1, 0, 0]] * 3, [0, 0, 1], [1, 0.5, -1]),
            r"qtangent_encode: argument 'signs' is not \+1 or -1 .* at index \(1,\)",
        ),
        (lambda: rotkit.qtangent_decode([0, 0, 0, 0]), r"qtangent_decode: argument 'q' is a zero quaternion"),
        (lambda: rotkit.qtangent_quantize([1, 0, 0, 0], "int8"), r"argument 'format' must be one of 'int16'"),
        (lambda: rotkit.qtangent_quantize([0, 0, 0, 0], "rgba8"), r"argument 'q' is a zero quaternion"),
        (lambda: rotkit.qtangent_dequantize([1.0, 0, 0, 0], "int16"), r"argument 'codes' must be an integer array"),
        (lambda: rotkit.qtangent_dequantize([0, 0, 0, 0], "int16"), r"argument 'codes' is all zero"),
        (lambda: rotkit.qtangent_dequantize([256, 0, 0, 0], "rgba8"), r"argument 'codes' has a code outside 0..255"),
        (lambda: rotkit.qtangent_dequantize([40000, 0, 0, 0], "int16"), r"code outside -32768..32767"),
        (lambda: rotkit.qtangent_dequantize(7, "smallest3_1010102"), r"argument 'signs' is required"),
        (lambda: rotkit.qtangent_dequantize(-1, "smallest3_1010102", 1), r"'codes' has a code outside 0..2\*\*32"),
        (lambda: rotkit.qtangent_dequantize(7, "smallest3_1010102", 2), r"argument 'signs' is not \+1 or -1"),
        (lambda: rotkit.qtangent_dequantize([1, 0, 0, 0], "int16", 1), r"argument 'signs' is only for"),
        (lambda: rotkit.octahedral_encode([1, 0, 0], [0, 0, 1], 1, bits=16), r"argument 'bits' must be in 2..15"),
        (lambda: rotkit.octahedral_encode([1, 0, 0], [0, 0, 1], -2), r"argument 'signs' is not \+1 or -1"),
        (lambda: rotkit.octahedral_decode([256, 0, 0, 0], bits=8), r"argument 'codes' has a code outside"),
        (lambda: rotkit.octahedral_decode([0, 0, 0, 0x4000], bits=8), r"argument 'codes' has a code outside"),
    ],
)
def test_bad_input_names_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_batch_job_and_broadcast_paths_agree_bit_for_bit(rng):
    # Same batch shape everywhere: the two-lane job; a (1,)-shaped sign broadcast: one frame at a time.
    t, n = rng.normal(size=(20001, 3)), rng.normal(size=(20001, 3))
    t[::7] = 0  # fallbacks mixed in
    R = Rotation.from_rotvec(np.pi * n[::11] / np.linalg.norm(n[::11], axis=-1, keepdims=True)).as_matrix()
    t[::11], n[::11] = R[:, :, 0], R[:, :, 2]  # half turns: the bias
    for sign in (1.0, -1.0):
        fast, bad_fast = rotkit.qtangent_encode(t, n, np.full(len(t), sign), return_degenerate=True)
        slow, bad_slow = rotkit.qtangent_encode(t, n, [sign], return_degenerate=True)
        assert np.array_equal(fast, slow) and np.array_equal(bad_fast, bad_slow)
        assert np.array_equal(rotkit.qtangent_encode(t, n, np.full(len(t), sign)), fast)
