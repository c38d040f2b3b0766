"""rotkit.hermite_angles: cubic Hermite channels (SciPy's CubicHermiteSpline per segment) read as rotations
(SciPy's Rotation) and compared with an original motion."""

import numpy as np
import pytest
from oracles import scipy_rot, wxyz
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation

import rotkit

MODES = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "QUATERNION", "AXIS_ANGLE"]


def oracle_channels(kt, kv, kl, kr, times):
    """(k, T): per segment SciPy's cubic Hermite through the keys (values as float32) with slopes kr leaving
    and kl arriving; constant outside the keys."""
    kv = kv.astype(np.float32).astype(np.float64)
    out = np.empty((len(kv), len(times)))
    t = np.clip(times, kt[0], kt[-1])
    seg = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2)
    for c in range(len(kv)):
        for i in np.unique(seg):
            m = seg == i
            spline = CubicHermiteSpline(kt[i:i + 2], kv[c, i:i + 2], [kr[c, i], kl[c, i + 1]])
            out[c, m] = spline(t[m])
    return out


def oracle_rotations(ch, mode):
    if mode == "QUATERNION":
        return scipy_rot(ch.T)  # SciPy normalizes
    if mode == "AXIS_ANGLE":
        axis = ch[1:].T / np.linalg.norm(ch[1:].T, axis=1)[:, None]
        return Rotation.from_rotvec(axis * ch[0][:, None])
    # Lower case: extrinsic, Blender's 'XYZ' is X first; SciPy takes the angles in the sequence's order,
    # the channels are [x, y, z] whatever the order.
    return Rotation.from_euler(mode.lower(), ch[["XYZ".index(a) for a in mode]].T)


@pytest.mark.parametrize("mode", MODES)
def test_hermite_angles_match_scipy(mode):
    rng = np.random.default_rng(MODES.index(mode))
    k = 3 if mode not in ("QUATERNION", "AXIS_ANGLE") else 4
    kt = np.cumsum(rng.uniform(0.2, 3.0, 9))
    kv = rng.uniform(-2.0, 2.0, (k, len(kt)))
    if mode == "QUATERNION":
        kv[0] += 3.0  # far from zero
    kl, kr = rng.normal(0, 1.5, (2, k, len(kt)))
    kr[:, ::3] = kl[:, ::3]
    times = np.r_[np.linspace(kt[0] - 1, kt[-1] + 1, 400), rng.uniform(kt[0], kt[-1], 50)]  # ascending, then not
    delta = wxyz(Rotation.from_rotvec([0.3, -0.2, 0.5]))
    original = wxyz(Rotation.random(len(times), random_state=1))
    got = rotkit.hermite_angles(kt, kv, kl, kr, times, mode, delta, original)
    r = scipy_rot(delta) * oracle_rotations(oracle_channels(kt, kv, kl, kr, times), mode)
    want = (r.inv() * scipy_rot(original)).magnitude()
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    # On the original itself (the same rotations): zero.
    same = wxyz(r) * np.where(rng.uniform(size=len(times)) < 0.5, -1.0, 1.0)[:, None]
    np.testing.assert_allclose(rotkit.hermite_angles(kt, kv, kl, kr, times, mode, delta, same), 0.0, atol=1e-7)


def test_one_key_holds_its_value():
    kv = np.array([[0.5], [0.25], [-1.0]])
    times = np.array([-3.0, 0.0, 7.5])
    got = rotkit.hermite_angles([2.0], kv, kv * 0, kv * 0, times, "ZXY", [1, 0, 0, 0], np.tile([1.0, 0, 0, 0], (3, 1)))
    np.testing.assert_allclose(got, Rotation.from_euler("zxy", kv[[2, 0, 1], 0]).magnitude(), atol=1e-12)


def test_bad_input_is_named():
    kt, kv = np.array([0.0, 1.0]), np.ones((3, 2))
    q = np.tile([1.0, 0, 0, 0], (2, 1))
    with pytest.raises(ValueError, match="'mode'"):
        rotkit.hermite_angles(kt, kv, kv, kv, [0.0, 1.0], "XYZW", [1, 0, 0, 0], q)
    with pytest.raises(ValueError, match="QUATERNION has 4 channels"):
        rotkit.hermite_angles(kt, kv, kv, kv, [0.0, 1.0], "QUATERNION", [1, 0, 0, 0], q)
    with pytest.raises(ValueError, match="ascending"):
        rotkit.hermite_angles(kt[::-1], kv, kv, kv, [0.0, 1.0], "XYZ", [1, 0, 0, 0], q)
    with pytest.raises(ValueError, match="'original'"):
        rotkit.hermite_angles(kt, kv, kv, kv, [0.0, 1.0, 2.0], "XYZ", [1, 0, 0, 0], q)
    with pytest.raises(ValueError, match="NaN"):
        rotkit.hermite_angles(kt, kv * np.nan, kv, kv, [0.0, 1.0], "XYZ", [1, 0, 0, 0], q)
    zero = np.array([[1.0, -1.0], [0, 0], [0, 0], [0, 0]])
    with pytest.raises(ValueError, match="zero at sample 1"):
        rotkit.hermite_angles(kt, zero, zero * 0, zero * 0, [0.0, 0.5], "QUATERNION", [1, 0, 0, 0], q)
