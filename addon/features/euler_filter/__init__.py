"""Fix Euler Discontinuities, and the best rotation order per target."""

from ...ui.registration import modules_registrar
from . import operators, panel

register, unregister = modules_registrar(operators, panel)
