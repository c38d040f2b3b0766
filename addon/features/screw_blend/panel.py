"""Sidebar sub-panel "Screw Blend" under Screw Motion (tab Rotation): targets, weights, bake."""

import bpy

from ...ui.panels import RotationTab
from . import blend as screw_blend


class ROTKIT_PT_screw_blend(RotationTab, bpy.types.Panel):
    bl_label = "Screw Blend"
    bl_idname = "ROTKIT_PT_screw_blend"
    bl_parent_id = "ROTKIT_PT_screw_motion"  # registered after the Screw Motion panel

    @classmethod
    def poll(cls, context):
        return context.active_object is not None and context.mode == "OBJECT"

    def draw(self, context):
        ob = context.active_object
        sb = ob.rotkit.screw_blend
        blend = self.layout.box()
        row = blend.row()
        row.prop(sb, "enabled")
        row.operator("object.rotkit_screw_blend_setup", text="From Selected")
        for item in sb.targets:
            r = blend.row(align=True)
            r.prop(item, "target", text="")
            r.prop(item, "weight", text="")
        if sb.enabled:
            try:
                screw_blend.blend_matrix(ob)
            except screw_blend.BlendError as err:
                blend.label(text=str(err), icon="ERROR")
            blend.operator("object.rotkit_screw_blend_bake")


_classes = (ROTKIT_PT_screw_blend,)


register, unregister = bpy.utils.register_classes_factory(_classes)
