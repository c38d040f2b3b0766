"""Rotation in any of Blender's modes <-> unit quaternions, in bulk.

Blender keeps a rotation in one of: QUATERNION (rotation_quaternion
[w, x, y, z]), AXIS_ANGLE (rotation_axis_angle [angle, x, y, z]) or Euler
(rotation_euler [x, y, z] with an order). These functions convert sampled
channel values (components along axis 0, frames along axis 1, as
sampling.sample_property returns them) to and from (M, 4) quaternions with
continuity: quaternion hemispheres kept, Euler angles free of 360-degree
jumps, axis-angle without flips.
"""

import numpy as np

import rotkit

from . import action_api, sampling


def quats_from_channels(values: np.ndarray, mode: str) -> np.ndarray:
    """(k, M) channel values in `mode` -> (M, 4) unit quaternions [w, x, y, z]."""
    v = np.asarray(values, dtype=np.float64).T
    if mode == "QUATERNION":
        norm = np.linalg.norm(v, axis=1, keepdims=True)
        if np.any(norm == 0.0):
            raise ValueError("a quaternion key is zero")
        return v / norm
    if mode == "AXIS_ANGLE":
        axis, angle = v[:, 1:], v[:, 0]
        q = np.tile([1.0, 0.0, 0.0, 0.0], (len(v), 1))
        ok = np.linalg.norm(axis, axis=1) > 0.0  # Blender treats a zero axis as no rotation
        if np.any(ok):
            q[ok] = rotkit.quat_from_axis_angle(axis[ok], angle[ok])
        return q
    return rotkit.quat_from_euler(v, mode)


def channels_from_quats(q: np.ndarray, mode: str, start=None) -> np.ndarray:
    """(M, 4) quaternions -> (k, M) channel values in `mode`, continuous along M.

    start: the channel values the sequence should stay close to at its first
    frame (e.g. the original Euler angles), or None.
    """
    q = rotkit.quat_continuity(np.asarray(q, dtype=np.float64))
    if mode == "QUATERNION":
        if start is not None and np.dot(q[0], np.asarray(start, dtype=np.float64)) < 0:
            q = -q
        return q.T.copy()
    if mode == "AXIS_ANGLE":
        # From the continuous quaternions, angle in [0, 2 pi): no axis flips.
        vec = q[:, 1:]
        s = np.linalg.norm(vec, axis=1)
        angle = 2.0 * np.arctan2(s, q[:, 0])
        axis = np.where(s[:, None] > 0, vec / np.where(s > 0, s, 1.0)[:, None], [0.0, 1.0, 0.0])
        if start is not None:
            # Meet the given first value: (angle, axis) and (-angle, -axis) are one rotation,
            # and so are angles 2 pi apart.
            st = np.asarray(start, dtype=np.float64)
            if np.dot(axis[0], st[1:]) < 0:
                angle, axis = -angle, -axis
            angle = angle + 2.0 * np.pi * np.round((st[0] - angle[0]) / (2.0 * np.pi))
        return np.column_stack([angle, axis]).T.copy()
    # Euler: each frame's solution closest to the previous frame's (native, sequential).
    start = None if start is None else np.asarray(start, dtype=np.float64)
    return rotkit.euler_sequence_from_quat(q, mode, start=start).T.copy()


def group_name(owner_path: str, owner) -> str:
    return owner.name if owner_path else "Object Transforms"


def write_channel(id_data, owner, owner_path: str, prop: str, frames: np.ndarray, values: np.ndarray) -> None:
    """Key owner.prop with LINEAR keys at frames (k components in values (k, M)).

    Keys of the same channels outside [frames[0], frames[-1]] are kept as they were.
    """
    from . import convert

    path = sampling.channel_path(owner_path, prop)
    tails = _tail_maps(id_data, owner, path, prop, frames[-1], values[:, -1]) if len(frames) else None
    for i in range(values.shape[0]):
        fc = action_api.ensure_fcurve(id_data, path, i, group=group_name(owner_path, owner))
        convert.replace_keys_in_range(fc, frames, values[i], tails[i] if tails else None)


def _same_rotation_maps(prop: str, mode: str, size: int):
    """(a, b, turnable) per candidate: the maps v -> a v + b of a rotation's channels that keep
    the rotation for every value, with whole turns (2 pi) allowed on the `turnable` channels.

    Euler: whole turns per angle, and the other branch (i + pi, pi - j, k + pi) of the mode's
    axes; quaternion: q and -q; axis-angle: (a, v) and (-a, -v), whole turns of the angle.
    """
    ones, zeros = np.ones(size), np.zeros(size)
    if prop == "rotation_euler":
        i, j, k = ("XYZ".index(mode[0]), "XYZ".index(mode[1]), "XYZ".index(mode[2]))
        a, b = ones.copy(), zeros.copy()
        a[j] = -1.0
        b[[i, j, k]] = np.pi
        return [(ones, zeros, ones), (a, b, ones)]
    turnable = zeros.copy()
    if prop == "rotation_axis_angle":
        turnable[0] = 1.0
    return [(ones, zeros, turnable), (-ones, zeros, turnable)]


def _tail_maps(id_data, owner, path, prop, end, new_end):
    """Per channel (a, b) or None: how to map the keys after `end` so that they continue from the
    new value at `end` without changing the motion.

    The new values at a range end may be another set for the same rotation than the old (see
    _same_rotation_maps). Such a map holds for every value, so applied to the keys after the
    range (values and handles) it keeps their motion exactly and the curves continuous at the end.
    """
    size = len(new_end)
    if prop not in ("rotation_euler", "rotation_quaternion", "rotation_axis_angle") or (
            prop == "rotation_euler" and owner.rotation_mode not in sampling.EULER_ORDERS):
        return None
    curves = [action_api.find_fcurve(id_data, path, i) for i in range(size)]
    if not any(fc is not None and len(fc.keyframe_points) and fc.keyframe_points[-1].co[0] > end + 1e-4
               for fc in curves):  # no keys after the range (keys are kept sorted by frame)
        return None
    current = list(getattr(owner, prop))
    old_end = np.array([fc.evaluate(end) if fc is not None and len(fc.keyframe_points) else current[i]
                        for i, fc in enumerate(curves)])
    new_end = np.asarray(new_end, dtype=np.float64)
    for a, b, turnable in _same_rotation_maps(prop, owner.rotation_mode, size):
        mapped = a * old_end + b
        turns = turnable * np.round((new_end - mapped) / (2.0 * np.pi))
        if np.allclose(mapped + 2.0 * np.pi * turns, new_end, atol=1e-3):
            b = b + 2.0 * np.pi * turns
            if np.all(a == 1.0) and not b.any():
                return None  # the same values: nothing to map
            return [(float(a[c]), float(b[c])) for c in range(size)]
    return None  # not the same rotation at the end: leave the keys after it as they are
