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

RESOLUTION = (1280, 720)
SAMPLES = 16  # and Cycles' denoiser (OpenImageDenoise) where this Blender has it
LEGEND_AXES = [("X", (1.0, 0.0, 0.0)), ("Y", (0.0, 1.0, 0.0)), ("Z", (0.0, 0.0, 1.0))]
LEGEND_LEFT = [("X (mirrored, left-handed)", (1.0, 0.55, 0.0)), ("Y (mirrored)", (0.0, 0.9, 0.9)),
               ("Z (mirrored)", (0.55, 0.55, 1.0))]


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
    """Bake the overlay layers of `objects` into geometry; returns the objects made (for framing)."""
    before = set(bpy.data.objects)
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
    return [ob for ob in bpy.data.objects if ob not in before]


def setup_render():
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = SAMPLES
    scene.cycles.use_denoising = True
    with contextlib.suppress(TypeError):  # (an enum without it: Blender's default denoiser)
        scene.cycles.denoiser = "OPENIMAGEDENOISE"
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


def world_points(objects):
    """(N, 3) world positions of the objects' evaluated vertices (and armatures' bone ends)."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    pts = []
    for ob in objects:
        if ob.type == "ARMATURE":
            pts += [ob.matrix_world @ p for pb in ob.pose.bones for p in (pb.head, pb.tail)]
            continue
        ev = ob.evaluated_get(depsgraph)
        if ev.type == "MESH":
            pts += [ev.matrix_world @ v.co for v in ev.data.vertices]
    return pts


def framed_camera(name, objects, direction, lens=50.0, margin=1.08):
    """A camera looking along `direction` (from the camera to the subject) at the objects' bounding box
    center, as close as every point of them fits the 16:9 frame (with a margin)."""
    from mathutils import Vector

    pts = world_points(objects)
    lo = Vector([min(p[i] for p in pts) for i in range(3)])
    hi = Vector([max(p[i] for p in pts) for i in range(3)])
    center = (lo + hi) / 2
    d = Vector(direction).normalized()
    rot = d.to_track_quat("-Z", "Y").to_matrix()  # the camera's axes: x right, y up, -z forward
    tan_w = 18.0 / lens  # half the 36 mm sensor width over the focal length
    tan_h = tan_w * RESOLUTION[1] / RESOLUTION[0]
    dist = 0.0
    for p in pts:
        x, y, z = rot.transposed() @ (p - center)  # z: toward the camera
        dist = max(dist, z + abs(x) * margin / tan_w, z + abs(y) * margin / tan_h)
    return camera_at(name, tuple(center - d * max(dist, 1e-3)), tuple(center), lens)


def legend(cam, entries, lens=50.0):
    """Colored labels in the frame's lower left corner (text objects carried by the camera)."""
    half_h = (36.0 * RESOLUTION[1] / RESOLUTION[0]) / 2 / lens  # at one unit in front of the camera
    half_w = 18.0 / lens
    size = 0.045 * half_h * 2
    for i, (text, rgb) in enumerate(reversed(entries)):
        curve = bpy.data.curves.new(f"Legend {text}", "FONT")
        curve.body = text
        curve.size = size
        ob = bpy.data.objects.new(f"Legend {cam.name} {text}", curve)
        bpy.context.scene.collection.objects.link(ob)
        mat = bpy.data.materials.new(f"Legend {rgb}")
        mat.use_nodes = True
        nodes = mat.node_tree.nodes
        nodes.clear()
        emit, out = nodes.new("ShaderNodeEmission"), nodes.new("ShaderNodeOutputMaterial")
        emit.inputs["Color"].default_value = (*rgb, 1.0)
        emit.inputs["Strength"].default_value = 1.5
        mat.node_tree.links.new(emit.outputs[0], out.inputs[0])
        curve.materials.append(mat)
        ob.parent = cam
        ob.location = (-half_w * 0.94, -half_h * 0.92 + i * size * 1.35, -1.0)
        ob.visible_shadow = False
        ob.hide_render = True  # shown only in this camera's render (render() turns it on)
        ob["legend_of"] = cam.name


def render(cam, name, shown=None):
    """Render the scene through cam into out/render/<name>.png; shown: the only meshes to render (None: all)."""
    scene = bpy.context.scene
    scene.camera = cam
    for ob in scene.objects:
        if "legend_of" in ob:
            ob.hide_render = ob["legend_of"] != cam.name
        elif shown is not None and ob.type in ("MESH", "ARMATURE"):
            ob.hide_render = ob not in shown
    scene.render.filepath = str(OUT / f"{name}.png")
    with contextlib.redirect_stdout(io.StringIO()):
        bpy.ops.render.render(write_still=True)
    print(f"wrote {(OUT / f'{name}.png').relative_to(ROOT)}")


def main() -> None:
    start = time.time()
    groups = build_sample()
    made = {}
    made["triads"] = bake(groups["triads"], {"object_triads", "angular_velocity"}, size=0.6, size_mode="WORLD",
                          velocity_scale=0.35)
    made["bones"] = bake(groups["bones"], {"bone_triads"}, size=0.35)
    made["tangent_frames"] = bake(groups["tangents"], {"tangent_frames"}, frame_size=0.18)
    made["limit_frames"] = bake(groups["limit"], {"limit_frames"}, frame_size=0.08, limit_density=1, radius=0.006)
    made["principal_box"] = bake(groups["box"], {"principal_boxes"})
    made["screw_path"] = bake(groups["screw"], {"screw_axes", "object_triads"}, size=0.4, radius=0.015)
    bpy.context.scene.rotkit_overlay.enabled = False
    setup_render()
    everything = [ob for ob in bpy.context.scene.objects if ob.type in ("MESH", "ARMATURE")]
    screw = [("screw axis", (1.0, 0.3, 0.9)), ("helical path of the origin", (0.95, 0.95, 0.95))]
    shots = {  # name: (subject, view direction from the camera, lens, legend)
        "overview": (everything, (0.0, 1.0, -0.45), 35.0, LEGEND_AXES),
        "triads": (groups["triads"] + made["triads"] + groups["bones"] + made["bones"], (0.25, 1.0, -0.4), 50.0,
                   LEGEND_AXES + [("angular velocity", (1.0, 0.85, 0.0))]),
        "tangent_frames": (groups["tangents"] + made["tangent_frames"], (-0.35, 1.0, -0.65), 50.0,
                           LEGEND_AXES + LEGEND_LEFT),
        "limit_frames": (groups["limit"] + made["limit_frames"], (-0.2, 1.0, -0.45), 50.0, LEGEND_AXES),
        "principal_box": (groups["box"] + made["principal_box"], (0.0, 1.0, -0.5), 50.0,
                          [("box edges and axes by axis: long X, medium Y, short Z", (0.95, 0.95, 0.95))]
                          + LEGEND_AXES),
        "screw_path": (groups["screw"] + made["screw_path"], (0.1, 1.0, -0.9), 40.0, screw + LEGEND_AXES),
    }
    for name, (subject, direction, lens, entries) in shots.items():
        cam = framed_camera(f"Cam_{name}", subject, direction, lens)
        legend(cam, entries, lens)
        render(cam, name, None if name == "overview" else set(subject))
    blend = OUT / "overlays.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    print(f"wrote {blend.relative_to(ROOT)}; {time.time() - start:.1f} s")


if __name__ == "__main__":
    main()
