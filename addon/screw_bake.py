"""Bake Screw Interpolation: key-to-key motion resampled along the screw.

For each target (an object or a pose bone) the poses at its keys are read
from its F-curves; between consecutive keys the rigid part (rotation and
translation together, as a dual quaternion) follows rotkit.dq_sclerp and the
scale is interpolated log-linearly. New LINEAR keys are written in the
target's own rotation mode, every frame, every Nth frame, or adaptively (the
fewest keys whose linear interpolation stays within the angle and distance
tolerances of the screw path at every frame). An object's (static) delta
transforms are part of its key poses, as Blender composes them; the channels
are written so that, with the deltas on top, the object follows the screw (an
animated delta is refused). Everything is computed first (plan) and written
only when every target is valid (apply), so a bad target changes nothing.
"""

from dataclasses import dataclass, field

import numpy as np

import rotkit

from . import action_api, rotation_channels, sampling


class BakeError(ValueError):
    """A target that cannot be baked; the message names it and the problem."""


@dataclass
class BakeOptions:
    space: str = "LOCAL"  # LOCAL (the channels' own space) or WORLD (objects only)
    keys: str = "EVERY"  # EVERY, STEP, ADAPTIVE
    step: int = 1
    angle_tolerance: float = np.radians(0.05)  # ADAPTIVE: radians
    distance_tolerance: float = 1e-4  # ADAPTIVE: scene units (also relative scale)
    ease: bool = False  # map each segment's original ease onto the screw parameter
    frame_start: float | None = None
    frame_end: float | None = None


@dataclass
class Target:
    ob: object  # the object whose action holds the channels
    owner: object  # the object itself or a pose bone
    path: str  # "" or 'pose.bones["name"]'

    @property
    def label(self) -> str:
        return f"{self.ob.name}:{self.owner.name}" if self.path else self.ob.name


@dataclass
class BakePlan:
    target: Target
    key_frames: np.ndarray
    frames: np.ndarray
    location: np.ndarray  # (3, M)
    rotation: np.ndarray  # (k, M) in the owner's rotation mode
    scale: np.ndarray  # (3, M)
    rotation_prop: str
    notes: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


def channel_props(owner) -> list[tuple[str, int]]:
    return [("location", 3), sampling.rotation_path(owner), ("scale", 3)]


@dataclass
class Deltas:
    """An object's delta transforms as Blender applies them on top of its channels:
    matrix_basis = T(location + delta location) R(delta rotation) R(rotation) S(scale * delta scale)."""

    location: np.ndarray  # (3,)
    rotation: np.ndarray  # (4,) [w, x, y, z], unit
    scale: np.ndarray  # (3,)


_IDENTITY_Q = np.array([1.0, 0.0, 0.0, 0.0])


def delta_rotation_prop(mode: str) -> str | None:
    """The delta rotation property Blender applies in rotation mode `mode`: delta_rotation_quaternion
    in QUATERNION mode, delta_rotation_euler (in the mode's own order) in Euler modes, none in AXIS_ANGLE."""
    if mode == "QUATERNION":
        return "delta_rotation_quaternion"
    return "delta_rotation_euler" if mode in sampling.EULER_ORDERS else None


def delta_props(owner) -> list[tuple[str, int]]:
    """The delta properties that change owner's transform in its rotation mode, with their sizes."""
    rot = delta_rotation_prop(owner.rotation_mode)
    return [("delta_location", 3)] + ([(rot, 4 if rot == "delta_rotation_quaternion" else 3)] if rot else []) + [
        ("delta_scale", 3)]


def delta_quat(ob, mode: str, value=None) -> np.ndarray:
    """The delta rotation Blender applies to object ob in rotation mode `mode`, [w, x, y, z]: its
    delta_rotation_quaternion normalized (a zero one is what Blender's normalize_qt makes of it,
    (0, 1, 0, 0), a half turn about X), its delta_rotation_euler in the mode's order, or none in
    AXIS_ANGLE. value: that property's value, or values (M, k) for (M, 4); default its current one."""
    prop = delta_rotation_prop(mode)
    if prop is None:
        shape = np.shape(value)[:-1] if value is not None else ()
        return np.broadcast_to(_IDENTITY_Q, (*shape, 4)).copy()
    v = np.asarray(getattr(ob, prop) if value is None else value, dtype=np.float64)
    if prop == "delta_rotation_euler":
        return rotkit.quat_from_euler(v, mode)
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(n > 0, v / np.where(n > 0, n, 1.0), [0.0, 1.0, 0.0, 0.0])


def deltas(target: Target) -> Deltas | None:
    """The target's delta transforms at their current values, or None (pose bones, or all identity)."""
    if target.path:
        return None  # pose bones have no deltas
    ob = target.owner
    loc = np.array(ob.delta_location, dtype=np.float64)
    scale = np.array(ob.delta_scale, dtype=np.float64)
    q = delta_quat(ob, ob.rotation_mode)
    if not np.any(loc) and np.all(scale == 1.0) and np.array_equal(q, _IDENTITY_Q):
        return None
    return Deltas(loc, q, scale)


def _check(target: Target, opts: BakeOptions) -> None:
    ob, owner, path = target.ob, target.owner, target.path
    action = action_api.action_of(ob)
    if ob.library is not None or (action is not None and action.library is not None):
        raise BakeError(f"{target.label}: linked library data cannot be changed")
    if ob.override_library is not None and action is not None and action.library is not None:
        raise BakeError(f"{target.label}: the action comes from a library override")
    paths = {sampling.channel_path(path, p) for p, _ in channel_props(owner)}
    ad = ob.animation_data
    if ad is not None:
        for d in ad.drivers:
            if d.data_path in paths:
                raise BakeError(f"{target.label}: {d.data_path}[{d.array_index}] is driven; remove the driver first")
    locks = []
    for prop, attr in (("location", "lock_location"), ("scale", "lock_scale")):
        if any(getattr(owner, attr)):
            locks.append(prop)
    if any(owner.lock_rotation) or (owner.rotation_mode in ("QUATERNION", "AXIS_ANGLE") and owner.lock_rotation_w):
        locks.append("rotation")
    if locks:
        raise BakeError(f"{target.label}: locked {', '.join(locks)} channels; unlock them to bake")
    locked = action_api.locked_fcurves(ob, paths)
    if locked:
        raise BakeError(f"{target.label}: its F-curve(s) {', '.join(locked)} are locked; unlock them to bake")
    for fc in action_api.curves_on(ob, paths):
        name = f"{fc.data_path}[{fc.array_index}]"
        kinds = sorted({m.type for m in fc.modifiers if m.type != "CYCLES"})
        if kinds:  # the bake samples through them and they would stay on the baked keys: applied twice
            raise BakeError(f"{target.label}: {name} has F-curve modifiers ({', '.join(kinds)}); apply or remove "
                            "them first (a Cycles modifier is fine)")
        if fc.extrapolation == "LINEAR":  # past the last key the baked keys would extrapolate another slope
            raise BakeError(f"{target.label}: {name} extrapolates linearly; set its extrapolation to constant "
                            "first (Channel > Extrapolation Mode)")
    if opts.space == "WORLD" and path:
        raise BakeError(f"{target.label}: world space is for objects; bake bones in local space")
    if not path:
        _check_static_deltas(target)


def _check_static_deltas(target: Target) -> None:
    """Refuse an animated delta transform: the baked channels are written under the deltas as they
    are now, and a delta that moves on its own would move the object off the screw."""
    why = _delta_animation(target)
    if why:
        raise BakeError(f"{target.label}: {why}")


def _delta_animation(target: Target) -> str:
    """What animates the target's delta transform (a driver, live F-curve or NLA strip), or ''."""
    ob = target.ob
    paths = {p for p, _ in delta_props(target.owner)}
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


def _range_keys(target: Target, opts: BakeOptions) -> np.ndarray:
    paths = {sampling.channel_path(target.path, p) for p, _ in channel_props(target.owner)}
    keys = sampling.key_frames(target.ob, paths)
    lo = -np.inf if opts.frame_start is None else opts.frame_start
    hi = np.inf if opts.frame_end is None else opts.frame_end
    return keys[(keys >= lo) & (keys <= hi)]


def _sample(target: Target, frames):
    """(loc (3, M), quats (M, 4), scale (3, M), raw rotation channels (k, M))."""
    ob, owner, path = target.ob, target.owner, target.path
    loc = sampling.sample_property(ob, owner, path, "location", 3, frames)
    prop, k = sampling.rotation_path(owner)
    rot = sampling.sample_property(ob, owner, path, prop, k, frames)
    scale = sampling.sample_property(ob, owner, path, "scale", 3, frames)
    for name, arr in (("location", loc), ("rotation", rot), ("scale", scale)):
        if not np.all(np.isfinite(arr)):
            raise BakeError(f"{target.label}: the {name} keys contain NaN or inf")
    return loc, rotation_channels.quats_from_channels(rot, owner.rotation_mode), scale, rot


def key_poses(target: Target, frames):
    """(loc (3, M), quats (M, 4), scale (3, M)): the target's transform at frames as Blender composes it
    from the channels and (objects) the deltas, in the channels' space (matrix_basis). Animated deltas
    (which the bake refuses, but the panel and the overlay show) are taken at each frame."""
    loc, q, scale, _rot = _sample(target, frames)
    if target.path or not _delta_animation(target):
        return with_deltas(deltas(target), loc, q, scale)
    ob = target.owner
    dl = sampling.sample_property(ob, ob, "", "delta_location", 3, frames)
    ds = sampling.sample_property(ob, ob, "", "delta_scale", 3, frames)
    prop = delta_rotation_prop(ob.rotation_mode)
    k = 4 if prop == "delta_rotation_quaternion" else 3
    values = sampling.sample_property(ob, ob, "", prop, k, frames).T if prop else np.zeros((len(loc[0]), 3))
    return loc + dl, rotkit.quat_mul(delta_quat(ob, ob.rotation_mode, values), q), scale * ds


def _segment_params(target: Target, keys, frames, ease: bool):
    """Segment index and screw parameter u in [0, 1] (eased if asked) for each frame."""
    seg = np.clip(np.searchsorted(keys, frames, side="right") - 1, 0, len(keys) - 2)
    u = (frames - keys[seg]) / (keys[seg + 1] - keys[seg])
    if ease:
        # The ease of each segment: the normalized progress of its most-changing original channel.
        rows = []
        for prop, k in channel_props(target.owner):
            rows.append(sampling.sample_property(target.ob, target.owner, target.path, prop, k, frames))
            rows.append(sampling.sample_property(target.ob, target.owner, target.path, prop, k, keys))
        at_f = np.vstack(rows[0::2])
        at_k = np.vstack(rows[1::2])
        span = at_k[:, 1:] - at_k[:, :-1]  # (channels, segments)
        best = np.argmax(np.abs(span), axis=0)
        for s in range(len(keys) - 1):
            c = best[s]
            if abs(span[c, s]) > 1e-9:
                m = seg == s
                u[m] = (at_f[c, m] - at_k[c, s]) / span[c, s]
    return seg, u


def _interpolate(dq_keys, scale_keys, seg, u):
    dq = rotkit.dq_sclerp(dq_keys[seg], dq_keys[seg + 1], u)
    q, t = rotkit.transform_from_dq(dq)
    return q, t.T, _interpolate_scale(scale_keys, seg, u)


def _interpolate_scale(scale_keys, seg, u):
    """Log-linear between key scales of the same sign (a mirrored axis keeps its sign), linear
    where the sign changes or a scale is zero: (3, M)."""
    s0, s1 = scale_keys[:, seg], scale_keys[:, seg + 1]
    same = s0 * s1 > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        loglin = np.sign(s0) * np.exp((1 - u) * np.log(np.where(same, np.abs(s0), 1))
                                      + u * np.log(np.where(same, np.abs(s1), 1)))
    return np.where(same, loglin, (1 - u) * s0 + u * s1)


def with_deltas(d: Deltas | None, loc, q, scale):
    """Channel values (loc (3, M), quats (M, 4), scale (3, M)) -> the transform Blender composes with the deltas."""
    if d is None:
        return loc, q, scale
    return loc + d.location[:, None], rotkit.quat_mul(d.rotation, q), scale * d.scale[:, None]


def without_deltas(d: Deltas | None, loc, q, scale, channel_scale):
    """The inverse of with_deltas: the channel values that, with the deltas on top, give (loc, q, scale).
    channel_scale: the channels' own scale at the same frames, for axes whose delta scale is zero
    (the composed scale is zero there whatever the channel holds)."""
    if d is None:
        return loc, q, scale
    zero = d.scale == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(zero[:, None], channel_scale, scale / np.where(zero, 1.0, d.scale)[:, None])
    return loc - d.location[:, None], rotkit.quat_mul(rotkit.quat_conj(d.rotation), q), s


def _adaptive_frames(keys, frames, q_true, t_true, s_true, mode, rot_true, opts):
    """The fewest frames (keys always included) whose LINEAR keys stay within tolerance."""
    chosen = np.isin(frames, keys)
    for _ in range(64):
        f_sel = frames[chosen]
        approx_rot = np.vstack([np.interp(frames, f_sel, r[chosen]) for r in rot_true])
        q_approx = rotation_channels.quats_from_channels(approx_rot, mode)
        ang = rotkit.quat_angle(q_approx, q_true)
        loc = np.vstack([np.interp(frames, f_sel, r[chosen]) for r in t_true])
        dist = np.linalg.norm(loc - t_true, axis=0)
        sc = np.vstack([np.interp(frames, f_sel, r[chosen]) for r in s_true])
        serr = np.max(np.abs(sc - s_true) / np.maximum(np.abs(s_true), 1e-12), axis=0)
        bad = (ang > opts.angle_tolerance) | (dist > opts.distance_tolerance) | (serr > opts.distance_tolerance)
        if not bad.any():
            break
        # Per gap between chosen frames, add its worst frame.
        score = np.maximum.reduce([ang / opts.angle_tolerance, dist / opts.distance_tolerance,
                                   serr / opts.distance_tolerance])
        gap = np.cumsum(chosen) - 1
        for g in np.unique(gap[bad]):
            m = (gap == g) & ~chosen
            if m.any():
                idx = np.nonzero(m)[0]
                chosen[idx[np.argmax(score[idx])]] = True
    return chosen


def plan(target: Target, opts: BakeOptions) -> BakePlan:
    """Compute the baked channels of one target; raises BakeError, changes nothing."""
    _check(target, opts)
    keys = _range_keys(target, opts)
    if len(keys) < 2:
        raise BakeError(f"{target.label}: needs at least two keys in the frame range (has {len(keys)})")
    loc_k, q_k, scale_k, rot_k = _sample(target, keys)
    turns = _long_turns(target, keys, rot_k)
    first, last = keys[0], keys[-1]
    grid = np.arange(np.ceil(first), np.floor(last) + 1.0)
    if opts.keys == "STEP":
        grid = grid[(grid - grid[0]) % max(1, opts.step) == 0]
    frames = np.union1d(grid, keys)
    notes = []
    if opts.space == "WORLD" and target.ob.parent is not None:
        from . import screw_world

        p = screw_world.plan_world(target, keys, frames, opts, BakePlan)
        p.warnings += turns
        return p
    # The screw between the key poses as Blender composes them (the object's deltas included) ...
    d = deltas(target)
    loc_e, q_e, scale_e = with_deltas(d, loc_k, q_k, scale_k)
    dq_k = rotkit.dq_from_transform(q_e, loc_e.T)
    seg, u = _segment_params(target, keys, frames, opts.ease)
    q, t, s = _interpolate(dq_k, scale_e, seg, u)
    # ... and the channels under those deltas.
    t, q, s = without_deltas(d, t, q, s, _interpolate_scale(scale_k, seg, u) if d is not None else None)
    mode = target.owner.rotation_mode
    prop, _ = sampling.rotation_path(target.owner)
    rot = rotation_channels.channels_from_quats(q, mode, start=rot_k[:, 0])
    if opts.keys == "ADAPTIVE":
        chosen = _adaptive_frames(keys, frames, q, t, s, mode, rot, opts)
        frames, t, rot, s = frames[chosen], t[:, chosen], rot[:, chosen], s[:, chosen]
        notes.append(f"{len(frames)} adaptive keys")
    return BakePlan(target, keys, frames, t, rot, s, prop, notes, turns)


def _long_turns(target: Target, keys, rot_k) -> list[str]:
    """Key pairs between which the keyed channels turn half a turn or more: a screw between two
    poses takes the shorter way (a 0 -> 360 degree spin bakes to no motion), so say so."""
    mode = target.owner.rotation_mode
    if mode in sampling.EULER_ORDERS:
        step = np.abs(np.diff(rot_k, axis=1)).max(axis=0) if rot_k.shape[1] > 1 else np.zeros(0)
        long = np.flatnonzero(step >= np.pi - 1e-9)
    elif mode == "QUATERNION":  # antipodal neighbours: the keyed curves go the long way round
        q = rot_k.T
        long = np.flatnonzero(np.sum(q[:-1] * q[1:], axis=1) < 0.0)
    else:
        long = np.flatnonzero(np.abs(np.diff(rot_k[0])) >= np.pi - 1e-9) if rot_k.shape[1] > 1 else np.zeros(0, int)
    if len(long) == 0:
        return []
    pairs = ", ".join(f"{keys[i]:g}-{keys[i + 1]:g}" for i in long[:5]) + (" ..." if len(long) > 5 else "")
    return [f"{target.label}: between keys {pairs} the keys turn half a turn or more; the screw takes the shorter "
            "way there (add keys in between to keep the long turn)"]


def apply(p: BakePlan) -> None:
    """Write a plan's keys (only after every plan of an operation succeeded)."""
    tg = p.target
    rotation_channels.write_channel(tg.ob, tg.owner, tg.path, "location", p.frames, p.location)
    rotation_channels.write_channel(tg.ob, tg.owner, tg.path, p.rotation_prop, p.frames, p.rotation)
    rotation_channels.write_channel(tg.ob, tg.owner, tg.path, "scale", p.frames, p.scale)


def bake(targets, opts: BakeOptions):
    """Plan every target, then apply all; returns (plans, errors). Nothing is written if any fails."""
    errors = action_api.shared_action_errors(targets) + action_api.played_by_nla_errors(targets)
    if errors:
        return [], errors
    plans = []
    for t in targets:
        try:
            plans.append(plan(t, opts))
        except BakeError as err:
            errors.append(str(err))
        except ValueError as err:  # rotkit's own validation (e.g. a zero quaternion key)
            errors.append(f"{t.label}: {err}")
    errors += _shared_curve_conflicts(plans)
    if errors:
        return [], errors
    for p in plans:
        apply(p)
    return plans, []


def _shared_curve_conflicts(plans) -> list:
    """Targets animated by the same curves (objects sharing an action and slot, the same bone) must
    bake to the same keys: one set of curves cannot hold two (world space under different parents,
    different delta transforms). One message per target that differs from the first."""
    first, errors = {}, []
    for p in plans:
        key = action_api.curves_key(p.target)
        if key is None:
            continue
        f = first.setdefault(key, p)
        if f is not p and not all(np.array_equal(getattr(f, a), getattr(p, a))
                                  for a in ("frames", "location", "rotation", "scale")):
            errors.append(f"{p.target.label}: it shares its action '{key[0]}' with {f.target.label}, but its "
                          "baked motion differs (world space, or other delta transforms), and one set of curves "
                          "cannot hold both; give it its own action first (Object > Relations > Make Single User > "
                          "Object Animation)")
    return errors
