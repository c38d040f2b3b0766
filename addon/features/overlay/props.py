"""Viewport overlay settings, stored per scene (Scene.rotkit_overlay)."""

import bpy
from bpy.props import (
    BoolProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
)

from . import cache as overlay_cache


def _rebuild(self, context):
    # Settings changed: every cache entry is rebuilt.
    overlay_cache.invalidate_all()
    overlay_cache.refresh(context.scene, context.evaluated_depsgraph_get())
    overlay_cache.tag_redraw(context)


def _redraw(self, context):
    overlay_cache.tag_redraw(context)


def _color(name, rgba, update=_rebuild):
    return FloatVectorProperty(
        name=name, size=4, subtype="COLOR", min=0.0, max=1.0, default=rgba, update=update
    )


class ROTKIT_PG_overlay(bpy.types.PropertyGroup):
    """What the Rotation overlay draws in the 3D viewport."""

    enabled: BoolProperty(
        name="Show Overlay", default=False, update=_rebuild, description="Draw the Rotation overlay"
    )
    object_triads: BoolProperty(
        name="Object Triads",
        default=True,
        update=_rebuild,
        description="Local X/Y/Z of each object (red/green/blue)",
    )
    bone_triads: BoolProperty(
        name="Bone Triads", default=True, update=_rebuild, description="Local X/Y/Z of pose bones"
    )
    tangent_frames: BoolProperty(
        name="Tangent Frames",
        default=False,
        update=_rebuild,
        description="Per face corner tangent, bitangent, normal from the active UV map (Blender's tangents)",
    )
    qtangent_frames: BoolProperty(
        name="Stored QTangents",
        default=False,
        update=_rebuild,
        description="Per face corner tangent frames decoded from the _QTANGENT quaternion attribute "
        "(Store Tangent Frames as Quaternions): a round-trip check against Tangent Frames",
    )
    limit_frames: BoolProperty(
        name="Limit Frames",
        default=False,
        update=_rebuild,
        description="Frames on the subdivision limit surface (OpenSubdiv) for meshes with a "
        "Subdivision Surface modifier",
    )
    principal_boxes: BoolProperty(
        name="Principal Boxes",
        default=True,
        update=_rebuild,
        description="Boxes and axes from stored principal axes (Compute Principal Axes)",
    )
    tangent_domain: EnumProperty(
        name="Tangent Domain",
        items=(
            ("CORNER", "Face Corners", "One frame per face corner (Blender stores tangents per corner)"),
            ("VERTEX", "Vertices", "One frame per vertex: the frame of its first face corner"),
        ),
        default="CORNER",
        update=_rebuild,
    )
    angular_velocity: BoolProperty(
        name="Angular Velocity",
        default=False,
        update=_rebuild,
        description="Arrows of the angular velocity of animated rotations (objects and pose bones), from F-curves",
    )
    velocity_scale: FloatProperty(
        name="Velocity Scale",
        default=0.2,
        min=0.0,
        soft_max=2.0,
        update=_rebuild,
        description="Arrow length per rad/s (seconds)",
    )
    velocity_color: _color("Angular Velocity", (1.0, 0.85, 0.0, 1.0))
    screw_axes: BoolProperty(
        name="Screw Axes",
        default=False,
        update=_rebuild,
        description="For the active object or pose bone: the screw axis and the helical path between "
        "the keys around the current frame",
    )
    screw_color: _color("Screw Axis", (1.0, 0.3, 0.9, 1.0))
    path_color: _color("Screw Path", (0.95, 0.95, 0.95, 1.0))
    selected_only: BoolProperty(name="Selected Only", default=False, update=_rebuild)
    size_mode: EnumProperty(
        name="Size",
        items=(
            ("WORLD", "World", "Triad axes are Size world units long"),
            (
                "RELATIVE",
                "Relative",
                "Triad axes are Size times the object's scaled axes (bones: their length)",
            ),
        ),
        default="WORLD",
        update=_rebuild,
    )
    size: FloatProperty(
        name="Triad Size", default=1.0, min=0.0, soft_max=10.0, update=_rebuild, subtype="DISTANCE"
    )
    frame_size: FloatProperty(
        name="Frame Size",
        default=0.1,
        min=0.0,
        soft_max=1.0,
        update=_rebuild,
        subtype="DISTANCE",
        description="Length of tangent and limit-surface frame axes (world units)",
    )
    limit_density: IntProperty(
        name="Limit Density",
        default=2,
        min=1,
        max=16,
        update=_rebuild,
        description="Limit-surface frames per face side (density^2 per quad)",
    )
    line_width: FloatProperty(name="Line Width", default=2.0, min=1.0, max=10.0, update=_redraw)
    max_count: IntProperty(
        name="Max Frames",
        default=100000,
        min=1,
        max=10000000,
        update=_rebuild,
        description="At most this many frames (triads, tangent frames, boxes) are drawn; more are thinned out",
    )
    color_x: _color("X", (1.0, 0.0, 0.0, 1.0))
    color_y: _color("Y", (0.0, 1.0, 0.0, 1.0))
    color_z: _color("Z", (0.0, 0.0, 1.0, 1.0))
    left_x: _color("Left-Handed X", (1.0, 0.55, 0.0, 1.0))
    left_y: _color("Left-Handed Y", (0.0, 0.9, 0.9, 1.0))
    left_z: _color("Left-Handed Z", (0.55, 0.55, 1.0, 1.0))


_classes = (ROTKIT_PG_overlay,)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.rotkit_overlay = PointerProperty(type=ROTKIT_PG_overlay)


def unregister():
    del bpy.types.Scene.rotkit_overlay
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
