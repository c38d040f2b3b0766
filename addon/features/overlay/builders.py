"""The overlay's builders: one per layer, (object, evaluated object, settings, budget) -> Entry or None.

Each reads what it draws through the Blender boundary and builds flat line arrays with rotkit;
an Entry holds numpy arrays only (never Blender objects).
"""

import bpy
import numpy as np

import rotkit

from ...blender import attributes, meshes, poses, sampling, transforms
from ...core import overlay as layers
from ...core import qtangents
from ...core.rotation_modes import rotation_path
from ...core.targets import Target


class Entry:
    """Lines of one layer of one object: positions (V, 3) and colors (V, 4) float32."""

    __slots__ = ("colors", "frames", "message", "owner", "positions", "total")

    def __init__(self, positions, colors, frames, total, message="", owner=""):
        self.positions = positions
        self.colors = colors
        self.frames = frames  # frames (triads, tangent frames, boxes) drawn
        self.total = total  # frames there are before the Max Frames cap
        self.message = message  # why less (or nothing) is drawn, "" if all is drawn
        self.owner = owner  # screw axes: the pose bone drawn for ("" for the object itself)


# --- builders: one per layer, (object, evaluated object, settings, budget) -> Entry or None


def _axis_colors(s):
    return np.array([s.color_x, s.color_y, s.color_z], dtype=np.float64)


def _left_colors(s):
    return np.array([s.left_x, s.left_y, s.left_z], dtype=np.float64)


def _out_of_budget(what):
    """The entry of a one-frame layer (an object's triad, its box) once Max Frames is used up:
    nothing drawn, counted as capped, with a notice."""
    return Entry(*_empty(), 0, 1, layers.capped_message(0, 1, what))


def _object_triads(ob, ob_eval, s, budget):
    if budget < 1:
        return _out_of_budget("object triad")
    m = transforms.object_matrices([ob_eval])
    relative = s.size_mode == "RELATIVE"
    pos, col = rotkit.triad_lines(m, size=s.size, normalize=not relative, colors=_axis_colors(s))
    return Entry(pos, col, 1, 1)


def _bone_triads(ob, ob_eval, s, budget):
    if ob.type != "ARMATURE" or ob_eval.pose is None or len(ob_eval.pose.bones) == 0:
        return None
    m, lengths = transforms.pose_bone_matrices(ob_eval)
    total = len(m)
    keep = layers.thin(total, budget)
    m, lengths = m[keep], lengths[keep]
    if s.size_mode == "RELATIVE":
        size = s.size * lengths  # world-length axes, scaled by each bone's length
    else:
        size = s.size
    pos, col = rotkit.triad_lines(m, size=size, normalize=True, colors=_axis_colors(s))
    return Entry(pos, col, len(m), total, layers.capped_message(len(m), total, "bone triads"))


# Object-space corner frames of the Tangent Frames layer per object (session_uid -> (key, frames)):
# the tangents (rotkit.mikktspace_tangents on the bulk-read inputs) are most of a build, and moving
# an object, or playing its animation, leaves its frames as they were. Reused while the mesh's tangent inputs (meshes.
# tangent_inputs_fingerprint) are the same; numpy arrays only; dropped with the overlay's entries.
CORNER_FRAMES = {}


def _tangent_frames(ob, ob_eval, s, budget):
    if ob.type != "MESH":
        return None
    mesh = ob_eval.to_mesh()
    try:
        if len(mesh.loops) == 0:
            return Entry(*_empty(), 0, 0, "tangent frames: the mesh has no faces")
        inputs = meshes.tangent_inputs(mesh)  # read once: for the key and, where it changed, the tangents
        key = meshes.tangent_inputs_fingerprint(mesh, inputs)
        cached = CORNER_FRAMES.get(ob.session_uid)
        if key is not None and cached is not None and cached[0] == key:
            t = cached[1]
        else:
            try:
                t = meshes.mesh_corner_tangents_native(mesh, inputs)
            except ValueError as err:
                return Entry(*_empty(), 0, 0, f"tangent frames: the mesh {err}")
            CORNER_FRAMES[ob.session_uid] = (key, t)
    finally:
        ob_eval.to_mesh_clear()
    return _corner_frame_lines(ob_eval, t, s, budget, "tangent frames")


def keep_corner_frames(uids) -> None:
    """Drops the cached corner frames of objects not in `uids` (those no longer shown)."""
    for uid in [u for u in CORNER_FRAMES if u not in uids]:
        del CORNER_FRAMES[uid]


def _qtangent_frames(ob, ob_eval, s, budget):
    """Frames decoded from the _QTANGENT attribute (the evaluated mesh's: modifiers carry it)."""
    if ob.type != "MESH":
        return None
    mesh = ob_eval.to_mesh()
    try:
        try:
            q = attributes.read_corner_quaternions(mesh, qtangents.ATTRIBUTE)
        except ValueError as err:
            return Entry(*_empty(), 0, 0, f"stored qtangents: the mesh {err}")
        vidx = meshes.mesh_corner_verts(mesh)
        points = meshes.mesh_vertices(mesh)[vidx]
    finally:
        ob_eval.to_mesh_clear()
    tangents, _b, normals, signs, valid = qtangents.decode(q)
    t = {"points": points[valid], "tangents": tangents[valid], "bitangent_signs": signs[valid],
         "normals": normals[valid], "vertex_indices": vidx[valid]}
    entry = _corner_frame_lines(ob_eval, t, s, budget, "stored qtangents")
    missing = int(np.count_nonzero(~valid))
    if missing and not entry.message:
        entry.message = f"stored qtangents: {missing} corner(s) hold no quaternion (store again)"
    return entry


def _corner_frame_lines(ob_eval, t, s, budget, what):
    """Lines of per-corner frames t (points, tangents, bitangent_signs, normals, vertex_indices),
    world space, thinned to the budget; per vertex (its first corner) with Tangent Domain Vertices."""
    if s.tangent_domain == "VERTEX":  # each vertex's first corner
        _, first = np.unique(t["vertex_indices"], return_index=True)
        t = {k: v[first] for k, v in t.items()}
    total = len(t["points"])
    keep = layers.thin(total, budget)
    signs = t["bitangent_signs"][keep]
    pos, col = rotkit.tangent_frame_lines(  # moved to world space inside (a mirroring matrix negates the signs)
        t["points"][keep],
        t["tangents"][keep],
        signs,
        t["normals"][keep],
        size=s.frame_size,
        colors=_axis_colors(s),
        left_colors=_left_colors(s),
        transform=transforms.matrix_to_array(ob_eval.matrix_world),
    )
    frames = len(signs)
    return Entry(pos, col, frames, total, layers.capped_message(frames, total, what))


def has_subsurf(ob):
    return ob.type == "MESH" and any(m.type == "SUBSURF" and m.show_viewport for m in ob.modifiers)


def _limit_frames(ob, ob_eval, s, budget):
    """Frames on the limit surface of the object's own mesh (modifiers before the subsurf are not applied)."""
    if not has_subsurf(ob):
        return None
    vertices, sizes, indices = meshes.mesh_cage(ob.data)
    if len(sizes) == 0:
        return Entry(*_empty(), 0, 0, "limit frames: the mesh has no faces")
    tiles = int(np.where(sizes == 4, 1, sizes).sum())  # quads: one (u, v) tile, n-gons: n
    total = tiles * s.limit_density**2
    density, message = layers.limit_density(tiles, s.limit_density, budget)
    if density < 1:
        return Entry(*_empty(), 0, total, f"limit frames: {len(sizes)} faces exceed Max Frames")
    try:
        fr = rotkit.limit_surface_frames(vertices, sizes, indices, density=density)
    except ValueError as err:
        return Entry(*_empty(), 0, 0, f"limit frames: {err}")
    mw = ob_eval.matrix_world
    n = len(fr["faces"])
    pos, col = rotkit.tangent_frame_lines(
        transforms.transform_points(mw, fr["positions"]),
        transforms.transform_directions(mw, fr["du"]),
        np.ones(n),
        transforms.transform_normals(mw, fr["normals"]),
        size=s.frame_size,
        colors=_axis_colors(s),
    )
    return Entry(pos, col, n, max(total, n), message)


def _principal_boxes(ob, ob_eval, s, budget):
    p = getattr(ob, "rotkit", None)
    if p is None or not p.principal.valid:
        return None
    if budget < 1:
        return _out_of_budget("principal box")
    p = p.principal
    q = np.array(p.orientation, dtype=np.float64)  # [w, x, y, z] as stored
    size = np.array(p.box_size, dtype=np.float64)
    pos, col = rotkit.box_lines(np.array([p.box_center]), q[None], size[None], colors=_axis_colors(s))
    # The principal axes from the center, reaching the box faces: columns R diag(size / 2).
    axes = np.eye(4)
    axes[:3, :3] = transforms.matrix_to_array(transforms.quat_to_blender(q).to_matrix()) @ np.diag(size / 2)
    axes[:3, 3] = p.center
    apos, acol = rotkit.triad_lines(axes[None], size=1.0, normalize=False, colors=_axis_colors(s))
    pos, col = np.concatenate([pos, apos]), np.concatenate([col, acol])
    if not p.world_space:  # stored in object space: follow the object
        pos = transforms.transform_points(ob_eval.matrix_world, pos).astype(np.float32)
    return Entry(pos, col, 1, 1)


def _angular_velocity(ob, ob_eval, s, budget):
    """Arrows of omega (rad/s, world axes) for the object and its pose bones whose rotation is animated:
    central differences of the F-curves half a frame either side; parents and rest poses are taken as
    they are at the current frame (constraints and drivers are not differentiated)."""
    fcurves = sampling.action_fcurves(ob)
    if not fcurves:
        return None
    scene = s.id_data  # the settings' scene
    frame = scene.frame_current + scene.frame_subframe
    fps = scene.render.fps / scene.render.fps_base
    h = 0.5
    animated = {fc.data_path for fc in fcurves}
    owners = []  # (owner, F-curve path prefix, world rotation of its parent space, origin)
    if rotation_path(ob.rotation_mode)[0] in animated:
        parent_space = ob_eval.matrix_world @ ob_eval.matrix_basis.inverted_safe()
        owners.append((ob, "", parent_space, ob_eval.matrix_world.translation))
    if ob.type == "ARMATURE" and ob_eval.pose is not None:
        for pb in ob_eval.pose.bones:
            prefix = f'pose.bones["{pb.name}"].'
            if prefix + rotation_path(pb.rotation_mode)[0] in animated:
                world = ob_eval.matrix_world @ pb.matrix
                owners.append((pb, prefix, world @ pb.matrix_basis.inverted_safe(), world.translation))
    if not owners:
        return None
    total = len(owners)
    owners = [owners[i] for i in np.arange(total)[layers.thin(total, budget)]]
    before, after, origins = [], [], []
    for owner, prefix, parent_space, origin in owners:
        r = parent_space.to_3x3().normalized().to_quaternion()
        before.append(transforms.quat_to_array(r @ sampling.rotation_at(fcurves, prefix, owner, frame - h)))
        after.append(transforms.quat_to_array(r @ sampling.rotation_at(fcurves, prefix, owner, frame + h)))
        origins.append(origin[:])
    color = np.array(s.velocity_color, dtype=np.float64)
    pos, col = rotkit.angular_velocity_lines(
        np.array(origins),
        np.array(before),
        np.array(after),
        dt=2 * h / fps,
        scale=s.velocity_scale,
        color=color,
    )
    n = len(owners)
    return Entry(pos, col, n, total, layers.capped_message(n, total, "angular velocity arrows"))


SCREW_PATH_SAMPLES = 48


def screw_owner(ob) -> str:
    """Whose screw the layer draws for the active object ob: its active pose bone's name in Pose Mode,
    else "" (the object itself)."""
    if ob.type == "ARMATURE" and ob.mode == "POSE" and ob.data.bones.active is not None:
        return ob.data.bones.active.name
    return ""


def _screw_axes(ob, ob_eval, s, budget):
    """The screw between the keys around the current frame, for the active object or pose bone:
    its axis line and the helical path of the origin, in world space."""
    bone = screw_owner(ob)
    entry = _screw_axes_entry(ob, ob_eval, s, bone)
    if entry is not None:
        entry.owner = bone  # refresh rebuilds the entry when the active bone is another
    return entry


def _screw_axes_entry(ob, ob_eval, s, bone):
    view_layer = bpy.context.view_layer
    if view_layer is None or view_layer.objects.active != ob:
        return None
    target = Target(ob, ob, "")
    parent_space = ob_eval.matrix_world @ ob_eval.matrix_basis.inverted_safe()
    if bone:
        pb = ob.pose.bones[bone]
        pb_eval = ob_eval.pose.bones[pb.name]
        target = Target(ob, pb, f'pose.bones["{pb.name}"]')
        parent_space = ob_eval.matrix_world @ pb_eval.matrix @ pb_eval.matrix_basis.inverted_safe()
    if sampling.action_fcurves(ob) == ():
        return None
    try:
        p = poses.screw_between_keys(target, s.id_data.frame_current)
    except ValueError as err:
        return Entry(*_empty(), 0, 0, f"screw axes: {err}")
    if p is None:
        return Entry(*_empty(), 0, 0, "screw axes: needs two keys")
    keys = np.array([p.frame_a, p.frame_b])
    loc, q, _scale = poses.key_poses(target, keys)  # matrix_basis at the keys, the deltas included
    dq = rotkit.dq_from_transform(q, loc.T)
    u = np.linspace(0.0, 1.0, SCREW_PATH_SAMPLES)
    _q, path = rotkit.transform_from_dq(rotkit.dq_sclerp(dq[0], dq[1], u))
    path = transforms.transform_points(parent_space, path)
    m = transforms.matrix_to_array(parent_space)
    axis = m[:3, :3] @ p.axis
    axis /= max(np.linalg.norm(axis), 1e-300)
    point = transforms.transform_points(parent_space, p.point[None])[0]
    mid = path.mean(axis=0)
    center = point + np.dot(mid - point, axis) * axis
    half = 0.6 * max(np.ptp(path @ axis), 2.0 * np.linalg.norm(path - center, axis=1).max(), 1e-3)
    pos = [center - half * axis, center + half * axis]
    col = [s.screw_color[:], s.screw_color[:]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        pos += [a, b]
        col += [s.path_color[:], s.path_color[:]]
    return Entry(np.array(pos, np.float32), np.array(col, np.float32), 1, 1)


def _empty():
    return np.zeros((0, 3), np.float32), np.zeros((0, 4), np.float32)


BUILDERS = {
    "object_triads": _object_triads,
    "bone_triads": _bone_triads,
    "tangent_frames": _tangent_frames,
    "qtangent_frames": _qtangent_frames,
    "limit_frames": _limit_frames,
    "principal_boxes": _principal_boxes,
    "angular_velocity": _angular_velocity,
    "screw_axes": _screw_axes,
}


