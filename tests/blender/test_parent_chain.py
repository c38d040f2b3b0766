"""Parent matrices from the parent chain's F-curves in bulk (blender/parent_chain.py), checked
against Blender's own evaluation: scene.frame_set + parent.matrix_world @ matrix_parent_inverse at
every frame and sub-frame; Blender's Matrix.LocRotScale / decompose for the stacked composition;
and the cases that must fall back to frame_set do (and still match).
"""

import bpy
import numpy as np
import pytest
from conftest import addon_module, fcurves, operator_reports, select_only
from mathutils import Matrix, Quaternion, Vector

MODES = ("QUATERNION", "AXIS_ANGLE", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
HANDLES = ("FREE", "ALIGNED", "VECTOR", "AUTO", "AUTO_CLAMPED")
FRAMES = np.r_[np.arange(-3.0, 44.0), np.linspace(0.1, 40.9, 37)]  # before / after the keys, sub-frames


def chain_io():
    return addon_module("blender.parent_chain")


def random_affine(rng, uniform=False) -> Matrix:
    """A parent inverse with rotation, non-uniform (or uniform) scale and translation."""
    q = Quaternion(rng.normal(size=4)).normalized()
    scale = np.full(3, rng.uniform(0.5, 1.6)) if uniform else rng.uniform(0.5, 1.6, size=3)
    return Matrix.LocRotScale(Vector(rng.normal(size=3)), q, Vector(scale))


def key_randomly(ob, rng, mode: str, uniform=False) -> None:
    """Random keys on location, rotation (mode's channels, an unnormalized quaternion too), scale
    (non-uniform) and a delta, with mixed interpolations and handle types and moved handles."""
    ob.rotation_mode = mode
    rot = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(mode, "rotation_euler")
    for f in (1, 9, 17, 30, 40):
        ob.location = rng.normal(size=3)
        if mode == "QUATERNION":
            ob.rotation_quaternion = rng.normal(size=4) * rng.uniform(0.5, 2.0)
        elif mode == "AXIS_ANGLE":
            ob.rotation_axis_angle = (rng.uniform(-3, 3), *rng.normal(size=3))
        else:
            ob.rotation_euler = rng.uniform(-3, 3, size=3)
        ob.scale = np.full(3, rng.uniform(0.5, 1.8)) if uniform else rng.uniform(0.5, 1.8, size=3)
        ob.delta_location = rng.normal(size=3) * 0.3
        for prop in ("location", rot, "scale", "delta_location"):
            ob.keyframe_insert(prop, frame=f)
    ob.delta_scale = np.full(3, 1.2) if uniform else rng.uniform(0.7, 1.3, size=3)  # static deltas on top
    if mode == "QUATERNION":
        ob.delta_rotation_quaternion = Quaternion(rng.normal(size=4)).normalized()
    else:
        ob.delta_rotation_euler = rng.uniform(-1, 1, size=3)  # (ignored in AXIS_ANGLE, as Blender does)
    for i, fc in enumerate(fcurves(ob)):
        if uniform and fc.data_path == "scale":
            continue  # the same curve on every axis keeps the scale uniform between keys
        for j, kp in enumerate(fc.keyframe_points):
            kp.interpolation = ("BEZIER", "BEZIER", "LINEAR", "CONSTANT")[(i + j) % 4]
            kp.handle_left_type = kp.handle_right_type = HANDLES[(i + 2 * j) % len(HANDLES)]
        fc.update()
        for kp in fc.keyframe_points:
            if kp.handle_left_type == "FREE":  # long, lopsided handles: the cubic must be solved for x
                kp.handle_left = (kp.co.x - rng.uniform(0.5, 6.0), kp.co.y + rng.normal())
                kp.handle_right = (kp.co.x + rng.uniform(0.5, 6.0), kp.co.y + rng.normal())


def make_chain(scene, rng, modes, uniform=False):
    """Three animated empties, each the parent of the next with a parent inverse, and a child of the
    last. uniform: uniform scales only (world matrices without shear)."""
    parent = None
    for level, mode in enumerate(modes):
        ob = bpy.data.objects.new(f"P{level}", None)
        scene.collection.objects.link(ob)
        ob.parent = parent
        if parent is not None:
            ob.matrix_parent_inverse = random_affine(rng, uniform)
        key_randomly(ob, rng, mode, uniform)
        parent = ob
    child = bpy.data.objects.new("Child", None)
    scene.collection.objects.link(child)
    child.parent = parent
    child.matrix_parent_inverse = random_affine(rng, uniform)
    bpy.context.view_layer.update()
    return child


def blender_parent_matrices(scene, ob, frames) -> np.ndarray:
    """Blender's own: frame_set at each (sub-)frame, parent.matrix_world @ matrix_parent_inverse."""
    out = []
    for f in frames:
        whole = int(np.floor(f))
        scene.frame_set(whole, subframe=float(f - whole))
        out.append(np.array(ob.parent.matrix_world @ ob.matrix_parent_inverse, dtype=np.float64))
    scene.frame_set(1)
    return np.array(out)


def worst(got, want) -> float:
    """Largest difference relative to the matrices' size (float32-level expected)."""
    return float(np.abs(got - want).max() / max(1.0, np.abs(want).max()))


@pytest.mark.parametrize("shift", range(len(MODES)))
def test_bulk_parent_chain_matches_frame_set(scene, shift):
    rng = np.random.default_rng(100 + shift)
    modes = [MODES[(shift + k) % len(MODES)] for k in range(3)]
    child = make_chain(scene, rng, modes)
    assert chain_io().why_frame_set(child) == ""
    got, why = chain_io().parent_matrices(child, FRAMES)
    assert why == ""
    want = blender_parent_matrices(scene, child, FRAMES)
    err = worst(got, want)
    print(f"{modes}: worst relative |bulk - frame_set| = {err:.2e}")
    assert err < 2e-5, (modes, err)


def test_channel_values_are_fcurve_evaluate(scene):
    """Each parent's channels, as the bulk path evaluates them, against FCurve.evaluate at every frame
    and sub-frame (the Bezier cubic solved for its parameter, as Blender does): float32-level."""
    rng = np.random.default_rng(21)
    make_chain(scene, rng, ("QUATERNION", "XZY", "AXIS_ANGLE"))
    n = 0
    for name in ("P0", "P1", "P2"):
        ob = bpy.data.objects[name]
        channels = chain_io()._Channels(ob)
        for fc in fcurves(ob):
            got = channels.values(fc.data_path, FRAMES)[fc.array_index]
            want = np.array([fc.evaluate(f) for f in FRAMES])
            assert np.abs(got - want).max() <= 2e-6 * max(1.0, np.abs(want).max()), (name, fc.data_path)
            n += 1
    assert n == 13 + 12 + 13  # location, rotation (4 or 3 components), scale, delta_location on each


def test_curves_with_modifiers_and_easing_are_evaluated_exactly(scene):
    """Curves the native sampler does not cover (a Noise modifier, Elastic easing, a curve of a
    Generator only) go through FCurve.evaluate: still no frame change, still Blender's values."""
    rng = np.random.default_rng(5)
    child = make_chain(scene, rng, ("XYZ", "QUATERNION", "ZXY"))
    p1 = bpy.data.objects["P1"]
    curves = list(fcurves(p1))
    curves[0].modifiers.new("NOISE").strength = 2.0
    for kp in curves[1].keyframe_points:
        kp.interpolation, kp.easing = "ELASTIC", "EASE_IN_OUT"
    gen = addon_module("blender.action_api").ensure_fcurve(bpy.data.objects["P0"], "delta_location", 2)
    while len(gen.keyframe_points):
        gen.keyframe_points.remove(gen.keyframe_points[0])
    gen.modifiers.new("GENERATOR").coefficients = (0.5, 0.1)
    got, why = chain_io().parent_matrices(child, FRAMES)
    assert why == ""
    err = worst(got, blender_parent_matrices(scene, child, FRAMES))
    assert err < 2e-5, err


def test_muted_curves_are_left_out(scene):
    rng = np.random.default_rng(6)
    child = make_chain(scene, rng, ("YXZ", "AXIS_ANGLE", "XYZ"))
    curves = list(fcurves(bpy.data.objects["P2"]))
    curves[0].mute = curves[4].mute = True
    got, why = chain_io().parent_matrices(child, FRAMES)
    assert why == ""
    assert worst(got, blender_parent_matrices(scene, child, FRAMES)) < 2e-5


def test_decompose_and_compose_are_blenders(scene):
    """core.parent_chain.decompose / compose against mathutils' Matrix.decompose / LocRotScale, on
    rotations, non-uniform and mirroring scales and sheared matrices (a rotated child of a
    non-uniformly scaled parent)."""
    pc = addon_module("core.parent_chain")
    rng = np.random.default_rng(9)
    mats = []
    for i in range(300):
        m = np.array(random_affine(rng)) @ np.array(random_affine(rng))  # sheared
        if i % 3 == 0:
            m = m @ np.diag([-1.0, 1.0, 1.0, 1.0])  # mirrored
        if i % 7 == 0:
            m[:3, :3] = np.array(Quaternion(rng.normal(size=4)).normalized().to_matrix())  # plain rotation
            if i % 2:
                m[:3, :3] = m[:3, :3] @ np.diag([-1.0, -1.0, 1.0])  # an exact half turn's neighbourhood
        mats.append(m)
    mats = np.array(mats)
    loc, q, s = pc.decompose(mats)
    for i, m in enumerate(mats):
        t_b, q_b, s_b = Matrix(m.tolist()).decompose()
        assert np.abs(loc[:, i] - np.array(t_b)).max() < 1e-5
        assert np.abs(s[:, i] - np.array(s_b)).max() < 1e-5
        assert np.abs(q[i] - np.array(q_b)).max() < 1e-5, (i, q[i], q_b)  # the same sign too (w >= 0)
    lq = np.array(Quaternion(rng.normal(size=4)).normalized())
    pm = np.array(random_affine(rng))
    got = pc.compose(pm, loc[:, :5] * 0.5, np.tile(lq, (5, 1)), np.abs(s[:, :5]))
    for i in range(5):
        want = Matrix(pm.tolist()) @ Matrix.LocRotScale(Vector(loc[:, i] * 0.5), Quaternion(lq),
                                                        Vector(np.abs(s[:, i])))
        assert np.abs(got[i] - np.array(want)).max() < 1e-5


def _constraint(ob):
    ob.constraints.new("COPY_LOCATION").target = bpy.data.objects["P0"]


def _driver(ob):
    fc = ob.driver_add("location", 1)
    fc.driver.expression = "frame * 0.1"


def _nla(ob):
    track = ob.animation_data.nla_tracks.new()
    other = bpy.data.actions.new("Other")
    strip = track.strips.new("S", 1, other)
    strip.blend_type = "ADD"


def _influence(ob):
    ob.animation_data.action_influence = 0.5


def _bone_parent(ob):
    arm = bpy.data.objects.new("Arm", bpy.data.armatures.new("Arm"))
    bpy.context.scene.collection.objects.link(arm)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode="EDIT")
    eb = arm.data.edit_bones.new("B")
    eb.head, eb.tail = (0, 0, 0), (0, 0, 1)
    bpy.ops.object.mode_set(mode="OBJECT")
    ob.parent = arm
    ob.parent_type = "BONE"
    ob.parent_bone = "B"
    arm.pose.bones["B"].rotation_mode = "XYZ"
    for f, a in ((1, 0.0), (40, 2.0)):
        arm.pose.bones["B"].rotation_euler = (a, 0.0, a * 0.5)
        arm.pose.bones["B"].keyframe_insert("rotation_euler", frame=f)


def _muted_group(ob):
    fc = addon_module("blender.action_api").ensure_fcurve(ob, "delta_scale", 0, group="Muted")
    fc.keyframe_points.insert(1, 1.0)
    fc.keyframe_points.insert(30, 2.0)
    fc.group.mute = True


def _time_remap(ob):
    bpy.context.scene.render.frame_map_new = 200


FALLBACKS = {"constraints": (_constraint, "has constraints"), "driver": (_driver, "drivers"),
             "nla": (_nla, "NLA"), "influence": (_influence, "blended"), "bone": (_bone_parent, "bone"),
             "muted group": (_muted_group, "muted group"),
             "time": (_time_remap, "remaps time")}


@pytest.mark.parametrize("case", sorted(FALLBACKS))
def test_fallback_cases_use_frame_set(scene, case):
    """Constraints, drivers, NLA, a blended action, a bone parent, a muted channel group, time
    remapping: frame_set, and the result is still Blender's."""
    rng = np.random.default_rng(3)
    child = make_chain(scene, rng, ("XYZ", "QUATERNION", "ZYX"))
    make, words = FALLBACKS[case]
    make(bpy.data.objects["P1"])
    bpy.context.view_layer.update()
    why = chain_io().why_frame_set(child)
    assert words in why, why
    frames = FRAMES[::4]
    got, used = chain_io().parent_matrices(child, frames)
    assert used == why
    assert worst(got, blender_parent_matrices(scene, child, frames)) < 1e-6


def test_bulk_would_differ_where_it_falls_back(scene):
    """The fallback is needed: with a constraint on a parent the F-curves alone give another motion
    (so a test of the frame_set cases would fail if the bulk path were taken)."""
    rng = np.random.default_rng(3)
    child = make_chain(scene, rng, ("XYZ", "QUATERNION", "ZYX"))
    _constraint(bpy.data.objects["P1"])
    bpy.context.view_layer.update()
    cache = {}
    bulk = chain_io()._world_bulk(child.parent, FRAMES[::4], cache) @ np.array(child.matrix_parent_inverse)
    assert worst(bulk, blender_parent_matrices(scene, child, FRAMES[::4])) > 1e-2


def _bake_scene(scene, rng, n=3):
    scene.frame_start, scene.frame_end = 1, 40
    # Uniform scales: under a non-uniformly scaled parent a rotating child's world matrix shears,
    # which no world-space channels (location, rotation, scale) hold.
    child = make_chain(scene, rng, ("ZXY", "AXIS_ANGLE", "QUATERNION"), uniform=True)
    kids = [child]
    for i in range(n - 1):
        ob = bpy.data.objects.new(f"Kid{i}", None)
        scene.collection.objects.link(ob)
        ob.parent, ob.matrix_parent_inverse = child.parent, random_affine(rng, uniform=True)
        kids.append(ob)
    for ob in kids:
        ob.rotation_mode = "XYZ"
        for f in (1, 21, 40):
            ob.location, ob.rotation_euler = rng.normal(size=3), rng.uniform(-1, 1, size=3)
            ob.keyframe_insert("location", frame=f)
            ob.keyframe_insert("rotation_euler", frame=f)
            ob.keyframe_insert("scale", frame=f)
    bpy.context.view_layer.update()
    return kids


def _world_key_poses(scene, obs, frames):
    out = {}
    for f in frames:
        scene.frame_set(f)
        out[f] = [ob.matrix_world.copy() for ob in obs]
    return out


@pytest.mark.parametrize("constrained", [False, True])
def test_world_bake_reports_how_parents_were_read(scene, constrained):
    """The operator's info names the way the parent matrices were read; the baked world poses keep
    the key poses (Blender's matrix_world at the keys) either way."""
    rng = np.random.default_rng(11)
    kids = _bake_scene(scene, rng)
    if constrained:
        _constraint(bpy.data.objects["P2"])
        bpy.context.view_layer.update()
    before = _world_key_poses(scene, kids, (1, 21, 40))
    select_only(*kids)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, space="WORLD")
    assert result == {"FINISHED"}, out
    if constrained:
        assert "frame_set: P2 has constraints" in out, out
    else:
        assert "parents evaluated from their F-curves" in out and "frame_set" not in out, out
    after = _world_key_poses(scene, kids, (1, 21, 40))
    for f in before:
        for a, b in zip(before[f], after[f], strict=True):
            assert np.abs(np.array(a) - np.array(b)).max() < 1e-4
