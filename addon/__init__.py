"""Rotation Toolkit: Blender extension (registration only; see the submodules)."""

from . import (
    operators,
    overlay_bake,
    overlay_cache,
    overlay_draw,
    overlay_panel,
    overlay_props,
    panels,
    properties,
)

# Order matters: properties before the operators and panels that use them.
_modules = (
    properties,
    overlay_props,
    overlay_cache,
    overlay_draw,
    operators,
    overlay_bake,
    panels,
    overlay_panel,
)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
