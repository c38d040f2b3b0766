"""The viewport overlay: cached geometry per object and layer, its draw callback, panel and bake."""

from ...ui.registration import modules_registrar
from . import bake, cache, draw, panel, props

register, unregister = modules_registrar(props, cache, draw, bake, panel)
