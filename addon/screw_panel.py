"""N-panel section "Screw Motion" (tab Rotation)."""

import math

import bpy

from . import action_api, screw_params


class ROTKIT_PT_screw_motion(bpy.types.Panel):
    bl_label = "Screw Motion"
    bl_idname = "ROTKIT_PT_screw_motion"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Rotation"

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        col.operator("anim.rotkit_bake_screw")
        col.operator("anim.rotkit_convert_rotation")
        target = screw_params.active_target(context)
        if target is None:
            layout.label(text="No active object", icon="INFO")
            return
        box = layout.box()
        box.label(text=f"{target.label}: next screw", icon="CON_FOLLOWPATH")
        if action_api.fcurves(target.ob) is None:
            box.label(text="Not animated")
        else:
            try:
                p = screw_params.screw_between_keys(target, context.scene.frame_current)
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

        ob = context.active_object
        if ob is not None and context.mode == "OBJECT":
            sb = ob.rotkit.screw_blend
            blend = layout.box()
            row = blend.row()
            row.prop(sb, "enabled")
            row.operator("object.rotkit_screw_blend_setup", text="From Selected")
            for item in sb.targets:
                r = blend.row(align=True)
                r.prop(item, "target", text="")
                r.prop(item, "weight", text="")
            if sb.enabled:
                from . import screw_blend

                try:
                    screw_blend.blend_matrix(ob)
                except screw_blend.BlendError as err:
                    blend.label(text=str(err), icon="ERROR")
                blend.operator("object.rotkit_screw_blend_bake")


_classes = (ROTKIT_PT_screw_motion,)


register, unregister = bpy.utils.register_classes_factory(_classes)
