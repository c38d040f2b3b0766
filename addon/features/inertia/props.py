"""Per-object mass properties stored in the .blend file (Object.rotkit.mass)."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, StringProperty

MODES = (
    ("EXACT", "Exact", "The closed, consistently oriented solid the mesh bounds"),
    ("SHELL", "Shell", "A uniform thin surface (density is mass per unit area)"),
    ("CONVEX", "Convex", "The solid convex hull of the vertices"),
)


class ROTKIT_PG_mass_properties(bpy.types.PropertyGroup):
    """Result of Compute Mass Properties (rotkit.mass_properties on the evaluated mesh)."""

    valid: BoolProperty(name="Valid", default=False, description="Computed at least once")
    world_space: BoolProperty(
        name="World Space",
        default=True,
        description="Values in world space (else the mesh's own coordinates)",
    )
    mode: EnumProperty(name="Mode", items=MODES, default="EXACT")
    density: FloatProperty(name="Density", description="Mass per unit volume (shell: per unit area)")
    volume: FloatProperty(name="Volume", description="Solid volume (shell: enclosed volume if closed)")
    area: FloatProperty(name="Area", description="Surface area (convex: of the hull)")
    mass: FloatProperty(name="Mass")
    center_of_mass: FloatVectorProperty(name="Center of Mass", size=3, subtype="TRANSLATION")
    inertia: FloatVectorProperty(
        name="Inertia", size=9, description="3x3 about the center of mass, row-major"
    )
    principal_moments: FloatVectorProperty(name="Principal Moments", size=3, description="Descending")
    principal_orientation: FloatVectorProperty(
        name="Principal Orientation",
        size=4,
        subtype="QUATERNION",
        default=(1.0, 0.0, 0.0, 0.0),
        description="[w, x, y, z]; local X, Y, Z = axes of the principal moments, in order",
    )
    box_size: FloatVectorProperty(
        name="Box Size", size=3, subtype="XYZ_LENGTH", description="Equivalent solid box: full sides"
    )
    box_clamped: BoolProperty(name="Box Clamped", description="Moments no solid box has: a side was set to 0")
    closed: BoolProperty(name="Closed")
    inverted: BoolProperty(name="Inverted", description="Normals pointed inwards; integrated flipped")
    summary: StringProperty(name="Diagnostics")
    source: StringProperty(
        name="Source", description="Fingerprint of the evaluated mesh (and, in world space, the transform) it is of"
    )


_classes = (ROTKIT_PG_mass_properties,)


register, unregister = bpy.utils.register_classes_factory(_classes)
