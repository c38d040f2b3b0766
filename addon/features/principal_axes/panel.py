"""N-panel (sidebar) sections in the 3D viewport, tab "Rotation"."""

import bpy

from ...core import inertia as core_inertia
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
        undefined = core_inertia.undefined_axes(tuple(p.defined), p.dimension)
        if undefined:
            layout.label(text=undefined.split(";")[0].capitalize(), icon="ERROR")
            names = [n for n, ok in zip(core_inertia.AXIS_NAMES, p.defined, strict=False) if not ok]
            layout.label(text=f"Undefined: {', '.join(names)} axis (arbitrary)")


_classes = (ROTKIT_PT_principal_axes,)


register, unregister = bpy.utils.register_classes_factory(_classes)
