"""Screw Blend: an object follows the dual-quaternion blend of several others, live or baked."""

from ...ui.registration import modules_registrar
from . import blend, operators, panel, props

register, unregister = modules_registrar(props, blend, operators, panel)
