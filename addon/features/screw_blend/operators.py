"""Operators: Screw Blend From Selected, Bake Screw Blend."""

import bpy

from . import blend as screw_blend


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
        ob = context.active_object
        try:
            screw_blend.blend_matrix(ob)
            n = screw_blend.bake(ob, context.scene.frame_start, context.scene.frame_end)
        except screw_blend.BlendError as err:
            self.report({"ERROR"}, str(err))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{ob.name}: baked the screw blend on {n} frames")
        return {"FINISHED"}


_classes = (ROTKIT_OT_screw_blend_setup, ROTKIT_OT_screw_blend_bake)


register, unregister = bpy.utils.register_classes_factory(_classes)
