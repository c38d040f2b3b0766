"""Bake Free Spin and Spin Report, and the Free Spin panel. The modules are imported at register()
so that plot.py (matplotlib, no Blender) imports without Blender."""


def _modules():
    from . import operators, panel

    return operators, panel


def register():
    for module in _modules():
        module.register()


def unregister():
    for module in reversed(_modules()):
        module.unregister()
