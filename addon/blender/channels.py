"""Rotation, location and scale channels written back as keys (the bakes' and conversions' output)."""

import numpy as np

from ..core import rotation_modes
from . import action_api, keys


def write_channel(id_data, owner, owner_path: str, prop: str, frames: np.ndarray, values: np.ndarray) -> None:
    """Key owner.prop with LINEAR keys at frames (k components in values (k, M)).

    Keys of the same channels outside [frames[0], frames[-1]] are kept as they were.
    """
    path = rotation_modes.channel_path(owner_path, prop)
    tails = _tail_maps(id_data, owner, path, prop, frames[-1], values[:, -1]) if len(frames) else None
    group = rotation_modes.group_name(owner_path, owner.name)
    for i in range(values.shape[0]):
        fc = action_api.ensure_fcurve(id_data, path, i, group=group)
        keys.replace_keys_in_range(fc, frames, values[i], tails[i] if tails else None)


def _tail_maps(id_data, owner, path, prop, end, new_end):
    """Per channel (a, b) or None: how to map the keys after `end` (rotation_modes.tail_map), from
    the channels' old values at `end`."""
    size = len(new_end)
    if prop not in rotation_modes.ROTATION_PROPS or (
            prop == "rotation_euler" and owner.rotation_mode not in rotation_modes.EULER_ORDERS):
        return None
    curves = [action_api.find_fcurve(id_data, path, i) for i in range(size)]
    if not any(fc is not None and len(fc.keyframe_points) and fc.keyframe_points[-1].co[0] > end + 1e-4
               for fc in curves):  # no keys after the range (keys are kept sorted by frame)
        return None
    current = list(getattr(owner, prop))
    old_end = [fc.evaluate(end) if fc is not None and len(fc.keyframe_points) else current[i]
               for i, fc in enumerate(curves)]
    return rotation_modes.tail_map(prop, owner.rotation_mode, old_end, new_end)
