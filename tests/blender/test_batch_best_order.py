"""scripts/batch convert-rotation --to best: every object and pose bone ends in the Euler order whose middle
angle stays farthest from +-90 degrees over its animation, checked against SciPy's Euler angles of the
motion as Blender evaluates it (frame_set), and the motion is kept."""

import json
import os
import subprocess

import blender_session
import bpy
import numpy as np
from conftest import ROOT, rotation_angle
from scipy.spatial.transform import Rotation

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
FRAMES = range(1, 41)


def keyed(owner, keys):
    """Key owner's rotation_euler (mode XYZ) at (frame, degrees (x, y, z))."""
    owner.rotation_mode = "XYZ"
    for f, deg in keys:
        owner.rotation_euler = np.radians(deg)
        owner.keyframe_insert("rotation_euler", frame=f)


def motions(scene, owners):
    """{name: (F, 4) [w, x, y, z]} of each owner's matrix_basis at FRAMES, by Blender's evaluation."""
    out = {name: [] for name in owners}
    for f in FRAMES:
        scene.frame_set(f)
        for name, get in owners.items():
            out[name].append(np.array(get().matrix_basis.to_quaternion(), dtype=np.float64))
    return {name: np.array(v) for name, v in out.items()}


def scipy_best(q):
    """The order with the largest smallest margin (90 deg - |middle angle|) over the motion q (F, 4), and
    the margins of all six (degrees): SciPy's extrinsic lower-case sequences are Blender's orders."""
    r = Rotation.from_quat(np.roll(q, -1, axis=1))
    margins = {o: float(np.min(90.0 - np.abs(r.as_euler(o.lower(), degrees=True)[:, 1]))) for o in ORDERS}
    return max(margins, key=margins.get), margins


def test_batch_convert_rotation_to_best_order(scene, tmp_path):
    # Two motions through large Y angles (bad for XYZ) whose best orders differ, and one best left in XYZ;
    # SciPy's margins say which by several degrees.
    a = bpy.data.objects.new("PitchUp", None)
    b = bpy.data.objects.new("Roller", None)
    for ob in (a, b):
        scene.collection.objects.link(ob)
    keyed(a, [(1, (10, 0, 5)), (20, (25, 84, -10)), (40, (5, 30, 20))])
    keyed(b, [(1, (60, 0, 0)), (20, (80, 70, 10)), (40, (10, 60, -40))])
    rig = blender_session.add_armature(scene, "Rig", [("Arm", (0, 0, 0), (0, 0, 1))])
    keyed(rig.pose.bones["Arm"], [(1, (5, 5, 0)), (20, (20, -10, 87)), (40, (-30, 10, 140))])
    owners = {"PitchUp": lambda: bpy.data.objects["PitchUp"], "Roller": lambda: bpy.data.objects["Roller"],
              "Arm": lambda: bpy.data.objects["Rig"].pose.bones["Arm"]}
    before = motions(scene, owners)
    expected = {}
    for name, q in before.items():
        best, margins = scipy_best(q)
        second = sorted(margins.values())[-2]
        assert margins[best] - second > 2.0, (name, margins)  # the test means one order, not a tie
        expected[name] = best
    assert len(set(expected.values())) == 3, expected  # three orders, one of them XYZ (kept)
    src = tmp_path / "in" / "best.blend"
    src.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(src), check_existing=False)
    r = subprocess.run([str(ROOT / "scripts" / "batch"), "convert-rotation", str(src), "--to", "best", "-o",
                        str(tmp_path / "out")], capture_output=True, text=True,
                       env={**os.environ, "ROTKIT_BATCH_USER_DIR": str(tmp_path / "user")})
    assert r.returncode == 0, r.stdout + r.stderr
    record = json.loads((tmp_path / "out" / "best.blend.convert-rotation.json").read_text())
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "out" / "best.blend"))
    scene = bpy.context.scene
    got = {name: get().rotation_mode for name, get in owners.items()}
    assert got == expected
    orders = record["result"]["orders"]
    for name, order in expected.items():
        labels = [label for label in orders if label.split(":")[-1].strip().strip('"[]').endswith(name)]
        assert [orders[label] for label in labels] == [order], (name, orders)
    after = motions(scene, owners)
    for name in owners:
        assert max(rotation_angle(p, q) for p, q in zip(before[name], after[name], strict=True)) < 1e-5, name


def test_best_order_refuses_all_actions(tmp_path):
    r = subprocess.run([str(ROOT / "scripts" / "batch"), "convert-rotation", str(tmp_path), "--to", "best",
                        "--all-actions", "-o", str(tmp_path / "out")], capture_output=True, text=True,
                       env={**os.environ, "ROTKIT_BATCH_USER_DIR": str(tmp_path / "user")})
    assert r.returncode != 0
    assert "--to best" in r.stderr + r.stdout
