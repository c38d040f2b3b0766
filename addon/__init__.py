"""Rotation Toolkit: Blender extension (registration only; see the submodules)."""

from . import (
    cli,
    inertia_ops,
    inertia_panel,
    inertia_props,
    operators,
    overlay_bake,
    overlay_cache,
    overlay_draw,
    overlay_panel,
    overlay_props,
    panels,
    properties,
    rotation_ops,
    screw_blend,
    screw_ops,
    screw_panel,
)

# Order matters: property groups before the operators and panels that use them
# (inertia_props before properties, whose Object.rotkit group points at it).
_modules = (
    inertia_props,
    properties,
    overlay_props,
    overlay_cache,
    overlay_draw,
    operators,
    inertia_ops,
    screw_blend,
    screw_ops,
    rotation_ops,
    overlay_bake,
    panels,
    inertia_panel,
    screw_panel,
    overlay_panel,
    cli,
)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
