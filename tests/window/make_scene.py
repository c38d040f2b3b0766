"""Builds the window test's scene; run by a background Blender with the extension enabled:

    blender -b --python tests/window/make_scene.py -- OUT.blend

Known geometry, so the test can say where each overlay must appear without asking the add-on:
- "Triad": an empty at (2, -1, 0.5) turned 80 degrees about Z (its object triad);
- "Plank": a mesh of only the 8 corners of a 4 x 1 x 0.5 box, centred 1.5 above its origin, with its
  principal axes computed by the add-on's operator (its principal box is that box);
- "Screwer": an empty keyed at frames 1 and 21: a quarter turn about the vertical line through
  SCREW_POINT with a rise of SCREW_RISE (its screw axis is that line); the current frame is 11;
- "Rig": an armature with one bone (bone triads); "Frames": a UV-mapped cube with a Subdivision
  Surface modifier (tangent and limit-surface frames); angular velocity from the Screwer.
The file opens with the 3D view's sidebar shown and every overlay layer on (the sidebar's tab is
read-only in a background Blender; driver.py puts it on Rotation in the window); Blender's
own floor, axes and navigation gizmo are off so that their red, green and blue lines cannot be
taken for the overlay's.
"""

import math
import sys

import bpy
from mathutils import Euler, Matrix, Vector

SCREW_POINT = Vector((-1.0, 1.5, 0.0))
SCREW_RISE = 1.2
LAYERS = (
    "object_triads",
    "bone_triads",
    "tangent_frames",
    "limit_frames",
    "principal_boxes",
    "angular_velocity",
    "screw_axes",
)


def main(out):
    scene = bpy.context.scene
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)

    triad = bpy.data.objects.new("Triad", None)
    triad.empty_display_size = 0.05
    triad.location = (2.0, -1.0, 0.5)
    triad.rotation_euler = (0.0, 0.0, math.radians(80.0))  # X and Y both well across the view
    scene.collection.objects.link(triad)

    corners = [(x, y, 1.5 + z) for x in (-2.0, 2.0) for y in (-0.5, 0.5) for z in (-0.25, 0.25)]
    mesh = bpy.data.meshes.new("Plank")
    mesh.from_pydata(corners, [], [])
    plank = bpy.data.objects.new("Plank", mesh)
    plank.location = (-2.5, -2.0, 0.0)
    plank.rotation_euler = (0.0, 0.0, math.radians(-20.0))
    scene.collection.objects.link(plank)

    screwer = bpy.data.objects.new("Screwer", None)
    screwer.empty_display_size = 0.05
    scene.collection.objects.link(screwer)
    start = Vector((0.0, 1.5, 0.0))
    turn = Matrix.Rotation(math.radians(90.0), 3, "Z")
    end = turn @ (start - SCREW_POINT) + SCREW_POINT + Vector((0.0, 0.0, SCREW_RISE))
    for frame, loc, angle in ((1, start, 0.0), (21, end, 90.0)):
        screwer.location = loc
        screwer.rotation_euler = Euler((0.0, 0.0, math.radians(angle)))
        screwer.keyframe_insert("location", frame=frame)
        screwer.keyframe_insert("rotation_euler", frame=frame)

    arm = bpy.data.armatures.new("Rig")
    rig = bpy.data.objects.new("Rig", arm)
    rig.location = (3.0, 2.5, 0.0)
    scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    bone = arm.edit_bones.new("Bone")
    bone.head, bone.tail = (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)
    bpy.ops.object.mode_set(mode="OBJECT")

    bpy.ops.mesh.primitive_cube_add(size=0.8, location=(-4.0, 3.0, 0.4))
    frames = bpy.context.active_object
    frames.name = "Frames"
    frames.modifiers.new("Subdivision", "SUBSURF")

    # The principal axes of the plank, through the add-on's registered operator.
    for ob in scene.objects:
        ob.select_set(ob == plank)
    bpy.context.view_layer.objects.active = plank
    result = bpy.ops.object.rotkit_principal_axes()
    assert result == {"FINISHED"}, result
    assert plank.rotkit.principal.valid

    for ob in scene.objects:
        ob.select_set(False)
    bpy.context.view_layer.objects.active = screwer
    scene.frame_set(11)

    s = scene.rotkit_overlay
    s.enabled = True
    for name in LAYERS:
        setattr(s, name, True)
    s.line_width = 3.0

    for screen in bpy.data.screens:
        for area in screen.areas:
            if area.type != "VIEW_3D":
                continue
            space = area.spaces.active
            space.show_region_ui = True
            space.show_gizmo = False
            space.overlay.show_floor = False
            space.overlay.show_axis_x = False
            space.overlay.show_axis_y = False
            space.overlay.show_axis_z = False
            rv3d = space.region_3d
            rv3d.view_perspective = "PERSP"
            rv3d.view_location = (0.0, 0.0, 0.8)
            rv3d.view_distance = 15.0
            rv3d.view_rotation = Euler((math.radians(60.0), 0.0, math.radians(35.0))).to_quaternion()
            # The sidebar's tab can be set only in a window (read-only here): driver.py sets it.
    bpy.ops.wm.save_as_mainfile(filepath=out)


main(sys.argv[sys.argv.index("--") + 1])
