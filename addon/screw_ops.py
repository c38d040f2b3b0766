"""Operators for screw motion: Bake Screw Interpolation."""

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from . import action_api, screw_bake


def targets_from_context(context) -> list:
    """Selected pose bones in Pose Mode, else the selected objects (those with an action)."""
    if context.mode == "POSE":
        bones = context.selected_pose_bones or []
        return [screw_bake.Target(pb.id_data, pb, f'pose.bones["{pb.name}"]') for pb in bones]
    return [screw_bake.Target(ob, ob, "") for ob in context.selected_objects]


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
            layout.prop(self, "distance_tolerance")
        layout.prop(self, "ease")
        layout.prop(self, "use_frame_range")

    def execute(self, context):
        scene = context.scene
        opts = screw_bake.BakeOptions(
            space=self.space, keys=self.keys, step=self.step, angle_tolerance=self.angle_tolerance,
            distance_tolerance=self.distance_tolerance, ease=self.ease,
            frame_start=scene.frame_start if self.use_frame_range else None,
            frame_end=scene.frame_end if self.use_frame_range else None,
        )
        targets = [t for t in targets_from_context(context) if action_api.fcurves(t.ob) is not None]
        plans, errors = screw_bake.bake(targets, opts)
        for e in errors:
            self.report({"ERROR"}, e)
        if errors:
            self.report({"ERROR"}, "Nothing was changed")
            return {"CANCELLED"}
        for p in plans:
            for w in p.warnings:
                self.report({"WARNING"}, w)
        keys = sum(len(p.frames) for p in plans)
        self.report({"INFO"}, f"Baked screw motion for {len(plans)} target(s): {keys} keys per channel in total")
        return {"FINISHED"}


class ROTKIT_OT_screw_blend_setup(bpy.types.Operator):
    """Make the active object follow the dual-quaternion blend of the other selected objects (equal weights)"""

    bl_idname = "object.rotkit_screw_blend_setup"
    bl_label = "Screw Blend From Selected"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            cls.poll_message_set("Switch to Object Mode")
            return False
        ob = context.active_object
        if ob is None or len([o for o in context.selected_objects if o != ob]) < 1:
            cls.poll_message_set("Select the targets, then the follower last (active)")
            return False
        return True

    def execute(self, context):
        from . import screw_blend

        ob = context.active_object
        if ob.library is not None:
            self.report({"ERROR"}, f"{ob.name}: linked library data cannot be changed")
            return {"CANCELLED"}
        sb = ob.rotkit.screw_blend
        targets = [o for o in context.selected_objects if o != ob]
        sb.targets.clear()
        for t in targets:
            item = sb.targets.add()
            item.target = t
            item.weight = 1.0 / len(targets)
        sb.enabled = True
        screw_blend.update_all(context.scene)
        mirrored = [t.name for t in targets if t.matrix_world.determinant() < 0.0]
        if mirrored:  # a reflection is no rotation: decomposing it gives a rotation and a negative scale
            self.report({"WARNING"}, f"{', '.join(mirrored)}: mirrored (negative scale); the blend uses the rotation "
                                     "its matrix decomposes into, so the follower's axes are not mirrored with it")
        self.report({"INFO"}, f"{ob.name} follows the screw blend of {', '.join(t.name for t in targets)}")
        return {"FINISHED"}


class ROTKIT_OT_screw_blend_bake(bpy.types.Operator):
    """Key the active object's Screw Blend on every frame of the scene range, then turn the live blend off"""

    bl_idname = "object.rotkit_screw_blend_bake"
    bl_label = "Bake Screw Blend"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        ob = context.active_object
        if ob is None or not ob.rotkit.screw_blend.enabled:
            cls.poll_message_set("The active object has no Screw Blend turned on")
            return False
        return True

    def execute(self, context):
        from . import screw_blend

        ob = context.active_object
        try:
            screw_blend.blend_matrix(ob)
            n = screw_blend.bake(ob, context.scene.frame_start, context.scene.frame_end)
        except screw_blend.BlendError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{ob.name}: baked the screw blend on {n} frames")
        return {"FINISHED"}


_classes = (ROTKIT_OT_bake_screw, ROTKIT_OT_screw_blend_setup, ROTKIT_OT_screw_blend_bake)


register, unregister = bpy.utils.register_classes_factory(_classes)
