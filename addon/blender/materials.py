"""Materials, across Blender versions."""

import bpy


def new_material(name):
    """A new material with its node tree (5.0 made node trees always on and deprecated use_nodes)."""
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    return mat
