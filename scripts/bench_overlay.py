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
        },
        "bone_triads": bench_triads(rng, rotkit),
        "tangent_frames": bench_tangents(rng, rotkit),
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
    a = report["armature_cache"]
    print(
        f"armature cache  {a['bones']:>7} bones: rebuild {a['rebuild_ms']:.2f} ms, warm refresh "
        f"{a['warm_refresh_ms']:.3f} ms, warm redraw (CPU side) {a['warm_redraw_cpu_ms']:.3f} ms"
    )
    print(f"wrote {(OUT / 'overlay.json').relative_to(ROOT)}")


if __name__ == "__main__":
    main()
