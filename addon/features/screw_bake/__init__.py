"""Bake Screw Interpolation, and the Screw Motion panel (with the screw parameters of the active target)."""

from ...ui.registration import modules_registrar
from . import operators, panel

register, unregister = modules_registrar(operators, panel)
