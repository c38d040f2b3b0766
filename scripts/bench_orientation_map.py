"""Benchmark: Bake Orientation Map against Cycles' own normal-map bake, same mesh, same size, one run.

    .venv/bin/python scripts/bench_orientation_map.py [--cases 100000:1024,1000000:2048]

Each case is a UV sphere of about T triangles baked at S x S: first the add-on's bake (the feature
function the operator calls: read the evaluated mesh and Blender's tangents, rasterize in rotkit,
write the image), then bpy.ops.object.bake(type='NORMAL') with Cycles on the CPU, samples = 1,
the same margin, into an image of the same size. Writes out/bench/orientation_map.json and prints
the table with the ratio (Cycles time / ours).
"""

import argparse
import importlib
import json
import math
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "bench"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(OUT / "blender-user-omap")
bake_mod = importlib.import_module(blender_session.MODULE + ".features.orientation_map.bake")
om = importlib.import_module(blender_session.MODULE + ".core.orientation_map")
nodes = importlib.import_module(blender_session.MODULE + ".features.orientation_map.nodes")

MARGIN = 16


def sphere(triangles):
    """A UV sphere with segments = 2 rings, about `triangles` loop triangles."""
    bpy.ops.wm.read_homefile(use_empty=True)
    rings = max(8, int(round(math.sqrt(triangles / 4))))
    bpy.ops.mesh.primitive_uv_sphere_add(segments=2 * rings, ring_count=rings, radius=1.0)
    ob = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    ob.data.calc_loop_triangles()
    return ob, len(ob.data.loop_triangles)


def ours(ob, size):
    settings = om.BakeSettings(size, size, MARGIN, "OBJECT", "RGBA8")
    t0 = time.perf_counter()
    image, result, times = bake_mod.bake_object(ob, bpy.context.evaluated_depsgraph_get(), settings)
    total = time.perf_counter() - t0
    return total, times, result.covered_fraction


def cycles(ob, size):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    scene.render.bake.margin = MARGIN
    image = bpy.data.images.new("cycles_normal", size, size, float_buffer=False, is_data=True)
    mat = nodes.new_material("bake")
    tex = mat.node_tree.nodes.new("ShaderNodeTexImage")
    tex.image = image
    mat.node_tree.nodes.active = tex
    ob.data.materials.clear()
    ob.data.materials.append(mat)
    bpy.ops.object.select_all(action="DESELECT")
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob
    t0 = time.perf_counter()
    bpy.ops.object.bake(type="NORMAL", normal_space="TANGENT", margin=MARGIN, use_clear=True)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="100000:1024,1000000:2048",
                    help="comma-separated TRIANGLES:SIZE (default %(default)s)")
    args = ap.parse_args()
    rows = []
    for case in args.cases.split(","):
        tris, size = (int(x) for x in case.split(":"))
        ob, count = sphere(tris)
        t_ours, phases, covered = ours(ob, size)
        t_cycles = cycles(ob, size)
        rows.append({"triangles": count, "size": size, "margin": MARGIN, "ours_s": t_ours, "ours_phases_s": phases,
                     "covered_fraction": covered, "cycles_normal_bake_s": t_cycles,
                     "ratio_cycles_over_ours": t_cycles / t_ours})
        print(f"done {count} triangles at {size}: ours {t_ours:.2f} s, Cycles {t_cycles:.2f} s", flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    record = {"blender": bpy.app.version_string, "cpu_count": os.cpu_count(), "load_average": os.getloadavg(),
              "cycles": {"device": "CPU", "samples": 1, "type": "NORMAL", "normal_space": "TANGENT"},
              "ours": {"texel": "RGBA8", "space": "OBJECT"}, "rows": rows}
    (OUT / "orientation_map.json").write_text(json.dumps(record, indent=2))
    print(f"\nOrientation-map bake vs Cycles normal bake (Blender {bpy.app.version_string}, margin {MARGIN})")
    print(f"{'triangles':>10} {'size':>6} {'ours s':>8} {'read':>7} {'raster':>7} {'write':>7} {'Cycles s':>9} "
          f"{'Cycles/ours':>11}")
    for r in rows:
        p = r["ours_phases_s"]
        print(f"{r['triangles']:>10} {r['size']:>6} {r['ours_s']:>8.2f} {p['read']:>7.2f} {p['rasterize']:>7.2f} "
              f"{p['write']:>7.2f} {r['cycles_normal_bake_s']:>9.2f} {r['ratio_cycles_over_ours']:>10.1f}x")
    print(f"wrote {(OUT / 'orientation_map.json').relative_to(ROOT)}")
    sys.stdout.flush()
    os._exit(0)  # the bpy module's exit can hang (README)


if __name__ == "__main__":
    main()
