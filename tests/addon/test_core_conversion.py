"""core.conversion, core.findings and core.overlay on plain arrays (no Blender)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon.core import conversion, findings, overlay, rotation_modes


def test_key_frames_by_density():
    keys = np.array([1.5, 4.0, 9.0])
    every = conversion.every_frame(keys)
    assert every.tolist() == [1.5, 2, 3, 4, 5, 6, 7, 8, 9]
    assert conversion.every_frame(keys, extend=(0, 12))[[0, -1]].tolist() == [0, 12]
    assert conversion.key_frames("every", keys, every)[1] == "LINEAR"
    assert conversion.key_frames("source", keys, every)[0] is keys
    frames, interp = conversion.key_frames("step", keys, every, step=3)
    assert frames.tolist() == [1.5, 2, 4, 5, 8, 9] and interp == "BEZIER"
    assert conversion.key_frames("every", keys, every, stepped=True)[1] == "CONSTANT"


@pytest.mark.parametrize("src, dst", [("XYZ", "QUATERNION"), ("QUATERNION", "ZXY"), ("YZX", "AXIS_ANGLE")])
def test_convert_channels_keeps_the_motion_with_deltas(src, dst):
    rng = np.random.default_rng(2)
    r = Rotation.random(30, random_state=3)
    x, y, z, w = r.as_quat().T
    q = np.stack([w, x, y, z], -1)
    channels = rotation_modes.channels_from_quats(q, src)
    d_src = rotation_modes.delta_quat(src, rng.normal(size=4 if src == "QUATERNION" else 3))
    d_dst = rotation_modes.delta_quat(dst, rng.normal(size=4 if dst == "QUATERNION" else 3))
    original, values = conversion.convert_channels(channels, src, dst, d_src, d_dst, slice(None))
    # What Blender shows: delta @ rotation, in each mode; the same rotation before and after.
    assert conversion.fidelity(values, dst, d_dst, original) < 1e-12
    if dst != "AXIS_ANGLE":  # (Blender applies no delta rotation in axis-angle mode)
        assert conversion.fidelity(values, dst, rotation_modes.IDENTITY_Q, original) > 1e-3  # the delta matters


def test_static_channels_of_a_zero_quaternion_is_a_half_turn_about_x():
    identity = np.array([1.0, 0, 0, 0])
    e = conversion.static_channels([0, 0, 0, 0], "QUATERNION", "XYZ", identity, identity)
    assert np.allclose(np.abs(e), [np.pi, 0, 0])


def test_findings():
    assert findings.frame_ranges([1, 2, 3, 7, 9, 10]) == [[1, 3], [7, 7], [9, 10]]
    frames = np.arange(10.0)
    euler = np.zeros((3, 10))
    euler[1, 4:6] = np.radians(88)
    assert findings.gimbal_ranges(euler, "XYZ", frames, 5.0) == [[4, 5]]
    assert findings.gimbal_ranges(euler, "YXZ", frames, 5.0) == []  # the middle axis of YXZ is X
    q = np.array([[1.0, 0, 0, 0], [0.9, 0.1, 0, 0], [-0.9, 0.1, 0, 0]])
    assert findings.antipodal_pairs([0.0, 5.0, 9.0], q) == [[5.0, 9.0]]
    assert findings.closed(np.array([0, 1, 2, 0, 1, 2]), 3, 2) and not findings.closed(np.array([0, 1, 2]), 3, 1)


def test_overlay_budget():
    assert overlay.thin(5, 10) == slice(None)
    assert overlay.thin(100, 5).tolist() == [0, 25, 50, 74, 99]
    assert overlay.capped_message(3, 3, "x") == "" and "showing 2 of 3" in overlay.capped_message(2, 3, "x")
    assert overlay.limit_density(10, 4, 1000) == (4, "")
    assert overlay.limit_density(10, 4, 90) == (3, "limit frames: density lowered to 3 (Max Frames)")
    assert overlay.limit_density(10, 4, 5)[0] == 0
