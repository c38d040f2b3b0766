"""An object's parent matrices (parent world @ parent inverse) at many frames, from the parent
chain's F-curves in bulk, or per frame with scene.frame_set where that cannot be exact.

Bulk: each object up the chain has its transform channels (location, its rotation mode's
rotation, scale, and the deltas) read from its action's F-curves once and evaluated at all frames
(sampling.sample_curves: native for constant / linear / Bezier keys, FCurve.evaluate for curves
with modifiers or easing modes); the local matrices are composed up the chain with the parent
inverse matrices (core.parent_chain). Unanimated channels hold their current values.

frame_set (why_frame_set says which): constraints, drivers on transform channels, NLA tracks,
an action blended or weighted (influence < 1, a blend type other than Replace), a layered action
with more than one layer or strip, transform curves in a muted group, parents other than plain
objects (bones, vertices, a curve's path), rigid bodies, objects outside the view layer, and a
scene with a time remapping (frame_map_old / frame_map_new).
"""

import math

import bpy
import numpy as np

import rotkit

from ..core import parent_chain, rotation_modes
from . import action_api, sampling
from . import keys as key_io

FORCE_FRAME_SET = False  # the benchmark's switch: measure the frame_set path alone

_TRANSFORM = {"location", "rotation_euler", "rotation_quaternion", "rotation_axis_angle", "scale",
              "delta_location", "delta_rotation_euler", "delta_rotation_quaternion", "delta_scale"}


def _own_reason(ob) -> str:
    """Why ob's own transform cannot be evaluated from its F-curves alone, or ''."""
    if ob.constraints:
        return f"{ob.name} has constraints"
    if ob.rigid_body is not None:
        return f"{ob.name} is a rigid body"
    if bpy.context.view_layer.objects.get(ob.name) != ob:
        return f"{ob.name} is not in the view layer"
    ad = ob.animation_data
    if ad is None:
        return ""
    if any(d.data_path in _TRANSFORM and not d.mute for d in ad.drivers):
        return f"{ob.name} has drivers on its transform"
    if len(ad.nla_tracks) and ad.use_nla:
        return f"{ob.name} has NLA tracks"
    if ad.action is not None:
        if ad.action_influence != 1.0 or ad.action_blend_type != "REPLACE":
            return f"{ob.name}'s action is blended (influence or blend type)"
        if action_api.LAYERED and (len(ad.action.layers) > 1 or any(len(ly.strips) > 1 for ly in ad.action.layers)):
            return f"{ob.name}'s action has several layers or strips"
        curves = action_api.fcurves(ob) or ()
        if any(fc.group is not None and fc.group.mute and fc.data_path in _TRANSFORM for fc in curves):
            # (whether a muted group stops its curves has not been the same in every Blender)
            return f"{ob.name} has transform curves in a muted group"
    return ""


def why_frame_set(ob) -> str:
    """Why ob's parent matrices need frame_set ('' when the parent chain is evaluated in bulk)."""
    if FORCE_FRAME_SET:
        return "forced"
    scene = bpy.context.scene
    if scene.render.frame_map_old != scene.render.frame_map_new:
        return "the scene remaps time (Time Stretching)"
    child = ob
    while child.parent is not None:
        parent = child.parent
        if child.parent_type != "OBJECT":
            return f"{child.name} is parented to a {child.parent_type.lower()}"
        if parent.type == "CURVE" and parent.data.use_path:
            return f"{parent.name} is a path (its children follow it)"
        why = _own_reason(parent)
        if why:
            return why
        child = parent
    return ""


def _curves(ob, path: str, size: int):
    """(curves, rows): the F-curves Blender evaluates on ob.path's components (not muted, with keys
    or modifiers)."""
    out, rows = [], []
    for i in range(size):
        fc = action_api.find_fcurve(ob, path, i)
        if fc is None or fc.mute:
            continue
        if len(fc.keyframe_points) or len(fc.modifiers):
            out.append(fc)
            rows.append(i)
    return out, rows


class _Channels:
    """An object's transform channels read once: the current values, and the F-curves (their keys
    read in bulk) of the animated components; evaluated at any frames without reading again."""

    def __init__(self, ob):
        mode = ob.rotation_mode
        self.mode = mode
        rot, k = rotation_modes.rotation_path(mode)
        dprop = rotation_modes.delta_rotation_prop(mode)
        props = [("location", 3), ("delta_location", 3), (rot, k), ("scale", 3), ("delta_scale", 3)]
        if dprop is not None:
            props.append((dprop, 4 if dprop.endswith("quaternion") else 3))
        self.props = {}
        for prop, size in props:
            current = np.array(getattr(ob, prop), dtype=np.float64).reshape(size)
            curves, rows = _curves(ob, prop, size)
            keyed = [fc for fc in curves if len(fc.keyframe_points)]
            arrays = key_io.fcurve_key_arrays(curves) if curves and len(keyed) == len(curves) else None
            self.props[prop] = (current, curves, rows, arrays)
        self.rot, self.dprop = rot, dprop

    def values(self, prop: str, frames) -> np.ndarray:
        """(size, M) the property at frames: its F-curves where animated, its current value elsewhere."""
        current, curves, rows, arrays = self.props[prop]
        out = np.repeat(current[:, None], len(frames), axis=1)
        if arrays is not None:
            out[rows] = sampling.sample_curves(curves, frames, arrays)
        else:  # a curve of modifiers only (a Generator): Blender's own evaluation
            for fc, r in zip(curves, rows, strict=True):
                out[r] = [fc.evaluate(f) for f in frames]
        return out

    def local_matrices(self, frames) -> np.ndarray:
        """(M, 4, 4) the object's matrix_basis at frames."""
        loc = self.values("location", frames) + self.values("delta_location", frames)
        rot = self.values(self.rot, frames)
        if self.mode == "QUATERNION":
            q = parent_chain.normalized_quats(rot.T)
        else:
            q = rotation_modes.quats_from_channels(rot, self.mode)
        if self.dprop is not None:
            q = rotkit.quat_mul(rotation_modes.delta_quat(self.mode, self.values(self.dprop, frames).T), q)
        scale = self.values("scale", frames) * self.values("delta_scale", frames)
        return parent_chain.local_matrices(loc, q, scale)


def local_matrices(ob, frames, cache=None) -> np.ndarray:
    """(M, 4, 4) ob's matrix_basis at frames, from its F-curves (no frame change); cache: as in
    parent_matrices (the keys are read once per object)."""
    cache = {} if cache is None else cache
    key = ("channels", ob.as_pointer())
    if key not in cache:
        cache[key] = _Channels(ob)
    return cache[key].local_matrices(np.asarray(frames, dtype=np.float64))


def _cached(kind: str, ob, frames, cache, compute) -> np.ndarray:
    """(M, 4, 4) matrices of ob at frames, computed (compute(frames)) only at the frames the cache
    does not hold yet: a bake asks for each target's keys and then its frames, which mostly overlap."""
    key = (kind, ob.as_pointer())
    have_f, have_m = cache.get(key, (np.empty(0), np.empty((0, 4, 4))))
    idx = np.searchsorted(have_f, frames)
    hit = idx < len(have_f)
    hit[hit] = have_f[idx[hit]] == frames[hit]
    if not hit.all():
        missing = np.unique(frames[~hit])
        all_f, all_m = np.concatenate([have_f, missing]), np.concatenate([have_m, compute(missing)])
        order = np.argsort(all_f, kind="stable")
        have_f, have_m = all_f[order], all_m[order]
        cache[key] = (have_f, have_m)
        idx = np.searchsorted(have_f, frames)
    return have_m[idx]


def _world_bulk(ob, frames, cache) -> np.ndarray:
    """(M, 4, 4) ob.matrix_world at frames, composed from the chain's F-curves."""
    def compute(fr):
        local = local_matrices(ob, fr, cache)
        if ob.parent is None:
            return local
        return _world_bulk(ob.parent, fr, cache) @ np.array(ob.matrix_parent_inverse, dtype=np.float64) @ local
    return _cached("bulk", ob, frames, cache, compute)


def _world_frame_set(ob, frames, cache) -> np.ndarray:
    """(M, 4, 4) ob.matrix_world at frames, per frame with scene.frame_set (the current frame is restored)."""
    def compute(fr):
        scene = bpy.context.scene
        keep = (scene.frame_current, scene.frame_subframe)
        out = np.empty((len(fr), 4, 4))
        try:
            for i, f in enumerate(fr):
                whole = math.floor(f)
                scene.frame_set(int(whole), subframe=float(f - whole))
                out[i] = ob.matrix_world  # row-major rows, no transpose
        finally:
            scene.frame_set(keep[0], subframe=keep[1])
        return out
    return _cached("frame_set", ob, frames, cache, compute)


def parent_matrices(ob, frames, cache=None) -> tuple[np.ndarray, str]:
    """((M, 4, 4) ob.parent's world matrix @ ob.matrix_parent_inverse at frames, why frame_set was
    used or ''). cache: a dict shared by the calls of one operation (children of one parent
    evaluate it once); the scene must not change between those calls."""
    frames = np.asarray(frames, dtype=np.float64)
    cache = {} if cache is None else cache
    why = why_frame_set(ob)
    above = _world_frame_set(ob.parent, frames, cache) if why else _world_bulk(ob.parent, frames, cache)
    return above @ np.array(ob.matrix_parent_inverse, dtype=np.float64), why
