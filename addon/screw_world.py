"""World-space screw bake for parented objects (the parent may be animated).

The poses at the keys are taken in world space (parent world matrix @
parent inverse @ channels, with the object's deltas on top), the world motion
follows the screw between them, and each frame's world pose is brought back
into the channels (under the deltas) through that frame's parent matrix.
Reading an animated parent needs the scene evaluated per frame
(scene.frame_set), so this path is slower than the local one.
"""

import math

import bpy
import numpy as np
from mathutils import Matrix, Quaternion, Vector

import rotkit

from . import rotation_channels, sampling


def _parent_matrices(ob, frames):
    scene = bpy.context.scene
    keep = (scene.frame_current, scene.frame_subframe)
    mats = []
    try:
        for f in frames:
            whole = math.floor(f)
            scene.frame_set(int(whole), subframe=float(f - whole))
            mats.append(ob.parent.matrix_world @ ob.matrix_parent_inverse)
    finally:
        scene.frame_set(keep[0], subframe=keep[1])
    return mats


def _decompose(m: Matrix):
    t, q, s = m.decompose()
    return np.array(t), np.array(q), np.array(s)


def plan_world(target, keys, frames, opts, plan_cls):
    from . import screw_bake
    from .screw_bake import BakeError, _interpolate, _sample, _segment_params

    ob = target.ob
    if ob.parent_type != "OBJECT":
        raise BakeError(f"{target.label}: world space needs an object parent (parent type is {ob.parent_type})")
    loc_k, q_k, scale_k, rot_k = _sample(target, keys)
    d = screw_bake.deltas(target)  # the basis is the channels with the object's deltas on top
    loc_e, q_e, scale_e = screw_bake.with_deltas(d, loc_k, q_k, scale_k)
    if np.any(scale_e <= 0.0):
        # A zero scale has no rotation to decompose, and a mirror decomposes into other channels
        # (all axes flipped and a half turn): the keys outside the bake would no longer match.
        raise BakeError(f"{target.label}: world space needs a positive scale on every axis at the keys (its "
                        "scale, times its delta scale, is zero or negative); bake it in local space")
    p_keys = _parent_matrices(ob, keys)
    world = []
    for i, P in enumerate(p_keys):
        basis = Matrix.LocRotScale(Vector(loc_e[:, i]), Quaternion(q_e[i]), Vector(scale_e[:, i]))
        world.append(_decompose(P @ basis))
    wt = np.array([w[0] for w in world])
    wq = np.array([w[1] for w in world])
    ws = np.array([w[2] for w in world]).T
    dq_k = rotkit.dq_from_transform(wq, wt)
    seg, u = _segment_params(target, keys, frames, opts.ease)
    q, t, s = _interpolate(dq_k, ws, seg, u)
    p_frames = _parent_matrices(ob, frames)
    loc, quat, scale = [], [], []
    for i, P in enumerate(p_frames):
        w = Matrix.LocRotScale(Vector(t[:, i]), Quaternion(q[i]), Vector(s[:, i]))
        lt, lq, ls = _decompose(P.inverted() @ w)
        loc.append(lt)
        quat.append(lq)
        scale.append(ls)
    channel_scale = screw_bake._interpolate_scale(scale_k, seg, u) if d is not None else None
    loc, quat, scale = screw_bake.without_deltas(d, np.array(loc).T, np.array(quat), np.array(scale).T, channel_scale)
    mode = target.owner.rotation_mode
    prop, _ = sampling.rotation_path(target.owner)
    rot = rotation_channels.channels_from_quats(quat, mode, start=rot_k[:, 0])
    notes = ["world space"]
    if opts.keys == "ADAPTIVE":
        from .screw_bake import _adaptive_frames

        chosen = _adaptive_frames(keys, frames, rotation_channels.quats_from_channels(rot, mode), loc, scale, mode,
                                  rot, opts)
        frames, loc, rot, scale = frames[chosen], loc[:, chosen], rot[:, chosen], scale[:, chosen]
        notes.append(f"{len(frames)} adaptive keys")
    return plan_cls(target, keys, frames, loc, rot, scale, prop, notes)
