"""core.rotation_modes against SciPy's rotations: Blender's modes as channel arrays."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from addon.core import rotation_modes as rm

RNG = np.random.default_rng(11)


def _angle(q1, q2):
    """The rotation angle between unit quaternions, from the chords (no acos near 1)."""
    q1 = q1 / np.linalg.norm(q1, axis=-1, keepdims=True)
    q2 = q2 / np.linalg.norm(q2, axis=-1, keepdims=True)
    q2 = q2 * np.where(np.sum(q1 * q2, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    return 2 * np.arctan2(np.linalg.norm(q1 - q2, axis=-1), np.linalg.norm(q1 + q2, axis=-1))


def _wxyz(r):
    x, y, z, w = r.as_quat().T
    return np.stack([w, x, y, z], axis=-1)


def test_the_one_table_covers_every_mode():
    assert set(rm.ROTATION_PATHS) == set(rm.MODES) and len(rm.MODES) == 8
    assert {p for p, _ in rm.ROTATION_PATHS.values()} == set(rm.ROTATION_PROPS)
    assert rm.rotation_path("ZXY") == ("rotation_euler", 3) and rm.rotation_path("AXIS_ANGLE")[1] == 4
    assert rm.channel_path('pose.bones["B"]', "location") == 'pose.bones["B"].location'
    assert rm.channel_path("", "scale") == "scale"


@pytest.mark.parametrize("order", rm.EULER_ORDERS)
def test_euler_channels_are_blenders_orders(order):
    # Blender's 'XYZ' applies X first: R = Rz Ry Rx, SciPy's extrinsic "xyz".
    e = RNG.uniform(-3, 3, (50, 3))
    q = rm.quats_from_channels(e.T, order)
    ref = _wxyz(Rotation.from_euler(order.lower(), e[:, ["XYZ".index(a) for a in order]]))
    assert np.max(_angle(q, ref)) < 1e-12


def test_axis_angle_and_quaternion_channels():
    axis = RNG.normal(size=(20, 3))
    angle = RNG.uniform(-7, 7, 20)
    q = rm.quats_from_channels(np.column_stack([angle, axis]).T, "AXIS_ANGLE")
    ref = _wxyz(Rotation.from_rotvec(axis / np.linalg.norm(axis, axis=1)[:, None] * angle[:, None]))
    assert np.max(_angle(q, ref)) < 1e-12
    zero_axis = rm.quats_from_channels(np.array([[1.0], [0.0], [0.0], [0.0]]), "AXIS_ANGLE")
    assert np.array_equal(zero_axis, [[1.0, 0.0, 0.0, 0.0]])  # Blender: a zero axis is no rotation
    with pytest.raises(ValueError, match="zero"):
        rm.quats_from_channels(np.zeros((4, 2)), "QUATERNION")


@pytest.mark.parametrize("mode", rm.MODES)
def test_channels_round_trip_continuously(mode):
    # A smooth spin of 0.9 turns: the channels come back the same rotation at every frame, and free
    # of jumps (a 360-degree or branch jump is a step of pi or more; the motion's own is ~0.015 rad).
    t = np.linspace(0.01, 1, 400)  # from just past the identity, whose axis-angle axis is arbitrary
    r = Rotation.from_rotvec(np.outer(t, [0.3, -0.5, 0.8]) * 1.8 * np.pi / np.linalg.norm([0.3, -0.5, 0.8]))
    q = _wxyz(r)
    ch = rm.channels_from_quats(q, mode)
    back = rm.quats_from_channels(ch, mode)
    assert np.max(_angle(back, q)) < 1e-9
    step = np.max(np.abs(np.diff(ch, axis=1)))
    assert step < 0.25, step


def test_channels_from_quats_meets_the_start():
    q = np.array([[0.0, 0.0, 0.0, 1.0]])  # a half turn about Z
    assert rm.channels_from_quats(q, "QUATERNION", start=[0, 0, 0, -1])[3, 0] == -1.0
    e = rm.channels_from_quats(q, "XYZ", start=[0, 0, 2 * np.pi + np.pi])
    assert abs(e[2, 0] - 3 * np.pi) < 1e-12


def test_delta_rotation_rules():
    assert rm.delta_rotation_prop("QUATERNION") == "delta_rotation_quaternion"
    assert rm.delta_rotation_prop("YZX") == "delta_rotation_euler"
    assert rm.delta_rotation_prop("AXIS_ANGLE") is None
    assert np.array_equal(rm.delta_quat("AXIS_ANGLE", [0.3, 0.1, 0.2]), [1, 0, 0, 0])
    # a zero quaternion delta is Blender's half turn about X
    assert np.array_equal(rm.delta_quat("QUATERNION", [0.0, 0.0, 0.0, 0.0]), [0, 1, 0, 0])
    e = np.array([0.2, -0.4, 1.1])
    ref = _wxyz(Rotation.from_euler("zyx", e[[2, 1, 0]]))
    assert _angle(rm.delta_quat("ZYX", e), ref) < 1e-12


def test_tail_map_keeps_the_rotation():
    # Euler: the other branch (i + pi, pi - j, k + pi) and whole turns are the same rotation.
    old = np.array([0.3, 0.4, -1.0])
    new = np.array([0.3 + np.pi, np.pi - 0.4, -1.0 + np.pi + 2 * np.pi])
    m = rm.tail_map("rotation_euler", "XYZ", old, new)
    mapped = np.array([a * v + b for (a, b), v in zip(m, old, strict=True)])
    assert np.allclose(mapped, new)
    q_old = rm.quats_from_channels(old[:, None], "XYZ")
    q_new = rm.quats_from_channels(mapped[:, None], "XYZ")
    assert _angle(q_old, q_new)[0] < 1e-12
    assert rm.tail_map("rotation_euler", "XYZ", old, old) is None  # nothing to map
    assert rm.tail_map("rotation_euler", "XYZ", old, old + 0.5) is None  # another rotation: leave it
    assert rm.tail_map("rotation_quaternion", "QUATERNION", [1, 0, 0, 0], [-1, 0, 0, 0]) == [(-1.0, 0.0)] * 4


@pytest.mark.parametrize("mode", rm.EULER_ORDERS)
def test_euler_channels_do_not_depend_on_the_quaternion_signs(mode):
    # q and -q are one rotation: random signs along the sequence give bit for bit the Euler angles of the
    # continuous sequence, and those are SciPy's rotations.
    rng = np.random.default_rng(7)
    q = rotkit.quat_continuity(rotkit.quat_from_euler(np.cumsum(rng.normal(0, 0.4, (3000, 3)), 0), mode))
    signs = np.where(rng.uniform(size=len(q)) < 0.5, -1.0, 1.0)[:, None]
    flipped = rm.channels_from_quats(q * signs, mode)
    np.testing.assert_array_equal(flipped, rm.channels_from_quats(q, mode))
    back = Rotation.from_euler(mode.lower(), flipped[["XYZ".index(a) for a in mode]].T)
    assert (back.inv() * Rotation.from_quat(np.roll(q, -1, axis=1))).magnitude().max() < 1e-9
    assert np.abs(np.diff(flipped, axis=1)).max() < 2.0  # continuous: no 2 pi jumps
