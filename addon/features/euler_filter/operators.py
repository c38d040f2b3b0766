"""Operator: Fix Euler Discontinuities (Graph Editor's Channel menu and the Rotation tab)."""

import bpy
import numpy as np
from bpy.props import IntProperty

from ...blender.selection import targets_from_context
from ...ui import polls
from . import filter as euler_filter


class ROTKIT_OT_euler_filter(bpy.types.Operator):
    """Remove 360-degree jumps and Euler flips from the rotation curves of the selected objects or pose bones,
    per frame, adding keys only where needed; the motion stays as it was"""

    bl_idname = "anim.rotkit_euler_filter"
    bl_label = "Fix Euler Discontinuities"
    bl_options = {"REGISTER", "UNDO"}

    per_frame: IntProperty(name="Check Samples per Frame", default=8, min=1, max=64,
                           description="Samples per frame at which the result is compared with the source between "
                                       "frames (1: at whole frames and keys only)")

    @classmethod
    def poll(cls, context):
        return polls.objects_or_pose_bones(cls, context, targets_from_context(context))

    def execute(self, context):
        targets = targets_from_context(context)
        results, unchanged, skipped, errors = euler_filter.filter_targets(targets, self.per_frame)
        for e in errors:
            self.report({"ERROR"}, e)
        if errors:
            self.report({"ERROR"}, "Nothing was changed")
            return {"CANCELLED"}
        if not results and not unchanged:
            why = skipped[0] if skipped else "nothing selected"
            self.report({"WARNING"}, f"No Euler rotation keys to filter ({why})")
            return {"CANCELLED"}
        flips = sum(r.flips for r in results)
        added = sum(r.keys_added for r in results)
        worst_f = max((r.worst_frame_rad for r in results), default=0.0)
        worst_b = max((r.worst_between_rad for r in results), default=0.0)
        level = {"WARNING"} if np.degrees(max(worst_f, worst_b)) > 0.01 else {"INFO"}
        self.report(level, f"Removed {flips} discontinuit{'y' if flips == 1 else 'ies'} on {len(results)} "
                           f"target(s), {added} key(s) added ({len(unchanged)} already continuous); motion "
                           f"unchanged to {np.degrees(worst_f):.2g} deg at frames, {np.degrees(worst_b):.2g} deg "
                           "between them (next to every change, outside the discontinuities)")
        if skipped:
            self.report({"INFO"}, f"Skipped {len(skipped)}: " + "; ".join(skipped[:6])
                        + (" ..." if len(skipped) > 6 else ""))
        return {"FINISHED"}


def draw_menu(self, context):
    self.layout.separator()
    self.layout.operator(ROTKIT_OT_euler_filter.bl_idname)


_classes = (ROTKIT_OT_euler_filter,)
_register_classes, _unregister_classes = bpy.utils.register_classes_factory(_classes)


def register():
    _register_classes()
    bpy.types.GRAPH_MT_channel.append(draw_menu)


def unregister():
    bpy.types.GRAPH_MT_channel.remove(draw_menu)
    _unregister_classes()
