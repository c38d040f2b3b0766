"""Screw Blend (live DLB of targets) and the screw parameters panel.

Truth: pytransform3d (dual quaternions, screw parameters) and mathutils; the
DLB reference is written out here from Kavan et al.'s definition on
pytransform3d dual quaternions.
"""

import math
from types import SimpleNamespace

import bpy
import numpy as np
import pytransform3d.transformations as pt
from conftest import addon_module, operator_reports
from mathutils import Euler, Matrix


def empty(scene, name, loc, rot):
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.location = loc
    ob.rotation_euler = rot
    return ob


def rigid(M):
    t, q, _ = M.decompose()
    return np.array(Matrix.LocRotScale(t, q, None))


def reference_dlb(matrices, weights):
    """Dual-quaternion linear blending on pytransform3d's dual quaternions."""
    dqs = [pt.dual_quaternion_from_transform(m) for m in matrices]
    pivot = dqs[int(np.argmax(weights))]
    acc = np.zeros(8)
    for dq, w in zip(dqs, weights, strict=True):
        acc += w * (dq if np.dot(dq[:4], pivot[:4]) >= 0 else -dq)
    real = acc[:4] / np.linalg.norm(acc[:4])
    dual = acc[4:] / np.linalg.norm(acc[:4])
    dual -= np.dot(real, dual) * real  # make real . dual = 0
    return pt.transform_from_dual_quaternion(np.concatenate([real, dual]))


def select(active, *others):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in (*others, active):
        o.select_set(True)
    bpy.context.view_layer.objects.active = active


def test_one_target_at_weight_one_is_reproduced_exactly(scene):
    a = empty(scene, "A", (1, 2, 3), (0.3, -1.0, 2.0))
    f = empty(scene, "F", (0, 0, 0), (0, 0, 0))
    select(f, a)
    assert operator_reports(bpy.ops.object.rotkit_screw_blend_setup)[0] == {"FINISHED"}
    bpy.context.view_layer.update()
    assert np.abs(rigid(f.matrix_world) - rigid(a.matrix_world)).max() < 1e-6


def test_two_targets_equal_dlb_and_follow_live_without_shear(scene):
    a = empty(scene, "A", (1, 0, 0), (0, 0, 0))
    b = empty(scene, "B", (0, 3, 1), (0.2, 0.1, 2.8))
    f = empty(scene, "F", (0, 0, 0), (0, 0, 0))
    f.scale = (2.0, 2.0, 2.0)
    select(f, a, b)
    bpy.ops.object.rotkit_screw_blend_setup()
    f.rotkit.screw_blend.targets[0].weight = 0.3
    f.rotkit.screw_blend.targets[1].weight = 0.7
    for angle in (2.8, 3.1, -2.5):  # moving a target updates the follower (depsgraph handler)
        b.rotation_euler = (0.2, 0.1, angle)
        bpy.context.view_layer.update()
        weights = [t.weight for t in f.rotkit.screw_blend.targets]
        mats = [rigid(t.target.matrix_world) for t in f.rotkit.screw_blend.targets]
        want = reference_dlb(mats, weights)
        assert np.abs(rigid(f.matrix_world) - want).max() < 1e-5
        m3 = np.array(f.matrix_world)[:3, :3] / 2.0
        assert np.abs(m3.T @ m3 - np.eye(3)).max() < 1e-5  # orthonormal up to the kept scale: no shear


def test_blend_follows_animation_and_bakes(scene):
    a = empty(scene, "A", (0, 0, 0), (0, 0, 0))
    b = empty(scene, "B", (2, 0, 0), (0, 0, 0))
    for fr, z in ((1, 0.0), (11, 2.0)):
        b.rotation_euler = (0, 0, z)
        b.keyframe_insert("rotation_euler", frame=fr)
    f = empty(scene, "F", (0, 0, 0), (0, 0, 0))
    f.rotation_mode = "QUATERNION"
    select(f, a, b)
    bpy.ops.object.rotkit_screw_blend_setup()
    scene.frame_start, scene.frame_end = 1, 11
    live = {}
    for fr in range(1, 12):
        scene.frame_set(fr)
        live[fr] = rigid(f.matrix_world)
        want = reference_dlb([rigid(a.matrix_world), rigid(b.matrix_world)], [0.5, 0.5])
        assert np.abs(live[fr] - want).max() < 1e-5
    result, out = operator_reports(bpy.ops.object.rotkit_screw_blend_bake)
    assert result == {"FINISHED"}, out
    assert not f.rotkit.screw_blend.enabled
    for fr in range(1, 12):
        scene.frame_set(fr)
        assert np.abs(rigid(f.matrix_world) - live[fr]).max() < 1e-5


def test_blend_errors_are_reported(scene):
    f = empty(scene, "Lonely", (0, 0, 0), (0, 0, 0))
    select(f)
    assert not bpy.ops.object.rotkit_screw_blend_setup.poll()
    f.rotkit.screw_blend.enabled = True
    result, out = operator_reports(bpy.ops.object.rotkit_screw_blend_bake)
    assert result == {"ERROR"} and "Lonely: Screw Blend has no target with a positive weight" in out


def test_screw_parameters_between_keys_match_pytransform3d(scene):
    screw_params = addon_module("blender.poses")
    screw_bake = addon_module("features.screw_bake.bake")
    ob = empty(scene, "Mover", (0, 0, 0), (0, 0, 0))
    poses = [(1, (0, 0, 0), (0, 0, 0)), (21, (1, 2, 0.5), (0.4, -0.2, 1.3))]
    for fr, loc, rot in poses:
        ob.location, ob.rotation_euler = loc, rot
        ob.keyframe_insert("location", frame=fr)
        ob.keyframe_insert("rotation_euler", frame=fr)
    p = screw_params.screw_between_keys(screw_bake.Target(ob, ob, ""), 5)
    A = np.array(Matrix.LocRotScale(poses[0][1], Euler(poses[0][2]), None))
    B = np.array(Matrix.LocRotScale(poses[1][1], Euler(poses[1][2]), None))
    motion = pt.dual_quaternion_from_transform(B @ np.linalg.inv(A))
    q, s_axis, h, theta = pt.screw_parameters_from_dual_quaternion(motion)
    assert (p.frame_a, p.frame_b) == (1, 21)
    assert abs(p.angle - theta) < 1e-5
    assert np.allclose(p.axis, s_axis, atol=1e-5)
    assert abs(p.displacement - h * theta) < 1e-5
    assert abs(p.pitch - h) < 1e-5
    # The point lies on pytransform3d's axis line.
    assert np.linalg.norm(np.cross(p.point - q, s_axis)) < 1e-5

    class Layout:
        def __init__(self, labels):
            self.labels = labels

        def label(self, text="", **kwargs):
            self.labels.append(text)

        def __getattr__(self, name):
            return lambda *args, **kwargs: self

    labels = []
    ctx = SimpleNamespace(mode="OBJECT", active_object=ob, active_pose_bone=None, scene=scene)
    bpy.types.ROTKIT_PT_screw_motion.draw(SimpleNamespace(layout=Layout(labels)), ctx)
    assert any(t.startswith(f"Angle {math.degrees(theta):.2f}") for t in labels), labels
    assert any(t.startswith("Pitch ") for t in labels)


def test_a_mirrored_source_is_named_in_a_warning(scene):
    a = empty(scene, "Plain", (1, 0, 0), (0.3, 0, 0))
    m = empty(scene, "Mirror", (0, 1, 0), (0, 0, 0))
    m.scale = (-1.0, 1.0, 1.0)
    f = empty(scene, "Follower", (0, 0, 0), (0, 0, 0))
    bpy.context.view_layer.update()
    select(f, a, m)
    result, out = operator_reports(bpy.ops.object.rotkit_screw_blend_setup)
    assert result == {"FINISHED"}
    assert "Mirror: mirrored (negative scale)" in out and "Plain: mirrored" not in out


def _follows(f, a, b, weights=(0.5, 0.5)):
    want = reference_dlb([rigid(a.matrix_world), rigid(b.matrix_world)], list(weights))
    return np.abs(rigid(f.matrix_world) - want).max() < 1e-5


def test_followers_are_found_again_after_each_change_that_makes_or_removes_one(scene):
    """The live handlers keep each scene's followers between updates (they run on every frame change and
    every depsgraph update); what changes the followers must still be seen: the switch set from Python, a
    duplicate of a follower, a switch keyed to turn on mid-animation (no update callback runs then), a rename,
    a deletion, undo."""
    blend = addon_module("features.screw_blend.blend")
    a = empty(scene, "A", (0, 0, 0), (0, 0, 0))
    b = empty(scene, "B", (2, 0, 0), (0, 0, 1.0))
    f = empty(scene, "F", (5, 5, 5), (0, 0, 0))
    select(f, a, b)
    bpy.ops.object.rotkit_screw_blend_setup()
    bpy.context.view_layer.update()
    assert _follows(f, a, b)
    # Nothing changed: the next updates reuse what the last walk found.
    held = blend._candidates[scene.as_pointer()][1]
    for fr in (2, 3):
        scene.frame_set(fr)
    bpy.context.view_layer.update()
    assert blend._candidates[scene.as_pointer()][1] is held
    # A duplicate of the follower follows too (same targets), once a target moves.
    select(f)
    bpy.ops.object.duplicate()
    g = bpy.context.active_object
    assert g is not f and g.rotkit.screw_blend.enabled
    g.location = (9, 9, 9)
    b.rotation_euler = (0, 0, 2.0)
    bpy.context.view_layer.update()
    assert _follows(f, a, b) and _follows(g, a, b)
    # A rename keeps it.
    f.name = "Renamed"
    b.rotation_euler = (0, 0, 2.5)
    bpy.context.view_layer.update()
    assert _follows(f, a, b)
    # The switch keyed off at frame 1 and on at frame 5 on another object: it follows from frame 5.
    h = empty(scene, "H", (7, 0, 0), (0, 0, 0))
    t = h.rotkit.screw_blend.targets.add()
    t.target = a
    t = h.rotkit.screw_blend.targets.add()
    t.target = b
    h.rotkit.screw_blend.keyframe_insert("enabled", frame=1)  # off
    h.rotkit.screw_blend.enabled = True
    h.rotkit.screw_blend.keyframe_insert("enabled", frame=5)
    h.rotkit.screw_blend.enabled = False
    scene.frame_set(1)
    h.location = (7, 0, 0)
    b.rotation_euler = (0, 0, 0.7)
    scene.frame_set(2)
    assert tuple(h.matrix_world.translation) == (7, 0, 0)  # off: it stays
    scene.frame_set(5)
    assert h.rotkit.screw_blend.enabled and _follows(h, a, b)
    # A deleted follower, then a new object (the counts as before): no error, the rest still follow.
    select(g)
    bpy.ops.object.delete()
    empty(scene, "New", (0, 0, 0), (0, 0, 0))
    b.rotation_euler = (0, 0, 1.2)
    bpy.context.view_layer.update()
    assert _follows(f, a, b)
