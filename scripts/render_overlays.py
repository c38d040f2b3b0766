"""Renders the Rotation overlay, baked to geometry, with Cycles on the CPU.

Run with the project's Python after scripts/build (the main demo calls it):
    .venv/bin/python scripts/render_overlays.py
Installs dist/rotation_toolkit-*.zip into a fresh Blender user directory under
out/render/, builds a sample (posed objects and a bone chain with triads, a
subdivided cube with tangent frames including mirrored-UV faces, a subdivided
Suzanne with limit-surface frames, a plank with its principal-axes box, a
spinning die with its angular velocity arrow), bakes
each overlay layer with object.rotkit_bake_overlay, and writes PNGs and
overlays.blend into out/render/.
"""

import contextlib
import importlib
import io
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "render"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(OUT / "blender-user")

RESOLUTION = (480, 320)
SAMPLES = 12


def gray_material():
    mat = bpy.data.materials.new("Sample Gray")
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (0.35, 0.35, 0.38, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.6
    return mat


def select_only(objects):
    bpy.ops.object.select_all(action="DESELECT")
    for ob in objects:
        ob.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def build_sample():
    bpy.ops.wm.read_homefile(use_empty=True)
    gray = gray_material()
    groups = {}

    # Posed objects: object triads.
    dice = []
    for i, rot in enumerate(((0.0, 0.0, 0.0), (0.5, 0.3, 0.9), (-0.7, 1.1, 0.2))):
        bpy.ops.mesh.primitive_cube_add(size=0.5, location=(-7.0, -1.5 + 1.5 * i, 0.5), rotation=rot)
        ob = bpy.context.active_object
        ob.name = f"Die{i}"
        ob.data.materials.append(gray)
        dice.append(ob)
    # The middle die spins: its angular velocity arrow.
    spinner = dice[1]
    spinner.keyframe_insert("rotation_euler", frame=1)
    spinner.rotation_euler = (1.5, 1.2, 2.4)
    spinner.keyframe_insert("rotation_euler", frame=21)
    bpy.context.scene.frame_set(9)
    groups["triads"] = dice

    # A bone chain: pose-bone triads.
    bpy.ops.object.armature_add(location=(-4.0, 0.0, 0.0))
    rig = bpy.context.active_object
    rig.name = "Rig"
    bpy.ops.object.mode_set(mode="EDIT")
    bones = rig.data.edit_bones
    bones[0].tail = (0.0, 0.0, 0.8)
    parent = bones[0]
    for i in range(1, 5):
        eb = bones.new(f"Bone{i}")
        eb.head = parent.tail
        eb.tail = parent.tail + (parent.tail - parent.head).normalized() * 0.8
        eb.parent = parent
        eb.use_connect = True
        parent = eb
    bpy.ops.object.mode_set(mode="OBJECT")
    for i, pb in enumerate(rig.pose.bones):
        pb.rotation_mode = "XYZ"
        pb.rotation_euler = (0.35, 0.0, 0.25 * i)
    groups["bones"] = [rig]

    # A subdivided cube with UVs; faces on +x and -y get mirrored UVs (left-handed frames).
    bpy.ops.mesh.primitive_cube_add(size=1.6, location=(-0.5, 0.0, 0.8), rotation=(0.0, 0.0, 0.6))
    tan = bpy.context.active_object
    tan.name = "TangentCube"
    tan.data.materials.append(gray)
    tan.data.shade_smooth()  # one normal per vertex: corner frames differ only across UV seams
    uv = tan.data.uv_layers.active.data
    for poly in tan.data.polygons:
        if poly.normal.x > 0.5 or poly.normal.y < -0.5:  # two faces toward the camera
            for li in poly.loop_indices:
                uv[li].uv.x = 1.0 - uv[li].uv.x
    mod = tan.modifiers.new("Subdivision", "SUBSURF")
    mod.levels = 1
    groups["tangents"] = [tan]

    # Subdivided Suzanne: limit-surface frames from OpenSubdiv.
    bpy.ops.mesh.primitive_monkey_add(size=1.6, location=(3.0, 0.0, 0.9), rotation=(0.0, 0.0, -0.4))
    monkey = bpy.context.active_object
    monkey.name = "Suzanne"
    monkey.data.materials.append(gray)
    monkey.modifiers.new("Subdivision", "SUBSURF").levels = 2
    groups["limit"] = [monkey]

    # A plank: its principal-axes box.
    bpy.ops.mesh.primitive_cylinder_add(vertices=12, radius=0.5, depth=3.0, location=(7.0, 0.0, 0.8))
    plank = bpy.context.active_object
    plank.name = "Plank"
    plank.scale = (1.0, 0.45, 1.0)
    plank.rotation_euler = (math.radians(60), math.radians(20), math.radians(35))
    plank.data.materials.append(gray)
    groups["box"] = [plank]
    select_only([plank])
    bpy.ops.object.rotkit_principal_axes(space="WORLD")

    # A die moving along a screw between two keys: its screw axis and helical path.
    bpy.ops.mesh.primitive_cube_add(size=0.4, location=(-1.5, 3.0, 0.4))
    screwer = bpy.context.active_object
    screwer.name = "Screwer"
    screwer.data.materials.append(gray)
    screwer.keyframe_insert("location", frame=1)
    screwer.keyframe_insert("rotation_euler", frame=1)
    screwer.location = (0.5, 4.5, 1.6)
    screwer.rotation_euler = (0.0, 0.3, 2.6)
    screwer.keyframe_insert("location", frame=21)
    screwer.keyframe_insert("rotation_euler", frame=21)
    bpy.context.scene.frame_set(9)
    groups["screw"] = [screwer]
    return groups


def bake(objects, layers, radius=0.012, **settings):
    s = bpy.context.scene.rotkit_overlay
    s.enabled = True
    s.selected_only = True
    for layer in importlib.import_module(blender_session.MODULE + ".core.overlay").LAYERS:
        setattr(s, layer, layer in layers)
    for key, value in settings.items():
        setattr(s, key, value)
    select_only(objects)
    result = bpy.ops.object.rotkit_bake_overlay(radius=radius, sides=6)
    if result != {"FINISHED"}:
        sys.exit(f"render_overlays: baking {layers} failed")


def setup_render():
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = SAMPLES
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = RESOLUTION
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    world = bpy.data.worlds.new("World")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.05, 0.06, 1.0)
    scene.world = world
    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(40), math.radians(10), math.radians(30)))
    bpy.context.active_object.data.energy = 3.0


def camera_at(name, location, target, lens=50.0):
    cam_data = bpy.data.cameras.new(name)
    cam_data.lens = lens
    cam = bpy.data.objects.new(name, cam_data)
    bpy.context.scene.collection.objects.link(cam)
    cam.location = location
    direction = bpy.context.scene.cursor.location.copy()
    direction.x, direction.y, direction.z = (t - s for t, s in zip(target, location, strict=True))
    cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    return cam


def render(cam, name):
    scene = bpy.context.scene
    scene.camera = cam
    scene.render.filepath = str(OUT / f"{name}.png")
    with contextlib.redirect_stdout(io.StringIO()):
        bpy.ops.render.render(write_still=True)
    print(f"wrote {(OUT / f'{name}.png').relative_to(ROOT)}")


def main() -> None:
    start = time.time()
    groups = build_sample()
    bake(
        groups["triads"],
        {"object_triads", "angular_velocity"},
        size=0.6,
        size_mode="WORLD",
        velocity_scale=0.35,
    )
    bake(groups["bones"], {"bone_triads"}, size=0.35)
    bake(groups["tangents"], {"tangent_frames"}, frame_size=0.18)
    bake(groups["limit"], {"limit_frames"}, frame_size=0.08, limit_density=1, radius=0.006)
    bake(groups["box"], {"principal_boxes"})
    bake(groups["screw"], {"screw_axes", "object_triads"}, size=0.4, radius=0.015)
    bpy.context.scene.rotkit_overlay.enabled = False
    setup_render()
    shots = {
        "overview": ((0.0, -13.0, 6.5), (0.0, 0.0, 0.6), 22.0),
        "triads": ((-5.8, -7.5, 3.5), (-5.6, 0.0, 0.8), 50.0),
        "tangent_frames": ((1.0, -4.2, 3.2), (-0.5, 0.0, 0.8), 50.0),
        "limit_frames": ((3.5, -4.5, 2.2), (3.0, 0.0, 0.9), 50.0),
        "principal_box": ((7.0, -6.5, 3.5), (7.0, 0.0, 0.8), 50.0),
        "screw_path": ((-0.5, -2.5, 4.0), (-0.4, 3.6, 0.9), 40.0),
    }
    for name, (loc, target, lens) in shots.items():
        render(camera_at(f"Cam_{name}", loc, target, lens), name)
    blend = OUT / "overlays.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    print(f"wrote {blend.relative_to(ROOT)}; {time.time() - start:.1f} s")


if __name__ == "__main__":
    main()
