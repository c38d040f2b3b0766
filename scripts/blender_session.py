"""Start headless Blender (the bpy module) with the built extension installed.

    import blender_session
    bpy, module = blender_session.start("out/bench/blender-user")

Sets BLENDER_USER_RESOURCES to a fresh folder *before* importing bpy,
installs dist/rotation_toolkit-*.zip with Blender's own extension installer
and enables it. Used by the demo and the benchmarks; add_armature builds the
test rigs of the samples, the benchmarks and the Blender tests.
"""

import contextlib
import glob
import io
import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODULE = "bl_ext.user_default.rotation_toolkit"


def start(user_dir, fresh: bool = True):
    user_dir = Path(user_dir).resolve()
    if "bpy" in sys.modules:
        raise RuntimeError("blender_session.start must run before anything imports bpy")
    if fresh:
        shutil.rmtree(user_dir, ignore_errors=True)
    user_dir.mkdir(parents=True, exist_ok=True)
    os.environ["BLENDER_USER_RESOURCES"] = str(user_dir)
    import bpy

    zips = sorted(glob.glob(str(ROOT / "dist" / "rotation_toolkit-*.zip")))
    if not zips:
        sys.exit("no extension zip in dist/: run scripts/build")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        bpy.ops.extensions.package_install_files(filepath=zips[-1], repo="user_default", enable_on_install=True)
    if MODULE not in bpy.context.preferences.addons:
        sys.exit(f"installing {zips[-1]} failed:\n{buf.getvalue()}")
    import importlib

    return bpy, importlib.import_module(MODULE)


def select_pose_bones(rig) -> None:
    """Make rig the only selected, active object, in Pose Mode with all its bones selected."""
    import bpy

    for ob in bpy.context.view_layer.objects:
        ob.select_set(False)
    rig.select_set(True)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="POSE")
    for pb in rig.pose.bones:
        if hasattr(pb, "select"):  # 5.0+: PoseBone.select (Bone.select is gone)
            pb.select = True
        else:
            pb.bone.select = True


def add_armature(scene, name, bones, data_name=None, chain=False, connect=False):
    """An armature object `name` (data `data_name`, default `name`) linked to scene and made
    active, with one edit bone per (bone name, head, tail), in order. chain: each bone is
    the child of the one before (connect: and connected to it). Returns in Object Mode."""
    import bpy

    arm = bpy.data.armatures.new(data_name or name)
    ob = bpy.data.objects.new(name, arm)
    scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    parent = None
    for bone, head, tail in bones:
        eb = arm.edit_bones.new(bone)
        eb.head, eb.tail = head, tail
        if chain:
            eb.parent = parent
            if connect:
                eb.use_connect = parent is not None
            parent = eb
    bpy.ops.object.mode_set(mode="OBJECT")
    return ob
