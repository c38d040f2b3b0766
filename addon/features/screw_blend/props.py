"""Screw Blend settings stored per object in the .blend file (Object.rotkit.screw_blend)."""

import bpy
from bpy.props import BoolProperty, CollectionProperty, FloatProperty, PointerProperty

from . import blend as screw_blend


def _screw_blend_changed(self, context):
    screw_blend.followers_changed()
    screw_blend.update_all(bpy.context.scene)


class ROTKIT_PG_screw_blend_target(bpy.types.PropertyGroup):
    """One parent of a Screw Blend: an object and its weight."""

    target: PointerProperty(name="Target", type=bpy.types.Object, update=_screw_blend_changed)
    weight: FloatProperty(name="Weight", default=1.0, min=0.0, soft_max=1.0, update=_screw_blend_changed)


class ROTKIT_PG_screw_blend(bpy.types.PropertyGroup):
    """The object follows the dual-quaternion blend (DLB) of its targets' world transforms."""

    enabled: BoolProperty(name="Screw Blend", default=False, update=_screw_blend_changed,
                          description="Follow the dual-quaternion blend of the targets (no shear, no candy-wrapper)")
    targets: CollectionProperty(type=ROTKIT_PG_screw_blend_target)
    active_index: bpy.props.IntProperty()


_classes = (ROTKIT_PG_screw_blend_target, ROTKIT_PG_screw_blend)


register, unregister = bpy.utils.register_classes_factory(_classes)
