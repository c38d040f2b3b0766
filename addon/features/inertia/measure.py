"""Measuring a mesh object's mass properties: its evaluated mesh (optionally subdivided, or its
limit surface) into rotkit.mass_properties, with the mesh's fingerprint; and the one policy the
operator and the batch tool share for computing and storing a result."""

import hashlib
import time
from dataclasses import dataclass

import numpy as np

import rotkit

from ...blender import meshes, transforms
from ...core import checksum, inertia
from ...core.meshes import quads_to_triangles
from . import store


def compute(ob, depsgraph, mode="EXACT", space="WORLD", density=1.0, levels=0):
    """rotkit.mass_properties of ob's evaluated mesh; returns (result, copy_seconds, compute_seconds,
    source): source is the mesh's fingerprint (source_fingerprint), from the positions read here.

    levels > 0: the evaluated mesh is first refined by uniform Catmull-Clark
    subdivision (rotkit.subdivide, OpenSubdiv) to that level.

    Raises ValueError naming the problem (empty mesh, NaN, open mesh in exact mode, ...).
    """
    t0 = time.perf_counter()
    with meshes.evaluated_mesh(ob, depsgraph) as mesh:
        points = meshes.mesh_positions(mesh)  # float32: rotkit widens it (and moves it to world space) itself
        source = _fingerprint(ob, mesh, points, space == "WORLD")
        if levels > 0:
            sizes, indices = meshes.mesh_polygons(mesh)
        else:
            triangles = meshes.mesh_triangles(mesh, points)
    if len(points) == 0:
        raise ValueError("the mesh has no vertices")
    transform = None
    if levels > 0:
        if len(sizes) == 0:
            raise ValueError("the mesh has no faces to subdivide")
        points, quads = rotkit.subdivide(points, sizes, indices, levels)
        triangles = quads_to_triangles(quads)
    if len(triangles) == 0 and mode != "CONVEX":
        raise ValueError("the mesh has no faces")
    if space == "WORLD":
        transform = transforms.matrix_to_array(ob.matrix_world)  # applied inside rotkit, in the widening pass
        triangles = _unmirrored(ob, triangles)
    t1 = time.perf_counter()
    result = _mass(points, triangles, density, mode, levels, transform)
    return result, t1 - t0, time.perf_counter() - t1, source


def _unmirrored(ob, triangles):
    """A mirroring transform (negative determinant) turns the mesh inside out in world space:
    the winding is reversed with it, so 'inverted' still describes the mesh's own normals."""
    return triangles[:, ::-1] if ob.matrix_world.determinant() < 0.0 else triangles


def source_fingerprint(ob, depsgraph, world_space: bool, kind: str | None = None) -> str:
    """What a stored result was computed from: the evaluated mesh's positions and face layout,
    and in world space the object's transform (see stale_reason). kind: FINGERPRINT (None), or
    an earlier kind (CRC_ADLER, BLAKE2B) to compare with a result stored by an earlier version."""
    with meshes.evaluated_mesh(ob, depsgraph) as mesh:
        return _fingerprint(ob, mesh, meshes.mesh_positions(mesh), world_space, kind)


# The fingerprint: rotkit.checksum (64 bits, at memory speed: the 6 MB of a 10^6-triangle mesh's
# positions in about 1 ms, where CRC-32 + Adler-32 took 2-5 ms and BLAKE2b 15 ms) of the positions,
# the face and corner counts and in world space the transform, marked with this prefix. Results
# stored by earlier versions hold CRC-32 + Adler-32 (prefix "c2:") or a BLAKE2b digest (no
# prefix), which stale_reason still reads.
FINGERPRINT = "c3:"
CRC_ADLER = "c2:"
BLAKE2B = ""


def fingerprint_kind(source: str) -> str:
    """Which kind of fingerprint a stored source is (FINGERPRINT, CRC_ADLER or BLAKE2B)."""
    for kind in (FINGERPRINT, CRC_ADLER):
        if source.startswith(kind):
            return kind
    return BLAKE2B


def _fingerprint(ob, mesh, positions, world_space: bool, kind: str | None = None) -> str:
    parts = [np.ascontiguousarray(positions), np.array([len(mesh.polygons), len(mesh.loops)], dtype=np.int64)]
    if world_space:
        parts.append(transforms.matrix_to_array(ob.matrix_world))
    if kind == BLAKE2B:
        h = hashlib.blake2b(parts[0].tobytes(), digest_size=16)
        for part in parts[1:]:
            h.update(part.tobytes())
        return h.hexdigest()
    if kind == CRC_ADLER:
        crc, adler = checksum.crc_adler(*parts)
        return f"{CRC_ADLER}{crc:08x}{adler:08x}"
    digest = 0
    for part in parts:
        digest = rotkit.checksum(part, digest)
    return f"{FINGERPRINT}{digest:016x}"


def stale_reason(ob, depsgraph) -> str:
    """Why ob's stored result no longer fits it, or '' (also when it has no fingerprint)."""
    p = ob.rotkit.mass
    if not p.source or source_fingerprint(ob, depsgraph, p.world_space, fingerprint_kind(p.source)) == p.source:
        return ""
    what = "mesh or transform" if p.world_space else "mesh"
    return f"its {what} changed since Compute Mass Properties; compute again"


def _mass(points, triangles, density, mode, level, transform=None):
    """rotkit.mass_properties (of the points moved by transform, if given); a mesh error of a
    subdivided mesh says so (its edge counts are the refined mesh's, not the cage's)."""
    try:
        return rotkit.mass_properties(points, triangles, density=density, mode=mode.lower(), transform=transform)
    except rotkit.MeshError as err:
        if level > 0:
            raise rotkit.MeshError(f"after subdividing to level {level} (counts are of the refined mesh): {err}") \
                from None
        raise


def compute_limit(ob, mode="EXACT", space="WORLD", density=1.0, tolerance=1e-4, max_level=7):
    """Mass properties of the Catmull-Clark limit surface of ob's cage, to a stated accuracy.

    The cage is the object's own mesh (its modifiers not applied) with its edge
    creases. Levels 2, 3, ... are refined with every vertex moved onto the limit
    surface (watertight, exactly on the surface); the error falls by about 4 per
    level (second order), so |m_L - m_(L-1)| / 3 estimates the error of level L.
    Stops when that is below tolerance * mass. Returns (result, level,
    estimated relative error). Raises ValueError naming the problem.
    """
    mesh = ob.data
    points = meshes.mesh_positions(mesh)
    if len(points) == 0:
        raise ValueError("the mesh has no vertices")
    sizes, indices = meshes.mesh_polygons(mesh)
    if len(sizes) == 0:
        raise ValueError("the mesh has no faces to subdivide")
    edges, creases = meshes.mesh_creases(mesh)
    if space == "WORLD":
        points = transforms.transform_points(ob.matrix_world, points)
    prev, est = None, float("inf")
    for level in range(2, max_level + 1):
        v, quads = rotkit.subdivide(points, sizes, indices, level, crease_edges=edges, creases=creases, limit=True)
        triangles = quads_to_triangles(quads)
        r = _mass(v, _unmirrored(ob, triangles) if space == "WORLD" else triangles, density, mode, level)
        if prev is not None:
            est = abs(r.mass - prev.mass) / 3.0 / max(abs(r.mass), 1e-300)
            if est <= tolerance:
                return r, level, est
        prev = r
    return r, max_level, est


@dataclass
class Measured:
    result: object  # rotkit.mass_properties' result
    source: str  # the fingerprint of what it was computed from (source_fingerprint)
    copy_seconds: float  # Blender -> arrays
    compute_seconds: float
    level: int | None = None  # limit surface: the level reached
    estimate: float | None = None  # limit surface: the estimated relative error of the mass


def measure(ob, depsgraph, mode, space, density, levels=0, limit_tolerance=None) -> Measured:
    """ob's mass properties: of its evaluated mesh (refined to `levels`), or with limit_tolerance of
    its cage's limit surface to that relative accuracy. Raises ValueError naming the problem."""
    if limit_tolerance is None:
        r, t_copy, t_compute, source = compute(ob, depsgraph, mode, space, density, levels)
        return Measured(r, source, t_copy, t_compute)
    t0 = time.perf_counter()
    r, level, est = compute_limit(ob, mode, space, density, limit_tolerance)
    t_compute = time.perf_counter() - t0
    return Measured(r, source_fingerprint(ob, depsgraph, space == "WORLD"), 0.0, t_compute, level, est)


def measure_and_store(ob, depsgraph, mode, space, density=1.0, total_mass=None, levels=0,
                      limit_tolerance=None) -> Measured:
    """measure, then store the result on ob (Compute Mass Properties and the batch tool's `inertia`).
    With a total mass: integrated at density 1, then scaled (mass and inertia are linear in it)."""
    m = measure(ob, depsgraph, mode, space, 1.0 if total_mass is not None else density, levels, limit_tolerance)
    world = space == "WORLD"
    if total_mass is not None:
        store.store(ob, m.result, mode, world, total_mass / m.result.mass, m.source, total_mass)
    else:
        store.store(ob, m.result, mode, world, density, m.source)
    return m


@dataclass
class Skipped:
    """Mesh objects left out of a measurement, by why: not failures."""

    no_faces: list  # names: nothing to integrate (e.g. Rigify's WGT-* widgets, wire-only meshes)
    hidden: list  # names: not rendered (with skip_hidden only)

    def line(self) -> str:
        """One summary line ('' when nothing was skipped)."""
        return inertia.skipped_line(self.no_faces, self.hidden)


def has_no_faces(ob, depsgraph, limit_surface=False) -> bool:
    """ob's mesh has vertices but no faces (a wire or point mesh: nothing to integrate); of the
    evaluated mesh (modifiers applied), or with limit_surface of the object's own mesh (the cage that
    is refined). An empty mesh is not one of them: it stays an error ("the mesh has no vertices")."""
    vertices, faces = meshes.vertex_and_face_counts(ob, None if limit_surface else depsgraph)
    return vertices > 0 and faces == 0


def measure_or_skip(ob, depsgraph, mode, space, skipped: Skipped, **kw):
    """measure_and_store ob, or add it to skipped (and return None) when it has no faces: in exact
    and shell mode always; in convex mode (the hull of the vertices: a point cloud is a solid there)
    only when its vertices bound no solid. Raises ValueError for the other problems."""
    faceless = has_no_faces(ob, depsgraph, kw.get("limit_tolerance") is not None)
    if faceless and mode != "CONVEX":
        skipped.no_faces.append(ob.name_full)
        return None
    try:
        return measure_and_store(ob, depsgraph, mode, space, **kw)
    except ValueError:
        if faceless:
            skipped.no_faces.append(ob.name_full)
            return None
        raise
