"""Sub-frame fidelity of a rotation-mode conversion, on arrays: the source sampled between frames, new keys
with Bezier handles fitted to its motion, keys placed where a tolerance needs them, and the largest angle
from the original between frames. (The sampling, conversion and slopes run natively, in one pass per
target: rotkit.fitted_conversion.)

One piece: the sampling grid, the fit, the key choice and the check all work on the same grid indices
and arrays (SubframeGrid, FittedSource), which split modules would have to pass back and forth."""

from dataclasses import dataclass

import numpy as np

import rotkit

from . import rotation_modes

# Sub-frame fidelity: fitted Bezier handles, a sub-frame check, adaptive keys ------------------------------
#
# The source is sampled on a grid that splits every frame interval into SUBFRAMES parts (the check
# samples) and adds points at +-EPS and +-2 EPS around every whole frame and key (for the one-sided
# derivatives there). The new channels are continuous along that whole grid (nearest Euler solution,
# quaternion hemisphere), so a fast spin keeps its turns. Each new key gets Bezier handles at 1/3 of its
# neighbouring key intervals, sloped by the derivative of the new channels there: d(new params)/dt, i.e.
# the source's angular velocity mapped through the inverse Jacobian of the new parametrisation (taken on
# the new channels' own continuous branch); left and right apart, so a kink (a linear or vector key of
# the source) stays a kink. Such handles make each segment a cubic Hermite curve in time (x(u) is linear),
# which follows the source to O(h^4) between the keys.

SUBFRAMES = 8
EPS = 1e-3  # frames
# Below this many radians a source angle's float32 rounding (at most 2^-24 of it: 2.4e-7 rad) is left out of
# the original motion at the check samples; above it they are converted from the source as Blender holds it.
HELD_EXACT = 4.0


@dataclass
class SubframeGrid:
    times: np.ndarray  # (T,) ascending
    check: np.ndarray  # (S,) indices into times of the check samples (SUBFRAMES per frame interval)
    whole: np.ndarray  # (S,) bool: the check sample is a frame of `every`
    at: np.ndarray  # (F,) indices into times of the frames of `every`
    minus: np.ndarray  # (F,) indices of every - EPS
    plus: np.ndarray  # (F,) ... + EPS
    kinks: np.ndarray  # (F,) bool: a frame where the source may have a kink (a key): one-sided slopes there
    minus2: np.ndarray  # (kinks,) indices of every - 2 EPS at those frames
    plus2: np.ndarray  # (kinks,) ... + 2 EPS
    eps: float
    every: np.ndarray  # (F,) the frames
    n: int  # check samples per frame interval

    @property
    def check_times(self) -> np.ndarray:
        return self.times[self.check]


@dataclass
class FrameGrid:
    """What the key choice needs of a SubframeGrid when the native conversion sampled the grid itself
    (rotkit.fitted_conversion): the frames, their kinks, the check samples and eps."""

    every: np.ndarray  # (F,)
    kinks: np.ndarray  # (F,) bool
    check_times: np.ndarray  # (S,)
    whole: np.ndarray  # (S,) bool: a frame of every
    eps: float
    n: int


def frame_grid(every, kinks, check_times, n: int = SUBFRAMES) -> FrameGrid:
    """The FrameGrid of the frames every with kinks (bool (F,)) and the check samples check_times."""
    every = np.asarray(every, dtype=np.float64)
    n = max(1, int(n))
    whole = np.zeros(len(check_times), bool)
    whole[::n] = True
    eps = EPS * min(1.0, float(np.diff(every).min()) * n) if len(every) > 1 else EPS
    return FrameGrid(every, np.asarray(kinks, bool), check_times, whole, eps, n)


def subframe_grid(every, n: int = SUBFRAMES, kinks=None) -> SubframeGrid:
    """The sampling grid of a conversion over the frames `every` (ascending: whole frames and keys): n check
    samples per frame interval, and +-EPS around every frame (+-2 EPS too where `kinks`, a boolean mask over
    every, default all: the source keys, where the slopes left and right may differ)."""
    every = np.asarray(every, dtype=np.float64)
    n = max(1, int(n))
    kinks = np.ones(len(every), bool) if kinks is None else np.asarray(kinks, bool)
    if len(every) > 1:
        gaps = np.diff(every)
        eps = EPS * min(1.0, float(gaps.min()) * n)
        check = np.r_[(every[:-1, None] + gaps[:, None] * (np.arange(n) / n)).ravel(), every[-1]]
    else:
        eps, check = EPS, every.copy()
    whole = np.zeros(len(check), bool)
    whole[::n] = True
    kf = every[kinks]
    times = np.r_[check, every - eps, every + eps, kf - 2 * eps, kf + 2 * eps]
    order = np.argsort(times, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    s, f, k = len(check), len(every), len(kf)
    check_idx = rank[:s]
    return SubframeGrid(times[order], check_idx, whole, check_idx[::n] if len(every) > 1 else check_idx,
                        rank[s:s + f], rank[s + f:s + 2 * f], kinks, rank[s + 2 * f:s + 2 * f + k],
                        rank[s + 2 * f + k:], eps, every, n)


def one_sided_slopes(values, grid: SubframeGrid):
    """(left, right) derivatives (k, F) of channels sampled on grid.times (k, T) at the frames of the grid:
    central differences where the source is smooth, second-order one-sided ones at its kinks (its keys:
    a kink keeps two slopes)."""
    v = values[:, grid.at]
    m1, p1 = values[:, grid.minus], values[:, grid.plus]
    left = (v - m1) / grid.eps
    right = (p1 - v) / grid.eps
    central = (p1 - m1) / (2.0 * grid.eps)
    left[:], right[:] = central, central
    kk = grid.kinks
    m2, p2 = values[:, grid.minus2], values[:, grid.plus2]
    left[:, kk] = (3.0 * v[:, kk] - 4.0 * m1[:, kk] + m2) / (2.0 * grid.eps)
    right[:, kk] = (-3.0 * v[:, kk] + 4.0 * p1[:, kk] - p2) / (2.0 * grid.eps)
    return left, right


def fitted_handles(frames, values, left, right):
    """(handle_left, handle_right), each (k, K, 2) as (frame, value): the handles of keys at frames (K,)
    with values (k, K) whose curves leave each key with slope `right` and reach it with `left` (k, K),
    at 1/3 of the neighbouring key intervals (the ends: of their one interval)."""
    frames = np.asarray(frames, dtype=np.float64)
    before, after = handle_reach(frames)
    k = values.shape[0]
    hl = np.empty((k, len(frames), 2))
    hr = np.empty((k, len(frames), 2))
    hl[:, :, 0] = frames - before
    hl[:, :, 1] = values - left * before
    hr[:, :, 0] = frames + after
    hr[:, :, 1] = values + right * after
    return hl, hr


def handle_reach(frames):
    """(before, after) (K,): how far in time fitted_handles' handles reach from keys at frames (K,), 1/3 of
    the key interval on each side (the ends: of their one interval; a lone key 1/3 frame)."""
    frames = np.asarray(frames, dtype=np.float64)
    if len(frames) > 1:
        gaps = np.diff(frames)
        return np.concatenate([gaps[:1], gaps]) / 3.0, np.concatenate([gaps, gaps[-1:]]) / 3.0
    return np.full(len(frames), 1.0 / 3.0), np.full(len(frames), 1.0 / 3.0)


def bezier_vec(frames, values, left, right, before, after) -> np.ndarray:
    """(K, 3, 2) float32 (handle_left, co, handle_right) of one curve's fitted keys (values, slopes left and
    right (K,)) with handles reaching before and after (handle_reach): fitted_handles' handles as Blender
    stores them, without (K, 2) arrays in between."""
    vec = np.empty((len(frames), 3, 2), dtype=np.float32)
    vec[:, 0, 0] = frames - before
    vec[:, 0, 1] = values - left * before
    vec[:, 1, 0], vec[:, 1, 1] = frames, values
    vec[:, 2, 0] = frames + after
    vec[:, 2, 1] = values + right * after
    return vec


def curve_arrays(frames, values, hl=None, hr=None, interpolation: str = "BEZIER") -> dict:
    """The keyframe arrays of k new curves with keys at frames (K,), values (k, K) and handles (k, K, 2)
    (None: on the keys), rounded to float32 as Blender stores them, for rotkit.fcurves_sample."""
    k, n = values.shape
    co = np.empty((k, n, 2))
    co[:, :, 0] = frames
    co[:, :, 1] = values
    f32 = lambda a: a.astype(np.float32).astype(np.float64).reshape(-1, 2)  # noqa: E731
    code = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}[interpolation]
    return {"co": f32(co), "handle_left": f32(co if hl is None else hl), "handle_right": f32(co if hr is None else hr),
            "interpolation": np.full(k * n, code, dtype=np.int32), "key_counts": np.full(k, n, dtype=np.int32),
            "extrapolation": np.zeros(k, dtype=np.int32)}


class KeySubsetSampler:
    """Samples F-curves (keyframe arrays, as curve_arrays gives them) at a few times by way of the keys those
    times need: both keys of each segment holding a time, and each curve's two first and two last keys (for
    the extrapolation). A segment depends on its own two keys alone, so rotkit.fcurves_sample gives the same
    values on the subset, without reading every key of long curves for a few times. __call__(times) -> (C, M)."""

    def __init__(self, arrays: dict):
        self.arrays = arrays
        counts = np.asarray(arrays["key_counts"], dtype=np.int64)
        self.starts = np.concatenate([[0], np.cumsum(counts)])
        self.counts = counts
        self._frames = None  # each curve's key frames, taken at the first subset (often never: no keys to add)

    def _key_frames(self):
        """(frames per curve, whether all curves are keyed at the same frames: then they share one search)."""
        if self._frames is None:
            co = self.arrays["co"]
            frames = [np.ascontiguousarray(co[a:a + n, 0]) for a, n in zip(self.starts[:-1], self.counts, strict=True)]
            self._frames = frames, all(len(x) == len(frames[0]) and np.array_equal(x, frames[0]) for x in frames)
        return self._frames

    def subset(self, times) -> dict:
        """The keyframe arrays of the keys evaluating at times (M,) needs (all of them when that is most)."""
        times = np.asarray(times, dtype=np.float64)
        arrays = self.arrays
        if not len(times) or len(arrays["co"]) <= 8 * len(times) + 8 * len(self.counts):
            return arrays
        frames, same = self._key_frames()
        keep, new_counts, idx = [], [], None
        for c, (a, n) in enumerate(zip(self.starts[:-1].tolist(), self.counts.tolist(), strict=True)):
            if idx is None or not same:
                seg = np.searchsorted(frames[c], times, side="right") - 1
                np.clip(seg, 0, max(n - 2, 0), out=seg)
                idx = np.unique(np.concatenate([seg, seg + 1, [0, 1, n - 2, n - 1]]).clip(0, n - 1))
            keep.append(a + idx)
            new_counts.append(len(idx))
        keep = np.concatenate(keep)
        out = dict(arrays)
        for name in ("co", "handle_left", "handle_right", "interpolation"):
            out[name] = arrays[name][keep]
        out["key_counts"] = np.array(new_counts, dtype=np.int32)
        return out

    def __call__(self, times) -> np.ndarray:
        times = np.asarray(times, dtype=np.float64)
        return rotkit.fcurves_sample(frames=times, **self.subset(times))


def evaluate_curves(arrays: dict, times) -> np.ndarray:
    """(k, T): the curves of curve_arrays at times, natively, as Blender evaluates them."""
    return rotkit.fcurves_sample(frames=np.asarray(times, dtype=np.float64), **arrays)


def hermite(kt, kv, kl, kr, times) -> np.ndarray:
    """(k, T): the curves through keys at kt (K,) with values kv and slopes kl (arriving), kr (leaving),
    (k, K), at times: each segment the cubic Hermite in time that fitted_handles' Bezier handles make
    (constant outside the keys). The values as Blender stores them (float32)."""
    kt = np.asarray(kt, dtype=np.float64)
    times = np.asarray(times, dtype=np.float64)
    kv = round32(kv)
    if len(kt) < 2:
        return np.repeat(kv[:, :1], len(times), axis=1)
    n, r = divmod(len(times) - 1, len(kt) - 1)
    if r == 0 and n >= 1 and np.array_equal(times[::n], kt):  # n samples in every key interval: in blocks
        u = (times[:-1].reshape(len(kt) - 1, n) - kt[:-1, None]) / np.diff(kt)[:, None]
        if np.allclose(u, u[0], rtol=0, atol=1e-9):  # evenly: the basis once for all
            h = np.diff(kt)[None, :, None]
            u = u[0]
            u2, u3 = u * u, u * u * u
            out = ((2 * u3 - 3 * u2 + 1) * kv[:, :-1, None] + (-2 * u3 + 3 * u2) * kv[:, 1:, None]
                   + (u3 - 2 * u2 + u) * (h * kr[:, :-1, None]) + (u3 - u2) * (h * kl[:, 1:, None]))
            return np.concatenate([out.reshape(len(kv), -1), kv[:, -1:]], axis=1)
    seg = np.clip(np.searchsorted(kt, times, side="right") - 1, 0, len(kt) - 2)
    h = kt[seg + 1] - kt[seg]
    u = np.clip((times - kt[seg]) / h, 0.0, 1.0)
    u2 = u * u
    u3 = u2 * u
    out = (2 * u3 - 3 * u2 + 1) * kv[:, seg] + (-2 * u3 + 3 * u2) * kv[:, seg + 1]
    out += ((u3 - 2 * u2 + u) * h) * kr[:, seg] + ((u3 - u2) * h) * kl[:, seg + 1]
    return out


def hermite_angles(kt, kv, kl, kr, times, mode: str, delta, original) -> np.ndarray:
    """(T,) angles (radians) between the curves of hermite(kt, kv, kl, kr, times) read in `mode` under `delta`
    and original (T, 4): angles_to of them, in one native pass (no (k, T) curves in between)."""
    times = np.asarray(times, dtype=np.float64)
    if not len(times):
        return np.zeros(0)
    return rotkit.hermite_angles(np.asarray(kt, dtype=np.float64), kv, kl, kr, times, mode, delta, original)


def angles_to(now, mode: str, delta, original) -> np.ndarray:
    """(T,) angles (radians) between the rotations of channels now (k, T) in `mode` under `delta` and
    original (T, 4)."""
    q_now = rotation_modes.quats_from_channels(now, mode)
    if not np.array_equal(delta, rotation_modes.IDENTITY_Q):
        q_now = rotkit.quat_mul(delta, q_now)
    return quat_angles(q_now, original)


def quat_angles(p, q) -> np.ndarray:
    """(M,) angles between unit quaternions p and q (M, 4): 4 atan2(|p - q|, |p + q|) on one hemisphere."""
    q = np.where(np.einsum("ij,ij->i", p, q)[:, None] < 0, -q, q)
    d, s = p - q, p + q
    return 4.0 * np.arctan2(np.sqrt(np.einsum("ij,ij->i", d, d)), np.sqrt(np.einsum("ij,ij->i", s, s)))


def round32(a) -> np.ndarray:
    """Values as Blender's float32 properties hold them."""
    return np.asarray(a, dtype=np.float64).astype(np.float32).astype(np.float64)


def nearest_channels(q, mode: str, ref) -> np.ndarray:
    """(k, M) channels in `mode` of the rotations q (M, 4), each the set nearest the channels ref (k, M)
    (the Euler solution, quaternion sign, axis-angle sign and turn)."""
    q = np.asarray(q, dtype=np.float64)
    ref = np.asarray(ref, dtype=np.float64)
    if mode == "QUATERNION":
        flip = np.sum(q * ref.T, axis=1) < 0
        return np.where(flip[:, None], -q, q).T.copy()
    if mode == "AXIS_ANGLE":
        vec = q[:, 1:]
        s = np.linalg.norm(vec, axis=1)
        angle = 2.0 * np.arctan2(s, q[:, 0])
        axis = np.where(s[:, None] > 0, vec / np.where(s > 0, s, 1.0)[:, None], ref[1:].T)
        flip = np.sum(axis * ref[1:].T, axis=1) < 0
        angle, axis = np.where(flip, -angle, angle), np.where(flip[:, None], -axis, axis)
        angle = angle + 2.0 * np.pi * np.round((ref[0] - angle) / (2.0 * np.pi))
        return np.column_stack([angle, axis]).T.copy()
    return rotkit.euler_from_quat(q, mode, compatible=ref.T).T.copy()


@dataclass
class FittedSource:
    """A source motion converted on a SubframeGrid: the new channels and their slopes at the frames of
    the grid, and the original rotations at its check samples."""

    values: np.ndarray  # (k, F) new channels at the frames (from the source as Blender holds it)
    left: np.ndarray  # (k, F) d(new channels)/dt arriving at each frame
    right: np.ndarray  # (k, F) ... leaving it
    original: np.ndarray  # (S, 4) the original rotations (source delta included) at the check samples
    dense: np.ndarray | None  # (k, T) the new channels on the whole grid, continuous (None: not kept)
    angles: np.ndarray | None = None  # (S,) the check of keys on every frame, if measured


def convert_fitted(src, grid: SubframeGrid, src_mode: str, mode: str, d_src, d_dst) -> FittedSource:
    """The conversion of source channels src (k, T), sampled on grid.times in double precision, with the
    deltas as in convert_channels. The new channels follow the source continuously along the whole grid
    (turns kept); the slopes come from that continuous sequence; the key values and the original are taken
    from the source as Blender's float32 properties hold it (at large angles that differs). Natively
    (rotkit.fitted_conversion_of_samples: grid.times are its fit_grid_times)."""
    r = rotkit.fitted_conversion_of_samples(src, grid.every, grid.kinks.astype(np.int32), grid.n, src_mode, mode,
                                            d_src, d_dst, dense=True)
    return FittedSource(r["values"], r["left"], r["right"], r["original"], r["dense"])


def convert_fitted_curves(arrays: dict, rows, held, every, kinks, src_mode: str, mode: str, d_src, d_dst,
                          check: bool = True, n: int = SUBFRAMES) -> tuple[FittedSource, FrameGrid]:
    """convert_fitted of source F-curves (their keyframe arrays, as fcurves_sample takes them; curve i
    animates source channel rows[i], the others hold held (k,)) on the grid of the frames every (kinks:
    bool (F,), the source keys), sampled natively in the same pass (rotkit.fitted_conversion). check: also
    measure keys on every frame at the check samples (FittedSource.angles). No (k, T) arrays are made."""
    r = rotkit.fitted_conversion(arrays["co"], arrays["handle_left"], arrays["handle_right"], arrays["interpolation"],
                                 arrays["key_counts"], arrays["extrapolation"], np.asarray(rows, dtype=np.int32),
                                 np.asarray(held, dtype=np.float64), every, np.asarray(kinks, dtype=np.int32), n,
                                 src_mode, mode, d_src, d_dst, check=check)
    fs = FittedSource(r["values"], r["left"], r["right"], r["original"], None, r.get("angles"))
    return fs, frame_grid(every, kinks, r["check_times"], n)


def near_slopes(src5, src_mode: str, mode: str, d_src, d_dst, ref, eps: float):
    """(values, left, right) (k, m) of the new channels at m times, from the source src5 (k, 5 m) sampled
    at t - 2 eps, t - eps, t, t + eps, t + 2 eps for each time (in that order, time after time), each the
    set nearest ref (k, m) (the continuous channels there). Values from the source as Blender holds it."""
    k5 = src5.shape[1]
    m = k5 // 5

    def quats(s):
        q = rotation_modes.quats_from_channels(s, src_mode)
        if not np.array_equal(d_src, rotation_modes.IDENTITY_Q):
            q = rotkit.quat_mul(d_src, q)
        if not np.array_equal(d_dst, rotation_modes.IDENTITY_Q):
            q = rotkit.quat_mul(rotkit.quat_conj(d_dst), q)
        return q

    same = mode in rotation_modes.EULER_ORDERS and src_mode == mode and (
        np.array_equal(d_src, d_dst) or np.array_equal(d_src, -d_dst))
    ref5 = np.repeat(ref, 5, axis=1)
    v5 = src5 if same else nearest_channels(quats(src5), mode, ref5)
    v5 = v5.reshape(len(v5), m, 5)
    left = (3.0 * v5[:, :, 2] - 4.0 * v5[:, :, 1] + v5[:, :, 0]) / (2.0 * eps)
    right = (-3.0 * v5[:, :, 2] + 4.0 * v5[:, :, 3] - v5[:, :, 4]) / (2.0 * eps)
    held = round32(src5.reshape(len(src5), m, 5)[:, :, 2])
    values = held if same else nearest_channels(quats(held), mode, ref)
    return values, left, right


@dataclass
class FittedKeys:
    """Keys of a fitted conversion: their times, channel values and slopes."""

    frames: np.ndarray  # (K,)
    values: np.ndarray  # (k, K)
    left: np.ndarray
    right: np.ndarray
    subframe_keys: int  # of them, how many are between whole frames (added where a frame's curve strayed)
    subframe: float = 0.0  # the largest angle from the original at the check samples (radians)
    whole_frame: float = 0.0  # ... at whole frames
    worst_time: float = 0.0  # where the largest is


class SourceSampler:
    """The source motion between the grid's samples, for choose_keys: sample(times (M,)) -> the source
    channels (k, M) in double precision (the boundary reads the curves). values_at gives the new channels
    and their slopes at any times, taken nearest the continuous channels `dense` on the grid (interpolated
    between its samples) or, without dense (a FrameGrid), nearest the channels that follow the source
    continuously from the key values `keys` (k, F) at the frame before, along the grid's samples there;
    original_at the original rotations there."""

    def __init__(self, sample, grid, dense, src_mode: str, mode: str, d_src, d_dst, keys=None):
        self.sample, self.grid, self.dense, self.keys = sample, grid, dense, keys
        self.src_mode, self.mode, self.d_src, self.d_dst = src_mode, mode, d_src, d_dst

    def values_at(self, times):
        times = np.asarray(times, dtype=np.float64)
        offs = np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) * self.grid.eps
        src5 = self.sample((times[:, None] + offs).ravel())
        if self.dense is not None:
            ref = np.vstack([np.interp(times, self.grid.times, row) for row in self.dense])
        else:
            ref = self._followed(times)
        return near_slopes(src5, self.src_mode, self.mode, self.d_src, self.d_dst, ref, self.grid.eps)

    def _followed(self, times) -> np.ndarray:
        """(k, M) the new channels at times (M,), each followed continuously from the key values at the frame
        before along the grid's samples between (the frame's +eps (+2 eps), the check samples before it); the
        source sampled once for all."""
        g = self.grid
        paths, frames = [], []
        for t in times:
            i = int(np.clip(np.searchsorted(g.every, t, side="right") - 1, 0, len(g.every) - 1))
            f = g.every[i]
            w = [f + g.eps] + ([f + 2 * g.eps] if g.kinks[i] else [])
            if i + 1 < len(g.every):
                gap = g.every[i + 1] - f
                w += [x for x in f + gap * (np.arange(1, g.n) / g.n) if x < t]
            paths.append(np.array([x for x in w if x < t] + [t]))
            frames.append(i)
        q_all = rotation_modes.quats_from_channels(self.sample(np.concatenate(paths)), self.src_mode)
        q_all = rotkit.quat_mul(rotkit.quat_conj(self.d_dst), rotkit.quat_mul(self.d_src, q_all))
        ends = np.cumsum([len(w) for w in paths])
        return np.column_stack([
            rotation_modes.channels_from_quats(q_all[e - len(w):e], self.mode, start=self.keys[:, i])[:, -1]
            for w, e, i in zip(paths, ends, frames, strict=True)]) if len(paths) else np.zeros((len(self.keys), 0))

    def original_at(self, times):
        q = rotation_modes.quats_from_channels(round32(self.sample(np.asarray(times, dtype=np.float64))),
                                               self.src_mode)
        return q if np.array_equal(self.d_src, rotation_modes.IDENTITY_Q) else rotkit.quat_mul(self.d_src, q)


MIN_KEY_GAP = 1.0 / 256  # frames: keys between frames go no closer than this


def choose_keys(density: str, keys, every, fs: FittedSource, grid: SubframeGrid, mode: str, delta,
                tolerance: float, step: int = 1, source: SourceSampler | None = None,
                max_rounds: int = 64) -> FittedKeys:
    """The keys of a fitted conversion: every frame; a step grid and the source keys; the source keys and the
    fewest frames more that keep `tolerance` (radians) at every check sample ('source'); or the fewest frames
    at all, from the first and last ('adaptive'). Where the curve between two neighbouring chosen frames
    still strays (a spin too fast, a gimbal pass), keys go between frames too (every density but 'step';
    source: the source motion there; None: whole frames only), and every key interval shorter than a frame
    is checked at SUBFRAMES samples of its own. Greedy: per interval that strays, the whole frame nearest its
    worst sample is added, else a key at that sample, until none strays (or no interval can take a key)."""
    n = (len(grid.check_times) - 1) // max(1, len(every) - 1) if len(every) > 1 else 1
    if (density == "every" and fs.angles is not None and len(every) > 1 and not np.any(fs.angles > tolerance)
            and (source is None or float(np.diff(every).min()) >= 1.0 - 1e-9)):
        # Keys on every frame, measured already (the native pass) and nowhere astray, no key interval under a
        # frame (which would be measured at samples of its own): nothing to add.
        fk = FittedKeys(np.asarray(every, dtype=np.float64), fs.values, fs.left, fs.right, 0)
        return _finished(fk, grid, mode, delta, fs, source, (grid.check_times, fs.angles))
    if (density == "every" and fs.angles is not None and len(every) > 1 and source is not None
            and float(np.diff(every).min()) >= 1.0 - 1e-9):
        return _every_refined(every, fs, grid, mode, delta, tolerance, source, max_rounds)
    if density == "every":
        chosen = np.ones(len(every), bool)
    elif density == "step":
        first = np.ceil(keys[0])
        chosen = ((every == np.round(every)) & ((every - first) % max(1, step) == 0)) | np.isin(every, keys)
    else:
        chosen = np.isin(every, keys) if density == "source" else np.isin(every, [every[0], every[-1]])
    kt, kv, kl, kr = every[chosen], fs.values[:, chosen], fs.left[:, chosen], fs.right[:, chosen]
    if density == "step" or len(kt) < 2:
        return _finished(FittedKeys(kt, kv, kl, kr, 0), grid, mode, delta, fs, source)
    t_check = grid.check_times
    free = np.ones(len(every), bool)  # frames of `every` not yet keys
    free[chosen] = False
    u_short = np.arange(1, n) / n

    def angles(times, q):
        return hermite_angles(kt, kv, kl, kr, times, mode, delta, q)

    def short_samples(lo_hi):
        """SUBFRAMES samples of their own in the key intervals (lo, hi) shorter than a frame."""
        if source is None or not len(lo_hi):
            return np.zeros(0), np.zeros((0, 4))
        lo_hi = lo_hi[lo_hi[:, 1] - lo_hi[:, 0] < 1.0 - 1e-9]
        if not len(lo_hi):
            return np.zeros(0), np.zeros((0, 4))
        t = (lo_hi[:, :1] + (lo_hi[:, 1:] - lo_hi[:, :1]) * u_short).ravel()
        return t, source.original_at(t)

    ang = fs.angles if density == "every" and fs.angles is not None else angles(t_check, fs.original)
    x_t, x_q = short_samples(np.column_stack([kt[:-1], kt[1:]]))
    x_ang = angles(x_t, x_q) if len(x_t) else np.zeros(0)
    for _ in range(max_rounds):
        t_bad = np.r_[t_check[ang > tolerance], x_t[x_ang > tolerance]]
        a_bad = np.r_[ang[ang > tolerance], x_ang[x_ang > tolerance]]
        if not len(t_bad):
            break
        gap = np.clip(np.searchsorted(kt, t_bad, side="right") - 1, 0, len(kt) - 2)
        new_frames, new_times, changed = [], [], []
        for g in np.unique(gap):
            m = gap == g
            worst = t_bad[m][np.argmax(a_bad[m])]
            lo, hi = kt[g], kt[g + 1]
            i0, i1 = np.searchsorted(every, lo, side="right"), np.searchsorted(every, hi, side="left")
            inner = i0 + np.flatnonzero(free[i0:i1])  # the free frames strictly between lo and hi
            if len(inner):
                new_frames.append(inner[np.argmin(np.abs(every[inner] - worst))])
            elif source is not None and hi - lo >= 2 * MIN_KEY_GAP:
                new_times.append(float(np.clip(worst, lo + MIN_KEY_GAP, hi - MIN_KEY_GAP)))
            else:
                continue
            changed.append((lo, hi))
        if not changed:
            break  # no interval could take another key
        add_t = [every[new_frames]]
        add_v, add_l, add_r = [fs.values[:, new_frames]], [fs.left[:, new_frames]], [fs.right[:, new_frames]]
        free[new_frames] = False
        if new_times:
            v, lft, rgt = source.values_at(np.array(new_times))
            add_t.append(np.array(new_times))
            add_v.append(v)
            add_l.append(lft)
            add_r.append(rgt)
        kt = np.concatenate([kt, *add_t])
        order = np.argsort(kt, kind="stable")
        kt = kt[order]
        kv, kl, kr = (np.concatenate([a, *b], axis=1)[:, order] for a, b in ((kv, add_v), (kl, add_l), (kr, add_r)))
        # Only the changed intervals' curves changed: measure there again.
        changed = np.array(changed)
        lo_i = np.searchsorted(t_check, changed[:, 0], side="right")
        hi_i = np.searchsorted(t_check, changed[:, 1], side="left")
        idx = np.concatenate([np.arange(a, b) for a, b in zip(lo_i, hi_i, strict=True)]) if len(changed) else []
        idx = np.asarray(idx, dtype=int)
        if len(idx):
            ang[idx] = angles(t_check[idx], fs.original[idx])
        inside = np.zeros(len(x_t), bool)
        for lo, hi in changed:
            inside |= (x_t > lo) & (x_t < hi)
        k0 = np.searchsorted(kt, changed[:, 0])
        k1 = np.searchsorted(kt, changed[:, 1])
        pieces = np.array([(kt[j], kt[j + 1]) for a, b in zip(k0, k1, strict=True) for j in range(a, b)])
        n_t, n_q = short_samples(pieces.reshape(-1, 2))
        x_t, x_q = np.r_[x_t[~inside], n_t], np.vstack([x_q[~inside], n_q])
        x_ang = np.r_[x_ang[~inside], angles(n_t, n_q) if len(n_t) else np.zeros(0)]
    sub = int(np.count_nonzero(~np.isin(kt, every))) if len(kt) != np.count_nonzero(~free) else 0
    t_all, a_all = np.r_[t_check, x_t], np.r_[ang, x_ang]
    return _finished(FittedKeys(kt, kv, kl, kr, sub), grid, mode, delta, fs, source, (t_all, a_all))


def _every_refined(every, fs: FittedSource, grid, mode: str, delta, tolerance: float, source: SourceSampler,
                   max_rounds: int) -> FittedKeys:
    """choose_keys' loop for keys on every frame, no key interval under a frame, measured by the native pass
    (fs.angles): the same keys, placed interval by interval. A key between two frames changes the curve of
    its own frame interval alone, so each interval that strays is refined on small arrays of its own (its
    keys, its check samples, the samples of its pieces under a frame), the source sampled once a round for
    all of them, and the frames' arrays are joined once at the end."""
    t_check, n = grid.check_times, grid.n
    ang = fs.angles.copy()
    u_short = np.arange(1, n) / n
    last = len(every) - 2
    bad = np.flatnonzero(ang > tolerance)
    groups = []  # per straying frame interval: [keys t, values, left, right, check idx, own t, own q, own angles]
    for g in np.unique(np.clip(np.searchsorted(every, t_check[bad], side="right") - 1, 0, last)).tolist():
        # Frame interval g's check samples: n of them from its frame on (and the last frame, in the last).
        idx = np.arange(g * n, (g + 1) * n + (g == last))
        sl = slice(g, g + 2)
        groups.append([every[sl].copy(), fs.values[:, sl], fs.left[:, sl], fs.right[:, sl], idx,
                       np.zeros(0), np.zeros((0, 4)), np.zeros(0)])
    for _ in range(max_rounds):
        asks = []  # (group, new key time)
        for gi, (kt, _kv, _kl, _kr, idx, x_t, _xq, x_ang) in enumerate(groups):
            a_idx = ang[idx]
            t_bad = np.concatenate([t_check[idx][a_idx > tolerance], x_t[x_ang > tolerance]])
            a_bad = np.concatenate([a_idx[a_idx > tolerance], x_ang[x_ang > tolerance]])
            if not len(t_bad):
                continue
            sub = np.clip(np.searchsorted(kt, t_bad, side="right") - 1, 0, len(kt) - 2)
            for j in np.unique(sub):
                m = sub == j
                worst = t_bad[m][np.argmax(a_bad[m])]
                lo, hi = kt[j], kt[j + 1]
                if hi - lo >= 2 * MIN_KEY_GAP:
                    asks.append((gi, float(np.clip(worst, lo + MIN_KEY_GAP, hi - MIN_KEY_GAP))))
        if not asks:
            break
        v, lft, rgt = source.values_at(np.array([t for _, t in asks]))
        touched = {}
        for a, (gi, t) in enumerate(asks):
            grp = groups[gi]
            kt = np.r_[grp[0], t]
            order = np.argsort(kt, kind="stable")
            grp[0] = kt[order]
            for slot, col in ((1, v), (2, lft), (3, rgt)):
                grp[slot] = np.concatenate([grp[slot], col[:, a:a + 1]], axis=1)[:, order]
            touched.setdefault(gi, []).append(t)
        # The pieces under a frame that the new keys made: their own samples (the source once for all).
        new_t, owners = [], []
        for gi, added in touched.items():
            kt, x_t = groups[gi][0], groups[gi][5]
            pieces = [(kt[j], kt[j + 1]) for j in range(len(kt) - 1)
                      if kt[j] in added or kt[j + 1] in added]
            pieces = np.array([p for p in pieces if p[1] - p[0] < 1.0 - 1e-9]).reshape(-1, 2)
            stale = np.zeros(len(x_t), bool)
            for lo, hi in pieces:
                stale |= (x_t > lo) & (x_t < hi)
            groups[gi][5], groups[gi][6], groups[gi][7] = x_t[~stale], groups[gi][6][~stale], groups[gi][7][~stale]
            t = (pieces[:, :1] + (pieces[:, 1:] - pieces[:, :1]) * u_short).ravel()
            new_t.append(t)
            owners.append(gi)
        q_new = source.original_at(np.concatenate(new_t)) if sum(len(t) for t in new_t) else np.zeros((0, 4))
        at = 0
        for gi, t in zip(owners, new_t, strict=True):
            kt, kv, kl, kr, idx, x_t, x_q, x_ang = groups[gi]
            q = q_new[at:at + len(t)]
            at += len(t)
            x_t, x_q = np.concatenate([x_t, t]), np.vstack([x_q, q])
            both = hermite_angles(kt, kv, kl, kr, np.concatenate([t_check[idx], x_t]), mode, delta,
                                  np.vstack([fs.original[idx], x_q]))
            ang[idx] = both[:len(idx)]
            groups[gi][5], groups[gi][6], groups[gi][7] = x_t, x_q, both[len(idx):]
    extra_t = [grp[0][1:-1] for grp in groups]
    kt = np.concatenate([every, *extra_t])
    order = np.argsort(kt, kind="stable")
    kt = kt[order]
    kv, kl, kr = (np.concatenate([full, *(grp[slot][:, 1:-1] for grp in groups)], axis=1)[:, order]
                  for slot, full in ((1, fs.values), (2, fs.left), (3, fs.right)))
    sub = int(sum(len(t) for t in extra_t))
    t_all = np.concatenate([t_check, *(grp[5] for grp in groups)])
    a_all = np.concatenate([ang, *(grp[7] for grp in groups)])
    return _finished(FittedKeys(kt, kv, kl, kr, sub), grid, mode, delta, fs, source, (t_all, a_all))


def _finished(fk: FittedKeys, grid, mode, delta, fs, source, done=None) -> FittedKeys:
    """fk with its fidelity: the largest angles from the original at every check sample (and SUBFRAMES
    samples in each key interval shorter than a frame), and at whole frames (done: (times, angles) already
    measured so)."""
    t_check = grid.check_times
    kt = fk.frames
    if done is not None:
        t_all, ang = done
    else:
        t_all, q_all = t_check, fs.original
        short = np.flatnonzero(np.diff(kt) < 1.0 - 1e-9)
        n = (len(t_check) - 1) // max(1, len(grid.every) - 1) if len(grid.every) > 1 else 1
        if len(short) and source is not None:
            extra = (kt[short, None] + np.diff(kt)[short, None] * (np.arange(1, n) / n)).ravel()
            t_all, q_all = np.r_[t_check, extra], np.vstack([fs.original, source.original_at(extra)])
        ang = hermite_angles(kt, fk.values, fk.left, fk.right, t_all, mode, delta, q_all)
    i = int(np.argmax(ang)) if len(ang) else 0
    fk.subframe = float(ang[i]) if len(ang) else 0.0
    fk.worst_time = float(t_all[i]) if len(ang) else float(kt[0])
    fk.whole_frame = float(ang[:len(t_check)][grid.whole].max()) if len(ang) else 0.0
    return fk
