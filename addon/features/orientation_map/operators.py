"""Operators: Bake Orientation Map, Add Orientation Map Material."""

import bpy
from bpy.props import EnumProperty, IntProperty, StringProperty

from ...core import orientation_map as om
from ...ui import polls
from . import bake, nodes


def _mesh_objects(context):
    return [ob for ob in context.selected_objects if ob.type == "MESH"]


class ROTKIT_OT_bake_orientation_map(bpy.types.Operator):
    """Bake each selected mesh's tangent frames (from its active UV map) into an RGBA orientation map:
    every texel a quaternion (QTangent) of the surface frame"""

    bl_idname = "object.rotkit_bake_orientation_map"
    bl_label = "Bake Orientation Map"
    bl_options = {"REGISTER", "UNDO"}

    width: IntProperty(name="Width", default=1024, min=1, max=16384)
    height: IntProperty(name="Height", default=1024, min=1, max=16384)
    margin: IntProperty(name="Margin", default=16, min=0, max=254, description="Padding texels around UV islands")
    space: EnumProperty(
        name="Space",
        items=(("OBJECT", "Object", "The frame in object space"),
               ("TANGENT", "Tangent", "The frame relative to the mesh's own tangent frame (with a normal map)")),
        default="OBJECT",
    )
    texel: EnumProperty(
        name="Texel",
        items=(("RGBA8", "RGBA 8-bit", "4 x 8 bits (0.9 degrees worst)"),
               ("HALF", "RGBA Half", "4 x 16-bit float"),
               ("FLOAT", "RGBA Float", "4 x 32-bit float")),
        default="RGBA8",
    )
    normal_map: StringProperty(name="Normal Map", default="",
                               description="A tangent-space normal map image that perturbs the normal (optional)")

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        settings = om.BakeSettings(self.width, self.height, self.margin, self.space, self.texel)
        normal_map = None
        if self.normal_map:
            normal_map = bpy.data.images.get(self.normal_map)
            if normal_map is None:
                self.report({"ERROR"}, f"Normal map: there is no image named '{self.normal_map}'")
                return {"CANCELLED"}
        obs = _mesh_objects(context)
        wm = context.window_manager
        wm.progress_begin(0, 3 * len(obs))
        done, failed = [], []
        try:
            for k, ob in enumerate(obs):
                try:
                    image, result, times = bake.bake_object(
                        ob, context.evaluated_depsgraph_get(), settings, normal_map=normal_map,
                        progress=lambda step, k=k: wm.progress_update(3 * k + step))
                except ValueError as err:
                    failed.append(f"{ob.name}: {err}")
                    continue
                done.append((ob, image, result, times))
        finally:
            wm.progress_end()
        for message in failed:
            self.report({"ERROR"}, message)
        if not done:
            return {"CANCELLED"}
        for ob, image, result, times in done:
            for w in result.warnings:
                self.report({"WARNING"}, f"{ob.name}: {w}")
            total = sum(times.values())
            self.report({"INFO"}, f"{ob.name}: baked '{image.name}' ({settings.width} x {settings.height}, "
                                  f"{settings.texel}, {settings.space.lower()} space) in {total:.2f} s; "
                                  f"{bake.coverage_summary(result)}")
        return {"FINISHED"}


class ROTKIT_OT_orientation_material(bpy.types.Operator):
    """Give the active mesh a material whose Principled BSDF takes Normal and Tangent from an
    orientation map (anisotropic specular along the decoded tangent)"""

    bl_idname = "object.rotkit_orientation_material"
    bl_label = "Add Orientation Map Material"
    bl_options = {"REGISTER", "UNDO"}

    image: StringProperty(name="Image", default="", description="The orientation map (object or tangent space)")

    @classmethod
    def poll(cls, context):
        ob = context.active_object
        return polls.object_mode_with(cls, context, [ob] if ob is not None and ob.type == "MESH" else [],
                                      "Make a mesh object active")

    def execute(self, context):
        ob = context.active_object
        image = bpy.data.images.get(self.image)
        if image is None:
            self.report({"ERROR"}, f"{ob.name}: there is no image named '{self.image}'")
            return {"CANCELLED"}
        uv_map = None
        if image.get("rotkit_space", "OBJECT") == "TANGENT":
            uv_map = image.get("rotkit_uv_map", "")
            if uv_map and uv_map not in ob.data.uv_layers:
                self.report({"ERROR"}, f"{ob.name}: '{image.name}' is a tangent-space map of UV map '{uv_map}', "
                                       "which this mesh does not have")
                return {"CANCELLED"}
        mat = nodes.orientation_material(f"{ob.name}_orientation", image, tangent_space_uv_map=uv_map)
        ob.data.materials.clear()
        ob.data.materials.append(mat)
        self.report({"INFO"}, f"{ob.name}: material '{mat.name}' decodes '{image.name}'")
        return {"FINISHED"}


_classes = (ROTKIT_OT_bake_orientation_map, ROTKIT_OT_orientation_material)

register, unregister = bpy.utils.register_classes_factory(_classes)
