"""Convert Rotation Mode between frames (issue 20): fitted handles, keys where the tolerance needs them,
turns kept. Truth: Blender's own evaluation at sub-frames (scene.frame_set(frame, subframe=...), the
matrix) of the motion before the conversion, SciPy for the analytic spins."""

import math

import bpy
import numpy as np
import pytest
from conftest import fcurves, operator_reports, rotation_angle, select_bone, select_only
from test_mocap import import_bvh
from test_rigify import FK, keyed_rig

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
TOL = 0.01  # degrees: the operator's default tolerance


def sub_times(first, last, per_frame=16):
    return np.arange(first, last + 1e-9, 1.0 / per_frame)


def set_time(scene, t):
    scene.frame_set(int(math.floor(t)), subframe=float(t - math.floor(t)))


def rotations(scene, owners, times):
    """{name: [matrix_basis rotation at each time]} by Blender's evaluation."""
    out = {o.name: [] for o in owners}
    for t in times:
        set_time(scene, t)
        for o in owners:
            out[o.name].append(o.matrix_basis.to_quaternion())
    return out


def worst_deg(before, after) -> float:
    return max(np.degrees(rotation_angle(a, b)) for name in before
               for a, b in zip(before[name], after[name], strict=True))


def spinner(scene, order="XYZ", name="Spin", keys=None):
    """A fast spin: 1020 degrees about Z in 10 frames, with X and Y moving too."""
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = order
    for f, a in keys or [(1, (0, 0, 0)), (11, (0.3, 0.2, math.radians(1020))), (21, (2.0, -1.0, math.radians(1500)))]:
        ob.rotation_euler = a
        ob.keyframe_insert("rotation_euler", frame=f)
    return ob


def reported(out: str) -> tuple[float, float]:
    """(sub-frame, whole-frame) largest differences the operator reports, degrees."""
    sub = float(out.split("largest difference from the original motion ")[1].split(" deg")[0])
    whole = float(out.split("samples a frame; ")[1].split(" deg at whole frames")[0])
    return sub, whole


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE", "ZXY", "ZYX"])
def test_a_fast_spin_converts_within_tolerance_between_frames(scene, mode):
    ob = spinner(scene)
    times = sub_times(1, 21)
    before = rotations(scene, [ob], times)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="EVERY")
    assert result == {"FINISHED"}, out
    got = worst_deg(before, rotations(scene, [ob], times))  # 16 samples a frame: finer than the report's 8
    sub, whole = reported(out)
    assert got < 1.25 * TOL and sub <= TOL and whole < 1e-3, (got, out)
    # Keys on every frame, and between frames where a frame's curve would stray: all Bezier.
    kp = fcurves(ob)[0].keyframe_points
    frames = {k.co.x for k in kp}
    assert set(range(1, 22)) <= frames and all(k.interpolation == "BEZIER" for k in kp)


@pytest.mark.parametrize("mode", ["XZY", "YZX"])
def test_where_the_new_order_nears_gimbal_lock_the_report_says_so(scene, mode):
    """The same spin passes near these orders' gimbal lock (their middle angle near 90 degrees), where Euler
    curves turn nearly as fast as a jump: keys there go down to 1/256 frame apart, and where that cannot
    follow either, the report names the largest difference (not less than Blender's evaluation shows) and warns."""
    ob = spinner(scene)
    times = sub_times(1, 21)
    before = rotations(scene, [ob], times)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="EVERY")
    assert result == {"FINISHED"}, out
    sub, whole = reported(out)
    got = worst_deg(before, rotations(scene, [ob], times))
    assert whole < 1e-3 and sub >= got - 1e-3, (got, out)
    assert (sub > TOL) == out.startswith("Warning"), out


@pytest.mark.parametrize("keys", ["SOURCE", "ADAPTIVE"])
def test_source_and_adaptive_keys_are_few_and_within_tolerance(scene, keys):
    ob = spinner(scene, keys=[(1, (0, 0, 0)), (20, (1.0, 1.4, -2.6)), (45, (3.5, -0.7, 5.2)), (60, (0.2, 1.5, 0.3))])
    times = sub_times(1, 60, 8)
    before = rotations(scene, [ob], times)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys=keys,
                                   tolerance=0.05)
    assert result == {"FINISHED"}, out
    assert worst_deg(before, rotations(scene, [ob], times)) <= 0.05 + 1e-4
    frames = [k.co.x for k in fcurves(ob)[0].keyframe_points]
    assert len(frames) < 40, frames  # fewer than a key a frame
    if keys == "SOURCE":
        assert {1, 20, 45, 60} <= set(frames)


@pytest.mark.parametrize("order", ORDERS)
def test_a_1020_degree_spin_keeps_its_turns_in_every_order(scene, order):
    """Euler -> quaternion -> Euler: the turns survive (a 1020 degree spin in 4 frames, 255 degrees a frame,
    more than any frame-by-frame sampling can follow); the angles at every frame come back as they were."""
    ob = bpy.data.objects.new("Turns", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = order
    for f, turn in ((1, 0.0), (5, math.radians(1020))):
        e = [0.1, -0.05, 0.07]
        e["XYZ".index(order[2])] = turn  # the last axis of the order
        ob.rotation_euler = e
        ob.keyframe_insert("rotation_euler", frame=f)
    frames = range(1, 6)
    original = []
    for f in frames:
        scene.frame_set(f)
        original.append(np.array(ob.rotation_euler))
    times = sub_times(1, 5)
    before = rotations(scene, [ob], times)
    select_only(ob)
    for mode in ("QUATERNION", order):
        result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="EVERY")
        assert result == {"FINISHED"}, out
        assert worst_deg(before, rotations(scene, [ob], times)) < 1.25 * TOL, (mode, out)
    back = []
    for f in frames:
        scene.frame_set(f)
        back.append(np.array(ob.rotation_euler))
    assert np.allclose(back, original, atol=1e-4), (order, np.degrees(np.array(back) - original))


def _signed_turn(scene, ob, first, last, axis=(0.0, 0.0, 1.0)) -> float:
    total, prev = 0.0, None
    for t in sub_times(first, last, 16):
        set_time(scene, t)
        q = ob.matrix_basis.to_quaternion()
        if prev is not None:
            d = prev.conjugated() @ q
            if d.w < 0:
                d.negate()
            total += 2 * math.atan2(np.dot([d.x, d.y, d.z], axis), d.w)
        prev = q
    return total


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE"])
def test_from_euler_the_sense_of_rotation_between_keys_is_kept(scene, mode):
    """400 degrees about Z between two Euler keys: quaternion keys at those keys alone would turn back
    (-40 degrees); the conversion keeps the source's way round."""
    ob = spinner(scene, keys=[(1, (0, 0, 0)), (9, (0, 0, math.radians(400)))])
    turn = _signed_turn(scene, ob, 1, 9)
    assert turn == pytest.approx(math.radians(400), abs=1e-3)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="SOURCE")
    assert result == {"FINISHED"}, out
    assert _signed_turn(scene, ob, 1, 9) == pytest.approx(turn, abs=1e-3)


def test_a_gimbal_pass_converts_within_tolerance(scene):
    # XYZ through Y = 90 degrees while X and Z turn: in ZYX the middle angle comes near 90 degrees too.
    ob = spinner(scene, keys=[(1, (0.3, -1.2, 0.2)), (6, (1.6, math.pi / 2, -1.2)), (12, (2.4, 1.0, 0.5))])
    times = sub_times(1, 12)
    before = rotations(scene, [ob], times)
    select_only(ob)
    for mode in ("ZYX", "QUATERNION", "XYZ"):
        result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="ADAPTIVE")
        assert result == {"FINISHED"}, out
        assert worst_deg(before, rotations(scene, [ob], times)) < 1.25 * TOL, (mode, out)


def test_stepped_keys_stay_stepped_with_adaptive_keys(scene):
    ob = spinner(scene, keys=[(1, (0, 0, 0)), (5, (0.5, 0.2, 2.0)), (9, (1.0, -0.4, 4.0))])
    for fc in fcurves(ob):
        for k in fc.keyframe_points:
            k.interpolation = "CONSTANT"
    times = sub_times(1, 9)
    before = rotations(scene, [ob], times)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="ADAPTIVE")
    assert result == {"FINISHED"}, out
    kp = fcurves(ob)[0].keyframe_points
    assert [k.co.x for k in kp] == [1, 5, 9] and all(k.interpolation == "CONSTANT" for k in kp)
    assert worst_deg(before, rotations(scene, [ob], times)) < 1e-4


@pytest.mark.parametrize("name, mode", [("bvhtools_xyz_3089.bvh", "QUATERNION"), ("bvhtoolbox_zxy_455.bvh", "XYZ")])
def test_bvh_mocap_converts_within_tolerance_between_frames(name, mode):
    """Mocap keyed on every frame: linear keys of the new mode differed by up to ~0.005-0.008 degrees between
    frames; fitted handles follow it to well below 0.001."""
    rig, scene = import_bvh(name)
    first = scene.frame_start
    last = first + 24
    scene.frame_end = last
    bones = list(rig.pose.bones)
    times = sub_times(first, last, 8)
    before = rotations(scene, bones, times)
    bpy.context.view_layer.objects.active = rig
    rig.select_set(True)
    bpy.ops.object.mode_set(mode="POSE")
    for pb in bones:
        select_bone(pb)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="EVERY")
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}, out
    assert {pb.rotation_mode for pb in bones} == {mode}
    assert worst_deg(before, rotations(scene, bones, times)) < 1e-3, out


def test_a_rigify_human_converts_within_tolerance_between_frames(rigify_human):
    rig, _keyed, _torso = keyed_rig(rigify_human)
    scene = bpy.context.scene
    names = [*FK, "torso"]
    owners = [rig.pose.bones[n] for n in names]
    times = sub_times(1, 21, 8)
    before = rotations(scene, owners, times)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="POSE")
    for pb in rig.pose.bones:
        select_bone(pb, pb.name in names)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="XYZ", keys="EVERY")
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}, out
    assert all(rig.pose.bones[n].rotation_mode == "XYZ" for n in names)
    assert worst_deg(before, rotations(scene, owners, times)) < 1.25 * TOL, out


BLENDERS_OWN = "rotation_mode_convert" in dir(bpy.ops.anim)  # Blender 5.3+ (hasattr is always true on bpy.ops)


@pytest.mark.skipif(not BLENDERS_OWN, reason=f"Blender {bpy.app.version_string} has no anim.rotation_mode_convert "
                    "(Blender 5.3 adds it): no comparison with Blender's own conversion here")
@pytest.mark.parametrize("bake", [False, True])
def test_blenders_own_rotation_mode_convert_side_by_side(scene, bake):
    """Blender 5.3's own Convert Rotation Mode (anim.rotation_mode_convert) and ours on the same fast spin,
    both measured by Blender's evaluation at 16 sub-frames a frame against the motion before: theirs keys
    where the source had keys (bake=False: between them the motion is another, and the round trip through
    quaternions loses the turns: 1020 degrees come back as -60) or every frame (bake=True: the turns stay,
    between frames the motion strays by degrees); ours stays within the tolerance between frames, and
    keeps the turns."""
    times = sub_times(1, 21)
    theirs_ob, ours_ob = spinner(scene, name="Theirs"), spinner(scene, name="Ours")
    before = rotations(scene, [theirs_ob, ours_ob], times)
    select_only(theirs_ob)
    assert bpy.ops.anim.rotation_mode_convert(mode="QUATERNION", bake=bake) == {"FINISHED"}
    assert theirs_ob.rotation_mode == "QUATERNION"
    select_only(ours_ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, out
    after = rotations(scene, [theirs_ob, ours_ob], times)
    theirs = worst_deg({"Theirs": before["Theirs"]}, {"Theirs": after["Theirs"]})
    ours = worst_deg({"Ours": before["Ours"]}, {"Ours": after["Ours"]})
    assert ours < 1.25 * TOL, out
    assert theirs > 1.0, theirs  # degrees (measured: 288 without bake, 8.0 with)
    # And back to Euler: the turns of the spin (1020 degrees at frame 11, 1500 at 21).
    select_only(theirs_ob)
    assert bpy.ops.anim.rotation_mode_convert(mode="XYZ", bake=bake) == {"FINISHED"}
    select_only(ours_ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="XYZ", keys="EVERY")
    assert result == {"FINISHED"}, out
    for frame, z in ((11, 1020.0), (21, 1500.0)):
        scene.frame_set(frame)
        assert abs(math.degrees(ours_ob.rotation_euler.z) - z) < 1e-3
        kept = abs(math.degrees(theirs_ob.rotation_euler.z) - z) < 1e-3
        assert kept == bake, (frame, math.degrees(theirs_ob.rotation_euler.z))  # without bake: -60, -120
