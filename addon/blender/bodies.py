"""A mesh object as a rigid body in world space, read from Blender: its evaluated mesh's mass
properties (rotkit.mass_properties, as Compute Mass Properties integrates them in world space), its
world poses at (sub)frames, and what else moves it (parents, constraints, simulations)."""

import numpy as np

import rotkit

from ..core.inertia import loc_rot
from . import action_api, meshes, transforms


def world_mass_properties(ob, depsgraph, density: float = 1.0):
    """rotkit.mass_properties of ob's evaluated mesh in world space (modifiers applied; the winding
    reversed under a mirroring transform). Raises ValueError (rotkit.MeshError for an open mesh)."""
    evaluated = ob.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        points = meshes.mesh_vertices(mesh)
        triangles = meshes.mesh_triangles(mesh, points)
    finally:
        evaluated.to_mesh_clear()
    if len(points) == 0:
        raise ValueError("the mesh has no vertices")
    if len(triangles) == 0:
        raise ValueError("the mesh has no faces (a free spin needs a closed mesh)")
    points = transforms.transform_points(ob.matrix_world, points)
    if ob.matrix_world.determinant() < 0.0:
        triangles = triangles[:, ::-1]
    return rotkit.mass_properties(points, triangles, density=density, mode="exact")


def world_poses(scene, ob, frames, local_point):
    """(world orientations (N, 4) [w, x, y, z], world positions of local_point (N, 3)) of ob at the
    float frames (scene.frame_set with subframes; the current frame is restored)."""
    frame, sub = scene.frame_current, scene.frame_subframe
    q = np.empty((len(frames), 4))
    c = np.empty((len(frames), 3))
    p = np.append(np.asarray(local_point, dtype=np.float64), 1.0)
    try:
        for i, f in enumerate(frames):
            whole = int(np.floor(f))
            scene.frame_set(whole, subframe=float(f - whole))
            m = transforms.matrix_to_array(ob.matrix_world)
            q[i] = loc_rot(m)[1]
            c[i] = (m @ p)[:3]
    finally:
        scene.frame_set(frame, subframe=sub)
    return q, c


def parent_space(ob) -> np.ndarray:
    """(4, 4) the space ob's channels are in: parent.matrix_world @ matrix_parent_inverse, or identity."""
    if ob.parent is None:
        return np.eye(4)
    return transforms.matrix_to_array(ob.parent.matrix_world) @ transforms.matrix_to_array(ob.matrix_parent_inverse)


def _moved_by(ob) -> str:
    """What animates ob itself or moves it in a simulation, in words, or ''."""
    ad = ob.animation_data
    if ad is not None:
        if ad.action is not None and len(action_api.fcurves(ob) or ()):
            return "is animated"
        if len(ad.drivers):
            return "has drivers"
        if any(not t.mute for t in ad.nla_tracks):
            return "has NLA tracks"
    if len(ob.constraints):
        return "has constraints"
    if ob.rigid_body is not None:
        return "is a rigid body"
    return ""


def moving_parent(ob) -> str:
    """Why ob's parent space may move during a bake (the first ancestor that is animated, driven,
    constrained or simulated, or a parent that is not an object), or ''."""
    if ob.parent is not None and ob.parent_type != "OBJECT":
        return f"its parent relation is {ob.parent_type} (only object parents are supported)"
    p = ob.parent
    while p is not None:
        why = _moved_by(p)
        if why:
            return f"its parent {p.name} {why}: the bake needs a parent that stays still (bake or clear its motion, " \
                   "or unparent keeping the transform)"
        p = p.parent
    return ""


def world_rotation(ob) -> np.ndarray:
    """ob's world orientation [w, x, y, z] (its matrix_world's rotation, in doubles)."""
    return loc_rot(transforms.matrix_to_array(ob.matrix_world))[1]
