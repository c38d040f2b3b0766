"""Fix Euler Discontinuities: every Euler rotation of the targets sampled per frame, filtered, and
written back with the fewest new keys (core/euler_filter.py says how), then measured: the largest
angle between the source and the result rotation at every sampled frame and between frames.

The targets are planned and measured together: their keys read in one pass, the targets that share
sample frames and order sampled, filtered and compared in one native call each (an armature's bones
keyed on the same frames are one such set), and only the channels the filter changes planned one by one.
"""

from dataclasses import dataclass, field

import numpy as np

import rotkit

from ...blender import action_api, euler_keys
from ...core import euler_filter as core
from ...core.euler_filter import EulerFilterError
from ...core.rotation_modes import EULER_ORDERS, channel_path, group_name, rotation_channel_paths
from ...core.targets import Target
from . import batch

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


def _curves(target: Target, index=None):
    """The target's rotation_euler F-curves [x, y, z] (None where missing); index: batch.curve_index's."""
    path = channel_path(target.path, "rotation_euler")
    if index is not None:
        return [index.get((path, i)) for i in range(3)]
    curves = action_api.fcurves(target.ob)
    if curves is None:
        return [None, None, None]
    return [curves.find(path, index=i) for i in range(3)]


def _animated(curves):
    return [(i, fc) for i, fc in enumerate(curves) if fc is not None and len(fc.keyframe_points)]


def check(target: Target, curves=None, index=None) -> str | None:
    """Why the target's Euler curves cannot be filtered (a message naming it), or None (curves: _curves's;
    index: batch.curve_index's)."""
    ob, path = target.ob, target.path
    action = action_api.action_of(ob)
    if ob.library is not None or (action is not None and action.library is not None):
        return f"{target.label}: linked library data cannot be changed"
    if index is None:
        locked = action_api.locked_fcurves(ob, rotation_channel_paths(path))
    else:  # as locked_fcurves lists them
        found = (index.get((p, i)) for p in sorted(rotation_channel_paths(path)) for i in range(4))
        locked = [f"{fc.data_path}[{fc.array_index}]" for fc in found if fc is not None and fc.lock]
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


@dataclass
class _Prepared:
    target: Target
    order: str
    rows: list  # the animated channels (indices 0..2)
    ids: list  # their curves' indices in the batch.CurveKeys
    held: np.ndarray  # (3,) the owner's current rotation_euler
    frames: np.ndarray = None


def _plan_all(targets, per_frame: int):
    """plan() of many targets, the work shared: [FilterPlan, None (no Euler keys) or EulerFilterError]."""
    out, prepared, flat, indices = [None] * len(targets), [], [], {}
    for n, t in enumerate(targets):
        owner = t.owner
        if owner.rotation_mode not in EULER_ORDERS:
            continue
        index = batch.curve_index(t.ob, indices)
        curves = _curves(t, index)
        animated = _animated(curves)
        if not animated:
            continue
        why = check(t, curves, index)
        if why:
            out[n] = EulerFilterError(why)
            continue
        ids = list(range(len(flat), len(flat) + len(animated)))
        flat.extend(fc for _, fc in animated)
        prepared.append((n, _Prepared(t, owner.rotation_mode, [i for i, _ in animated], ids,
                                      np.array(owner.rotation_euler, dtype=np.float64))))
    if not prepared:
        return out
    keys = batch.CurveKeys(flat)  # read once: planned and sampled from
    bad = keys.nonfinite()
    groups = {}  # (order, frames) -> [(n, _Prepared)]: sampled, filtered and mapped together
    for n, p in prepared:
        hit = [i for i, c in zip(p.rows, p.ids, strict=True) if bad[c]]
        if hit:
            out[n] = EulerFilterError(f"{p.target.label}: its F-curve rotation_euler[{hit[0]}] has a NaN or inf key")
            continue
        p.frames = core.sample_frames([keys.frames(c) for c in p.ids])
        groups.setdefault((p.order, len(p.frames), p.frames.tobytes()), []).append((n, p))
    for (order, _, _), members in groups.items():
        try:
            _plan_group(order, members, keys, per_frame, out)
        except ValueError:
            if len(members) == 1:
                raise
            for member in members:  # one by one, so that the error names its target
                try:
                    _plan_group(order, [member], keys, per_frame, out)
                except ValueError as err:
                    out[member[0]] = err
    return out


def _plan_group(order, members, keys, per_frame, out):
    """Plan targets [(n, _Prepared)] of one order sampled at the same frames, into out[n]."""
    frames = members[0][1].frames
    values = keys.sample([c for _, p in members for c in p.ids], frames)
    source, row = np.empty((len(members), len(frames), 3)), 0
    for m, (_, p) in enumerate(members):
        source[m] = batch.angles(p.held, p.rows, values[row:row + len(p.ids)])
        row += len(p.ids)
    filtered, flips, alternate = rotkit.euler_filter(source, order)
    alternate = alternate.astype(bool)
    # The targets the filter moves: the others keep every angle (no other set, no whole turn anywhere).
    moved = np.flatnonzero(alternate.any(axis=1) | np.any(filtered != source, axis=(1, 2)))
    maps = {}
    if len(moved):  # their maps per sample and channel, and where they change, in one go
        a, b = core.channel_maps(source[moved], filtered[moved], alternate[moved], order)
        same = np.all(a == 1.0, axis=1) & np.all(b == 0.0, axis=1)  # (M, 3): channels the filter leaves
        step = np.any((a[:, 1:] != a[:, :-1]) | (b[:, 1:] != b[:, :-1]), axis=2)  # core.boundaries of each
        maps = {int(m): (a[k], b[k], same[k], step[k]) for k, m in enumerate(moved)}
    for m, (n, p) in enumerate(members):
        try:
            out[n] = _plan_one(p, keys, source[m], filtered[m], int(flips[m]), maps.get(m), per_frame)
        except EulerFilterError as err:
            out[n] = err


def _plan_one(p: _Prepared, keys: batch.CurveKeys, source, filtered, flips, maps, per_frame) -> FilterPlan:
    """One target's plan from its filtered samples; maps: (a, b) (core.channel_maps), the channels they
    leave (3,) and the intervals where they change (n - 1,), or None when the filter changes no angle."""
    t, frames = p.target, p.frames
    if maps is None:
        return FilterPlan(t, p.order, frames, source, filtered, flips, [], np.empty(0), np.empty((0, 3)), 0)
    a, b, same, step = maps
    read = dict(zip(p.rows, p.ids, strict=True))
    channels = []
    for i in range(3):
        if same[i]:
            continue  # identity map throughout: plan_channel would leave it (None)
        c = read.get(i)
        cp = core.plan_channel(keys.channel(c) if c is not None else None, p.held[i], frames, a[:, i], b[:, i],
                               f"{t.label} rotation_euler[{i}]")
        if cp is not None:
            channels.append((i, cp))
    skip = np.flatnonzero(step)  # core.boundaries(a, b)
    between = np.empty(0)
    between_source = np.empty((0, 3))
    if channels:
        # Between frames, where the curves may differ from their source's image (core.changed_intervals).
        between = core.subframes(frames, per_frame, skip, core.changed_intervals(frames, [cp for _, cp in channels]))
        if len(between):
            between_source = batch.angles(p.held, p.rows, keys.sample(p.ids, between))
    return FilterPlan(t, p.order, frames, source, filtered, flips, channels, between, between_source, len(skip))


def plan(target: Target, per_frame: int = 8) -> FilterPlan | None:
    """The filter of one target's Euler curves, nothing written; None when it has no Euler rotation keys.
    per_frame: samples per frame interval for the sub-frame check (1: none)."""
    p = _plan_all([target], per_frame)[0]
    if isinstance(p, Exception):
        raise p
    return p


def _write(p: FilterPlan, indices=None, pending=None) -> int:
    """Write the plan's channels; returns the F-curves created (indices: a cache for batch.curve_index).
    pending: {action: (updated, a curve)}: all-linear curves are written without FCurve.update
    (euler_keys.write_channel); _tag updates one curve of each action none of whose curves was updated."""
    t = p.target
    path = channel_path(t.path, "rotation_euler")
    created = 0
    index = batch.curve_index(t.ob, {} if indices is None else indices)  # each channel looked up once: still valid
    for i, cp in p.channels:
        fc = index.get((path, i))
        if fc is None:
            fc = action_api.ensure_fcurve(t.ob, path, i, group=group_name(t.path, t.owner.name))
            fc.extrapolation = "CONSTANT"
            created += 1
        updated = euler_keys.write_channel(fc, cp, linear_update=pending is None)
        if pending is not None:
            key = fc.id_data.as_pointer()
            pending[key] = (updated or pending.get(key, (False, None))[0], fc)
    return created


def _tag(pending: dict) -> None:
    """The evaluation tag of each written action (what FCurve.update gives it) where no curve had it yet."""
    for updated, fc in pending.values():
        if not updated:
            fc.update()


def _measure_all(plans) -> list:
    """[(worst at the samples, its index, worst between them, its index)] of written plans: their curves read
    back in one pass and sampled, the plans sharing frames and order compared in one native call."""
    flat, members, indices = [], [], {}  # a new index: the writes may have made curves
    for p in plans:
        animated = _animated(_curves(p.target, batch.curve_index(p.target.ob, indices)))
        ids = list(range(len(flat), len(flat) + len(animated)))
        flat.extend(fc for _, fc in animated)
        members.append(([i for i, _ in animated], ids, np.array(p.target.owner.rotation_euler, dtype=np.float64)))
    keys = batch.CurveKeys(flat)
    out = [None] * len(plans)
    groups = {}
    for n, p in enumerate(plans):
        groups.setdefault((p.order, len(p.frames), p.frames.tobytes()), []).append(n)
    for (order, _, _), ns in groups.items():
        frames = plans[ns[0]].frames
        values = keys.sample([c for n in ns for c in members[n][1]], frames)
        before, after, row = np.empty((len(ns), len(frames), 3)), np.empty((len(ns), len(frames), 3)), 0
        for m, n in enumerate(ns):
            rows, ids, held = members[n]
            before[m] = plans[n].source
            after[m] = batch.angles(held, rows, values[row:row + len(ids)])
            row += len(ids)
        angles = _rotation_angles(before, after, order)
        worst_i = np.argmax(angles, axis=1)
        # Between the samples: every plan's times in one comparison.
        spans, source, result, start = {}, [], [], 0
        for n in ns:
            p, (rows, ids, held) = plans[n], members[n]
            if len(p.between):
                source.append(p.between_source)
                result.append(batch.angles(held, rows, keys.sample(ids, p.between)))
                spans[n] = (start, start + len(p.between))
                start += len(p.between)
        between = _rotation_angles(np.concatenate(source), np.concatenate(result), order) if source else None
        for m, n in enumerate(ns):
            worst_b, i_b = 0.0, -1
            if n in spans:
                seg = between[spans[n][0]:spans[n][1]]
                i_b = int(np.argmax(seg))
                worst_b = float(seg[i_b])
            out[n] = (float(angles[m, worst_i[m]]), int(worst_i[m]), worst_b, i_b)
    return out


def _rotation_angles(before, after, order: str) -> np.ndarray:
    """The angle (radians) between the rotations of two (..., 3) Euler angle arrays, element by element:
    0 where the angles are the same (the same rotation: exactly what quat_angle gives there), measured
    (rotkit.quat_angle of their quaternions) elsewhere."""
    before, after = np.asarray(before, dtype=np.float64), np.asarray(after, dtype=np.float64)
    out = np.zeros(before.shape[:-1])
    differ = np.any(before != after, axis=-1)
    if differ.any():
        out[differ] = rotkit.quat_angle(rotkit.quat_from_euler(before[differ], order),
                                        rotkit.quat_from_euler(after[differ], order))
    return out


def _result(p: FilterPlan, created: int, measured) -> FilterResult:
    worst_f, i_f, worst_b, i_b = measured
    at = float(p.frames[i_f]) if worst_f >= worst_b else float(p.between[i_b])
    added = sum(cp.added for _, cp in p.channels)
    return FilterResult(p.target.label, p.flips, added, created, worst_f, worst_b, at)


def apply(p: FilterPlan) -> FilterResult:
    """Write the plan, then measure the result against the source."""
    created = _write(p)
    return _result(p, created, _measure_all([p])[0])


def filter_targets(targets, per_frame: int = 8):
    """Plan all, then write all: ([FilterResult] of the targets that changed, [unchanged labels],
    [skipped: 'label: why'], errors). Nothing is written on any error. Targets in a non-Euler
    rotation mode, or without Euler keys, are skipped; pose bones sharing curves are filtered once."""
    chosen, seen = [], set()
    for t in targets:
        curves_id = action_api.curves_key(t)
        if curves_id is not None and curves_id in seen:
            continue
        if curves_id is not None:
            seen.add(curves_id)
        chosen.append(t)
    planned = _plan_all(chosen, per_frame)
    errors, skipped, plans, unchanged = [], [], [], []
    for t, p in zip(chosen, planned, strict=True):
        if t.owner.rotation_mode not in EULER_ORDERS:
            skipped.append(f"{t.label}: rotation mode {t.owner.rotation_mode} (not Euler)")
        elif isinstance(p, ValueError):
            errors.append(str(p) if isinstance(p, EulerFilterError) else f"{t.label}: {p}")
        elif p is None:
            skipped.append(f"{t.label}: no rotation_euler keys")
        elif not p.channels:
            unchanged.append(t.label)
        else:
            plans.append(p)
    if errors:
        return [], [], skipped, errors
    indices, pending = {}, {}
    created = [_write(p, indices, pending) for p in plans]
    _tag(pending)
    measured = _measure_all(plans) if plans else []
    return [_result(p, c, m) for p, c, m in zip(plans, created, measured, strict=True)], unchanged, skipped, []
