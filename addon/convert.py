"""The one module that moves Blender data into numpy arrays and back.

Conventions (docs/conventions.md): mathutils.Quaternion is [w, x, y, z] and
mathutils.Matrix is row-major, the same as rotkit's arrays, so nothing is
reordered; each conversion says so on its line.
"""

import bpy
import numpy as np
from mathutils import Euler, Matrix, Quaternion, Vector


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
    anim = getattr(id_data, "animation_data", None)
    action = anim.action if anim else None
    if action is None:
        return ()
    slot = getattr(anim, "action_slot", None)
    if slot is not None:
        from bpy_extras import anim_utils

        bag = anim_utils.action_get_channelbag_for_slot(action, slot)
        return bag.fcurves if bag is not None else ()
    return action.fcurves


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
