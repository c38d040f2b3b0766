"""Convert Rotation Mode: a mode change that keeps the animation."""

from ...ui.registration import modules_registrar
from . import operators

register, unregister = modules_registrar(operators)
