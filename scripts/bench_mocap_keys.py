"""Benchmark: the adaptive bake's key reduction on real mocap (issue 19, item 5), same run, same data.

Each BVH file in build/realdata/bvh (public sample data, scripts/fetch_data.py) is imported with
Blender's own BVH importer in its native Euler orders (as tests/blender/test_mocap.py does), then
every pose bone is baked by the operator anim.rotkit_bake_screw with keys="ADAPTIVE" and the
default tolerances (0.05 degrees; distance 1e-4 of the rig's rest extent). Reported per file: the
source keys (keyed frames per bone: the root, the total, the densest bone) against the kept keys,
the bake's time, and the measured error against the source: Blender's own evaluation (frame_set,
PoseBone.location and matrix_basis) of the imported motion before the bake and of the baked keys
after, at every frame of the range; the worst over the in-between frames (those the bake did not
key) and over all frames. The peer, on the same bones in the same run: the same plan with the old
absolute default (1e-4 scene units, what the issue measured), whose kept keys are the ratio's
denominator.

Writes out/bench/mocap_keys.json and prints a table.
Run: .venv/bin/python scripts/bench_mocap_keys.py [--files a.bvh b.bvh] [--max-frames N]
"""

import argparse
import gc
import json
import math
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, addon = blender_session.start(ROOT / "out" / "bench" / "blender-user")
import importlib  # noqa: E402

import numpy as np  # noqa: E402

BVH = ROOT / "build" / "realdata" / "bvh"


def import_bvh(path: Path):
    bpy.ops.wm.read_homefile(use_empty=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        bpy.ops.import_anim.bvh(filepath=str(path), rotate_mode="NATIVE", update_scene_fps=False,
                                update_scene_duration=True, use_cyclic=False)
        gc.collect()
    return next(ob for ob in bpy.data.objects if ob.type == "ARMATURE"), bpy.context.scene


def action_fcurves(ob):
    action = ob.animation_data.action
    if getattr(action, "fcurves", None) is not None:
        return list(action.fcurves)
    return [fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags for fc in bag.fcurves]


def keyed_frames(rig, first, last) -> dict:
    """{bone: number of distinct keyed frames in [first, last]} over its location and rotation curves."""
    frames = {pb.name: set() for pb in rig.pose.bones}
    for fc in action_fcurves(rig):
        if not fc.data_path.startswith('pose.bones["') or fc.data_path.endswith(".scale"):
            continue
        name = fc.data_path.split('"')[1]
        co = np.empty(2 * len(fc.keyframe_points))
        fc.keyframe_points.foreach_get("co", co)
        x = co[0::2]
        frames[name].update(np.round(x[(x >= first - 1e-6) & (x <= last + 1e-6)], 6).tolist())
    return {k: len(v) for k, v in frames.items()}


def evaluate(rig, scene, frames):
    """Blender's evaluation per frame: (F, B, 3) locations and (F, B, 4) quaternions of matrix_basis."""
    bones = list(rig.pose.bones)
    loc = np.empty((len(frames), len(bones), 3))
    quat = np.empty((len(frames), len(bones), 4))
    for i, f in enumerate(frames):
        scene.frame_set(int(f))
        for j, pb in enumerate(bones):
            m = pb.matrix_basis
            loc[i, j] = m.translation
            quat[i, j] = m.to_quaternion()
    return loc, quat


def angle_deg(a, b):
    d = np.abs(np.sum(a * b, axis=-1) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1)))
    return np.degrees(2.0 * np.arccos(np.clip(d, 0.0, 1.0)))


def run_file(path: Path, max_frames: int | None) -> dict:
    rig, scene = import_bvh(path)
    first = scene.frame_start
    last = scene.frame_end if max_frames is None else min(scene.frame_end, first + max_frames - 1)
    scene.frame_end = last
    frames = np.arange(first, last + 1)
    root = rig.pose.bones[0].name
    source = keyed_frames(rig, first, last)
    t0 = time.perf_counter()
    before_loc, before_q = evaluate(rig, scene, frames)
    eval_s = time.perf_counter() - t0

    sb = importlib.import_module(blender_session.MODULE + ".features.screw_bake.bake")
    window = dict(keys="ADAPTIVE", frame_start=int(first), frame_end=int(last))
    t0 = time.perf_counter()
    absolute = {}
    for pb in rig.pose.bones:
        target = sb.Target(rig, pb, f'pose.bones["{pb.name}"]')
        try:
            absolute[pb.name] = len(sb.plan(target, sb.BakeOptions(distance_tolerance=1e-4, **window)).frames)
        except Exception:  # noqa: BLE001 - a bone with nothing to bake: its source keys stay
            absolute[pb.name] = source[pb.name]
    absolute_s = time.perf_counter() - t0
    size = float(np.linalg.norm(np.ptp(np.array([p for b in rig.data.bones for p in (b.head_local, b.tail_local)]),
                                       axis=0)))

    blender_session.select_pose_bones(rig)
    t0 = time.perf_counter()
    result = bpy.ops.anim.rotkit_bake_screw(keys="ADAPTIVE", use_frame_range=True)
    bake_s = time.perf_counter() - t0
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}, result
    kept = keyed_frames(rig, first, last)
    after_loc, after_q = evaluate(rig, scene, frames)

    # Which frames each bone keeps: the in-betweens are the others.
    keyed_mask = np.zeros((len(frames), len(kept)), dtype=bool)
    index = {pb.name: j for j, pb in enumerate(rig.pose.bones)}
    for fc in action_fcurves(rig):
        if not fc.data_path.startswith('pose.bones["') or fc.data_path.endswith(".scale"):
            continue
        co = np.empty(2 * len(fc.keyframe_points))
        fc.keyframe_points.foreach_get("co", co)
        x = np.round(co[0::2]).astype(int)
        x = x[(x >= first) & (x <= last)]
        keyed_mask[x - first, index[fc.data_path.split('"')[1]]] = True
    dist = np.linalg.norm(after_loc - before_loc, axis=-1)
    ang = angle_deg(after_q, before_q)
    between = ~keyed_mask
    dist_tol = 1e-4 * size
    out = {
        "file": path.name, "frames": int(len(frames)), "bones": len(kept), "rig_size": size,
        "orders": sorted({pb.rotation_mode for pb in rig.pose.bones}),
        "source_keys_total": int(sum(source.values())), "kept_keys_total": int(sum(kept.values())),
        "root": root, "source_keys_root": source[root], "kept_keys_root": kept[root],
        "kept_keys_root_absolute_1e-4": absolute[root],
        "kept_keys_total_absolute_1e-4": int(sum(absolute.values())),
        "kept_fraction": sum(kept.values()) / max(1, sum(source.values())),
        "ratio_kept_relative_over_absolute": sum(kept.values()) / max(1, sum(absolute.values())),
        "densest_bone": max(kept, key=kept.get), "densest_bone_kept": max(kept.values()),
        "per_bone": {b: [source[b], kept[b], absolute[b]] for b in kept},
        "tolerance_deg": 0.05, "tolerance_distance": dist_tol,
        "worst_angle_deg_in_between": float(ang[between].max()) if between.any() else 0.0,
        "worst_distance_in_between": float(dist[between].max()) if between.any() else 0.0,
        "worst_angle_deg_all_frames": float(ang.max()), "worst_distance_all_frames": float(dist.max()),
        "in_between_samples": int(between.sum()),
        "bake_s": round(bake_s, 3), "absolute_plans_s": round(absolute_s, 3), "evaluate_s": round(eval_s, 3),
    }
    out["worst_distance_in_between_over_tolerance"] = out["worst_distance_in_between"] / dist_tol
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--files", nargs="*", default=None, help="BVH file names in build/realdata/bvh (default: all)")
    ap.add_argument("--max-frames", type=int, default=None, help="bake only the first N frames of each file")
    args = ap.parse_args()
    paths = [BVH / n for n in args.files] if args.files else sorted(BVH.glob("*.bvh"))
    if not paths:
        sys.exit(f"no BVH files in {BVH}: run scripts/fetch_data.py")
    rows = [run_file(p, args.max_frames) for p in paths]
    res = {"blender": bpy.app.version_string, "default_tolerances": "0.05 deg; 1e-4 of the rig's rest extent",
           "peer": "the same plan with the old absolute default (1e-4 scene units)", "files": rows}
    path = ROOT / "out" / "bench" / "mocap_keys.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(res, indent=1))
    head = (f"{'file':28} {'frames':>6} {'bones':>5} {'root src/kept/abs':>18} {'total src/kept':>16} "
            f"{'kept%':>6} {'rel/abs':>7} {'worst deg':>9} {'worst d/tol':>11} {'bake s':>7}")
    print(head)
    print("-" * len(head))
    for r in rows:
        root = f"{r['source_keys_root']}/{r['kept_keys_root']}/{r['kept_keys_root_absolute_1e-4']}"
        total = f"{r['source_keys_total']}/{r['kept_keys_total']}"
        print(f"{r['file']:28} {r['frames']:>6} {r['bones']:>5} {root:>18} {total:>16} "
              f"{100 * r['kept_fraction']:>5.1f}% {r['ratio_kept_relative_over_absolute']:>7.3f} "
              f"{r['worst_angle_deg_in_between']:>9.4f} {r['worst_distance_in_between_over_tolerance']:>11.3f} "
              f"{r['bake_s']:>7.2f}")
    print(f"wrote {path}")
    if not math.isfinite(sum(r["worst_angle_deg_in_between"] for r in rows)):
        sys.exit(1)


if __name__ == "__main__":
    main()
