"""Transforms between mathutils and numpy: matrices, quaternions, points, directions, normals.

Conventions (docs/conventions.md): mathutils.Quaternion is [w, x, y, z] and
mathutils.Matrix is row-major, the same as rotkit's arrays, so nothing is
reordered; each conversion says so on its line.
"""

import numpy as np
from mathutils import Matrix, Quaternion, Vector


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

def quat_to_array(q: Quaternion) -> np.ndarray:
    """mathutils.Quaternion -> (4,) [w, x, y, z]; same order."""
    return np.array((q.w, q.x, q.y, q.z), dtype=np.float64)


def array_to_matrix(a) -> Matrix:
    """(n, n) row-major array -> mathutils.Matrix; both row-major, no transpose."""
    return Matrix([[float(x) for x in row] for row in np.asarray(a)])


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


def rigid_world_matrices(objects, depsgraph=None) -> np.ndarray:
    """(N, 4, 4) float64 world matrices of objects (evaluated in depsgraph if given) without their
    scale: location and rotation of each matrix_world's decompose()."""
    out = np.empty((len(objects), 4, 4), dtype=np.float64)
    for i, ob in enumerate(objects):
        t, q, _ = (ob.evaluated_get(depsgraph) if depsgraph else ob).matrix_world.decompose()
        out[i] = Matrix.LocRotScale(t, q, None)  # row-major rows, no transpose
    return out
