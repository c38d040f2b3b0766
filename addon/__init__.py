"""Rotation Toolkit: Blender extension (registration only; see the submodules)."""

from . import cli, operators, panels, properties

# Order matters: properties before the operators and panels that use them.
_modules = (properties, operators, panels, cli)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
