"""rotkit.fcurves_sample against Blender's own FCurve.evaluate."""

import bpy
import numpy as np
import pytest
from conftest import addon_module, new_fcurve

import rotkit

HANDLE_TYPES = ["AUTO", "AUTO_CLAMPED", "VECTOR", "ALIGNED", "FREE"]


def _random_curve(ob, index, rng, interpolations):
    fc = new_fcurve(ob, "location", index=index) if ob.animation_data else None
    if fc is None:
        ob.animation_data_create().action = bpy.data.actions.new("A")
        fc = new_fcurve(ob, "location", index=index)
    n = int(rng.integers(1, 9))
    frames = np.sort(rng.choice(np.arange(-20, 120), size=n, replace=False)).astype(float)
    fc.keyframe_points.add(n)
    for kp, f in zip(fc.keyframe_points, frames, strict=True):
        kp.co = (f, rng.normal() * 3)
        kp.interpolation = rng.choice(interpolations)
        kp.handle_left_type = kp.handle_right_type = rng.choice(HANDLE_TYPES)
    if rng.random() < 0.3:
        # The last key's mode only decides extrapolation; easing modes are allowed there.
        fc.keyframe_points[-1].interpolation = rng.choice(["SINE", "BACK"])
    fc.update()
    for kp in fc.keyframe_points:
        if kp.handle_left_type == "FREE":
            # Long free right handles that overlap the next key: Blender corrects them.
            # (Left handles stay short: when both handles of a segment reach the
            # other key, x(t) has a triple root where Blender's float32 cubic
            # solver is off by ~1e-3; we return the exact root there.)
            kp.handle_left = (kp.co.x - rng.uniform(0, 1), kp.co.y + rng.normal() * 5)
            kp.handle_right = (kp.co.x + rng.uniform(0, 40), kp.co.y + rng.normal() * 5)
    fc.extrapolation = rng.choice(["CONSTANT", "LINEAR"])
    return fc


def test_matches_fcurve_evaluate_on_random_curves(scene):
    convert = addon_module("blender.keys")
    rng = np.random.default_rng(17)
    worst = 0.0
    for trial in range(60):
        ob = bpy.data.objects.new(f"E{trial}", None)
        scene.collection.objects.link(ob)
        curves = [_random_curve(ob, i, rng, ["CONSTANT", "LINEAR", "BEZIER", "BEZIER"]) for i in range(3)]
        frames = np.concatenate([np.linspace(-40, 150, 761), [fc.keyframe_points[0].co.x for fc in curves]])
        arrays = convert.fcurve_key_arrays(curves)
        got = rotkit.fcurves_sample(frames=frames, **arrays)
        assert got.shape == (3, len(frames))
        for c, fc in enumerate(curves):
            ref = np.array([fc.evaluate(f) for f in frames])
            scale = max(1.0, np.abs(ref).max())
            err = np.abs(got[c] - ref).max() / scale
            worst = max(worst, err)
            assert err < 2e-5, (trial, c, fc.extrapolation, [k.interpolation for k in fc.keyframe_points])
    print(f"worst relative error vs FCurve.evaluate: {worst:.2e}")


def test_unsupported_modes_are_refused_and_detected(scene):
    convert = addon_module("blender.keys")
    ob = bpy.data.objects.new("E", None)
    scene.collection.objects.link(ob)
    fc = _random_curve(ob, 0, np.random.default_rng(1), ["SINE"])
    while len(fc.keyframe_points) < 2:
        fc.keyframe_points.insert(200 + len(fc.keyframe_points), 1.0)
    for kp in fc.keyframe_points:
        kp.interpolation = "SINE"
    assert not convert.fcurve_native_ok(fc)
    with pytest.raises(ValueError, match="interpolation mode other than CONSTANT, LINEAR or BEZIER"):
        rotkit.fcurves_sample(frames=np.arange(5.0), **convert.fcurve_key_arrays([fc]))
    fc2 = _random_curve(ob, 1, np.random.default_rng(2), ["LINEAR"])
    assert convert.fcurve_native_ok(fc2)
    fc2.modifiers.new("NOISE")
    assert not convert.fcurve_native_ok(fc2)


def test_write_linear_keys_round_trips(scene):
    convert = addon_module("blender.keys")
    ob = bpy.data.objects.new("E", None)
    scene.collection.objects.link(ob)
    ob.animation_data_create().action = bpy.data.actions.new("A")
    fc = new_fcurve(ob, "location", index=2)
    frames = np.arange(1.0, 101.0)
    values = np.sin(frames / 7.0)
    convert.write_linear_keys(fc, frames, values)
    assert len(fc.keyframe_points) == 100
    assert all(k.interpolation == "LINEAR" for k in fc.keyframe_points)
    mid = [fc.evaluate(f + 0.5) for f in frames[:-1]]
    assert np.allclose(mid, 0.5 * (values[:-1] + values[1:]), rtol=0, atol=1e-6)


def _foreach(fc, name, width, dtype):
    buf = np.empty(len(fc.keyframe_points) * width, dtype=dtype)
    fc.keyframe_points.foreach_get(name, buf)
    return buf.reshape(-1, width) if width > 1 else buf


def test_keys_read_from_memory_equal_foreach_get(scene):
    """fcurve_key_arrays reads keys straight from Blender's BezTriple array when the
    layout checks out: it must agree with RNA's foreach_get on every key."""
    convert = addon_module("blender.keys")
    rng = np.random.default_rng(23)
    ob = bpy.data.objects.new("Raw", None)
    scene.collection.objects.link(ob)
    curves = [_random_curve(ob, i, rng, ["CONSTANT", "LINEAR", "BEZIER"]) for i in range(3)]
    big = new_fcurve(ob, "rotation_euler", index=0)
    big.keyframe_points.add(5000)
    big.keyframe_points.foreach_set("co", np.column_stack([np.arange(5000), rng.normal(size=5000)]).ravel())
    big.keyframe_points.foreach_set("interpolation", rng.integers(0, 3, 5000).astype(np.int32))
    big.update()
    curves.append(big)
    assert all(convert._bezt_view(fc.keyframe_points, np.int32(len(fc.keyframe_points))) is not None
               for fc in curves if len(fc.keyframe_points) > 1), "the in-memory path is not taken on this Blender"
    arrays = convert.fcurve_key_arrays(curves)
    want = {name: [] for name in ("co", "handle_left", "handle_right", "interpolation")}
    for fc in curves:
        co, interp = _foreach(fc, "co", 2, np.float32), _foreach(fc, "interpolation", 1, np.int32)
        # Handles are only read where they shape the curve: Bezier segments, or linear
        # extrapolation past a Bezier (or eased) last key. Elsewhere they are the key itself.
        used = np.any(interp[:-1] == 2) or (fc.extrapolation == "LINEAR" and interp[-1] > 1)
        want["co"].append(co)
        want["interpolation"].append(interp)
        for side in ("handle_left", "handle_right"):
            want[side].append(_foreach(fc, side, 2, np.float32) if used else co)
    want = {name: np.concatenate(parts) for name, parts in want.items()}
    assert any(np.any(_foreach(fc, "interpolation", 1, np.int32)[:-1] == 2) for fc in curves)
    for name, value in want.items():
        np.testing.assert_array_equal(arrays[name], value.astype(arrays[name].dtype), err_msg=name)


def test_linear_keys_written_to_memory_read_back_through_rna(scene):
    convert = addon_module("blender.keys")
    rng = np.random.default_rng(29)
    ob = bpy.data.objects.new("RawWrite", None)
    scene.collection.objects.link(ob)
    ob.animation_data_create().action = bpy.data.actions.new("W")
    fc = new_fcurve(ob, "location", index=1)
    fc.keyframe_points.add(3)  # replaced
    frames = np.arange(1, 4001, dtype=np.float64)
    values = rng.normal(size=4000)
    convert.write_linear_keys(fc, frames, values)
    assert convert._bezt_view(fc.keyframe_points, len(frames)) is not None
    co = _foreach(fc, "co", 2, np.float32)
    np.testing.assert_array_equal(co[:, 0], frames.astype(np.float32))
    np.testing.assert_array_equal(co[:, 1], values.astype(np.float32))
    assert np.all(_foreach(fc, "interpolation", 1, np.int32) == convert.INTERPOLATION_LINEAR)
    np.testing.assert_array_equal(_foreach(fc, "handle_left", 2, np.float32), co)
    np.testing.assert_array_equal(_foreach(fc, "handle_right", 2, np.float32), co)
    # Blender evaluates the written curve as the straight lines between them.
    probe = np.array([1.0, 17.5, 1234.25, 3999.75, 4000.0])
    got = np.array([fc.evaluate(f) for f in probe])
    np.testing.assert_allclose(got, np.interp(probe, frames, values.astype(np.float32)), rtol=0, atol=1e-5)


def test_without_the_in_memory_path_keys_go_through_rna(scene, monkeypatch):
    """Where the BezTriple layout does not check out, both directions fall back to
    foreach_get/foreach_set with the same results."""
    convert = addon_module("blender.keys")
    rng = np.random.default_rng(31)
    ob = bpy.data.objects.new("Fallback", None)
    scene.collection.objects.link(ob)
    curves = [_random_curve(ob, i, rng, ["LINEAR", "BEZIER"]) for i in range(3)]
    fast = convert.fcurve_key_arrays(curves)
    monkeypatch.setattr(convert, "_bezt_view", lambda kp, n: None)
    slow = convert.fcurve_key_arrays(curves)
    for name in fast:
        np.testing.assert_array_equal(fast[name], slow[name], err_msg=name)
    fc = curves[0]
    frames, values = np.arange(10, 60, dtype=np.float64), rng.normal(size=50)
    convert.write_linear_keys(fc, frames, values)
    co = _foreach(fc, "co", 2, np.float32)
    np.testing.assert_array_equal(co, np.column_stack([frames, values]).astype(np.float32))
    assert np.all(_foreach(fc, "interpolation", 1, np.int32) == convert.INTERPOLATION_LINEAR)
    np.testing.assert_array_equal(_foreach(fc, "handle_left", 2, np.float32), co)  # as the in-memory path
    np.testing.assert_array_equal(_foreach(fc, "handle_right", 2, np.float32), co)
