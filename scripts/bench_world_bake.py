"""Benchmark: world-space Bake Screw Interpolation vs Blender's own Bake Action, same scene, same run.

N objects (default 100) parented (with parent inverse matrices) under a 3-level animated parent
chain (Bezier keys on location, Euler rotation and scale of each level), each object keyed every
50 frames over M frames (default 1000). Ours: anim.rotkit_bake_screw(space="WORLD", keys="EVERY")
on the objects. Peer: bpy.ops.nla.bake (visual keying, object transforms) on an identical copy of
the scene, the same frames (the add-on's frame-change handlers detached, as plain Blender runs it).
The phases of ours are timed apart by calling the feature's own functions on a third copy:
reading the parents' world matrices at the key frames and the bake frames (the parent chain from
its F-curves, or per frame with frame_set where it falls back), planning (everything computed)
and applying (the keys written).
Writes out/bench/world_bake.json and prints a table with the ratios.
Run: .venv/bin/python scripts/bench_world_bake.py [--objects N] [--frames M] [--frame-set]
(--frame-set: force the frame_set path, as every world-space bake read its parents before).
"""

import argparse
import json
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "bench"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, addon = blender_session.start(OUT / "blender-user-world")
import importlib  # noqa: E402

import numpy as np  # noqa: E402

bake_mod = importlib.import_module(blender_session.MODULE + ".features.screw_bake.bake")
targets_mod = importlib.import_module(blender_session.MODULE + ".core.targets")
transforms = importlib.import_module(blender_session.MODULE + ".blender.transforms")
screw = importlib.import_module(blender_session.MODULE + ".core.screw")
chain = importlib.import_module(blender_session.MODULE + ".blender.parent_chain")


def make_scene(tag, objects, frames, seed=7):
    """A 3-level animated parent chain and `objects` keyed children under it; returns the children."""
    scene = bpy.context.scene
    rng = np.random.default_rng(seed)
    keys = np.unique(np.r_[np.arange(1, frames, 50), frames]).astype(int)
    parent = None
    for level in range(3):
        ob = bpy.data.objects.new(f"{tag}_P{level}", None)
        scene.collection.objects.link(ob)
        ob.rotation_mode = ("XYZ", "ZXY", "YZX")[level]
        ob.parent = parent
        for f in keys[::2]:
            ob.location = rng.normal(size=3)
            ob.rotation_euler = rng.uniform(-1.5, 1.5, size=3)
            ob.scale = rng.uniform(0.7, 1.3, size=3)
            for prop in ("location", "rotation_euler", "scale"):
                ob.keyframe_insert(prop, frame=int(f))
        parent = ob
    children = []
    for i in range(objects):
        ob = bpy.data.objects.new(f"{tag}_C{i:03d}", None)
        scene.collection.objects.link(ob)
        ob.parent = parent
        ob.matrix_parent_inverse = transforms.array_to_matrix(_random_affine(rng))
        ob.rotation_mode = "QUATERNION"
        for f in keys:
            ob.location = rng.normal(size=3)
            ob.rotation_quaternion = rng.normal(size=4)
            ob.scale = rng.uniform(0.8, 1.2, size=3)
            for prop in ("location", "rotation_quaternion", "scale"):
                ob.keyframe_insert(prop, frame=int(f))
        children.append(ob)
    return children


def _random_affine(rng):
    m = np.eye(4)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    import rotkit
    m[:3, :3] = rotkit.matrix_from_quat(q) @ np.diag(rng.uniform(0.6, 1.4, size=3))
    m[:3, 3] = rng.normal(size=3)
    return m


def select(objs):
    for ob in bpy.context.view_layer.objects:
        ob.select_set(False)
    for ob in objs:
        ob.select_set(True)
    bpy.context.view_layer.objects.active = objs[0]


def without_addon_handlers(fn):
    """fn() with the add-on's frame-change / depsgraph handlers detached (Screw Blend's follower
    update runs on every frame_set), so the peer is timed as plain Blender runs it."""
    h = bpy.app.handlers
    lists = (h.frame_change_pre, h.frame_change_post, h.depsgraph_update_pre, h.depsgraph_update_post)
    removed = [(lst, fn_) for lst in lists for fn_ in list(lst)
               if getattr(fn_, "__module__", "").startswith(blender_session.MODULE)]
    for lst, fn_ in removed:
        lst.remove(fn_)
    try:
        return fn()
    finally:
        for lst, fn_ in removed:
            lst.append(fn_)


def parent_reads(children, frames_list):
    """Time reading every child's parent matrices at its key frames and bake frames (the bake's
    parent work; one cache for all, as one bake shares it)."""
    t0 = time.perf_counter()
    cache = {}
    for ob in children:
        for frames in frames_list:
            chain.parent_matrices(ob, frames, cache)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--objects", type=int, default=100)
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--frame-set", action="store_true", help="force the frame_set path (today's)")
    args = ap.parse_args()
    if args.frame_set:
        chain.FORCE_FRAME_SET = True
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, args.frames
    ours = make_scene("Ours", args.objects, args.frames)
    peer = make_scene("Peer", args.objects, args.frames)
    phased = make_scene("Phase", args.objects, args.frames)
    scene.frame_set(1)

    # Peer: Blender's Bake Action, visual keying (world motion through the parents).
    select(peer)
    t0 = time.perf_counter()
    without_addon_handlers(lambda: bpy.ops.nla.bake(frame_start=1, frame_end=args.frames, only_selected=True,
                                                    visual_keying=True, use_current_action=True,
                                                    bake_types={"OBJECT"}))
    t_peer = time.perf_counter() - t0

    # Ours, end to end (the operator).
    select(ours)
    t0 = time.perf_counter()
    result = bpy.ops.anim.rotkit_bake_screw(space="WORLD", keys="EVERY")
    t_ours = time.perf_counter() - t0
    assert result == {"FINISHED"}, result

    # Ours, per phase, on the third copy.
    opts = screw.BakeOptions(space="WORLD", keys="EVERY")
    tg = [targets_mod.Target(ob, ob, "") for ob in phased]
    keys = np.unique(np.r_[np.arange(1, args.frames, 50), args.frames]).astype(np.float64)
    t_parents = parent_reads(phased, [keys, screw.bake_frames(keys, opts)])
    t0 = time.perf_counter()
    cache = {}  # one per bake, as bake_mod.bake shares it between its targets
    plans = [bake_mod.plan(t, opts, cache) for t in tg]
    t_plan = time.perf_counter() - t0
    t0 = time.perf_counter()
    for p in plans:
        bake_mod.apply(p)
    t_apply = time.perf_counter() - t0
    how = sorted({n for p in plans for n in p.notes})

    out = {
        "objects": args.objects, "frames": args.frames, "parent_levels": 3,
        "path": "frame_set (forced)" if args.frame_set else "bulk parent chain where possible",
        "notes": how,
        "nla_bake_visual_s": round(t_peer, 4),
        "rotkit_bake_world_s": round(t_ours, 4),
        "ratio_ours_over_nla_bake": round(t_ours / t_peer, 4),
        "phases_s": {"parent_matrices (keys + frames, all objects)": round(t_parents, 4),
                     "plan (incl. parent matrices)": round(t_plan, 4), "apply (write keys)": round(t_apply, 4)},
        "phase_ratios_over_nla_bake": {"parent_matrices": round(t_parents / t_peer, 4),
                                       "plan": round(t_plan / t_peer, 4), "apply": round(t_apply / t_peer, 4)},
        "target": "ratio <= 0.25",
        "blender": bpy.app.version_string, "machine": platform.processor() or platform.machine(),
    }
    name = "world_bake_frame_set.json" if args.frame_set else "world_bake.json"
    path = OUT / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(f"\nworld-space screw bake, {args.objects} objects x {args.frames} frames, 3-level animated parents "
          f"({out['path']}), Blender {out['blender']}")
    print(f"{'':40s}{'seconds':>10s}{'x nla.bake':>12s}")
    print(f"{'nla.bake (visual keying)':40s}{t_peer:10.3f}{1.0:12.3f}")
    print(f"{'rotkit bake screw, world (operator)':40s}{t_ours:10.3f}{t_ours / t_peer:12.3f}")
    for label, t in (("  parent matrices", t_parents), ("  plan (incl. parent matrices)", t_plan),
                     ("  apply (write keys)", t_apply)):
        print(f"{label:40s}{t:10.3f}{t / t_peer:12.3f}")
    print(f"notes: {', '.join(how)}\nwrote {path}")


if __name__ == "__main__":
    main()
