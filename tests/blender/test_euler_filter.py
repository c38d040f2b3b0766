"""Fix Euler Discontinuities (anim.rotkit_euler_filter, `scripts/batch euler-filter`) and the best
rotation order, against Blender itself: the motion read back with scene.frame_set (at frames and
between them), flips found by a brute-force search over mathutils Euler sets, and Blender's own
Discontinuity (Euler) Filter (bpy.ops.graph.euler_filter) run side by side on the same curves."""

import itertools
import math

import bpy
import numpy as np
import pytest
from conftest import (
    addon_module,
    fcurves,
    new_fcurve,
    operator_reports,
    realdata,
    rotation_angle,
    select_bone,
    select_only,
)
from mathutils import Euler, Quaternion

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
_TURNS = np.array(list(itertools.product(range(-2, 3), repeat=3))) * 2 * np.pi


def naive_euler(q: Quaternion, order: str):
    """What a naive exporter writes: each rotation's principal Euler angles on their own (middle angle in
    [-90, 90] degrees, all in (-180, 180]), from mathutils' to_euler (no compatible set)."""
    e = np.array(q.to_euler(order), dtype=np.float64)
    j = "XYZ".index(order[1])
    if abs(e[j]) > math.pi / 2:
        e = e + np.pi
        e[j] = 2 * np.pi - e[j]  # pi - middle, one turn up (wrapped below)
    return list(np.remainder(e + np.pi, 2 * np.pi) - np.pi)


def key_channel(ob, path, index, frames, values, interpolation="LINEAR"):
    fc = new_fcurve(ob, path, index)
    fc.keyframe_points.add(len(frames))
    for kp, f, v in zip(fc.keyframe_points, frames, values, strict=True):
        kp.co = (f, v)
        kp.interpolation = interpolation
    fc.update()
    return fc


def empty(scene, name, order):
    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = order
    return ob


def motion_quat(t, kind="gimbal"):
    """A smooth source motion at time t (frames), as a mathutils Quaternion."""
    if kind == "gimbal":  # swings through +-90 degrees of Y (the middle axis of XYZ) and back
        e = Euler((0.5 * math.sin(0.11 * t), math.radians(120) * math.sin(0.05 * t), 0.4 * math.cos(0.07 * t)), "XYZ")
    else:
        e = Euler((1.3 * math.sin(0.09 * t), 1.4 * math.sin(0.06 * t + 1), 3.5 * math.sin(0.04 * t)), "ZXY")
    return e.to_quaternion()


def rotations(ob, scene, times):
    """ob's rotation (matrix_basis) at each time, by Blender's own evaluation (frame_set)."""
    out = []
    for t in times:
        scene.frame_set(int(math.floor(t)), subframe=t - math.floor(t))
        out.append(ob.matrix_basis.to_quaternion())
    return out


def euler_values(ob, scene, frames):
    out = []
    for f in frames:
        scene.frame_set(int(f))
        out.append(np.array(ob.rotation_euler, dtype=np.float64))
    return np.array(out)


def flips_left(values, order):
    """Frames whose Euler angles have another set of the same rotation (mathutils matrices decide) nearer
    the previous frame's by more than 1e-3 rad: the flips a filter left."""
    j = "XYZ".index(order[1])
    bad = []
    for f in range(1, len(values)):
        e = values[f]
        alt = e + np.pi
        alt[j] = np.pi - e[j]
        m = Euler(e, order).to_matrix()
        d_own = np.linalg.norm(e - values[f - 1])
        for base in (e, alt):
            cands = base + _TURNS
            d = np.linalg.norm(cands - values[f - 1], axis=1)
            i = int(np.argmin(d))
            if d[i] < d_own - 1e-3:
                mc = Euler(cands[i], order).to_matrix()
                if max(abs(mc[r][c] - m[r][c]) for r in range(3) for c in range(3)) < 1e-5:
                    bad.append(f)
                    break
    return bad


def worst(a, b):
    return max(rotation_angle(p, q) for p, q in zip(a, b, strict=True))


def blender_euler_filter(ob):
    """Blender's Discontinuity (Euler) Filter on ob's rotation curves, in a Graph Editor."""
    select_only(ob)
    for fc in fcurves(ob):
        fc.select = True
    win = bpy.context.window_manager.windows[0]
    area = win.screen.areas[0]
    old = area.type
    area.type = "GRAPH_EDITOR"
    try:
        region = next(r for r in area.regions if r.type == "WINDOW")
        with bpy.context.temp_override(window=win, area=area, region=region):
            result, _ = operator_reports(bpy.ops.graph.euler_filter)
    finally:
        area.type = old
    return result


def run_ours(*obs, **kw):
    select_only(*obs)
    return operator_reports(bpy.ops.anim.rotkit_euler_filter, **kw)


def uneven_object(scene, name, order="XYZ", kind="gimbal", interpolation="BEZIER"):
    """X and Z keyed every frame, Y every 2 frames (frames 0-120), each with the naive Euler angles of the
    source motion at its own keys: the channels do not share keys (Blender's filter then only unwraps each
    channel by whole turns), and the naive values flip to the other set at the gimbal passes."""
    ob = empty(scene, name, order)
    for index, step in enumerate((1, 2, 1)):
        frames = list(range(0, 121, step))
        key_channel(ob, "rotation_euler", index, frames,
                    [naive_euler(motion_quat(f, kind), order)[index] for f in frames], interpolation)
    return ob


@pytest.mark.parametrize("interpolation", ["BEZIER", "CONSTANT"])
def test_channels_with_different_keys_ours_leaves_no_flip_where_blenders_leaves_some(scene, interpolation):
    ours, theirs = uneven_object(scene, "Ours", interpolation=interpolation), uneven_object(
        scene, "Theirs", interpolation=interpolation)
    frames = np.arange(0, 121)
    before = rotations(ours, scene, frames)
    source = euler_values(ours, scene, frames)
    flips_before = flips_left(source, "XYZ")
    assert flips_before  # the naive values do flip
    by_index = lambda ob: sorted(fcurves(ob), key=lambda c: c.array_index)  # noqa: E731
    keys_before = [sorted(k.co[0] for k in fc.keyframe_points) for fc in by_index(ours)]

    result, text = run_ours(ours)
    assert result == {"FINISHED"}, text
    assert "Removed" in text and "key(s) added" in text
    assert flips_left(euler_values(ours, scene, frames), "XYZ") == []
    assert worst(rotations(ours, scene, frames), before) < 1e-4
    # Between frames too, except inside the discontinuities (where the source itself jumps).
    jumps = set(flips_before) | set((frames[1:][np.abs(np.diff(source, axis=0)).max(axis=1) > 1]).tolist())
    between = [f + s for f in frames[:-1] if f + 1 not in jumps for s in (0.25, 0.5, 0.75)]
    assert worst(rotations(ours, scene, between), rotations(theirs, scene, between)) < 1e-4
    # The old keys are all still there; keys were added only near the discontinuities.
    for fc, old in zip(by_index(ours), keys_before, strict=True):
        now = sorted(k.co[0] for k in fc.keyframe_points)
        assert set(old) <= set(now)
        assert len(now) - len(old) <= 2 * len(jumps)

    assert blender_euler_filter(theirs) == {"FINISHED"}
    left = flips_left(euler_values(theirs, scene, frames), "XYZ")
    moved = worst(rotations(theirs, scene, frames), before)
    assert left, "Blender's filter left no flip here: the comparison shows nothing"
    print(f"Blender's euler_filter: {len(left)} flips left, motion moved up to {math.degrees(moved):.3g} deg; "
          f"ours: 0 flips left")


def test_gimbal_pass_keyed_every_frame(scene):
    ob = empty(scene, "Gimbal", "XYZ")
    frames = np.arange(0, 200)
    naive = np.array([naive_euler(motion_quat(f), "XYZ") for f in frames])
    for i in range(3):
        key_channel(ob, "rotation_euler", i, frames, naive[:, i])
    before = rotations(ob, scene, frames)
    assert flips_left(naive, "XYZ")
    result, text = run_ours(ob)
    assert result == {"FINISHED"}, text
    after = euler_values(ob, scene, frames)
    assert flips_left(after, "XYZ") == []
    assert worst(rotations(ob, scene, frames), before) < 1e-4
    assert np.abs(after[:, 1]).max() > math.radians(100)  # through the pass: Y goes on past 90 degrees
    assert all(len(fc.keyframe_points) == 200 for fc in fcurves(ob))  # shared keys: none added


def test_many_targets_in_one_call_each_keeps_its_own_motion(scene):
    """Targets are planned together (those keyed on the same frames in the same order sampled and filtered in
    one native call): several of each kind at once, each checked on its own against Blender's evaluation."""
    frames = np.arange(0, 121)
    obs = []
    kinds = (("MocapA", "XYZ", "gimbal", "LINEAR"), ("MocapB", "XYZ", "other", "LINEAR"),
             ("MocapC", "ZXY", "other", "BEZIER"), ("MocapD", "XYZ", "gimbal", "BEZIER"))
    for name, order, kind, interpolation in kinds:
        ob = empty(scene, name, order)
        naive = np.array([naive_euler(motion_quat(f + 7 * len(obs), kind), order) for f in frames])
        for i in range(3):
            key_channel(ob, "rotation_euler", i, frames, naive[:, i], interpolation)
        obs.append(ob)
    obs.append(uneven_object(scene, "Uneven"))  # keyed on other frames: planned apart
    between = [f + s for f in frames[:-1] for s in (0.25, 0.5, 0.75)]
    before = {ob.name: (rotations(ob, scene, frames), rotations(ob, scene, between)) for ob in obs}
    source = {ob.name: euler_values(ob, scene, frames) for ob in obs}
    assert all(flips_left(source[ob.name], ob.rotation_mode) for ob in obs)

    # One bad target among them (a NaN key, keyed like the others): named, and nothing changes anywhere.
    bad = empty(scene, "Broken", "XYZ")
    for i in range(3):
        key_channel(bad, "rotation_euler", i, frames, [0.1 * i] * len(frames))
    fcurves(bad)[1].keyframe_points[40].co[1] = float("nan")
    result, text = run_ours(*obs, bad)
    assert "CANCELLED" in result or result == {"ERROR"}
    assert "Broken" in text and "NaN" in text and "MocapA" not in text
    for ob in obs:
        assert np.array_equal(euler_values(ob, scene, frames), source[ob.name]), ob.name

    result, text = run_ours(*obs)
    assert result == {"FINISHED"}, text
    for ob in obs:
        after = euler_values(ob, scene, frames)
        assert flips_left(after, ob.rotation_mode) == [], ob.name
        assert worst(rotations(ob, scene, frames), before[ob.name][0]) < 1e-4, ob.name
        # Between frames, except in the intervals where the source itself jumps (a flip or a wrap).
        jumps = set(flips_left(source[ob.name], ob.rotation_mode)) | set(
            (frames[1:][np.abs(np.diff(source[ob.name], axis=0)).max(axis=1) > 1]).tolist())
        keep = [k for k, t in enumerate(between) if math.floor(t) + 1 not in jumps]
        now = rotations(ob, scene, [between[k] for k in keep])
        assert worst(now, [before[ob.name][1][k] for k in keep]) < 1e-4, ob.name


def test_the_scene_shows_the_filtered_curves_at_once(scene):
    """Keys moved in place (linear keys on every frame: no handle recalculation needed) still reach the
    evaluated scene at the current frame, with no frame change: what the depsgraph evaluates agrees with
    FCurve.evaluate of the new curves."""
    frames = np.arange(0, 121)
    obs = []
    for name in ("TagA", "TagB"):
        ob = empty(scene, name, "XYZ")
        naive = np.array([naive_euler(motion_quat(f + 30 * len(obs)), "XYZ") for f in frames])
        for i in range(3):
            key_channel(ob, "rotation_euler", i, frames, naive[:, i])
        obs.append(ob)
    scene.frame_set(100)
    shown = {ob.name: np.array(ob.rotation_euler) for ob in obs}
    result, text = run_ours(*obs)
    assert result == {"FINISHED"}, text
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    moved = 0
    for ob in obs:
        curves = sorted(fcurves(ob), key=lambda c: c.array_index)
        now = np.array([fc.evaluate(100) for fc in curves])
        moved += int(np.abs(now - shown[ob.name]).max() > 1e-3)
        assert np.abs(np.array(ob.evaluated_get(depsgraph).rotation_euler) - now).max() < 1e-6, ob.name
    assert moved  # the filter did change the angles at this frame: the check can see a stale scene


@pytest.mark.parametrize("order", ORDERS)
def test_multi_turn_spin_about_each_axis_in_every_order(scene, order):
    frames = np.arange(0, 181)
    for axis in "XYZ":
        ob = empty(scene, f"Spin{axis}", order)
        # Three turns (1080 degrees) about one axis, with a slight wobble, keyed every frame naively.
        unit = [1.0 if c == axis else 0.0 for c in "XYZ"]
        wobble = [Euler((0.05 * math.sin(0.1 * f), 0.04, -0.03), "XYZ").to_quaternion() for f in frames]
        qs = [Quaternion(unit, 6 * math.pi * f / 180) @ w for f, w in zip(frames, wobble, strict=True)]
        naive = np.array([naive_euler(q, order) for q in qs])
        for i in range(3):
            key_channel(ob, "rotation_euler", i, frames, naive[:, i])
        before = rotations(ob, scene, frames)
        result, text = run_ours(ob)
        assert result == {"FINISHED"}, text
        after = euler_values(ob, scene, frames)
        assert flips_left(after, order) == []
        assert worst(rotations(ob, scene, frames), before) < 1e-4
        if axis == order[1]:
            continue  # about the middle axis every half turn is a gimbal pass: the turns may go to the others
        spun = after[-1, "XYZ".index(axis)] - after[0, "XYZ".index(axis)]
        assert abs(abs(spun) - 6 * math.pi) < 0.2, (order, axis, math.degrees(spun))
        assert np.abs(naive[:, "XYZ".index(axis)]).max() <= math.pi + 1e-6  # the naive keys never got there


def test_pose_bones_of_bvh_mocap_wrapped_by_an_exporter(scene):
    bpy.ops.wm.read_homefile(use_empty=True)
    import gc
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        bpy.ops.import_anim.bvh(filepath=str(realdata("bvh", "bvhtools_zyx_3945.bvh")), rotate_mode="NATIVE",
                                update_scene_fps=False, update_scene_duration=True, use_cyclic=False)
        gc.collect()
    rig = next(ob for ob in bpy.data.objects if ob.type == "ARMATURE")
    sc = bpy.context.scene
    first = sc.frame_start
    last = min(sc.frame_end, first + 150)
    sc.frame_end = last
    # Every rotation key made its rotation's principal set (middle angle within +-90 degrees, all angles in
    # (-180, 180]) as a naive exporter writes them: the same rotation at every key, handles moved along.
    owners = {f'pose.bones["{pb.name}"].rotation_euler': pb.rotation_mode for pb in rig.pose.bones}
    by_path = {}
    for fc in fcurves(rig):
        if fc.data_path in owners:
            by_path.setdefault(fc.data_path, {})[fc.array_index] = fc
    for path, curves in by_path.items():
        order = owners[path]
        pts = {}
        for i, fc in curves.items():
            for name in ("co", "handle_left", "handle_right"):
                pts[i, name] = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
                fc.keyframe_points.foreach_get(name, pts[i, name])
        e = np.column_stack([pts[i, "co"][1::2] for i in range(3)]).astype(np.float64)
        j = "XYZ".index(order[1])
        flip = np.abs(np.remainder(e[:, j] + np.pi, 2 * np.pi) - np.pi) > np.pi / 2
        alt = e + np.pi
        alt[:, j] = np.pi - e[:, j]
        new = np.where(flip[:, None], alt, e)
        new = np.remainder(new + np.pi, 2 * np.pi) - np.pi
        for i, fc in curves.items():
            a = np.where(flip & (i == j), -1.0, 1.0)
            for name in ("co", "handle_left", "handle_right"):
                y = pts[i, name][1::2].astype(np.float64)
                # the key's own map v -> a v + b, applied to its handles too
                pts[i, name][1::2] = (a * y + (new[:, i] - a * e[:, i])).astype(np.float32)
                fc.keyframe_points.foreach_set(name, pts[i, name])
            fc.update()
    bones = [pb for pb in rig.pose.bones if pb.rotation_mode in ORDERS]
    frames = range(first, last + 1)

    def pose():
        out = []
        for f in frames:
            sc.frame_set(f)
            out.append([pb.matrix_basis.to_quaternion() for pb in bones])
        return out

    def channels():
        out = {pb.name: [] for pb in bones}
        for f in frames:
            sc.frame_set(f)
            for pb in bones:
                out[pb.name].append(np.array(pb.rotation_euler, dtype=np.float64))
        return {k: np.array(v) for k, v in out.items()}

    before = pose()
    flips_before = sum(len(flips_left(v, pb.rotation_mode)) for pb, v in zip(bones, channels().values(), strict=True))
    select_only(rig)
    bpy.ops.object.mode_set(mode="POSE")
    for pb in rig.pose.bones:
        select_bone(pb)
    result, text = operator_reports(bpy.ops.anim.rotkit_euler_filter)
    assert result == {"FINISHED"}, text
    after = pose()
    assert max(rotation_angle(a, b) for pa, pb_ in zip(before, after, strict=True)
               for a, b in zip(pa, pb_, strict=True)) < 1e-4
    flips_after = sum(len(flips_left(v, pb.rotation_mode)) for pb, v in zip(bones, channels().values(), strict=True))
    assert flips_before > 0 and flips_after == 0, (flips_before, flips_after)
    bpy.ops.object.mode_set(mode="OBJECT")


def test_bad_input_is_named_and_nothing_changes(scene):
    good = uneven_object(scene, "Good")
    bad = uneven_object(scene, "Locked")
    fcurves(bad)[0].lock = True
    values = [fc.keyframe_points[3].co[1] for fc in fcurves(good)]
    result, text = run_ours(good, bad)
    assert result == {"ERROR"} or "CANCELLED" in result
    assert "Locked" in text and "locked" in text
    assert [fc.keyframe_points[3].co[1] for fc in fcurves(good)] == values
    eased = uneven_object(scene, "Eased")
    for fc in fcurves(eased):
        for kp in fc.keyframe_points:
            kp.interpolation = "SINE"
    select_only(eased)
    result, text = run_ours(eased)
    assert "Eased" in text and "eases" in text


def test_poll_messages(scene):
    assert not bpy.ops.anim.rotkit_euler_filter.poll()
    ob = empty(scene, "Quat", "QUATERNION")
    select_only(ob)
    assert bpy.ops.anim.rotkit_euler_filter.poll()
    result, text = run_ours(ob)
    assert result == {"CANCELLED"} and "not Euler" in text


def test_best_order_in_the_panel_function_and_the_conversion(scene):
    ob = empty(scene, "Risky", "XYZ")
    frames = np.arange(0, 100)
    # Y reaches 85 degrees in XYZ: an order with Y first or last stays far from lock.
    e = np.column_stack([0.3 * np.sin(0.1 * frames), np.radians(85) * np.sin(0.04 * frames), 0.2 + 0 * frames])
    for i in range(3):
        key_channel(ob, "rotation_euler", i, frames, e[:, i])
    target = addon_module("core.targets").Target(ob, ob, "")
    best = addon_module("blender.rotation_samples").best_orders([target])[id(target)][0]
    # Independent: each order's middle angle over the motion by mathutils (to_euler per order).
    qs = [Euler(v, "XYZ").to_quaternion() for v in e]
    margin = {o: min(90 - abs(math.degrees(math.asin(math.sin(q.to_euler(o)["XYZ".index(o[1])])))) for q in qs)
              for o in ORDERS}
    assert margin["XYZ"] < 6
    assert margin[best] == pytest.approx(max(margin.values()), abs=1e-3)
    before = rotations(ob, scene, frames)
    select_only(ob)
    result, text = operator_reports(bpy.ops.anim.rotkit_convert_rotation, mode="BEST_ORDER", keys="EVERY")
    assert result == {"FINISHED"}, text
    assert ob.rotation_mode == best and f"best orders ({best} 1)" in text
    assert worst(rotations(ob, scene, frames), before) < 1e-4


def test_batch_euler_filter_and_report_rotation_order(scene, tmp_path):
    import json
    import os
    import subprocess

    from conftest import ROOT

    ob = uneven_object(scene, "Uneven")
    risky = empty(scene, "Risky", "XYZ")
    frames = np.arange(0, 100)
    e = np.column_stack([0.3 * np.sin(0.1 * frames), np.radians(85) * np.sin(0.04 * frames), 0.2 + 0 * frames])
    for i in range(3):
        key_channel(risky, "rotation_euler", i, frames, e[:, i])
    scene.frame_start, scene.frame_end = 0, 120
    check = np.arange(0, 121)
    before = rotations(ob, scene, check)
    src = tmp_path / "in" / "flips.blend"
    src.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp_path / "user"))
    env.pop("BLENDER_USER_RESOURCES", None)

    def batch(*args):
        return subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args)], capture_output=True, text=True,
                              env=env, timeout=300)

    r = batch("euler-filter", src, "-o", tmp_path / "out")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads((tmp_path / "out" / "flips.blend.euler-filter.json").read_text())["result"]
    assert rec["per_target"]["Uneven"]["flips_removed"] > 0 and "Risky" in rec["unchanged"]
    assert rec["max_angle_error_deg"] < 0.01
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "out" / "flips.blend"))
    sc = bpy.context.scene
    done = bpy.data.objects["Uneven"]
    assert worst(rotations(done, sc, check), before) < 1e-4
    assert flips_left(euler_values(done, sc, check), "XYZ") == []

    r = batch("report", src, "-o", tmp_path / "report")
    assert r.returncode == 0, r.stdout + r.stderr
    rep = json.loads((tmp_path / "report" / "flips.blend.report.json").read_text())["result"]
    got = rep["objects"]["Risky"]["rotation_animation"]["object"]["rotation_order"]
    # Independent: each order's middle angle by mathutils over the report's frames (the scene range, 0-120).
    qs = [Euler(v, "XYZ").to_quaternion() for v in np.vstack([e, np.repeat(e[-1:], 21, axis=0)])]
    margin = {o: min(90 - abs(math.degrees(math.asin(math.sin(q.to_euler(o)["XYZ".index(o[1])])))) for q in qs)
              for o in ORDERS}
    for o in ORDERS:
        assert got["per_order"][o]["min_margin_deg"] == pytest.approx(margin[o], abs=1e-3)
    assert margin[got["best"]] == pytest.approx(max(margin.values()), abs=1e-3) and got["best"] != "XYZ"


class _Layout:
    """Records what a panel's draw() puts in its layout (headless Blender draws no panels)."""

    def __init__(self, log):
        self.log = log

    def operator(self, idname, text=""):
        self.log.append(("operator", idname, text))
        return type("Props", (), {})()

    def label(self, text="", icon="NONE"):
        self.log.append(("label", text))

    def box(self):
        return self

    def column(self, align=False):
        return self


def test_panel_shows_the_best_order_of_the_active_target(scene):
    ob = empty(scene, "Panel", "XYZ")
    frames = np.arange(0, 50)
    for i, v in enumerate((0.1 * np.sin(0.1 * frames), np.radians(88) * np.sin(0.05 * frames), 0 * frames)):
        key_channel(ob, "rotation_euler", i, frames, v)
    select_only(ob)
    log = []
    panel = addon_module("features.euler_filter.panel").ROTKIT_PT_euler_curves
    panel.draw(type("P", (), {"layout": _Layout(log)})(), bpy.context)
    labels = [e[1] for e in log if e[0] == "label"]
    assert ("operator", "anim.rotkit_euler_filter", "") in log
    assert any(t.startswith("Best order ") and "(now XYZ)" in t for t in labels), labels
    assert sum("from \u00b190\u00b0" in t for t in labels) == 6
    assert any(e[0] == "operator" and e[1] == "anim.rotkit_convert_rotation" for e in log)
