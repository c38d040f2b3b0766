"""Accuracy of the "Orientation Map" node group in Cycles against the mesh itself.

    .venv/bin/python scripts/accuracy_orientation_map.py

A UV sphere (64 x 32, smooth, rotated) baked to a 1024 x 1024 orientation map (RGBA8 and HALF); Cycles'
Emit bake (256 x 256) of the group's Normal against the Geometry node's normal and of its Tangent
against the Tangent node (UV map), read with Closest and with Linear interpolation: the angle
between them per texel (mean, 99th percentile, max). Writes out/bench/orientation_map_decode.json.
"""

import importlib
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _ = blender_session.start(ROOT / "out" / "bench" / "blender-user-omap-accuracy")
nodes = importlib.import_module(blender_session.MODULE + ".features.orientation_map.nodes")
SIZE = 256


def sphere():
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32, radius=1.0)
    ob = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    ob.rotation_euler = (math.radians(20), 0.0, math.radians(30))
    return ob


def emit(ob, img, kind, interp):
    """Cycles' Emit bake of 0.5 v + 0.5 for v the group's output `kind`, or the Geometry normal
    ('geo'), or the Tangent node ('tan'); returns v per texel."""
    mat = nodes.new_material("m")
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    tex = nodes.texel_node(nt.nodes, img, interp)
    g = nt.nodes.new("ShaderNodeGroup")
    g.node_tree = nodes.orientation_map_group()
    nt.links.new(tex.outputs["Color"], g.inputs["Color"])
    nt.links.new(tex.outputs["Alpha"], g.inputs["Alpha"])
    if kind == "geo":
        src = nt.nodes.new("ShaderNodeNewGeometry").outputs["Normal"]
    elif kind == "tan":
        t = nt.nodes.new("ShaderNodeTangent")
        t.direction_type = "UV_MAP"
        t.uv_map = "UVMap"
        src = t.outputs[0]
    else:
        src = g.outputs[kind]
    h = nt.nodes.new("ShaderNodeVectorMath")
    h.operation = "MULTIPLY_ADD"
    h.inputs[1].default_value = (0.5, 0.5, 0.5)
    h.inputs[2].default_value = (0.5, 0.5, 0.5)
    nt.links.new(src, h.inputs[0])
    e = nt.nodes.new("ShaderNodeEmission")
    nt.links.new(h.outputs[0], e.inputs[0])
    o = nt.nodes.new("ShaderNodeOutputMaterial")
    nt.links.new(e.outputs[0], o.inputs[0])
    tgt = bpy.data.images.new("t", SIZE, SIZE, float_buffer=True)
    tn = nt.nodes.new("ShaderNodeTexImage")
    tn.image = tgt
    nt.nodes.active = tn
    ob.data.materials.clear()
    ob.data.materials.append(mat)
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    sc.cycles.device = "CPU"
    sc.cycles.samples = 1
    bpy.ops.object.bake(type="EMIT", margin=0)
    px = np.empty(SIZE * SIZE * 4, np.float32)
    tgt.pixels.foreach_get(px)
    return 2 * px.reshape(SIZE, SIZE, 4)[..., :3].astype(np.float64) - 1


def angles(a, b, mask):
    a, b = a[mask], b[mask]
    c = (a * b).sum(-1) / np.linalg.norm(a, axis=-1) / np.linalg.norm(b, axis=-1)
    d = np.degrees(np.arccos(np.clip(c, -1, 1)))
    return {"mean_deg": float(d.mean()), "p99_deg": float(np.percentile(d, 99)), "max_deg": float(d.max()),
            "texels": int(mask.sum())}


def main():
    rows = []
    for texel in ("RGBA8", "HALF"):
        ob = sphere()
        bpy.ops.object.rotkit_bake_orientation_map(width=1024, height=1024, margin=16, texel=texel)
        img = bpy.data.images[f"Sphere_orientation_object_{texel.lower()}"]
        for interp in ("Closest", "Linear"):
            geo, tan = emit(ob, img, "geo", interp), emit(ob, img, "tan", interp)
            mask = np.linalg.norm(geo, axis=-1) > 0.5  # texels Cycles baked
            rows.append({"texel": texel, "interpolation": interp,
                         "normal_vs_geometry": angles(emit(ob, img, "Normal", interp), geo, mask),
                         "tangent_vs_tangent_node": angles(emit(ob, img, "Tangent", interp), tan, mask)})
    out = ROOT / "out" / "bench" / "orientation_map_decode.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"blender": bpy.app.version_string, "rows": rows}, indent=2))
    heads = ("N mean", "N p99", "N max", "T mean", "T p99", "T max")
    print(f"{'texel':<6} {'interp':<8} " + " ".join(f"{h:>7}" for h in heads) + " (degrees)")
    for r in rows:
        n, t = r["normal_vs_geometry"], r["tangent_vs_tangent_node"]
        cells = (n["mean_deg"], n["p99_deg"], n["max_deg"], t["mean_deg"], t["p99_deg"], t["max_deg"])
        print(f"{r['texel']:<6} {r['interpolation']:<8} " + " ".join(f"{c:>7.3f}" for c in cells))
    print(f"wrote {out.relative_to(ROOT)}")
    sys.stdout.flush()
    os._exit(0)


if __name__ == "__main__":
    main()
