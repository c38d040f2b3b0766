"""Principal axes stored per object in the .blend file (Object.rotkit.principal)."""

import bpy
from bpy.props import BoolProperty, BoolVectorProperty, FloatVectorProperty, IntProperty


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
    defined: BoolVectorProperty(
        name="Defined", size=3, default=(True, True, True),
        description="Whether the vertices determine the long, medium, short axis (not where two variances "
                    "are equal: any turn about the other axis fits as well)",
    )
    dimension: IntProperty(name="Dimension", default=3, min=1, max=3,
                           description="1: the vertices lie on a line, 2: in a plane, 3: neither")


_classes = (ROTKIT_PG_principal_axes,)


register, unregister = bpy.utils.register_classes_factory(_classes)
