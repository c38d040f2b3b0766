"""Screw Blend: an object follows the dual-quaternion blend (DLB) of several
target transforms, like a multi-parent Child Of without shear or the
candy-wrapper of matrix blending.

Live: handlers on frame change and depsgraph updates set each enabled
follower's world matrix from its targets' evaluated world matrices (rigid
parts, rotkit.dq_blend); the follower keeps its own scale. A re-entrancy
guard and an equality check stop the update from feeding itself.
Bake: the same blend keyed on every frame of a range.
"""

import bpy
import numpy as np
from bpy.app.handlers import persistent
from mathutils import Matrix

import rotkit

from ...blender import transforms
from ...core import rotation_modes
from ...ui.handlers import handler_set

_busy = False


class BlendError(ValueError):
    pass


def blend_matrix(follower, depsgraph=None) -> Matrix:
    """The blended world matrix for follower (its own scale kept); raises BlendError."""
    sb = follower.rotkit.screw_blend
    items = [(t.target, t.weight) for t in sb.targets if t.target is not None and t.weight > 0.0]
    if not items:
        raise BlendError(f"{follower.name}: Screw Blend has no target with a positive weight")
    if any(ob == follower for ob, _ in items):
        raise BlendError(f"{follower.name}: an object cannot be its own Screw Blend target")
    mats = transforms.rigid_world_matrices([ob for ob, _ in items], depsgraph)
    dqs = rotkit.dq_from_matrix(mats)
    blended = rotkit.dq_blend(dqs, np.array([w for _, w in items]))
    rigid = transforms.array_to_matrix(rotkit.matrix_from_dq(blended))
    scale = follower.matrix_world.to_scale()
    return rigid @ Matrix.Diagonal((*scale, 1.0))


# Each scene's followers, walked for only when something that could change them changed: the
# handlers run on every frame change and every depsgraph update (each click in the UI), and a walk
# reads a property of every object of the scene (17 ms at 10^4 objects, with no follower at all).
# A walk keeps the candidates: the followers, and every object with animation data (a keyed or
# driven Screw Blend switch changes with the frame and calls no update callback). The key: a
# generation bumped where followers change (Screw Blend settings' update callback, file load, undo,
# redo) and the counts of the scene's objects (add, append, duplicate, delete, link, unlink) and
# of actions (the first key on an object makes one). Objects are held, not names (renames keep
# them); a held one gone (ReferenceError) is a miss.
_generation = 0
_candidates = {}  # scene.as_pointer() -> (key, [objects])


def followers_changed(*_args) -> None:
    """Next followers() walks the scenes again."""
    global _generation
    _generation += 1
    _candidates.clear()


def followers(scene):
    """The scene's objects with Screw Blend enabled."""
    key = (_generation, len(scene.objects), len(bpy.data.actions))
    hit = _candidates.get(scene.as_pointer())
    if hit is not None and hit[0] == key:
        try:
            return [ob for ob in hit[1] if ob.rotkit.screw_blend.enabled]
        except ReferenceError:  # a held object was removed (and another added: the counts agree)
            pass
    held = [ob for ob in scene.objects if ob.rotkit.screw_blend.enabled or ob.animation_data is not None]
    _candidates[scene.as_pointer()] = (key, held)
    return [ob for ob in held if ob.rotkit.screw_blend.enabled]


def update_all(scene, depsgraph=None) -> None:
    global _busy
    if _busy:
        return
    _busy = True
    try:
        for ob in followers(scene):
            try:
                m = blend_matrix(ob, depsgraph)
            except BlendError:
                continue  # the panel shows why
            if max(abs(a - b) for ra, rb in zip(m, ob.matrix_world, strict=True)
                   for a, b in zip(ra, rb, strict=True)) > 1e-7:
                ob.matrix_world = m
    finally:
        _busy = False


@persistent
def _on_frame_change(scene, depsgraph=None):
    update_all(scene)


@persistent
def _on_depsgraph_update(scene, depsgraph=None):
    if followers(scene):
        update_all(scene)


@persistent
def _on_data_replaced(*_args):
    followers_changed()  # load, undo, redo: every held object may be a new one


def bake(follower, frame_start: int, frame_end: int) -> int:
    """Key the follower's location, rotation and scale with the blend on every frame; returns keys per channel."""
    scene = bpy.context.scene
    keep = scene.frame_current
    sb = follower.rotkit.screw_blend
    prop, _ = rotation_modes.rotation_path(follower.rotation_mode)
    poses = []
    try:
        for f in range(frame_start, frame_end + 1):
            sb.enabled = True
            scene.frame_set(f)
            m = blend_matrix(follower)
            sb.enabled = False  # the keys take over; the live handler must not move it now
            # At frame f, so an animated parent turns the world pose into the right local channels.
            follower.matrix_world = m
            follower.keyframe_insert("location", frame=f)
            follower.keyframe_insert(prop, frame=f)
            poses.append(f)
    finally:
        sb.enabled = False
        scene.frame_set(keep)
    return len(poses)


_HANDLERS = ((bpy.app.handlers.frame_change_post, _on_frame_change),
             (bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
             (bpy.app.handlers.load_post, _on_data_replaced),
             (bpy.app.handlers.undo_post, _on_data_replaced),
             (bpy.app.handlers.redo_post, _on_data_replaced))


register, unregister = handler_set(_HANDLERS)
