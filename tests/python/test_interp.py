import bpy  # noqa: F401  (mathutils comes with the bpy module)
import mathutils
import numpy as np
import pytest
from oracles import quat_dist, random_quats, scipy_rot, wxyz
from scipy.spatial.transform import Rotation, Slerp

import rotkit


def _scipy_slerp(a, b, t):
    out = []
    for qa, qb, tt in zip(a, b, t, strict=False):
        s = Slerp([0.0, 1.0], Rotation.concatenate([scipy_rot(qa), scipy_rot(qb)]))
        out.append(wxyz(s([tt]))[0])
    return np.array(out)


def test_slerp_matches_scipy_and_mathutils(rng):
    a, b = random_quats(rng, 3000), random_quats(rng, 3000)
    t = rng.uniform(0, 1, 3000)
    got = rotkit.quat_slerp(a, b, t)
    assert np.max(quat_dist(got, _scipy_slerp(a, b, t))) < 1e-14
    ref = np.array(
        [list(mathutils.Quaternion(x).slerp(mathutils.Quaternion(y), z)) for x, y, z in zip(a, b, t, strict=False)]
    )
    assert np.max(quat_dist(got, ref)) < 1e-6  # float32 oracle


def test_slerp_endpoints_are_exact_and_short_path(rng):
    a, b = random_quats(rng, 1000), random_quats(rng, 1000)
    # unit inputs (to rounding) come back bit for bit
    assert np.array_equal(rotkit.quat_slerp(a, b, 0.0), a)
    sign = np.where(np.sum(a * b, axis=1) < 0, -1.0, 1.0)[:, None]
    assert np.array_equal(rotkit.quat_slerp(a, b, 1.0), sign * b)
    # short path: the angle to a grows linearly up to at most pi/2 half-angle
    mid = rotkit.quat_slerp(a, b, 0.5)
    assert np.allclose(rotkit.quat_angle(a, mid), 0.5 * rotkit.quat_angle(a, b), atol=1e-13)
    # invariance under b -> -b
    assert np.allclose(rotkit.quat_slerp(a, -b, 0.3), rotkit.quat_slerp(a, b, 0.3), atol=1e-15)


def test_slerp_antipodal_at_one_ulp():
    a = rotkit.quat_from_axis_angle([0.3, -0.2, 0.9], 1.1)
    # b = -a nudged by one ulp in one component: dot = -1 +- 1 ulp
    for nudge in (np.nextafter(-a[0], 0.0), np.nextafter(-a[0], -2.0)):
        b = -a.copy()
        b[0] = nudge
        for t in (0.0, 0.25, 0.5, 1.0):
            q = rotkit.quat_slerp(a, b, t)
            assert np.all(np.isfinite(q))
            assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
            assert rotkit.quat_angle(q, a) < 1e-15 * 10  # same rotation throughout
        assert np.all(np.isfinite(rotkit.quat_nlerp(a, b, 0.5)))


def test_slerp_tiny_angles_float32_and_float64():
    a = np.array([1.0, 0, 0, 0])
    for angle in (1e-5, 1e-9, 1e-14):
        b = rotkit.quat_from_axis_angle([0, 0, 1], angle)
        q = rotkit.quat_slerp(a, b, 0.25)
        assert rotkit.quat_angle(a, q) == pytest.approx(0.25 * angle, rel=1e-8, abs=0)
    a32 = np.array([1, 0, 0, 0], dtype=np.float32)
    b32 = np.array([1, 1e-6, 0, 0], dtype=np.float32)
    q = rotkit.quat_slerp(a32, b32, 0.5)
    assert q.dtype == np.float64
    ref = 0.5 * rotkit.quat_angle(a32.astype(float), b32.astype(float))
    assert rotkit.quat_angle(a32.astype(float), q) == pytest.approx(ref, rel=1e-9, abs=0)


def test_slerp_non_unit_inputs_are_normalized(rng):
    a, b = random_quats(rng, 100), random_quats(rng, 100)
    got = rotkit.quat_slerp(3.0 * a, 0.01 * b, 0.4)
    assert np.allclose(got, rotkit.quat_slerp(a, b, 0.4), atol=1e-15)


def test_nlerp_short_path_and_unit(rng):
    a, b = random_quats(rng, 1000), random_quats(rng, 1000)
    t = rng.uniform(0, 1, 1000)
    got = rotkit.quat_nlerp(a, b, t)
    bb = np.where(np.sum(a * b, axis=1, keepdims=True) < 0, -b, b)
    ref = (1 - t)[:, None] * a + t[:, None] * bb
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    assert np.max(np.abs(got - ref)) < 1e-15 * 4


def test_continuity_flips_signs(rng):
    q = random_quats(rng, 50)
    q[0, 0] = abs(q[0, 0])
    smooth = rotkit.quat_slerp(q[0], q[1], np.linspace(0, 1, 40))
    noisy = smooth * rng.choice([-1.0, 1.0], size=(40, 1))
    noisy[0] = smooth[0]
    fixed = rotkit.quat_continuity(noisy)
    assert np.allclose(fixed, smooth)
    assert np.all(np.sum(fixed[1:] * fixed[:-1], axis=1) >= 0)
    # batches of sequences along axis -2
    batch = np.stack([noisy, -noisy])
    out = rotkit.quat_continuity(batch)
    assert out.shape == (2, 40, 4) and np.allclose(out[1], -smooth)
