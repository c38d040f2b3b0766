"""The F-curves of many Euler filter targets at once: each object's curves indexed once, and the keys of
many curves read in one pass, cut per curve and sampled (natively where rotkit evaluates them).
"""

import numpy as np

import rotkit

from ...blender import action_api, sampling
from ...blender import keys as key_io


def curve_index(ob, cache: dict) -> dict:
    """{(data_path, array_index): F-curve} of ob's action (its slot's curves), built once per object in cache:
    an armature's bones look their curves up there instead of searching the action for each."""
    key = ob.as_pointer()
    if key not in cache:
        index = {}
        for fc in action_api.fcurves(ob) or ():
            index.setdefault((fc.data_path, fc.array_index), fc)  # the first, as FCurves.find gives
        cache[key] = index
    return cache[key]


class CurveKeys:
    """The keys of many F-curves, read in one pass (keys.fcurve_key_arrays), cut per curve."""

    _PER_KEY = ("co", "handle_left", "handle_right", "interpolation")

    def __init__(self, curves):
        self.curves = curves
        self.arrays = key_io.fcurve_key_arrays(curves)
        self.starts = np.r_[0, np.cumsum(self.arrays["key_counts"])].astype(np.intp)
        self._native = None

    def channel(self, c: int) -> dict:
        """Curve c's keys as core.euler_filter.plan_channel takes them (views)."""
        span = slice(self.starts[c], self.starts[c + 1])
        out = {name: self.arrays[name][span] for name in ("co", "interpolation")}
        for name in ("handle_left", "handle_right"):  # the keys themselves when handles were not read
            out[name] = out["co"] if self.arrays[name] is self.arrays["co"] else self.arrays[name][span]
        return out

    def frames(self, c: int) -> np.ndarray:
        return self.arrays["co"][self.starts[c]:self.starts[c + 1], 0]

    def nonfinite(self) -> np.ndarray:
        """(C,) bool: curves with a NaN or inf key."""
        finite = np.isfinite(self.arrays["co"])
        if finite.all():
            return np.zeros(len(self.curves), dtype=bool)
        return np.add.reduceat((~finite).any(axis=1).astype(np.intp), self.starts[:-1]) > 0

    def sample(self, which, frames) -> np.ndarray:
        """(len(which), M) values of curves `which` (indices) at frames: natively (rotkit.fcurves_sample) when
        it evaluates them all, else through sampling.sample_curves (Blender's FCurve.evaluate for the rest)."""
        which = list(which)
        if self._native is None:  # once per curve (no modifiers, CONSTANT/LINEAR/BEZIER keys)
            self._native = np.array([key_io.fcurve_native_ok(fc, self.arrays["interpolation"][a:b])
                                     for fc, a, b in zip(self.curves, self.starts[:-1], self.starts[1:], strict=True)],
                                    dtype=bool)
        if which == list(range(which[0], which[0] + len(which))):  # contiguous: views
            span = slice(self.starts[which[0]], self.starts[which[-1] + 1])
            sub = {k: v[span] for k, v in self.arrays.items() if k in self._PER_KEY}
            sub.update({k: self.arrays[k][which[0]:which[-1] + 1] for k in ("key_counts", "extrapolation")})
        else:
            take = np.concatenate([np.arange(self.starts[c], self.starts[c + 1]) for c in which])
            sub = {k: (v[take] if k in self._PER_KEY else v[which]) for k, v in self.arrays.items()}
        if self._native[which].all():
            frames = np.asarray(frames, dtype=np.float64)
            counts = sub["key_counts"]
            if len(frames) and np.all(counts == len(frames)):
                x = sub["co"][:, 0].reshape(len(which), len(frames))
                if np.array_equal(x, np.broadcast_to(frames, x.shape)):
                    # Every curve keyed on exactly these frames (mocap): a curve's value at a key is that key's.
                    return sub["co"][:, 1].reshape(len(which), len(frames)).copy()
            return rotkit.fcurves_sample(frames=frames, **sub)
        return sampling.sample_curves([self.curves[c] for c in which], frames, sub)


def angles(held, rows, values) -> np.ndarray:
    """(m, 3) rotation_euler: `values` (len(rows), m) on the animated channels `rows`, `held` elsewhere."""
    out = np.repeat(np.asarray(held, dtype=np.float64)[None, :], values.shape[1], axis=0)
    out[:, rows] = values.T
    return out
