"""N-panel section "Screw Motion" (tab Rotation)."""

import math

import bpy

from ...blender import action_api, poses
from ...blender.selection import active_target
from ...ui.panels import RotationTab


class ROTKIT_PT_screw_motion(RotationTab, bpy.types.Panel):
    bl_label = "Screw Motion"
    bl_idname = "ROTKIT_PT_screw_motion"

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        col.operator("anim.rotkit_bake_screw")
        col.operator("anim.rotkit_convert_rotation")
        target = active_target(context)
        if target is None:
            layout.label(text="No active object", icon="INFO")
            return
        box = layout.box()
        box.label(text=f"{target.label}: next screw", icon="CON_FOLLOWPATH")
        if action_api.fcurves(target.ob) is None:
            box.label(text="Not animated")
        else:
            try:
                p = poses.screw_between_keys(target, context.scene.frame_current)
            except ValueError as err:
                p = None
                box.label(text=str(err), icon="ERROR")
            if p is None:
                box.label(text="Needs two keys")
            else:
                box.label(text=f"Frames {p.frame_a:g} \u2192 {p.frame_b:g} ({p.space})")
                box.label(text="Axis ({:.3f}, {:.3f}, {:.3f})".format(*p.axis))
                box.label(text="Through ({:.3f}, {:.3f}, {:.3f})".format(*p.point))
                box.label(text=f"Angle {math.degrees(p.angle):.2f}\u00b0, slide {p.displacement:.4f}")
                pitch = "\u221e (pure translation)" if math.isinf(p.pitch) else f"{p.pitch:.4f} per radian"
                box.label(text=f"Pitch {pitch}")


_classes = (ROTKIT_PT_screw_motion,)


register, unregister = bpy.utils.register_classes_factory(_classes)
