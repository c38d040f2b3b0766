"""Rotation-mode conversion, checked against mathutils frame by frame."""

import json
import subprocess

import blender_session
import bpy
import numpy as np
import pytest
from conftest import ROOT, fcurves, operator_reports, rotation_angle, select_bone, select_only, share_action
from mathutils import Quaternion

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def euler_object(scene, order, name="E"):
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = order
    r = np.radians
    for f, a in [(1, (0, 0, 0)), (20, (r(60), r(80), r(-150))), (45, (r(200), r(-40), r(300))),
                 (60, (r(10), r(89), r(20)))]:
        ob.rotation_euler = a
        ob.keyframe_insert("rotation_euler", frame=f)
    return ob


def motion(scene, ob, frames, matrix="matrix_basis"):
    """Rotation at each frame, by Blender's own evaluation (as mathutils quaternions), of an
    object's or pose bone's `matrix` (matrix_basis, or an object's matrix_world)."""
    out = []
    for f in frames:
        scene.frame_set(f)
        out.append(getattr(ob, matrix).to_quaternion())
    return out


def channel_values(scene, ob, prop, frames):
    vals = []
    for f in frames:
        scene.frame_set(f)
        vals.append(np.array(getattr(ob, prop)))
    return np.array(vals)


def angle_between(a, b) -> float:
    """Rotation angle between two mathutils quaternions, in [0, pi] (q and -q alike), in float64."""
    return rotation_angle(a, b)


def converted_world_error(scene, ob, frames, mode):
    """Convert ob to `mode` (keys every frame): (the largest angle between its world rotation
    before and after, over frames, by Blender's evaluation; the operator's reports)."""
    before = motion(scene, ob, frames, "matrix_world")
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=mode, keys="EVERY")
    assert result == {"FINISHED"}, reports
    assert ob.rotation_mode == mode
    after = motion(scene, ob, frames, "matrix_world")
    return max(angle_between(a, b) for a, b in zip(before, after, strict=True)), reports


@pytest.mark.parametrize("order", ORDERS)
def test_euler_quaternion_euler_round_trip_every_frame(scene, order):
    ob = euler_object(scene, order)
    frames = range(1, 61)
    original = channel_values(scene, ob, "rotation_euler", frames)
    before = motion(scene, ob, frames)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, out
    assert ob.rotation_mode == "QUATERNION"
    assert fcurves(ob).find("rotation_euler") is None
    quats = channel_values(scene, ob, "rotation_quaternion", frames)
    assert np.all(np.sum(quats[1:] * quats[:-1], axis=1) > 0)  # hemisphere continuity
    # Fidelity: compared with mathutils, independently of our report.
    worst = max(angle_between(a, b) for a, b in zip(before, motion(scene, ob, frames), strict=True))
    reported = float(out.split("samples a frame; ")[1].split(" deg at whole frames")[0])
    assert worst < 1e-5 and abs(np.degrees(worst) - reported) < 1e-3
    result, _ = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode=order, keys="EVERY")
    back = channel_values(scene, ob, "rotation_euler", frames)
    # The same Euler angles as the original on every frame (float32 keys: ~1e-6 rad), no flips.
    assert np.abs(back - original).max() < 2e-5


def test_sparse_keys_report_their_fidelity_against_mathutils(scene):
    ob = euler_object(scene, "XYZ")
    frames = range(1, 61)
    before = motion(scene, ob, frames)
    select_only(ob)
    # Without fitted handles (the conversion as it was): the source keys only, automatic handles.
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="ZXY", keys="SOURCE",
                                   fit_handles=False)
    assert result == {"FINISHED"}
    assert [k.co.x for k in fcurves(ob).find("rotation_euler").keyframe_points] == [1, 20, 45, 60]
    worst = max(angle_between(a, b) for a, b in zip(before, motion(scene, ob, frames), strict=True))
    reported = float(out.split("largest difference from the original motion ")[1].split(" deg")[0])
    assert abs(np.degrees(worst) - reported) < 1e-2 * max(1.0, reported)
    # ... and names where, with the fix: the frame is the one Blender's own evaluation puts it at.
    at = list(frames)[int(np.argmax([angle_between(a, b) for a, b in zip(before, motion(scene, ob, frames),
                                                                          strict=True)]))]
    assert f"({ob.name}, frame {at})" in out and "use Keys: Every Frame with Fit Handles to keep the motion" in out, out


def test_pose_bones_and_axis_angle(scene):
    rig = blender_session.add_armature(scene, "Rig", [("Bone", (0, 0, 0), (0, 0, 1))], data_name="A")
    pb = rig.pose.bones["Bone"]
    pb.rotation_mode = "QUATERNION"
    for f, q in [(1, Quaternion()), (30, Quaternion((1, 1, 0), 2.5)), (50, Quaternion((0, 1, 1), -3.0))]:
        pb.rotation_quaternion = q
        pb.keyframe_insert("rotation_quaternion", frame=f)
    frames = range(1, 51)

    before = motion(scene, pb, frames)
    select_only(rig)
    bpy.ops.object.mode_set(mode="POSE")
    select_bone(pb)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="AXIS_ANGLE", keys="EVERY")
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}, out
    assert pb.rotation_mode == "AXIS_ANGLE"
    worst = max(angle_between(a, b) for a, b in zip(before, motion(scene, pb, frames), strict=True))
    assert worst < 1e-5


def test_batch_convert_rotation_writes_a_converted_copy(scene, tmp_path):
    ob = euler_object(scene, "YZX", name="Turner")
    src = tmp_path / "in" / "turner.blend"
    src.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(src), check_existing=False)
    before = motion(scene, ob, range(1, 61))
    r = subprocess.run([str(ROOT / "scripts" / "batch"), "convert-rotation", str(src), "--to", "QUATERNION",
                        "--keys", "every", "-o", str(tmp_path / "out")], capture_output=True, text=True,
                       env={**__import__("os").environ, "ROTKIT_BATCH_USER_DIR": str(tmp_path / "user")})
    assert r.returncode == 0, r.stdout + r.stderr
    record = json.loads((tmp_path / "out" / "turner.blend.convert-rotation.json").read_text())
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "out" / "turner.blend"))
    scene = bpy.context.scene
    ob = bpy.data.objects["Turner"]
    assert ob.rotation_mode == "QUATERNION"
    worst = max(angle_between(a, b) for a, b in zip(before, motion(scene, ob, range(1, 61)), strict=True))
    assert worst < 1e-5
    assert abs(np.radians(record["result"]["max_angle_error_whole_frames_deg"]) - worst) < 1e-5
    assert record["result"]["max_angle_error_rad"] <= np.radians(0.01)  # between frames, within --tolerance
    bpy.ops.wm.open_mainfile(filepath=str(src))
    assert bpy.data.objects["Turner"].rotation_mode == "YZX"  # the input is untouched


def test_convert_refuses_driven_rotation(scene):
    ob = euler_object(scene, "XYZ", name="DrivenRot")
    fcurves(ob).remove(fcurves(ob).find("rotation_euler", index=2))
    ob.driver_add("rotation_euler", 2).driver.expression = "0.5"
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION")
    assert result == {"ERROR"} and "DrivenRot: its rotation is driven" in out
    assert ob.rotation_mode == "XYZ"


@pytest.mark.parametrize("src_mode, dst_mode", [("QUATERNION", "XYZ"), ("XYZ", "QUATERNION"), ("XYZ", "ZYX"),
                                                ("ZXY", "AXIS_ANGLE"), ("AXIS_ANGLE", "YZX")])
def test_delta_rotations_are_carried_over(scene, src_mode, dst_mode):
    """Blender rotates an object by delta @ rotation and takes the delta from delta_rotation_quaternion
    in quaternion mode, from delta_rotation_euler (in the mode's order) in Euler modes, and none in
    axis-angle mode: the converted motion, delta included, is the original's, by Blender's evaluation."""
    ob = bpy.data.objects.new("Delta", None)
    scene.collection.objects.link(ob)
    ob.delta_rotation_euler = (0.3, -0.5, 1.2)
    ob.delta_rotation_quaternion = Quaternion((0.8, 0.1, -0.4, 0.3)).normalized()
    ob.rotation_mode = src_mode
    keys = [(1, Quaternion((1, 0, 0, 0))), (10, Quaternion((0.2, 0.3, 0.9, -0.1)).normalized()),
            (25, Quaternion((0.6, -0.7, 0.1, 0.4)).normalized())]
    for f, q in keys:
        if src_mode == "QUATERNION":
            ob.rotation_quaternion = q
            ob.keyframe_insert("rotation_quaternion", frame=f)
        elif src_mode == "AXIS_ANGLE":
            axis, angle = q.to_axis_angle()
            ob.rotation_axis_angle = (angle, *axis)
            ob.keyframe_insert("rotation_axis_angle", frame=f)
        else:
            ob.rotation_euler = q.to_euler(src_mode)
            ob.keyframe_insert("rotation_euler", frame=f)
    frames = range(1, 26)

    worst, reports = converted_world_error(scene, ob, frames, dst_mode)
    assert worst < 1e-5, worst
    # The fidelity the operator reports is of the whole rotation, delta included.
    reported = float(reports.split("samples a frame; ")[1].split(" deg at whole frames")[0])
    assert reported < 1e-3


def test_an_animated_delta_rotation_is_refused(scene):
    ob = euler_object(scene, "XYZ", name="AnimatedDelta")
    ob.delta_rotation_euler = (0.1, 0, 0)
    ob.keyframe_insert("delta_rotation_euler", frame=1)
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"ERROR"}, reports
    assert "AnimatedDelta" in reports and "delta rotation is animated" in reports
    assert ob.rotation_mode == "XYZ"


def test_an_unanimated_object_with_deltas_keeps_its_rotation(scene):
    ob = bpy.data.objects.new("StillDelta", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = "XYZ"
    ob.rotation_euler = (0.4, 0.2, -0.9)
    ob.delta_rotation_euler = (0.3, -0.5, 1.2)
    ob.delta_rotation_quaternion = Quaternion((0.8, 0.1, -0.4, 0.3)).normalized()
    scene.frame_set(1)
    before = ob.matrix_world.to_quaternion()
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION")
    assert result == {"FINISHED"}, reports
    scene.frame_set(1)
    assert ob.rotation_mode == "QUATERNION"
    assert angle_between(before, ob.matrix_world.to_quaternion()) < 1e-6


@pytest.mark.parametrize("active", [False, True])
def test_rotation_animated_by_nla_strips_is_refused(scene, active):
    """A mode change silences NLA strips' curves of the old mode: refused, named, nothing changed
    (also when the object has no active action and would otherwise be converted 'mode only')."""
    ob = euler_object(scene, "XYZ", name="Strips")
    ad = ob.animation_data
    track = ad.nla_tracks.new()
    track.name = "Base"
    track.strips.new("Walk", 1, ad.action)
    ad.action = None
    if active:  # an active action on top, keying only location
        ob.location.x = 1.0
        ob.keyframe_insert("location", index=0, frame=1)
    frames = range(1, 61)
    before = motion(scene, ob, frames)
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"ERROR"}, reports
    assert "Strips: its rotation is also animated by NLA strips (Base/Walk)" in reports
    assert ob.rotation_mode == "XYZ"
    assert max(angle_between(a, b) for a, b in zip(before, motion(scene, ob, frames), strict=True)) < 1e-6


def test_rotation_locks_do_not_stop_a_conversion_and_are_named(scene):
    # Locks only hold the interactive transform tools; the animation converts as usual. A lock is per
    # channel, so where it applies (an animated or unanimated target) the operator warns.
    ob = euler_object(scene, "XYZ", name="Locked")
    ob.lock_rotation[2] = True
    idle = bpy.data.objects.new("IdleLocked", None)  # no animation: a mode change only
    scene.collection.objects.link(idle)
    idle.lock_rotation[0] = True
    w_only = bpy.data.objects.new("WOnly", None)  # lock_rotation_w holds nothing in Euler or here
    scene.collection.objects.link(w_only)
    w_only.lock_rotation_w = True
    w_only.lock_rotations_4d = False  # W then holds nothing in any mode (the tools lock as Eulers)
    frames = range(1, 61)
    before = motion(scene, ob, frames)
    for o in bpy.context.view_layer.objects:
        o.select_set(o in (ob, idle, w_only))
    bpy.context.view_layer.objects.active = ob
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, out
    assert {ob.rotation_mode, idle.rotation_mode, w_only.rotation_mode} == {"QUATERNION"}
    assert max(angle_between(a, b) for a, b in zip(before, motion(scene, ob, frames), strict=True)) < 1e-5
    assert "Locked: its rotation lock buttons (" in out and "lock the Quaternion channels from now on" in out, out
    assert "IdleLocked: its rotation lock buttons" in out and "WOnly" not in out, out


def test_convert_needs_object_or_pose_mode(scene):
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.object
    cube.keyframe_insert("rotation_euler", frame=1)
    select_only(cube)
    bpy.ops.object.mode_set(mode="EDIT")
    try:
        assert not bpy.ops.anim.rotkit_convert_rotation.poll()
        with pytest.raises(RuntimeError, match="Switch to Object Mode, or Pose Mode"):
            bpy.ops.anim.rotkit_convert_rotation(mode="QUATERNION")
    finally:
        bpy.ops.object.mode_set(mode="OBJECT")
    assert cube.rotation_mode == "XYZ"


@pytest.mark.parametrize("dst_mode", ["XYZ", "AXIS_ANGLE"])
def test_a_zero_delta_quaternion_is_blenders_half_turn(scene, dst_mode):
    # Blender normalizes a zero delta_rotation_quaternion to (0, 1, 0, 0): a half turn about X.
    ob = bpy.data.objects.new("ZeroDelta", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = "QUATERNION"
    ob.delta_rotation_quaternion = (0.0, 0.0, 0.0, 0.0)
    for f, q in [(1, Quaternion((1, 0, 0, 0))), (12, Quaternion((0.5, 0.5, -0.5, 0.5)))]:
        ob.rotation_quaternion = q
        ob.keyframe_insert("rotation_quaternion", frame=f)
    assert converted_world_error(scene, ob, range(1, 13), dst_mode)[0] < 1e-5


@pytest.mark.parametrize("b_mode, b_delta", [("ZYX", None), ("XYZ", (0.5, 0.0, 1.0)), ("XYZ", None)])
def test_objects_sharing_an_action_convert_once_or_are_refused(scene, b_mode, b_delta):
    # One set of curves for two objects: converted once when both read it alike, refused when not.
    # (Before, each object's conversion rewrote the same curves and the last one won: 179 deg off.)
    a = euler_object(scene, "XYZ", "A")
    b = share_action(scene, "B", b_mode, a.animation_data.action)
    if b_delta:
        b.delta_rotation_euler = b_delta
    frames = range(0, 62)
    before = {o.name: motion(scene, o, frames, "matrix_world") for o in (a, b)}
    select_only(a, b)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    if b_mode == "XYZ" and b_delta is None:
        assert result == {"FINISHED"}, reports
        assert a.rotation_mode == b.rotation_mode == "QUATERNION"
        for o in (a, b):
            after = motion(scene, o, frames, "matrix_world")
            assert max(angle_between(x, y) for x, y in zip(before[o.name], after, strict=True)) < 1e-5
    else:
        assert result == {"ERROR"}, reports
        want = "rotation mode ZYX, not XYZ" if b_mode == "ZYX" else "another delta rotation"
        assert "B: it shares its action" in reports and want in reports, reports
        assert a.rotation_mode == "XYZ" and b.rotation_mode == b_mode  # nothing changed
        assert fcurves(a).find("rotation_euler", index=0) is not None


def test_an_action_another_object_plays_in_the_nla_is_refused(scene):
    a = euler_object(scene, "XYZ", "A")
    b = bpy.data.objects.new("B", None)
    scene.collection.objects.link(b)
    b.animation_data_create()
    track = b.animation_data.nla_tracks.new()
    track.strips.new("S", 1, a.animation_data.action)
    select_only(a)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"ERROR"}, reports
    assert "is also played by the NLA strip(s) of B" in reports, reports
    assert a.rotation_mode == "XYZ"


def test_curves_of_a_mode_not_in_use(scene):
    # An object in XYZ whose quaternion curves are left over from an earlier mode: a conversion to
    # QUATERNION would let them play instead of its rotation (114 deg off), so it is refused; a
    # conversion of animated Euler curves to quaternions replaces them; axis-angle ones are kept.
    ob = bpy.data.objects.new("Stale", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = "QUATERNION"
    for f, q in [(1, (1, 0, 0, 0)), (20, (0.5, 0.5, 0.5, 0.5))]:
        ob.rotation_quaternion = q
        ob.keyframe_insert("rotation_quaternion", frame=f)
    ob.rotation_mode = "XYZ"
    ob.rotation_euler = (0.3, 0.2, 0.1)
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"ERROR"}, reports
    assert "rotation_quaternion[0]" in reports and "ignores" in reports, reports
    assert ob.rotation_mode == "XYZ"
    # Animated Euler plus stale quaternion and axis-angle curves.
    for f, e in [(1, (0, 0, 0)), (30, (1.0, -0.5, 2.0))]:
        ob.rotation_euler = e
        ob.keyframe_insert("rotation_euler", frame=f)
    ob.rotation_mode = "AXIS_ANGLE"
    ob.keyframe_insert("rotation_axis_angle", frame=1)
    ob.rotation_mode = "XYZ"
    frames = range(0, 35)
    before = motion(scene, ob, frames)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, reports
    after = motion(scene, ob, frames)
    assert max(angle_between(x, y) for x, y in zip(before, after, strict=True)) < 1e-5
    curves = fcurves(ob)
    assert curves.find("rotation_axis_angle", index=0) is not None  # a third mode's curves: kept
    assert curves.find("rotation_euler", index=0) is None


def test_an_unanimated_rotation_under_an_animated_mirror_keeps_its_matrix(scene):
    # The rotation was set through matrix_basis, which splits a mirror into another scale and a
    # half turn; the scale curves then put the old scale back: the object turned 180 deg.
    ob = bpy.data.objects.new("Mirror", None)
    scene.collection.objects.link(ob)
    ob.rotation_euler = (0.5, 0.2, 0.1)
    for f, s in [(1, (-1, 1, 1)), (40, (-2, 1, 1))]:
        ob.scale = s
        ob.keyframe_insert("scale", frame=f)
    frames = range(0, 42)
    before = [np.array(m) for m in (scene.frame_set(f) or ob.matrix_basis.copy() for f in frames)]
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, reports
    after = [np.array(m) for m in (scene.frame_set(f) or ob.matrix_basis.copy() for f in frames)]
    assert ob.rotation_mode == "QUATERNION"
    assert max(np.abs(x - y).max() for x, y in zip(before, after, strict=True)) < 1e-6


def test_a_quaternion_through_zero_is_named_with_its_frame(scene):
    ob = bpy.data.objects.new("Flip", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = "QUATERNION"
    for f, q in [(1, (0.8, 0, 0.6, 0)), (3, (-0.8, 0, -0.6, 0))]:
        ob.rotation_quaternion = q
        ob.keyframe_insert("rotation_quaternion", frame=f)
    for fc in fcurves(ob):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="XYZ", keys="EVERY")
    assert result == {"ERROR"}, reports
    assert "quaternion is zero at frame 2" in reports, reports


def test_large_angles_are_converted_as_blender_plays_them(scene):
    # A wheel turning to 5000 rad: Blender holds the angle as a float32 property, 2.4e-4 rad from the
    # curve's double value; the conversion (and its fidelity report) now start from what it plays.
    ob = bpy.data.objects.new("Wheel", None)
    scene.collection.objects.link(ob)
    for f, x in [(1, 0.0), (250, 5000.0)]:
        ob.rotation_euler = (x, 0.3, 0)
        ob.keyframe_insert("rotation_euler", frame=f)
    for fc in fcurves(ob):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    err, reports = converted_world_error(scene, ob, range(1, 251), "QUATERNION")
    assert err < 2e-6, (err, reports)  # 2.4e-4 rad before


def test_stepped_keys_stay_stepped_between_frames(scene):
    # CONSTANT keys became LINEAR keys on every frame: whole frames held, half frames blended (77 deg).
    ob = bpy.data.objects.new("Step", None)
    scene.collection.objects.link(ob)
    for f, e in [(1, (0, 0, 0)), (10, (2.0, -1.0, 0.5)), (20, (-1.0, 0.3, 2.5))]:
        ob.rotation_euler = e
        ob.keyframe_insert("rotation_euler", frame=f)
    for fc in fcurves(ob):
        for k in fc.keyframe_points:
            k.interpolation = "CONSTANT"

    def at_subframes():
        out = []
        for f in range(1, 21):
            for sub in (0.0, 0.25, 0.5, 0.75):
                scene.frame_set(f, subframe=sub)
                out.append(ob.matrix_basis.to_quaternion())
        return out

    before = at_subframes()
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"FINISHED"}, reports
    assert max(rotation_angle(a, b) for a, b in zip(before, at_subframes(), strict=True)) < 1e-6
    keys = fcurves(ob).find("rotation_quaternion", index=0).keyframe_points
    assert {k.interpolation for k in keys} == {"CONSTANT"}


def test_what_reads_the_rotation_order_is_named(scene):
    # Converting keeps matrix_basis, but a Limit Rotation in the owner's order ("Default") and a driver
    # reading a rotation channel in Auto Euler now read another order: warned (they were silent).
    ob = euler_object(scene, "XYZ", "Src")
    c = ob.constraints.new("LIMIT_ROTATION")
    c.name, c.euler_order, c.use_limit_x = "Limit", "AUTO", True
    follower = bpy.data.objects.new("Follower", None)
    scene.collection.objects.link(follower)
    fc = follower.driver_add("location", 0)
    var = fc.driver.variables.new()
    var.type = "TRANSFORMS"
    var.targets[0].id = ob
    var.targets[0].transform_type = "ROT_Z"
    var.targets[0].rotation_mode = "AUTO"
    fc.driver.expression = var.name
    select_only(ob)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="ZYX", keys="EVERY")
    assert result == {"FINISHED"}, reports
    assert "constraint 'Limit'" in reports and "driver Follower:location" in reports, reports
    assert "read(s) its rotation in its own rotation order" in reports, reports


def test_objects_sharing_an_action_without_rotation_keys_keep_their_own_rotations(scene):
    # The shared action animates location only: each object's static rotation is its own.
    a = bpy.data.objects.new("A", None)
    scene.collection.objects.link(a)
    a.keyframe_insert("location", frame=1)
    b = share_action(scene, "B", "XYZ", a.animation_data.action)
    a.rotation_euler, b.rotation_euler = (0.3, 0.2, 0.1), (-1.0, 0.5, 2.0)
    c = bpy.data.objects.new("C", None)  # and a zero quaternion, which Blender shows as a half turn about X
    scene.collection.objects.link(c)
    c.rotation_mode, c.rotation_quaternion = "QUATERNION", (0, 0, 0, 0)
    before = {o.name: o.matrix_basis.to_quaternion() for o in (a, b, c)}
    select_only(a, b, c)
    result, reports = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="ZYX", keys="EVERY")
    assert result == {"FINISHED"}, reports
    bpy.context.view_layer.update()
    for o in (a, b, c):
        assert o.rotation_mode == "ZYX"
        assert rotation_angle(before[o.name], o.matrix_basis.to_quaternion()) < 1e-6, o.name


def test_all_actions_converts_the_active_one_and_those_of_nla_strips(scene):
    # An object with a walk (active) and a run (in an NLA strip), both in XYZ Euler.
    ob = euler_object(scene, "XYZ", "Hero")
    walk = ob.animation_data.action
    walk.name = "walk"
    frames = range(1, 61)
    motions = {"walk": motion(scene, ob, frames)}
    ob.animation_data.action = None
    r = np.radians
    for f, a in [(1, (r(10), 0, 0)), (30, (r(-70), r(120), r(40))), (60, (r(300), r(-80), r(5)))]:
        ob.rotation_euler = a
        ob.keyframe_insert("rotation_euler", frame=f)
    run = ob.animation_data.action
    run.name = "run"
    motions["run"] = motion(scene, ob, frames)
    ob.animation_data.action = None
    track = ob.animation_data.nla_tracks.new()
    track.strips.new("run", 1, run)
    track.mute = True  # (muted or not: every action the object plays is converted)
    ob.animation_data.action = walk
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY",
                                   all_actions=True)
    assert result == {"FINISHED"}, out
    assert ob.rotation_mode == "QUATERNION" and ob.animation_data.action == walk and track.mute
    for name, before in motions.items():
        ob.animation_data.action = bpy.data.actions[name]
        paths = {fc.data_path for fc in fcurves(ob)}
        assert paths == {"rotation_quaternion"}, (name, paths)
        worst = max(angle_between(a, b) for a, b in zip(before, motion(scene, ob, frames), strict=True))
        assert worst < 1e-5, (name, worst)
    # Without the option the strip's action is refused as before (its curves would go silent).
    other = euler_object(scene, "ZXY", "Other")
    track = other.animation_data.nla_tracks.new()
    track.strips.new("run2", 1, run.copy())
    select_only(other)
    result, out = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="QUATERNION", keys="EVERY")
    assert result == {"ERROR"} and "convert all its actions (All Actions" in out, out
