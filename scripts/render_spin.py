"""The Dzhanibekov effect with Bake Free Spin: a T-handle spun about its intermediate axis turns over.

Run with the project's Python after scripts/build (scripts/demo calls it):
    .venv/bin/python scripts/render_spin.py
Builds a T-handle (a bar, one half red and one blue, on a gray shaft), bakes its free spin with
object.rotkit_bake_free_spin (exact method) about the bar's axis with a small disturbance, renders with
Cycles (the overlay renders' settings: 1280x720, denoised, framed; 8 samples) one picture of seven
frames of the flip side by side (spin_flip.png; with --frames also two frames of the animation itself)
into out/render/, and writes Spin Report's drift plot (object.rotkit_spin_report) there
(spin_drift.png). Prints the flip.
"""

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import render_overlays as ro  # noqa: E402  (starts the Blender session, installs the extension)

bpy = ro.bpy
OUT = ro.OUT
FPS = 24
FRAMES = 121  # 5 s
SPIN = (0.0, 0.0, 9.0)  # rad/s about world z = the bar's axis (the intermediate one) ...
WOBBLE = (0.25, 0.0, 0.0)  # ... and a small disturbance (rad/s) that grows into the flip
BOXES = (  # (size, center, material): the bar along x in two colored halves, the shaft along z below it
    ((1.0, 0.3, 0.3), (0.5, 0.0, 0.85), "red"),
    ((1.0, 0.3, 0.3), (-0.5, 0.0, 0.85), "blue"),
    ((0.3, 0.3, 1.4), (0.0, 0.0, 0.0), "gray"),
)


def material(name, rgb):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.45
    return mat


def t_handle():
    import bmesh
    from mathutils import Matrix

    mats = {"red": material("Red", (0.8, 0.08, 0.05)), "blue": material("Blue", (0.05, 0.2, 0.8)),
            "gray": material("Gray", (0.4, 0.4, 0.42))}
    mesh = bpy.data.meshes.new("T-handle")
    bm = bmesh.new()
    for i, (size, center, _) in enumerate(BOXES):
        made = bmesh.ops.create_cube(bm, size=1.0, matrix=Matrix.Translation(center) @ Matrix.Diagonal((*size, 1.0)))
        for f in {f for v in made["verts"] for f in v.link_faces}:
            f.material_index = i
    bm.to_mesh(mesh)
    bm.free()
    for _, _, m in BOXES:
        mesh.materials.append(mats[m])
    ob = bpy.data.objects.new("T-handle", mesh)
    bpy.context.scene.collection.objects.link(ob)
    ob.rotation_mode = "QUATERNION"
    # The bar along world z (the spin axis), the shaft sideways.
    ob.rotation_quaternion = (math.cos(-math.pi / 4), 0.0, math.sin(-math.pi / 4), 0.0)
    ob.location = (0.0, 0.0, 2.0)
    return ob


def snapshot(ob, frame, name, offset):
    """A still copy of ob as it is at `frame`, moved by offset."""
    from mathutils import Matrix, Vector

    bpy.context.scene.frame_set(frame)
    copy = bpy.data.objects.new(name, ob.data)
    bpy.context.scene.collection.objects.link(copy)
    copy.matrix_world = Matrix.Translation(Vector(offset)) @ ob.matrix_world
    return copy


def main() -> None:
    from mathutils import Vector

    start = time.time()
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = FPS
    scene.frame_start, scene.frame_end = 1, FRAMES
    ob = t_handle()
    ro.select_only([ob])
    omega = np.add(SPIN, WOBBLE)
    t0 = time.perf_counter()
    result = bpy.ops.object.rotkit_bake_free_spin(source="WORLD", angular_velocity=omega, frame_start=1,
                                                  frame_end=FRAMES, substeps=8, method="EXACT")
    bake_s = time.perf_counter() - t0
    if result != {"FINISHED"}:
        sys.exit("render_spin: Bake Free Spin failed")
    # Where is the bar's red end? Along +z (up) at the start; the flip turns it down.
    ups = []
    for f in range(1, FRAMES + 1):
        scene.frame_set(f)
        ups.append(float((ob.matrix_world.to_3x3().normalized() @ Vector((1.0, 0.0, 0.0))).z))
    ups = np.array(ups)
    flips = [int(f) for f in np.flatnonzero(np.diff(np.sign(ups)) != 0) + 2]
    print(f"baked {FRAMES} frames in {bake_s * 1000:.0f} ms; the red end's height along the spin axis goes "
          f"{ups[0]:+.2f} -> {ups.min():+.2f}; it crosses over at frames {flips}")
    report = OUT / "spin_drift.png"
    r = bpy.ops.object.rotkit_spin_report(filepath=str(report))
    if r != {"FINISHED"}:
        sys.exit("render_spin: Spin Report failed")
    print(f"wrote {report.relative_to(ROOT)}")

    # A strip of snapshots, every 0.25 s over the first flip.
    first = flips[0] if flips else FRAMES // 2
    frames = [int(f) for f in np.clip(np.linspace(first - 15, first + 15, 7).round(), 1, FRAMES)]
    copies = [snapshot(ob, f, f"T at {f}", (2.6 * (i - 3), 0.0, 0.0)) for i, f in enumerate(frames)]
    ro.SAMPLES = 8  # the denoiser does the rest; keeps the demo's extra time down
    ro.setup_render()
    times = ", ".join(f"{(f - 1) / FPS:.2f}" for f in frames)
    cam = ro.framed_camera("Cam_spin_flip", copies, (0.0, 1.0, -0.25), 50.0)
    ro.legend(cam, [(f"left to right: t = {times} s", (0.95, 0.95, 0.95)),
                    ("spin about the red-blue bar (the intermediate axis)", (0.95, 0.95, 0.95))])
    ro.render(cam, "spin_flip", set(copies))
    # Two frames of the animation itself: before the flip, and after it.
    for f in (1, min(FRAMES, first + 20)) if "--frames" in sys.argv[1:] else ():
        scene.frame_set(f)
        cam = ro.framed_camera(f"Cam_spin_{f:03d}", [ob], (0.3, 1.0, -0.35), 50.0)
        ro.legend(cam, [(f"frame {f} (t = {(f - 1) / FPS:.2f} s)", (0.95, 0.95, 0.95))])
        ro.render(cam, f"spin_frame_{f:03d}", {ob})
    blend = OUT / "spin.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    print(f"wrote {blend.relative_to(ROOT)}; {time.time() - start:.1f} s")


if __name__ == "__main__":
    main()
