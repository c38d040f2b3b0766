"""Rotation Toolkit: Blender extension (registration only; see the submodules)."""

from . import cli, operators, panels, properties, rotation_ops, screw_ops

# Order matters: properties before the operators and panels that use them.
_modules = (properties, operators, screw_ops, rotation_ops, panels, cli)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
