"""Fix Euler Discontinuities on sampled channels: where each channel's keys go after the filter.

The motion (the three Euler channels of one rotation) is sampled at every whole frame of its keyed
range and at every key (`sample_frames`), filtered natively (rotkit.euler_filter: per frame the
Euler set of the same rotation nearest the previous frame's), and the correction of each frame is
an affine map per channel, v -> a v + b (`channel_maps`: whole turns, or the other set
(i + pi, pi - j, k + pi), which negates the middle channel). Such a map holds for every value, so
applied to a run of keys (values and handles) it keeps their curve exactly: only where a
channel's map changes between two samples must that channel have a key on both (`plan_channel`
adds the missing ones, splitting the curve there without changing its shape: de Casteljau for
Bezier segments, the held value for stepped ones). Between those two samples lies the
discontinuity itself, the only place the curve changes.
"""

from dataclasses import dataclass

import numpy as np

import rotkit

from .rotation_modes import EULER_ORDERS

# Keyframe.interpolation values (Blender's DNA values, as the boundary's key arrays hold them).
CONSTANT, LINEAR, BEZIER = 0, 1, 2
_TWO_PI = 2.0 * np.pi


class EulerFilterError(ValueError):
    """A channel the filter cannot rewrite exactly; the message names it and the problem."""


def sample_frames(key_frames) -> np.ndarray:
    """Every whole frame from the first to the last key of any channel, and every key (sorted)."""
    key_frames = [np.asarray(k, dtype=np.float64) for k in key_frames]
    first = key_frames[0]
    if all(np.array_equal(k, first) for k in key_frames[1:]) and len(first) and np.all(np.diff(first) == 1.0) \
            and first[0] == np.round(first[0]):
        return first.copy()  # the usual mocap case: every channel keyed on every whole frame
    keys = np.unique(np.concatenate(key_frames))
    if len(keys) == 0:
        return keys
    return np.union1d(np.arange(np.ceil(keys[0]), np.floor(keys[-1]) + 1.0), keys)


def middle_axis(order: str) -> int:
    """The channel (0 x, 1 y, 2 z) of the order's middle axis, the one the other set negates."""
    if order not in EULER_ORDERS:
        raise ValueError(f"not an Euler order: {order!r}")
    return "XYZ".index(order[1])


def channel_maps(angles, filtered, alternate, order: str):
    """(a, b), each (..., n, 3): filtered = a * angles + b per frame and channel, with a = -1 on the middle
    channel where `alternate` (..., n), else 1, and b pi (other set, any channel) plus whole turns, rounded
    to exactly those values so equal corrections compare equal."""
    angles = np.asarray(angles, dtype=np.float64)
    filtered = np.asarray(filtered, dtype=np.float64)
    alternate = np.asarray(alternate, dtype=bool)  # rotkit gives uint8: never index with it as integers
    j = middle_axis(order)
    a = np.ones_like(angles)
    a[..., j] = np.where(alternate, -1.0, 1.0)
    base = np.where(alternate, np.pi, 0.0)[..., None]
    d = filtered - angles  # filtered - a * angles, exactly: a is +-1
    d[..., j] = np.where(alternate, filtered[..., j] + angles[..., j], d[..., j])
    d -= base
    turns = np.round(d / _TWO_PI)
    return a, base + _TWO_PI * turns


def boundaries(a, b) -> np.ndarray:
    """Indices s (n - 1 at most) where a channel's map changes between samples s and s + 1, over all
    channels: the discontinuity intervals (frames[s], frames[s + 1])."""
    changed = np.any((a[1:] != a[:-1]) | (b[1:] != b[:-1]), axis=1)
    return np.flatnonzero(changed)


@dataclass
class ChannelPlan:
    keys: dict  # the channel's new keys: co, handle_left, handle_right (K, 2), interpolation (K,) int
    frozen: np.ndarray  # (K,) bool: keys whose handles must be kept where they are (automatic types -> FREE)
    new: np.ndarray  # (K,) bool: keys the filter adds (the others are the channel's keys, in order)
    added: int  # keys added
    created: bool  # the channel had no keys: a new F-curve


def _correct(p0, p1, p2, p3):
    """Blender's BKE_fcurve_correct_bezpart: handles scaled toward their keys so their time spans do not
    exceed the segment's (the curve stays a function of time)."""
    h1, h2 = p0 - p1, p3 - p2
    span, len1, len2 = p3[0] - p0[0], abs(h1[0]), abs(h2[0])
    if len1 + len2 > span and len1 + len2 > 0.0:
        fac = span / (len1 + len2)
        p1, p2 = p0 - fac * h1, p3 - fac * h2
    return p1, p2


def _bezier_parameter(x0, x1, x2, x3, t) -> float:
    """u in [0, 1] with the cubic's time x(u) = t (x is monotone once corrected): bisection."""
    lo, hi = 0.0, 1.0
    for _ in range(64):
        u = 0.5 * (lo + hi)
        m = 1.0 - u
        x = m * m * m * x0 + 3.0 * m * m * u * x1 + 3.0 * m * u * u * x2 + u * u * u * x3
        if x < t:
            lo = u
        else:
            hi = u
    return 0.5 * (lo + hi)


def _insert(keys: dict, t: float, label: str) -> int:
    """Insert a key at frame t (not a key yet) without changing the curve; returns its index.
    Also marks the keys whose handles were changed (keys['touched'])."""
    co, hl, hr, ip = keys["co"], keys["handle_left"], keys["handle_right"], keys["interpolation"]
    j = int(np.searchsorted(co[:, 0], t))  # new key goes at index j
    if j == 0 or j == len(co):  # before the first / after the last key: the held (constant) value
        value = co[0, 1] if j == 0 else co[-1, 1]
        new_ip = LINEAR
        if j == len(co):
            ip[-1] = LINEAR  # the old last key's segment now ends at the new key: held, straight
        point, left, right = np.array([t, value]), np.array([t, value]), np.array([t, value])
    else:
        mode = int(ip[j - 1])
        p0, p3 = co[j - 1].copy(), co[j].copy()
        if mode == CONSTANT:
            value, new_ip = p0[1], CONSTANT
            point = left = right = np.array([t, value])
        elif mode == LINEAR:
            w = (t - p0[0]) / (p3[0] - p0[0])
            value, new_ip = p0[1] + w * (p3[1] - p0[1]), LINEAR
            point = left = right = np.array([t, value])
        elif mode == BEZIER:
            p1, p2 = _correct(p0, hr[j - 1].copy(), hl[j].copy(), p3)
            u = _bezier_parameter(p0[0], p1[0], p2[0], p3[0], t)
            a_, b_, c_ = p0 + u * (p1 - p0), p1 + u * (p2 - p1), p2 + u * (p3 - p2)
            d_, e_ = a_ + u * (b_ - a_), b_ + u * (c_ - b_)
            point = d_ + u * (e_ - d_)
            point[0] = t
            hr[j - 1], hl[j] = a_, c_
            left, right, new_ip = d_, e_, BEZIER
            keys["touched"][j - 1] = keys["touched"][j] = True
        else:
            raise EulerFilterError(f"{label}: its key at frame {p0[0]:g} eases into the next ({_mode_name(mode)}), "
                                   "which cannot be split exactly where the filter must add a key; set that "
                                   "segment's interpolation to Bezier, Linear or Constant first")
    keys["co"] = np.insert(co, j, point, axis=0)
    keys["handle_left"] = np.insert(hl, j, left, axis=0)
    keys["handle_right"] = np.insert(hr, j, right, axis=0)
    keys["interpolation"] = np.insert(ip, j, new_ip)
    keys["touched"] = np.insert(keys["touched"], j, True)
    keys["new"] = np.insert(keys["new"], j, True)
    return j


def _mode_name(mode: int) -> str:
    return {3: "Sine", 4: "Quadratic", 5: "Cubic", 6: "Quartic", 7: "Quintic", 8: "Exponential", 9: "Circular",
            10: "Back", 11: "Bounce", 12: "Elastic"}.get(mode, f"interpolation {mode}")


def plan_channel(keys: dict | None, value: float, frames, a, b, label: str) -> ChannelPlan | None:
    """One channel's keys after the filter, or None when it stays as it is.

    keys: the channel's keys (co, handle_left, handle_right (K, 2) as (frame, value), interpolation
    (K,)), or None for an unanimated channel holding `value`; frames (n,): the samples (every key of
    the channel among them); a, b (n,): the channel's map per sample (channel_maps)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    frames = np.asarray(frames, dtype=np.float64)
    step = (a[1:] != a[:-1]) | (b[1:] != b[:-1])
    identity = bool(np.all(a == 1.0) and not np.any(b))
    if identity:
        return None
    created = keys is None or len(keys["co"]) == 0
    if not created and len(keys["co"]) == len(frames) and np.array_equal(keys["co"][:, 0], frames):
        # A key on every sample (mocap): none to add, each key's map is its sample's, and the keys whose
        # handles stay are those next to a map change (the general case below, shortened).
        out = {"co": np.array(keys["co"], dtype=np.float64),
               "interpolation": np.array(keys["interpolation"], dtype=np.int32)}
        out["co"][:, 1] = a * out["co"][:, 1] + b
        for name in ("handle_left", "handle_right"):
            if keys[name] is keys["co"]:  # handles read as the keys themselves (they do not matter)
                out[name] = out["co"].copy()
            else:
                out[name] = np.array(keys[name], dtype=np.float64)
                out[name][:, 1] = a * out[name][:, 1] + b
        frozen = np.zeros(len(frames), dtype=bool)
        frozen[1:] |= step
        frozen[:-1] |= step
        return ChannelPlan(out, frozen, np.zeros(len(frames), dtype=bool), 0, False)
    change = np.flatnonzero(step)
    if created:
        keys = {"co": np.empty((0, 2)), "handle_left": np.empty((0, 2)), "handle_right": np.empty((0, 2)),
                "interpolation": np.empty(0, dtype=np.int32)}
    work = {k: np.array(keys[k], dtype=np.float64 if k != "interpolation" else np.int32)
            for k in ("co", "handle_left", "handle_right", "interpolation")}
    n0 = len(work["co"])
    work["touched"] = np.zeros(n0, dtype=bool)
    work["new"] = np.zeros(n0, dtype=bool)
    if created:
        # One key holding the value, at the first sample: then the inserts below place the rest.
        work["co"] = np.array([[frames[0], value]])
        work["handle_left"] = work["co"].copy()
        work["handle_right"] = work["co"].copy()
        work["interpolation"] = np.array([LINEAR], dtype=np.int32)
        work["touched"] = np.array([True])
        work["new"] = np.array([True])
    needed = np.union1d(frames[change], frames[change + 1]) if len(change) else np.empty(0)
    if len(needed) and len(work["co"]):  # frames that are keys already need nothing
        x = work["co"][:, 0]
        j = np.clip(np.searchsorted(x, needed), 0, len(x) - 1)
        near = np.minimum(np.abs(x[j] - needed), np.abs(x[np.maximum(j - 1, 0)] - needed))
        needed = needed[near > 1e-4]
    for t in needed:
        _insert(work, float(t), label)
    # Each key's map: that of its sample.
    x = work["co"][:, 0]
    if len(x) == len(frames) and np.array_equal(x, frames):
        ka, kb = a, b  # a key on every sample (mocap)
    else:
        idx = np.clip(np.searchsorted(frames, x - 1e-4), 0, len(frames) - 1)
        if np.any(np.abs(frames[idx] - x) > 1e-4):
            raise EulerFilterError(f"{label}: a key is not among the sampled frames")  # a bug, not the user's
        ka, kb = a[idx], b[idx]
    for name in ("co", "handle_left", "handle_right"):
        work[name][:, 1] = ka * work[name][:, 1] + kb
    # Handles that must stay where they are: new and split keys, and keys next to a key with another map
    # or a new key (an automatic handle would move with its changed neighbour).
    other = np.zeros(len(x), dtype=bool)
    differs = (ka[1:] != ka[:-1]) | (kb[1:] != kb[:-1]) | work["new"][1:] | work["new"][:-1]
    other[1:] |= differs
    other[:-1] |= differs
    frozen = work["touched"] | work["new"] | other
    out = {k: work[k] for k in ("co", "handle_left", "handle_right", "interpolation")}
    return ChannelPlan(out, frozen, work["new"].copy(), int(work["new"].sum()), created)


def worst_angle(before, after, order: str) -> tuple[float, int]:
    """(the largest angle, radians, between the rotations of two (n, 3) Euler angle arrays, its index)."""
    if len(before) == 0:
        return 0.0, -1
    angles = rotkit.quat_angle(rotkit.quat_from_euler(before, order), rotkit.quat_from_euler(after, order))
    i = int(np.argmax(angles))
    return float(angles[i]), i


def changed_intervals(frames, plans) -> np.ndarray:
    """(n - 1,) bool: the intervals (frames[s], frames[s + 1]) where a new curve may differ from its source
    other than by its map: within a segment next to a frozen or new key (whose handles were kept, split or
    made), up to the neighbouring keys. Elsewhere each curve is its source's exact affine image (the same
    map on a segment's two keys and handles) up to float32 rounding of the stored values."""
    frames = np.asarray(frames, dtype=np.float64)
    starts, ends = [], []
    for p in plans:
        x = p.keys["co"][:, 0]
        i = np.flatnonzero(p.frozen | p.new)
        if not len(i):
            continue
        starts.append(np.searchsorted(frames, x[np.maximum(i - 1, 0)] - 1e-4))
        ends.append(np.searchsorted(frames, x[np.minimum(i + 1, len(x) - 1)] - 1e-4))
    if not starts:
        return np.zeros(max(len(frames) - 1, 0), dtype=bool)
    size = len(frames) + 1
    mark = np.bincount(np.concatenate(starts), minlength=size) - np.bincount(np.concatenate(ends), minlength=size)
    inside = np.cumsum(mark)[: len(frames) - 1] > 0  # interval s starts inside a marked span
    return inside


def subframes(frames, per_frame: int, skip=(), only=None) -> np.ndarray:
    """per_frame - 1 evenly spaced times inside each interval (frames[s], frames[s + 1]), except the
    intervals s in `skip` (the discontinuities, where the curve is meant to change); only: (n - 1,) bool,
    the intervals to take (default all)."""
    frames = np.asarray(frames, dtype=np.float64)
    if len(frames) < 2 or per_frame < 2:
        return np.empty(0)
    keep = np.ones(len(frames) - 1, dtype=bool) if only is None else np.array(only, dtype=bool)
    keep[np.asarray(skip, dtype=np.intp)] = False
    lo, hi = frames[:-1][keep], frames[1:][keep]
    w = np.arange(1, per_frame) / per_frame
    return (lo[:, None] + (hi - lo)[:, None] * w[None, :]).ravel()
