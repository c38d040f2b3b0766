"""N-panel section "Overlay" (tab Rotation): layer toggles, style, and what is drawn."""

import bpy

from ...core.overlay import LAYERS
from ...ui.panels import RotationTab
from . import cache as overlay_cache


class ROTKIT_PT_overlay(RotationTab, bpy.types.Panel):
    bl_label = "Overlay"
    bl_idname = "ROTKIT_PT_overlay"

    def draw_header(self, context):
        self.layout.prop(context.scene.rotkit_overlay, "enabled", text="")

    def draw(self, context):
        s = context.scene.rotkit_overlay
        layout = self.layout
        layout.active = s.enabled
        col = layout.column(align=True)
        for name in LAYERS:
            col.prop(s, name)
        col = layout.column(align=True)
        col.prop(s, "tangent_domain")
        col.prop(s, "selected_only")
        col.prop(s, "size_mode")
        col.prop(s, "size")
        col.prop(s, "frame_size")
        col.prop(s, "limit_density")
        col.prop(s, "velocity_scale")
        col.prop(s, "line_width")
        col.prop(s, "max_count")
        box = layout.box()
        box.label(text="Colors (X / Y / Z)")
        row = box.row(align=True)
        for name in ("color_x", "color_y", "color_z"):
            row.prop(s, name, text="")
        box.label(text="Left-handed tangent frames")
        row = box.row(align=True)
        for name in ("left_x", "left_y", "left_z"):
            row.prop(s, name, text="")
        box.prop(s, "velocity_color")
        row = box.row(align=True)
        row.prop(s, "screw_color", text="Screw")
        row.prop(s, "path_color", text="Path")
        layout.operator("object.rotkit_bake_overlay", icon="MESH_CYLINDER")
        if not s.enabled:
            return
        cache = overlay_cache.CACHE
        layout.label(text=f"{cache.frames} frames drawn", icon="INFO")
        if cache.capped:
            layout.label(text=f"Capped: {cache.frames} of {cache.total} frames (Max Frames)", icon="ERROR")
        names = {ob.session_uid: ob.name for ob in context.scene.objects}
        for line in cache.notes(names)[:8]:
            layout.label(text=line, icon="ERROR")


def draw_popover(self, context):
    """Appended to the viewport's Overlays popover: the on/off switch and the layers."""
    s = context.scene.rotkit_overlay
    layout = self.layout
    layout.label(text="Rotation")
    layout.prop(s, "enabled")
    col = layout.column(align=True)
    col.active = s.enabled
    for name in LAYERS:
        col.prop(s, name)


_classes = (ROTKIT_PT_overlay,)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.VIEW3D_PT_overlay.append(draw_popover)


def unregister():
    bpy.types.VIEW3D_PT_overlay.remove(draw_popover)
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
