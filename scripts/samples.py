"""The embedded sample set: a few small .blend files generated on demand.

Used by the demo and the tests (import it from a process that has bpy).
write_samples(folder) writes:
  objects_euler.blend     objects animated in XYZ and ZXY Euler, one through gimbal lock
  quaternion_keys.blend   quaternion animation whose neighbouring keys are antipodal
  armature.blend          a 3-bone chain, Euler and quaternion pose-bone animation
  rigid_bodies.blend      an open mesh (Suzanne) and a closed cube, both rigid bodies
"""

import math
from pathlib import Path

import blender_session
import bpy


def _key_euler(ob, frames_angles, order="XYZ", path_owner=None):
    target = path_owner or ob
    target.rotation_mode = order
    for frame, angles in frames_angles:
        target.rotation_euler = angles
        target.keyframe_insert("rotation_euler", frame=frame)


def _key_quat(target, frames_quats):
    target.rotation_mode = "QUATERNION"
    for frame, q in frames_quats:
        target.rotation_quaternion = q
        target.keyframe_insert("rotation_quaternion", frame=frame)


def _new_scene(frame_end=48):
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, frame_end
    return scene


def _save(folder: Path, name: str) -> Path:
    path = folder / name
    bpy.ops.wm.save_as_mainfile(filepath=str(path), check_existing=False)
    return path


def objects_euler(folder: Path) -> Path:
    scene = _new_scene()
    r = math.radians
    a = bpy.data.objects.new("Spinner", None)
    scene.collection.objects.link(a)
    _key_euler(a, [(1, (0, 0, 0)), (24, (r(30), r(45), r(200))), (48, (r(-20), r(10), r(400)))], "XYZ")
    a.location = (0, 0, 0)
    a.keyframe_insert("location", frame=1)
    a.location = (2, 1, 0)
    a.keyframe_insert("location", frame=48)
    b = bpy.data.objects.new("Gimbal", None)  # middle (Y) angle passes through 90 degrees
    scene.collection.objects.link(b)
    _key_euler(b, [(1, (r(10), r(60), r(5))), (24, (r(20), r(90), r(-15))), (48, (r(35), r(120), r(30)))], "XYZ")
    c = bpy.data.objects.new("ZXYRoller", None)
    scene.collection.objects.link(c)
    _key_euler(c, [(1, (0, 0, 0)), (30, (r(80), r(-30), r(135))), (48, (r(170), r(15), r(-60)))], "ZXY")
    return _save(folder, "objects_euler.blend")


def quaternion_keys(folder: Path) -> Path:
    scene = _new_scene()
    ob = bpy.data.objects.new("Flipper", None)
    scene.collection.objects.link(ob)
    h = math.sqrt(0.5)
    # Frame 24's key is the negative of a rotation near frame 1's: the curves take the long way round.
    _key_quat(ob, [(1, (1, 0, 0, 0)), (24, (-h, 0, 0, -h)), (48, (0.5, 0.5, 0.5, 0.5))])
    return _save(folder, "quaternion_keys.blend")


def armature(folder: Path) -> Path:
    scene = _new_scene()
    ob = blender_session.add_armature(scene, "Rig", [(f"Bone{i}", (0, 0, i), (0, 0, i + 1)) for i in range(3)],
                                      data_name="Chain", chain=True, connect=True)
    r = math.radians
    pb = ob.pose.bones
    _key_euler(ob, [(1, (0, 0, 0)), (24, (r(40), r(-25), r(70))), (48, (r(-10), r(85), r(-30)))], "XYZ", pb["Bone0"])
    _key_quat(pb["Bone1"], [(1, (1, 0, 0, 0)), (48, (math.cos(r(60)), math.sin(r(60)), 0, 0))])
    _key_euler(ob, [(1, (0, 0, 0)), (48, (r(20), r(30), r(-250)))], "YZX", pb["Bone2"])
    return _save(folder, "armature.blend")


def rigid_bodies(folder: Path) -> Path:
    _new_scene()
    bpy.ops.mesh.primitive_monkey_add(location=(0, 0, 3))
    bpy.ops.rigidbody.object_add()
    bpy.ops.mesh.primitive_cube_add(location=(3, 0, 3))
    bpy.ops.rigidbody.object_add()
    return _save(folder, "rigid_bodies.blend")


def write_samples(folder) -> list[Path]:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return [objects_euler(folder), quaternion_keys(folder), armature(folder), rigid_bodies(folder)]


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="Write the sample .blend files (run with a Python that has bpy: "
                                             ".venv/bin/python scripts/samples.py [FOLDER]).")
    ap.add_argument("folder", nargs="?", default="out/samples", help="where to write them (default out/samples)")
    for p in write_samples(ap.parse_args().folder):
        print(p)
