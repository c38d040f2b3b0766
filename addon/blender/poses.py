"""A target's poses read from its F-curves (no frame change): its channels, its delta transforms,
its key frames, and the poses at given frames as Blender composes them (matrix_basis)."""

import numpy as np

import rotkit

from ..core import rotation_modes, screw
from ..core.screw import BakeError, BakeOptions, Deltas
from ..core.targets import Target
from . import action_api, sampling


def channel_props(owner) -> list[tuple[str, int]]:
    """(property, components) of owner's transform channels in its rotation mode."""
    return [("location", 3), rotation_modes.rotation_path(owner.rotation_mode), ("scale", 3)]


def delta_quat(ob, mode: str, value=None) -> np.ndarray:
    """The delta rotation Blender applies to object ob in rotation mode `mode` (rotation_modes.delta_quat);
    value: that property's value(s), default its current one."""
    prop = rotation_modes.delta_rotation_prop(mode)
    if value is None and prop is not None:
        value = getattr(ob, prop)
    return rotation_modes.delta_quat(mode, value)


def target_delta_quat(target: Target, mode: str) -> np.ndarray:
    """delta_quat of a target in `mode`; pose bones have none (identity)."""
    if target.path:
        return rotation_modes.IDENTITY_Q.copy()
    return delta_quat(target.owner, mode)


def deltas(target: Target) -> Deltas | None:
    """The target's delta transforms at their current values, or None (pose bones, or all identity)."""
    if target.path:
        return None  # pose bones have no deltas
    ob = target.owner
    return Deltas.of(ob.delta_location, delta_quat(ob, ob.rotation_mode), ob.delta_scale)


def delta_animation(target: Target) -> str:
    """What animates the target's delta transform (a driver, live F-curve or NLA strip), or ''."""
    ob = target.ob
    paths = {p for p, _ in rotation_modes.delta_props(target.owner.rotation_mode)}
    ad = ob.animation_data
    if ad is not None:
        for d in ad.drivers:
            if d.data_path in paths:
                return (f"{d.data_path}[{d.array_index}] is driven; a delta transform must stay still to bake "
                        "under it (remove the driver first)")
    for fc in action_api.curves_on(ob, paths):
        if not fc.is_empty and not fc.mute:  # keys, or a modifier (e.g. Generator) that moves it
            return (f"{fc.data_path}[{fc.array_index}] is animated; a delta transform must stay still to bake "
                    "under it (remove its keys first)")
    strips = action_api.nla_strips_on(ob, paths)
    if strips:
        return (f"NLA strip(s) {', '.join(strips)} animate its delta transform, which the bake cannot carry "
                "over; remove those channels first")
    return ""


def range_keys(target: Target, opts: BakeOptions, props=None) -> np.ndarray:
    """The target's key frames (over its transform channels, or the properties `props`) within the
    options' frame range."""
    props = props if props is not None else [p for p, _ in channel_props(target.owner)]
    paths = {rotation_modes.channel_path(target.path, p) for p in props}
    keys = sampling.key_frames(target.ob, paths)
    lo = -np.inf if opts.frame_start is None else opts.frame_start
    hi = np.inf if opts.frame_end is None else opts.frame_end
    return keys[(keys >= lo) & (keys <= hi)]


def sample(target: Target, frames):
    """(loc (3, M), quats (M, 4), scale (3, M), raw rotation channels (k, M)) of the channels at frames."""
    ob, owner, path = target.ob, target.owner, target.path
    loc = sampling.sample_property(ob, owner, path, "location", 3, frames)
    prop, k = rotation_modes.rotation_path(owner.rotation_mode)
    rot = sampling.sample_property(ob, owner, path, prop, k, frames)
    scale = sampling.sample_property(ob, owner, path, "scale", 3, frames)
    for name, arr in (("location", loc), ("rotation", rot), ("scale", scale)):
        if not np.all(np.isfinite(arr)):
            raise BakeError(f"{target.label}: the {name} keys contain NaN or inf")
    return loc, rotation_modes.quats_from_channels(rot, owner.rotation_mode), scale, rot


def sample_rotation(target: Target, frames) -> np.ndarray:
    """(M, 4) unit quaternions of the rotation channels alone at frames (sample's second result)."""
    owner = target.owner
    prop, k = rotation_modes.rotation_path(owner.rotation_mode)
    rot = sampling.sample_property(target.ob, owner, target.path, prop, k, frames)
    if not np.all(np.isfinite(rot)):
        raise BakeError(f"{target.label}: the rotation keys contain NaN or inf")
    return rotation_modes.quats_from_channels(rot, owner.rotation_mode)


def sample_channels(target: Target, frames) -> np.ndarray:
    """(C, M): every transform channel of the target (location, rotation, scale rows) at frames."""
    return np.vstack([sampling.sample_property(target.ob, target.owner, target.path, prop, k, frames)
                      for prop, k in channel_props(target.owner)])


def key_poses(target: Target, frames):
    """(loc (3, M), quats (M, 4), scale (3, M)): the target's transform at frames as Blender composes it
    from the channels and (objects) the deltas, in the channels' space (matrix_basis). Animated deltas
    (which the bake refuses, but the panel and the overlay show) are taken at each frame."""
    loc, q, scale, _rot = sample(target, frames)
    if target.path or not delta_animation(target):
        return screw.with_deltas(deltas(target), loc, q, scale)
    ob = target.owner
    dl = sampling.sample_property(ob, ob, "", "delta_location", 3, frames)
    ds = sampling.sample_property(ob, ob, "", "delta_scale", 3, frames)
    prop = rotation_modes.delta_rotation_prop(ob.rotation_mode)
    k = 4 if prop == "delta_rotation_quaternion" else 3
    values = sampling.sample_property(ob, ob, "", prop, k, frames).T if prop else np.zeros((len(loc[0]), 3))
    return loc + dl, rotkit.quat_mul(delta_quat(ob, ob.rotation_mode, values), q), scale * ds


def screw_between_keys(target: Target, frame: float) -> screw.ScrewParams | None:
    """The screw taking the pose at the key at or before `frame` to the next key, or None."""
    keys = range_keys(target, BakeOptions())
    i = screw.segment_around(keys, frame)
    if i is None:
        return None
    frames = np.array([keys[i], keys[i + 1]])
    loc, q, _scale = key_poses(target, frames)  # the object's deltas included
    space = "bone space" if target.path else ("parent space" if target.ob.parent else "world space")
    return screw.screw_params(frames, loc, q, space)


def target_size(target: Target) -> float:
    """A length that says how big the target is, in the units of its channels, for relative
    tolerances: an armature's rest extent (the diagonal of its bones' bounding box, armature space);
    an object's own size (the diagonal of its dimensions, unscaled) or, if larger, the span of its
    location keys; 1.0 when there is nothing to measure."""
    ob = target.ob
    if target.path and ob.type == "ARMATURE" and len(ob.data.bones):
        ends = np.array([p for b in ob.data.bones for p in (b.head_local, b.tail_local)], dtype=np.float64)
        return float(np.linalg.norm(ends.max(axis=0) - ends.min(axis=0))) or 1.0
    scale = np.abs(np.array(ob.scale, dtype=np.float64))
    own = float(np.linalg.norm(np.array(ob.dimensions, dtype=np.float64) / np.where(scale > 0, scale, 1.0)))
    keys = sampling.key_frames(ob, {rotation_modes.channel_path(target.path, "location")})
    span = 0.0
    if len(keys):
        loc = sampling.sample_property(ob, target.owner, target.path, "location", 3, keys)
        span = float(np.linalg.norm(loc.max(axis=1) - loc.min(axis=1)))
    return max(own, span) or 1.0
