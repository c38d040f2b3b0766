"""Convert animated rotations between modes by sampling the whole motion.

Changing rotation_mode in Blender does not convert the F-curves. This module
samples the source rotation channels over the animated range (every frame,
natively), converts to the new mode with continuity (quaternion hemispheres,
Euler without 360-degree or branch jumps), writes the new channels, removes
the old ones and sets rotation_mode. It reports the fidelity: the largest
angle between the original and the converted rotation over all frames.
"""

from dataclasses import dataclass

import bpy
import numpy as np

from ...blender import action_api, keys, poses, sampling, scenes
from ...core import conversion, rotation_modes
from ...core.conversion import MODES, ConvertError
from ...core.rotation_modes import channel_path, rotation_channel_paths
from ...core.targets import Target

__all__ = ["MODES", "ConvertError", "ConvertPlan", "convert_all_actions", "convert_targets", "lock_notes",
           "order_notes", "plan", "split_driven"]


@dataclass
class ConvertPlan:
    target: Target
    mode: str
    frames: np.ndarray  # frames that get keys
    values: np.ndarray  # (k, M) channel values in the new mode
    check_frames: np.ndarray  # every frame of the range, for the fidelity report
    original: np.ndarray  # (F, 4) original rotations at check_frames, delta rotation included
    interpolation: str  # LINEAR (every frame), BEZIER (sparser keys) or CONSTANT (stepped source)
    delta: np.ndarray  # (4,) the delta rotation Blender applies in the new mode
    worst_frame: float | None = None  # where the fidelity (the largest angle) is, once applied


_DELTA_PATHS = ("delta_rotation_euler", "delta_rotation_quaternion")


def plan(target: Target, mode: str, density="source", step: int = 1) -> ConvertPlan | None:
    """None when the target has no rotation animation (nothing to convert)."""
    if mode not in MODES:
        raise ConvertError(f"{target.label}: unknown rotation mode {mode!r}")
    ob, owner, path = target.ob, target.owner, target.path
    action = action_api.action_of(ob)
    if ob.library is not None or (action is not None and action.library is not None):
        raise ConvertError(f"{target.label}: linked library data cannot be changed")
    if action_api.find_fcurve(ob, channel_path(path, "rotation_mode"), 0) is not None:
        raise ConvertError(f"{target.label}: rotation_mode itself is animated; remove those keys first")
    if not path and any(action_api.find_fcurve(ob, d, i) is not None for d in _DELTA_PATHS for i in range(4)):
        raise ConvertError(f"{target.label}: its delta rotation is animated, which a conversion cannot carry over "
                           "(Blender applies delta_rotation_quaternion only in quaternion mode and "
                           "delta_rotation_euler only in Euler modes); remove those keys first")
    locked = action_api.locked_fcurves(ob, rotation_channel_paths(path))
    if locked:
        raise ConvertError(f"{target.label}: its F-curve(s) {', '.join(locked)} are locked; unlock them to convert")
    src_prop, k = rotation_modes.rotation_path(owner.rotation_mode)
    ad = ob.animation_data
    if ad is not None and any(d.data_path in rotation_channel_paths(path) for d in ad.drivers):
        raise ConvertError(f"{target.label}: its rotation is driven; remove the driver first")

    src_curves = [action_api.find_fcurve(ob, channel_path(path, src_prop), i) for i in range(k)]
    src_curves = [fc for fc in src_curves if fc is not None]
    if any(len(fc.modifiers) for fc in src_curves):
        raise ConvertError(f"{target.label}: its rotation F-curves have modifiers (e.g. Cycles or Noise), which a "
                           "conversion cannot carry over; apply or remove them first")
    linear = any(fc.extrapolation == "LINEAR" for fc in src_curves)
    extend = None
    # Stepped (CONSTANT) keys stay stepped: the held value between frames, as the source holds it.
    stepped = bool(src_curves) and all(keys.all_constant(fc) for fc in src_curves)
    if linear:
        # Linear extrapolation of one mode's channels is not that of another's: the motion
        # beyond the keys is sampled too, out to the scene's frame range.
        if density != "every":
            raise ConvertError(f"{target.label}: its rotation curves extrapolate linearly; convert them with "
                               "keys on every frame (the extrapolated motion is then keyed out to the scene range)")
        extend = scenes.frame_range(ob)  # over the scenes the object is in, not only the active one

    key_frames, every, src = sampling.sample_over_keys(ob, owner, path, src_prop, k,
                                                       lambda kf: conversion.every_frame(kf, extend))
    if len(key_frames) == 0:
        return None
    if not np.all(np.isfinite(src)):
        raise ConvertError(f"{target.label}: the rotation keys contain NaN or inf")
    # The motion Blender shows is the curves' values as its float32 properties hold them: at
    # large angles (a wheel at 5000 rad) that differs from the curve by more than the fidelity.
    src = src.astype(np.float32).astype(np.float64)
    if owner.rotation_mode == "QUATERNION" and np.any(~np.any(src, axis=0)):
        frame = every[np.flatnonzero(~np.any(src, axis=0))[0]]
        raise ConvertError(f"{target.label}: its quaternion is zero at frame {frame:g} (neighbouring keys q and -q "
                           "interpolate through zero, which Blender shows as a half turn); give neighbouring "
                           "keys the same sign first")
    d_dst = poses.target_delta_quat(target, mode)
    frames, interp = conversion.key_frames(density, key_frames, every, step, stepped)
    sel = slice(None) if frames is every else np.isin(every, frames)
    quats, values = conversion.convert_channels(src, owner.rotation_mode, mode,
                                                poses.target_delta_quat(target, owner.rotation_mode), d_dst, sel)
    return ConvertPlan(target, mode, frames, values, every, quats, interp, d_dst)


def apply(p: ConvertPlan) -> float:
    """Write the plan; returns the fidelity (largest angle, radians) over all frames."""
    ob, owner, path = p.target.ob, p.target.owner, p.target.path
    # The old channels go, and any old curves of the new ones (they are replaced); curves of a
    # third mode, which neither mode plays, stay as they are.
    for prop in {rotation_modes.rotation_path(owner.rotation_mode)[0], rotation_modes.rotation_path(p.mode)[0]}:
        for i in range(4):
            fc = action_api.find_fcurve(ob, channel_path(path, prop), i)
            if fc is not None:
                action_api.remove_fcurve(ob, fc)
    owner.rotation_mode = p.mode
    new_prop, _ = rotation_modes.rotation_path(owner.rotation_mode)
    group = rotation_modes.group_name(path, owner.name)
    for i, row in enumerate(p.values):
        fc = action_api.ensure_fcurve(ob, channel_path(path, new_prop), i, group=group)
        fc.extrapolation = "CONSTANT"
        if p.interpolation == "LINEAR":
            keys.write_linear_keys(fc, p.frames, row)
            continue
        new = keys.linear_keys(p.frames, row)
        if p.interpolation == "CONSTANT":
            new["interpolation"][:] = keys.INTERPOLATION_CONSTANT
        if p.interpolation == "BEZIER":
            auto = keys.handle_type_value("AUTO_CLAMPED")  # smooth, no overshoot at extremes
            new["interpolation"][:] = keys.INTERPOLATION_BEZIER
            new["handle_left_type"][:] = auto
            new["handle_right_type"][:] = auto
        keys.write_keys(fc, new)
    return fidelity(p)


def fidelity(p: ConvertPlan) -> float:
    ob, owner, path = p.target.ob, p.target.owner, p.target.path
    prop, k = rotation_modes.rotation_path(owner.rotation_mode)
    if p.interpolation == "LINEAR" and len(p.frames) == len(p.check_frames):
        # A key on every frame: Blender evaluates each frame to its key's stored (float32) value.
        now = p.values.astype(np.float32).astype(np.float64)
    else:
        now = sampling.sample_property(ob, owner, path, prop, k, p.check_frames)
    angle, i = conversion.worst(now, owner.rotation_mode, p.delta, p.original)
    p.worst_frame = float(p.check_frames[i])
    return angle


def lock_notes(targets, mode) -> list[str]:
    """Targets whose rotation locks (the lock buttons of the transform tools, which do not change
    the animation) will hold other channels once in `mode`: one note each, to be shown as a warning."""
    def used(owner, m):
        locks = [a for a, on in zip("XYZ", owner.lock_rotation, strict=True) if on]
        if m in ("QUATERNION", "AXIS_ANGLE") and owner.lock_rotations_4d and owner.lock_rotation_w:
            locks.insert(0, "W")
        return locks

    notes = []
    for t in targets:
        old, new = used(t.owner, t.owner.rotation_mode), used(t.owner, mode)
        if t.owner.rotation_mode == mode or not (old or new):
            continue
        notes.append(f"{t.label}: its rotation lock buttons ({', '.join(new or old)}) lock the {_mode_name(mode)} "
                     f"channels from now on, which are not the axes they locked in {_mode_name(t.owner.rotation_mode)}"
                     " (the animation is kept as it was); check them in the Transform panel")
    return notes


def _mode_name(mode: str) -> str:
    return {"QUATERNION": "Quaternion", "AXIS_ANGLE": "Axis Angle"}.get(mode, f"{mode} Euler")


_ORDER_PROPS = {"LIMIT_ROTATION": ("euler_order",), "COPY_ROTATION": ("euler_order",),
                "TRANSFORM": ("from_rotation_mode", "to_euler_order")}


def order_notes(targets, mode) -> list[str]:
    """Targets whose rotation something reads in the target's own rotation order (an Euler order
    'Default'/'Auto' of its constraints, a driver's Transform Channel in Auto Euler, a driver reading
    the rotation channels themselves): a conversion keeps the motion but changes what those read.
    One note each, to be shown as a warning."""
    notes = []
    # Every driver variable target in the file, once: (where, variable type, target).
    reads = [(f"driver {idb.name}:{drv.data_path}", var.type, tg)
             for idb in (*bpy.data.objects, *bpy.data.shape_keys, *bpy.data.materials, *bpy.data.meshes)
             if getattr(idb, "animation_data", None) is not None for drv in idb.animation_data.drivers
             for var in drv.driver.variables for tg in var.targets if tg.id is not None]
    for t in targets:
        if t.owner.rotation_mode == mode:
            continue
        readers = [f"constraint '{c.name}'" for c in getattr(t.owner, "constraints", ())
                   if not c.mute and any(getattr(c, a, None) == "AUTO" for a in _ORDER_PROPS.get(c.type, ()))]
        prefix = channel_path(t.path, "rotation_")
        bone = t.owner.name if t.path else ""
        for where, kind, tg in reads:
            if tg.id != t.ob:
                continue
            if kind == "TRANSFORMS" and tg.transform_type.startswith("ROT") and tg.rotation_mode == "AUTO" and \
                    (tg.bone_target or "") == bone:
                readers.append(where)
            elif kind == "SINGLE_PROP" and tg.data_path.startswith(prefix):
                readers.append(where)
        if readers:
            notes.append(f"{t.label}: {', '.join(sorted(set(readers)))} read(s) its rotation in its own rotation "
                         f"order or channels, which become {mode}'s: the motion is kept, what they read is not; "
                         "check them")
    return notes


def driven_rotation(target: Target) -> str:
    """'rotation_euler[1], ...' of the target's rotation channels that a driver sets, or ''."""
    ad = target.ob.animation_data
    if ad is None:
        return ""
    paths = rotation_channel_paths(target.path)
    return ", ".join(f"{d.data_path.rsplit('.', 1)[-1]}[{d.array_index}]" for d in ad.drivers if d.data_path in paths)


def split_driven(targets, skipped=None):
    """(targets to convert, {label: why}): targets whose rotation a driver sets (Rigify's helper bones) are
    taken out (a conversion would change what the driver writes into), and listed; skipped: a dict to
    add them to."""
    skipped = {} if skipped is None else skipped
    keep = []
    for t in targets:
        why = driven_rotation(t)
        if why:
            skipped[t.label] = f"its rotation is driven ({why})"
        else:
            keep.append(t)
    return keep, skipped


def convert_targets(targets, mode, density="source", step=1, worst_frames=None):
    """Plan all, then apply all: returns ({label: fidelity}, errors); nothing changes on any error.
    (split_driven first takes out targets whose rotation is driven, which plan refuses.)
    worst_frames: a dict to fill with {label: the frame of its largest difference}."""
    c, errors = plan_targets(targets, mode, density, step)
    if errors:
        return {}, errors
    return apply_conversion(c, mode, worst_frames), []


@dataclass
class Conversion:
    """Everything one conversion of some targets will write (plan_targets), nothing written yet."""

    targets: list
    plans: list  # ConvertPlan of the animated targets
    unanimated: list  # targets with no rotation keys: the mode only, their rotation kept
    twins: dict  # {id(target): the target it shares its rotation curves with}


def plan_targets(targets, mode, density="source", step=1):
    """(Conversion, errors): the conversion of targets, planned; None and the errors if any is refused."""
    errors = action_api.shared_action_errors(targets)
    errors += action_api.played_by_nla_errors(targets)
    twins = _same_curves(targets, mode, errors)
    for t in targets:
        strips = action_api.nla_strips_on(t.ob, rotation_channel_paths(t.path))
        if strips:
            errors.append(f"{t.label}: its rotation is also animated by NLA strips ({', '.join(strips)}), whose "
                          "curves a mode change would silence; convert all its actions (All Actions, "
                          "--all-actions), bake the NLA into one action first (Object > Animation > Bake "
                          "Action), or remove the strips")
    if errors:
        return None, errors
    plans = []
    for t in targets:
        if id(t) in twins:
            continue  # its curves are another target's: converted once, with that one
        try:
            p = plan(t, mode, density, step)
        except ValueError as err:
            errors.append(str(err) if isinstance(err, ConvertError) else f"{t.label}: {err}")
            continue
        if p is not None:
            plans.append(p)
    if errors:
        return None, errors
    planned = {id(p.target) for p in plans}
    for key in [k for k, first in twins.items() if id(first) not in planned]:
        del twins[key]  # the shared curves hold no rotation: each keeps its own static rotation
    unanimated = [t for t in targets if id(t) not in twins and id(t) not in planned]
    for t in unanimated:
        stale = _curves_of(t, rotation_modes.rotation_path(mode)[0])
        if t.owner.rotation_mode != mode and stale:
            errors.append(f"{t.label}: it has F-curves of {stale} that its mode ({t.owner.rotation_mode}) ignores; in "
                          f"{mode} they would play instead of its rotation: remove them first")
    if errors:
        return None, errors
    return Conversion(targets, plans, unanimated, twins), []


def apply_conversion(c: Conversion, mode, worst_frames=None) -> dict:
    """Write a planned conversion; returns {label: fidelity (radians)}."""
    # No rotation keys: just the mode, with the current rotation kept (all worked out before any is set).
    static = [(t, _static_channels(t, mode)) for t in c.unanimated if t.owner.rotation_mode != mode]
    for t, new in static:
        t.owner.rotation_mode = mode
        setattr(t.owner, rotation_modes.rotation_path(t.owner.rotation_mode)[0], new)
    fidelity = {p.target.label: apply(p) for p in c.plans}
    if worst_frames is not None:
        worst_frames.update((p.target.label, p.worst_frame) for p in c.plans)
    for t in c.targets:  # the same curves as another target, converted with it: the mode follows
        first = c.twins.get(id(t))
        if first is not None:
            t.owner.rotation_mode = mode
            if first.label in fidelity:
                fidelity[t.label] = fidelity[first.label]
    return fidelity


def convert_all_actions(targets, mode, density="source", step=1, worst_frames=None):
    """Convert every action the targets' objects play, like Rigify's 'all actions': the active one and
    those of their NLA strips. Each action is planned with the targets in their modes as they are now,
    then all are written; returns ({'label [action]': fidelity}, errors), nothing changed on any error.
    The active actions (and slots) and the NLA tracks' mute states are as they were afterwards."""
    objects = list({id(t.ob): t.ob for t in targets}.values())
    modes = {id(t): t.owner.rotation_mode for t in targets}
    saved = [action_api.playback_state(ob) for ob in objects]
    uses = action_api.actions_played(objects)  # [(action, [(object, slot)])]
    planned, errors, fidelity = [], [], {}
    try:
        action_api.mute_nla(objects)
        for action, users in uses:
            group = [t for t in targets if any(t.ob == ob for ob, _ in users)]
            action_api.assign(users, action)
            for t in group:
                t.owner.rotation_mode = modes[id(t)]
            c, errs = plan_targets(group, mode, density, step)
            errors += [f"{e} (action '{action.name}')" for e in errs]
            planned.append((action, users, c))
        if errors:
            return {}, errors
        for action, users, c in planned:
            action_api.assign(users, action)
            for t in c.targets:
                t.owner.rotation_mode = modes[id(t)]
            frames = {}
            got = apply_conversion(c, mode, frames)
            fidelity.update((f"{label} [{action.name}]", f) for label, f in got.items())
            if worst_frames is not None:
                worst_frames.update((f"{label} [{action.name}]", f) for label, f in frames.items())
        for t in targets:
            t.owner.rotation_mode = mode
    finally:
        if errors:
            for t in targets:
                t.owner.rotation_mode = modes[id(t)]
        for state in saved:
            action_api.restore_playback(state)
    return fidelity, []


def _curves_of(t: Target, prop: str) -> str:
    """'prop[i], ...' of t's F-curves of `prop` (empty when it has none)."""
    found = [i for i in range(4) if action_api.find_fcurve(t.ob, channel_path(t.path, prop), i) is not None]
    return ", ".join(f"{prop}[{i}]" for i in found)


def _static_channels(t: Target, mode: str) -> np.ndarray:
    """The current rotation's channels in the new mode, from the channels (not matrix_basis: with a
    negative scale Blender would split the mirror into another scale and a half turn)."""
    owner = t.owner
    prop, _ = rotation_modes.rotation_path(owner.rotation_mode)
    d_src, d_dst = poses.target_delta_quat(t, owner.rotation_mode), poses.target_delta_quat(t, mode)
    return conversion.static_channels(getattr(owner, prop), owner.rotation_mode, mode, d_src, d_dst)


def _same_curves(targets, mode, errors) -> dict:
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
