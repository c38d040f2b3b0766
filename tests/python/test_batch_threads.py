"""Long inputs, which the bindings split between two threads (2^12 elements and up):
results against independent implementations, and errors that still name the
first bad element."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit

N = 50_000  # above the two-thread threshold


def _quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _same_rotation(a, b):
    """Max distance between unit quaternions as rotations (q ~ -q)."""
    return float(np.max(np.minimum(np.linalg.norm(a - b, axis=1), np.linalg.norm(a + b, axis=1))))


def test_long_quat_mul_matches_scipy():
    rng = np.random.default_rng(1)
    a, b = _quats(rng, N), _quats(rng, N)
    got = rotkit.quat_mul(a, b)
    want = (Rotation.from_quat(a[:, [1, 2, 3, 0]]) * Rotation.from_quat(b[:, [1, 2, 3, 0]])).as_quat()[:, [3, 0, 1, 2]]
    assert _same_rotation(got, want) < 1e-14


@pytest.mark.parametrize("bad", [(7000, 31000), (31000,), (N - 1,)])
def test_long_input_names_the_first_nan(bad):
    q = _quats(np.random.default_rng(2), N)
    for i in bad:
        q[i, 2] = np.nan
    with pytest.raises(ValueError, match=rf"argument 'q' contains NaN at index \({bad[0]},\), component 2"):
        rotkit.quat_conj(q)


def test_long_input_names_the_first_failing_element():
    rng = np.random.default_rng(3)
    axis = rng.normal(size=(N, 3))
    axis[40000] = 0.0  # a zero axis, in the second thread's half
    with pytest.raises(ValueError, match=r"\(40000,\)"):
        rotkit.quat_from_axis_angle(axis, np.ones(N))
    axis[9000] = 0.0  # now also in the first half: that one is named
    with pytest.raises(ValueError, match=r"\(9000,\)"):
        rotkit.quat_from_axis_angle(axis, np.ones(N))


def test_long_dq_blend_matches_numpy_dlb():
    rng = np.random.default_rng(4)
    k = 3
    real = _quats(rng, N * k).reshape(N, k, 4) * rng.choice([-1.0, 1.0], size=(N, k, 1))  # mixed hemispheres
    dual = rng.normal(size=(N, k, 4))
    dual -= real * np.sum(real * dual, axis=-1, keepdims=True)  # rigid: real . dual = 0
    dqs = np.concatenate([real, dual], axis=-1)
    weights = rng.dirichlet(np.ones(k), size=N)
    got = rotkit.dq_blend(dqs, weights)
    # Kavan's DLB in numpy: signs against the largest weight's, weighted sum, full normalization.
    pivot = real[np.arange(N), np.argmax(weights, axis=1)]
    sign = np.where(np.sum(real * pivot[:, None], axis=-1) < 0, -1.0, 1.0)
    b = np.sum((sign * weights)[..., None] * dqs, axis=1)
    n = np.linalg.norm(b[:, :4], axis=1, keepdims=True)
    r, d = b[:, :4] / n, b[:, 4:] / n
    want = np.concatenate([r, d - np.sum(r * d, axis=1, keepdims=True) * r], axis=1)
    assert np.max(np.abs(got - want)) < 1e-13


@pytest.mark.parametrize("order", ["XYZ", "ZXY"])
def test_long_euler_sequence_reproduces_and_stays_continuous(order):
    # A smooth path through many turns and past gimbal lock, N samples.
    t = np.linspace(0.0, 1.0, N)
    rot = Rotation.from_rotvec(np.stack([40 * t, 7 * np.sin(9 * t), 25 * t ** 2], axis=1))
    q = rot.as_quat()[:, [3, 0, 1, 2]]
    e = rotkit.euler_sequence_from_quat(q, order)
    # Blender's order names the axes in the order they apply: extrinsic in scipy's terms,
    # with the angles in that order (rotkit stores them as x, y, z).
    angles = e[:, ["xyz".index(c) for c in order.lower()]]
    back = Rotation.from_euler(order.lower(), angles).as_quat()[:, [3, 0, 1, 2]]
    assert _same_rotation(back, q) < 1e-12
    assert np.max(np.abs(np.diff(e, axis=0))) < 0.5  # no 2 pi jumps, no branch flips


def test_long_fcurves_sample_matches_numpy_interp():
    rng = np.random.default_rng(5)
    curves, keys = 3, 500
    # Keys on half frames, samples on eighths between them: never within Blender's
    # 1e-4 "on the key" distance, where it takes the key's value outright.
    frames_k = np.cumsum(rng.integers(1, 4, size=(curves, keys)), axis=1) + 0.5
    values_k = rng.normal(size=(curves, keys)).astype(np.float32).astype(np.float64)
    co = np.stack([frames_k, values_k], axis=-1).reshape(-1, 2)
    lo, hi = frames_k[:, 0].max(), frames_k[:, -1].min()
    frames = lo + 0.125 + 0.25 * np.arange(N) * (hi - lo - 0.25) / (0.25 * N)
    frames = np.floor(frames * 4) / 4 + 0.125
    got = rotkit.fcurves_sample(co, co, co, np.ones(curves * keys, dtype=np.int32),
                                np.full(curves, keys), np.zeros(curves, dtype=np.int32), frames)
    for c in range(curves):
        np.testing.assert_allclose(got[c], np.interp(frames, frames_k[c], values_k[c]), rtol=0, atol=1e-12)
