"""Bake Free Spin (issue 21): the baked motion, evaluated by Blender (frame_set, matrix_world), against
an independent oracle: SciPy's DOP853 on Euler's equations and the quaternion kinematics, with the
T-handle's inertia from the box formulas and the parallel-axis theorem (not from rotkit); the center
of mass moves linearly; origin elsewhere, a parent, every rotation mode, bad input; the overlay's
angular velocity on a baked spin; Spin Report's picture."""

import json
import math

import bmesh
import bpy
import numpy as np
import pytest
from conftest import addon_module, fcurves, operator_reports, select_only
from mathutils import Euler, Matrix
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

# The T-handle: a bar along x on top of a shaft along z, touching at z = 0.7 (two closed boxes, one mesh).
BOXES = (((2.0, 0.3, 0.3), (0.0, 0.0, 0.85)), ((0.3, 0.3, 1.4), (0.0, 0.0, 0.0)))
OFFSET = np.array([0.4, -0.3, 0.2])  # the mesh away from the object's origin


def t_handle_inertia(offset=OFFSET):
    """(center of mass, inertia tensor about it) in the object's axes, unit density: box formulas and
    the parallel-axis theorem."""
    parts = []
    for (a, b, c), center in BOXES:
        m = a * b * c
        parts.append((m, np.array(center) + offset, m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])))
    mass = sum(p[0] for p in parts)
    com = sum(p[0] * p[1] for p in parts) / mass
    inertia = np.zeros((3, 3))
    for m, c, j in parts:
        d = c - com
        inertia += j + m * (d @ d * np.eye(3) - np.outer(d, d))
    return com, inertia


def add_t_handle(scene, name="T", offset=OFFSET):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    for size, center in BOXES:
        m = Matrix.Translation(tuple(np.array(center) + offset)) @ Matrix.Diagonal((*size, 1.0))
        bmesh.ops.create_cube(bm, size=1.0, matrix=m)
    bm.to_mesh(mesh)
    bm.free()
    ob = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(ob)
    return ob


def world_matrix(ob) -> np.ndarray:
    bpy.context.view_layer.update()
    return np.array(ob.matrix_world, dtype=np.float64)  # float32 on 5.x: widened


def _hamilton(a, b):
    aw, av = a[0], a[1:]
    bw, bv = b[0], b[1:]
    return np.r_[aw * bw - av @ bv, aw * bv + bw * av + np.cross(av, bv)]


def oracle(w0_matrix, com_local, inertia, omega0, v0, times):
    """Expected matrix_world (N, 4, 4) at `times` (s) of an object whose world matrix at t = 0 is w0_matrix
    (rotation times a uniform scale): DOP853 (rtol 1e-12) on J w' = (J w) x w in the object's axes and
    q' = 1/2 q (0, w), the center of mass at c0 + v0 t."""
    lin = w0_matrix[:3, :3]
    s = abs(np.linalg.det(lin)) ** (1 / 3)
    r0 = lin / s
    q0 = np.roll(Rotation.from_matrix(r0).as_quat(), 1)
    wb0 = r0.T @ omega0
    jinv = np.linalg.inv(inertia)

    def f(t, y):
        w, q = y[:3], y[3:]
        return np.r_[jinv @ np.cross(inertia @ w, w), 0.5 * _hamilton(q, np.r_[0.0, w])]

    sol = solve_ivp(f, (0.0, times[-1]), np.r_[wb0, q0], method="DOP853", rtol=1e-12, atol=1e-12, t_eval=times)
    c0 = (w0_matrix @ np.r_[com_local, 1.0])[:3]
    out = np.tile(np.eye(4), (len(times), 1, 1))
    for i, t in enumerate(times):
        q = sol.y[3:, i] / np.linalg.norm(sol.y[3:, i])
        r = Rotation.from_quat(np.roll(q, -1)).as_matrix()
        out[i, :3, :3] = s * r
        out[i, :3, 3] = c0 + v0 * t - s * r @ com_local
    return out


def evaluated(scene, ob, frames):
    out = []
    for f in frames:
        scene.frame_set(int(f))
        out.append(world_matrix(ob))
    return np.array(out)


def bake(ob, **kw):
    select_only(ob)
    kw.setdefault("frame_start", 1)
    return operator_reports(bpy.ops.object.rotkit_bake_free_spin, **kw)


def assert_matches(got, want, size=2.0, tol=2e-5):
    rot_err = np.abs(got[:, :3, :3] - want[:, :3, :3]).max()
    pos_err = np.abs(got[:, :3, 3] - want[:, :3, 3]).max()
    assert rot_err < tol and pos_err < tol * size, (rot_err, pos_err)


def test_t_handle_flips_as_the_oracle_says(scene):
    """The Dzhanibekov effect: spun about its intermediate axis (x), the T-handle turns over; every
    frame's matrix_world matches DOP853's, and the center of mass moves in a straight line."""
    ob = add_t_handle(scene)
    ob.location = (1.0, 2.0, 3.0)
    ob.rotation_euler = (0.3, -0.2, 0.5)
    scene.render.fps = 24
    com, inertia = t_handle_inertia()
    assert np.argsort(np.diag(inertia))[1] == 0  # x is the intermediate axis
    w0 = world_matrix(ob)
    omega = w0[:3, :3] @ np.array([6.0, 0.0, 0.3])  # world axes
    v = np.array([0.5, -0.25, 1.0])
    result, out = bake(ob, source="WORLD", angular_velocity=omega, linear_velocity=v, frame_end=97, substeps=4)
    assert result == {"FINISHED"}, out
    assert "intermediate axis" in out
    frames = np.arange(1, 98)
    got = evaluated(scene, ob, frames)
    want = oracle(w0, com, inertia, omega, v, (frames - 1) / 24.0)
    assert_matches(got, want)
    # The center of mass moves linearly (from Blender's own matrices).
    c = np.einsum("fij,j->fi", got, np.r_[com, 1.0])[:, :3]
    assert np.abs(c - (c[0] + np.outer((frames - 1) / 24.0, v))).max() < 2e-5
    assert np.allclose(c[0], (w0 @ np.r_[com, 1.0])[:3], atol=1e-6)  # about the center of mass, not the origin
    # The handle's x axis turns over against the (fixed) angular momentum.
    lhat = w0[:3, :3] @ inertia @ np.array([6.0, 0.0, 0.3])
    lhat /= np.linalg.norm(lhat)
    along = np.einsum("fi,i->f", got[:, :3, 0], lhat)
    assert along[0] > 0.99 and along.min() < -0.9, along.min()
    # Keys on every frame, in bulk: 3 location and 3 Euler curves with one key a frame.
    curves = {(fc.data_path, fc.array_index): len(fc.keyframe_points) for fc in fcurves(ob)}
    assert curves == {(p, i): 97 for p in ("location", "rotation_euler") for i in range(3)}


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE", "XYZ", "ZXY", "YZX"])
def test_each_rotation_mode_with_continuity(scene, mode):
    ob = add_t_handle(scene)
    ob.rotation_mode = mode
    ob.rotation_euler = (2.5, 0.4, -2.9)
    ob.rotation_quaternion = (0.2, 0.9, -0.3, 0.2)
    ob.rotation_axis_angle = (2.8, 0.3, -0.9, 0.2)
    ob.location = (0.5, 0.0, -1.0)
    com, inertia = t_handle_inertia()
    w0 = world_matrix(ob)
    omega = np.array([7.0, -3.0, 9.0])
    result, out = bake(ob, angular_velocity=omega, frame_end=49, substeps=8, method="RK4")
    assert result == {"FINISHED"}, out
    frames = np.arange(1, 50)
    assert_matches(evaluated(scene, ob, frames), oracle(w0, com, inertia, omega, np.zeros(3), (frames - 1) / 24.0),
                   tol=5e-5)
    prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(mode, "rotation_euler")
    vals = np.array([[fc.evaluate(f) for f in frames] for fc in sorted(
        (fc for fc in fcurves(ob) if fc.data_path == prop), key=lambda fc: fc.array_index)])
    if mode == "QUATERNION":
        assert np.all(np.einsum("if,if->f", vals[:, 1:], vals[:, :-1]) > 0)  # one hemisphere frame to frame
    elif mode == "AXIS_ANGLE":
        assert np.all(np.einsum("if,if->f", vals[1:, 1:], vals[1:, :-1]) > 0)  # no axis flips
        assert np.abs(np.diff(vals[0])).max() < 1.0
    else:
        # Unwrapped: each frame the set of angles closest to the previous frame's (mathutils' compatible Euler).
        for f in range(1, len(frames)):
            e = Euler(vals[:, f], mode).to_matrix().to_euler(mode, Euler(vals[:, f - 1], mode))
            assert np.allclose(np.array(e), vals[:, f], atol=2e-3), (f, np.array(e), vals[:, f])
        assert np.abs(vals).max() > 1.5 * math.pi  # (past a half turn: there was something to unwrap)
    # It starts from the object's own channels (the same values, not another set for that rotation).
    start = {"QUATERNION": (0.2, 0.9, -0.3, 0.2), "AXIS_ANGLE": (2.8, 0.3, -0.9, 0.2)}.get(mode, (2.5, 0.4, -2.9))
    v0 = np.array(start)
    if mode == "QUATERNION":
        v0 = v0 / np.linalg.norm(v0)
    if mode == "AXIS_ANGLE":
        v0[1:] /= np.linalg.norm(v0[1:])
    assert np.allclose(vals[:, 0], v0, atol=1e-5), (vals[:, 0], v0)


def test_parented_origin_elsewhere_local_axes(scene):
    """Under a rotated, uniformly scaled, moved parent (with a parent inverse): the world motion is the
    free spin of the world solid; the angular velocity entered in the object's own axes."""
    parent = bpy.data.objects.new("Parent", None)
    scene.collection.objects.link(parent)
    parent.location = (3.0, -1.0, 2.0)
    parent.rotation_euler = (0.7, 0.1, -1.2)
    parent.scale = (2.0, 2.0, 2.0)
    ob = add_t_handle(scene)
    ob.parent = parent
    ob.matrix_parent_inverse = Matrix.Translation((0.5, 0.2, -0.1)) @ Matrix.Rotation(0.4, 4, "Y")
    ob.location = (0.2, 0.3, 0.4)
    ob.rotation_euler = (0.0, 0.5, 1.0)
    ob.delta_location = (0.1, -0.2, 0.3)  # static deltas stay under the baked channels
    ob.delta_rotation_euler = (0.3, 0.0, -0.2)
    bpy.context.view_layer.update()
    com, inertia = t_handle_inertia()
    w0 = world_matrix(ob)
    omega_local = np.array([0.5, 5.0, 1.0])
    v = np.array([0.0, 1.0, -2.0])
    result, out = bake(ob, source="LOCAL", angular_velocity=omega_local, linear_velocity=v, frame_end=37)
    assert result == {"FINISHED"}, out
    r0 = w0[:3, :3] / 2.0
    frames = np.arange(1, 38)
    assert_matches(evaluated(scene, ob, frames), oracle(w0, com, inertia, r0 @ omega_local, v, (frames - 1) / 24.0),
                   size=4.0)


def test_initial_velocity_from_animation(scene):
    """From Animation: the object turns at a known rate about z (linear keys) and moves; the bake from
    frame 11 continues with that angular velocity and its center of mass's velocity, keys before it kept."""
    ob = add_t_handle(scene)
    rate, speed = 3.0, np.array([0.6, 0.0, -0.3])  # rad/s about z through the origin; the origin's velocity
    for frame in (1, 21):
        t = (frame - 1) / 24.0
        ob.rotation_euler = (0.0, 0.0, rate * t)
        ob.location = tuple(speed * t)
        ob.keyframe_insert("rotation_euler", frame=frame)
        ob.keyframe_insert("location", frame=frame)
    for fc in fcurves(ob):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    com, inertia = t_handle_inertia()
    scene.frame_set(11)
    w0 = world_matrix(ob)
    omega = np.array([0.0, 0.0, rate])
    v_com = speed + np.cross(omega, w0[:3, :3] @ com)
    result, out = bake(ob, source="ANIMATION", frame_start=11, frame_end=41)
    assert result == {"FINISHED"}, out
    frames = np.arange(11, 42)
    assert_matches(evaluated(scene, ob, frames), oracle(w0, com, inertia, omega, v_com, (frames - 11) / 24.0),
                   tol=5e-5)
    scene.frame_set(6)  # before the bake: the original animation
    assert abs(ob.rotation_euler.z - rate * 5 / 24.0) < 1e-5


def _state(ob):
    return (tuple(ob.location), tuple(ob.rotation_euler), ob.animation_data is not None and
            len(fcurves(ob) or ()))


def test_bad_input_is_named_and_changes_nothing(scene):
    good = add_t_handle(scene, "Good")
    cases = []
    plane = bpy.data.objects.new("OpenPlane", bpy.data.meshes.new("OpenPlane"))
    plane.data.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [], [(0, 1, 2, 3)])
    cases.append((plane, "OpenPlane: ", "closed mesh"))
    dots = bpy.data.objects.new("Dots", bpy.data.meshes.new("Dots"))
    dots.data.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [])
    cases.append((dots, "Dots: ", "no faces"))
    flat = bpy.data.objects.new("Flat", bpy.data.meshes.new("Flat"))  # closed, but encloses nothing
    flat.data.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [], [(0, 1, 2, 3), (3, 2, 1, 0)])
    cases.append((flat, "Flat: ", "mass"))
    for ob, *_ in cases:
        scene.collection.objects.link(ob)
    spun = add_t_handle(scene, "UnderSpinner")
    spinner = bpy.data.objects.new("Spinner", None)
    scene.collection.objects.link(spinner)
    spinner.keyframe_insert("rotation_euler", frame=1)
    spun.parent = spinner
    cases.append((spun, "UnderSpinner: ", "parent Spinner is animated"))
    squashed = add_t_handle(scene, "Squashed")
    squash = bpy.data.objects.new("Squash", None)
    scene.collection.objects.link(squash)
    squash.scale = (1.0, 2.0, 1.0)
    squashed.parent = squash
    cases.append((squashed, "Squashed: ", "non-uniform scale"))
    locked = add_t_handle(scene, "Locked")
    locked.lock_rotation[1] = True
    cases.append((locked, "Locked: ", "locked"))
    for ob, name, problem in cases:
        before = _state(good), _state(ob)
        select_only(good, ob)
        result, out = operator_reports(bpy.ops.object.rotkit_bake_free_spin, frame_start=1, frame_end=10)
        assert result == {"ERROR"} or "CANCELLED" in result, out
        assert name in out and problem in out, out
        assert "Nothing was changed" in out
        assert (_state(good), _state(ob)) == before  # neither the bad one nor the good one was keyed
    result, out = bake(good, frame_start=10, frame_end=10)
    assert "frame range" in out and not fcurves(good)


def test_menu_entries():
    """Both operators are in Object > Animation."""
    funcs = bpy.types.VIEW3D_MT_object_animation._dyn_ui_initialize()
    assert any(getattr(f, "__module__", "").endswith("features.spin.operators") for f in funcs)


def test_poll_messages(scene):
    op = bpy.ops.object.rotkit_bake_free_spin
    assert not op.poll()
    empty = bpy.data.objects.new("Empty", None)
    scene.collection.objects.link(empty)
    select_only(empty)
    assert not op.poll()
    ob = add_t_handle(scene)
    select_only(ob)
    assert op.poll()
    assert not bpy.ops.object.rotkit_spin_report.poll()  # nothing baked yet
    bake(ob, frame_end=5)
    assert bpy.ops.object.rotkit_spin_report.poll()


def test_overlay_follows_a_baked_spin(scene):
    """The angular-velocity overlay on a baked spin shows the integrated omega (world axes) at the frame."""
    ob = add_t_handle(scene)
    scene.render.fps = 30
    omega = np.array([6.0, 0.0, 0.5])
    result, out = bake(ob, angular_velocity=omega, frame_end=61, substeps=8)
    assert result == {"FINISHED"}, out
    s = scene.rotkit_overlay
    s.enabled = True
    for layer in ("object_triads", "bone_triads", "tangent_frames", "limit_frames", "principal_boxes"):
        setattr(s, layer, False)
    s.angular_velocity = True
    s.velocity_scale = 0.1
    com, inertia = t_handle_inertia()
    cache = addon_module("features.overlay.cache")
    checked = 0
    for frame in (20, 40, 55):
        scene.frame_set(frame)
        e = cache.CACHE.entries.get((ob.session_uid, "angular_velocity"))
        assert e is not None
        shaft = (e.positions[1] - e.positions[0]).astype(np.float64) / 0.1
        # The oracle's omega at that frame: its body spin carried to world axes.
        m = oracle(np.eye(4), com, inertia, omega, np.zeros(3), np.array([0.0, (frame - 1) / 30.0]))
        want = m[1, :3, :3] @ _body_omega(inertia, omega, (frame - 1) / 30.0)
        # The overlay differentiates linear keys half a frame either side: a frame's chord of the spin.
        assert np.linalg.norm(shaft - want) < 0.02 * np.linalg.norm(want), (frame, shaft, want)
        checked += 1
    assert checked == 3


def _body_omega(inertia, omega0, t):
    jinv = np.linalg.inv(inertia)
    sol = solve_ivp(lambda _t, w: jinv @ np.cross(inertia @ w, w), (0.0, max(t, 1e-9)), omega0, method="DOP853",
                    rtol=1e-12, atol=1e-12)
    return sol.y[:, -1]


def test_spin_report_writes_the_picture(scene, tmp_path):
    ob = add_t_handle(scene)
    bake(ob, angular_velocity=(6.0, 0.0, 0.3), frame_end=49)
    record = json.loads(ob["rotkit_free_spin"])
    _, inertia = t_handle_inertia()
    assert np.allclose(sorted(record["moments"]), sorted(np.linalg.eigvalsh(inertia)), rtol=1e-6)
    path = tmp_path / "report.png"
    result, out = operator_reports(bpy.ops.object.rotkit_spin_report, filepath=str(path))
    try:
        import matplotlib  # noqa: F401
    except ImportError:  # this Blender's Python has no matplotlib: the report says so and writes nothing
        assert "matplotlib" in out and not path.exists()
        return
    assert result == {"FINISHED"}, out
    img = bpy.data.images.load(str(path))
    assert img.size[0] > 1000 and img.size[1] > 400
    for m in ("euler", "rk4", "implicit", "exact"):
        assert m in out
