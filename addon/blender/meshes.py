"""Meshes in and out of Blender, in bulk: positions, triangles, polygons, tangents, creases.

Positions are float32 in Blender; mesh_vertices widens them to float64, mesh_positions does not
(rotkit.mass_properties widens float32 itself, in one pass). Reads go through the attribute API
(`position`, `.corner_vert`, `.corner_edge`, `.edge_verts`), which foreach_get copies at memory
speed; `polygons.foreach_get` ('loop_start', 'loop_total') goes item by item (~0.25 us a face), so
face sizes come from the corners' edges instead (mesh_face_sizes, rotkit.face_sizes), and a mesh
with 3 corners per face is all triangles without them.
"""

import contextlib

import bpy
import numpy as np

import rotkit

from ..core import findings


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


@contextlib.contextmanager
def evaluated_mesh(ob, depsgraph):
    """ob's evaluated mesh (modifiers applied) in depsgraph, to read from inside the with block:
    the evaluated object's own data where it is a Mesh (no copy), else a temporary to_mesh()
    (cleared after)."""
    evaluated = ob.evaluated_get(depsgraph)
    data = evaluated.data
    if isinstance(data, bpy.types.Mesh):
        yield data
        return
    mesh = evaluated.to_mesh()
    try:
        yield mesh
    finally:
        evaluated.to_mesh_clear()


def mesh_corner_verts(mesh) -> np.ndarray:
    """(L,) int32: each face corner's (loop's) vertex, through the '.corner_vert' attribute where
    there is one (a plain copy), else loops' vertex_index."""
    corner = np.empty(len(mesh.loops), dtype=np.int32)
    if ".corner_vert" in mesh.attributes:
        mesh.attributes[".corner_vert"].data.foreach_get("value", corner)
    else:
        mesh.loops.foreach_get("vertex_index", corner)
    return corner


def mesh_corner_normals(mesh) -> np.ndarray:
    """(L, 3) float32 normals per face corner (smooth/flat, sharp edges, custom normals): the
    'corner_normals' array on 4.1+, else loops' 'normal'."""
    normals = np.empty(len(mesh.loops) * 3, dtype=np.float32)
    if hasattr(mesh, "corner_normals"):  # 4.1+: the same normals as loops' 'normal', as one array
        mesh.corner_normals.foreach_get("vector", normals)
    else:
        mesh.loops.foreach_get("normal", normals)
    return normals.reshape(-1, 3)


def mesh_corner_uvs(mesh, uv_map: str | None = None) -> np.ndarray:
    """(L, 2) float32 texture coordinates per face corner of the named (else the active) UV map, as
    Blender stores them (the caller checks there is one)."""
    layer = mesh.uv_layers[uv_map] if uv_map else mesh.uv_layers.active
    flat = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    layer.uv.foreach_get("vector", flat)
    return flat.reshape(-1, 2)


def _corner_edges(mesh):
    """(corner edges (L,), edge vertex pairs (2E,)) int32 from '.corner_edge' and '.edge_verts',
    or None where the mesh has no such attributes or no edges."""
    attrs = mesh.attributes
    if ".corner_edge" not in attrs or ".edge_verts" not in attrs or len(mesh.edges) == 0:
        return None
    edge = np.empty(len(mesh.loops), dtype=np.int32)
    attrs[".corner_edge"].data.foreach_get("value", edge)
    ends = np.empty(2 * len(mesh.edges), dtype=np.int32)
    attrs[".edge_verts"].data.foreach_get("value", ends)
    return edge, ends


def mesh_face_sizes(mesh, corner=None, edges=None) -> np.ndarray:
    """(F,) int32 corners per face, in face order, from the corner arrays in bulk ('.corner_vert',
    '.corner_edge', '.edge_verts' into rotkit.face_sizes: memory speed); polygons' loop_total item
    by item only where those attributes are missing or do not give the mesh's face count.
    corner, edges: the mesh's corner vertices and _corner_edges if already read."""
    n_faces = len(mesh.polygons)
    edges = _corner_edges(mesh) if edges is None and n_faces else edges
    if n_faces and edges is not None:
        corner = mesh_corner_verts(mesh) if corner is None else corner
        try:
            sizes = rotkit.face_sizes(corner, *edges)
        except ValueError:
            sizes = None
        if sizes is not None and len(sizes) == n_faces:
            return sizes
    sizes = np.empty(n_faces, dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    return sizes


def mesh_corner_tangents(mesh) -> dict:
    """Per face corner (loop) tangent frames of a Mesh from its active UV map, object space.

    Calls mesh.calc_tangents() (MikkTSpace). Returns points (L, 3), tangents
    (L, 3), bitangent_signs (L,), normals (L, 3), float64, and vertex_indices
    (L,) int32 (each corner's vertex), or raises ValueError
    when the mesh has no UV map or has n-gons (MikkTSpace takes tris and quads).
    """
    if len(mesh.uv_layers) == 0:
        raise ValueError("has no UV map (tangent frames come from a UV map's tangent space)")
    sizes = mesh_face_sizes(mesh)
    if np.any(sizes > 4):
        raise ValueError(f"has {int(np.sum(sizes > 4))} n-gons (Blender's tangents need tris and quads)")
    mesh.calc_tangents(uvmap=mesh.uv_layers.active.name)
    n = len(mesh.loops)
    vidx = mesh_corner_verts(mesh)
    tangents = np.empty(n * 3, dtype=np.float32)
    mesh.loops.foreach_get("tangent", tangents)  # (MikkTSpace's; only on loops, item by item)
    signs = np.empty(n, dtype=np.float32)
    mesh.loops.foreach_get("bitangent_sign", signs)
    normals = mesh_corner_normals(mesh)
    mesh.free_tangents()
    return {
        "points": mesh_vertices(mesh)[vidx],
        "tangents": tangents.reshape(-1, 3).astype(np.float64),
        "bitangent_signs": signs.astype(np.float64),
        "normals": normals.astype(np.float64),
        "vertex_indices": vidx,
    }


def tangent_inputs(mesh) -> dict | None:
    """The arrays a mesh's MikkTSpace tangents are computed from, each read once in bulk: positions
    (V, 3) float32, corner_verts (L,) int32, corner_normals (L, 3) float32 (smooth/flat, sharp
    edges, custom normals) and corner_uvs (L, 2) float32 of the active UV map. None for a mesh
    without faces or UV map. tangent_inputs_fingerprint and mesh_corner_tangents_native share them."""
    if len(mesh.uv_layers) == 0 or len(mesh.loops) == 0:
        return None
    return {"positions": mesh_positions(mesh), "corner_verts": mesh_corner_verts(mesh),
            "corner_normals": mesh_corner_normals(mesh), "corner_uvs": mesh_corner_uvs(mesh)}


def tangent_inputs_fingerprint(mesh, inputs=None) -> tuple:
    """What a mesh's tangent frames (mesh_corner_tangents) are computed from, as a hashable key:
    the counts, the active UV map's name, and rotkit.checksum (64 bits) of the positions, the
    corners' vertices, their normals (smooth/flat, sharp edges, custom normals) and the UV map's
    coordinates -- bulk reads and a checksum at memory speed (~0.3 ms for 10^5 corners against
    the tangents' several ms). inputs: tangent_inputs(mesh) if already read. None for a mesh
    without faces or UV map."""
    inputs = tangent_inputs(mesh) if inputs is None else inputs
    if inputs is None:
        return None
    digest = 0
    for key in ("positions", "corner_verts", "corner_normals", "corner_uvs"):
        digest = rotkit.checksum(inputs[key], digest)
    return (len(mesh.vertices), len(mesh.loops), len(mesh.polygons), mesh.uv_layers.active.name, digest)


def mesh_corner_tangents_native(mesh, inputs=None) -> dict:
    """mesh_corner_tangents' frames (the same keys and errors) computed by
    rotkit.mikktspace_tangents from the bulk arrays (tangent_inputs, passed in if already read)
    instead of calc_tangents and its per-loop reads: Blender's MikkTSpace to float rounding
    (tests/blender/test_mikktspace.py), several times faster for 10^5 corners. The frames stay
    float32 (MikkTSpace's precision; rotkit.tangent_frame_lines reads float32 in place): points,
    tangents, normals (L, 3), bitangent_signs (L,); vertex_indices (L,) int32."""
    if len(mesh.uv_layers) == 0:
        raise ValueError("has no UV map (tangent frames come from a UV map's tangent space)")
    inputs = tangent_inputs(mesh) if inputs is None else inputs
    if inputs is None:
        raise ValueError("has no faces")
    vidx = inputs["corner_verts"]
    sizes = mesh_face_sizes(mesh, corner=vidx)
    if np.any(sizes > 4):
        raise ValueError(f"has {int(np.sum(sizes > 4))} n-gons (Blender's tangents need tris and quads)")
    try:
        tangents, signs = rotkit.mikktspace_tangents(inputs["positions"], vidx, sizes, inputs["corner_normals"],
                                                     inputs["corner_uvs"])
    except ValueError as err:  # NaN or inf in the mesh, a vertex index out of range
        raise ValueError(f"has unusable tangent inputs ({err})") from None
    return {
        "points": np.take(inputs["positions"], vidx, axis=0),
        "tangents": tangents,
        "bitangent_signs": signs,
        "normals": inputs["corner_normals"],
        "vertex_indices": vidx,
    }


def mesh_cage(mesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A Mesh as rotkit's cage: vertices (V, 3), face_sizes (F,), face_indices (sum,), object space.

    Face corners follow Blender's polygon loop order (loops are stored face after face).
    """
    indices = mesh_corner_verts(mesh)
    return mesh_vertices(mesh), mesh_face_sizes(mesh, indices), indices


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
    if n_loops == 3 * n_faces:  # every face has >= 3 corners: all are triangles, stored face after face
        return mesh_corner_verts(mesh).reshape(-1, 3)
    corner = mesh_corner_verts(mesh)
    edges = _corner_edges(mesh)
    if n_loops == 4 * n_faces and _only_quads(mesh, corner, edges):
        return _quad_split(corner.reshape(-1, 4), mesh_positions(mesh) if vertices is None else vertices)
    total = mesh_face_sizes(mesh, corner, edges)
    start = (np.cumsum(total) - total).astype(np.int32)  # face offsets, ascending
    if total.max() > 4:
        mesh.calc_loop_triangles()
        flat = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
        mesh.loop_triangles.foreach_get("vertices", flat)  # int32 in Blender, copied as is
        return flat.reshape(-1, 3)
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


def _quad_split(q, vertices) -> np.ndarray:
    """(2 Q, 3) triangles of (Q, 4) quads, each quad's two together, split as mesh_triangles says
    (Blender's rule, the same float32 expression: rotkit.split_quads, one pass)."""
    return rotkit.split_quads(q, vertices)


def _only_quads(mesh, corner, edges=None) -> bool:
    """Whether a mesh with 4 corners a face (len(loops) == 4 len(polygons)) has only quads, without
    reading its face offsets: each corner's edge ('.corner_edge', '.edge_verts') must join the
    corner's vertex and the next corner's in its quad as read 4 by 4, every such edge two distinct
    vertices, every quad four. Were some face a triangle or more than a quad, the first one (at a
    multiple of 4) would break it: a triangle at s makes corner s + 2's edge end at s (so vertex
    s + 3 = vertex s) and then corner s + 3's edge join the same vertex twice; a longer face makes
    corner s + 3's edge end at s + 4, which would have to be vertex s again, a face passing its own
    vertex twice (invalid: Blender's mesh.validate removes such faces). False where the attributes
    are missing. edges: _corner_edges if already read."""
    edges = _corner_edges(mesh) if edges is None else edges
    return edges is not None and rotkit.corners_form_quads(corner, *edges)


def mesh_polygons(mesh):
    """(face_sizes (F,) int32, face_indices (sum of sizes,) int32): the polygons in Blender's loop layout."""
    corner = mesh_corner_verts(mesh)
    return mesh_face_sizes(mesh, corner), corner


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


def mesh_is_closed(mesh) -> bool:
    """Every edge is used by exactly two faces (core.findings.closed)."""
    edge_index = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("edge_index", edge_index)
    return findings.closed(edge_index, len(mesh.edges), len(mesh.polygons))


def vertex_and_face_counts(ob, depsgraph=None) -> tuple[int, int]:
    """(vertices, faces) of a mesh object's evaluated mesh (modifiers applied) in depsgraph; of its own
    mesh without one, or where the depsgraph does not evaluate it (e.g. in an excluded collection)."""
    mesh = ob.data
    if depsgraph is not None:
        evaluated = ob.evaluated_get(depsgraph)
        if evaluated.data is not None:
            mesh = evaluated.data
    return len(mesh.vertices), len(mesh.polygons)
