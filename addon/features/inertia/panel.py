"""N-panel section "Inertia" in the 3D viewport's "Rotation" tab: the tools and the stored results."""

import bpy

from ...ui.panels import RotationTab


class ROTKIT_PT_inertia(RotationTab, bpy.types.Panel):
    bl_label = "Inertia"
    bl_idname = "ROTKIT_PT_inertia"

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        col.operator("object.rotkit_mass_properties")
        col.operator("object.rotkit_add_inertia_box")
        col.operator("object.rotkit_align_principal")
        col.operator("object.rotkit_set_rigid_body_mass")
        col.operator("export_scene.rotkit_inertia")
        ob = context.active_object
        if ob is None or ob.type != "MESH":
            layout.label(text="Select a mesh object", icon="INFO")
            return
        p = ob.rotkit.mass
        if not p.valid:
            layout.label(text="Not computed yet", icon="INFO")
            return
        box = layout.column(align=True)
        box.label(text=f"{p.mode.title()}, {'world' if p.world_space else 'object'} space")
        box.label(text=p.summary, icon="ERROR" if p.inverted or not p.closed else "CHECKMARK")
        box.prop(p, "mass")
        box.prop(p, "volume")
        box.prop(p, "area")
        box.prop(p, "center_of_mass")
        box.prop(p, "principal_moments")
        box.prop(p, "principal_orientation")
        box.prop(p, "box_size")
        if p.box_clamped:
            box.label(text="No solid box has these moments (side clamped)", icon="ERROR")


_classes = (ROTKIT_PT_inertia,)


register, unregister = bpy.utils.register_classes_factory(_classes)
