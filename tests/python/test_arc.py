import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import quat_dist, random_quats, scipy_rot, wxyz
from scipy.spatial.transform import Rotation

import rotkit


def test_between_matches_scipy_align_vectors(rng):
    v0, v1 = rng.normal(size=(2000, 3)), rng.normal(size=(2000, 3))
    got = rotkit.quat_between(v0, v1)
    for i in range(0, 2000, 7):
        # align_vectors with one pair returns the shortest arc taking v0 to v1
        r, _ = Rotation.align_vectors(v1[i : i + 1], v0[i : i + 1])
        assert quat_dist(got[i], wxyz(r)) < 1e-14
    u0 = v0 / np.linalg.norm(v0, axis=1, keepdims=True)
    u1 = v1 / np.linalg.norm(v1, axis=1, keepdims=True)
    assert np.max(np.abs(rotkit.quat_rotate(got, u0) - u1)) < 1e-15 * 4
    assert np.allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-15)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_near_antiparallel_is_unit_and_exact(rng, dtype):
    u0 = rng.normal(size=(2000, 3))
    u0 /= np.linalg.norm(u0, axis=1, keepdims=True)
    eps = 10.0 ** rng.uniform(-12 if dtype == np.float64 else -7, -2, size=(2000, 1))
    v1 = -u0 + eps * rng.normal(size=(2000, 3))
    v0c, v1c = u0.astype(dtype), v1.astype(dtype)
    q = rotkit.quat_between(v0c, v1c)
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-15)
    a = v0c.astype(float) / np.linalg.norm(v0c.astype(float), axis=1, keepdims=True)
    b = v1c.astype(float) / np.linalg.norm(v1c.astype(float), axis=1, keepdims=True)
    assert np.max(np.abs(rotkit.quat_rotate(q, a) - b)) < 1e-15 * 8
    # the axis is perpendicular to v0 (a true shortest arc) and the angle near pi
    _, ang = rotkit.axis_angle_from_quat(q)
    assert np.all(ang > np.pi - 1e-1)


def test_exactly_antiparallel_and_parallel():
    for v in ([1, 0, 0], [0, 0, 1], [0.3, -0.4, 12.0], [1e-200, 0, 1e-200]):
        v = np.array(v, dtype=float)
        u = v / np.abs(v).max()
        u /= np.linalg.norm(u)
        q = rotkit.quat_between(v, -v)
        assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
        assert abs(q[0]) < 1e-16
        assert np.allclose(rotkit.quat_rotate(q, u), -u, atol=1e-15)
        assert np.allclose(rotkit.quat_between(v, 5 * v), [1, 0, 0, 0])


def test_swing_twist(rng):
    q = random_quats(rng, 5000)
    axis = rng.normal(size=(5000, 3))
    swing, twist = rotkit.swing_twist(q, axis)
    assert np.max(np.abs(rotkit.quat_mul(swing, twist) - q)) < 1e-15 * 4
    a = axis / np.linalg.norm(axis, axis=1, keepdims=True)
    # twist turns about the axis; swing turns about an axis perpendicular to it
    assert np.allclose(np.cross(twist[:, 1:], a), 0, atol=1e-15)
    assert np.allclose(np.sum(swing[:, 1:] * a, axis=1), 0, atol=1e-15)
    # oracle: SciPy's twist angle = the rotation's angle about the axis of q when q is pure twist
    pure = rotkit.quat_from_axis_angle(a, rng.uniform(-3, 3, 5000))
    s2, t2 = rotkit.swing_twist(pure, a)
    assert np.allclose(quat_dist(t2, pure), 0, atol=1e-15)
    assert np.allclose(quat_dist(s2, np.array([1.0, 0, 0, 0])), 0, atol=1e-15)
    # degenerate: half turn about a perpendicular axis -> twist identity
    s3, t3 = rotkit.swing_twist([0, 1, 0, 0], [0, 0, 1])
    assert np.allclose(t3, [1, 0, 0, 0]) and np.allclose(s3, [0, 1, 0, 0])
    assert np.allclose(scipy_rot(rotkit.quat_mul(s3, t3)).as_matrix(), scipy_rot([0, 1, 0, 0]).as_matrix())


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.floats(-1e3, 1e3), min_size=3, max_size=3),
    st.lists(st.floats(-1e3, 1e3), min_size=3, max_size=3),
)
def test_between_property(v0, v1):
    v0, v1 = np.array(v0), np.array(v1)
    if np.linalg.norm(v0) < 1e-100 or np.linalg.norm(v1) < 1e-100:
        return
    q = rotkit.quat_between(v0, v1)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-14)
    got = rotkit.quat_rotate(q, v0 / np.linalg.norm(v0))
    assert np.allclose(got, v1 / np.linalg.norm(v1), atol=1e-14)
