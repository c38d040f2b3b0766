"""The one module that moves Blender data into numpy arrays and back.

Conventions (docs/conventions.md): mathutils.Quaternion is [w, x, y, z] and
mathutils.Matrix is row-major, the same as rotkit's arrays, so nothing is
reordered; each conversion says so on its line.
"""

import bpy
import numpy as np
from mathutils import Matrix, Quaternion, Vector


def mesh_vertices(mesh) -> np.ndarray:
    """(V, 3) float64 vertex positions of a bpy.types.Mesh, in its own space."""
    flat = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", flat)  # float32 in Blender, widened here
    return flat.reshape(-1, 3)


def matrix_to_array(matrix: Matrix) -> np.ndarray:
    """mathutils.Matrix -> (n, n) float64; both row-major, no transpose."""
    return np.array(matrix, dtype=np.float64)


def transform_points(matrix: Matrix, points: np.ndarray) -> np.ndarray:
    """Apply a 4x4 affine Matrix to (N, 3) points (column vectors: p' = M p)."""
    m = matrix_to_array(matrix)
    return points @ m[:3, :3].T + m[:3, 3]


def quat_to_blender(q) -> Quaternion:
    """rotkit [w, x, y, z] -> mathutils.Quaternion((w, x, y, z)); same order."""
    return Quaternion((float(q[0]), float(q[1]), float(q[2]), float(q[3])))


def vec_to_blender(v) -> Vector:
    return Vector((float(v[0]), float(v[1]), float(v[2])))


# F-curves -------------------------------------------------------------------

# Keyframe.interpolation as foreach_get/foreach_set see it (Blender's DNA values).
INTERPOLATION_CONSTANT, INTERPOLATION_LINEAR, INTERPOLATION_BEZIER = 0, 1, 2
EXTRAPOLATION = {"CONSTANT": 0, "LINEAR": 1}


def fcurve_key_arrays(fcurves):
    """Concatenated keyframe arrays of several F-curves, for rotkit.fcurves_sample.

    Returns dict co, handle_left, handle_right (K, 2) float64 as (frame, value),
    interpolation (K,) int32, key_counts (C,), extrapolation (C,).
    """
    counts = np.array([len(fc.keyframe_points) for fc in fcurves], dtype=np.int32)
    total = int(counts.sum())
    out = {
        "co": np.empty(2 * total, dtype=np.float64),
        "handle_left": np.empty(2 * total, dtype=np.float64),
        "handle_right": np.empty(2 * total, dtype=np.float64),
        "interpolation": np.empty(total, dtype=np.int32),
    }
    start = 0
    for fc, n in zip(fcurves, counts, strict=True):
        kp = fc.keyframe_points
        interp = out["interpolation"][start : start + n]
        kp.foreach_get("interpolation", interp)
        names = ("co", "handle_left", "handle_right")
        # Handles matter for Bezier segments, and for linear extrapolation past an end
        # key that is not LINEAR/CONSTANT; otherwise skip reading them.
        uses_handles = np.any(interp[:-1] == INTERPOLATION_BEZIER) or (
            fc.extrapolation == "LINEAR" and interp[-1] > INTERPOLATION_LINEAR)
        if not uses_handles:
            names = ("co",)
        for name in names:
            buf = np.empty(2 * n, dtype=np.float32)  # stored as float32 in Blender
            kp.foreach_get(name, buf)
            out[name][2 * start : 2 * (start + n)] = buf
        if len(names) == 1:
            out["handle_left"][2 * start : 2 * (start + n)] = out["co"][2 * start : 2 * (start + n)]
            out["handle_right"][2 * start : 2 * (start + n)] = out["co"][2 * start : 2 * (start + n)]
        start += n
    for name in ("co", "handle_left", "handle_right"):
        out[name] = out[name].reshape(-1, 2)
    out["key_counts"] = counts
    out["extrapolation"] = np.array([EXTRAPOLATION[fc.extrapolation] for fc in fcurves], dtype=np.int32)
    return out


def fcurve_native_ok(fc, interpolation=None) -> bool:
    """rotkit.fcurves_sample handles this curve (no modifiers, CONSTANT/LINEAR/BEZIER keys).

    interpolation: the curve's Keyframe.interpolation array if already read.
    """
    if len(fc.keyframe_points) == 0 or len(fc.modifiers) or fc.extrapolation not in EXTRAPOLATION:
        return False
    if interpolation is None:
        interpolation = np.empty(len(fc.keyframe_points), dtype=np.int32)
        fc.keyframe_points.foreach_get("interpolation", interpolation)
    return bool(np.all(interpolation[:-1] <= INTERPOLATION_BEZIER))


_KEY_ATTRS = (("co", 2, np.float32), ("handle_left", 2, np.float32), ("handle_right", 2, np.float32),
              ("interpolation", 1, np.int32), ("handle_left_type", 1, np.int32),
              ("handle_right_type", 1, np.int32), ("easing", 1, np.int32))


def read_keys(fc) -> dict:
    """All keyframe attributes of fc as arrays (co and handles (K, 2), the rest (K,))."""
    n = len(fc.keyframe_points)
    out = {}
    for name, width, dtype in _KEY_ATTRS:
        buf = np.empty(n * width, dtype=dtype)
        fc.keyframe_points.foreach_get(name, buf)
        out[name] = buf.reshape(n, width) if width == 2 else buf
    return out


def write_keys(fc, keys: dict) -> None:
    """Replace fc's keyframes by `keys` (the layout read_keys returns), in bulk.

    Keys must be sorted by frame. When every key is LINEAR the handles are
    irrelevant to evaluation, so Blender's handle recalculation is skipped.
    """
    kp = fc.keyframe_points
    kp.clear()
    n = len(keys["co"])
    kp.add(n)
    default_handle = handle_type_value(bpy.context.preferences.edit.keyframe_new_handle_type)
    for name, _width, dtype in _KEY_ATTRS:
        if name == "easing" and not np.any(keys[name]):
            continue  # new keys already have AUTO easing
        if name.endswith("_type") and np.all(keys[name] == default_handle):
            continue  # ... and the preferences' handle type
        kp.foreach_set(name, np.ascontiguousarray(keys[name], dtype=dtype).ravel())
    if n and not np.all(keys["interpolation"][:-1] == INTERPOLATION_LINEAR):
        fc.update()


def handle_type_value(name: str) -> int:
    """Keyframe handle type name -> the integer foreach_set expects."""
    return bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items[name].value


def linear_keys(frames: np.ndarray, values: np.ndarray) -> dict:
    """New LINEAR keys at (frames, values), handles on the keys and AUTO_CLAMPED
    (so switching them to Bezier later gives smooth handles)."""
    n = len(frames)
    co = np.column_stack([frames, values]).astype(np.float32)
    auto = handle_type_value("AUTO_CLAMPED")
    return {"co": co, "handle_left": co.copy(), "handle_right": co.copy(),
            "interpolation": np.full(n, INTERPOLATION_LINEAR, dtype=np.int32),
            "handle_left_type": np.full(n, auto, dtype=np.int32),
            "handle_right_type": np.full(n, auto, dtype=np.int32),
            "easing": np.zeros(n, dtype=np.int32)}


def replace_keys_in_range(fc, frames: np.ndarray, values: np.ndarray) -> None:
    """LINEAR keys at (frames, values); keys outside [frames[0], frames[-1]] keep all their attributes."""
    old = read_keys(fc)
    f = old["co"][:, 0] if len(old["co"]) else np.empty(0)
    keep = (f < frames[0] - 1e-4) | (f > frames[-1] + 1e-4)
    new = linear_keys(frames, values)
    merged = {k: np.concatenate([old[k][keep], new[k]]) for k in new}
    order = np.argsort(merged["co"][:, 0], kind="stable")
    write_keys(fc, {k: v[order] for k, v in merged.items()})


def write_linear_keys(fc, frames: np.ndarray, values: np.ndarray) -> None:
    """Replace all of fc's keys with LINEAR keys at (frames, values), in bulk."""
    write_keys(fc, linear_keys(frames, values))
