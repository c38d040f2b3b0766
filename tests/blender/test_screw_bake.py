"""Bake Screw Interpolation, checked frame by frame against pytransform3d's ScLERP.

Truth: the key poses (read with mathutils from the keyed values) interpolated
by pytransform3d.dual_quaternion_sclerp, which shares no code with rotkit.
Blender evaluates the baked result (scene.frame_set, matrix_world/matrix_basis).
"""

import math

import blender_session
import bpy
import numpy as np
import pytest
import pytransform3d.transformations as pt
from conftest import (
    addon_module,
    fcurves,
    new_fcurve,
    operator_reports,
    rotation_angle,
    select_bone,
    select_only,
    share_action,
)
from mathutils import Euler, Matrix, Quaternion

TOL = 1e-6  # the bound; keys are float32 in Blender (worst seen ~3.5e-7)


def truth_sclerp(M0: Matrix, M1: Matrix, u: float) -> np.ndarray:
    """Rigid part of M0 -> M1 at u by pytransform3d (its own conventions: 4x4 A2B, dq (pw, px, ...))."""
    def rigid(M):
        t, q, _ = M.decompose()
        return np.array(Matrix.LocRotScale(t, q, None))
    start = pt.dual_quaternion_from_transform(rigid(M0))
    end = pt.dual_quaternion_from_transform(rigid(M1))
    if np.dot(start[:4], end[:4]) < 0:  # short path: pytransform3d leaves the hemisphere to the caller
        end = -end
    return pt.transform_from_dual_quaternion(pt.dual_quaternion_sclerp(start, end, u))


def rigid_of(M: Matrix) -> np.ndarray:
    t, q, _ = M.decompose()
    return np.array(Matrix.LocRotScale(t, q, None))


def key_object(scene, name, mode, poses, parent=None):
    """poses: [(frame, location, rotation as mathutils Quaternion)]"""
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.parent = parent
    ob.rotation_mode = mode
    for frame, loc, q in poses:
        ob.location = loc
        if mode == "QUATERNION":
            ob.rotation_quaternion = q
        elif mode == "AXIS_ANGLE":
            axis, angle = q.to_axis_angle()
            ob.rotation_axis_angle = (angle, *axis)
        else:
            ob.rotation_euler = q.to_euler(mode)
        for prop in ("location", {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(
                mode, "rotation_euler")):
            ob.keyframe_insert(prop, frame=frame)
    return ob


def world_at(scene, ob, frame) -> Matrix:
    scene.frame_set(frame)
    return ob.matrix_world.copy()


POSES = [
    (1, (0.0, 0.0, 0.0), Quaternion((0, 0, 1), 0.0)),
    (21, (3.0, 1.0, -2.0), Quaternion((1, 2, 0.5), 2.4)),
    (41, (-1.0, 4.0, 1.0), Quaternion((0.3, -1, 0.2), -1.1)),
]


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"])
def test_every_frame_follows_the_screw_for_every_rotation_mode(scene, mode):
    ob = key_object(scene, "Mover", mode, POSES)
    keys = {f: world_at(scene, ob, f) for f, _, _ in POSES}
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, keys="EVERY")
    assert result == {"FINISHED"}, out
    assert ob.rotation_mode == mode
    worst = 0.0
    for (f0, _, _), (f1, _, _) in zip(POSES[:-1], POSES[1:], strict=True):
        for f in range(f0, f1 + 1):
            want = truth_sclerp(keys[f0], keys[f1], (f - f0) / (f1 - f0))
            got = rigid_of(world_at(scene, ob, f))
            worst = max(worst, np.abs(got - want).max())
    print(f"{mode}: worst |world - ScLERP| = {worst:.2e}")
    assert worst < TOL, worst
    # Euler and hemisphere continuity: no jump between neighbouring frames' channel values.
    prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(mode, "rotation_euler")
    vals = []
    for f in range(1, 42):
        scene.frame_set(f)
        vals.append(np.array(getattr(ob, prop)))
        if mode not in ("QUATERNION", "AXIS_ANGLE") and len(vals) > 1:
            # mathutils' own continuity rule picks the same Euler solution.
            ref = ob.matrix_basis.to_euler(mode, Euler(vals[-2], mode))
            assert np.abs(np.array(ref) - vals[-1]).max() < 1e-4
    assert np.abs(np.diff(np.array(vals), axis=0)).max() < 1.0  # no 180/360-degree jumps


def test_constant_screw_speed_along_the_source_turn(scene):
    # (Antipodal neighbour keys, whose curves turn the long way, are followed the long way: see
    # test_a_half_turn_or_more_between_keys_is_followed.)
    q0 = Quaternion((0, 0, 1), 0.2)
    q1 = Quaternion((0, 0, 1), 1.4)
    ob = key_object(scene, "Anti", "QUATERNION", [(1, (0, 0, 0), q0), (31, (2, 0, 1), q1)])
    select_only(ob)
    assert operator_reports(bpy.ops.anim.rotkit_bake_screw)[0] == {"FINISHED"}
    steps = []
    prev = None
    for f in range(1, 32):
        cur = world_at(scene, ob, f)
        if prev is not None:
            rel = prev.inverted() @ cur
            steps.append((rel.to_quaternion().angle, rel.translation.length))
        prev = cur
    steps = np.array(steps)
    # Short path: 1.2 rad in 30 frames, the same amount every frame (constant screw speed).
    assert np.allclose(steps[:, 0], 1.2 / 30, rtol=0, atol=1e-5)
    assert np.allclose(steps[:, 1], steps[0, 1], rtol=0, atol=1e-5)


def test_parented_object_world_motion_is_the_world_screw(scene):
    parent = bpy.data.objects.new("Parent", None)
    scene.collection.objects.link(parent)
    parent.location = (5, -2, 1)
    parent.rotation_euler = (0.4, 0.1, -0.7)
    child = key_object(scene, "Child", "XYZ", POSES[:2], parent=parent)
    keys = {f: world_at(scene, child, f) for f in (1, 21)}
    select_only(child)
    assert operator_reports(bpy.ops.anim.rotkit_bake_screw)[0] == {"FINISHED"}
    for f in range(1, 22):
        want = truth_sclerp(keys[1], keys[21], (f - 1) / 20)
        assert np.abs(rigid_of(world_at(scene, child, f)) - want).max() < TOL


def test_world_space_under_an_animated_parent(scene):
    parent = bpy.data.objects.new("Spin", None)
    scene.collection.objects.link(parent)
    for f, angle in ((1, 0.0), (21, 1.5)):
        parent.rotation_euler = (0, 0, angle)
        parent.keyframe_insert("rotation_euler", frame=f)
    child = key_object(scene, "Rider", "QUATERNION", POSES[:2], parent=parent)
    keys = {f: world_at(scene, child, f) for f in (1, 21)}
    select_only(child)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, space="WORLD")
    assert result == {"FINISHED"}, out
    for f in range(1, 22):
        want = truth_sclerp(keys[1], keys[21], (f - 1) / 20)
        assert np.abs(rigid_of(world_at(scene, child, f)) - want).max() < TOL


def make_chain(scene):
    rig = blender_session.add_armature(scene, "Rig", [(f"B{i}", (0, 0, i), (0, 0.2, i + 1)) for i in range(3)],
                                       data_name="Chain", chain=True)
    rng = np.random.default_rng(4)
    for pb in rig.pose.bones:
        pb.rotation_mode = "QUATERNION"
        for f in (1, 15, 30):
            pb.location = rng.normal(size=3) * 0.3
            pb.rotation_quaternion = Quaternion(rng.normal(size=3), rng.uniform(-2, 2))
            pb.keyframe_insert("location", frame=f)
            pb.keyframe_insert("rotation_quaternion", frame=f)
    return rig


def test_pose_bones_in_a_chain(scene):
    rig = make_chain(scene)
    keys = {}
    for f in (1, 15, 30):
        scene.frame_set(f)
        keys[f] = {pb.name: pb.matrix_basis.copy() for pb in rig.pose.bones}
    select_only(rig)
    bpy.ops.object.mode_set(mode="POSE")
    for pb in rig.pose.bones:
        select_bone(pb)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}, out
    for f in range(1, 31):
        f0, f1 = (1, 15) if f <= 15 else (15, 30)
        scene.frame_set(f)
        for pb in rig.pose.bones:
            want = truth_sclerp(keys[f0][pb.name], keys[f1][pb.name], (f - f0) / (f1 - f0))
            assert np.abs(rigid_of(pb.matrix_basis) - want).max() < TOL
            # Blender's evaluated pose matrix is the chain of those bases.
            if pb.parent is not None:
                rest = pb.parent.bone.matrix_local.inverted() @ pb.bone.matrix_local
                expect = pb.parent.matrix @ rest @ pb.matrix_basis
                assert np.abs(np.array(pb.matrix) - np.array(expect)).max() < 1e-5


def test_adaptive_keys_stay_within_tolerance_at_every_frame(scene):
    ob = key_object(scene, "Adaptive", "QUATERNION", POSES)
    keys = {f: world_at(scene, ob, f) for f, _, _ in POSES}
    select_only(ob)
    angle_tol, dist_tol = math.radians(0.5), 0.05
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, keys="ADAPTIVE", angle_tolerance=angle_tol,
                                   relative_distance=False, distance_tolerance=dist_tol)
    assert result == {"FINISHED"}, out
    n_keys = len(fcurves(ob).find("location", index=0).keyframe_points)
    assert 3 < n_keys < 41  # fewer than every frame, more than the original keys
    for (f0, _, _), (f1, _, _) in zip(POSES[:-1], POSES[1:], strict=True):
        for f in range(f0, f1 + 1):
            want = truth_sclerp(keys[f0], keys[f1], (f - f0) / (f1 - f0))
            got = rigid_of(world_at(scene, ob, f))
            rel = np.linalg.inv(want) @ got
            angle = Matrix(rel[:3, :3].tolist()).to_quaternion().angle
            assert angle <= angle_tol * 1.01 + 1e-6
            assert np.linalg.norm(got[:3, 3] - want[:3, 3]) <= dist_tol * 1.01 + 1e-6


def test_ease_follows_the_original_timing(scene):
    ob = key_object(scene, "Eased", "QUATERNION", POSES[:2])
    fc = fcurves(ob).find("location", index=0)  # the most-changing channel (0 -> 3)
    orig = {f: fc.evaluate(f) for f in range(1, 22)}
    keys = {f: world_at(scene, ob, f) for f in (1, 21)}
    select_only(ob)
    assert operator_reports(bpy.ops.anim.rotkit_bake_screw, ease=True)[0] == {"FINISHED"}
    for f in range(1, 22):
        u = (orig[f] - orig[1]) / (orig[21] - orig[1])
        want = truth_sclerp(keys[1], keys[21], u)
        assert np.abs(rigid_of(world_at(scene, ob, f)) - want).max() < TOL


def snapshot(ob):
    return [(fc.data_path, fc.array_index, [tuple(k.co) for k in fc.keyframe_points])
            for fc in fcurves(ob)]


def test_bad_input_reports_and_changes_nothing(scene):
    good = key_object(scene, "Good", "QUATERNION", POSES)
    single = key_object(scene, "Single", "QUATERNION", POSES[:1])
    # Alone, a target with a single key is refused (nothing to bake) and nothing changes ...
    select_only(single)
    before = snapshot(single)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "nothing to bake" in out and "Single: needs at least two keys" in out, out
    assert snapshot(single) == before
    # ... beside an animated one it is skipped and counted, and the other is baked.
    select_only(good, single)
    before = snapshot(good), snapshot(single)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"FINISHED"} and "Skipped 1 target(s) with nothing to bake" in out and "Single" in out, out
    assert snapshot(single) == before[1] and snapshot(good) != before[0]

    # A locked rotation channel is left as it is: the location is baked (a straight line between keys).
    locked = key_object(scene, "Locked", "XYZ", POSES)
    locked.lock_rotation[1] = True
    select_only(locked)
    rot_before = [c for c in snapshot(locked) if c[0] == "rotation_euler"]
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"FINISHED"} and "Baked location only (rotation locked): Locked" in out, out
    assert [c for c in snapshot(locked) if c[0] == "rotation_euler"] == rot_before
    assert not [c for c in snapshot(locked) if c[0] == "scale"]  # unanimated: not keyed
    scene.frame_set(11)  # halfway between the keys at 1 and 21: a straight line
    assert np.allclose(locked.location, (1.5, 0.5, -1.0), rtol=0, atol=1e-6), locked.location

    # A driven channel is left to its driver (keys on it would do nothing): the rest is baked.
    driven = key_object(scene, "Driven", "XYZ", POSES)
    d = driven.driver_add("location", 2)
    d.driver.expression = "1.0"
    select_only(driven)
    loc_before = [c for c in snapshot(driven) if c[0] == "location"]
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"FINISHED"} and "Baked rotation only (location driven): Driven" in out, out
    assert [c for c in snapshot(driven) if c[0] == "location"] == loc_before

    nan = key_object(scene, "NaNKeys", "QUATERNION", POSES)
    fcurves(nan).find("location", index=1).keyframe_points[1].co.y = float("nan")
    select_only(nan)
    before = snapshot(nan)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "NaNKeys: location[1] has a NaN or inf key" in out
    assert str(snapshot(nan)) == str(before)

    still = bpy.data.objects.new("Still", None)
    scene.collection.objects.link(still)
    select_only(still)
    assert not bpy.ops.anim.rotkit_bake_screw.poll()


def test_identical_keys_stay_put_and_other_channels_are_untouched(scene):
    q = Quaternion((1, 1, 0), 0.5)
    ob = key_object(scene, "Hold", "QUATERNION", [(1, (1, 2, 3), q), (11, (1, 2, 3), q)])
    ob.keyframe_insert("hide_viewport", frame=5)
    select_only(ob)
    assert operator_reports(bpy.ops.anim.rotkit_bake_screw)[0] == {"FINISHED"}
    ref = world_at(scene, ob, 1)
    for f in range(1, 12):
        assert np.abs(np.array(world_at(scene, ob, f), dtype=np.float64) - np.array(ref)).max() < 1e-6
    hv = fcurves(ob).find("hide_viewport")
    assert [k.co.x for k in hv.keyframe_points] == [5.0]


def test_legacy_action_api_path_gives_the_same_keys(scene, monkeypatch):
    # Both paths exist only on 4.4 and 4.5 (4.2 has no slots; 5.0 removed Action.fcurves).
    if not hasattr(bpy.types, "ActionSlot") or not hasattr(bpy.types.Action, "fcurves"):
        pytest.skip(f"Blender {bpy.app.version_string} has one action API only (the other path cannot run)")
    action_api = addon_module("blender.action_api")
    results = []
    for layered in (True, False):
        monkeypatch.setattr(action_api, "LAYERED", layered)
        ob = key_object(scene, f"Path{layered}", "ZXY", POSES)
        select_only(ob)
        assert operator_reports(bpy.ops.anim.rotkit_bake_screw)[0] == {"FINISHED"}
        results.append(snapshot(ob))
    assert results[0] == results[1]


def test_linked_library_object_is_refused(scene, tmp_path):
    ob = key_object(scene, "LibMover", "QUATERNION", POSES)
    lib_file = tmp_path / "lib.blend"
    bpy.data.libraries.write(str(lib_file), {ob, ob.animation_data.action})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(str(lib_file), link=True) as (src, dst):
        dst.objects = ["LibMover"]
    linked = bpy.data.objects["LibMover"]
    bpy.context.scene.collection.objects.link(linked)
    assert linked.library is not None
    select_only(linked)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "LibMover: linked library data cannot be changed" in out


@pytest.mark.parametrize("order", ["XYZ", "ZXY", "YZX", "XZY"])
@pytest.mark.parametrize("scene_range, kept", [((1, 15), range(10, 21)), ((5, 20), range(1, 11))])
def test_frame_range_bake_keeps_the_euler_motion_outside_the_range(scene, order, scene_range, kept):
    """Baking only the keys in the scene range (of keys 1, 10, 20): the new Euler set at the range end
    may be another set for the same rotation; the keys after it are carried onto that set, and the
    kept segment's handles stay, so the motion outside the range is Blender's evaluation as before."""
    from mathutils import Euler

    ob = bpy.data.objects.new("Ranged", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = order
    for f, e in ((1, (-0.161, -3.045, 0.517)), (10, (2.9, 0.4, -2.2)), (20, (0.3, -1.1, 2.6))):
        ob.rotation_euler = e
        ob.keyframe_insert("rotation_euler", frame=f)
    scene.frame_start, scene.frame_end = scene_range

    def rotations(frames):
        out = []
        for f in frames:
            scene.frame_set(f)
            out.append(Euler(tuple(ob.rotation_euler), order).to_quaternion())
        return out

    before = rotations(kept)
    for o in bpy.context.view_layer.objects:
        o.select_set(o == ob)
    bpy.context.view_layer.objects.active = ob
    result = bpy.ops.anim.rotkit_bake_screw(use_frame_range=True)
    assert result == {"FINISHED"}
    after = rotations(kept)
    worst = max(rotation_angle(a, b) for a, b in zip(before, after, strict=True))
    assert worst < 1e-3, np.degrees(worst)


def _signed_turn(scene, ob, frames, axis=(0.0, 0.0, 1.0)) -> float:
    """The source's or bake's turn about `axis` over frames, by Blender's evaluation (frame_set and the
    matrix), summed from one sample to the next (8 a frame), each step the shortest: so whole turns count."""
    total, prev = 0.0, None
    for t in np.arange(frames[0], frames[-1] + 1e-9, 1 / 8):
        scene.frame_set(int(np.floor(t)), subframe=float(t - np.floor(t)))
        q = np.array(ob.matrix_basis.to_quaternion(), dtype=np.float64)
        if prev is not None:
            d = Quaternion(prev).conjugated() @ Quaternion(q)
            if d.w < 0:
                d.negate()
            total += 2 * math.atan2(np.dot([d.x, d.y, d.z], axis), d.w)
        prev = q
    return total


@pytest.mark.parametrize("mode", ["XYZ", "QUATERNION", "AXIS_ANGLE"])
def test_a_half_turn_or_more_between_keys_is_followed(scene, mode):
    """A screw between two poses takes the shorter way; where the source turns half a turn or more between
    keys (a keyed 0 -> 360 -> 540 degree spin; quaternion keys that are antipodal neighbours), the bake adds key
    poses from the source motion in between, the fewest that make each segment shorter than half a turn, and
    says so in a note: the baked motion turns as the source does (by Blender's evaluation of both)."""
    ob = bpy.data.objects.new("Wheel", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = mode
    for f, z in ((1, 0.0), (24, 2 * math.pi), (48, 3 * math.pi + 0.2), (60, 3 * math.pi + 0.5)):
        if mode == "XYZ":
            ob.rotation_euler = (0, 0, z)
            ob.keyframe_insert("rotation_euler", frame=f)
        elif mode == "AXIS_ANGLE":
            ob.rotation_axis_angle = (z, 0, 0, 1)
            ob.keyframe_insert("rotation_axis_angle", frame=f)
        else:  # 1 -> 24 antipodal neighbours (dot < 0): the keyed curves turn the long way, 24 -> 48 not
            q = Quaternion((1, 0, 0, 0)) if f == 1 else -Quaternion((0, 0, 1), {24: 0.3, 48: 0.8, 60: 1.0}[f])
            ob.rotation_quaternion = q
            ob.keyframe_insert("rotation_quaternion", frame=f)
    turns = [_signed_turn(scene, ob, (a, b)) for a, b in ((1, 24), (24, 48), (48, 60))]
    assert abs(turns[0]) > math.pi  # the source turns more than half a turn between the first keys
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"FINISHED"}, out
    assert "Wheel: added " in out and "so the screw follows its turn" in out and "shorter way" not in out, out
    baked = [_signed_turn(scene, ob, (a, b)) for a, b in ((1, 24), (24, 48), (48, 60))]
    assert np.allclose(baked, turns, atol=1e-3), (baked, turns)
    # The fewest: each segment between neighbouring keys of the source is split into ceil(turn / pi) or fewer
    # (a greedy split of a turn just over n half turns needs at most n + 1 pieces).
    added = int(out.split("Wheel: added ")[1].split(" ")[0])
    assert added <= sum(int(np.ceil(abs(t) / math.pi)) for t in turns) and added >= 1


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE"])
def test_frame_range_bake_keeps_quaternion_and_axis_angle_motion_after_the_range(scene, mode):
    """The range end may come out as the other sign of the same rotation (q and -q; (a, v) and (-a, -v))
    or a whole turn away: the keys after the range are carried onto it, so their motion stays."""
    ob = bpy.data.objects.new("RangedQ", None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = mode
    keys = ((1, Quaternion((1, 0, 0, 0))), (10, -Quaternion((0, 0, 1), math.radians(200))),
            (20, Quaternion((0, 0, 1), math.radians(250))))
    for f, q in keys:
        if mode == "QUATERNION":
            ob.rotation_quaternion = q
            ob.keyframe_insert("rotation_quaternion", frame=f)
        else:
            axis, angle = q.to_axis_angle()
            ob.rotation_axis_angle = (angle if f != 10 else -angle, *(axis if f != 10 else -axis))
            ob.keyframe_insert("rotation_axis_angle", frame=f)
    scene.frame_start, scene.frame_end = 1, 15

    def rotations(frames):
        out = []
        for f in frames:
            scene.frame_set(f)
            out.append(ob.matrix_basis.to_quaternion())
        return out

    kept = range(10, 21)
    before = rotations(kept)
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, use_frame_range=True)
    assert result == {"FINISHED"}, out
    worst = max(rotation_angle(a, b) for a, b in zip(before, rotations(kept), strict=True))
    assert worst < 1e-3, math.degrees(worst)


def expm_screw(W0: np.ndarray, W1: np.ndarray, u: float) -> np.ndarray:
    """The rigid motion from W0's pose toward W1's at u, by scipy's matrix exponential and logarithm of the
    relative 4x4 motion (no dual quaternions, no mathutils decomposition): exp(u log(R1 R0^-1)) R0."""
    from scipy.linalg import expm, logm

    def rigid(W):  # no shear here: unit columns leave the rotation and the translation
        R = W.copy()
        R[:3, :3] /= np.linalg.norm(W[:3, :3], axis=0)
        return R

    R0, R1 = rigid(W0), rigid(W1)
    return expm(u * logm(R1 @ np.linalg.inv(R0)).real) @ R0


def delta_mover(scene, mode, dloc=(0, 0, 0), drot=(0, 0, 0), dscale=(1, 1, 1), parent=None):
    """The report's object: (0, 0, 0) unrotated at frame 1 -> (1, 0, 0) turned 2 rad about Z at 21 (scale
    1 -> 1.5, 0.8, 2 when dscale is given), under static deltas (drot: an Euler XYZ rotation; in quaternion
    mode its quaternion goes to delta_rotation_quaternion; axis-angle has no delta rotation)."""
    ob = bpy.data.objects.new("Delta", None)
    scene.collection.objects.link(ob)
    ob.parent = parent
    ob.rotation_mode = mode
    prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(mode, "rotation_euler")
    for frame, loc, angle, scale in ((1, (0, 0, 0), 0.0, (1, 1, 1)), (21, (1, 0, 0), 2.0, (1.5, 0.8, 2.0))):
        q = Quaternion((0, 0, 1), angle)
        ob.location = loc
        if mode == "QUATERNION":
            ob.rotation_quaternion = q
        elif mode == "AXIS_ANGLE":
            ob.rotation_axis_angle = (angle, 0, 0, 1)
        else:
            ob.rotation_euler = q.to_euler(mode)
        ob.keyframe_insert("location", frame=frame)
        ob.keyframe_insert(prop, frame=frame)
        if dscale != (1, 1, 1):
            ob.scale = scale
            ob.keyframe_insert("scale", frame=frame)
    ob.delta_location = dloc
    ob.delta_scale = dscale
    if mode == "QUATERNION":
        ob.delta_rotation_quaternion = Euler(drot).to_quaternion()
    else:
        ob.delta_rotation_euler = drot
    return ob


DELTAS = {
    "rotation": {"drot": (0.8, 0, 0)},  # the report
    "location": {"dloc": (0.3, -1.0, 2.0)},
    "all": {"dloc": (0.3, -1.0, 2.0), "drot": (0.8, 0.2, -0.5), "dscale": (2.0, 0.5, 1.5)},
}


@pytest.mark.parametrize("which", DELTAS)
@pytest.mark.parametrize("mode", ["XYZ", "ZXY", "QUATERNION", "AXIS_ANGLE"])
def test_delta_transforms_are_part_of_the_screw(scene, mode, which):
    """Blender's object transform is T(location + delta_location) R(delta) R(rotation) S(scale delta_scale):
    the screw runs between the key poses as Blender composes them, and the baked channels under the
    (unchanged) deltas follow it. Scale follows the composed scale log-linearly."""
    ob = delta_mover(scene, mode, **DELTAS[which])
    deltas_before = [tuple(getattr(ob, p)) for p in ("delta_location", "delta_rotation_euler",
                                                     "delta_rotation_quaternion", "delta_scale")]
    keys = {f: np.array(world_at(scene, ob, f), dtype=np.float64) for f in (1, 21)}
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"FINISHED"}, out
    worst = worst_scale = 0.0
    s0, s1 = (np.linalg.norm(keys[f][:3, :3], axis=0) for f in (1, 21))
    for f in range(1, 22):
        u = (f - 1) / 20
        got = np.array(world_at(scene, ob, f), dtype=np.float64)
        want = expm_screw(keys[1], keys[21], u)
        scale = np.linalg.norm(got[:3, :3], axis=0)
        got[:3, :3] /= scale
        worst = max(worst, np.abs(got - want).max())
        worst_scale = max(worst_scale, np.abs(scale - s0 ** (1 - u) * s1**u).max())
    print(f"{mode} {which}: worst |world - expm screw| = {worst:.2e}, scale {worst_scale:.2e}")
    assert worst < TOL, worst
    assert worst_scale < TOL, worst_scale
    assert [tuple(getattr(ob, p)) for p in ("delta_location", "delta_rotation_euler", "delta_rotation_quaternion",
                                             "delta_scale")] == deltas_before


@pytest.mark.parametrize("mode", ["XYZ", "QUATERNION"])
def test_delta_transforms_in_world_space_under_an_animated_parent(scene, mode):
    parent = bpy.data.objects.new("Carrier", None)
    scene.collection.objects.link(parent)
    for f, angle in ((1, 0.0), (21, 1.2)):
        parent.location = (f * 0.1, 2, 0)
        parent.rotation_euler = (0.3, 0, angle)
        parent.keyframe_insert("location", frame=f)
        parent.keyframe_insert("rotation_euler", frame=f)
    ob = delta_mover(scene, mode, parent=parent, **DELTAS["all"])
    keys = {f: np.array(world_at(scene, ob, f), dtype=np.float64) for f in (1, 21)}
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, space="WORLD")
    assert result == {"FINISHED"}, out
    worst = 0.0
    for f in range(1, 22):
        got = np.array(world_at(scene, ob, f), dtype=np.float64)
        got[:3, :3] /= np.linalg.norm(got[:3, :3], axis=0)
        worst = max(worst, np.abs(got - expm_screw(keys[1], keys[21], (f - 1) / 20)).max())
    print(f"{mode} world space: worst |world - expm screw| = {worst:.2e}")
    assert worst < TOL, worst


@pytest.mark.parametrize("mode, prop, index", [
    ("XYZ", "delta_location", 1),
    ("XYZ", "delta_rotation_euler", 0),
    ("QUATERNION", "delta_rotation_quaternion", 2),
    ("QUATERNION", "delta_scale", 2),
])
def test_an_animated_delta_is_refused_and_nothing_changes(scene, mode, prop, index):
    ob = delta_mover(scene, mode, **DELTAS["all"])
    if prop == "delta_rotation_quaternion":
        ob.delta_rotation_quaternion = Quaternion((0, 0, 1), 0.4)
    ob.keyframe_insert(prop, index=index, frame=1)
    getattr(ob, prop)[index] += 0.5
    ob.keyframe_insert(prop, index=index, frame=21)
    keys_before = snapshot(ob)
    worlds_before = [np.array(world_at(scene, ob, f), dtype=np.float64) for f in range(1, 22)]
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"}, out
    assert f"Delta: {prop}[{index}] is animated" in out, out
    assert snapshot(ob) == keys_before
    worlds_after = [np.array(world_at(scene, ob, f), dtype=np.float64) for f in range(1, 22)]
    assert max(np.abs(a - b).max() for a, b in zip(worlds_before, worlds_after, strict=True)) == 0.0


def bakes_to_the_screw(scene, ob, keys):
    """Bake ob (keyed at frames 1 and 21, world matrices `keys`): it then follows their screw."""
    select_only(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"FINISHED"}, out
    for f in range(1, 22):
        got = np.array(world_at(scene, ob, f), dtype=np.float64)
        assert np.abs(got - expm_screw(keys[1], keys[21], (f - 1) / 20)).max() < TOL


def test_a_delta_rotation_the_mode_does_not_use_may_be_animated(scene):
    """Blender applies delta_rotation_quaternion only in quaternion mode: keys on it do not move an
    Euler-mode object, so they do not stop its bake."""
    ob = delta_mover(scene, "XYZ", **DELTAS["rotation"])
    for f, angle in ((1, 0.0), (21, 1.0)):
        ob.delta_rotation_quaternion = Quaternion((0, 1, 0), angle)
        ob.keyframe_insert("delta_rotation_quaternion", frame=f)
    keys = {f: np.array(world_at(scene, ob, f), dtype=np.float64) for f in (1, 21)}
    bakes_to_the_screw(scene, ob, keys)


def test_a_zero_delta_quaternion_is_taken_as_blender_takes_it(scene):
    """Blender normalizes a zero delta_rotation_quaternion to (0, 1, 0, 0), half a turn about X."""
    ob = delta_mover(scene, "QUATERNION", dloc=(0.5, 0, 0))
    ob.delta_rotation_quaternion = (0, 0, 0, 0)
    keys = {f: np.array(world_at(scene, ob, f), dtype=np.float64) for f in (1, 21)}
    assert np.allclose(keys[1][:3, :3], np.diag([1, -1, -1]), atol=1e-6)  # what Blender does with it
    bakes_to_the_screw(scene, ob, keys)


def test_a_driven_or_nla_animated_delta_is_refused(scene):
    ob = delta_mover(scene, "XYZ", **DELTAS["rotation"])
    fc = ob.driver_add("delta_rotation_euler", 2)
    fc.driver.expression = "frame / 100"
    select_only(ob)
    before = snapshot(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "Delta: delta_rotation_euler[2] is driven" in out, out
    assert snapshot(ob) == before
    ob.driver_remove("delta_rotation_euler", 2)

    # The delta keys in an NLA strip of another action, the channels' keys in the active action.
    donor = bpy.data.objects.new("Donor", None)
    scene.collection.objects.link(donor)
    for f in (1, 21):
        donor.delta_location = (0, 0, f * 0.1)
        donor.keyframe_insert("delta_location", frame=f)
    strip_action = donor.animation_data.action
    track = ob.animation_data.nla_tracks.new()
    track.name = "Deltas"
    strip = track.strips.new("Lift", 1, strip_action)
    if hasattr(strip, "action_slot") and strip.action_slot is None and strip_action.slots:
        strip.action_slot = strip_action.slots[0]
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "Delta: NLA strip(s) Deltas/Lift animate its delta transform" in out, out
    assert snapshot(ob) == before


@pytest.mark.parametrize("dscale", [(0.0, 1.0, 1.0), (-1.0, 1.0, 1.0)])
def test_world_space_refuses_a_zero_or_mirroring_scale(scene, dscale):
    # A zero scale has no rotation to decompose; a mirror decomposes into other channels.
    parent = bpy.data.objects.new("P", None)
    scene.collection.objects.link(parent)
    parent.rotation_euler = (0.3, 0.0, 0.5)
    ob = delta_mover(scene, "XYZ", dscale=dscale, parent=parent)
    select_only(ob)
    before = snapshot(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, space="WORLD")
    assert result == {"ERROR"} and "world space needs a positive scale" in out, out
    assert snapshot(ob) == before


def test_a_delta_moved_by_an_fcurve_modifier_is_refused(scene):
    ob = delta_mover(scene, "XYZ")
    fc = new_fcurve(ob, "delta_location", index=0)
    fc.modifiers.new("GENERATOR").coefficients = (0.0, 0.1)  # delta_location.x = 0.1 frame, no keys
    select_only(ob)
    before = snapshot(ob)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "delta_location[0] is animated" in out, out
    assert snapshot(ob) == before


def test_a_mirrored_scale_is_interpolated_log_linearly_like_a_positive_one(scene):
    for sign in (1.0, -1.0):
        ob = bpy.data.objects.new(f"S{sign:+.0f}", None)
        scene.collection.objects.link(ob)
        for f, s in ((1, 1.0), (21, 4.0)):
            ob.scale = (s, 1, 1)
            ob.keyframe_insert("scale", frame=f)
            ob.keyframe_insert("location", frame=f)
        ob.delta_scale = (sign, 1, 1)
        select_only(ob)
        assert operator_reports(bpy.ops.anim.rotkit_bake_screw)[0] == {"FINISHED"}
        scene.frame_set(11)
        assert abs(ob.scale.x - 2.0) < 1e-6, (sign, ob.scale.x)  # sqrt(1 * 4): halfway in log scale


def test_key_poses_take_animated_deltas_at_each_key(scene):
    # The panel and the overlay show the screw between the poses Blender shows at the keys.
    ob = bpy.data.objects.new("A", None)
    scene.collection.objects.link(ob)
    for f, a, dx in ((1, 0.0, 0.0), (21, 1.5, 2.0)):
        ob.rotation_euler = (0, 0, a)
        ob.keyframe_insert("rotation_euler", frame=f)
        ob.delta_location = (dx, 0, 0)
        ob.keyframe_insert("delta_location", frame=f)
    poses = addon_module("blender.poses")
    loc, q, _scale = poses.key_poses(poses.Target(ob, ob, ""), np.array([1.0, 21.0]))
    for i, f in enumerate((1, 21)):
        scene.frame_set(f)
        basis = ob.matrix_basis
        assert np.allclose(loc[:, i], basis.translation, atol=1e-6)
        got = Quaternion(q[i])
        assert rotation_angle(got, basis.to_quaternion()) < 1e-6


@pytest.mark.parametrize("space, parent_b", [("LOCAL", False), ("WORLD", False), ("WORLD", True)])
def test_objects_sharing_an_action_bake_alike_or_are_refused(scene, space, parent_b):
    # One set of curves for two objects: baked when both bake to the same keys, refused when not
    # (world space under another parent: the last plan written won, the other object moved).
    a = key_object(scene, "A", "QUATERNION", POSES)
    b = share_action(scene, "B", "QUATERNION", a.animation_data.action)
    if parent_b:
        p = bpy.data.objects.new("P", None)
        scene.collection.objects.link(p)
        p.rotation_euler = (0.4, 0.0, 1.0)
        b.parent = p
    bpy.context.view_layer.update()
    select_only(a, b)
    before = snapshot(a)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, space=space)
    if parent_b:
        assert result == {"ERROR"} and "B: it shares its action" in out and "baked motion differs" in out, out
        assert snapshot(a) == before
    else:
        assert result == {"FINISHED"}, out


def test_an_action_another_object_plays_in_the_nla_is_not_baked(scene):
    a = key_object(scene, "A", "QUATERNION", POSES)
    b = bpy.data.objects.new("B", None)
    scene.collection.objects.link(b)
    b.animation_data_create()
    b.animation_data.nla_tracks.new().strips.new("S", 1, a.animation_data.action)
    bpy.context.view_layer.update()
    select_only(a)
    before = snapshot(a)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw)
    assert result == {"ERROR"} and "is also played by the NLA strip(s) of B" in out, out
    assert snapshot(a) == before
