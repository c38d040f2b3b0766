"""Rotation Toolkit demo: a generated sample scene, processed by the installed extension.

Run through scripts/demo (which sets up and builds first). Installs
dist/rotation_toolkit-*.zip into a fresh Blender user directory under
out/demo/, builds the sample scene, runs the toolkit's operators on it, prints
a summary and writes out/demo/principal_axes.blend and out/demo/summary.json.
"""

import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "demo"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(OUT / "blender-user")


def build_sample_scene():
    """A plank (long, medium, short axes known), Suzanne and a cylinder, each posed."""
    bpy.ops.wm.read_homefile(use_empty=True)
    objs = []
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0))
    plank = bpy.context.active_object
    plank.name = "Plank"
    plank.scale = (4.0, 1.0, 0.25)
    plank.rotation_euler = (math.radians(20), math.radians(-35), math.radians(60))
    objs.append(plank)
    bpy.ops.mesh.primitive_monkey_add(location=(6, 0, 0), rotation=(0.3, 0.2, 1.0))
    bpy.context.active_object.name = "Suzanne"
    objs.append(bpy.context.active_object)
    bpy.ops.mesh.primitive_cylinder_add(
        radius=0.5, depth=3.0, location=(-6, 0, 0), rotation=(0.0, math.radians(70), 0.0)
    )
    bpy.context.active_object.name = "Cylinder"
    objs.append(bpy.context.active_object)
    return objs


def main() -> None:
    objs = build_sample_scene()
    bpy.ops.object.select_all(action="SELECT")
    bpy.context.view_layer.objects.active = objs[0]
    bpy.ops.object.rotkit_principal_axes(space="WORLD", add_empty=True)

    summary = {"blender": bpy.app.version_string, "objects": {}}
    print(f"\nRotation Toolkit demo (Blender {bpy.app.version_string})")
    print("Principal axes of the vertices; boxes and moments are listed long axis first, everywhere.")
    print(f"{'object':<10} {'long axis (world)':<26} {'box (long, medium, short)':<27} variances")
    for ob in objs:
        p = ob.rotkit.principal
        axis = p.orientation.to_matrix().col[0]
        row = {
            "center": list(p.center),
            "orientation_wxyz": list(p.orientation),
            "variances": list(p.variances),
            "box_size": list(p.box_size),
        }
        summary["objects"][ob.name] = row
        print(
            f"{ob.name:<10} {f'({axis.x:+.3f}, {axis.y:+.3f}, {axis.z:+.3f})':<26} "
            f"{f'({p.box_size[0]:.3f}, {p.box_size[1]:.3f}, {p.box_size[2]:.3f})':<27} "
            + ", ".join(f"{v:.4f}" for v in p.variances)
        )
    # Mass properties of the closed meshes (Suzanne is open: exact mode refuses it, shell works),
    # and an inertia box for each: the solid box with the same mass and principal moments.
    print(f"\n{'object':<10} {'mode':<6} {'mass':>10}  {'density':<16} {'moments about those axes':<27} "
          "inertia box (long, medium, short)")
    for ob, mode in ((objs[0], "EXACT"), (objs[2], "EXACT"), (objs[1], "SHELL")):
        bpy.ops.object.select_all(action="DESELECT")
        ob.select_set(True)
        bpy.context.view_layer.objects.active = ob
        bpy.ops.object.rotkit_mass_properties(mode=mode, density=1000.0)
        bpy.ops.object.rotkit_add_inertia_box()
        m = ob.rotkit.mass
        summary["objects"][ob.name]["mass_properties"] = {
            "mode": mode.lower(), "mass": m.mass, "principal_moments": list(m.principal_moments),
            "box_size": list(m.box_size), "diagnostics": m.summary}
        order = sorted(range(3), key=lambda i: -m.box_size[i])  # the inertia box's long axis first
        density = f"{m.density:g} /m^2 (shell)" if mode == "SHELL" else f"{m.density:g} /m^3"
        print(f"{ob.name:<10} {mode.lower():<6} {m.mass:>10.4g}  {density:<16} "
              f"{', '.join(f'{m.principal_moments[i]:.4g}' for i in order):<27} "
              f"({', '.join(f'{m.box_size[i]:.3f}' for i in order)})")
    blend = OUT / "principal_axes.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), check_existing=False)
    (OUT / "summary.json").write_text(json.dumps(summary, indent=2))
    print(f"\nwrote {blend.relative_to(ROOT)} (principal-axes and inertia boxes) "
          f"and {(OUT / 'summary.json').relative_to(ROOT)}")


if __name__ == "__main__":
    main()
