"""Operator: Convert Rotation Mode (keeps the animation)."""

import bpy
import numpy as np
from bpy.props import EnumProperty, IntProperty

from ...blender.selection import targets_from_context
from . import convert as rotation_convert

_MODE_ITEMS = [(m, m.replace("_", " ").title() if "_" in m or m == "QUATERNION" else f"{m} Euler", "")
               for m in rotation_convert.MODES]


class ROTKIT_OT_convert_rotation(bpy.types.Operator):
    """Change the rotation mode of the selected objects or pose bones and convert their animation"""

    bl_idname = "anim.rotkit_convert_rotation"
    bl_label = "Convert Rotation Mode"
    bl_options = {"REGISTER", "UNDO"}

    mode: EnumProperty(name="Mode", items=_MODE_ITEMS, default="QUATERNION")
    keys: EnumProperty(name="Keys", default="EVERY", items=(
        ("EVERY", "Every Frame", "A key on every frame (exact at every frame)"),
        ("SOURCE", "Source Keys", "Keys where the source channels had keys (Bezier between them: "
                                  "fewer keys, but the motion in between changes)"),
        ("STEP", "Every Nth Frame", "A key every Step frames, and on the source keys"),
    ))
    step: IntProperty(name="Step", default=2, min=1)

    @classmethod
    def poll(cls, context):
        if context.mode not in ("OBJECT", "POSE"):
            cls.poll_message_set("Switch to Object Mode, or Pose Mode for pose bones")
            return False
        if not targets_from_context(context):
            cls.poll_message_set("Select objects, or pose bones in Pose Mode")
            return False
        return True

    def execute(self, context):
        targets = targets_from_context(context)
        notes = rotation_convert.lock_notes(targets, self.mode) + rotation_convert.order_notes(targets, self.mode)
        fidelity, errors = rotation_convert.convert_targets(targets, self.mode, self.keys.lower(), self.step)
        for e in errors:
            self.report({"ERROR"}, e)
        if errors:
            self.report({"ERROR"}, "Nothing was changed")
            return {"CANCELLED"}
        worst = max(fidelity.values(), default=0.0)
        level = {"WARNING"} if np.degrees(worst) > 0.01 else {"INFO"}
        self.report(level, f"Converted {len(targets)} to {self.mode} ({len(fidelity)} animated); "
                           f"largest difference from the original motion {np.degrees(worst):.3g} deg"
                           + (" (use Keys: Every Frame to keep the motion exactly)" if level == {"WARNING"} else ""))
        for note in notes:
            self.report({"WARNING"}, note)
        return {"FINISHED"}


_classes = (ROTKIT_OT_convert_rotation,)


register, unregister = bpy.utils.register_classes_factory(_classes)
