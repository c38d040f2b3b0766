#!/usr/bin/env python3
"""Benchmark of rotkit.mass_properties (issue 4), one run, peers on the same arrays.

  .venv/bin/python scripts/bench_inertia.py        (after scripts/build)

1. A closed 10^6-triangle torus (numpy arrays): rotkit.mass_properties against
   trimesh's mass_properties on the same arrays and against a plain read of the
   same arrays (numpy sums over them); also on the same triangles in quad order
   (each quad's two triangles together, as Blender gives them) and in quad order
   with each triangle starting at a random corner, for information:
   9 interleaved rounds (trimesh in the first 5), each
   ratio taken within a round and its median reported, with the best time of each.
2. The Blender operator Compute Mass Properties end to end on the 10^6-triangle
   torus (the same arrays as 1, as a Blender mesh), in headless Blender with the built extension installed into a
   temporary user dir, split into copy-out (evaluated mesh -> arrays) and compute.
Writes out/bench/inertia.json and prints it.
"""

import inspect
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 9
SLOW_ROUNDS = 5  # trimesh takes ~0.5 s a call


def _import_rotkit(tmp):
    wheel = sorted((ROOT / "dist").glob("rotkit-*.whl"))
    if not wheel:
        sys.exit("bench_inertia: no dist/rotkit-*.whl; run scripts/build first")
    with zipfile.ZipFile(wheel[-1]) as z:
        z.extractall(tmp)
    sys.path.insert(0, tmp)
    import rotkit

    return rotkit


def torus(M=1000, N=500, R=2.0, r=0.5):
    """Closed, outward-oriented torus grid: 2 M N triangles."""
    th = 2 * np.pi * np.arange(M) / M
    ph = 2 * np.pi * np.arange(N) / N
    T, P = np.meshgrid(th, ph, indexing="ij")
    V = np.stack(
        [(R + r * np.cos(P)) * np.cos(T), (R + r * np.cos(P)) * np.sin(T), r * np.sin(P)], -1
    ).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(M), np.arange(N), indexing="ij")
    a = i * N + j
    b = ((i + 1) % M) * N + j
    c = ((i + 1) % M) * N + (j + 1) % N
    d = i * N + (j + 1) % N
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V, F


def best(fn, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


BLENDER_SCRIPT = r"""
import contextlib, io, json, os, sys, time
import bpy
zip_path = sys.argv[1]
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
ops = sys.modules["bl_ext.user_default.rotation_toolkit.features.inertia.operators"]
import numpy as np
bpy.ops.wm.read_homefile(use_empty=True)
V, F = torus()  # Blender's primitives stop at 256 segments (and its 1024 x 512 UV sphere is not closed)
me = bpy.data.meshes.new("Torus")
me.vertices.add(len(V))
me.vertices.foreach_set("co", V.ravel().astype(np.float32))
me.loops.add(F.size)
me.loops.foreach_set("vertex_index", F.ravel().astype(np.int32))
me.polygons.add(len(F))
me.polygons.foreach_set("loop_start", np.arange(0, F.size, 3, dtype=np.int32))
me.update(calc_edges=True)
ob = bpy.data.objects.new("Torus", me)
bpy.context.scene.collection.objects.link(ob)
bpy.context.view_layer.objects.active = ob
ob.select_set(True)
ob.data.calc_loop_triangles()
n = len(ob.data.loop_triangles)
runs = []
for _ in range(3):
    t = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        result = bpy.ops.object.rotkit_mass_properties(density=1.0)
    total = time.perf_counter() - t
    copy, compute = ops.LAST_TIMINGS[ob.name]
    runs.append({"total_s": total, "copy_out_s": copy, "compute_s": compute, "result": sorted(result)})
print("BENCH" + json.dumps({"triangles": n, "runs": runs, "volume": ob.rotkit.mass.volume}))
"""


def blender_operator():
    zips = sorted((ROOT / "dist").glob("rotation_toolkit-*.zip"))
    if not zips:
        return {"skipped": "no dist/rotation_toolkit-*.zip"}
    with tempfile.TemporaryDirectory(prefix="rotkit-bench-user-") as user:
        env = dict(os.environ, BLENDER_USER_RESOURCES=user)
        proc = subprocess.run(
            [sys.executable, "-c", inspect.getsource(torus) + BLENDER_SCRIPT, str(zips[-1])],
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
            stdin=subprocess.DEVNULL,
        )
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith("BENCH")]
    if proc.returncode or not line:
        return {"failed": proc.stderr[-2000:]}
    data = json.loads(line[0][5:])
    fastest = min(data["runs"], key=lambda r: r["total_s"])
    data["best"] = fastest
    data["target_total_s"] = 0.5
    return data


def main():
    with tempfile.TemporaryDirectory(prefix="rotkit-bench-") as tmp:
        rotkit = _import_rotkit(tmp)
        import trimesh

        V, F = torus()
        F32 = F.astype(np.int32)
        # The same triangles in the order Blender's loop triangles (and most exporters) give them:
        # each quad's two triangles together, where torus() lists all first halves, then all second.
        half = len(F) // 2
        F_quads = np.stack([F[:half], F[half:]], 1).reshape(-1, 3)
        # And each of those turned to start at a random corner (the same triangles, the same
        # orientation), as meshes built face by face have them: torus() always starts at the
        # quad's first corner, so which corner is the smallest hardly varies.
        turn = np.random.default_rng(0).integers(0, 3, len(F_quads))
        F_turned = np.take_along_axis(F_quads, (np.arange(3)[None, :] + turn[:, None]) % 3, 1)
        out = {"machine": platform.machine(), "cpus": os.cpu_count(), "triangles": len(F), "vertices": len(V)}
        r = rotkit.mass_properties(V, F)
        ref = trimesh.triangles.mass_properties(V[F])
        out["agreement"] = {
            "volume_rel": abs(r.volume - ref.volume) / ref.volume,
            "inertia_rel": float(np.abs(r.inertia - ref.inertia).max() / np.abs(ref.inertia).max()),
        }
        cases = {
            "rotkit_int64_s": lambda: rotkit.mass_properties(V, F),
            "rotkit_int32_s": lambda: rotkit.mass_properties(V, F32),
            "rotkit_shell_s": lambda: rotkit.mass_properties(V, F, mode="shell"),
            "rotkit_quad_order_s": lambda: rotkit.mass_properties(V, F_quads),
            "rotkit_turned_corners_s": lambda: rotkit.mass_properties(V, F_turned),
            "read_sum_s": lambda: (V.sum(), F.sum()),
            "read_gather_sum_s": lambda: V[F].sum(),
        }
        tri = V[F]
        slow = {
            "trimesh_s": lambda: trimesh.triangles.mass_properties(V[F]),
            "trimesh_no_gather_s": lambda: trimesh.triangles.mass_properties(tri),
        }
        # Interleaved rounds: every case once per round, so a slow spell of this shared machine
        # hits all of them alike; each ratio is taken within a round, and the median reported.
        for fn in cases.values():  # warm-up: first-call allocations are not what is measured
            fn()
        rounds = []
        for k in range(REPEATS):
            rnd = {name: best(fn, 1) for name, fn in cases.items()}
            if k < SLOW_ROUNDS:
                rnd.update({name: best(fn, 1) for name, fn in slow.items()})
            rounds.append(rnd)
        t = {name: min(r[name] for r in rounds if name in r) for name in {**cases, **slow}}
        out["times"] = t

        def per_round(num, den):
            vals = sorted(r[num] / r[den] for r in rounds if num in r and den in r)
            return {"median": vals[len(vals) // 2], "range": [vals[0], vals[-1]], "rounds": len(vals)}

        out["ratios"] = {
            "trimesh_over_rotkit": per_round("trimesh_s", "rotkit_int64_s"),
            "trimesh_no_gather_over_rotkit": per_round("trimesh_no_gather_s", "rotkit_int64_s"),
            "rotkit_over_read_sum": per_round("rotkit_int64_s", "read_sum_s"),
            "rotkit_int32_over_read_sum": per_round("rotkit_int32_s", "read_sum_s"),
            "rotkit_quad_order_over_read_sum": per_round("rotkit_quad_order_s", "read_sum_s"),
            "rotkit_turned_corners_over_read_sum": per_round("rotkit_turned_corners_s", "read_sum_s"),
            "rotkit_over_read_gather_sum": per_round("rotkit_int64_s", "read_gather_sum_s"),
            "targets": "trimesh_over_rotkit >= 20, rotkit_over_read <= 4",
        }
    out["blender_operator"] = blender_operator()
    dest = ROOT / "out" / "bench"
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "inertia.json").write_text(json.dumps(out, indent=2))
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
