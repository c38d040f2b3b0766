"""Benchmark: overlay geometry built by rotkit vs the same geometry built in
plain Python with mathutils (the way most add-ons do it), in the same run.

Run with the project's Python after scripts/build:
    .venv/bin/python scripts/bench_overlay.py
Installs dist/rotation_toolkit-*.zip into a fresh Blender user directory under
out/bench/ (so rotkit and mathutils come from the same Blender), then times
  * 10,000 bone triads from world matrices   (target: 5 ms)
  * 100,000 tangent frames from corner data  (target: 20 ms)
  * the cache refresh of a 10,000-bone armature with warm caches (what each
    depsgraph update costs when nothing shown changed)
and writes out/bench/overlay.json. A redraw itself needs a GPU, which
background Blender does not have, so the draw call is not timed here.
"""

import json
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "bench"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(OUT / "blender-user")
MODULE = blender_session.MODULE
import numpy as np  # noqa: E402
from mathutils import Matrix, Vector  # noqa: E402


def best(fn, repeat):
    """Best wall time (s) of `repeat` calls, and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


RGB = ((1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0))
LEFT = ((1.0, 0.55, 0.0, 1.0), (0.0, 0.9, 0.9, 1.0), (0.55, 0.55, 1.0, 1.0))


def triads_mathutils(matrices, size):
    pos, col = [], []
    for m in matrices:
        o = m.translation
        for axis in range(3):
            pos.append(o[:])
            pos.append((o + m.col[axis].xyz.normalized() * size)[:])
            col.append(RGB[axis])
            col.append(RGB[axis])
    return pos, col


def tangents_mathutils(points, tangents, signs, normals, size):
    pos, col = [], []
    for p, t, s, n in zip(points, tangents, signs, normals, strict=True):
        p, t, n = Vector(p), Vector(t).normalized(), Vector(n).normalized()
        b = n.cross(t).normalized() * (1.0 if s >= 0 else -1.0)
        c = RGB if s >= 0 else LEFT
        for axis, d in enumerate((t, b, n)):
            pos.append(p[:])
            pos.append((p + d * size)[:])
            col.append(c[axis])
            col.append(c[axis])
    return pos, col


def bench_triads(rng, rotkit):
    n = 10_000
    m = np.zeros((n, 4, 4))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    m[:, 0] = np.stack(
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), rng.normal(size=n)], 1
    )
    m[:, 1] = np.stack(
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x), rng.normal(size=n)], 1
    )
    m[:, 2] = np.stack(
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y), rng.normal(size=n)], 1
    )
    m[:, 3, 3] = 1.0
    as_mathutils = [Matrix(row.tolist()) for row in m]  # what an add-on has in hand (pb.matrix etc.)
    t_native, (pos, col) = best(lambda: rotkit.triad_lines(m, size=0.1), 20)
    t_python, (ppos, pcol) = best(lambda: triads_mathutils(as_mathutils, 0.1), 3)
    return {
        "count": n,
        "rotkit_ms": 1e3 * t_native,
        "mathutils_ms": 1e3 * t_python,
        "speedup": t_python / t_native,
        "target_ms": 5.0,
        "meets_target": 1e3 * t_native <= 5.0,
        "max_abs_diff": float(np.abs(pos - np.array(ppos)).max()),
        "colors_equal": bool(np.array_equal(col, np.array(pcol, dtype=np.float32))),
    }


def bench_tangents(rng, rotkit):
    n = 100_000
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    t = rng.normal(size=(n, 3))
    t -= np.sum(t * normals, axis=1, keepdims=True) * normals
    signs = np.where(rng.uniform(size=n) < 0.2, -1.0, 1.0)
    pts = rng.normal(size=(n, 3))
    lists = (pts.tolist(), t.tolist(), signs.tolist(), normals.tolist())  # not timed: the peer's input
    t_native, (pos, col) = best(lambda: rotkit.tangent_frame_lines(pts, t, signs, normals, size=0.05), 20)
    t_python, (ppos, pcol) = best(lambda: tangents_mathutils(*lists, 0.05), 2)
    return {
        "count": n,
        "rotkit_ms": 1e3 * t_native,
        "mathutils_ms": 1e3 * t_python,
        "speedup": t_python / t_native,
        "target_ms": 20.0,
        "meets_target": 1e3 * t_native <= 20.0,
        "max_abs_diff": float(np.abs(pos - np.array(ppos)).max()),
        "colors_equal": bool(np.allclose(col, np.array(pcol, dtype=np.float32))),
    }


def bench_tangents_end_to_end(rotkit):
    """Tangent frames of a 10^5-corner UV-mapped grid, Blender data to GPU-ready arrays (the builder
    the overlay runs: to_mesh, the tangent inputs read once in bulk and fingerprinted, where the mesh
    changed rotkit.mikktspace_tangents on them, tangent_frame_lines moving the frames to world space)
    against the core build alone (tangent_frame_lines on the same object-space frames, already in
    arrays -- float32 as the builder keeps them, read in place --, transform=), in alternating
    rounds: cold (the mesh changed: its frames computed again) and warm (the object moved or is
    animated: the frames kept); with the builder's phases timed one by one, and Blender's
    calc_tangents + per-loop reads (the path the builder took before) timed on the same mesh as the
    reference, with the worst angle between the two paths' tangents."""
    builders = sys.modules[f"{MODULE}.features.overlay.builders"]
    meshes = sys.modules[f"{MODULE}.blender.meshes"]
    transforms = sys.modules[f"{MODULE}.blender.transforms"]
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=159, y_subdivisions=159, size=2.0, calc_uvs=True)
    ob = bpy.context.active_object  # 158 x 158 quads: 99,856 corners
    ob.rotation_euler = (0.3, 0.2, 0.1)
    bpy.context.view_layer.update()
    dg = bpy.context.evaluated_depsgraph_get()
    ob_eval = ob.evaluated_get(dg)
    s = bpy.context.scene.rotkit_overlay
    budget = 10**7
    entry = builders._tangent_frames(ob, ob_eval, s, budget)
    mesh = ob_eval.to_mesh()
    t = meshes.mesh_corner_tangents_native(mesh)
    ob_eval.to_mesh_clear()
    m = transforms.matrix_to_array(ob_eval.matrix_world)
    args = (t["points"], t["tangents"], t["bitangent_signs"], t["normals"])
    rounds = {"cold": [], "warm": []}
    for _ in range(7):
        for kind in ("cold", "warm"):
            if kind == "cold":
                builders.CORNER_FRAMES.clear()
            t0 = time.perf_counter()
            builders._tangent_frames(ob, ob_eval, s, budget)
            t1 = time.perf_counter()
            rotkit.tangent_frame_lines(*args, size=s.frame_size, transform=m)
            t2 = time.perf_counter()
            rounds[kind].append((t1 - t0, t2 - t1))
    phases = {}
    for _ in range(5):
        p = {}
        t0 = time.perf_counter()
        mesh = ob_eval.to_mesh()
        t1 = time.perf_counter()
        p["to_mesh_s"] = t1 - t0
        inputs = meshes.tangent_inputs(mesh)
        t2 = time.perf_counter()
        p["read_inputs_s"] = t2 - t1
        meshes.tangent_inputs_fingerprint(mesh, inputs)
        t3 = time.perf_counter()
        p["fingerprint_s"] = t3 - t2
        tt = meshes.mesh_corner_tangents_native(mesh, inputs)
        t4 = time.perf_counter()
        p["our_tangents_s"] = t4 - t3  # face sizes, rotkit.mikktspace_tangents, the points per corner
        sizes = meshes.mesh_face_sizes(mesh, corner=inputs["corner_verts"])
        t4a = time.perf_counter()
        rotkit.mikktspace_tangents(inputs["positions"], inputs["corner_verts"], sizes, inputs["corner_normals"],
                                   inputs["corner_uvs"])
        t4b = time.perf_counter()
        p["of_which_face_sizes_s"] = t4a - t4
        p["of_which_mikktspace_kernel_s"] = t4b - t4a
        t5 = time.perf_counter()
        rotkit.tangent_frame_lines(tt["points"], tt["tangents"], tt["bitangent_signs"], tt["normals"],
                                   size=s.frame_size, transform=m)
        t6 = time.perf_counter()
        p["core_build_s"] = t6 - t5
        # The reference: Blender's calc_tangents alone, and with the per-loop reads (the old path).
        mesh.calc_tangents(uvmap=mesh.uv_layers.active.name)
        mesh.free_tangents()
        t7 = time.perf_counter()
        p["blender_calc_tangents_alone_s"] = t7 - t6
        ref = meshes.mesh_corner_tangents(mesh)
        p["blender_calc_tangents_and_reads_s"] = time.perf_counter() - t7
        ob_eval.to_mesh_clear()
        for k, v in p.items():
            phases[k] = min(phases.get(k, 1e9), v)
    a, b = tt["tangents"], ref["tangents"]
    worst = float(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b)).max())
    signs_equal = bool(np.array_equal(tt["bitangent_signs"], ref["bitangent_signs"]))

    def summary(rs):
        ratios = sorted(a / b for a, b in rs)
        return {"median_end_to_end_over_core": ratios[len(ratios) // 2],
                "best_end_to_end_ms": 1e3 * min(a for a, _ in rs), "best_core_ms": 1e3 * min(b for _, b in rs)}

    cold, warm = summary(rounds["cold"]), summary(rounds["warm"])
    return {
        "corners": len(args[2]),
        "frames_built": entry.frames,
        "cold": cold,
        "warm": warm,
        # (the keys the table and earlier notes read: the cold build, the one that runs calc_tangents)
        "median_end_to_end_over_core": cold["median_end_to_end_over_core"],
        "best_end_to_end_ms": cold["best_end_to_end_ms"],
        "best_core_ms": cold["best_core_ms"],
        "phases_best_ms": {k: 1e3 * v for k, v in phases.items()},
        "ours_over_blender_tangents": phases["our_tangents_s"] / phases["blender_calc_tangents_and_reads_s"],
        "worst_angle_vs_blender_rad": worst,
        "signs_equal_blender": signs_equal,
        "target": "end to end <= 3x the core build",
    }


def bench_warm_refresh():
    cache = sys.modules[f"{MODULE}.features.overlay.cache"]
    bpy.ops.wm.read_homefile(use_empty=True)
    arm = bpy.data.armatures.new("Rig")
    ob = bpy.data.objects.new("Rig", arm)
    bpy.context.scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    for i in range(10_000):
        eb = arm.edit_bones.new(f"B{i}")
        eb.head = (i % 100, i // 100, 0.0)
        eb.tail = (i % 100, i // 100, 0.5)
    bpy.ops.object.mode_set(mode="OBJECT")
    s = bpy.context.scene.rotkit_overlay
    s.bone_triads = True
    s.object_triads = False
    s.enabled = True
    dg = bpy.context.evaluated_depsgraph_get()
    scene = bpy.context.scene

    def cold():
        cache.invalidate_all()
        cache.refresh(scene, dg)

    t_cold, _ = best(cold, 5)
    t_warm, _ = best(lambda: cache.refresh(scene, dg), 20)
    frames = cache.CACHE.frames
    return {
        "bones": frames,
        "rebuild_ms": 1e3 * t_cold,
        "warm_refresh_ms": 1e3 * t_warm,
        "warm_redraw_cpu_ms": 1e3 * warm_redraw_cpu(scene),
    }


class _StandInGpu:
    """Accepts every gpu call and does nothing: what remains is the callback's own Python cost."""

    def __getattr__(self, name):
        return lambda *args, **kwargs: self

    shader = property(lambda self: self)
    state = property(lambda self: self)


def warm_redraw_cpu(scene):
    """CPU time of one redraw with warm caches, GPU work stubbed out (background Blender has no GPU)."""
    from types import SimpleNamespace

    draw = sys.modules[f"{MODULE}.features.overlay.draw"]
    saved = draw.gpu, draw._make_batch, draw._shader
    draw.gpu, draw._shader = _StandInGpu(), None
    draw._make_batch = lambda shader, entry: SimpleNamespace(draw=lambda s: None)
    try:
        ctx = SimpleNamespace(scene=scene, region=SimpleNamespace(width=1920, height=1080))
        draw.draw_in(ctx)  # builds the (stand-in) batches once
        t, _ = best(lambda: draw.draw_in(ctx), 50)
    finally:
        draw.gpu, draw._make_batch, draw._shader = saved
        draw._batches.clear()
    return t


def main() -> None:
    import rotkit

    rng = np.random.default_rng(6)
    report = {
        "machine": {
            "python": platform.python_version(),
            "cpu_count": os.cpu_count(),
            "blender": bpy.app.version_string,
            "load_average_1_5_15_min": os.getloadavg(),
        },
        "bone_triads": bench_triads(rng, rotkit),
        "tangent_frames": bench_tangents(rng, rotkit),
        "tangent_frames_end_to_end": bench_tangents_end_to_end(rotkit),
        "armature_cache": bench_warm_refresh(),
        "redraw": "warm_redraw_cpu_ms times the draw callback with gpu stubbed out (background Blender has "
        "no GPU); the GPU's own draw time is not measured",
    }
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "overlay.json").write_text(json.dumps(report, indent=2))
    for key in ("bone_triads", "tangent_frames"):
        r = report[key]
        print(
            f"{key:<15} {r['count']:>7}: rotkit {r['rotkit_ms']:7.2f} ms (target {r['target_ms']:.0f}), "
            f"mathutils {r['mathutils_ms']:8.1f} ms, ratio {r['speedup']:6.1f}x, max diff {r['max_abs_diff']:.1e}"
        )
    e = report["tangent_frames_end_to_end"]
    for kind, what in (("cold", "mesh changed"), ("warm", "object moved")):
        k = e[kind]
        print(f"tangent frames end to end ({what}), {e['corners']} corners: {k['best_end_to_end_ms']:.1f} ms, core "
              f"build {k['best_core_ms']:.1f} ms, median ratio {k['median_end_to_end_over_core']:.1f}x (target 3x)")
    print("  phases ms: " + ", ".join(f"{k[:-2]} {v:.1f}" for k, v in e["phases_best_ms"].items()))
    print(f"  our tangents / Blender's calc_tangents + reads: {e['ours_over_blender_tangents']:.2f}x; worst angle "
          f"{e['worst_angle_vs_blender_rad']:.1e} rad, signs equal: {e['signs_equal_blender']}")
    a = report["armature_cache"]
    print(
        f"armature cache  {a['bones']:>7} bones: rebuild {a['rebuild_ms']:.2f} ms, warm refresh "
        f"{a['warm_refresh_ms']:.3f} ms, warm redraw (CPU side) {a['warm_redraw_cpu_ms']:.3f} ms"
    )
    print(f"load average at the start: {report['machine']['load_average_1_5_15_min'][0]:.2f}")
    print(f"wrote {(OUT / 'overlay.json').relative_to(ROOT)}")


if __name__ == "__main__":
    main()
