"""Operator: Store Tangent Frames as Quaternions (selected meshes -> `_QTANGENT` corner attribute)."""

import bpy
from bpy.props import EnumProperty

from ...core import qtangents
from ...ui import polls
from . import store


def _mesh_objects(context):
    return [ob for ob in context.selected_objects if ob.type == "MESH"]


class ROTKIT_OT_store_qtangents(bpy.types.Operator):
    """Store each face corner's tangent frame (Blender's tangents from the active UV map) as a unit
    quaternion, handedness in the sign of w, in the corner attribute _QTANGENT (glTF exports it with
    Data > Mesh > Attributes)"""

    bl_idname = "object.rotkit_store_qtangents"
    bl_label = "Store Tangent Frames as Quaternions"
    bl_options = {"REGISTER", "UNDO"}

    precision: EnumProperty(
        name="Precision",
        items=[(k, label, desc) for k, (_, label, desc) in qtangents.PRECISIONS.items()],
        default="FLOAT",
        description="Store the float32 quaternion, or snap it to what a quantized format decodes to",
    )

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        done, errors = store.store_objects(_mesh_objects(context), self.precision)
        for name, message in errors.items():
            self.report({"ERROR"}, f"{name}: {message}; nothing stored")
        for name, r in done.items():
            for problem in r["problems"]:
                self.report({"WARNING"}, f"{name}: {problem}")
        if not done:
            return {"CANCELLED"}
        corners = sum(r["corners"] for r in {r["mesh"]: r for r in done.values()}.values())
        self.report({"INFO"}, f"Stored {qtangents.ATTRIBUTE} ({self.precision.lower()}) on {len(done)} object(s), "
                              f"{corners} face corners")
        return {"FINISHED"}


def menu_entry(self, context):
    self.layout.separator()
    self.layout.operator(ROTKIT_OT_store_qtangents.bl_idname, icon="ORIENTATION_NORMAL")


_classes = (ROTKIT_OT_store_qtangents,)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.VIEW3D_MT_object.append(menu_entry)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(menu_entry)
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
