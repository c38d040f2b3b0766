"""Per-object results stored in the .blend file (Object.rotkit)."""

import bpy
from bpy.props import BoolProperty, CollectionProperty, FloatProperty, FloatVectorProperty, PointerProperty

from .inertia_props import ROTKIT_PG_mass_properties


class ROTKIT_PG_principal_axes(bpy.types.PropertyGroup):
    """Principal axes of an object's vertices, from Compute Principal Axes."""

    valid: BoolProperty(name="Valid", default=False, description="Computed at least once")
    world_space: BoolProperty(name="World Space", default=True)
    center: FloatVectorProperty(name="Center", size=3, subtype="TRANSLATION", description="Mean of the vertices")
    orientation: FloatVectorProperty(
        name="Orientation", size=4, subtype="QUATERNION", default=(1.0, 0.0, 0.0, 0.0),
        description="[w, x, y, z]; local X, Y, Z = long, medium, short axis",
    )
    variances: FloatVectorProperty(name="Variances", size=3, description="Along the long, medium, short axes")
    box_center: FloatVectorProperty(name="Box Center", size=3, subtype="TRANSLATION")
    box_size: FloatVectorProperty(name="Box Size", size=3, subtype="XYZ_LENGTH")


def _screw_blend_changed(self, context):
    from . import screw_blend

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


class ROTKIT_PG_object(bpy.types.PropertyGroup):
    principal: PointerProperty(type=ROTKIT_PG_principal_axes)
    screw_blend: PointerProperty(type=ROTKIT_PG_screw_blend)
    mass: PointerProperty(type=ROTKIT_PG_mass_properties)


_classes = (ROTKIT_PG_principal_axes, ROTKIT_PG_screw_blend_target, ROTKIT_PG_screw_blend, ROTKIT_PG_object)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.rotkit = PointerProperty(type=ROTKIT_PG_object)


def unregister():
    del bpy.types.Object.rotkit
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
