"""Regressions from a review: each case once broke (wrong result or lost data)."""


import bpy
import numpy as np
import pytest
from conftest import addon_module, fcurves, new_fcurve, operator_reports, rotation_angle, select_only


def empty(scene, name="E"):
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    return ob


def world_q(scene, ob, f):
    scene.frame_set(f)
    return ob.matrix_world.to_quaternion()


def angle(a, b):
    return rotation_angle(a, b)


def test_frame_range_bake_keeps_the_motion_outside_the_range(scene):
    sb = addon_module("features.screw_bake.bake")
    ob = empty(scene)
    for f, x in ((0, 0), (10, 1), (20, 4), (30, 0)):
        ob.location.x = x
        ob.keyframe_insert("location", index=0, frame=f)
    def x_at(f):
        scene.frame_set(f)
        return ob.location.x
    before = [x_at(f) for f in (-5, 5, 22, 27)]
    plans, errors = sb.bake([sb.Target(ob, ob, "")], sb.BakeOptions(frame_start=10, frame_end=20))
    assert not errors
    after = [x_at(f) for f in (-5, 5, 22, 27)]
    assert np.allclose(after, before, rtol=0, atol=1e-5), (before, after)


def test_axis_angle_frame_range_bake_keeps_the_axis_of_kept_keys(scene):
    sb = addon_module("features.screw_bake.bake")
    ob = empty(scene)
    ob.rotation_mode = "AXIS_ANGLE"
    for f, a in ((0, -0.2), (10, -1.0), (20, -2.0)):
        ob.rotation_axis_angle = (a, 0.0, 0.0, 1.0)
        ob.keyframe_insert("rotation_axis_angle", frame=f)
    before = [world_q(scene, ob, f) for f in range(0, 11)]
    plans, errors = sb.bake([sb.Target(ob, ob, "")], sb.BakeOptions(frame_start=10, frame_end=20))
    assert not errors
    after = [world_q(scene, ob, f) for f in range(0, 11)]
    assert max(angle(a, b) for a, b in zip(before, after, strict=True)) < 1e-5


def test_world_space_adaptive_keys_are_adaptive(scene):
    sb = addon_module("features.screw_bake.bake")
    parent = empty(scene, "P")
    child = empty(scene, "C")
    child.parent = parent
    for f, x in ((1, 0), (21, 5)):
        child.location.x = x
        child.rotation_euler.z = x * 0.3
        child.keyframe_insert("location", frame=f)
        child.keyframe_insert("rotation_euler", frame=f)
    opts = dict(keys="ADAPTIVE", angle_tolerance=0.2, distance_tolerance=0.5)
    local = sb.plan(sb.Target(child, child, ""), sb.BakeOptions(space="LOCAL", **opts))
    world = sb.plan(sb.Target(child, child, ""), sb.BakeOptions(space="WORLD", **opts))
    assert len(world.frames) == len(local.frames) < 21


def test_convert_keeps_linear_extrapolation_and_refuses_modifiers(scene):
    ob = empty(scene)
    for f, z in ((1, 0.0), (11, 1.0)):
        ob.rotation_euler.z = z
        ob.keyframe_insert("rotation_euler", frame=f)
    for fc in fcurves(ob):
        fc.extrapolation = "LINEAR"
    scene.frame_start, scene.frame_end = 1, 40
    before = [world_q(scene, ob, f) for f in range(1, 41)]
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, out
    after = [world_q(scene, ob, f) for f in range(1, 41)]
    assert max(angle(a, b) for a, b in zip(before, after, strict=True)) < 1e-5

    noisy = empty(scene, "Noisy")
    for f, z in ((1, 0.0), (11, 1.0)):
        noisy.rotation_euler.z = z
        noisy.keyframe_insert("rotation_euler", frame=f)
    fcurves(noisy).find("rotation_euler", index=2).modifiers.new("NOISE")
    select_only(noisy)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION")
    assert result == {"ERROR"} and "Noisy: its rotation F-curves have modifiers" in out
    assert noisy.rotation_mode == "XYZ"


def test_convert_step_keys_with_a_fractional_first_key(scene):
    rc = addon_module("features.rotation_convert.convert")
    sb = addon_module("features.screw_bake.bake")
    ob = empty(scene)
    for f, z in ((1.5, 0.0), (11, 1.0), (21, 0.3)):
        ob.rotation_euler.z = z
        ob.keyframe_insert("rotation_euler", frame=f)
    p = rc.plan(sb.Target(ob, ob, ""), "QUATERNION", "step", 2)
    assert {2.0, 4.0, 20.0} <= set(p.frames) and {1.5, 11.0, 21.0} <= set(p.frames)


def test_convert_refuses_a_linked_action(scene, tmp_path):
    src = empty(scene, "Src")
    src.rotation_euler.z = 0.0
    src.keyframe_insert("rotation_euler", frame=1)
    src.rotation_euler.z = 1.0
    src.keyframe_insert("rotation_euler", frame=10)
    action = src.animation_data.action
    action.name = "LibAct"
    lib = tmp_path / "lib.blend"
    bpy.data.libraries.write(str(lib), {action})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(str(lib), link=True) as (_, dst):
        dst.actions = ["LibAct"]
    local = empty(bpy.context.scene, "Local")
    local.animation_data_create().action = bpy.data.actions["LibAct"]
    if hasattr(local.animation_data, "action_slot") and bpy.data.actions["LibAct"].slots:
        local.animation_data.action_slot = bpy.data.actions["LibAct"].slots[0]
    select_only(local)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION")
    assert result == {"ERROR"} and "Local: linked library data cannot be changed" in out
    assert local.rotation_mode == "XYZ"


def test_screw_blend_bake_under_an_animated_parent(scene):
    target = empty(scene, "T")
    target.location = (1, 2, 3)
    parent = empty(scene, "Mover")
    for f, x in ((1, 0.0), (11, 10.0)):
        parent.location.x = x
        parent.keyframe_insert("location", frame=f)
    follower = empty(scene, "F")
    follower.parent = parent
    sbl = follower.rotkit.screw_blend
    item = sbl.targets.add()
    item.target = target
    item.weight = 1.0
    sbl.enabled = True
    scene.frame_start, scene.frame_end = 1, 11
    select_only(follower)
    assert operator_reports(bpy.ops.object.rotkit_screw_blend_bake)[0] == {"FINISHED"}
    for f in (1, 6, 11):
        scene.frame_set(f)
        assert np.allclose(list(follower.matrix_world.translation), [1, 2, 3], atol=1e-5), f


def test_a_key_a_hair_off_the_frame_is_that_key(scene):
    convert = addon_module("blender.keys")
    import rotkit

    ob = empty(scene)
    ob.animation_data_create().action = bpy.data.actions.new("A")
    fc = new_fcurve(ob, "location", index=0)
    fc.keyframe_points.add(3)
    for kp, (f, v) in zip(fc.keyframe_points, ((0.0, 0.0), (10.00003, 5.0), (20.0, 1.0)), strict=True):
        kp.co = (f, v)
        kp.interpolation = "CONSTANT"
    fc.update()
    got = rotkit.fcurves_sample(frames=np.array([10.0, 9.99995]), **convert.fcurve_key_arrays([fc]))[0]
    assert list(got) == [fc.evaluate(10.0), fc.evaluate(9.99995)] == [5.0, 5.0]


def test_write_keys_keeps_handle_types_whatever_the_preferences(scene):
    convert = addon_module("blender.keys")
    prefs = bpy.context.preferences.edit
    keep = prefs.keyframe_new_handle_type
    try:
        prefs.keyframe_new_handle_type = "VECTOR"
        ob = empty(scene)
        for f, x in ((0, 0), (10, 3), (20, 1)):
            ob.location.x = x
            ob.keyframe_insert("location", index=0, frame=f)
        fc = fcurves(ob).find("location", index=0)
        types = [k.handle_left_type for k in fc.keyframe_points]
        value = fc.evaluate(5)
        convert.write_keys(fc, convert.read_keys(fc))
        assert [k.handle_left_type for k in fc.keyframe_points] == types
        assert abs(fc.evaluate(5) - value) < 1e-6
    finally:
        prefs.keyframe_new_handle_type = keep


def test_a_shared_action_is_not_rewritten_for_one_of_its_users(scene):
    """Converting or baking one object whose action also animates another would change
    the other's motion: refused, naming both, with nothing changed; both together work."""
    a, b = empty(scene, "A"), empty(scene, "B")
    for f, z in ((1, 0.0), (20, 1.5)):
        a.rotation_euler.z = z
        a.keyframe_insert("rotation_euler", frame=f)
    b.animation_data_create().action = a.animation_data.action
    if hasattr(b.animation_data, "action_slot"):
        b.animation_data.action_slot = a.animation_data.action_slot
    scene.frame_set(20)
    assert abs(b.matrix_world.to_euler().z - 1.5) < 1e-6  # B really moves with the shared curves
    rc, sb = addon_module("features.rotation_convert.convert"), addon_module("features.screw_bake.bake")
    curves_before = len(fcurves(a))
    fidelity, errors = rc.convert_targets([sb.Target(a, a, "")], "QUATERNION", "every")
    assert not fidelity and len(errors) == 1
    assert "A: its action" in errors[0] and "also animates B" in errors[0], errors
    plans, errors = sb.bake([sb.Target(a, a, "")], sb.BakeOptions())
    assert not plans and "also animates B" in errors[0], errors
    select_only(a)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION")
    assert result == {"ERROR"} and "also animates B" in out
    assert a.rotation_mode == b.rotation_mode == "XYZ"
    assert len(fcurves(a)) == curves_before
    scene.frame_set(20)
    assert abs(b.matrix_world.to_euler().z - 1.5) < 1e-6
    # Both users at once: converted together.
    fidelity, errors = rc.convert_targets([sb.Target(a, a, ""), sb.Target(b, b, "")], "QUATERNION", "every")
    assert not errors and a.rotation_mode == b.rotation_mode == "QUATERNION"
    scene.frame_set(20)
    assert abs(b.matrix_world.to_euler().z - 1.5) < 1e-5


@pytest.mark.parametrize("which", ["bake", "convert"])
def test_a_locked_fcurve_is_not_rewritten(scene, which):
    """The Graph Editor's F-curve lock: baking or converting refuses, names the curve, changes nothing."""
    ob = bpy.data.objects.new("Locked", None)
    scene.collection.objects.link(ob)
    for f, x in ((1, 0.0), (10, 1.0)):
        ob.location.x = x
        ob.rotation_euler.z = x
        ob.keyframe_insert("location", frame=f)
        ob.keyframe_insert("rotation_euler", frame=f)
    action = ob.animation_data.action
    path = "location" if which == "bake" else "rotation_euler"
    fc = next(c for c in fcurves(ob) if c.data_path == path and c.array_index == 0)
    fc.lock = True

    def counts():
        curves = addon_module("blender.sampling").action_fcurves(ob)
        return {(c.data_path, c.array_index): len(c.keyframe_points) for c in curves}

    before = counts()
    select_only(ob)
    op = bpy.ops.anim.rotkit_bake_screw if which == "bake" else bpy.ops.anim.rotkit_convert_rotation
    kwargs = {} if which == "bake" else {"mode": "QUATERNION", "keys": "EVERY"}
    result, out = operator_reports(op, **kwargs)
    assert result == {"ERROR"}, out
    assert f"{path}[0]" in out and "locked" in out and "Locked" in out
    assert counts() == before
    assert ob.rotation_mode == "XYZ" and ob.animation_data.action == action


def test_every_operator_that_changes_the_scene_is_undoable():
    """Undo itself needs a window (bpy.ops.ed.undo does not poll headless), so pin the flag: every
    operator of the add-on registers an undo step, except the exporter and Spin Report, which only write a file."""
    ops = {cls.bl_idname: set(getattr(cls, "bl_options", set())) for cls in bpy.types.Operator.__subclasses__()
           if "rotation_toolkit" in cls.__module__}
    assert len(ops) >= 12, sorted(ops)
    not_undoable = sorted(name for name, flags in ops.items() if "UNDO" not in flags)
    assert not_undoable == ["export_scene.rotkit_inertia", "object.rotkit_spin_report"]


@pytest.mark.parametrize("case", ["noise", "linear"])
def test_bake_screw_refuses_modifiers_and_linear_extrapolation(scene, case):
    """Baking samples through F-curve modifiers (which would then apply twice) and cannot keep a
    linear extrapolation's slope: both are refused, named, with nothing changed."""
    ob = bpy.data.objects.new("Extra", None)
    scene.collection.objects.link(ob)
    for f, x in ((1, 0.0), (10, 1.0), (20, -0.5)):
        ob.location = (x, 0, 0)
        ob.rotation_euler = (0, 0, x)
        ob.keyframe_insert("location", frame=f)
        ob.keyframe_insert("rotation_euler", frame=f)
    curves = addon_module("blender.sampling").action_fcurves(ob)
    fc = next(c for c in curves if c.data_path == "location" and c.array_index == 0)
    if case == "noise":
        fc.modifiers.new("NOISE")
    else:
        fc.extrapolation = "LINEAR"
    before = [(c.data_path, c.array_index, len(c.keyframe_points)) for c in curves]
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"}, out
    assert "Extra: location[0]" in out and ("NOISE" in out if case == "noise" else "extrapolates linearly" in out)
    assert [(c.data_path, c.array_index, len(c.keyframe_points)) for c in curves] == before
    # A Cycles modifier alone is fine.
    if case == "noise":
        fc.modifiers.remove(fc.modifiers[0])
        fc.modifiers.new("CYCLES")
        result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
        assert result == {"FINISHED"}, out
