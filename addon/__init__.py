"""Rotation Toolkit: Blender extension (registration only).

Layers (docs/development.md, "Add-on layout"):
- core/: no Blender (numpy and rotkit only): the logic, tested without Blender;
- blender/: the Blender boundary, the only code that moves Blender data into arrays and back;
- features/<feature>/: each feature's operators, panel and properties (never another feature's);
- ui/: UI helpers the features share; cli/: the batch tool, calling the features' functions.
Nothing is imported until register(), so core/ imports without Blender.
"""


def _modules():
    from . import cli, properties
    from .features import (
        euler_filter,
        inertia,
        orientation_map,
        overlay,
        principal_axes,
        qtangents,
        rotation_convert,
        screw_bake,
        screw_blend,
        spin,
    )

    # Each feature registers its own property groups, operators and panels; Object.rotkit (properties)
    # holds three features' groups, so it follows them; the Screw Blend panel sits in Screw Motion's.
    return (principal_axes, inertia, screw_bake, screw_blend, properties, rotation_convert, overlay, qtangents, spin,
            orientation_map, euler_filter, cli)


def register():
    for module in _modules():
        module.register()


def unregister():
    for module in reversed(_modules()):
        module.unregister()
