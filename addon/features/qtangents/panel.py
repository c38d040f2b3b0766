"""N-panel section "Tangent Frames" (tab Rotation): the store and what the active mesh holds."""

import bpy

from ...blender import attributes
from ...core import qtangents
from ...ui.panels import RotationTab


class ROTKIT_PT_qtangents(RotationTab, bpy.types.Panel):
    bl_label = "Tangent Frames"
    bl_idname = "ROTKIT_PT_qtangents"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        layout.operator("object.rotkit_store_qtangents", icon="ORIENTATION_NORMAL")
        ob = context.active_object
        if ob is None or ob.type != "MESH":
            layout.label(text="Select a mesh object", icon="INFO")
            return
        mesh = ob.data
        if len(mesh.uv_layers) == 0:
            layout.label(text="No UV map: no tangent space", icon="ERROR")
        if attributes.has_corner_quaternions(mesh, qtangents.ATTRIBUTE):
            layout.label(text=f"{qtangents.ATTRIBUTE}: {len(mesh.loops)} face corners", icon="CHECKMARK")
        else:
            layout.label(text=f"No {qtangents.ATTRIBUTE} attribute yet", icon="INFO")


_classes = (ROTKIT_PT_qtangents,)

register, unregister = bpy.utils.register_classes_factory(_classes)
