"""Operator: Bake Screw Interpolation."""

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from ...blender import action_api
from ...blender.selection import targets_from_context
from . import bake


class ROTKIT_OT_bake_screw(bpy.types.Operator):
    """Resample the motion between consecutive keys as screw motions (rotation and translation together)"""

    bl_idname = "anim.rotkit_bake_screw"
    bl_label = "Bake Screw Interpolation"
    bl_options = {"REGISTER", "UNDO"}

    space: EnumProperty(name="Space", default="LOCAL", items=(
        ("LOCAL", "Local", "Interpolate the channels' own (parent or bone) space"),
        ("WORLD", "World", "Interpolate the world-space motion (objects only; evaluates animated parents)"),
    ))
    keys: EnumProperty(name="Keys", default="EVERY", items=(
        ("EVERY", "Every Frame", "A key on every frame"),
        ("STEP", "Every Nth Frame", "A key every Step frames (and on the original keys)"),
        ("ADAPTIVE", "Adaptive", "The fewest keys whose linear interpolation stays within the tolerances"),
    ))
    step: IntProperty(name="Step", default=2, min=1, soft_max=24)
    angle_tolerance: FloatProperty(name="Angle Tolerance", subtype="ANGLE", default=np.radians(0.05),
                                   min=1e-7, soft_max=np.radians(5))
    relative_distance: BoolProperty(name="Relative to Size", default=True,
                                    description="The distance tolerance is a fraction of each target's size (a "
                                                "rig's rest extent, an object's size or motion), so it suits any "
                                                "scale; off: in scene units")
    relative_tolerance: FloatProperty(name="Distance Tolerance", default=1e-4, min=1e-9, soft_max=0.01,
                                      precision=6, description="Fraction of the target's size (and of its scale)")
    distance_tolerance: FloatProperty(name="Distance Tolerance", subtype="DISTANCE", default=1e-4,
                                      min=1e-8, soft_max=0.1)
    ease: BoolProperty(name="Keep Ease", default=False,
                       description="Map each segment's original easing onto the screw parameter "
                                   "(off: constant screw speed within a segment)")
    use_frame_range: BoolProperty(name="Frame Range", default=False,
                                  description="Only bake keys within the scene's frame range")

    @classmethod
    def poll(cls, context):
        targets = targets_from_context(context)
        if not targets:
            cls.poll_message_set("Select an animated object, or pose bones in Pose Mode")
            return False
        if not any(action_api.fcurves(t.ob) for t in targets):
            cls.poll_message_set("The selection has no animation (keyframes) to bake")
            return False
        return True

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "space")
        layout.prop(self, "keys")
        if self.keys == "STEP":
            layout.prop(self, "step")
        if self.keys == "ADAPTIVE":
            layout.prop(self, "angle_tolerance")
            layout.prop(self, "relative_distance")
            layout.prop(self, "relative_tolerance" if self.relative_distance else "distance_tolerance")
        layout.prop(self, "ease")
        layout.prop(self, "use_frame_range")

    def execute(self, context):
        scene = context.scene
        opts = bake.BakeOptions(
            space=self.space, keys=self.keys, step=self.step, angle_tolerance=self.angle_tolerance,
            distance_tolerance=None if self.relative_distance else self.distance_tolerance,
            relative_tolerance=self.relative_tolerance, ease=self.ease,
            frame_start=scene.frame_start if self.use_frame_range else None,
            frame_end=scene.frame_end if self.use_frame_range else None,
        )
        targets = [t for t in targets_from_context(context) if action_api.fcurves(t.ob) is not None]
        skipped = []
        plans, errors = bake.bake(targets, opts, skipped)
        for e in errors:
            self.report({"ERROR"}, e)
        if errors:
            self.report({"ERROR"}, "Nothing was changed")
            return {"CANCELLED"}
        for p in plans:
            for w in p.warnings:
                self.report({"WARNING"}, w)
            for n in p.turn_notes:
                self.report({"INFO"}, n)
        keys = sum(len(p.frames) for p in plans)
        partial = {}
        for p in plans:
            if p.partial:
                partial.setdefault(p.partial, []).append(p.target.owner.name)
        spaces = {}
        for p in plans:
            for n in p.notes:
                if n.startswith("world space"):
                    spaces.setdefault(n, []).append(p.target.owner.name)
        for what, names in sorted(spaces.items()):
            self.report({"INFO"}, f"{what[0].upper()}{what[1:]}: {_names(names)}")
        for what, names in sorted(partial.items()):
            self.report({"INFO"}, f"Baked {what}: {_names(names)}")
        if skipped:
            self.report({"INFO"}, f"Skipped {len(skipped)} target(s) with nothing to bake (fewer than two keys, or "
                                  f"every channel locked): {_names(label for label, _ in skipped)}")
        self.report({"INFO"}, f"Baked screw motion for {len(plans)} target(s): {keys} keys per channel in total"
                              + (f"; skipped {len(skipped)} with nothing to bake" if skipped else ""))
        return {"FINISHED"}


def _names(names, most=8) -> str:
    """'a, b, c' or 'a, b, ... (+12 more)'."""
    names = list(names)
    return ", ".join(names[:most]) + (f", ... (+{len(names) - most} more)" if len(names) > most else "")


_classes = (ROTKIT_OT_bake_screw,)


register, unregister = bpy.utils.register_classes_factory(_classes)
