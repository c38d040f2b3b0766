"""World-space screw bake for parented objects (the parent may be animated).

The poses at the keys are taken in world space (parent world matrix @
parent inverse @ channels, with the object's deltas on top), the world motion
follows the screw between them, and each frame's world pose is brought back
into the channels (under the deltas) through that frame's parent matrix.
The parent matrices come from the parent chain's F-curves in bulk
(blender.parent_chain), or per frame with scene.frame_set where that cannot be
exact (constraints, drivers, NLA, bone parents...: the plan's note says why).
"""

import numpy as np

import rotkit

from ...blender import parent_chain as chain_io
from ...blender import poses
from ...core import parent_chain, rotation_modes, screw
from ...core.screw import BakeError


def _parents(target, frames, cache):
    """(M, 4, 4) parent matrices at frames, and why frame_set was used ('')."""
    return chain_io.parent_matrices(target.ob, frames, cache)


def _inverted(target, mats) -> np.ndarray:
    try:
        return parent_chain.affine_inverse(mats)
    except ValueError:
        raise BakeError(f"{target.label}: its parent's matrix (with the parent inverse) is singular at some "
                        "frame (a zero scale), so its channels cannot follow a world-space motion; bake it in "
                        "local space") from None


def plan_world(target, keys, frames, opts, seg, u, plan_cls, cache=None):
    """The bake plan of a parented object in world space; seg, u: each frame's screw segment and
    parameter (screw.segment_params); cache: shared by the targets of one bake (parent_chain)."""
    ob = target.ob
    cache = {} if cache is None else cache
    if ob.parent_type != "OBJECT":
        raise BakeError(f"{target.label}: world space needs an object parent (parent type is {ob.parent_type})")
    loc_k, q_k, scale_k, rot_k = poses.sample(target, keys)
    d = poses.deltas(target)  # the basis is the channels with the object's deltas on top
    loc_e, q_e, scale_e = screw.with_deltas(d, loc_k, q_k, scale_k)
    if np.any(scale_e <= 0.0):
        # A zero scale has no rotation to decompose, and a mirror decomposes into other channels
        # (all axes flipped and a half turn): the keys outside the bake would no longer match.
        raise BakeError(f"{target.label}: world space needs a positive scale on every axis at the keys (its "
                        "scale, times its delta scale, is zero or negative); bake it in local space")
    p_frames, why = _parents(target, frames, cache)  # (the frames first: they hold most keys too)
    p_keys, _ = _parents(target, keys, cache)
    wt, wq, ws = parent_chain.decompose(parent_chain.compose(p_keys, loc_e, q_e, scale_e))
    dq_k = rotkit.dq_from_transform(wq, wt.T)
    q, t, s = screw.interpolate(dq_k, ws, seg, u)
    loc, quat, scale = parent_chain.decompose(parent_chain.compose(_inverted(target, p_frames), t, q, s))
    channel_scale = screw.interpolate_scale(scale_k, seg, u) if d is not None else None
    loc, quat, scale = screw.without_deltas(d, loc, quat, scale, channel_scale)
    mode = target.owner.rotation_mode
    prop, _ = rotation_modes.rotation_path(mode)
    rot = rotation_modes.channels_from_quats(quat, mode, start=rot_k[:, 0])
    notes = [world_note(why)]
    if opts.keys == "ADAPTIVE":
        chosen = screw.adaptive_frames(keys, frames, rotation_modes.quats_from_channels(rot, mode), loc, scale, mode,
                                       rot, opts, poses.target_size(target))
        frames, loc, rot, scale = frames[chosen], loc[:, chosen], rot[:, chosen], scale[:, chosen]
        notes.append(f"{len(frames)} adaptive keys")
    return plan_cls(target, keys, frames, loc, rot, scale, prop, notes)


WORLD_BULK = "world space (parents evaluated from their F-curves)"


def world_note(why: str) -> str:
    """The plan note that says how the parent matrices were read."""
    return f"world space (parents evaluated per frame with frame_set: {why})" if why else WORLD_BULK
