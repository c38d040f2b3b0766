"""Store Tangent Frames as Quaternions: Blender's tangent space per face corner as a `_QTANGENT`
quaternion attribute (glTF exports it as a custom attribute), its operator, panel and menu entry."""

from ...ui.registration import modules_registrar
from . import operators, panel

register, unregister = modules_registrar(operators, panel)
