"""Runs inside the desktop Blender of the window test (blender SCENE.blend --python driver.py -- DIR).

Waits until the window has drawn, then writes DIR/state.json: the window size, the rectangles of the
3D view and of its sidebar, the sidebar's tab, and for each known feature of the scene (see
make_scene.py) the window pixel where the overlay must draw it and the colour it must have, all
computed from the scene's own data (object matrices, the plank's corners, the keyed poses), never
from the add-on. Then it follows the test's orders, one file each in DIR:
  "overlay-off": turn the overlay off, redraw, write state-off.json;
  "undo": run every operator of the add-on, undo and redo each (undo_checks.py), write undo.json;
  "quit": quit Blender.
The add-on is reached only through its registered names (scene.rotkit_overlay).
"""

import json
import math
import os
import sys

import bpy
from bpy_extras.view3d_utils import location_3d_to_region_2d
from mathutils import Matrix, Vector

DIR = sys.argv[sys.argv.index("--") + 1]
SCREW_POINT = Vector((-1.0, 1.5, 0.0))  # as in make_scene.py
SCREW_RISE = 1.2


def view3d():
    win = bpy.context.window_manager.windows[0]
    for area in win.screen.areas:
        if area.type == "VIEW_3D":
            regions = {r.type: r for r in area.regions}
            return win, area, regions["WINDOW"], regions["UI"]
    raise RuntimeError("no 3D view in the window")


def features():
    """(name, colour, world point) for points the overlay's lines pass through."""
    scene = bpy.context.scene
    s = scene.rotkit_overlay
    out = []
    colors = {"x": tuple(s.color_x), "y": tuple(s.color_y), "z": tuple(s.color_z)}
    # Object triads: from the origin along each world-space axis, Size long (Size mode World).
    triad = scene.objects["Triad"].matrix_world
    for i, ax in enumerate("xyz"):
        d = triad.to_3x3().col[i].normalized()
        out.append((f"triad {ax}", colors[ax], triad.translation + 0.6 * s.size * d))
    # Bone triad: the bone's head, its X and Z axes (Y runs along the bone, where Blender draws it).
    rig = scene.objects["Rig"]
    m = rig.matrix_world @ rig.pose.bones["Bone"].matrix
    for i, ax in ((0, "x"), (2, "z")):
        out.append((f"bone triad {ax}", colors[ax], m.translation + 0.6 * s.size * m.to_3x3().col[i].normalized()))
    # Principal box of the plank = the box of its corners: edges along its X (long) in X's colour, etc.
    plank = scene.objects["Plank"].matrix_world
    c = Vector((0.0, 0.0, 1.5))
    half = Vector((2.0, 0.5, 0.25))
    for i, ax in enumerate("xyz"):
        for sign in (-1.0, 1.0):
            o = [half[j] * sign if j != i else 0.0 for j in range(3)]
            o[(i + 1) % 3] = half[(i + 1) % 3] * sign
            o[(i + 2) % 3] = half[(i + 2) % 3]
            out.append((f"box edge {ax} {sign:+.0f}", colors[ax], plank @ (c + Vector(o))))
    # Screw axis of the Screwer between its keys: the vertical line through SCREW_POINT.
    for z in (0.35 * SCREW_RISE, 0.65 * SCREW_RISE):
        out.append((f"screw axis z={z:.2f}", tuple(s.screw_color), SCREW_POINT + Vector((0.0, 0.0, z))))
    # Its helical path halfway: the origin a quarter turn's half around the axis, half the rise up.
    start = Vector((0.0, 1.5, 0.0)) - SCREW_POINT
    mid = Matrix.Rotation(math.radians(45.0), 3, "Z") @ start + SCREW_POINT + Vector((0.0, 0.0, SCREW_RISE / 2))
    out.append(("screw path middle", tuple(s.path_color), mid))
    return out


def state():
    win, area, region, ui = view3d()
    rv3d = area.spaces.active.region_3d
    points = []
    for name, rgba, co in features():
        p = location_3d_to_region_2d(region, rv3d, co)
        if p is None:
            continue
        # Window pixels from the top left (Blender's window origin is bottom left).
        points.append({"name": name, "rgba": list(rgba), "x": region.x + p.x, "y": win.height - 1 - (region.y + p.y)})
    rect = {"x": ui.x, "y": win.height - ui.y - ui.height, "w": ui.width, "h": ui.height}
    view = {"x": region.x, "y": win.height - region.y - region.height, "w": region.width, "h": region.height}
    return {
        "window": [win.width, win.height],
        "view": view,
        "sidebar": rect,
        "sidebar_shown": area.spaces.active.show_region_ui,
        "category": ui.active_panel_category,
        "category_at_open": TICKS.get("category_at_open"),
        "overlay_enabled": bpy.context.scene.rotkit_overlay.enabled,
        "frame": bpy.context.scene.frame_current,
        "points": points,
        "blender": bpy.app.version_string,
    }


def write(name, data):
    tmp = os.path.join(DIR, name + ".tmp")
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1)
    os.replace(tmp, os.path.join(DIR, name))


TICKS = {"n": 0}


def tick():
    TICKS["n"] += 1
    if TICKS["n"] == 1:
        ui = view3d()[3]
        TICKS["category_at_open"] = ui.active_panel_category
        if ui.active_panel_category != "Rotation":
            ui.active_panel_category = "Rotation"
            ui.tag_redraw()
        return 2.0  # a few more redraws first
    if not os.path.exists(os.path.join(DIR, "state.json")):
        write("state.json", state())
        return 0.5
    if os.path.exists(os.path.join(DIR, "overlay-off")) and not os.path.exists(os.path.join(DIR, "state-off.json")):
        if bpy.context.scene.rotkit_overlay.enabled:
            bpy.context.scene.rotkit_overlay.enabled = False
            for area in view3d()[0].screen.areas:
                area.tag_redraw()
            return 2.0
        write("state-off.json", state())
        return 0.5
    if os.path.exists(os.path.join(DIR, "undo")) and not os.path.exists(os.path.join(DIR, "undo.json")):
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import undo_checks

        try:
            result = undo_checks.run(DIR)
        except Exception:  # noqa: BLE001 - reported to the test, which fails on it
            import traceback

            result = {"crashed": traceback.format_exc()}
        write("undo.json", result)
        return 0.5
    if os.path.exists(os.path.join(DIR, "quit")):
        bpy.ops.wm.quit_blender()
        return None
    return 0.5


bpy.app.timers.register(tick, first_interval=3.0)
