"""Fix Euler Discontinuities: every Euler rotation of the targets sampled per frame, filtered, and
written back with the fewest new keys (core/euler_filter.py says how), then measured: the largest
angle between the source and the result rotation at every sampled frame and between frames.
"""

from dataclasses import dataclass, field

import numpy as np

import rotkit

from ...blender import action_api, euler_keys, sampling
from ...blender import keys as key_io
from ...core import euler_filter as core
from ...core.euler_filter import EulerFilterError
from ...core.rotation_modes import EULER_ORDERS, channel_path, group_name, rotation_channel_paths
from ...core.targets import Target

__all__ = ["EulerFilterError", "FilterPlan", "FilterResult", "apply", "filter_targets", "plan"]


@dataclass
class FilterPlan:
    target: Target
    order: str
    frames: np.ndarray  # (n,) the samples: every whole frame of the keyed range, and every key
    source: np.ndarray  # (n, 3) the source angles there
    filtered: np.ndarray  # (n, 3) the filtered angles
    flips: int  # discontinuities removed
    channels: list  # [(index, ChannelPlan)] of the channels that change
    between: np.ndarray  # times between samples for the sub-frame check: next to every change, outside the
    # discontinuities (core.changed_intervals)
    between_source: np.ndarray  # (m, 3) the source angles there
    discontinuities: int  # intervals (frames[s], frames[s + 1]) left out of the sub-frame check


@dataclass
class FilterResult:
    label: str
    flips: int
    keys_added: int
    curves_created: int
    worst_frame_rad: float  # the largest angle between source and result at the samples
    worst_between_rad: float  # ... between them (outside the discontinuities)
    worst_at: float | None = None  # the frame (or time) of the larger of the two
    notes: list = field(default_factory=list)


def _curves(target: Target):
    return [action_api.find_fcurve(target.ob, channel_path(target.path, "rotation_euler"), i) for i in range(3)]


def _sample(owner, animated, frames, arrays=None) -> np.ndarray:
    """(n, 3) rotation_euler at frames: the animated channels [(index, fc)] from their curves (arrays: their
    fcurve_key_arrays, read once), the others held at the owner's current value."""
    out = np.repeat(np.array(owner.rotation_euler, dtype=np.float64)[None, :], len(frames), axis=0)
    if len(frames):
        out[:, [i for i, _ in animated]] = sampling.sample_curves([fc for _, fc in animated], frames, arrays).T
    return out


def _channel_keys(arrays, k: int) -> dict:
    """Curve k's keys out of concatenated fcurve_key_arrays, as core.euler_filter.plan_channel takes them."""
    start = int(np.sum(arrays["key_counts"][:k]))
    span = slice(start, start + int(arrays["key_counts"][k]))
    return {name: np.array(arrays[name][span]) for name in ("co", "handle_left", "handle_right", "interpolation")}


def check(target: Target, curves=None) -> str | None:
    """Why the target's Euler curves cannot be filtered (a message naming it), or None (curves: _curves's)."""
    ob, path = target.ob, target.path
    action = action_api.action_of(ob)
    if ob.library is not None or (action is not None and action.library is not None):
        return f"{target.label}: linked library data cannot be changed"
    locked = action_api.locked_fcurves(ob, rotation_channel_paths(path))
    if locked:
        return f"{target.label}: its F-curve(s) {', '.join(locked)} are locked; unlock them to filter"
    ad = ob.animation_data
    if ad is not None and any(d.data_path == channel_path(path, "rotation_euler") for d in ad.drivers):
        return f"{target.label}: its rotation is driven; the driver, not the curves, sets it"
    for i, fc in enumerate(curves if curves is not None else _curves(target)):
        if fc is None:
            continue
        name = f"rotation_euler[{i}]"
        if len(fc.modifiers):
            return (f"{target.label}: its F-curve {name} has modifiers (e.g. Cycles or Noise); apply or remove "
                    "them first")
        if fc.mute:
            return f"{target.label}: its F-curve {name} is muted; unmute or delete it first"
        if fc.extrapolation != "CONSTANT" and len(fc.keyframe_points):
            return (f"{target.label}: its F-curve {name} extrapolates linearly, which keys cannot carry to another "
                    "Euler set; set Channel > Extrapolation Mode > Constant first")
    return None


def plan(target: Target, per_frame: int = 8) -> FilterPlan | None:
    """The filter of one target's Euler curves, nothing written; None when it has no Euler rotation keys.
    per_frame: samples per frame interval for the sub-frame check (1: none)."""
    owner = target.owner
    if owner.rotation_mode not in EULER_ORDERS:
        return None
    curves = _curves(target)
    animated = [(i, fc) for i, fc in enumerate(curves) if fc is not None and len(fc.keyframe_points)]
    if not animated:
        return None
    why = check(target, curves)
    if why:
        raise EulerFilterError(why)
    arrays = key_io.fcurve_key_arrays([fc for _, fc in animated])  # read once: planned and sampled from
    read = {i: _channel_keys(arrays, k) for k, (i, _) in enumerate(animated)}
    for i, k in read.items():
        if not np.all(np.isfinite(k["co"])):
            raise EulerFilterError(f"{target.label}: its F-curve rotation_euler[{i}] has a NaN or inf key")
    frames = core.sample_frames([k["co"][:, 0] for k in read.values()])
    order = owner.rotation_mode
    source = _sample(owner, animated, frames, arrays)
    filtered, flips, alternate = rotkit.euler_filter(source, order)
    a, b = core.channel_maps(source, filtered, alternate, order)
    current = list(owner.rotation_euler)
    channels = []
    for i in range(3):
        label = f"{target.label} rotation_euler[{i}]"
        p = core.plan_channel(read.get(i), current[i], frames, a[:, i], b[:, i], label)
        if p is not None:
            channels.append((i, p))
    skip = core.boundaries(a, b)
    # Between frames, where the curves may differ from their source's image (core.changed_intervals).
    between = core.subframes(frames, per_frame, skip, core.changed_intervals(frames, [cp for _, cp in channels]))
    between_source = _sample(owner, animated, between, arrays)
    return FilterPlan(target, order, frames, source, filtered, int(flips), channels, between, between_source,
                      len(skip))


def apply(p: FilterPlan) -> FilterResult:
    """Write the plan, then measure the result against the source."""
    t = p.target
    path = channel_path(t.path, "rotation_euler")
    created = 0
    for i, cp in p.channels:
        fc = action_api.find_fcurve(t.ob, path, i)
        if fc is None:
            fc = action_api.ensure_fcurve(t.ob, path, i, group=group_name(t.path, t.owner.name))
            fc.extrapolation = "CONSTANT"
            created += 1
        euler_keys.write_channel(fc, cp)
    animated = [(i, fc) for i, fc in enumerate(_curves(t)) if fc is not None and len(fc.keyframe_points)]
    arrays = key_io.fcurve_key_arrays([fc for _, fc in animated])
    worst_f, i_f = core.worst_angle(p.source, _sample(t.owner, animated, p.frames, arrays), p.order)
    worst_b, i_b = 0.0, -1
    if len(p.between):
        worst_b, i_b = core.worst_angle(p.between_source, _sample(t.owner, animated, p.between, arrays), p.order)
    at = float(p.frames[i_f]) if worst_f >= worst_b else float(p.between[i_b])
    added = sum(cp.added for _, cp in p.channels)
    return FilterResult(t.label, p.flips, added, created, worst_f, worst_b, at)


def filter_targets(targets, per_frame: int = 8):
    """Plan all, then write all: ([FilterResult] of the targets that changed, [unchanged labels],
    [skipped: 'label: why'], errors). Nothing is written on any error. Targets in a non-Euler
    rotation mode, or without Euler keys, are skipped; pose bones sharing curves are filtered once."""
    errors, skipped, plans, unchanged, seen = [], [], [], [], set()
    for t in targets:
        curves_id = action_api.curves_key(t)
        if curves_id is not None and curves_id in seen:
            continue
        if curves_id is not None:
            seen.add(curves_id)
        if t.owner.rotation_mode not in EULER_ORDERS:
            skipped.append(f"{t.label}: rotation mode {t.owner.rotation_mode} (not Euler)")
            continue
        try:
            p = plan(t, per_frame)
        except ValueError as err:
            errors.append(str(err) if isinstance(err, EulerFilterError) else f"{t.label}: {err}")
            continue
        if p is None:
            skipped.append(f"{t.label}: no rotation_euler keys")
        elif not p.channels:
            unchanged.append(t.label)
        else:
            plans.append(p)
    if errors:
        return [], [], skipped, errors
    return [apply(p) for p in plans], unchanged, skipped, []
