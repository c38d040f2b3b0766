"""The store itself, shared by the operator and the batch tool's `qtangents` subcommand."""

from ...blender import attributes, meshes
from ...core import qtangents


def store_mesh(mesh, precision="FLOAT") -> dict:
    """Encodes the mesh's tangent frames (MikkTSpace, active UV map) into its `_QTANGENT` corner
    attribute. Raises ValueError (nothing changed) when the mesh has no faces, no UV map or n-gons;
    returns what was stored and the problems that got fallback frames."""
    if mesh.library is not None:
        raise ValueError(f"is linked from library '{mesh.library.filepath}' and cannot be changed")
    sizes = meshes.mesh_face_sizes(mesh)
    if len(sizes) == 0:
        raise ValueError("has no faces (tangent frames are per face corner)")
    uvs = attributes.corner_uvs(mesh)
    t = meshes.mesh_corner_tangents_native(mesh)  # Blender's MikkTSpace to float rounding
    enc = qtangents.encode_corners(t["tangents"], t["normals"], t["bitangent_signs"], sizes, uvs, precision,
                                     vertex_indices=t["vertex_indices"])
    attributes.write_corner_quaternions(mesh, qtangents.ATTRIBUTE, enc.quaternions)
    return {"attribute": qtangents.ATTRIBUTE, "corners": len(enc.quaternions), "precision": precision,
            "uv_map": mesh.uv_layers.active.name, "mirrored_corners": int((enc.quaternions[:, 0] < 0).sum()),
            "degenerate_uv_faces": enc.degenerate_faces, "fallback_corners": enc.fallback_corners,
            "shared_tangent_corners": enc.shared_corners, "problems": enc.problems()}


def store_objects(objects, precision="FLOAT"):
    """store_mesh for the meshes of `objects` (a mesh several objects share is stored once).
    Returns (done: {object name: result}, errors: {object name: message})."""
    done, errors, by_mesh = {}, {}, {}
    for ob in objects:
        if ob.type != "MESH":
            continue
        key = ob.data.name_full
        if key in by_mesh:  # shared mesh: already stored (or failed) through another object
            kind, value = by_mesh[key]
            (done if kind == "done" else errors)[ob.name_full] = value
            continue
        try:
            result = store_mesh(ob.data, precision)
        except ValueError as err:
            errors[ob.name_full] = f"the mesh '{ob.data.name}' {err}"
            by_mesh[key] = ("error", errors[ob.name_full])
            continue
        result["mesh"] = ob.data.name_full
        done[ob.name_full] = result
        by_mesh[key] = ("done", result)
    return done, errors
