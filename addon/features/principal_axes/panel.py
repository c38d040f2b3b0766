"""N-panel (sidebar) sections in the 3D viewport, tab "Rotation"."""

import bpy

from ...ui.panels import RotationTab


class ROTKIT_PT_principal_axes(RotationTab, bpy.types.Panel):
    bl_label = "Principal Axes"
    bl_idname = "ROTKIT_PT_principal_axes"

    def draw(self, context):
        layout = self.layout
        layout.operator("object.rotkit_principal_axes")
        layout.operator("object.rotkit_add_oriented_box")
        ob = context.active_object
        if ob is None or ob.type != "MESH":
            layout.label(text="Select a mesh object", icon="INFO")
            return
        p = ob.rotkit.principal
        if not p.valid:
            layout.label(text="Not computed yet", icon="INFO")
            return
        col = layout.column(align=True)
        col.label(text="World space" if p.world_space else "Object space")
        col.prop(p, "center")
        col.prop(p, "orientation")
        col.prop(p, "variances")
        col.prop(p, "box_size")


_classes = (ROTKIT_PT_principal_axes,)


register, unregister = bpy.utils.register_classes_factory(_classes)
