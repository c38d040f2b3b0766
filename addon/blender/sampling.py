"""Sampling animated channels over many frames at once, without frame_set.

F-curves are read in bulk (keys.fcurve_key_arrays) and evaluated natively
(rotkit.fcurves_sample); a curve the native evaluator does not cover (easing
modes, F-curve modifiers) falls back to Blender's FCurve.evaluate.
"""

import numpy as np
from mathutils import Euler, Quaternion, Vector

import rotkit

from ..core import fitting
from ..core.rotation_modes import channel_path, rotation_path
from . import action_api
from . import keys as key_io


def sample_curves(curves, frames: np.ndarray, arrays=None) -> np.ndarray:
    """(C, M) values of C F-curves at M frames (arrays: their fcurve_key_arrays, if already read)."""
    frames = np.asarray(frames, dtype=np.float64)
    out = np.empty((len(curves), len(frames)))
    if not curves:
        return out
    if arrays is None:
        arrays = key_io.fcurve_key_arrays(curves)
    starts = np.r_[0, np.cumsum(arrays["key_counts"])]
    native = [i for i, fc in enumerate(curves)
              if key_io.fcurve_native_ok(fc, arrays["interpolation"][starts[i]:starts[i + 1]])]
    if len(native) < len(curves):
        keep = np.concatenate([np.arange(starts[i], starts[i + 1]) for i in native]) if native else []
        arrays = {k: (v[keep] if k in ("co", "handle_left", "handle_right", "interpolation") else v[native])
                  for k, v in arrays.items()}
    if native:
        bad = ~np.all(np.isfinite(arrays["co"]), axis=1)
        if bad.any():
            fc = curves[native[int(np.searchsorted(np.cumsum(arrays["key_counts"]), np.argmax(bad), side="right"))]]
            raise ValueError(f"{fc.data_path}[{fc.array_index}] has a NaN or inf key")
        out[native] = rotkit.fcurves_sample(frames=frames, **arrays)
    for i, fc in enumerate(curves):
        if i not in native:
            out[i] = [fc.evaluate(f) for f in frames]
    return out


def _animated_curves(id_data, owner_path: str, prop: str, size: int):
    """(curves, rows): the unmuted F-curves with keys of owner.prop's components, and which components."""
    path = channel_path(owner_path, prop)
    curves, rows = [], []
    for i in range(size):
        fc = action_api.find_fcurve(id_data, path, i)
        if fc is not None and len(fc.keyframe_points) and not fc.mute:
            curves.append(fc)
            rows.append(i)
    return curves, rows


def _held(owner, prop: str, size: int, m: int) -> np.ndarray:
    """(size, m): owner.prop's current value at every one of m frames."""
    current = np.array(getattr(owner, prop), dtype=np.float64).reshape(size)
    return np.repeat(current[:, None], m, axis=1)


def sample_property(id_data, owner, owner_path: str, prop: str, size: int, frames) -> np.ndarray:
    """(size, M) values of owner.prop at frames; unanimated components hold their current value."""
    frames = np.asarray(frames, dtype=np.float64)
    out = _held(owner, prop, size, len(frames))
    curves, rows = _animated_curves(id_data, owner_path, prop, size)
    if curves:
        out[rows] = sample_curves(curves, frames)
    return out


def sample_over_keys(id_data, owner, owner_path: str, prop: str, size: int, make_frames):
    """(keys, frames, values (size, M)) for owner.prop: its key frames (all components),
    frames = make_frames(keys), and its values there. The keyframes are read once."""
    curves, rows = _animated_curves(id_data, owner_path, prop, size)
    if not curves:
        return np.empty(0), np.empty(0), np.empty((size, 0))
    arrays = key_io.fcurve_key_arrays(curves)
    x = arrays["co"][:, 0]
    counts = arrays["key_counts"]
    n0 = int(counts[0])
    if np.all(counts == n0) and np.array_equal(x.reshape(len(counts), n0), np.broadcast_to(x[:n0], (len(counts), n0))):
        keys = x[:n0].copy()  # the usual case: every component keyed on the same frames (sorted already)
    else:
        keys = np.unique(x)
    frames = np.asarray(make_frames(keys), dtype=np.float64)
    out = _held(owner, prop, size, len(frames))
    out[rows] = sample_curves(curves, frames, arrays)
    return keys, frames, out


def source_curves(id_data, owner, owner_path: str, prop: str, size: int):
    """(keys, arrays, rows, held, native) for owner.prop: its key frames (all components), the
    fcurve_key_arrays of its animated components' curves, which component each curve is, the current
    values (size,) of the components (the unanimated ones hold them), and whether rotkit evaluates every
    curve (native: no easing modes, no NaN keys). None when no component is animated. The keys are read
    once; nothing is sampled."""
    curves, rows = _animated_curves(id_data, owner_path, prop, size)
    if not curves:
        return None
    arrays = key_io.fcurve_key_arrays(curves)
    x = arrays["co"][:, 0]
    counts = arrays["key_counts"]
    n0 = int(counts[0])
    if np.all(counts == n0) and np.array_equal(x.reshape(len(counts), n0), np.broadcast_to(x[:n0], (len(counts), n0))):
        keys = x[:n0].copy()
    else:
        keys = np.unique(x)
    starts = np.r_[0, np.cumsum(counts)]
    native = all(key_io.fcurve_native_ok(fc, arrays["interpolation"][starts[i]:starts[i + 1]])
                 for i, fc in enumerate(curves)) and bool(np.all(np.isfinite(arrays["co"])))
    held = np.array(getattr(owner, prop), dtype=np.float64).reshape(size)
    return keys, arrays, np.array(rows, dtype=np.int32), held, native


def source_sampler(arrays: dict, rows, held):
    """sample(frames (M,)) -> (size, M) values at frames of the components source_curves read (native curves
    only): curve i's values in row rows[i], the others hold held. No keys are read again, and a few frames
    evaluate only the keys they need (fitting.KeySubsetSampler)."""
    curves = fitting.KeySubsetSampler(arrays)
    held = np.asarray(held, dtype=np.float64)

    def sample(frames):
        frames = np.asarray(frames, dtype=np.float64)
        out = np.repeat(held[:, None], len(frames), axis=1)
        out[rows] = curves(frames)
        return out

    return sample


def key_frames(id_data, paths) -> np.ndarray:
    """Sorted unique keyframe frames over all F-curves whose data path is in paths."""
    curves = action_api.fcurves(id_data)
    frames = []
    if curves is not None:
        for fc in curves:
            if fc.data_path in paths and len(fc.keyframe_points):
                co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
                fc.keyframe_points.foreach_get("co", co)
                frames.append(co[0::2])
    return np.unique(np.concatenate(frames)).astype(np.float64) if frames else np.empty(0)


def rotation_targets(ob):
    """(owner, owner_path) pairs with a rotation: the object, and its pose bones."""
    yield ob, ""
    if ob.type == "ARMATURE" and ob.pose is not None:
        for pb in ob.pose.bones:
            yield pb, f'pose.bones["{pb.name}"]'


def action_fcurves(id_data):
    """The F-curves of an ID's action (its slot's channel bag on Blender 4.4+), or () if none."""
    curves = action_api.fcurves(id_data)
    return curves if curves is not None else ()


def rotation_at(fcurves, prefix: str, owner, frame: float) -> Quaternion:
    """owner's (Object or PoseBone) local rotation at `frame` from its F-curves; un-animated
    channels keep their current value. prefix: '' for objects, 'pose.bones["name"].' for bones."""
    path, _ = rotation_path(owner.rotation_mode)
    current = list(getattr(owner, path))
    values = []
    for i, value in enumerate(current):
        fc = fcurves.find(prefix + path, index=i)
        values.append(fc.evaluate(frame) if fc is not None else value)
    if owner.rotation_mode == "QUATERNION":
        return Quaternion(values).normalized()  # [w, x, y, z], as stored
    if owner.rotation_mode == "AXIS_ANGLE":
        return Quaternion(Vector(values[1:]), values[0])  # stored (angle, x, y, z)
    return Euler(values, owner.rotation_mode).to_quaternion()
