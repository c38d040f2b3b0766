"""Benchmark: rotation-mode conversion vs the frame-by-frame approach and nla.bake, same file, same run.

100 pose bones x 10,000 frames of XYZ Euler animation: converted to
quaternions and back (ours: anim.rotkit_convert_rotation, every frame), vs
(a) frame by frame: scene.frame_set and reading each bone's matrix_basis,
converting with mathutils and keying (Rigify's converter's approach), and
(b) bpy.ops.nla.bake with visual keying. Every approach does the same round
trip (Euler -> quaternion -> Euler); the slow peers run on the first 1000
frames of the same kind of rig and are scaled linearly (they are per frame).
Also: seconds per file in one batch over 4 copies of the rig file (both directions; as saved, and
with --compress zstd), files per
minute of `scripts/batch report` over the sample set with -j 1 and -j 2, and what this machine
charges per fresh memory page (a VM whose host takes freed memory back charges ~10 us a page,
which shows in every new key and every saved byte).
Writes out/bench/convert.json.

--handles-only: the sub-frame-exact conversion (fitted handles) against today's (LINEAR keys every
frame) on the same rig, and, on Blender 5.3+, Blender's own Convert Rotation Mode
(anim.rotation_mode_convert, keys where the source had keys and with bake=True) beside them, each
with its sub-frame fidelity measured by frame_set at 8 sub-frames a frame. Writes
out/bench/convert_handles.json.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(ROOT / "out" / "bench" / "blender-user-convert")
import numpy as np  # noqa: E402


def make_rig(name, bones, frames, seed=3):
    rig = blender_session.add_armature(bpy.context.scene, name,
                                       [(f"B{i:03d}", (i * 0.1, 0, 0), (i * 0.1, 0, 1)) for i in range(bones)])
    rng = np.random.default_rng(seed)
    key_frames = np.unique(np.r_[np.arange(1, frames, 100), frames]).astype(int)
    for pb in rig.pose.bones:
        pb.rotation_mode = "XYZ"
        for f in key_frames:
            pb.rotation_euler = rng.uniform(-3, 3, 3)
            pb.keyframe_insert("rotation_euler", frame=int(f))
    return rig


def frame_by_frame(rig, frames, mode):
    """Rigify-style: evaluate every frame, read each bone's matrix, key it in the new mode."""
    scene = bpy.context.scene
    bones = list(rig.pose.bones)
    samples = {pb.name: [] for pb in bones}
    prev = {}
    for f in range(1, frames + 1):
        scene.frame_set(f)
        for pb in bones:
            m = pb.matrix_basis
            p = prev.get(pb.name)
            if mode == "QUATERNION":
                r = m.to_quaternion()
                if p is not None and p.dot(r) < 0:
                    r.negate()
            else:
                r = m.to_euler(mode, p) if p is not None else m.to_euler(mode)
            prev[pb.name] = r
            samples[pb.name].append(r)
    action = rig.animation_data.action
    for fc in list(action.fcurves):
        action.fcurves.remove(fc)
    prop = "rotation_quaternion" if mode == "QUATERNION" else "rotation_euler"
    for pb in bones:
        pb.rotation_mode = mode
        for f, r in enumerate(samples[pb.name], start=1):
            setattr(pb, prop, r)
            pb.keyframe_insert(prop, frame=f)


def files_per_minute(jobs):
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(Path(tmp) / "user"))
        subprocess.run([sys.executable, str(ROOT / "scripts" / "samples.py"), str(Path(tmp) / "in")],
                       check=True, capture_output=True, env=env)
        t0 = time.perf_counter()
        r = subprocess.run([str(ROOT / "scripts" / "batch"), "report", str(Path(tmp) / "in"), "-o",
                            str(Path(tmp) / "out"), "-j", str(jobs), "-q"], env=env, capture_output=True, text=True)
        dt = time.perf_counter() - t0
        assert r.returncode == 0, r.stderr
        n = len(list((Path(tmp) / "in").glob("*.blend")))
        return {"files": n, "seconds": round(dt, 3), "files_per_minute": round(60 * n / dt, 1)}


def batch_per_file(rig_builder, bones, frames, files=4, compress="keep"):
    """Seconds per file that scripts/batch convert-rotation's worker reports (open, convert, save)
    in one batch over `files` copies of the rig (-j 1: one worker, bpy imported once):
    Euler -> quaternion, then those outputs back to Euler. Every file's phases, the median and the
    slowest."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        bpy.ops.wm.read_homefile(use_empty=True)
        bpy.context.scene.frame_start, bpy.context.scene.frame_end = 1, frames
        rig_builder("Rig", bones, frames)
        (tmp / "in").mkdir()
        bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "in" / "rig0.blend"), check_existing=False)
        bpy.ops.wm.read_homefile(use_empty=True)
        for i in range(1, files):
            shutil.copy(tmp / "in" / "rig0.blend", tmp / "in" / f"rig{i}.blend")
        env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp / "user"))
        out = {"files": files, "compress": compress}
        for name, mode, src, dest in (("to_quaternion", "QUATERNION", "in", "quat"), ("back_to_euler", "XYZ", "quat",
                                                                                     "euler")):
            t0 = time.perf_counter()
            r = subprocess.run([str(ROOT / "scripts" / "batch"), "convert-rotation", str(tmp / src), "--to", mode, "-o",
                                str(tmp / dest), "-j", "1", "-q", "--compress", compress], env=env,
                               capture_output=True, text=True)
            wall = time.perf_counter() - t0
            assert r.returncode == 0, r.stdout + r.stderr
            log = [json.loads(line) for line in (tmp / dest / "rotkit-batch.jsonl").read_text().splitlines()]
            runs = [{"file": Path(e["input"]).name, "seconds": round(e["seconds"], 3), "phases": e.get("phases"),
                     "mb_written": round((tmp / dest / Path(e["input"]).name).stat().st_size / 2**20)}
                    for e in log if "phases" in e]
            assert len(runs) == files, log
            secs = sorted(x["seconds"] for x in runs)
            out[name] = {"median_s": secs[len(secs) // 2], "min_s": secs[0], "max_s": secs[-1],
                         "batch_wall_s (worker start included)": round(wall, 3), "runs": runs}
        out["round_trip_median_s"] = round(out["to_quaternion"]["median_s"] + out["back_to_euler"]["median_s"], 3)
        return out


_PAGE_PROBE = """
import time, numpy as np
n = 256 << 20
out = []
for _ in range(2):
    t = time.perf_counter(); a = np.ones(n // 8); out.append((time.perf_counter() - t) / (n / 4096) * 1e6); del a
print(out[0], out[1])
"""


def page_cost():
    """Microseconds per 4 KiB page a fresh process pays to touch 256 MiB: first (pages the kernel
    must find, and on this VM often the host must supply) and again after freeing them (reused)."""
    r = subprocess.run([sys.executable, "-c", _PAGE_PROBE], capture_output=True, text=True, check=True)
    first, again = (float(x) for x in r.stdout.split())
    return {"first_touch_us_per_page": round(first, 2), "reused_us_per_page": round(again, 2)}


def _rotations(rig, names, times):
    """{bone: (T, 4)} matrix_basis rotations at (sub-)frame times, by Blender's evaluation (frame_set)."""
    scene = bpy.context.scene
    out = {n: [] for n in names}
    for t in times:
        scene.frame_set(int(np.floor(t)), subframe=float(t - np.floor(t)))
        for n in names:
            out[n].append(np.array(rig.pose.bones[n].matrix_basis.to_quaternion(), dtype=np.float64))
    return {n: np.array(v) for n, v in out.items()}


def _worst_deg(a, b):
    worst = 0.0
    for n in a:
        p, q = a[n] / np.linalg.norm(a[n], axis=1)[:, None], b[n] / np.linalg.norm(b[n], axis=1)[:, None]
        q = np.where(np.sum(p * q, axis=1)[:, None] < 0, -q, q)
        worst = max(worst, float(np.degrees(4 * np.arctan2(np.linalg.norm(p - q, axis=1),
                                                             np.linalg.norm(p + q, axis=1)).max())))
    return worst


def handles_comparison(bones, frames, repeats=2, check_frames=120):
    """Sub-frame-exact conversion (fitted handles) vs today's (handles='auto': LINEAR keys every frame), the
    same rig, the same run, alternating: Euler -> quaternion -> Euler of every bone, keys every frame. The
    sub-frame fidelity of each is measured independently (frame_set at 8 sub-frames a frame, matrix_basis)
    on three bones over the first check_frames frames (before -> after the round trip)."""
    # Blender's own Convert Rotation Mode (5.3+: anim.rotation_mode_convert), where this Blender has it:
    # keys where the source had keys ("blender_keys") or on every frame first ("blender_bake").
    own = "rotation_mode_convert" in dir(bpy.ops.anim)
    kinds = ("auto", "fitted", *(("blender_keys", "blender_bake") if own else ()))
    runs = {k: [] for k in kinds}
    fidelity = {}
    for r in range(repeats):
        for handles in kinds if r % 2 == 0 else kinds[::-1]:
            bpy.ops.wm.read_homefile(use_empty=True)
            scene = bpy.context.scene
            scene.frame_start, scene.frame_end = 1, frames
            rig = make_rig(f"H_{handles}", bones, frames)
            names = [rig.pose.bones[i].name for i in (0, bones // 2, bones - 1)]
            times = np.arange(1.0, check_frames + 1e-9, 1 / 8)
            before = _rotations(rig, names, times) if r == 0 else None
            blender_session.select_pose_bones(rig)
            if handles.startswith("blender"):
                def convert(mode, bake=handles == "blender_bake"):
                    return bpy.ops.anim.rotation_mode_convert(mode=mode, bake=bake)
            else:
                def convert(mode, fit=handles == "fitted"):
                    return bpy.ops.anim.rotkit_convert_rotation(mode=mode, keys="EVERY", fit_handles=fit)
            c0, t0 = time.process_time(), time.perf_counter()
            res = convert("QUATERNION")
            t1 = time.perf_counter()
            res2 = convert("XYZ")
            t2, c2 = time.perf_counter(), time.process_time()
            assert res == res2 == {"FINISHED"}
            bpy.ops.object.mode_set(mode="OBJECT")
            keys = len(action_curves(rig)[0].keyframe_points)
            runs[handles].append({"to_quat_s": round(t1 - t0, 4), "back_s": round(t2 - t1, 4),
                                  "round_trip_s": round(t2 - t0, 4), "round_trip_cpu_s": round(c2 - c0, 4),
                                  "keys_per_channel": keys})
            if before is not None:
                fidelity[handles] = _worst_deg(before, _rotations(rig, names, times))
    best = {h: min(x["round_trip_s"] for x in v) for h, v in runs.items()}
    cpu = {h: min(x["round_trip_cpu_s"] for x in v) for h, v in runs.items()}
    return {"bones": bones, "frames": frames, "runs": runs,
            "round_trip_s (best of runs)": best,
            "ratio_fitted_over_auto": round(best["fitted"] / best["auto"], 3),
            "blenders_own": ({k: round(best[k] / best["fitted"], 3) for k in ("blender_keys", "blender_bake")}
                             if own else f"Blender {bpy.app.version_string} has no anim.rotation_mode_convert "
                                         "(5.3+): not compared"),
            # CPU seconds of the process (all its threads): steadier than wall time while other work shares
            # the cores, but blind to what a second thread saves.
            "round_trip_cpu_s (best of runs)": cpu,
            "cpu_ratio_fitted_over_auto": round(cpu["fitted"] / cpu["auto"], 3),
            "target": "fitted (sub-frame exact) <= 2x auto (today's conversion)",
            f"subframe_worst_deg (8 a frame, 3 bones, frames 1-{check_frames}, round trip)": fidelity}


def action_curves(rig):
    """The F-curves of the rig's action (layered actions on 4.4+: its slot's channel bag)."""
    action = rig.animation_data.action
    if hasattr(action, "fcurves") and len(action.fcurves):
        return list(action.fcurves)
    return [fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags
            for fc in bag.fcurves]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bones", type=int, default=100)
    ap.add_argument("--frames", type=int, default=10000)
    ap.add_argument("--peer-frames", type=int, default=1000,
                    help="frames for the slow peers (their time is scaled up to --frames)")
    ap.add_argument("--repeats", type=int, default=2, help="runs of each side in the handles comparison")
    ap.add_argument("--handles-only", action="store_true",
                    help="only the sub-frame (fitted handles) vs today's (auto) comparison; writes "
                         "out/bench/convert_handles.json")
    args = ap.parse_args()
    if args.handles_only:
        out = handles_comparison(args.bones, args.frames, repeats=args.repeats)
        out["blender"] = bpy.app.version_string
        path = ROOT / "out" / "bench" / "convert_handles.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, indent=1))
        print(json.dumps(out, indent=1))
        best = out["round_trip_s (best of runs)"]
        fid = out[next(k for k in out if k.startswith("subframe_worst_deg"))]
        print(f"\n{'conversion':<13} {'round trip s':>12} {'sub-frame worst deg':>20}")
        for k, v in best.items():
            print(f"{k:<13} {v:>12.3f} {fid.get(k, float('nan')):>20.4g}")
        print(f"ratio fitted/auto: {out['ratio_fitted_over_auto']} (target <= 2); CPU time ratio "
              f"{out['cpu_ratio_fitted_over_auto']}; Blender's own / fitted: {out['blenders_own']}")
        return
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, args.frames

    rig = make_rig("Ours", args.bones, args.frames)
    blender_session.select_pose_bones(rig)
    t0 = time.perf_counter()
    assert bpy.ops.anim.rotkit_convert_rotation(mode="QUATERNION", keys="EVERY") == {"FINISHED"}
    to_quat = time.perf_counter() - t0
    t0 = time.perf_counter()
    assert bpy.ops.anim.rotkit_convert_rotation(mode="XYZ", keys="EVERY") == {"FINISHED"}
    back = time.perf_counter() - t0
    bpy.ops.object.mode_set(mode="OBJECT")
    ours = to_quat + back

    # Peers on a shorter animation of the same kind, scaled linearly to --frames (both are per frame).
    pf = args.peer_frames
    scale = args.frames / pf
    scene.frame_end = pf
    peer_rig = make_rig("FrameByFrame", args.bones, pf)
    t0 = time.perf_counter()
    frame_by_frame(peer_rig, pf, "QUATERNION")
    frame_by_frame(peer_rig, pf, "XYZ")
    fbf = (time.perf_counter() - t0) * scale
    bake_rig = make_rig("NlaBake", args.bones, pf)
    blender_session.select_pose_bones(bake_rig)
    t0 = time.perf_counter()
    for mode in ("QUATERNION", "XYZ"):
        for pb in bake_rig.pose.bones:
            pb.rotation_mode = mode
        bpy.ops.nla.bake(frame_start=1, frame_end=pf, only_selected=True, visual_keying=True,
                         use_current_action=True, clear_parents=False, bake_types={"POSE"})
    nla = (time.perf_counter() - t0) * scale
    bpy.ops.object.mode_set(mode="OBJECT")

    faster_peer = min(fbf, nla)
    out = {
        "bones": args.bones, "frames": args.frames,
        "rotkit_euler_to_quat_s": round(to_quat, 4), "rotkit_quat_to_euler_s": round(back, 4),
        "rotkit_round_trip_s": round(ours, 4),
        "handles_fitted_vs_auto (same run)": handles_comparison(args.bones, args.frames),
        f"frame_by_frame_round_trip_s (scaled from {pf} frames)": round(fbf, 3),
        f"nla_bake_round_trip_s (scaled from {pf} frames)": round(nla, 3),
        "speedup_vs_faster_peer_round_trip": round(faster_peer / ours, 1),
        "target": ">= 20x faster than the faster peer, < 2 s per file",
        "memory_page_cost_before": page_cost(),
        "batch_per_file (worker: open, convert, save; phases in seconds)": batch_per_file(make_rig, args.bones,
                                                                                          args.frames),
        "batch_per_file, --compress zstd": batch_per_file(make_rig, args.bones, args.frames, compress="zstd"),
        "memory_page_cost_after": page_cost(),
        "batch_report_j1": files_per_minute(1), "batch_report_j2": files_per_minute(2),
        "blender": bpy.app.version_string,
    }
    path = ROOT / "out" / "bench" / "convert.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
