"""Screw motion between key poses, on arrays: the interpolation, the delta transforms around it,
adaptive keys, long turns, and the screw parameters of one segment.

Poses are (loc (3, M), quats (M, 4) [w, x, y, z], scale (3, M)); rotation channels (k, M) in a
rotation mode (rotation_modes).
"""

from dataclasses import dataclass

import numpy as np

import rotkit

from . import rotation_modes


class BakeError(ValueError):
    """A target that cannot be baked; the message names it and the problem."""


@dataclass
class BakeOptions:
    space: str = "LOCAL"  # LOCAL (the channels' own space) or WORLD (objects only)
    keys: str = "EVERY"  # EVERY, STEP, ADAPTIVE
    step: int = 1
    angle_tolerance: float = np.radians(0.05)  # ADAPTIVE: radians
    distance_tolerance: float | None = None  # ADAPTIVE: scene units; None: relative_tolerance of the size
    relative_tolerance: float = 1e-4  # ADAPTIVE: of the target's size (distance), and of the scale itself
    ease: bool = False  # map each segment's original ease onto the screw parameter
    frame_start: float | None = None
    frame_end: float | None = None


@dataclass
class Deltas:
    """An object's delta transforms as Blender applies them on top of its channels:
    matrix_basis = T(location + delta location) R(delta rotation) R(rotation) S(scale * delta scale)."""

    location: np.ndarray  # (3,)
    rotation: np.ndarray  # (4,) [w, x, y, z], unit
    scale: np.ndarray  # (3,)

    @staticmethod
    def of(location, rotation, scale) -> "Deltas | None":
        """The deltas, or None when all are identity (nothing to compose)."""
        loc = np.asarray(location, dtype=np.float64)
        q = np.asarray(rotation, dtype=np.float64)
        s = np.asarray(scale, dtype=np.float64)
        if not np.any(loc) and np.all(s == 1.0) and np.array_equal(q, rotation_modes.IDENTITY_Q):
            return None
        return Deltas(loc, q, s)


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


def bake_frames(keys, opts: BakeOptions) -> np.ndarray:
    """The frames a bake keys between the first and last key: every (or every opts.step-th) whole
    frame, and the keys themselves."""
    grid = np.arange(np.ceil(keys[0]), np.floor(keys[-1]) + 1.0)
    if opts.keys == "STEP":
        grid = grid[(grid - grid[0]) % max(1, opts.step) == 0]
    return np.union1d(grid, keys)


def segment_params(keys, frames, eased=None):
    """Segment index and screw parameter u in [0, 1] for each frame.

    eased: None, or (at_frames (C, M), at_keys (C, K)): the original channels at the frames and at
    the keys; then each segment's u is the normalized progress of its most-changing channel
    (the original ease carried onto the screw).
    """
    seg = np.clip(np.searchsorted(keys, frames, side="right") - 1, 0, len(keys) - 2)
    u = (frames - keys[seg]) / (keys[seg + 1] - keys[seg])
    if eased is not None:
        at_f, at_k = eased
        span = at_k[:, 1:] - at_k[:, :-1]  # (channels, segments)
        best = np.argmax(np.abs(span), axis=0)
        for s in range(len(keys) - 1):
            c = best[s]
            if abs(span[c, s]) > 1e-9:
                m = seg == s
                u[m] = (at_f[c, m] - at_k[c, s]) / span[c, s]
    return seg, u


def interpolate(dq_keys, scale_keys, seg, u):
    """(quats (M, 4), translations (3, M), scales (3, M)) along the screws between dual-quaternion keys."""
    dq = rotkit.dq_sclerp(dq_keys[seg], dq_keys[seg + 1], u)
    q, t = rotkit.transform_from_dq(dq)
    return q, t.T, interpolate_scale(scale_keys, seg, u)


def interpolate_scale(scale_keys, seg, u):
    """Log-linear between key scales of the same sign (a mirrored axis keeps its sign), linear
    where the sign changes or a scale is zero: (3, M)."""
    s0, s1 = scale_keys[:, seg], scale_keys[:, seg + 1]
    same = s0 * s1 > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        loglin = np.sign(s0) * np.exp((1 - u) * np.log(np.where(same, np.abs(s0), 1))
                                      + u * np.log(np.where(same, np.abs(s1), 1)))
    return np.where(same, loglin, (1 - u) * s0 + u * s1)


def distance_tolerance(opts: BakeOptions, size: float) -> float:
    """The adaptive bake's distance tolerance in scene units: the absolute one if given, else the
    relative one times the target's size (a rig in centimetres gets a tolerance in centimetres)."""
    if opts.distance_tolerance is not None:
        return opts.distance_tolerance
    return opts.relative_tolerance * max(float(size), 1e-12)


def adaptive_frames(keys, frames, q_true, t_true, s_true, mode, rot_true, opts: BakeOptions, size: float = 1.0):
    """The fewest frames (the first and last key always included) whose LINEAR keys stay within tolerance
    (angle, distance: distance_tolerance(opts, size), scale: relative_tolerance): a boolean mask over frames."""
    dist_tol = distance_tolerance(opts, size)
    scale_tol = opts.relative_tolerance
    # The first and last key always; the keys in between only where the tolerance needs them (mocap keys
    # every frame: keeping them all would keep every frame).
    chosen = np.isin(frames, [keys[0], keys[-1]])
    for _ in range(64):
        f_sel = frames[chosen]
        approx_rot = np.vstack([np.interp(frames, f_sel, r[chosen]) for r in rot_true])
        q_approx = rotation_modes.quats_from_channels(approx_rot, mode)
        ang = rotkit.quat_angle(q_approx, q_true)
        loc = np.vstack([np.interp(frames, f_sel, r[chosen]) for r in t_true])
        dist = np.linalg.norm(loc - t_true, axis=0)
        sc = np.vstack([np.interp(frames, f_sel, r[chosen]) for r in s_true])
        serr = np.max(np.abs(sc - s_true) / np.maximum(np.abs(s_true), 1e-12), axis=0)
        bad = (ang > opts.angle_tolerance) | (dist > dist_tol) | (serr > scale_tol)
        if not bad.any():
            break
        # Per gap between chosen frames, add its worst frame.
        score = np.maximum.reduce([ang / opts.angle_tolerance, dist / dist_tol, serr / scale_tol])
        gap = np.cumsum(chosen) - 1
        for g in np.unique(gap[bad]):
            m = (gap == g) & ~chosen
            if m.any():
                idx = np.nonzero(m)[0]
                chosen[idx[np.argmax(score[idx])]] = True
    return chosen


def long_turns(label: str, mode: str, keys, rot_k) -> list[str]:
    """Key pairs between which the keyed channels (k, K) turn half a turn or more: a screw between two
    poses takes the shorter way (a 0 -> 360 degree spin bakes to no motion), so say so."""
    if mode in rotation_modes.EULER_ORDERS:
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
    return [f"{label}: between keys {pairs} the keys turn half a turn or more; the screw takes the shorter "
            "way there (add keys in between to keep the long turn)"]


TURN_SAMPLES = 8  # samples a frame of the source motion, for its turns between keys
HALF_TURN_DOT = 1e-3  # a segment is shorter than half a turn while |q_a . q(t)| stays above this (about 179.9 deg)


def turn_samples(keys, n: int = TURN_SAMPLES) -> np.ndarray:
    """The frames at which to sample the source motion between keys (n a frame, the keys included)."""
    keys = np.asarray(keys, dtype=np.float64)
    gaps = np.diff(keys)
    per = np.maximum(1, np.ceil(gaps * n)).astype(int)
    parts = [keys[i] + gaps[i] * np.arange(per[i]) / per[i] for i in range(len(gaps))]
    return np.concatenate(parts + [keys[-1:]]) if parts else keys.copy()


def turn_frames(keys, times, q) -> np.ndarray:
    """Frames to add as key poses so that between neighbouring keys the source motion turns less than half
    a turn: the screw between two poses takes the shorter way, which is then the way the source went.

    times: ascending frames at which the source rotations q (M, 4) were sampled (turn_samples: the keys
    among them). Per segment, greedily from its first key: the next key goes at the latest whole frame
    (else sample) up to which the source stays within half a turn of the segment's first pose (the relative
    rotation q_a^-1 q(t) of the continuous path keeps w = q_a . q(t) > 0), so the fewest are added."""
    times = np.asarray(times, dtype=np.float64)
    q = rotkit.quat_continuity(np.asarray(q, dtype=np.float64))
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    added = []
    at_key = np.searchsorted(times, keys)
    for i in range(len(keys) - 1):
        a, end = int(at_key[i]), int(at_key[i + 1])
        while True:
            dots = q[a + 1:end + 1] @ q[a]
            bad = np.flatnonzero(dots <= HALF_TURN_DOT)
            if len(bad) == 0:
                break
            first_bad = a + 1 + int(bad[0])
            span = np.arange(a + 1, first_bad)  # samples still within half a turn
            if len(span) == 0:
                break  # the source turns half a turn within one sample: nothing to add that would help
            whole = span[times[span] == np.round(times[span])]
            c = int(whole[-1]) if len(whole) else int(span[-1])
            added.append(times[c])
            a = c
    return np.array(added)


def turn_note(label: str, added) -> str:
    """The note of the key poses a bake added where the source turns half a turn or more between keys."""
    frames = ", ".join(f"{f:g}" for f in added[:8]) + (" ..." if len(added) > 8 else "")
    return (f"{label}: added {len(added)} key pose(s) from the source motion (frames {frames}) where it turns "
            "half a turn or more between keys, so the screw follows its turn")


@dataclass
class ScrewParams:
    frame_a: float
    frame_b: float
    axis: np.ndarray  # unit direction, in the channels' (parent or bone) space
    point: np.ndarray  # the point of the axis nearest the origin
    angle: float  # radians, [0, pi]
    displacement: float  # along the axis
    space: str

    @property
    def pitch(self) -> float:
        """Displacement per radian (inf for a pure translation)."""
        return self.displacement / self.angle if self.angle > 1e-12 else float("inf")


def segment_around(keys, frame: float) -> int | None:
    """Index i of the segment keys[i] -> keys[i + 1] at or before `frame` (the first or last segment
    outside the keys), or None with fewer than two keys."""
    if len(keys) < 2:
        return None
    return int(np.clip(np.searchsorted(keys, frame, side="right") - 1, 0, len(keys) - 2))


def screw_params(frames, loc, q, space: str) -> ScrewParams:
    """The screw taking pose A to pose B: frames (a, b), loc (3, 2), q (2, 4), in the channels' space."""
    dq = rotkit.dq_from_transform(q, loc.T)
    # B = D A: the motion D = B A^-1, expressed in the channels' space.
    d = rotkit.dq_mul(dq[1], rotkit.dq_conj(dq[0]))
    axis, point, angle, disp = rotkit.screw_from_dq(d)
    return ScrewParams(float(frames[0]), float(frames[1]), axis, point, float(angle), float(disp), space)
