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
    with pytest.raises(ValueError, match="leading shapes do not broadcast"):
        rotkit.euler_sequence_from_quat(np.zeros((3, 5, 4)) + [1.0, 0, 0, 0], "XYZ", start=np.zeros((2, 3)))
    # Below |q| ~ 1.5e-154 a quaternion is zero, as everywhere else (it was silently NaN).
    with pytest.raises(ValueError, match="zero quaternion .* at element 1"):
        rotkit.euler_sequence_from_quat(np.array([[1.0, 0, 0, 0], [1e-170, 1e-170, 0, 0]]), "XYZ")


@pytest.mark.parametrize("scale", [1e-150, 1e150, 1e170, 1e300])
def test_any_finite_magnitude_reads_the_rotation(scale):
    # A 90-degree turn about X at any magnitude: 1e170 gave the identity.
    q = np.array([[1.0, 1.0, 0, 0], [1.0, 0.9, 0.1, 0]]) * scale
    want = Rotation.from_quat(q[:, [1, 2, 3, 0]] / scale).as_euler("xyz")
    assert np.max(np.abs(rotkit.euler_sequence_from_quat(q, "XYZ") - want)) < 1e-15


def test_start_broadcasts_with_the_sequences():
    # One start row for every sequence, or one sequence for every start row (numpy rules).
    q = rotkit.quat_from_euler(np.array([[[3.0, 0.1, 0.2], [3.1, 0.1, 0.2]]] * 2), "XYZ")  # (2, 2, 4)
    start = np.array([-3.2, 0.1, 0.2])
    got = rotkit.euler_sequence_from_quat(q, "XYZ", start=start)
    assert got.shape == (2, 2, 3)
    for s in range(2):  # each as the one-sequence call with its own start row
        one = rotkit.euler_sequence_from_quat(q[s], "XYZ", start=start)
        assert np.array_equal(got[s], one)
    starts = np.array([[-3.2, 0.1, 0.2], [3.0, 0.1, 0.2], [3.0 + 2 * np.pi, 0.1, 0.2]])
    fan = rotkit.euler_sequence_from_quat(q[0], "XYZ", start=starts)  # (2, 4) with (3, 3): (3, 2, 3)
    assert fan.shape == (3, 2, 3)
    # The first frame is the solution nearest its own start: the 2 pi shifts follow the start.
    assert np.allclose(fan[:, 0, 0], [3.0 - 2 * np.pi, 3.0, 3.0 + 2 * np.pi])
    for k in range(3):  # each a rotation of the input
        back = rotkit.quat_from_euler(fan[k], "XYZ")
        assert np.max(np.abs(np.abs(np.sum(back * q[0], axis=-1)) - 1)) < 1e-15
