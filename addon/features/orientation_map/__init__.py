"""Orientation maps: Bake Orientation Map (texels holding QTangents), the "Orientation Map" shader
node group that decodes them, Add Orientation Map Material, the panel."""

from ...ui.registration import modules_registrar
from . import operators, panel

register, unregister = modules_registrar(operators, panel)
