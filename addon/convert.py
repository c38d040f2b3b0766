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
