"""Targets animated by the same rotation curves (objects sharing an action and slot, the same bone):
one conversion serves them all, or they are refused. And what the conversion reads of a target's curves
of a mode and of its static rotation."""

import numpy as np

from ...blender import action_api, poses
from ...core import conversion, rotation_modes
from ...core.rotation_modes import channel_path
from ...core.targets import Target


def same_curves(targets, mode, errors) -> dict:
    """{id(target): the target it shares its rotation F-curves with}, for targets after the first of
    each group animated by the same curves (objects sharing an action and slot, the same bone):
    one conversion serves them all if they read the curves alike (the same mode and delta);
    otherwise an error each, since one set of curves cannot hold two conversions."""
    twins, first = {}, {}
    for t in targets:
        key = action_api.curves_key(t)
        if key is None:
            continue
        f = first.setdefault(key, t)
        if f is t:
            continue
        if t.owner.rotation_mode != f.owner.rotation_mode:
            differs = f"rotation mode {t.owner.rotation_mode}, not {f.owner.rotation_mode}"
        elif not all(np.array_equal(poses.target_delta_quat(t, m), poses.target_delta_quat(f, m))
                     for m in (t.owner.rotation_mode, mode)):
            differs = "another delta rotation"
        else:
            twins[id(t)] = f
            continue
        errors.append(f"{t.label}: it shares its action '{key[0]}' with {f.label} but reads it differently "
                      f"({differs}), so one conversion of the shared curves cannot serve both; give it its own "
                      "action first (Object > Relations > Make Single User > Object Animation)")
    return twins


def curves_of(t: Target, prop: str) -> str:
    """'prop[i], ...' of t's F-curves of `prop` (empty when it has none)."""
    found = [i for i in range(4) if action_api.find_fcurve(t.ob, channel_path(t.path, prop), i) is not None]
    return ", ".join(f"{prop}[{i}]" for i in found)


def static_channels(t: Target, mode: str) -> np.ndarray:
    """The current rotation's channels in the new mode, from the channels (not matrix_basis: with a
    negative scale Blender would split the mirror into another scale and a half turn)."""
    owner = t.owner
    prop, _ = rotation_modes.rotation_path(owner.rotation_mode)
    d_src, d_dst = poses.target_delta_quat(t, owner.rotation_mode), poses.target_delta_quat(t, mode)
    return conversion.static_channels(getattr(owner, prop), owner.rotation_mode, mode, d_src, d_dst)
