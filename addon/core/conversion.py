"""Rotation-mode conversion on sampled channels: which frames get keys, the new channels, and the
fidelity (the largest angle between the original and the converted rotation)."""

import numpy as np

import rotkit

from . import rotation_modes

MODES = rotation_modes.MODES


class ConvertError(ValueError):
    """A target that cannot be converted; the message names it and the problem."""


def every_frame(keys, extend=None) -> np.ndarray:
    """Every whole frame from the first to the last key, and the keys; extend: (start, end) of a
    frame range to reach as well (linear extrapolation is keyed out to it)."""
    lo, hi = np.ceil(keys[0]), np.floor(keys[-1])
    if extend is not None:
        lo, hi = min(lo, extend[0]), max(hi, extend[1])
    frames = np.arange(lo, hi + 1.0)
    if np.array_equal(keys, np.floor(keys)):  # keys on whole frames only (within lo .. hi): no set union
        return frames
    return np.union1d(frames, keys)


def key_frames(density: str, keys, every, step: int = 1, stepped: bool = False):
    """(frames that get keys, interpolation): 'every' frame (LINEAR), the 'source' keys (BEZIER between
    them), or a 'step' grid and the keys; stepped (CONSTANT) sources stay stepped."""
    if density == "every":
        frames, interp = every, "LINEAR"
    elif density == "source":
        frames, interp = keys, "BEZIER"
    else:
        first = np.ceil(keys[0])
        grid = every[(every == np.round(every)) & ((every - first) % max(1, step) == 0)]
        frames, interp = np.union1d(grid, keys), ("LINEAR" if step == 1 else "BEZIER")
    return frames, "CONSTANT" if stepped else interp


def convert_channels(src, src_mode: str, mode: str, d_src, d_dst, sel):
    """(original rotations (F, 4) with the source delta, new channel values (k, M) at frames[sel]).

    src: (k, F) source channels at every frame; d_src / d_dst: the delta rotation Blender applies in
    the source / new mode (rotation_modes.delta_quat): the new channels carry the old delta less
    the new one, so the motion stays (Blender rotates by delta @ rotation)."""
    quats = rotation_modes.quats_from_channels(src, src_mode)
    same_delta = np.array_equal(d_src, d_dst) or np.array_equal(d_src, -d_dst)
    if not np.array_equal(d_src, rotation_modes.IDENTITY_Q):
        quats = rotkit.quat_mul(d_src, quats)
    if mode in rotation_modes.EULER_ORDERS and src_mode == mode and same_delta:
        return quats, src[:, sel]  # the same Euler order: the sampled angles as they are
    channel_quats = quats if np.array_equal(d_dst, rotation_modes.IDENTITY_Q) else rotkit.quat_mul(
        rotkit.quat_conj(d_dst), quats)
    return quats, rotation_modes.channels_from_quats(channel_quats, mode)[:, sel]


def fidelity(now, mode: str, delta, original) -> float:
    """The largest angle (radians) between the original rotations (F, 4) and the new channels now (k, F)
    in `mode` with its delta rotation on top."""
    return worst(now, mode, delta, original)[0]


def worst(now, mode: str, delta, original) -> tuple[float, int]:
    """(the largest angle, radians, and the index of its frame) of fidelity."""
    q_now = rotation_modes.quats_from_channels(now, mode)
    if not np.array_equal(delta, rotation_modes.IDENTITY_Q):
        q_now = rotkit.quat_mul(delta, q_now)
    angles = rotkit.quat_angle(q_now, original)
    i = int(np.argmax(angles))
    return float(angles[i]), i


def static_channels(values, src_mode: str, mode: str, d_src, d_dst) -> np.ndarray:
    """A static rotation's channels (k,) in `src_mode` as channels in `mode` (deltas as in
    convert_channels). A zero quaternion is Blender's half turn about X."""
    values = np.array(values, dtype=np.float64).reshape(-1, 1)
    if src_mode == "QUATERNION" and not np.any(values):
        values[1] = 1.0  # Blender shows a zero quaternion as a half turn about X
    q = rotation_modes.quats_from_channels(values, src_mode)
    q = rotkit.quat_mul(rotkit.quat_conj(d_dst), rotkit.quat_mul(d_src, q))
    return rotation_modes.channels_from_quats(q, mode)[:, 0]
