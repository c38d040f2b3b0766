"""Rotation Toolkit: Blender extension (registration only; see the submodules)."""

from . import (
    cli,
    operators,
    overlay_bake,
    overlay_cache,
    overlay_draw,
    overlay_panel,
    overlay_props,
    panels,
    properties,
    rotation_ops,
    screw_ops,
    screw_panel,
)

# Order matters: properties before the operators and panels that use them.
_modules = (
    properties,
    overlay_props,
    overlay_cache,
    overlay_draw,
    operators,
    screw_ops,
    rotation_ops,
    overlay_bake,
    panels,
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
