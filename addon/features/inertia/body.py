"""Several mesh objects as one rigid body (Compute Mass Properties' "One Body", the batch tool's
`inertia --one-body`): each object's evaluated mesh in its own world transform, measured piece by
piece and combined (core.bodies), with warnings where closed pieces overlap or a mesh has several
shells. The result is in world space."""

import numpy as np

import rotkit

from ...blender import meshes, transforms
from ...core import bodies
from . import measure, store


def world_mesh(ob, depsgraph):
    """(vertices (V, 3) float64 in world space, triangles (T, 3)) of ob's evaluated mesh, the winding
    reversed under a mirroring transform (as Compute Mass Properties does)."""
    with meshes.evaluated_mesh(ob, depsgraph) as mesh:
        points = meshes.mesh_positions(mesh)
        triangles = meshes.mesh_triangles(mesh, points)
    points = transforms.transform_points(ob.matrix_world, points.astype(np.float64))
    if ob.matrix_world.determinant() < 0.0:
        triangles = triangles[:, ::-1]
    return points, triangles


def measure_body(objects, depsgraph_for, mode, density):
    """The body of `objects` (mesh objects; depsgraph_for(ob) evaluates each): (core.bodies.Body,
    {name: error} of pieces that could not be measured, names skipped for having no faces).
    Warnings (body.warnings) name overlapping closed pieces and meshes of several shells.
    Raises ValueError when no piece could be measured."""
    pieces, errors, faceless = [], {}, []
    for ob in objects:
        dg = depsgraph_for(ob)
        if measure.has_no_faces(ob, dg) and mode != "CONVEX":
            faceless.append(ob.name_full)
            continue
        try:
            v, t = world_mesh(ob, dg)
            if len(v) == 0:
                raise ValueError("the mesh has no vertices")
            if mode == "CONVEX":  # the piece is its hull: the overlap check is then of the hulls
                t = rotkit.convex_hull(v)
            r = rotkit.mass_properties(v, t, density=density, mode=mode.lower())
        except ValueError as err:
            if measure.has_no_faces(ob, dg):
                faceless.append(ob.name_full)
            else:
                errors[ob.name_full] = str(err)
            continue
        pieces.append(bodies.Piece(ob.name_full, v, t, r))
    if not pieces:
        raise ValueError("no mesh could be measured" + (
            f" ({'; '.join(f'{k}: {e}' for k, e in errors.items())})" if errors else ""))
    body = bodies.combine(pieces)
    body.warnings = _warnings(pieces, mode)
    return body, errors, faceless


def _warnings(pieces, mode) -> list[str]:
    """Overlapping closed pieces (across objects, and between the shells of one mesh) and meshes of
    several shells, in words."""
    out, checked = [], []
    for p in pieces:
        parts = bodies.split_shells(p.vertices, p.triangles) if mode != "CONVEX" else [(p.vertices, p.triangles)]
        if len(parts) > 1:
            out.append(f"{p.name} has {len(parts)} separate shells: each counts as a solid of its own "
                       "(an inside-out one as a cavity), so where they overlap their common volume counts twice")
            for k, (v, t) in enumerate(parts):
                try:
                    r = rotkit.mass_properties(v, t, mode="exact")
                except ValueError:
                    continue  # an open shell: no solid to test
                checked.append(bodies.Piece(f"{p.name} (shell {k + 1})", v, t, r))
        else:
            checked.append(p)
    for a, b, common, share in bodies.overlaps(checked):
        out.append(f"{a} and {b} overlap (about {common:.3g} cubic units, {100 * share:.2g}% of the smaller): "
                   "that volume counts twice in the body's mass")
    return out


def store_body(ob, body, mode, density, total_mass=None, depsgraph=None):
    """Store the body's result on ob (its active object) in world space, like Compute Mass Properties,
    with the pieces' names (store.BODY); ob's own fingerprint marks it (changes of the other pieces
    are not tracked)."""
    source = measure.source_fingerprint(ob, depsgraph, True) if depsgraph is not None else ""
    if total_mass is None:
        store.store(ob, body, mode, True, density, source)
    else:
        store.store(ob, body, mode, True, density * total_mass / body.mass, source, total_mass)
    ob.rotkit.mass.summary = f"one body of {len(body.pieces)} objects; {ob.rotkit.mass.summary}"
    ob[store.BODY] = "\n".join(body.pieces)
