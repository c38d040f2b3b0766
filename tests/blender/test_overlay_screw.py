"""The overlay's screw-axes layer: axis line and helical path, checked against
pytransform3d's screw parameters and Blender's own evaluated world matrices."""

import blender_session
import bpy
import numpy as np
import pytest
import pytransform3d.transformations as pt
from conftest import addon_module
from mathutils import Matrix, Quaternion


@pytest.fixture
def overlay(scene):
    s = scene.rotkit_overlay
    s.enabled = True
    for layer in addon_module("features.overlay.cache").LAYERS:
        setattr(s, layer, False)
    s.screw_axes = True
    yield s
    s.enabled = False


def keyed(scene, parent=None):
    ob = bpy.data.objects.new("Screwer", None)
    scene.collection.objects.link(ob)
    ob.parent = parent
    for fr, loc, rot in ((1, (1, 0, 0), (0, 0, 0)), (21, (0.5, 2, 1.5), (0.3, -0.2, 1.6))):
        ob.location, ob.rotation_euler = loc, rot
        ob.keyframe_insert("location", frame=fr)
        ob.keyframe_insert("rotation_euler", frame=fr)
    bpy.context.view_layer.objects.active = ob
    return ob


@pytest.mark.parametrize("deltas", [False, True])
def test_axis_and_helix_in_world_space(scene, overlay, deltas):
    parent = bpy.data.objects.new("Base", None)
    scene.collection.objects.link(parent)
    parent.location, parent.rotation_euler = (3, -1, 2), (0.5, 0.2, -0.4)
    ob = keyed(scene, parent)
    if deltas:  # Blender moves the object by T(location + delta) R(delta) R(rotation): so does its screw
        ob.delta_location, ob.delta_rotation_euler, ob.delta_scale = (0.4, -0.3, 1.0), (0.8, 0.1, -0.6), (2, 1, 1)
    scene.frame_set(5)
    w = {}
    for fr in (1, 21):
        scene.frame_set(fr)
        t, q, _ = ob.matrix_world.decompose()
        w[fr] = np.array(Matrix.LocRotScale(t, q, None))
    scene.frame_set(5)
    bpy.context.view_layer.update()
    e = addon_module("features.overlay.cache").CACHE.entries.get((ob.session_uid, "screw_axes"))
    assert e is not None and e.message == ""
    pos = e.positions.astype(np.float64)
    axis_a, axis_b = pos[0], pos[1]
    path = np.vstack([pos[2::2], pos[-1:]])
    q, s_axis, h, theta = pt.screw_parameters_from_dual_quaternion(
        pt.dual_quaternion_from_transform(w[21] @ np.linalg.inv(w[1])))
    d = (axis_b - axis_a) / np.linalg.norm(axis_b - axis_a)
    assert abs(abs(d @ s_axis) - 1.0) < 1e-5  # the world screw axis direction
    assert np.linalg.norm(np.cross(axis_a - q, s_axis)) < 1e-4  # ... through pytransform3d's axis point
    # The path runs from the origin at one key to the origin at the next, on a helix round that axis.
    assert np.abs(path[0] - w[1][:3, 3]).max() < 1e-5 and np.abs(path[-1] - w[21][:3, 3]).max() < 1e-5
    radius = np.linalg.norm(np.cross(path - q, s_axis), axis=1)
    assert np.ptp(radius) < 1e-5
    along = (path - q) @ s_axis
    assert abs((along[-1] - along[0]) - h * theta) < 1e-5


def test_only_the_active_object_and_reasons(scene, overlay):
    ob = keyed(scene)
    other = bpy.data.objects.new("Other", None)
    scene.collection.objects.link(other)
    bpy.context.view_layer.objects.active = other
    bpy.context.view_layer.update()
    cache = addon_module("features.overlay.cache").CACHE
    assert (ob.session_uid, "screw_axes") not in cache.entries
    one = bpy.data.objects.new("OneKey", None)
    scene.collection.objects.link(one)
    one.keyframe_insert("location", frame=1)
    bpy.context.view_layer.objects.active = one
    bpy.context.view_layer.update()
    assert cache.entries[(one.session_uid, "screw_axes")].message == "screw axes: needs two keys"


def make_active(ob):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob


def screw_entries():
    entries = addon_module("features.overlay.cache").CACHE.entries
    return {uid: e for (uid, layer), e in entries.items() if layer == "screw_axes"}


def spinner(scene, name, x):
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.location = (x, 0, 0)
    ob.keyframe_insert("rotation_euler", frame=1)
    ob.rotation_euler.z = 3
    ob.keyframe_insert("rotation_euler", frame=31)
    return ob


def test_the_previous_active_objects_screw_goes_when_another_becomes_active(scene, overlay):
    """Changing the active object touches neither object in the depsgraph; the entry of the one that is
    no longer active must still go on the next refresh (the layer is drawn for the active object only)."""
    cache = addon_module("features.overlay.cache")
    a, b = spinner(scene, "A", 0), spinner(scene, "B", 5)
    scene.frame_set(10)
    make_active(a)
    bpy.context.view_layer.update()
    assert set(screw_entries()) == {a.session_uid}
    make_active(b)
    bpy.context.view_layer.update()
    cache.refresh(scene, bpy.context.evaluated_depsgraph_get())
    assert set(screw_entries()) == {b.session_uid}
    axis = screw_entries()[b.session_uid].positions[:2].astype(np.float64)
    assert np.allclose(axis[:, :2], [5, 0], atol=1e-5)  # B's screw: about Z through B's origin
    # Kept while nothing changes: another refresh neither rebuilds it nor brings A's back.
    built, entry = cache.CACHE.rebuilds, screw_entries()[b.session_uid]
    cache.refresh(scene, bpy.context.evaluated_depsgraph_get())
    assert cache.CACHE.rebuilds == built and screw_entries() == {b.session_uid: entry}
    make_active(a)
    cache.refresh(scene, bpy.context.evaluated_depsgraph_get())
    assert set(screw_entries()) == {a.session_uid}


def test_the_active_pose_bones_screw_follows_the_active_bone_and_object(scene, overlay):
    cache = addon_module("features.overlay.cache")
    rig = blender_session.add_armature(scene, "Rig", [("B0", (0, 0, 0), (0, 0, 1)), ("B1", (3, 0, 0), (3, 0, 1))])
    make_active(rig)
    bpy.ops.object.mode_set(mode="POSE")
    for pb, z in zip(rig.pose.bones, (1.0, -2.0), strict=True):
        pb.keyframe_insert("rotation_quaternion", frame=1)
        pb.rotation_quaternion = Quaternion((0, 1, 0), z)  # about the bone's own Y (world Z: the bones stand up)
        pb.keyframe_insert("rotation_quaternion", frame=31)
    scene.frame_set(10)

    def axis_through():
        e = screw_entries()[rig.session_uid]
        assert e.message == ""
        return e.positions[:2, :2].astype(np.float64)

    rig.data.bones.active = rig.data.bones["B0"]
    bpy.context.view_layer.update()
    assert np.allclose(axis_through(), [0, 0], atol=1e-5)
    rig.data.bones.active = rig.data.bones["B1"]  # whatever the depsgraph is told, the next refresh follows it
    cache.refresh(scene, bpy.context.evaluated_depsgraph_get())
    assert np.allclose(axis_through(), [3, 0], atol=1e-5)
    # Another object becomes active while the rig stays in Pose Mode: the bone's screw goes.
    other = spinner(scene, "Other", -4)
    bpy.context.view_layer.update()
    bpy.context.view_layer.objects.active = other
    cache.refresh(scene, bpy.context.evaluated_depsgraph_get())
    assert rig.mode == "POSE" and set(screw_entries()) == {other.session_uid}


def test_screw_parameters_include_the_delta_transforms(scene):
    """The Screw Motion panel's parameters (parent space) are those of matrix_basis, which Blender
    composes from the channels and the deltas."""
    ob = keyed(scene)
    ob.delta_location, ob.delta_rotation_euler = (0.4, -0.3, 1.0), (0.8, 0.1, -0.6)
    basis = {}
    for fr in (1, 21):
        scene.frame_set(fr)
        basis[fr] = np.array(ob.matrix_basis)
    p = addon_module("blender.poses").screw_between_keys(addon_module("features.screw_bake.bake").Target(ob, ob, ""), 5)
    q, s_axis, h, theta = pt.screw_parameters_from_dual_quaternion(
        pt.dual_quaternion_from_transform(basis[21] @ np.linalg.inv(basis[1])))
    assert abs(abs(p.axis @ s_axis) - 1.0) < 1e-6
    assert np.linalg.norm(np.cross(p.point - q, s_axis)) < 1e-5
    assert abs(p.angle - theta) < 1e-6 and abs(abs(p.displacement) - abs(h * theta)) < 1e-5
