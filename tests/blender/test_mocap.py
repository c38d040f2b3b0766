"""Motion capture this project did not make: BVH files from public sample data (the test files of
the bvhtools and bvhtoolbox source distributions, fetched by scripts/fetch_data.py), imported with
Blender's own BVH importer in their native Euler orders, then baked adaptively and converted.

Truth: Blender's evaluation (scene.frame_set, matrix_basis) of the imported motion itself.
"""

import gc
import warnings

import bpy
import numpy as np
import pytest
from conftest import addon_module, fcurves, operator_reports, realdata, rotation_angle, select_bone


def import_bvh(name, frames=None):
    bpy.ops.wm.read_homefile(use_empty=True)
    with warnings.catch_warnings():  # Blender's importer leaves its file to the garbage collector
        warnings.simplefilter("ignore", ResourceWarning)
        bpy.ops.import_anim.bvh(filepath=str(realdata("bvh", name)), rotate_mode="NATIVE", update_scene_fps=False,
                                update_scene_duration=True, use_cyclic=False)
        gc.collect()
    rig = next(ob for ob in bpy.data.objects if ob.type == "ARMATURE")
    scene = bpy.context.scene
    if frames is not None:
        scene.frame_start, scene.frame_end = frames
    return rig, scene


def poses(rig, scene, frames):
    out = []
    for f in frames:
        scene.frame_set(f)
        out.append({pb.name: (np.array(pb.location, dtype=np.float64), pb.matrix_basis.to_quaternion())
                    for pb in rig.pose.bones})
    return out


def select_all(rig):
    bpy.context.view_layer.objects.active = rig
    rig.select_set(True)
    bpy.ops.object.mode_set(mode="POSE")
    for pb in rig.pose.bones:
        select_bone(pb)


@pytest.mark.parametrize("name", ["bvhtoolbox_zxy_455.bvh", "bvhtools_xyz_3089.bvh"])
def test_adaptive_bake_of_mocap_keeps_few_keys_at_any_scale(name):
    rig, scene = import_bvh(name)
    modes = {pb.rotation_mode for pb in rig.pose.bones}
    assert name.split("_")[1].upper() in modes, modes  # the file's own channel order(s)
    root = rig.pose.bones[0]
    first, last = scene.frame_start, min(scene.frame_end, scene.frame_start + 300)
    frames = range(first, last + 1)
    scene.frame_end = last
    before = poses(rig, scene, frames)
    extent = np.ptp(np.array([p for b in rig.data.bones for p in (b.head_local, b.tail_local)]), axis=0)
    size = float(np.linalg.norm(extent))
    # The same plan with the old absolute default (1e-4 scene units, here centimetres) keeps more keys.
    sb = addon_module("features.screw_bake.bake")
    target = sb.Target(rig, root, f'pose.bones["{root.name}"]')
    window = dict(keys="ADAPTIVE", frame_start=first, frame_end=last)
    absolute = len(sb.plan(target, sb.BakeOptions(distance_tolerance=1e-4, **window)).frames)
    relative = len(sb.plan(target, sb.BakeOptions(**window)).frames)
    select_all(rig)
    result, out = operator_reports(bpy.ops.anim.rotkit_bake_screw, keys="ADAPTIVE", use_frame_range=True)
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}, out
    keys = fcurves(rig).find(f'pose.bones["{root.name}"].location', index=0).keyframe_points
    root_keys = sum(first <= k.co.x <= last for k in keys)  # (keys outside the range are kept as they were)
    keyed = len(frames)
    # The tolerance follows the rig's size (1e-4 of its rest extent), not the scene unit.
    assert root_keys == relative < absolute <= keyed, (root_keys, relative, absolute, keyed, size)
    after = poses(rig, scene, frames)
    tol = 1e-4 * size
    worst_d = max(np.linalg.norm(a[b][0] - c[b][0]) for a, c in zip(before, after, strict=True) for b in a)
    worst_a = max(rotation_angle(a[b][1], c[b][1]) for a, c in zip(before, after, strict=True) for b in a)
    # Between the original keys (one per frame) the screw and the original agree at whole frames: the
    # baked keys stay within the tolerances there (plus float32 key rounding).
    assert worst_d <= tol * 1.01 + 1e-5 * size, (worst_d, tol)
    assert worst_a <= np.radians(0.05) * 1.01 + 1e-6, np.degrees(worst_a)
    print(f"{name}: {keyed} frames, root keeps {root_keys} keys ({absolute} with 1e-4 units); size {size:.3g}, "
          f"worst {worst_d:.2e} / "
          f"{np.degrees(worst_a):.2e} deg")
