"""N-panel section "Euler Curves" (tab Rotation): Fix Euler Discontinuities, and the active target's
gimbal-lock risk per rotation order (the best order)."""

import math

import bpy

from ...blender import rotation_samples
from ...blender.selection import active_target
from ...core import rotation_order
from ...ui.panels import RotationTab


class ROTKIT_PT_euler_curves(RotationTab, bpy.types.Panel):
    bl_label = "Euler Curves"
    bl_idname = "ROTKIT_PT_euler_curves"

    def draw(self, context):
        layout = self.layout
        layout.operator("anim.rotkit_euler_filter")
        target = active_target(context)
        if target is None:
            layout.label(text="No active object", icon="INFO")
            return
        box = layout.box()
        box.label(text=f"{target.label}: rotation order", icon="ORIENTATION_GIMBAL")
        try:
            sampled = rotation_samples.target_rotations(target)
        except ValueError as err:
            box.label(text=str(err), icon="ERROR")
            return
        if sampled is None:
            box.label(text="No rotation keys")
            return
        scores = rotation_order.order_scores(sampled[1])
        current = target.owner.rotation_mode
        best = rotation_order.best_order(scores, current if current in rotation_order.EULER_ORDERS else None)
        box.label(text=f"Best order {best}" + (" (the current one)" if best == current else f" (now {current})"))
        col = box.column(align=True)
        for s in scores:
            mark = "\u2605 " if s.order == best else ""
            col.label(text=f"{mark}{s.order}: middle angle at least {math.degrees(s.min_margin):.1f}\u00b0 from "
                           "\u00b190\u00b0")
        layout.operator("anim.rotkit_convert_rotation", text="Convert to Best Order").mode = "BEST_ORDER"


_classes = (ROTKIT_PT_euler_curves,)


register, unregister = bpy.utils.register_classes_factory(_classes)
