"""Blender's rotation modes as arrays: the one table of rotation channels, and channel values
<-> unit quaternions in bulk.

Blender keeps a rotation in one of: QUATERNION (rotation_quaternion [w, x, y, z]), AXIS_ANGLE
(rotation_axis_angle [angle, x, y, z]) or an Euler order (rotation_euler [x, y, z]). Channel
values are (k, M) arrays: components along axis 0, frames along axis 1 (as the boundary's
sampling returns them). Conversions keep continuity: quaternion hemispheres kept, Euler angles
free of 360-degree jumps, axis-angle without flips.
"""

import numpy as np

import rotkit

EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
MODES = ("QUATERNION", "AXIS_ANGLE", *EULER_ORDERS)

# Rotation channels by rotation_mode: (property name, number of components).
ROTATION_PATHS = {
    "QUATERNION": ("rotation_quaternion", 4),
    "AXIS_ANGLE": ("rotation_axis_angle", 4),
    **{order: ("rotation_euler", 3) for order in EULER_ORDERS},
}
ROTATION_PROPS = ("rotation_quaternion", "rotation_axis_angle", "rotation_euler")
IDENTITY_Q = np.array([1.0, 0.0, 0.0, 0.0])


def rotation_path(mode: str) -> tuple[str, int]:
    """(property name, components) holding a rotation in rotation mode `mode`."""
    return ROTATION_PATHS[mode]


def channel_path(owner_path: str, prop: str) -> str:
    """F-curve data path of a property: 'location' or 'pose.bones["B"].location'."""
    return f"{owner_path}.{prop}" if owner_path else prop


def rotation_channel_paths(owner_path: str) -> set[str]:
    """The data paths of all three rotation properties of an owner."""
    return {channel_path(owner_path, p) for p in ROTATION_PROPS}


def group_name(owner_path: str, owner_name: str) -> str:
    """The F-curve group Blender keys an owner's channels into."""
    return owner_name if owner_path else "Object Transforms"


def delta_rotation_prop(mode: str) -> str | None:
    """The delta rotation property Blender applies in rotation mode `mode`: delta_rotation_quaternion
    in QUATERNION mode, delta_rotation_euler (in the mode's own order) in Euler modes, none in AXIS_ANGLE."""
    if mode == "QUATERNION":
        return "delta_rotation_quaternion"
    return "delta_rotation_euler" if mode in EULER_ORDERS else None


def delta_props(mode: str) -> list[tuple[str, int]]:
    """The delta properties that change a transform in rotation mode `mode`, with their sizes."""
    rot = delta_rotation_prop(mode)
    return [("delta_location", 3)] + ([(rot, 4 if rot == "delta_rotation_quaternion" else 3)] if rot else []) + [
        ("delta_scale", 3)]


def delta_quat(mode: str, value) -> np.ndarray:
    """The delta rotation Blender applies in rotation mode `mode`, [w, x, y, z], from the value(s) of
    delta_rotation_prop(mode) ((k,) or (M, k); ignored in AXIS_ANGLE, which has none): the quaternion
    normalized (a zero one is what Blender's normalize_qt makes of it, (0, 1, 0, 0), a half turn
    about X), or the Euler angles in the mode's order."""
    prop = delta_rotation_prop(mode)
    if prop is None:
        shape = np.shape(value)[:-1] if value is not None else ()
        return np.broadcast_to(IDENTITY_Q, (*shape, 4)).copy()
    v = np.asarray(value, dtype=np.float64)
    if prop == "delta_rotation_euler":
        return rotkit.quat_from_euler(v, mode)
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(n > 0, v / np.where(n > 0, n, 1.0), [0.0, 1.0, 0.0, 0.0])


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
    q = np.asarray(q, dtype=np.float64)
    if mode in EULER_ORDERS:
        # Each frame's solution closest to the previous frame's (native, sequential). q's signs need no
        # continuity first: q and -q give bit for bit the same Euler angles (the rotation matrix's
        # entries are products of two components).
        start = None if start is None else np.asarray(start, dtype=np.float64)
        return rotkit.euler_sequence_from_quat(q, mode, start=start).T.copy()
    q = rotkit.quat_continuity(q)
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
    raise ValueError(f"unknown rotation mode {mode!r}")


def same_rotation_maps(prop: str, mode: str, size: int):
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


def tail_map(prop: str, mode: str, old_end, new_end):
    """Per channel (a, b), or None: the map of the keys after a rewritten range that makes them
    continue from the new value at its end without changing the motion.

    The new values at a range end may be another set for the same rotation than the old (see
    same_rotation_maps). Such a map holds for every value, so applied to the keys after the
    range (values and handles) it keeps their motion exactly and the curves continuous at the end.
    None when the values are the same, or not the same rotation (leave the keys as they are).
    """
    old_end = np.asarray(old_end, dtype=np.float64)
    new_end = np.asarray(new_end, dtype=np.float64)
    size = len(new_end)
    for a, b, turnable in same_rotation_maps(prop, mode, size):
        mapped = a * old_end + b
        turns = turnable * np.round((new_end - mapped) / (2.0 * np.pi))
        if np.allclose(mapped + 2.0 * np.pi * turns, new_end, atol=1e-3):
            b = b + 2.0 * np.pi * turns
            if np.all(a == 1.0) and not b.any():
                return None  # the same values: nothing to map
            return [(float(a[c]), float(b[c])) for c in range(size)]
    return None
