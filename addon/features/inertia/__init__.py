"""Inertia: mass properties, the inertia box, Align to Principal Axes, rigid-body mass, exports."""

from ...ui.registration import modules_registrar
from . import align, export, operators, panel, props

register, unregister = modules_registrar(props, operators, align, export, panel)
