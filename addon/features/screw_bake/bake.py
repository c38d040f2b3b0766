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

from ...blender import action_api, channels, poses
from ...core import rotation_modes, screw
from ...core.screw import BakeError, BakeOptions
from ...core.targets import Target
from . import world

CHANNELS = ("location", "rotation", "scale")

__all__ = ["BakeError", "BakeOptions", "BakePlan", "Target", "bake", "plan"]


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
    written: tuple = CHANNELS  # the channels the bake keys (locked or unanimated ones are left as they are)

    left: dict = field(default_factory=dict)  # {channel: why it is not keyed ("locked", "not animated")}
    turn_notes: list = field(default_factory=list)  # key poses added where the source turns half a turn or more

    @property
    def partial(self) -> str:
        """'' when every channel is baked, else e.g. 'rotation only (location locked)'."""
        reasons = {c: w for c, w in self.left.items() if not (c == "scale" and w == "not animated")}
        if not reasons:
            return ""  # (an unkeyed scale is no news: it is left as it is)
        what = " and ".join(c for c in ("location", "rotation") if c in self.written) or "scale"
        return f"{what} only ({', '.join(f'{c} {w}' for c, w in reasons.items())})"


class Skipped(Exception):
    """A target with nothing to bake (fewer than two keys, or every channel locked): counted, not an error."""


def locked_channels(owner) -> set:
    """The transform channels whose lock buttons are on (any component): Rigify locks an FK control's
    location, for instance. A bake leaves them as they are."""
    locked = {prop for prop, attr in (("location", "lock_location"), ("scale", "lock_scale"))
              if any(getattr(owner, attr))}
    if any(owner.lock_rotation) or (owner.rotation_mode in ("QUATERNION", "AXIS_ANGLE") and owner.lock_rotation_w):
        locked.add("rotation")
    return locked


def _left_channels(target: Target) -> dict:
    """{channel: why}: the transform channels a bake leaves as they are, 'locked' (their lock buttons:
    Rigify locks an FK control's location, for instance), 'driven' (a driver sets a component: Rigify's
    helper bones) or 'not animated' (no keys: a bone keyed only on its rotation is baked rotation only,
    about its pivot)."""
    left = {c: "locked" for c in CHANNELS if c in locked_channels(target.owner)}
    ad = target.ob.animation_data
    driven = {d.data_path for d in ad.drivers} if ad is not None else set()
    for c, (prop, size) in zip(CHANNELS, poses.channel_props(target.owner), strict=True):
        path = rotation_modes.channel_path(target.path, prop)
        if c not in left and path in driven:
            left[c] = "driven"  # a driver sets it: keys on it would do nothing
        if c not in left and not any(len(fc.keyframe_points) and not fc.mute
                                     for fc in action_api.curves_on(target.ob, {path}, size)):
            left[c] = "not animated"
    return left


def _props(owner, written) -> list[tuple[str, int]]:
    """(property, size) of the written channels."""
    return [pk for c, pk in zip(CHANNELS, poses.channel_props(owner), strict=True) if c in written]


def _check(target: Target, opts: BakeOptions, written) -> None:
    ob, owner, path = target.ob, target.owner, target.path
    action = action_api.action_of(ob)
    if ob.library is not None or (action is not None and action.library is not None):
        raise BakeError(f"{target.label}: linked library data cannot be changed")
    if ob.override_library is not None and action is not None and action.library is not None:
        raise BakeError(f"{target.label}: the action comes from a library override")
    paths = {rotation_modes.channel_path(path, p) for p, _ in _props(owner, written)}
    ad = ob.animation_data
    if ad is not None:
        for d in ad.drivers:
            if d.data_path in paths:
                raise BakeError(f"{target.label}: {d.data_path}[{d.array_index}] is driven; remove the driver first")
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
    if opts.space == "WORLD" and ob.parent is not None and written != CHANNELS:
        raise BakeError(f"{target.label}: its {', '.join(c for c in CHANNELS if c not in written)} channels are "
                        "locked, and a world-space screw keys every channel; bake it in local space")
    if not path:
        _check_static_deltas(target)


def _check_static_deltas(target: Target) -> None:
    """Refuse an animated delta transform: the baked channels are written under the deltas as they
    are now, and a delta that moves on its own would move the object off the screw."""
    why = poses.delta_animation(target)
    if why:
        raise BakeError(f"{target.label}: {why}")


def segment_params(target: Target, keys, frames, ease: bool):
    """Segment index and screw parameter u for each frame (screw.segment_params), eased by the target's
    original channels if asked."""
    eased = (poses.sample_channels(target, frames), poses.sample_channels(target, keys)) if ease else None
    return screw.segment_params(keys, frames, eased)


def plan(target: Target, opts: BakeOptions, cache=None) -> BakePlan:
    """Compute the baked channels of one target; raises BakeError (or Skipped), changes nothing.
    cache: a dict shared by the plans of one bake (world space: each parent chain evaluated once).

    Locked channels are neither keyed nor part of the screw: with the location locked the motion is
    a pure rotation about the pivot (the screw without translation, a slerp), with the rotation locked
    a pure translation."""
    left = _left_channels(target)
    if opts.space == "WORLD" and target.ob.parent is not None:  # a world-space screw keys every channel
        left = {c: why for c, why in left.items() if why == "locked"}
    written = tuple(c for c in CHANNELS if c not in left)
    if not written:
        why = "every transform channel is locked" if set(left.values()) == {"locked"} else \
            "no transform channel is animated and free (unlocked, undriven)"
        raise Skipped(f"{target.label}: {why}")
    _check(target, opts, written)
    keys = poses.range_keys(target, opts, [p for p, _ in _props(target.owner, written)])
    if len(keys) < 2:
        raise Skipped(f"{target.label}: needs at least two keys in the frame range (has {len(keys)})")
    added = np.zeros(0)
    if "rotation" in written:  # where the source turns half a turn or more between keys: its poses in between
        times = screw.turn_samples(keys)
        added = screw.turn_frames(keys, times, poses.sample_rotation(target, times))
        keys = np.union1d(keys, added)
    loc_k, q_k, scale_k, rot_k = poses.sample(target, keys)
    if "location" not in written:
        loc_k = np.zeros_like(loc_k)  # no translation: the screw is a rotation about the pivot
    if "rotation" not in written:
        q_k = np.tile(rotation_modes.IDENTITY_Q, (len(keys), 1))  # no rotation: a straight translation
    mode = target.owner.rotation_mode
    turns = [screw.turn_note(target.label, added)] if len(added) else []
    frames = screw.bake_frames(keys, opts)
    seg, u = segment_params(target, keys, frames, opts.ease)
    if opts.space == "WORLD" and target.ob.parent is not None:
        p = world.plan_world(target, keys, frames, opts, seg, u, BakePlan, cache)
        p.turn_notes = turns
        return p
    # The screw between the key poses as Blender composes them (the object's deltas included) ...
    d = poses.deltas(target)
    loc_e, q_e, scale_e = screw.with_deltas(d, loc_k, q_k, scale_k)
    dq_k = rotkit.dq_from_transform(q_e, loc_e.T)
    q, t, s = screw.interpolate(dq_k, scale_e, seg, u)
    # ... and the channels under those deltas.
    t, q, s = screw.without_deltas(d, t, q, s, screw.interpolate_scale(scale_k, seg, u) if d is not None else None)
    prop, _ = rotation_modes.rotation_path(mode)
    rot = rotation_modes.channels_from_quats(q, mode, start=rot_k[:, 0])
    notes = []
    if opts.keys == "ADAPTIVE":
        size = poses.target_size(target)
        chosen = screw.adaptive_frames(keys, frames, q, t, s, mode, rot, opts, size)
        frames, t, rot, s = frames[chosen], t[:, chosen], rot[:, chosen], s[:, chosen]
        notes.append(f"{len(frames)} adaptive keys (distance tolerance {screw.distance_tolerance(opts, size):.3g})")
    p = BakePlan(target, keys, frames, t, rot, s, prop, notes, [], written, left, turns)
    if p.partial:
        p.notes.append(p.partial)
    return p


def apply(p: BakePlan) -> None:
    """Write a plan's keys (only after every plan of an operation succeeded)."""
    tg = p.target
    values = {"location": ("location", p.location), "rotation": (p.rotation_prop, p.rotation),
              "scale": ("scale", p.scale)}
    for c in p.written:
        prop, v = values[c]
        channels.write_channel(tg.ob, tg.owner, tg.path, prop, p.frames, v)


def bake(targets, opts: BakeOptions, skipped=None):
    """Plan every target, then apply all; returns (plans, errors). Nothing is written if any fails.

    skipped: a list that collects the targets with nothing to bake (Skipped: fewer than two keys in
    the range, or every channel locked) as (label, reason); a selection with nothing to bake at all is
    an error. Without it (None) such a target is an error, as any other."""
    errors = action_api.shared_action_errors(targets) + action_api.played_by_nla_errors(targets)
    if errors:
        return [], errors
    plans, passed, cache = [], [], {}
    for t in targets:
        try:
            plans.append(plan(t, opts, cache))
        except Skipped as why:
            if skipped is None:
                errors.append(str(why))
            else:
                passed.append((t.label, str(why)))
        except BakeError as err:
            errors.append(str(err))
        except ValueError as err:  # rotkit's own validation (e.g. a zero quaternion key)
            errors.append(f"{t.label}: {err}")
    errors += _shared_curve_conflicts(plans)
    if not plans and passed and not errors:
        errors.append(f"nothing to bake: none of the {len(passed)} target(s) has two keys in the frame range and "
                      f"an unlocked channel (e.g. {passed[0][1]})")
    if errors:
        return [], errors
    if skipped is not None:
        skipped += passed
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
