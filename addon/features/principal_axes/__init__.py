"""Principal axes of a mesh's vertices: Compute Principal Axes, Add Oriented Box, the panel."""

from ...ui.registration import modules_registrar
from . import operators, panel, props

register, unregister = modules_registrar(props, operators, panel)
