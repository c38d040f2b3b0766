"""The one module that moves Blender data into numpy arrays and back.

Conventions (docs/conventions.md): mathutils.Quaternion is [w, x, y, z] and
mathutils.Matrix is row-major, the same as rotkit's arrays, so nothing is
reordered; each conversion says so on its line.
"""

import ctypes

import bpy
import numpy as np
from mathutils import Euler, Matrix, Quaternion, Vector


def mesh_vertices(mesh) -> np.ndarray:
    """(V, 3) float64 vertex positions of a bpy.types.Mesh, in its own space."""
    return mesh_positions(mesh).astype(np.float64)  # float32 in Blender, widened here


def mesh_positions(mesh) -> np.ndarray:
    """(V, 3) float32 vertex positions, read through the 'position' attribute (no widening: fast)."""
    flat = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    if "position" in mesh.attributes:
        mesh.attributes["position"].data.foreach_get("vector", flat)
    else:
        mesh.vertices.foreach_get("co", flat)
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


# Keyframes in bulk -------------------------------------------------------------
#
# keyframe_points.foreach_get/foreach_set go through RNA one value at a time
# (about 20 ns a value: `co` has accessor functions and `interpolation` is an
# enum), which is most of the time of converting 10^6 keys. An F-curve's keys
# are one contiguous array of DNA BezTriple structs (72 bytes: vec[3][3] float
# = handle_left, co, handle_right as (frame, value, 0); then tilt, weight,
# radius; then ipo, the interpolation, at byte 48). Where that layout checks
# out on the curve at hand (the pointers of its keys, and its first and last
# key compared through RNA), keys are read and written there in
# bulk; otherwise, and for every other attribute, through foreach_get/set.

_BEZT_SIZE = 72
_BEZT = np.dtype({"names": ["vec", "ipo"], "formats": [("<f4", (3, 3)), "u1"], "offsets": [0, 48],
                  "itemsize": _BEZT_SIZE})
_INTERPOLATION_VALUES = {}


def _interpolation_value(name: str) -> int:
    if not _INTERPOLATION_VALUES:
        for item in bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items:
            _INTERPOLATION_VALUES[item.identifier] = item.value
    return _INTERPOLATION_VALUES[name]


def _bezt_view(kp, n: int):
    """The n keys of a keyframe_points collection as a writable numpy view of their
    BezTriple array, or None when they are not one array with the expected stride."""
    n = int(n)  # a numpy integer would make the pointer arithmetic below overflow (numpy >= 2)
    if n < 2:
        return None
    base = kp[0].as_pointer()
    if not base or kp[1].as_pointer() - base != _BEZT_SIZE or kp[n - 1].as_pointer() != base + (n - 1) * _BEZT_SIZE:
        return None
    return np.frombuffer((ctypes.c_ubyte * (n * _BEZT_SIZE)).from_address(base), dtype=_BEZT)


def _probe_keys(n: int):
    return (0, n - 1) if n > 1 else (0,)


def _matches_rna(kp, view) -> bool:
    """The view agrees with RNA on the probed keys (all of co, both handles, interpolation)."""
    for i in _probe_keys(len(view)):
        k = kp[i]
        raw = view[i]
        for row, attr in ((0, k.handle_left), (1, k.co), (2, k.handle_right)):
            if raw["vec"][row][0] != np.float32(attr[0]) or raw["vec"][row][1] != np.float32(attr[1]):
                return False
        if int(raw["ipo"]) != _interpolation_value(k.interpolation):
            return False
    return True


def _read_raw(fc, n: int, out: dict, span: slice):
    """Keys from memory into out[...][span] (co, interpolation, and handles where they matter,
    see _uses_handles); None if the memory layout does not check out, else whether handles were read."""
    kp = fc.keyframe_points
    view = _bezt_view(kp, n)
    if view is None or not _matches_rna(kp, view):
        return None
    vec = view["vec"]
    interp = out["interpolation"][span]
    interp[:] = view["ipo"]
    out["co"][span] = vec[:, 1, :2]
    if not _uses_handles(fc, interp):
        return False
    left, right = _handle_arrays(out)
    left[span] = vec[:, 0, :2]
    right[span] = vec[:, 2, :2]
    return True


def _handle_arrays(out: dict):
    if "handle_left" not in out:
        out["handle_left"] = np.empty_like(out["co"])
        out["handle_right"] = np.empty_like(out["co"])
    return out["handle_left"], out["handle_right"]


def _uses_handles(fc, interp) -> bool:
    """Handles matter for Bezier segments, and for linear extrapolation past an end key
    that is not LINEAR/CONSTANT."""
    return bool(np.any(interp[:-1] == INTERPOLATION_BEZIER)) or (
        fc.extrapolation == "LINEAR" and interp[-1] > INTERPOLATION_LINEAR)


def fcurve_key_arrays(fcurves):
    """Concatenated keyframe arrays of several F-curves, for rotkit.fcurves_sample.

    Returns dict co, handle_left, handle_right (K, 2) float64 as (frame, value),
    interpolation (K,) int32, key_counts (C,), extrapolation (C,). Where handles
    do not matter (see _uses_handles) they equal co; when they matter for no
    curve, handle_left and handle_right are co itself (one read-only array).
    """
    counts = np.array([len(fc.keyframe_points) for fc in fcurves], dtype=np.int32)
    total = int(counts.sum())
    out = {"co": np.empty((total, 2), dtype=np.float64), "interpolation": np.empty(total, dtype=np.int32)}
    plain = []  # spans whose handles are their keys
    start = 0
    for fc, n in zip(fcurves, counts.tolist(), strict=True):
        span = slice(start, start + n)
        start += n
        used = _read_raw(fc, n, out, span)
        if used is None:  # through RNA
            kp = fc.keyframe_points
            interp = out["interpolation"][span]
            kp.foreach_get("interpolation", interp)
            used = _uses_handles(fc, interp)
            names = ("co", "handle_left", "handle_right") if used else ("co",)
            for name in names:
                buf = np.empty(2 * n, dtype=np.float32)  # stored as float32 in Blender
                kp.foreach_get(name, buf)
                target = out["co"] if name == "co" else _handle_arrays(out)[name == "handle_right"]
                target[span] = buf.reshape(-1, 2)
        if not used:
            plain.append(span)
    if "handle_left" in out:
        for span in plain:
            out["handle_left"][span] = out["co"][span]
            out["handle_right"][span] = out["co"][span]
    else:
        out["co"].flags.writeable = False
        out["handle_left"] = out["handle_right"] = out["co"]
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
    default_handle = handle_type_value("AUTO_CLAMPED")  # what keyframe_points.add() makes, whatever the preferences
    all_linear = n > 0 and bool(np.all(keys["interpolation"] == INTERPOLATION_LINEAR))
    for name, _width, dtype in _KEY_ATTRS:
        if name == "easing" and not np.any(keys[name]):
            continue  # new keys already have AUTO easing
        if name.endswith("_type") and np.all(keys[name] == default_handle):
            continue  # ... and the preferences' handle type
        if all_linear and name.startswith("handle_") and not name.endswith("_type"):
            continue  # LINEAR keys never use their handles (an update recomputes them if needed)
        kp.foreach_set(name, np.ascontiguousarray(keys[name], dtype=dtype).ravel())
    if n and not all_linear:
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


def replace_keys_in_range(fc, frames: np.ndarray, values: np.ndarray, tail=None) -> None:
    """LINEAR keys at (frames, values); keys outside [frames[0], frames[-1]] keep all their attributes.

    tail: None, or (a, b): the keys after the range (and the outgoing handle carried over at
    its end) get their values mapped v -> a v + b, for an Euler channel whose new end sits on
    another branch of the same rotation (see rotation_channels.write_channel).
    """
    old = read_keys(fc)
    f = old["co"][:, 0] if len(old["co"]) else np.empty(0)
    before, after = f < frames[0] - 1e-4, f > frames[-1] + 1e-4
    if not (before.any() or after.any()):  # the range covers every key: a plain replacement
        write_linear_keys(fc, frames, values)
        return
    keep = before | after
    new = linear_keys(frames, values)
    # The motion outside the range stays as it was: the kept keys' handles are frozen
    # (automatic handles would move with their new neighbours), and where an old key
    # sat on a range end next to kept keys, its outer handle and outgoing interpolation
    # carry over.
    free = handle_type_value("FREE")
    automatic = [handle_type_value("AUTO"), handle_type_value("AUTO_CLAMPED")]
    for side in ("handle_left_type", "handle_right_type"):
        old[side] = np.where(np.isin(old[side], automatic), free, old[side])
    start_hit = np.flatnonzero(np.abs(f - frames[0]) <= 1e-4)
    end_hit = np.flatnonzero(np.abs(f - frames[-1]) <= 1e-4)
    # Both handles of such an end key are FREE: an automatic handle on its baked (LINEAR) side
    # would turn the carried-over one with it.
    if before.any() and len(start_hit):
        i = start_hit[0]
        new["handle_left"][0] = old["handle_left"][i]
        new["handle_left_type"][0] = free
        new["handle_right_type"][0] = free
    if tail is not None and after.any():
        a, b = tail
        for name in ("co", "handle_left", "handle_right"):
            old[name][after, 1] = a * old[name][after, 1] + b
        for i in end_hit:
            old["handle_right"][i, 1] = a * old["handle_right"][i, 1] + b
    if after.any() and len(end_hit):
        i = end_hit[0]
        new["handle_right"][-1] = old["handle_right"][i]
        new["handle_right_type"][-1] = free
        new["handle_left_type"][-1] = free
        new["interpolation"][-1] = old["interpolation"][i]
    merged = {k: np.concatenate([old[k][keep], new[k]]) for k in new}
    order = np.argsort(merged["co"][:, 0], kind="stable")
    write_keys(fc, {k: v[order] for k, v in merged.items()})


def write_linear_keys(fc, frames: np.ndarray, values: np.ndarray) -> None:
    """Replace all of fc's keys with LINEAR keys at (frames, values), in bulk (frames ascending).

    Written: positions, interpolation and (in memory, when the layout checks
    out) handles on the keys. New keys already have AUTO_CLAMPED handles and
    AUTO easing; their handles are recomputed by any later update.
    """
    kp = fc.keyframe_points
    kp.clear()
    n = len(frames)
    kp.add(n)
    co = np.empty((n, 2), dtype=np.float32)
    co[:, 0] = frames
    co[:, 1] = values
    view = _bezt_view(kp, n)
    if view is not None and _layout_holds(kp, view):
        view["vec"][:, :, :2] = co[:, None, :]  # handles on the key: left, co, right
        view["ipo"] = INTERPOLATION_LINEAR
        if all(tuple(kp[i].co) == (float(co[i, 0]), float(co[i, 1])) and kp[i].interpolation == "LINEAR"
               for i in _probe_keys(n)):  # ... and RNA sees what was written
            return
    flat = co.ravel()
    for name in ("co", "handle_left", "handle_right"):  # as the in-memory path: handles on the key
        kp.foreach_set(name, flat)
    kp.foreach_set("interpolation", np.full(n, INTERPOLATION_LINEAR, dtype=np.int32))


def _layout_holds(kp, view) -> bool:
    """Before writing fresh keys in memory: give the probed keys distinct values through
    RNA (every field that is written) and find them in the view where the layout says."""
    for j, i in enumerate(_probe_keys(len(view))):
        k = kp[i]
        k.handle_left = (j - 0.25, 3.5 + j)
        k.co = (j + 0.5, -1.75 - j)
        k.handle_right = (j + 1.125, 7.0 + j)
        k.interpolation = ("CONSTANT", "LINEAR")[j % 2]
    return _matches_rna(kp, view)


# --- Overlay inputs (bulk foreach_get; world-space conversions) -------------


def object_matrices(objects) -> np.ndarray:
    """(N, 4, 4) float64 world matrices of objects, row-major like mathutils (one per object)."""
    out = np.empty((len(objects), 4, 4), dtype=np.float64)
    for i, ob in enumerate(objects):
        out[i] = ob.matrix_world  # mathutils.Matrix -> row-major rows, no transpose
    return out


def pose_bone_matrices(ob) -> tuple[np.ndarray, np.ndarray]:
    """World matrices (B, 4, 4) row-major and lengths (B,) of an armature's pose bones."""
    bones = ob.pose.bones
    flat = np.empty(len(bones) * 16, dtype=np.float32)
    bones.foreach_get("matrix", flat)
    # foreach_get yields Blender's memory order, float[4][4] column-major: transpose to row-major.
    local = flat.reshape(-1, 4, 4).transpose(0, 2, 1).astype(np.float64)
    lengths = np.empty(len(bones), dtype=np.float32)
    bones.foreach_get("length", lengths)
    return matrix_to_array(ob.matrix_world) @ local, lengths.astype(np.float64)


def transform_directions(matrix: Matrix, vectors: np.ndarray) -> np.ndarray:
    """Apply the linear part of a 4x4 Matrix to (N, 3) directions (column vectors)."""
    return vectors @ matrix_to_array(matrix)[:3, :3].T


def transform_normals(matrix: Matrix, normals: np.ndarray) -> np.ndarray:
    """Normals under a 4x4 Matrix: the inverse transpose of its linear part (unnormalized)."""
    m = matrix_to_array(matrix)[:3, :3]
    return normals @ np.linalg.inv(m) if abs(np.linalg.det(m)) > 1e-30 else normals @ m.T


def mesh_corner_tangents(mesh) -> dict:
    """Per face corner (loop) tangent frames of a Mesh from its active UV map, object space.

    Calls mesh.calc_tangents() (MikkTSpace). Returns points (L, 3), tangents
    (L, 3), bitangent_signs (L,), normals (L, 3), float64, and vertex_indices
    (L,) int32 (each corner's vertex), or raises ValueError
    when the mesh has no UV map or has n-gons (MikkTSpace takes tris and quads).
    """
    if len(mesh.uv_layers) == 0:
        raise ValueError("has no UV map (tangent frames come from a UV map's tangent space)")
    sizes = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    if np.any(sizes > 4):
        raise ValueError(f"has {int(np.sum(sizes > 4))} n-gons (Blender's tangents need tris and quads)")
    mesh.calc_tangents(uvmap=mesh.uv_layers.active.name)
    n = len(mesh.loops)
    vidx = np.empty(n, dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", vidx)
    tangents = np.empty(n * 3, dtype=np.float32)
    mesh.loops.foreach_get("tangent", tangents)
    signs = np.empty(n, dtype=np.float32)
    mesh.loops.foreach_get("bitangent_sign", signs)
    normals = np.empty(n * 3, dtype=np.float32)
    mesh.loops.foreach_get("normal", normals)
    mesh.free_tangents()
    return {
        "points": mesh_vertices(mesh)[vidx],
        "tangents": tangents.reshape(-1, 3).astype(np.float64),
        "bitangent_signs": signs.astype(np.float64),
        "normals": normals.reshape(-1, 3).astype(np.float64),
        "vertex_indices": vidx,
    }


def mesh_cage(mesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A Mesh as rotkit's cage: vertices (V, 3), face_sizes (F,), face_indices (sum,), object space.

    Face corners follow Blender's polygon loop order (loops are stored face after face).
    """
    sizes = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    indices = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", indices)
    return mesh_vertices(mesh), sizes, indices


def mesh_from_quads(name: str, vertices: np.ndarray, quads: np.ndarray, material_indices: np.ndarray):
    """A new bpy.types.Mesh from (V, 3) vertices, (Q, 4) quads and (Q,) material slots (bulk foreach_set)."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", np.ascontiguousarray(vertices, dtype=np.float32).ravel())
    mesh.loops.add(4 * len(quads))
    mesh.loops.foreach_set("vertex_index", np.ascontiguousarray(quads, dtype=np.int32).ravel())
    mesh.polygons.add(len(quads))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 4 * len(quads), 4, dtype=np.int32))
    mesh.polygons.foreach_set("material_index", np.ascontiguousarray(material_indices, dtype=np.int32))
    mesh.update()
    mesh.validate()
    return mesh


# --- Rotation channels evaluated from F-curves (no frame change needed) -----

_ROTATION_PATHS = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}


def action_fcurves(id_data):
    """The F-curves of an ID's action (its slot's channel bag on Blender 4.4+), or () if none."""
    from . import action_api

    curves = action_api.fcurves(id_data)
    return curves if curves is not None else ()


def rotation_path(rotation_mode: str) -> str:
    return _ROTATION_PATHS.get(rotation_mode, "rotation_euler")


def rotation_at(fcurves, prefix: str, owner, frame: float) -> Quaternion:
    """owner's (Object or PoseBone) local rotation at `frame` from its F-curves; un-animated
    channels keep their current value. prefix: '' for objects, 'pose.bones["name"].' for bones."""
    path = rotation_path(owner.rotation_mode)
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


def quat_to_array(q: Quaternion) -> np.ndarray:
    """mathutils.Quaternion -> (4,) [w, x, y, z]; same order."""
    return np.array((q.w, q.x, q.y, q.z), dtype=np.float64)


def mesh_triangles(mesh, vertices=None) -> np.ndarray:
    """(T, 3) int32 vertex indices of a bpy.types.Mesh's triangles, as Blender's loop triangles.

    Triangles and quads are split here in bulk the way Blender's tessellation
    does: quad corners 0-1-2 / 0-2-3, or 0-1-3 / 1-2-3 where that first split
    folds over (is_quad_flip_v3_first_third_fast). A mesh with n-gons goes
    through mesh.loop_triangles. vertices: the mesh's (V, 3) positions if
    already read (used for the quad test).
    """
    n_loops, n_faces = len(mesh.loops), len(mesh.polygons)
    if n_faces == 0:
        return np.zeros((0, 3), dtype=np.int32)
    start = np.empty(n_faces, dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", start)  # face offsets, ascending
    total = np.diff(np.append(start, n_loops))
    if total.max() > 4:
        mesh.calc_loop_triangles()
        flat = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
        mesh.loop_triangles.foreach_get("vertices", flat)  # int32 in Blender, copied as is
        return flat.reshape(-1, 3)
    corner = np.empty(n_loops, dtype=np.int32)
    if ".corner_vert" in mesh.attributes:  # the loop -> vertex map as a plain attribute (fast)
        mesh.attributes[".corner_vert"].data.foreach_get("value", corner)
    else:
        mesh.loops.foreach_get("vertex_index", corner)
    per_face = np.where(total == 4, 2, 1)
    first = np.cumsum(per_face) - per_face
    idx = np.empty((int(per_face.sum()), 3), dtype=np.int32)
    idx[first] = start[:, None] + np.array([0, 1, 2], dtype=np.int32)
    quads = np.flatnonzero(total == 4)
    if len(quads):
        if vertices is None:
            vertices = mesh_positions(mesh)
        pos = np.asarray(vertices, dtype=np.float32).T  # (3, V): Blender tests in float
        q = corner[start[quads, None] + np.arange(4, dtype=np.int32)].T
        (x0, y0, z0), (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = (pos[:, q[k]] for k in range(4))
        ax, ay, az = x1 - x0, y1 - y0, z1 - z0  # d12
        bx, by, bz = x2 - x0, y2 - y0, z2 - z0  # d13
        cx, cy, cz = x3 - x0, y3 - y0, z3 - z0  # d14
        flip = (ay * bz - az * by) * (cy * bz - cz * by) + (az * bx - ax * bz) * (cz * bx - cx * bz) + (
            ax * by - ay * bx
        ) * (cx * by - cy * bx) > 0  # dot(d12 x d13, d14 x d13) > 0
        a, b = first[quads], first[quads] + 1
        s = start[quads, None]
        idx[b] = s + np.array([0, 2, 3], dtype=np.int32)
        idx[a[flip]] = s[flip] + np.array([0, 1, 3], dtype=np.int32)
        idx[b[flip]] = s[flip] + np.array([1, 2, 3], dtype=np.int32)
    return corner[idx]


def array_to_matrix(a) -> Matrix:
    """(n, n) row-major array -> mathutils.Matrix; both row-major, no transpose."""
    return Matrix([[float(x) for x in row] for row in np.asarray(a)])


def mesh_polygons(mesh):
    """(face_sizes (F,) int32, face_indices (sum of sizes,) int32): the polygons in Blender's loop layout."""
    n_loops, n_faces = len(mesh.loops), len(mesh.polygons)
    start = np.empty(n_faces, dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", start)  # face offsets, ascending
    sizes = np.diff(np.append(start, n_loops)).astype(np.int32)
    corner = np.empty(n_loops, dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner)
    return sizes, corner


def quads_to_triangles(quads) -> np.ndarray:
    """(Q, 4) quads -> (2Q, 3) triangles, corners 0-1-2 and 0-2-3 (winding kept)."""
    quads = np.asarray(quads)
    return np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])


def mesh_creases(mesh):
    """Creased edges of a Mesh: ((C, 2) int32 vertex pairs, (C,) crease values 0..1), or (None, None).

    Blender 4.x keeps edge creases in the float EDGE attribute "crease_edge".
    """
    attr = mesh.attributes.get("crease_edge")
    if attr is None or attr.domain != "EDGE" or len(mesh.edges) == 0:
        return None, None
    values = np.empty(len(mesh.edges), dtype=np.float32)
    attr.data.foreach_get("value", values)
    keep = values > 0.0
    if not keep.any():
        return None, None
    pairs = np.empty(2 * len(mesh.edges), dtype=np.int32)
    mesh.edges.foreach_get("vertices", pairs)
    return pairs.reshape(-1, 2)[keep], values[keep].astype(np.float64)

