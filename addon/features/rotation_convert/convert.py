"""Convert animated rotations between modes by sampling the whole motion.

Changing rotation_mode in Blender does not convert the F-curves. This module
samples the source rotation channels over the animated range (every frame,
natively), converts to the new mode with continuity (quaternion hemispheres,
Euler without 360-degree or branch jumps), writes the new channels, removes
the old ones and sets rotation_mode. It reports the fidelity: the largest
angle between the original and the converted rotation over all frames.
"""

from dataclasses import dataclass

import numpy as np

from ...blender import action_api, keys, poses, sampling, scenes
from ...core import conversion, fitting, rotation_modes
from ...core.conversion import MODES, ConvertError
from ...core.rotation_modes import channel_path, rotation_channel_paths
from ...core.targets import Target
from . import pipeline
from .notes import driven_rotation, lock_notes, order_notes, split_driven  # noqa: F401 (the API)
from .shared import curves_of as _curves_of
from .shared import same_curves as _same_curves
from .shared import static_channels as _static_channels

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
    # Fitted handles (handles="fitted"): (k, K, 2) (frame, value) per key.
    handle_left: np.ndarray | None = None
    handle_right: np.ndarray | None = None
    # (The sub-frame check's samples and original rotations stay with the planning: a plan keeps only what
    # apply writes, so each target's few MB of them are freed, and their memory reused, target by target.)
    whole_frame: float | None = None  # the largest angle at whole frames (radians), once applied
    subframe: float | None = None  # ... at the sub-frame samples (the fidelity), once applied
    subframe_keys: int = 0  # keys between whole frames (where a frame's curve strayed from the source)
    aligned: np.ndarray | None = None  # (k, K) bool: the key's slopes agree on both sides (ALIGNED handles)
    # Fitted handles from the keys' slopes instead ((left, right), each (k, K)): fitting.fitted_handles of them,
    # made per curve as it is written.
    slopes: tuple | None = None


HANDLES = ("fitted", "auto")  # fitted to the source motion; "auto": AUTO_CLAMPED / LINEAR keys (before issue 20)
DEFAULT_TOLERANCE = np.radians(0.01)  # --keys source / adaptive: the sub-frame angle tolerance (radians)


_DELTA_PATHS = ("delta_rotation_euler", "delta_rotation_quaternion")


def plan(target: Target, mode: str, density="source", step: int = 1, handles: str = "fitted",
         tolerance: float = DEFAULT_TOLERANCE, pool=None) -> ConvertPlan | None:
    """None when the target has no rotation animation (nothing to convert). pool: a thread pool
    (concurrent.futures) for the native pass of a fitted plan: then its plan may come back pipeline.Pending
    (plan_targets finishes it).

    handles "fitted": Bezier keys whose handles follow the source motion between the keys (its angular
    velocity at each key in the new channels), the new channels continuous along sub-frame samples;
    density "source" / "adaptive" add the fewest keys that keep `tolerance` (radians) between frames.
    "auto": the conversion as it was before (LINEAR keys every frame, AUTO_CLAMPED handles otherwise)."""
    if handles not in HANDLES:
        raise ConvertError(f"{target.label}: unknown handles {handles!r} (one of {', '.join(HANDLES)})")
    if handles == "auto" and density == "adaptive":
        raise ConvertError(f"{target.label}: adaptive keys need fitted handles")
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

    if handles == "fitted":
        found = sampling.source_curves(ob, owner, path, src_prop, k)
        if found is None:
            return None
        return _plan_fitted(target, mode, density, step, tolerance, found, extend, stepped, pool)
    key_frames, sampled, src = sampling.sample_over_keys(ob, owner, path, src_prop, k,
                                                         lambda kf: conversion.every_frame(kf, extend))
    if len(key_frames) == 0:
        return None
    every = sampled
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


def _plan_fitted(target, mode, density, step, tolerance, found, extend, stepped, pool=None):
    """The fitted plan (ConvertPlan), or with a thread pool a pipeline.Pending one whose native pass runs there."""
    owner = target.owner
    key_frames, arrays, rows, held, native = found
    every = conversion.every_frame(key_frames, extend)
    at = np.minimum(np.searchsorted(key_frames, every), len(key_frames) - 1)
    kinks = key_frames[at] == every  # the frames that are source keys (both ascending)
    d_dst = poses.target_delta_quat(target, mode)
    d_src = poses.target_delta_quat(target, owner.rotation_mode)
    job = None
    if native and np.all(np.isfinite(held)):
        # One native pass: the source sampled on the sub-frame grid, converted, its slopes, the check (on a
        # worker thread when there is a pool: it needs no Blender data, and releases the GIL).
        args = (arrays, rows, held, every, kinks, owner.rotation_mode, mode, d_src, d_dst)
        check = density == "every" and not stepped
        job = pipeline.job(pool, fitting.convert_fitted_curves, *args, check=check)
    rest = (target, mode, density, step, tolerance, found, stepped, every, kinks, d_src, d_dst, job)
    return pipeline.Pending(lambda: _finish_fitted(*rest)) if pool is not None else _finish_fitted(*rest)


def _finish_fitted(target, mode, density, step, tolerance, found, stepped, every, kinks, d_src, d_dst, job):
    owner = target.owner
    key_frames, arrays, rows, held, native = found
    fs = None
    if job is not None:
        try:
            fs, grid = job.result()
        except ValueError:
            fs = None  # a zero quaternion, NaN: sampled below, where the checks name the problem and the frame
    if fs is None:
        grid = fitting.subframe_grid(every, kinks=kinks)
        src = sampling.sample_property(target.ob, owner, target.path,
                                       *rotation_modes.rotation_path(owner.rotation_mode), grid.times)
        if not np.all(np.isfinite(src)):
            raise ConvertError(f"{target.label}: the rotation keys contain NaN or inf")
        if owner.rotation_mode == "QUATERNION" and np.any(~np.any(fitting.round32(src), axis=0)):
            frame = grid.times[np.flatnonzero(~np.any(fitting.round32(src), axis=0))[0]]
            raise ConvertError(f"{target.label}: its quaternion is zero at frame {frame:g} (neighbouring keys q and -q "
                               "interpolate through zero, which Blender shows as a half turn); give neighbouring "
                               "keys the same sign first")
        fs = fitting.convert_fitted(src, grid, owner.rotation_mode, mode, d_src, d_dst)
    if stepped:  # stepped keys stay stepped: the held value at the source keys (and every frame, if asked)
        sel = np.ones(len(every), bool) if density == "every" else np.isin(every, key_frames)
        p = ConvertPlan(target, mode, every[sel], fs.values[:, sel], every, None, "CONSTANT", d_dst)
        now = fitting.evaluate_curves(fitting.curve_arrays(p.frames, p.values, interpolation="CONSTANT"),
                                      grid.check_times)
        angles = fitting.angles_to(now, mode, d_dst, fs.original)
        i = int(np.argmax(angles))
        p.subframe, p.whole_frame, p.worst_frame = float(angles[i]), float(angles[grid.whole].max()), \
            float(grid.check_times[i])
        return p
    ob, path = target.ob, target.path
    src_prop, k = rotation_modes.rotation_path(owner.rotation_mode)
    if fs.dense is None:  # the native pass: its curves as read
        sample = sampling.source_sampler(arrays, rows, held)
    else:
        sample = lambda t: sampling.sample_property(ob, owner, path, src_prop, k, t)  # noqa: E731
    more = fitting.SourceSampler(sample, grid, fs.dense, owner.rotation_mode, mode, d_src, d_dst, keys=fs.values)
    fk = fitting.choose_keys(density, key_frames, every, fs, grid, mode, d_dst, tolerance, step, more)
    # Copies made here (the main thread's memory, reused from one conversion to the next) of what the plan
    # keeps until apply; the native pass's arrays (a worker thread's, whose memory glibc gives back to the
    # system once freed) then go with the planning.
    return ConvertPlan(target, mode, fk.frames.copy(), fk.values.copy(), every, None, "BEZIER", d_dst,
                       slopes=(fk.left.copy(), fk.right.copy()),
                       subframe_keys=fk.subframe_keys, subframe=fk.subframe,
                       whole_frame=fk.whole_frame, worst_frame=fk.worst_time, aligned=fk.left == fk.right)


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
    reach = None  # fitted handles' reach in time (fitting.handle_reach), once for all the curves
    for i, row in enumerate(p.values):
        fc = action_api.ensure_fcurve(ob, channel_path(path, new_prop), i, group=group)
        fc.extrapolation = "CONSTANT"
        if p.slopes is not None:
            if reach is None:
                reach = fitting.handle_reach(p.frames)
            keys.write_bezier_vec(fc, fitting.bezier_vec(p.frames, row, p.slopes[0][i], p.slopes[1][i], *reach),
                                  p.aligned[i])
            continue
        if p.handle_left is not None:
            keys.write_bezier_keys(fc, p.frames, row, p.handle_left[i], p.handle_right[i], p.aligned[i])
            continue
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
    if p.subframe is not None:  # fitted
        # Measured when planned: the new curves (as Blender stores and evaluates them: Hermite segments in
        # time) at every sub-frame sample (SUBFRAMES a frame, and as many in each key interval under a frame).
        return p.subframe
    if p.interpolation == "LINEAR" and len(p.frames) == len(p.check_frames):
        # A key on every frame: Blender evaluates each frame to its key's stored (float32) value.
        now = p.values.astype(np.float32).astype(np.float64)
    else:
        now = sampling.sample_property(ob, owner, path, prop, k, p.check_frames)
    angle, i = conversion.worst(now, owner.rotation_mode, p.delta, p.original)
    p.worst_frame = float(p.check_frames[i])
    return angle


def convert_targets(targets, mode, density="source", step=1, worst_frames=None, handles="fitted",
                    tolerance=DEFAULT_TOLERANCE, details=None):
    """Plan all, then apply all: returns ({label: fidelity}, errors); nothing changes on any error.
    (split_driven first takes out targets whose rotation is driven, which plan refuses.)
    worst_frames: a dict to fill with {label: the frame of its largest difference}; details: a dict to
    fill with {label: {keys, whole_frame_rad, subframe_rad}} (plan's handles, tolerance)."""
    c, errors = plan_targets(targets, mode, density, step, handles, tolerance)
    if errors:
        return {}, errors
    return apply_conversion(c, mode, worst_frames, details), []


@dataclass
class Conversion:
    """Everything one conversion of some targets will write (plan_targets), nothing written yet."""

    targets: list
    plans: list  # ConvertPlan of the animated targets
    unanimated: list  # targets with no rotation keys: the mode only, their rotation kept
    twins: dict  # {id(target): the target it shares its rotation curves with}


def plan_targets(targets, mode, density="source", step=1, handles="fitted", tolerance=DEFAULT_TOLERANCE):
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
    # Fitted plans: each target's native pass on a worker thread (pipeline.plan_in_order).
    def on_error(t, err):
        errors.append(str(err) if isinstance(err, ConvertError) else f"{t.label}: {err}")

    plans = pipeline.plan_in_order([t for t in targets if id(t) not in twins],  # twins: converted with the first
                                   lambda t, pool: plan(t, mode, density, step, handles, tolerance, pool),
                                   on_error, threaded=handles == "fitted")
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


def apply_conversion(c: Conversion, mode, worst_frames=None, details=None) -> dict:
    """Write a planned conversion; returns {label: fidelity (radians)}."""
    # No rotation keys: just the mode, with the current rotation kept (all worked out before any is set).
    static = [(t, _static_channels(t, mode)) for t in c.unanimated if t.owner.rotation_mode != mode]
    for t, new in static:
        t.owner.rotation_mode = mode
        setattr(t.owner, rotation_modes.rotation_path(t.owner.rotation_mode)[0], new)
    fidelity = {p.target.label: apply(p) for p in c.plans}
    if worst_frames is not None:
        worst_frames.update((p.target.label, p.worst_frame) for p in c.plans)
    if details is not None:
        details.update((p.target.label, _details(p)) for p in c.plans)
    for t in c.targets:  # the same curves as another target, converted with it: the mode follows
        first = c.twins.get(id(t))
        if first is not None:
            t.owner.rotation_mode = mode
            if first.label in fidelity:
                fidelity[t.label] = fidelity[first.label]
    return fidelity


def convert_all_actions(targets, mode, density="source", step=1, worst_frames=None, handles="fitted",
                        tolerance=DEFAULT_TOLERANCE, details=None):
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
            c, errs = plan_targets(group, mode, density, step, handles, tolerance)
            errors += [f"{e} (action '{action.name}')" for e in errs]
            planned.append((action, users, c))
        if errors:
            return {}, errors
        for action, users, c in planned:
            action_api.assign(users, action)
            for t in c.targets:
                t.owner.rotation_mode = modes[id(t)]
            frames, more = {}, {}
            got = apply_conversion(c, mode, frames, more)
            fidelity.update((f"{label} [{action.name}]", f) for label, f in got.items())
            if details is not None:
                details.update((f"{label} [{action.name}]", d) for label, d in more.items())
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


def _details(p: ConvertPlan) -> dict:
    """What a record says of one applied plan: its keys per channel, and the largest angles from the
    original at whole frames and between them (radians; None where not measured: handles "auto")."""
    return {"keys": int(len(p.frames)), "subframe_keys": p.subframe_keys, "whole_frame_rad": p.whole_frame,
            "subframe_rad": p.subframe,
            "worst_frame": p.worst_frame}
