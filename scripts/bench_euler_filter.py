"""Benchmark: Fix Euler Discontinuities vs Blender's Discontinuity (Euler) Filter, same curves, same run.

A rig of B pose bones keyed on every one of F frames (mocap-like) with the naive Euler angles of a
smooth motion (every rotation's principal set, as a naive exporter writes them: 360-degree wraps and
Euler flips at gimbal passes), three copies of it. Timed on the same curves:
  ours     anim.rotkit_euler_filter on all bones (sampling every frame and key, the filter, keys
           written where needed, the fidelity check at frames and --samples-per-frame between them);
  blender  bpy.ops.graph.euler_filter alone, in a Graph Editor, on all the rig's curves (it changes
           key values only, never adds keys, and with shared keys is a per-key filter);
  peer     blender + a frame_set loop doing the rest of our job: every frame, each bone's rotation read
           (matrix_basis), its compatible Euler set (mathutils to_euler(order, previous)) keyed where
           the channels differ from it (keyframe_insert). Per frame, so timed on the first
           --peer-frames frames and scaled linearly to F.
Ours and blender run on fresh copies of the rig in each of --repeats rounds (3; the order alternating), and
each is the best of its rounds (single calls of ~0.1 s swing with the machine's other work); each round's own
ratio is listed too. Times are wall clock (the ratio ours/blender the target is stated in) and, beside it, the
CPU time of this process (time.process_time) over the same calls: on a shared, loaded machine the wall ratio
of two short calls swings with the other work, the CPU ratio much less (native calls may use a second thread:
counted too).
Also counted on each result: flips left (frames whose angles have a nearer set of the same rotation)
and the largest angle between the source and the result rotation at every frame.
Writes out/bench/euler_filter.json and prints a table with the ratios.
"""

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(ROOT / "out" / "bench" / "blender-user-euler-filter")
import importlib  # noqa: E402

import numpy as np  # noqa: E402

import rotkit  # noqa: E402  (the add-on's bundled wheel, on sys.path once the extension is installed)

action_api = importlib.import_module(f"{blender_session.MODULE}.blender.action_api")
sampling = importlib.import_module(f"{blender_session.MODULE}.blender.sampling")

ORDER = "XYZ"
PROFILE = "--profile" in sys.argv


def naive_motion(bones, frames, seed=11):
    """(B, F, 3) principal Euler angles of a smooth motion per bone: some bones swing past 90 degrees
    of the middle axis (gimbal passes), all spin past 180 degrees on the others (wraps)."""
    rng = np.random.default_rng(seed)
    t = np.arange(frames, dtype=np.float64)
    amp = rng.uniform(0.5, 2.2, size=(bones, 3))
    freq = rng.uniform(0.002, 0.02, size=(bones, 3))
    ph = rng.uniform(0, 6, size=(bones, 3))
    smooth = amp[:, None, :] * np.sin(freq[:, None, :] * t[None, :, None] + ph[:, None, :])
    q = rotkit.quat_from_euler(smooth, ORDER)
    e = rotkit.euler_from_quat(q, ORDER)
    # The principal set of each frame on its own: middle angle within +-90 degrees, all in (-180, 180].
    j = "XYZ".index(ORDER[1])
    flip = np.abs(e[..., j]) > np.pi / 2
    alt = e + np.pi
    alt[..., j] = np.pi - e[..., j]
    e = np.where(flip[..., None], alt, e)
    return np.remainder(e + np.pi, 2 * np.pi) - np.pi


def make_rig(name, angles):
    bones, frames = angles.shape[:2]
    rig = blender_session.add_armature(bpy.context.scene, name,
                                       [(f"B{i:03d}", (i * 0.1, 0, 0), (i * 0.1, 0, 1)) for i in range(bones)])
    x = np.arange(1, frames + 1, dtype=np.float32)
    for b, pb in enumerate(rig.pose.bones):
        pb.rotation_mode = ORDER
        path = f'pose.bones["{pb.name}"].rotation_euler'
        for i in range(3):
            fc = action_api.ensure_fcurve(rig, path, i, group=pb.name)
            fc.keyframe_points.add(frames)
            co = np.column_stack([x, angles[b, :, i].astype(np.float32)]).ravel()
            for attr in ("co", "handle_left", "handle_right"):
                fc.keyframe_points.foreach_set(attr, co)
            fc.keyframe_points.foreach_set("interpolation", np.ones(frames, dtype=np.int32))  # LINEAR
            fc.update()
    return rig


def read_angles(rig, frames):
    """(B, F, 3) rotation_euler of every bone at frames 1..F, from the curves (Blender's evaluation)."""
    out = np.empty((len(rig.pose.bones), frames, 3))
    x = np.arange(1, frames + 1)
    for b, pb in enumerate(rig.pose.bones):
        for i in range(3):
            fc = action_api.find_fcurve(rig, f'pose.bones["{pb.name}"].rotation_euler', i)
            out[b, :, i] = [fc.evaluate(f) for f in x] if frames <= 2000 else sampling.sample_curves(
                [fc], x.astype(np.float64))[0]
    return out


def flips_left(angles):
    """Frames (over all bones) whose angles have another set of the same rotation nearer the previous
    frame's by more than 1e-3 rad (the other set and +-1 turn per angle: numpy, no rotkit filter)."""
    j = ORDER.index(ORDER[1])
    turns = np.array([[a, b, c] for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)]) * 2 * np.pi
    alt = angles + np.pi
    alt[..., j] = np.pi - angles[..., j]
    prev = angles[:, :-1, None, :]
    own = np.linalg.norm(angles[:, 1:] - angles[:, :-1], axis=-1)
    best = np.minimum(np.linalg.norm(angles[:, 1:, None, :] + turns - prev, axis=-1).min(-1),
                      np.linalg.norm(alt[:, 1:, None, :] + turns - prev, axis=-1).min(-1))
    return int(np.count_nonzero(best < own - 1e-3))


def motion_change(before, after):
    """The largest angle (degrees) between the rotations of two (B, F, 3) Euler arrays."""
    qa, qb = rotkit.quat_from_euler(before, ORDER), rotkit.quat_from_euler(after, ORDER)
    return float(np.degrees(rotkit.quat_angle(qa, qb).max()))


def select_rig(rig):
    blender_session.select_pose_bones(rig)


def blender_filter(rig):
    win = bpy.context.window_manager.windows[0]
    area = win.screen.areas[0]
    old = area.type
    area.type = "GRAPH_EDITOR"
    for fc in action_api.fcurves(rig):
        fc.select = True
    region = next(r for r in area.regions if r.type == "WINDOW")
    t0, c0 = time.perf_counter(), time.process_time()
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.graph.euler_filter()
    dt, cpu = time.perf_counter() - t0, time.process_time() - c0
    area.type = old
    return dt, cpu


def frame_loop(rig, frames):
    """The peer's second half: every frame, each bone's compatible Euler set keyed where it differs."""
    scene = bpy.context.scene
    prev = {}
    t0 = time.perf_counter()
    for f in range(1, frames + 1):
        scene.frame_set(f)
        for pb in rig.pose.bones:
            p = prev.get(pb.name)
            e = pb.matrix_basis.to_euler(ORDER, p) if p is not None else pb.matrix_basis.to_euler(ORDER)
            if max(abs(a - b) for a, b in zip(e, pb.rotation_euler, strict=True)) > 1e-4:
                pb.rotation_euler = e
                pb.keyframe_insert("rotation_euler", frame=f)
            prev[pb.name] = e
    return time.perf_counter() - t0


def time_ours(rig, per_frame):
    select_rig(rig)
    t0, c0 = time.perf_counter(), time.process_time()
    if PROFILE:
        import cProfile
        import pstats

        prof = cProfile.Profile()
        r = prof.runcall(bpy.ops.anim.rotkit_euler_filter, per_frame=per_frame)
        pstats.Stats(prof).sort_stats("cumulative").print_stats(25)
    else:
        r = bpy.ops.anim.rotkit_euler_filter(per_frame=per_frame)
    dt, cpu = time.perf_counter() - t0, time.process_time() - c0
    assert r == {"FINISHED"}, r
    bpy.ops.object.mode_set(mode="OBJECT")
    return dt, cpu


def time_blender(rig):
    select_rig(rig)
    dt, cpu = blender_filter(rig)
    bpy.ops.object.mode_set(mode="OBJECT")
    return dt, cpu


def run_size(bones, frames, peer_frames, per_frame, repeats):
    """Ours and Blender's filter on fresh copies of the same rig, `repeats` rounds (the order alternating),
    best of the rounds each (single calls of ~0.1 s swing with this machine's other work); the ratio of the
    bests, and each round's own ratio beside it. The peer once, on its own copy."""
    angles = naive_motion(bones, frames)
    source = angles.astype(np.float32).astype(np.float64)
    row = {"bones": bones, "frames": frames, "keys": 3 * bones * frames, "flips_in_source": flips_left(source),
           "rounds": []}
    for k in range(repeats):
        bpy.ops.wm.read_homefile(use_empty=True)
        rigs = {name: make_rig(name, angles) for name in ("Ours", "Blender")}
        bpy.ops.object.mode_set(mode="OBJECT")
        rnd = {}
        for name in ("Ours", "Blender") if k % 2 == 0 else ("Blender", "Ours"):
            rnd[name] = time_ours(rigs[name], per_frame) if name == "Ours" else time_blender(rigs[name])
        row["rounds"].append({"ours_s": rnd["Ours"][0], "blender_s": rnd["Blender"][0],
                              "ours_cpu_s": rnd["Ours"][1], "blender_cpu_s": rnd["Blender"][1],
                              "ours_over_blender": rnd["Ours"][0] / rnd["Blender"][0]})
        if k == 0:
            for name in ("Ours", "Blender"):
                result = read_angles(rigs[name], frames)
                row[f"{name.lower()}_flips_left"] = flips_left(result)
                row[f"{name.lower()}_motion_change_deg"] = motion_change(source, result)
    for key in ("ours_s", "blender_s", "ours_cpu_s", "blender_cpu_s"):
        row[key] = min(r[key] for r in row["rounds"])

    # The peer on the first peer_frames frames of its own copy (Blender's filter on all of it first).
    bpy.ops.wm.read_homefile(use_empty=True)
    peer = make_rig("Peer", angles)
    bpy.ops.object.mode_set(mode="OBJECT")
    select_rig(peer)
    peer_filter = blender_filter(peer)[0]
    bpy.ops.object.mode_set(mode="OBJECT")
    n = min(frames, peer_frames)
    loop = frame_loop(peer, n)
    row["peer_s"] = peer_filter + loop * frames / n
    row["peer_frames_timed"] = n
    row["peer_over_ours"] = row["peer_s"] / row["ours_s"]
    row["ours_over_blender"] = row["ours_s"] / row["blender_s"]
    row["ours_over_blender_cpu"] = row["ours_cpu_s"] / row["blender_cpu_s"]
    row["ours_over_blender_per_round"] = [round(r["ours_over_blender"], 3) for r in row["rounds"]]
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bones", type=int, default=100)
    ap.add_argument("--frames", type=int, nargs="+", default=[1000, 10000])
    ap.add_argument("--peer-frames", type=int, default=200, help="frames the frame_set loop is timed on")
    ap.add_argument("--samples-per-frame", type=int, default=8)
    ap.add_argument("--profile", action="store_true", help="print a cProfile of our operator")
    ap.add_argument("--repeats", type=int, default=3, help="rounds on fresh rigs; best of them each")
    args = ap.parse_args()
    rows = [run_size(args.bones, f, args.peer_frames, args.samples_per_frame, args.repeats) for f in args.frames]
    out = {"blender": bpy.app.version_string, "samples_per_frame": args.samples_per_frame, "rows": rows,
           "targets": {"peer_over_ours_at_least": 20, "ours_over_blender_at_most": 2}}
    path = ROOT / "out" / "bench" / "euler_filter.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    head = (f"{'bones':>5} {'frames':>6} {'ours s':>8} {'blender s':>9} {'peer s':>8} {'peer/ours':>9} "
            f"{'ours/blender':>12} {'flips src':>9} {'left ours':>9} {'left bl.':>8} {'moved ours':>10} "
            f"{'moved bl.':>9} {'cpu o/b':>7}")
    print(head)
    for r in rows:
        print(f"{r['bones']:>5} {r['frames']:>6} {r['ours_s']:>8.3f} {r['blender_s']:>9.3f} {r['peer_s']:>8.2f} "
              f"{r['peer_over_ours']:>9.1f} {r['ours_over_blender']:>12.2f} {r['flips_in_source']:>9} "
              f"{r['ours_flips_left']:>9} {r['blender_flips_left']:>8} {r['ours_motion_change_deg']:>10.2g} "
              f"{r['blender_motion_change_deg']:>9.2g} {r['ours_over_blender_cpu']:>7.2f}")
    for r in rows:
        print(f"{r['frames']} frames, ours/blender in each round: {r['ours_over_blender_per_round']}")
    print(f"wrote {path}")
    sys.stdout.flush()
    import os

    os._exit(0)  # the bpy module's exit can hang (README)


if __name__ == "__main__":
    main()
