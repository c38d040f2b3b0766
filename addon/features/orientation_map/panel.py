"""N-panel section "Orientation Map" (tab "Rotation")."""

import bpy

from ...ui.panels import RotationTab


class ROTKIT_PT_orientation_map(RotationTab, bpy.types.Panel):
    bl_label = "Orientation Map"
    bl_idname = "ROTKIT_PT_orientation_map"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        layout.operator("object.rotkit_bake_orientation_map")
        ob = context.active_object
        if ob is None or ob.type != "MESH":
            layout.label(text="Select a mesh object", icon="INFO")
            return
        names = [i.name for i in bpy.data.images if i.get("rotkit_orientation_map")]
        for name in names[:4]:
            layout.operator("object.rotkit_orientation_material", text=f"Material from {name}").image = name


_classes = (ROTKIT_PT_orientation_map,)

register, unregister = bpy.utils.register_classes_factory(_classes)
