"""Benchmark: the batch tool's per-file time for `inertia` against Blender's own open + save of the
same file, in the same run (issue 24: the conversion should add at most 0.5x of open + save).

A file with a closed 10^6-triangle torus is written and copied K times (default 5). In 3 interleaved
rounds:
  peer   one Python process with bpy opens each copy and saves it to a temporary path
         (bpy.ops.wm.open_mainfile + save_as_mainfile), each file timed;
  ours   `scripts/batch inertia COPIES -o OUT --force -j 1 -q` (one worker: per file open, evaluate,
         mass properties, JSON/CSV), each file's phases read from the run's log (rotkit-batch.jsonl:
         open, task, record), plus the whole run's wall time.
Per-file figures are medians over the files (Python start-up and `import bpy`, ~2 s, are paid once
per worker, not per file, in both). Reports our per-file time / open + save and what we add:
(ours - open + save) / open + save. Also, for reference, the one-file wall times as before
(a fresh process each: start-up included).
Writes out/bench/blender_io.json.
  .venv/bin/python scripts/bench_blender_io.py [--copies K]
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

MAKE = r"""
import sys, numpy as np, bpy
M, N = 1000, 500
th = 2 * np.pi * np.arange(M) / M; ph = 2 * np.pi * np.arange(N) / N
T, P = np.meshgrid(th, ph, indexing="ij")
V = np.stack([(2 + .5 * np.cos(P)) * np.cos(T), (2 + .5 * np.cos(P)) * np.sin(T), .5 * np.sin(P)], -1).reshape(-1, 3)
i, j = np.meshgrid(np.arange(M), np.arange(N), indexing="ij")
a = i * N + j; b = ((i + 1) % M) * N + j; c = ((i + 1) % M) * N + (j + 1) % N; d = i * N + (j + 1) % N
F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
bpy.ops.wm.read_homefile(use_empty=True)
me = bpy.data.meshes.new("Torus"); me.vertices.add(len(V)); me.vertices.foreach_set("co", V.ravel().astype(np.float32))
me.loops.add(F.size); me.loops.foreach_set("vertex_index", F.ravel().astype(np.int32))
me.polygons.add(len(F)); me.polygons.foreach_set("loop_start", np.arange(0, F.size, 3, dtype=np.int32))
me.update(calc_edges=True)
ob = bpy.data.objects.new("Torus", me); bpy.context.scene.collection.objects.link(ob)
bpy.ops.wm.save_as_mainfile(filepath=sys.argv[1])
"""

OPEN_SAVE = r"""
import json, sys, time, bpy
out = []
for src in sys.argv[2:]:
    t0 = time.perf_counter()
    bpy.ops.wm.open_mainfile(filepath=src)
    t1 = time.perf_counter()
    bpy.ops.wm.save_as_mainfile(filepath=src + ".copy.blend", copy=True)
    t2 = time.perf_counter()
    out.append({"open_s": t1 - t0, "save_s": t2 - t1})
open(sys.argv[1], "w").write(json.dumps(out))
"""


def timed(cmd, env):
    t = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900, stdin=subprocess.DEVNULL)
    if proc.returncode:
        sys.exit(f"bench_blender_io: {cmd[:3]} failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return time.perf_counter() - t


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--copies", type=int, default=5)
    args = ap.parse_args()
    py = sys.executable
    with tempfile.TemporaryDirectory(prefix="rotkit-bench-io-") as tmp:
        tmp = Path(tmp)
        blend = tmp / "torus.blend"
        env = dict(os.environ, ROTKIT_PYTHON=py)
        subprocess.run([py, "-c", MAKE, str(blend)], check=True, capture_output=True, stdin=subprocess.DEVNULL)
        (tmp / "in").mkdir()
        copies = []
        for k in range(args.copies):
            dst = tmp / "in" / f"torus{k}.blend"
            shutil.copyfile(blend, dst)
            copies.append(dst)
        rounds = []
        for k in range(3):
            peer_json = tmp / f"peer{k}.json"
            peer_wall = timed([py, "-c", OPEN_SAVE, str(peer_json), *map(str, copies)], env)
            peer = json.loads(peer_json.read_text())
            out = tmp / f"out{k}"
            ours_wall = timed([str(ROOT / "scripts" / "batch"), "inertia", *map(str, copies), "-o", str(out),
                               "--force", "-j", "1", "-q"], env)
            log = [json.loads(line) for line in (out / "rotkit-batch.jsonl").read_text().splitlines()]
            phases = [e["phases"] for e in log if e.get("status") == "ok"]
            assert len(phases) == len(copies), log
            rounds.append({
                "peer_wall_s": peer_wall, "ours_wall_s": ours_wall,
                "peer_open_s": median([p["open_s"] for p in peer]), "peer_save_s": median([p["save_s"] for p in peer]),
                "peer_per_file_s": median([p["open_s"] + p["save_s"] for p in peer]),
                "ours_open_s": median([p["open"] for p in phases]), "ours_task_s": median([p["task"] for p in phases]),
                "ours_record_s": median([p["record"] for p in phases]),
                "ours_per_file_s": median([sum(p.values()) for p in phases]),
            })
    for r in rounds:
        r["ratio"] = r["ours_per_file_s"] / r["peer_per_file_s"]
        r["added"] = (r["ours_per_file_s"] - r["peer_per_file_s"]) / r["peer_per_file_s"]
    out = {"file": "1M-triangle torus", "copies": args.copies, "rounds": rounds,
           "median_per_file_over_open_save": median([r["ratio"] for r in rounds]),
           "median_added_over_open_save": median([r["added"] for r in rounds]),
           "median_wall_over_peer_wall": median([r["ours_wall_s"] / r["peer_wall_s"] for r in rounds]),
           "load_average": os.getloadavg(), "target": "added <= 0.5x of open + save (per file)"}
    dest = ROOT / "out" / "bench"
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "blender_io.json").write_text(json.dumps(out, indent=2))
    print(f"{'round':>5} {'open+save':>10} {'(open':>7} {'save)':>6} {'ours/file':>10} {'(open':>7} {'task':>6} "
          f"{'record)':>8} {'ratio':>6} {'added':>6} {'walls peer/ours':>16}")
    for k, r in enumerate(rounds):
        print(f"{k:>5} {r['peer_per_file_s']:>10.3f} {r['peer_open_s']:>7.3f} {r['peer_save_s']:>6.3f} "
              f"{r['ours_per_file_s']:>10.3f} {r['ours_open_s']:>7.3f} {r['ours_task_s']:>6.3f} "
              f"{r['ours_record_s']:>8.3f} {r['ratio']:>6.2f} {r['added']:>6.2f} "
              f"{r['peer_wall_s']:>7.2f}/{r['ours_wall_s']:.2f}")
    print(f"per file: ours {out['median_per_file_over_open_save']:.2f}x open+save, adds "
          f"{out['median_added_over_open_save']:.2f}x of it (target <= 0.5x); whole runs "
          f"{out['median_wall_over_peer_wall']:.2f}x")


if __name__ == "__main__":
    main()
