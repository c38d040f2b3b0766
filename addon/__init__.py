"""Rotation Toolkit: Blender extension (registration only; see the submodules)."""

from . import operators, panels, properties
from . import inertia_ops, inertia_panel, inertia_props

# Order matters: properties before the operators and panels that use them.
_modules = (inertia_props, properties, operators, panels, inertia_ops, inertia_panel)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
