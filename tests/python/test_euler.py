"""Euler orders against Blender's own mathutils (float32 inside, so tolerances are float32's)."""

import bpy  # noqa: F401  (mathutils comes with the bpy module)
import mathutils
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import quat_dist, random_quats

import rotkit

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def _axis(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    return {
        "X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


@pytest.mark.parametrize("order", ORDERS)
def test_order_means_first_letter_applied_first(order):
    e = np.array([0.3, -0.7, 1.1])
    ang = dict(zip("XYZ", e, strict=False))
    R = _axis(order[2], ang[order[2]]) @ _axis(order[1], ang[order[1]]) @ _axis(order[0], ang[order[0]])
    got = rotkit.matrix_from_quat(rotkit.quat_from_euler(e, order))
    assert np.allclose(got, R, atol=1e-15)
    assert np.allclose(np.array(mathutils.Euler(e, order).to_matrix()), R, atol=1e-6)


@pytest.mark.parametrize("order", ORDERS)
def test_quat_from_euler_matches_mathutils(rng, order):
    e = rng.uniform(-7, 7, size=(3000, 3))
    got = rotkit.quat_from_euler(e, order)
    ref = np.array([list(mathutils.Euler(x, order).to_quaternion()) for x in e])
    assert np.max(quat_dist(got, ref)) < 3e-7  # mathutils computes in float32


@pytest.mark.parametrize("order", ORDERS)
def test_euler_from_quat_matches_mathutils(rng, order):
    q = random_quats(rng, 3000)
    got = rotkit.euler_from_quat(q, order)
    ref = np.array([list(mathutils.Quaternion(x).to_euler(order)) for x in q])
    # Compare where the solution is well-conditioned (cos of the middle angle
    # not tiny: there float32 mathutils itself is off), and everywhere by rotation.
    mid = {"XYZ": 1, "XZY": 2, "YXZ": 0, "YZX": 2, "ZXY": 0, "ZYX": 1}[order]
    ok = np.abs(np.cos(got[:, mid])) > 0.05
    assert np.max(np.abs(got[ok] - ref[ok])) < 2e-5
    assert np.max(quat_dist(rotkit.quat_from_euler(got, order), q)) < 1e-14


@pytest.mark.parametrize("order", ORDERS)
def test_compatible_matches_mathutils(rng, order):
    e = rng.uniform(-3, 3, size=(3000, 3))
    q = rotkit.quat_from_euler(e, order)
    prev = e + rng.normal(scale=0.2, size=e.shape) + 2 * np.pi * rng.integers(-3, 4, size=e.shape)
    got = rotkit.euler_from_quat(q, order, compatible=prev)
    ref = np.array(
        [
            list(mathutils.Quaternion(x).to_euler(order, mathutils.Euler(p, order)))
            for x, p in zip(q, prev, strict=True)
        ]
    )
    # float32 mathutils: compare where the middle angle is well-conditioned
    mid = {"XYZ": 1, "XZY": 2, "YXZ": 0, "YZX": 2, "ZXY": 0, "ZYX": 1}[order]
    ok = np.abs(np.cos(got[:, mid])) > 0.05
    assert np.max(np.abs(got[ok] - ref[ok])) < 2e-5 * np.maximum(1, np.abs(ref[ok])).max()
    assert np.max(quat_dist(rotkit.quat_from_euler(got, order), q)) < 1e-13
    # it really is closer to prev than the plain solution
    plain = rotkit.euler_from_quat(q, order)
    assert np.all(np.abs(got - prev).sum(1) <= np.abs(plain - prev).sum(1) + 1e-12)


def test_at_and_next_to_gimbal_lock_round_trip_to_rounding(rng):
    for order in ORDERS:
        for b in (np.pi / 2, -np.pi / 2):
            for delta in (0.0, 1e-13, 1e-9, 1e-7, 2e-6, 1e-5, 1e-3):
                e = rng.uniform(-3, 3, size=3)
                e["XYZ".index(order[1])] = b + delta
                q = rotkit.quat_from_euler(e, order)
                got = rotkit.euler_from_quat(q, order)
                assert quat_dist(rotkit.quat_from_euler(got, order), q) < 1e-15 * 4, (order, b, delta)
                ref = np.array(mathutils.Quaternion(q).to_euler(order))
                # mathutils (float32) gives the same rotation to its precision, which
                # degrades like 1e-7 / cos(middle angle) here
                assert quat_dist(rotkit.quat_from_euler(ref, order), q) < 3e-4


@pytest.mark.parametrize("order", ORDERS)
def test_lower_case_orders_are_blenders_orders(rng, order):
    # 'zxy' is 'ZXY' (as scripts/batch --order takes it). The oracle: mathutils in Blender's order,
    # and SciPy, whose lower-case (extrinsic) name is the same rotation, angles given per axis of
    # the sequence (ours are always [x, y, z]).
    from scipy.spatial.transform import Rotation

    e = rng.uniform(-4, 4, size=(200, 3))
    low = order.lower()
    got = rotkit.quat_from_euler(e, low)
    ref = np.array([list(mathutils.Euler(x, order).to_quaternion()) for x in e])
    assert np.max(quat_dist(got, ref)) < 3e-7
    scipy = Rotation.from_euler(low, e[:, ["XYZ".index(c) for c in order]]).as_quat()  # [x, y, z, w]
    assert np.max(quat_dist(got, np.roll(scipy, 1, axis=1))) < 1e-14
    q = random_quats(rng, 200)
    assert np.array_equal(rotkit.euler_from_quat(q, low), rotkit.euler_from_quat(q, order))
    assert np.array_equal(rotkit.euler_sequence_from_quat(q, low), rotkit.euler_sequence_from_quat(q, order))


def test_bad_order_is_named():
    for bad in ("xYz", "xyx", "XYX", "", "XYZ "):
        with pytest.raises(ValueError, match=f"argument 'order' must be one of 'XYZ'.*lower case.*got '{bad}'"):
            rotkit.euler_from_quat([1, 0, 0, 0], bad)
    with pytest.raises(ValueError, match="argument 'order' must be one of XYZ.*lower case.*got 'xzz'"):
        rotkit.euler_sequence_from_quat([[1, 0, 0, 0]], "xzz")
    with pytest.raises(ValueError, match="argument 'order'"):
        rotkit.quat_from_euler([0, 0, 0], "XYX")
    with pytest.raises(ValueError, match="argument 'compatible' must have shape"):
        rotkit.euler_from_quat([1, 0, 0, 0], "XYZ", compatible=[0, 0])


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(ORDERS), st.lists(st.floats(-20, 20), min_size=3, max_size=3))
def test_euler_round_trip_property(order, e):
    q = rotkit.quat_from_euler(e, order)
    back = rotkit.euler_from_quat(q, order)
    assert quat_dist(rotkit.quat_from_euler(back, order), q) < 1e-15 * 4
    assert np.all(np.abs(back) <= np.pi + 1e-15)
