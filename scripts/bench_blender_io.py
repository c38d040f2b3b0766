"""Benchmark: the batch tool's `inertia` on one .blend against Blender's own open + save of the same
file, in the same run (issue 24: the conversion should add at most 0.5x of open + save).

A file with a closed 10^6-triangle torus is written once; then, in 3 interleaved rounds, each in a
fresh process (as the batch tool's workers are): (a) Blender opens the file and saves it to a
temporary path (bpy.ops.wm.open_mainfile + save_as_mainfile), (b) `scripts/batch inertia FILE
--force -q` (one worker: open, evaluate, mass properties, JSON/CSV). Both include starting Python
and importing bpy. Reports the median of (b) / (a) and of ((b) - (a)) / (a).
Writes out/bench/blender_io.json.
  .venv/bin/python scripts/bench_blender_io.py
"""

import json
import os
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
import sys, bpy
bpy.ops.wm.open_mainfile(filepath=sys.argv[1])
bpy.ops.wm.save_as_mainfile(filepath=sys.argv[2], copy=True)
"""


def timed(cmd, env):
    t = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900, stdin=subprocess.DEVNULL)
    if proc.returncode:
        sys.exit(f"bench_blender_io: {cmd[:3]} failed:\n{proc.stderr[-2000:]}")
    return time.perf_counter() - t


def main():
    py = sys.executable
    with tempfile.TemporaryDirectory(prefix="rotkit-bench-io-") as tmp:
        blend = os.path.join(tmp, "torus.blend")
        env = dict(os.environ, ROTKIT_PYTHON=py)
        subprocess.run([py, "-c", MAKE, blend], check=True, capture_output=True, stdin=subprocess.DEVNULL)
        rounds = []
        for k in range(3):
            peer = timed([py, "-c", OPEN_SAVE, blend, os.path.join(tmp, f"copy{k}.blend")], env)
            ours = timed([str(ROOT / "scripts" / "batch"), "inertia", blend, "-o", os.path.join(tmp, "out"),
                          "--force", "-q"], env)
            rounds.append({"open_save_s": peer, "batch_inertia_s": ours})
    ratios = sorted(r["batch_inertia_s"] / r["open_save_s"] for r in rounds)
    added = sorted((r["batch_inertia_s"] - r["open_save_s"]) / r["open_save_s"] for r in rounds)
    out = {"file": "1M-triangle torus", "rounds": rounds, "median_batch_over_open_save": ratios[1],
           "median_added_over_open_save": added[1], "load_average": os.getloadavg(),
           "target": "added <= 0.5x of open + save"}
    dest = ROOT / "out" / "bench"
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "blender_io.json").write_text(json.dumps(out, indent=2))
    for r in rounds:
        print(f"open+save {r['open_save_s']:.2f} s   batch inertia {r['batch_inertia_s']:.2f} s")
    print(f"median batch/open+save {ratios[1]:.2f}x, added {added[1]:.2f}x of open+save (target <= 0.5x)")


if __name__ == "__main__":
    main()
