"""The one module that moves Blender data into numpy arrays and back.

Conventions (docs/conventions.md): mathutils.Quaternion is [w, x, y, z] and
mathutils.Matrix is row-major, the same as rotkit's arrays, so nothing is
reordered; each conversion says so on its line.
"""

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
