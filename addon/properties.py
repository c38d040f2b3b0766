"""Object.rotkit: the per-object group that holds each feature's stored results and settings."""

import bpy
from bpy.props import PointerProperty

from .features.inertia.props import ROTKIT_PG_mass_properties
from .features.principal_axes.props import ROTKIT_PG_principal_axes
from .features.screw_blend.props import ROTKIT_PG_screw_blend


class ROTKIT_PG_object(bpy.types.PropertyGroup):
    principal: PointerProperty(type=ROTKIT_PG_principal_axes)
    screw_blend: PointerProperty(type=ROTKIT_PG_screw_blend)
    mass: PointerProperty(type=ROTKIT_PG_mass_properties)


def register():
    bpy.utils.register_class(ROTKIT_PG_object)
    bpy.types.Object.rotkit = PointerProperty(type=ROTKIT_PG_object)


def unregister():
    del bpy.types.Object.rotkit
    bpy.utils.unregister_class(ROTKIT_PG_object)
