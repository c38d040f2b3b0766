"""The sidebar tab every Rotation Toolkit panel sits in."""


class RotationTab:
    """Mixin for bpy.types.Panel: the 3D viewport's sidebar (N), tab "Rotation"."""

    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Rotation"
