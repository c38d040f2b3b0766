"""Operator: Convert Rotation Mode (keeps the animation)."""

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, IntProperty

from ...blender.selection import targets_from_context
from . import best_order
from . import convert as rotation_convert

_MODE_ITEMS = [(m, m.replace("_", " ").title() if "_" in m or m == "QUATERNION" else f"{m} Euler", "")
               for m in rotation_convert.MODES] + [
    (best_order.BEST, "Best Euler Order", "Per target, the Euler order whose middle angle stays farthest from "
                                          "+-90 degrees over its animation (the least gimbal lock)")]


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
    all_actions: BoolProperty(name="All Actions", default=False,
                              description="Convert every action the selected objects play (the active one and "
                                          "those of their NLA strips), not only the active one")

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
        targets, driven = rotation_convert.split_driven(targets_from_context(context))
        if driven and not targets:
            self.report({"ERROR"}, f"Nothing to convert: the rotation of every selected target is driven "
                                   f"(e.g. {next(iter(driven))}: {next(iter(driven.values()))})")
            return {"CANCELLED"}
        frames, mode_name = {}, self.mode
        if self.mode == best_order.BEST:  # resolved per target, then one conversion per order
            if self.all_actions:
                self.report({"ERROR"}, "Best Euler Order converts the active actions only; turn off All Actions")
                return {"CANCELLED"}
            try:
                orders = best_order.resolve(targets)
            except ValueError as err:
                self.report({"ERROR"}, f"{err}; nothing was changed")
                return {"CANCELLED"}
            notes, mode_name = best_order.notes(targets, orders), best_order.summary(targets, orders)
            fidelity, errors = best_order.convert_targets(targets, orders, self.keys.lower(), self.step, frames)
        else:
            notes = rotation_convert.lock_notes(targets, self.mode) + rotation_convert.order_notes(targets, self.mode)
            convert = rotation_convert.convert_all_actions if self.all_actions else rotation_convert.convert_targets
            fidelity, errors = convert(targets, self.mode, self.keys.lower(), self.step, frames)
        for e in errors:
            self.report({"ERROR"}, e)
        if errors:
            self.report({"ERROR"}, "Nothing was changed")
            return {"CANCELLED"}
        worst = max(fidelity.values(), default=0.0)
        where = ""
        if fidelity:
            label = max(fidelity, key=fidelity.get)
            where = f" ({label.split(':')[-1]}, frame {frames[label]:g})" if frames.get(label) is not None else ""
        level = {"WARNING"} if np.degrees(worst) > 0.01 else {"INFO"}
        fix = ""
        if level == {"WARNING"}:
            fix = (f"; with Keys: {'Source Keys' if self.keys == 'SOURCE' else 'Every Nth Frame'} the curves between "
                   "the keys differ from the original: use Keys: Every Frame to keep the motion exactly (then "
                   "Ctrl Z and convert again)")
        self.report(level, f"Converted {len(targets)} to {mode_name} ({len(fidelity)} animated); "
                           f"largest difference from the original motion {np.degrees(worst):.3g} deg{where}{fix}")
        for note in notes:
            self.report({"WARNING"}, note)
        if driven:
            self.report({"WARNING"}, f"Left {len(driven)} target(s) whose rotation is driven as they were: "
                                     + ", ".join(list(driven)[:8]) + (" ..." if len(driven) > 8 else ""))
        return {"FINISHED"}


_classes = (ROTKIT_OT_convert_rotation,)


register, unregister = bpy.utils.register_classes_factory(_classes)
