"""A target's rotation over its animation, as quaternions (for rating rotation orders)."""

import numpy as np

from ..core import euler_filter, rotation_modes, rotation_order
from . import sampling


def target_rotations(target, frames=None):
    """(frames, quats (F, 4) [w, x, y, z]) of the target's rotation channels (its delta rotation left
    out: the order rates the channels) at `frames`, or by default at every whole frame of its keyed
    range and every key; None when its rotation has no keys. ValueError on NaN/inf or zero keys."""
    ob, owner, path = target.ob, target.owner, target.path
    prop, k = rotation_modes.rotation_path(owner.rotation_mode)
    if frames is None:
        keys = sampling.key_frames(ob, {rotation_modes.channel_path(path, prop)})
        if len(keys) == 0:
            return None
        frames = euler_filter.sample_frames([keys])
    frames = np.asarray(frames, dtype=np.float64)
    values = sampling.sample_property(ob, owner, path, prop, k, frames)
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{target.label}: its rotation keys contain NaN or inf")
    return frames, rotation_modes.quats_from_channels(values, owner.rotation_mode)


def best_orders(targets):
    """{id(target): (best order, scores)} for the targets with rotation keys (each its own)."""
    out = {}
    for t in targets:
        sampled = target_rotations(t)
        if sampled is None:
            continue
        scores = rotation_order.order_scores(sampled[1])
        current = t.owner.rotation_mode if t.owner.rotation_mode in rotation_modes.EULER_ORDERS else None
        out[id(t)] = (rotation_order.best_order(scores, current), scores)
    return out
