"""Mass-property policy on plain values: diagnostics in words, the stored record and its checks,
the principal frame in an object's frame, numbers for export.

A stored result has two copies (features/inertia/store.py): float32 properties the UI shows, and
a full-precision record (doubles) the exports read while it is still that result's; the checks
here decide that from the values alone.
"""

import hashlib
import json
import math

import numpy as np

import rotkit

from .text import some_names

SCALARS = ("density", "volume", "area", "mass")
VECTORS = ("center_of_mass", "inertia", "principal_moments", "principal_orientation", "box_size")
_FLT_MAX = float(np.finfo(np.float32).max)
_FLT_MIN = float(np.finfo(np.float32).tiny)


def summary(d) -> str:
    """A mesh's diagnostics (rotkit.mesh_diagnostics' fields) in a few words."""
    if d.num_triangles == 0:
        return "no faces"
    parts = ["closed" if d.closed else f"open ({d.boundary_edges} boundary edges)" if d.boundary_edges
             else "no boundary edges"]
    if d.misoriented_edges:
        parts.append(f"{d.misoriented_edges} misoriented edges")
    if d.nonmanifold_edges:
        parts.append(f"{d.nonmanifold_edges} non-manifold edges")
    if d.inverted:
        parts.append("inverted (normals inward; flipped)")
    if d.degenerate_triangles:
        parts.append(f"{d.degenerate_triangles} degenerate triangles")
    return ", ".join(parts)


def reworded(message: str, style: str) -> str:
    """rotkit's advice in the words of where it is read: the UI's Mode menu ("ui") or the
    batch tool's --mode option ("cli"); rotkit itself says mode='shell'."""
    for mode in ("shell", "convex", "exact"):
        message = message.replace(f"mode='{mode}'", f"Mode: {mode.title()}" if style == "ui" else f"--mode {mode}")
    return message


def skipped_line(no_faces, hidden) -> str:
    """One line for the meshes a measurement left out ('' for none): those without faces (nothing to
    integrate, e.g. Rigify's widgets) and those not rendered (names: a few shown, the rest counted)."""
    parts = []
    for names, what in ((no_faces, "without faces (nothing to integrate, e.g. wire widgets)"),
                        (hidden, "not rendered (hidden or excluded helpers)")):
        if names:
            parts.append(f"{len(names)} mesh(es) {what}: {some_names(names)}")
    return ("skipped " + "; ".join(parts)) if parts else ""


def result_values(r, density, total_mass=None) -> dict:
    """The numbers stored of a rotkit.mass_properties result computed at `density`: {name: float or
    list}; total_mass scales mass and inertia to that mass (the stored mass being exactly it)."""
    scale = 1.0 if total_mass is None else total_mass / r.mass
    return {
        "density": float(density),
        "volume": float(r.volume) if math.isfinite(r.volume) else 0.0,
        "area": float(r.area),
        "mass": float(r.mass if total_mass is None else total_mass),
        "center_of_mass": np.asarray(r.center_of_mass, dtype=np.float64).tolist(),
        # row-major, as rotkit returns it
        "inertia": (np.asarray(r.inertia, dtype=np.float64) * scale).ravel().tolist(),
        "principal_moments": (np.asarray(r.principal_moments, dtype=np.float64) * scale).tolist(),
        # [w, x, y, z] both sides
        "principal_orientation": np.asarray(r.principal_orientation, dtype=np.float64).tolist(),
        "box_size": np.asarray(r.box_size, dtype=np.float64).tolist(),
    }


def make_record(values: dict, source: str, world_space: bool, mode: str) -> dict:
    """The full-precision record of stored values, with its digest."""
    record = {"source": source, "world_space": bool(world_space), "mode": mode, **values}
    record["digest"] = digest(record)
    return record


def digest(record) -> str:
    """Checksum of a full-precision record (all but its digest): a copy edited by hand fails it."""
    text = json.dumps({k: v for k, v in record.items() if k != "digest"}, sort_keys=True)
    return hashlib.blake2b(text.encode(), digest_size=16).hexdigest()


def rounds_to(stored, double) -> bool:
    """The float32 value(s) `stored` are `double` put into a FloatProperty (clamped to the float
    range, rounded: at most half a float32 step apart; subnormals within the smallest normal)."""
    want = np.clip(np.asarray(double, dtype=np.float64), -_FLT_MAX, _FLT_MAX)
    got = np.asarray(stored, dtype=np.float64)
    return got.shape == want.shape and bool(np.all(np.abs(got - want) <= 2.0**-23 * np.abs(want) + _FLT_MIN))


def record_matches(record: dict, stored: dict, identity) -> bool:
    """Whether a full-precision record is of the stored (float32) result: identity is the stored
    (source, world_space, mode); stored maps SCALARS and VECTORS to the float32 values. False when the
    record is malformed, of another result, edited (digest), or the floats were changed since."""
    try:
        if (record["source"], record["world_space"], record["mode"]) != tuple(identity):
            return False
        if record["digest"] != digest(record):
            return False
        for key in SCALARS:
            if not isinstance(record[key], float) or not rounds_to(stored[key], record[key]):
                return False
        for key in VECTORS:
            if not rounds_to(stored[key], np.asarray(record[key], dtype=np.float64)):
                return False
    except (KeyError, TypeError, ValueError):
        return False
    return True


def as_arrays(source: dict) -> dict:
    """{name: float (SCALARS) or float64 array (VECTORS)} of a record or the stored values."""
    values = {key: float(source[key]) for key in SCALARS}
    values.update((key, np.array(source[key], dtype=np.float64)) for key in VECTORS)
    return values


def quat_from_axes(m) -> np.ndarray:
    """[w, x, y, z] of the 3x3 m (unit columns, not mirrored), normalized, in doubles, as Blender's
    Matrix.decompose makes it: the classic branch on the largest of w, x, y, z (Shepperd's method)
    applied to the axes as they are. For a sheared m (axes not perpendicular, e.g. under a rotated,
    non-uniformly scaled parent) that is another frame than rotkit.quat_from_matrix's nearest rotation;
    matching Blender's frame is the point here. Each branch takes a square root >= 1."""
    if m[2, 2] < 0.0:
        if m[0, 0] > m[1, 1]:
            s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
            s = -s if m[2, 1] < m[1, 2] else s
            q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[1, 0] + m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s)
        else:
            s = 2.0 * math.sqrt(1.0 - m[0, 0] + m[1, 1] - m[2, 2])
            s = -s if m[0, 2] < m[2, 0] else s
            q = ((m[0, 2] - m[2, 0]) / s, (m[1, 0] + m[0, 1]) / s, 0.25 * s, (m[2, 1] + m[1, 2]) / s)
    elif m[0, 0] < -m[1, 1]:
        s = 2.0 * math.sqrt(1.0 - m[0, 0] - m[1, 1] + m[2, 2])
        s = -s if m[1, 0] < m[0, 1] else s
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] + m[1, 2]) / s, 0.25 * s)
    else:  # also a zero matrix (zero scale): no rotation
        s = 2.0 * math.sqrt(1.0 + m[0, 0] + m[1, 1] + m[2, 2])
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    q = np.array(q, dtype=np.float64)
    return q / np.linalg.norm(q)


def loc_rot(matrix):
    """A 4x4 matrix's (row-major; a mathutils.Matrix too) decompose() location and rotation
    [w, x, y, z] in doubles (mathutils' are float32): the 3x3 part's columns normalized, all negated if
    that leaves a mirror, to a quaternion as Blender does it (quat_from_axes)."""
    m = np.array(matrix, dtype=np.float64)
    axes = m[:3, :3].copy()
    lengths = np.linalg.norm(axes, axis=0)
    axes = np.where(lengths > 1e-35, axes / np.where(lengths > 1e-35, lengths, 1.0), 0.0)
    if np.linalg.det(axes) < 0.0:
        axes = -axes
    return m[:3, 3].copy(), quat_from_axes(axes)


def object_frame_inertial(values: dict, world_space: bool, matrix_world=None):
    """(pos (3,), quat [w, x, y, z], mass, principal moments) in the object's frame without scale, as
    Python floats; values: as_arrays of the stored result, matrix_world the object's (for a world-space
    result)."""
    pos, q = values["center_of_mass"], values["principal_orientation"]
    if world_space:  # world result -> the object's (unscaled) frame
        loc, rot = loc_rot(matrix_world)
        back = rotkit.quat_conj(rot)  # rot is a unit quaternion: its inverse
        pos = rotkit.quat_rotate(back, pos - loc)
        q = rotkit.quat_mul(back, q)
    q = q / np.linalg.norm(q)
    if q[0] < 0.0:
        q = -q
    return plain(pos), plain(q), plain(values["mass"]), plain(values["principal_moments"])


def unscaled_note(world_space: bool, scale) -> str:
    """'' unless a stored result is in object space while the object is scaled: then its values are
    the unscaled mesh's, not the solid the object shows (URDF/MJCF would carry them as they are)."""
    if world_space or all(abs(s - 1.0) <= 1e-6 for s in scale):
        return ""
    return (f"computed in object space, so the values are of the unscaled mesh; the object's scale "
            f"({', '.join(f'{s:.4g}' for s in scale)}) is not in them (compute in world space for the scaled solid)")


def plain(x):
    """Python float(s) for output; zero as 0.0, never -0.0."""
    if np.ndim(x):
        return [plain(e) for e in x]
    x = float(x)
    return 0.0 if x == 0.0 else x


AXIS_NAMES = ("long", "medium", "short")


def undefined_axes(defined, dimension) -> str | None:
    """What rotkit.principal_axes' `defined` flags (long, medium, short) and `dimension` mean, in
    words for a report: None when every axis is defined."""
    defined = [bool(x) for x in defined]
    if all(defined):
        return None
    shape = {1: "the vertices lie on a line: ", 2: "the vertices lie in a plane: "}.get(int(dimension), "")
    undefined = " and ".join(name for name, ok in zip(AXIS_NAMES, defined, strict=False) if not ok)
    kept = [name for name, ok in zip(AXIS_NAMES, defined, strict=False) if ok]
    if kept:
        return (f"{shape}only the {kept[0]} axis is defined; the {undefined} axes are arbitrary "
                f"(their variances are equal: any turn about the {kept[0]} axis fits as well)")
    return f"{shape}no axis is defined (all three variances are equal: any orientation fits as well)"
