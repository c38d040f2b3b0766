"""Renders the talk's "Orientation Map" figure with Cycles on the CPU.

    .venv/bin/python scripts/render_orientation_map.py      (the demo, scripts/demo, runs it)

A disc (UVs polar: the tangent runs around it, like brushed metal) and a UV sphere, each baked with
Bake Orientation Map (1024 x 1024, RGBA8, object space) and shaded by a Principled BSDF with
anisotropic specular and diffuse whose Normal and Tangent come from the "Orientation Map" node group
(left pair); the right pair is the same material driven by the mesh itself (Tangent node on the UV
map, the shading normal). The map is read with Closest interpolation: Linear blends neighbouring
quaternions, which is wrong on the thin curve where the frame's rotation nears a half turn (there
neighbouring texels hold nearly opposite quaternions; docs/orientation_map.md). An orthographic
camera sees both pairs identically, so the left half of the picture minus the right half is the
difference the map makes: printed and written to out/render/orientation_map.json. Writes
out/render/orientation_map.png (1280 x 720, denoised).
"""

import contextlib
import importlib
import io
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "render"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(OUT / "blender-user-omap")
nodes = importlib.import_module(blender_session.MODULE + ".features.orientation_map.nodes")

RESOLUTION = (1280, 720)
SAMPLES = 8  # and the denoiser
MAP_SIZE = 1024
HALF_WIDTH = 6.0  # orthographic frame: 12 x 6.75 units, the pairs 6 units apart
HALF_HEIGHT = HALF_WIDTH * RESOLUTION[1] / RESOLUTION[0]
CAMERA_Z = 0.3
GAP = 1.5  # each object's distance from its pair's centre


def disc(name, location, rings=24, segments=96):
    """A disc of radius 1 in the XY plane, UV (angle / 2 pi, radius): the tangent runs around it."""
    verts, faces, uvs = [], [], []
    for r in range(rings + 1):
        for s in range(segments + 1):
            rad, ang = 0.05 + 0.95 * r / rings, 2 * math.pi * s / segments
            verts.append((rad * math.cos(ang), rad * math.sin(ang), 0.0))
    for r in range(rings):
        for s in range(segments):
            a = r * (segments + 1) + s
            faces.append((a, a + segments + 1, a + segments + 2, a + 1))  # normal +Z
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], faces)
    layer = me.uv_layers.new(name="UVMap")
    for poly in me.polygons:
        for li in poly.loop_indices:
            v = me.loops[li].vertex_index
            r, s = divmod(v, segments + 1)
            uvs.append((s / segments, r / rings))
            layer.data[li].uv = uvs[-1]
    me.shade_smooth()
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    ob.location = location
    ob.rotation_euler = (math.radians(50), 0.0, 0.0)
    return ob


def sphere(name, location):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32, radius=1.0, location=location)
    ob = bpy.context.active_object
    ob.name = name
    bpy.ops.object.shade_smooth()
    ob.rotation_euler = (math.radians(20), 0.0, math.radians(30))
    return ob


def bake_map(ob):
    bpy.ops.object.select_all(action="DESELECT")
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob
    with contextlib.redirect_stdout(io.StringIO()):
        r = bpy.ops.object.rotkit_bake_orientation_map(width=MAP_SIZE, height=MAP_SIZE, margin=16, texel="RGBA8")
    if r != {"FINISHED"}:
        sys.exit(f"render_orientation_map: baking {ob.name} failed")
    return bpy.data.images[f"{ob.name}_orientation_object_rgba8"]


def label(text, location, size=0.42):
    curve = bpy.data.curves.new(f"Label {text}", "FONT")
    curve.body = text
    curve.size = size
    curve.align_x = "CENTER"
    ob = bpy.data.objects.new(f"Label {text}", curve)
    bpy.context.scene.collection.objects.link(ob)
    mat = nodes.new_material(f"Label {text}")
    nt = mat.node_tree
    nt.nodes.clear()
    emit, out = nt.nodes.new("ShaderNodeEmission"), nt.nodes.new("ShaderNodeOutputMaterial")
    emit.inputs["Color"].default_value = (0.9, 0.9, 0.9, 1.0)
    nt.links.new(emit.outputs[0], out.inputs[0])
    curve.materials.append(mat)
    ob.location = location
    ob.rotation_euler = (math.radians(90), 0.0, 0.0)
    ob.visible_shadow = False
    return ob


def setup_render():
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = SAMPLES
    scene.cycles.use_denoising = True
    with contextlib.suppress(TypeError):
        scene.cycles.denoiser = "OPENIMAGEDENOISE"
    scene.render.resolution_x, scene.render.resolution_y = RESOLUTION
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    world = bpy.data.worlds.new("World")
    if bpy.app.version < (5, 0, 0):
        world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.03, 0.03, 0.035, 1.0)
    scene.world = world
    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(35), math.radians(-25), math.radians(15)))
    bpy.context.active_object.data.energy = 3.5
    # Only directional light (two suns and the world): both pairs see the same light (a point or
    # area light between them would light the left pair from the right and the right from the left).
    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(60), math.radians(40), math.radians(-20)))
    bpy.context.active_object.data.energy = 1.5
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = 2 * HALF_WIDTH
    cam = bpy.data.objects.new("Camera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = (0.0, -20.0, CAMERA_Z)
    cam.rotation_euler = (math.radians(90), 0.0, 0.0)
    scene.camera = cam


def main():
    start = time.time()
    bpy.ops.wm.read_homefile(use_empty=True)
    pairs = {}
    for side, x0 in (("map", -HALF_WIDTH / 2), ("true", HALF_WIDTH / 2)):
        pairs[side] = [disc(f"Disc_{side}", (x0 - GAP, 0.0, 0.0)), sphere(f"Sphere_{side}", (x0 + GAP, 0.0, 0.0))]
    look = {"anisotropic": 0.9, "roughness": 0.25, "base_color": (0.55, 0.45, 0.35, 1.0)}
    t0 = time.time()
    for ob in pairs["map"]:
        image = bake_map(ob)
        ob.data.materials.append(nodes.orientation_material(f"{ob.name} map", image, interpolation="Closest", **look))
    bake_s = time.time() - t0
    for ob in pairs["true"]:
        ob.data.materials.append(nodes.true_tangent_material(f"{ob.name} true", "UVMap", **look))
    setup_render()
    # Labels: the same over both pairs, except the captions below them (left out of the difference).
    for x0 in (-HALF_WIDTH / 2, HALF_WIDTH / 2):
        label("disc", (x0 - GAP, 0.0, 1.35), 0.28)
        label("sphere", (x0 + GAP, 0.0, 1.35), 0.28)
    label("orientation map (RGBA8)", (-HALF_WIDTH / 2, 0.0, -2.3), 0.36)
    label("mesh tangents (Tangent node)", (HALF_WIDTH / 2, 0.0, -2.3), 0.36)
    path = OUT / "orientation_map.png"
    bpy.context.scene.render.filepath = str(path)
    t0 = time.time()
    with contextlib.redirect_stdout(io.StringIO()):
        bpy.ops.render.render(write_still=True)
    render_s = time.time() - t0
    # The difference: left half (orientation map) against right half (true tangents), above the captions.
    img = bpy.data.images.load(str(path))
    px = np.empty(RESOLUTION[0] * RESOLUTION[1] * 4, np.float32)
    img.pixels.foreach_get(px)
    px = px.reshape(RESOLUTION[1], RESOLUTION[0], 4)[..., :3] * 255.0
    rows = int(RESOLUTION[1] * (-1.9 - (CAMERA_Z - HALF_HEIGHT)) / (2 * HALF_HEIGHT))  # rows below z = -1.9
    px = px[rows:]  # (row 0 is the bottom)
    left, right = px[:, : RESOLUTION[0] // 2], px[:, RESOLUTION[0] // 2:]
    diff = np.abs(left - right)
    background = np.median(px[-8:, :8].reshape(-1, 3), axis=0)  # the top left corner
    subject = (np.abs(left - background).max(-1) > 12) | (np.abs(right - background).max(-1) > 12)
    stats = {"mean_abs_diff_all": float(diff.mean()), "mean_abs_diff_objects": float(diff[subject].mean()),
             "p99_abs_diff_objects": float(np.percentile(diff[subject].max(-1), 99)),
             "max_abs_diff": float(diff.max()), "object_pixels": int(subject.sum()),
             "units": "8-bit sRGB levels (0..255) per channel", "map": f"{MAP_SIZE} x {MAP_SIZE} RGBA8 object space",
             "samples": SAMPLES, "bake_s": bake_s, "render_s": render_s}
    (OUT / "orientation_map.json").write_text(json.dumps(stats, indent=2))
    print(f"wrote {path.relative_to(ROOT)}: map vs true tangents, mean |diff| {stats['mean_abs_diff_objects']:.2f} "
          f"(objects), 99th percentile {stats['p99_abs_diff_objects']:.1f}, max {stats['max_abs_diff']:.0f} "
          f"of 255; {time.time() - start:.1f} s")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
