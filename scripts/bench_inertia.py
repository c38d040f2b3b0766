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
   Also float32 positions (widened inside rotkit) and the kernels of each narrower instruction set
   this CPU runs (ROTKIT_MASS_ISA=sse2 / avx2, each in its own process, ratios taken there).
2. The Blender operator Compute Mass Properties end to end on the 10^6-triangle
   torus (the same arrays as 1, as a Blender mesh; also as 5 * 10^5 quads), in headless Blender with
   the built extension installed into a temporary user dir, split into copy-out (evaluated mesh ->
   arrays) and compute, with the copy-out's phases timed one by one and the kernel alone
   (rotkit.mass_properties on the same float64 arrays, in the same process) as the peer.
Writes out/bench/inertia.json and prints it, with a table.

  .venv/bin/python scripts/bench_inertia.py [--kernel-only]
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
    tag = f"cp{sys.version_info.major}{sys.version_info.minor}"  # the wheel of this Python (dist has two)
    wheel = sorted((ROOT / "dist").glob(f"rotkit-*-{tag}-*.whl"))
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


def cpu_time(fn):
    """CPU seconds of one call, all of this process's threads (time.process_time): on a shared,
    overloaded machine the wall time of a two-thread kernel waits for the other tenants; its CPU
    time does not. Reported beside the wall-time ratios, never instead of them."""
    t = time.process_time()
    fn()
    return time.process_time() - t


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
half = len(F) // 2  # the same surface as quads: torus() lists the quads' first halves, then their second
Q = np.concatenate([F[:half], F[half:, 2:]], 1)  # (a, b, c) + (a, c, d) -> (a, b, c, d)
mq = bpy.data.meshes.new("TorusQuads")
mq.vertices.add(len(V))
mq.vertices.foreach_set("co", V.ravel().astype(np.float32))
mq.loops.add(Q.size)
mq.loops.foreach_set("vertex_index", Q.ravel().astype(np.int32))
mq.polygons.add(len(Q))
mq.polygons.foreach_set("loop_start", np.arange(0, Q.size, 4, dtype=np.int32))
mq.update(calc_edges=True)
oq = bpy.data.objects.new("TorusQuads", mq)
bpy.context.scene.collection.objects.link(oq)
import rotkit
pkg = "bl_ext.user_default.rotation_toolkit"
meshes = sys.modules[pkg + ".blender.meshes"]
measure = sys.modules[pkg + ".features.inertia.measure"]
transforms = sys.modules[pkg + ".blender.transforms"]
V64 = np.ascontiguousarray(V, dtype=np.float64)
F32 = F.astype(np.int32)
out = {"triangles": n, "isa": rotkit.MASS_KERNEL_ISA}
for obj in (ob, oq):
    for o in bpy.context.scene.objects:
        o.select_set(o is obj)
    bpy.context.view_layer.objects.active = obj
    dg = bpy.context.evaluated_depsgraph_get()
    runs = []
    for _ in range(5):
        # The operator end to end, and in the same round the kernel alone on the same triangles
        # (float64 positions, int32 indices: what a caller holding numpy arrays would pass).
        t = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):
            result = bpy.ops.object.rotkit_mass_properties(density=1.0)
        total = time.perf_counter() - t
        copy, compute = ops.LAST_TIMINGS[obj.name]
        t = time.perf_counter()
        rotkit.mass_properties(V64, F32)
        kernel = time.perf_counter() - t
        # The copy-out's phases one by one (what measure.compute does).
        ph = {}
        t = time.perf_counter()
        with meshes.evaluated_mesh(obj, dg) as mesh:
            t1 = time.perf_counter(); ph["evaluated_mesh_s"] = t1 - t
            pts = meshes.mesh_positions(mesh)
            t2 = time.perf_counter(); ph["positions_f32_s"] = t2 - t1
            measure._fingerprint(obj, mesh, pts, True)
            t3 = time.perf_counter(); ph["fingerprint_s"] = t3 - t2
            tris = meshes.mesh_triangles(mesh, pts)
            t4 = time.perf_counter(); ph["triangles_s"] = t4 - t3
        M = transforms.matrix_to_array(obj.matrix_world)
        t5 = time.perf_counter()
        rotkit.mass_properties(pts, tris, transform=M)
        ph["mass_properties_f32_world_s"] = time.perf_counter() - t5
        runs.append({"total_s": total, "copy_out_s": copy, "compute_s": compute, "kernel_f64_s": kernel,
                     "total_over_kernel": total / kernel, "phases": ph, "result": sorted(result)})
    out[obj.name] = {"faces": len(obj.data.polygons), "runs": runs, "volume": obj.rotkit.mass.volume}
print("BENCH" + json.dumps(out))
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
    for name in ("Torus", "TorusQuads"):
        runs = data[name]["runs"][1:]  # the first run pays for first-call allocations
        ratios = sorted(r["total_over_kernel"] for r in runs)
        totals = sorted(r["total_s"] for r in runs)
        data[name]["median_total_over_kernel"] = ratios[len(ratios) // 2]
        data[name]["median_total_s"] = totals[len(totals) // 2]
        data[name]["median_phases_s"] = {
            k: sorted(r["phases"][k] for r in runs)[len(runs) // 2] for k in runs[0]["phases"]}
    data["targets"] = "total <= 3x the kernel (median of rounds) and < 0.05 s"
    return data


def narrower_isas(rotkit):
    """The kernel benchmark again under each narrower instruction set this CPU runs (own process)."""
    order = ["sse2", "avx2", "avx512"]
    here = rotkit.MASS_KERNEL_ISA
    out = {}
    for isa in order[: order.index(here)]:
        env = dict(os.environ, ROTKIT_MASS_ISA=isa)
        proc = subprocess.run([sys.executable, __file__, "--kernel-only"], env=env, capture_output=True, text=True,
                              timeout=900, stdin=subprocess.DEVNULL)
        line = [ln for ln in proc.stdout.splitlines() if ln.startswith("KERNEL")]
        out[isa] = json.loads(line[0][6:]) if line else {"failed": proc.stderr[-2000:]}
    return out


def table(out):
    rows = [("isa / clock", "rotkit/read int64", "int32", "quad order", "float32", "trimesh/rotkit")]
    keys = ("rotkit_over_read_sum", "rotkit_int32_over_read_sum", "rotkit_quad_order_over_read_sum",
            "rotkit_float32_over_read_sum")
    for isa, k in [(out["isa"], out), *out.get("narrower_isas", {}).items()]:
        if "ratios" not in k:
            continue
        r = k["ratios"]
        rows.append((isa + " wall", *(f"{r[n]['median']:.2f}" for n in keys),
                     f"{r['trimesh_over_rotkit']['median']:.1f}" if "trimesh_over_rotkit" in r else "-"))
        rows.append((isa + " cpu", *(f"{r['cpu_time'][n]['median']:.2f}" for n in keys), "-"))
    lines = [f"load average {out.get('load_average')} (2 cores shared)"]
    lines += ["  ".join(f"{c:>18}" for c in row) for row in rows]
    b = out.get("blender_operator", {})
    for name in ("Torus", "TorusQuads"):
        if name not in b:
            continue
        d = b[name]
        lines.append(f"Compute Mass Properties, {name} ({d['faces']} faces, isa {b['isa']}): median total "
                     f"{d['median_total_s'] * 1e3:.1f} ms = {d['median_total_over_kernel']:.2f}x the kernel; "
                     "phases (ms): "
                     + ", ".join(f"{k[:-2]} {v * 1e3:.1f}" for k, v in d["median_phases_s"].items()))
    return "\n".join(lines)


def main():
    kernel_only = "--kernel-only" in sys.argv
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
        out = {"machine": platform.machine(), "cpus": os.cpu_count(), "triangles": len(F), "vertices": len(V),
               "isa": rotkit.MASS_KERNEL_ISA}
        V32 = V.astype(np.float32)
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
            "rotkit_float32_s": lambda: rotkit.mass_properties(V32, F32),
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
            rnd.update({"cpu_" + name: cpu_time(fn) for name, fn in cases.items()})
            if k < SLOW_ROUNDS and not kernel_only:
                rnd.update({name: best(fn, 1) for name, fn in slow.items()})
            rounds.append(rnd)
        names = {n for r in rounds for n in r}
        t = {name: min(r[name] for r in rounds if name in r) for name in names}
        out["times"] = t
        out["load_average"] = os.getloadavg()

        def per_round(num, den):
            vals = sorted(r[num] / r[den] for r in rounds if num in r and den in r)
            return {"median": vals[len(vals) // 2], "range": [vals[0], vals[-1]], "rounds": len(vals)}

        out["ratios"] = {
            **({} if kernel_only else {
                "trimesh_over_rotkit": per_round("trimesh_s", "rotkit_int64_s"),
                "trimesh_no_gather_over_rotkit": per_round("trimesh_no_gather_s", "rotkit_int64_s")}),
            "rotkit_over_read_sum": per_round("rotkit_int64_s", "read_sum_s"),
            "rotkit_int32_over_read_sum": per_round("rotkit_int32_s", "read_sum_s"),
            "rotkit_quad_order_over_read_sum": per_round("rotkit_quad_order_s", "read_sum_s"),
            "rotkit_turned_corners_over_read_sum": per_round("rotkit_turned_corners_s", "read_sum_s"),
            "rotkit_float32_over_read_sum": per_round("rotkit_float32_s", "read_sum_s"),
            "rotkit_over_read_gather_sum": per_round("rotkit_int64_s", "read_gather_sum_s"),
            "cpu_time": {n: per_round("cpu_" + d, "cpu_read_sum_s") for n, d in (
                ("rotkit_over_read_sum", "rotkit_int64_s"), ("rotkit_int32_over_read_sum", "rotkit_int32_s"),
                ("rotkit_quad_order_over_read_sum", "rotkit_quad_order_s"),
                ("rotkit_float32_over_read_sum", "rotkit_float32_s"))},
            "targets": "trimesh_over_rotkit >= 20, rotkit_over_read <= 4",
        }
        if kernel_only:
            print("KERNEL" + json.dumps(out))
            return
        out["narrower_isas"] = narrower_isas(rotkit)
    out["blender_operator"] = blender_operator()
    dest = ROOT / "out" / "bench"
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "inertia.json").write_text(json.dumps(out, indent=2))
    print(json.dumps(out, indent=2))
    print(table(out))


if __name__ == "__main__":
    main()
