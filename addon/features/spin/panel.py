"""N-panel section "Free Spin" (tab Rotation): Bake Free Spin, Spin Report and the active object's last bake."""

import bpy

from ...ui.panels import RotationTab
from . import bake


class ROTKIT_PT_free_spin(RotationTab, bpy.types.Panel):
    bl_label = "Free Spin"
    bl_idname = "ROTKIT_PT_free_spin"

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        col.operator("object.rotkit_bake_free_spin")
        col.operator("object.rotkit_spin_report")
        ob = context.active_object
        r = bake.recorded(ob) if ob is not None else None
        if r is None:
            return
        body, omega, opts = r
        box = layout.box()
        box.label(text=f"{ob.name}: frames {opts.frame_start}-{opts.frame_end}, {opts.method}", icon="PHYSICS")
        box.label(text="Moments {:.4g}, {:.4g}, {:.4g}".format(*body.moments))
        box.label(text="Spin ({:.3f}, {:.3f}, {:.3f}) rad/s".format(*omega))


_classes = (ROTKIT_PT_free_spin,)


register, unregister = bpy.utils.register_classes_factory(_classes)
