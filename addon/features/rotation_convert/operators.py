"""Operator: Convert Rotation Mode (keeps the animation)."""

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from ...blender.selection import targets_from_context
from ...ui import polls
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
        ("EVERY", "Every Frame", "A key on every frame, its handles fitted to the motion (exact at every frame, "
                                 "and between frames)"),
        ("SOURCE", "Source Keys", "Keys where the source channels had keys, and the fewest more that keep the "
                                  "motion within Tolerance between frames (handles fitted to the motion)"),
        ("ADAPTIVE", "Adaptive", "The fewest keys (handles fitted to the motion) that keep the motion within "
                                 "Tolerance between frames"),
        ("STEP", "Every Nth Frame", "A key every Step frames, and on the source keys (handles fitted to the motion)"),
    ))
    step: IntProperty(name="Step", default=2, min=1)
    tolerance: FloatProperty(name="Tolerance", default=0.01, min=1e-6, soft_max=1.0, precision=4,
                             description="The largest angle (degrees) the converted motion may differ from the "
                                         "original at any sub-frame: Source Keys and Adaptive place keys to keep "
                                         "it, Every Frame adds keys between frames where needed")
    fit_handles: BoolProperty(name="Fit Handles", default=True,
                              description="Bezier handles fitted to the source motion at each key (off: linear "
                                          "keys every frame, automatic handles otherwise, as before)")
    all_actions: BoolProperty(name="All Actions", default=False,
                              description="Convert every action the selected objects play (the active one and "
                                          "those of their NLA strips), not only the active one")

    @classmethod
    def poll(cls, context):
        return polls.objects_or_pose_bones(cls, context, targets_from_context(context))

    def execute(self, context):
        targets, driven = rotation_convert.split_driven(targets_from_context(context))
        if driven and not targets:
            self.report({"ERROR"}, f"Nothing to convert: the rotation of every selected target is driven "
                                   f"(e.g. {next(iter(driven))}: {next(iter(driven.values()))})")
            return {"CANCELLED"}
        frames, mode_name = {}, self.mode
        if self.keys == "ADAPTIVE" and not self.fit_handles:
            self.report({"ERROR"}, "Adaptive keys need Fit Handles")
            return {"CANCELLED"}
        details = {}
        how = dict(handles="fitted" if self.fit_handles else "auto", tolerance=float(np.radians(self.tolerance)),
                   details=details)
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
            fidelity, errors = best_order.convert_targets(targets, orders, self.keys.lower(), self.step, frames, **how)
        else:
            notes = rotation_convert.lock_notes(targets, self.mode) + rotation_convert.order_notes(targets, self.mode)
            convert = rotation_convert.convert_all_actions if self.all_actions else rotation_convert.convert_targets
            fidelity, errors = convert(targets, self.mode, self.keys.lower(), self.step, frames, **how)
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
        limit = self.tolerance if self.fit_handles else 0.01
        level = {"WARNING"} if np.degrees(worst) > limit else {"INFO"}
        fix = ""
        if level == {"WARNING"}:
            fix = ("; the curves between the keys differ from the original: use Keys: Every Frame with Fit Handles "
                   "to keep the motion (then Ctrl Z and convert again)")
        whole = max((d["whole_frame_rad"] for d in details.values() if d["whole_frame_rad"] is not None),
                    default=None)
        between = (f" (between frames, {conversion_samples()} samples a frame; {np.degrees(whole):.3g} deg at whole "
                   "frames)") if whole is not None else " (at whole frames)"
        n_keys = sum(d["keys"] for d in details.values())
        self.report(level, f"Converted {len(targets)} to {mode_name} ({len(fidelity)} animated, {n_keys} keys per "
                           f"channel in all); largest difference from the original motion {np.degrees(worst):.3g} "
                           f"deg{where}{between}{fix}")
        for note in notes:
            self.report({"WARNING"}, note)
        if driven:
            self.report({"WARNING"}, f"Left {len(driven)} target(s) whose rotation is driven as they were: "
                                     + ", ".join(list(driven)[:8]) + (" ..." if len(driven) > 8 else ""))
        return {"FINISHED"}


def conversion_samples() -> int:
    from ...core.fitting import SUBFRAMES
    return SUBFRAMES


_classes = (ROTKIT_OT_convert_rotation,)


register, unregister = bpy.utils.register_classes_factory(_classes)
