"""rotkit.fcurves_sample against Blender's own FCurve.evaluate."""

import bpy
import numpy as np
import pytest
from conftest import addon_module

import rotkit

HANDLE_TYPES = ["AUTO", "AUTO_CLAMPED", "VECTOR", "ALIGNED", "FREE"]


def _random_curve(ob, index, rng, interpolations):
    fc = ob.animation_data.action.fcurves.new("location", index=index) if ob.animation_data else None
    if fc is None:
        ob.animation_data_create().action = bpy.data.actions.new("A")
        fc = ob.animation_data.action.fcurves.new("location", index=index)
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
    convert = addon_module("convert")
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
    convert = addon_module("convert")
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
    convert = addon_module("convert")
    ob = bpy.data.objects.new("E", None)
    scene.collection.objects.link(ob)
    ob.animation_data_create().action = bpy.data.actions.new("A")
    fc = ob.animation_data.action.fcurves.new("location", index=2)
    frames = np.arange(1.0, 101.0)
    values = np.sin(frames / 7.0)
    convert.write_linear_keys(fc, frames, values)
    assert len(fc.keyframe_points) == 100
    assert all(k.interpolation == "LINEAR" for k in fc.keyframe_points)
    mid = [fc.evaluate(f + 0.5) for f in frames[:-1]]
    assert np.allclose(mid, 0.5 * (values[:-1] + values[1:]), rtol=0, atol=1e-6)
