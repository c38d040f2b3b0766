"""The conversion pipeline's math: Euler -> quaternion -> Euler over a whole motion, in float64.

Blender stores F-curve keys as float32, which bounds a round trip through a
.blend file at ~1e-7 rad (tests/blender/test_rotation_convert.py); the math
itself reproduces every frame to 1e-9 rad or better, with no flips.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def motion(n=20000, seed=0):
    """Continuous Euler angles with several turns and passes near (not at) gimbal lock."""
    t = np.linspace(0.0, 1.0, n)
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1, 1, size=(3, 4))
    return np.column_stack([
        12.0 * t + a[0, 0] * np.sin(9 * t),
        1.45 * np.sin(5 * t + a[1, 1]),
        -20.0 * t + a[2, 2] * np.cos(7 * t),
    ])


@pytest.mark.parametrize("order", ORDERS)
def test_round_trip_within_1e9_rad_every_frame(order):
    angles = motion()
    q = rotkit.quat_from_euler(angles, order)
    back = rotkit.euler_sequence_from_quat(q, order, start=angles[0])
    assert np.abs(back - angles).max() < 1e-9
    # The same rotations by SciPy (extrinsic axes in Blender's order), as an independent check.
    # Blender's order names the axis applied first: extrinsic rotations in that order, the angles
    # given per axis of the sequence (ours are always [x, y, z]).
    per_axis = angles[:, ["XYZ".index(c) for c in order]]
    ref = Rotation.from_euler(order.lower(), per_axis).as_quat()  # [x, y, z, w]
    dots = np.abs(np.sum(np.roll(q, -1, axis=1) * ref, axis=1))
    assert np.all(dots > 1 - 1e-12)


def test_sequence_is_continuous_where_plain_conversion_jumps():
    angles = motion()
    q = rotkit.quat_from_euler(angles, "XYZ")
    plain = rotkit.euler_from_quat(q, "XYZ")
    assert np.abs(np.diff(plain, axis=0)).max() > 3.0  # wraps at +-pi
    seq = rotkit.euler_sequence_from_quat(q, "XYZ")
    assert np.abs(np.diff(seq, axis=0)).max() < 0.01


def test_bad_input():
    with pytest.raises(ValueError, match="zero quaternion"):
        rotkit.euler_sequence_from_quat(np.zeros((3, 4)), "XYZ")
    with pytest.raises(ValueError, match="argument 'order'"):
        rotkit.euler_sequence_from_quat(np.array([[1.0, 0, 0, 0]]), "XYX")
    with pytest.raises(ValueError, match="argument 'start'"):
        rotkit.euler_sequence_from_quat(np.array([[1.0, 0, 0, 0]]), "XYZ", start=np.zeros((2, 3)))
