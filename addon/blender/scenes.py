"""Which scenes an object is in: its frame range and the depsgraph that evaluates it.

A file can hold several scenes with their own frame ranges; an object in only one
of them is animated and evaluated there, not in the file's active scene.
"""

import bpy


def frame_range(ob) -> tuple[int, int]:
    """(first, last) frame over the scenes ob is in (the active scene's if it is in none)."""
    scenes = list(ob.users_scene) or [bpy.context.scene]
    return min(s.frame_start for s in scenes), max(s.frame_end for s in scenes)


def depsgraph_for(ob, active=None):
    """The evaluated depsgraph of a view layer that holds ob: the active one when it does
    (or when ob is in no scene), else that of the first scene ob is in."""
    context = bpy.context
    active = active or context.evaluated_depsgraph_get()
    if context.view_layer.objects.get(ob.name) == ob or not ob.users_scene:
        return active
    scene = ob.users_scene[0]
    layer = next((vl for vl in scene.view_layers if vl.objects.get(ob.name) == ob), scene.view_layers[0])
    with context.temp_override(scene=scene, view_layer=layer):
        return context.evaluated_depsgraph_get()


def render_hidden(ob) -> str:
    """Why ob is in no render ('' when some enabled view layer of a scene it is in renders it):
    hidden for render itself, or only in collections hidden for render or excluded from the
    view layers (as Rigify keeps its WGT-* widgets), or in no scene."""
    if ob.hide_render:
        return "hidden for render (Disable in Renders)"
    if not ob.users_scene:
        return "in no scene"
    owners = set(ob.users_collection)
    for scene in ob.users_scene:
        for layer in scene.view_layers:
            if layer.use and _renders_in(layer.layer_collection, owners):
                return ""
    names = ", ".join(sorted(c.name for c in ob.users_collection)) or "the scene collection"
    return f"only in collections not rendered (hidden for render or excluded: {names})"


def _renders_in(layer_collection, owners) -> bool:
    """One of the collections `owners` is layer_collection's or below it, through collections neither
    excluded nor hidden for render."""
    c = layer_collection.collection
    if layer_collection.exclude or getattr(c, "hide_render", False):
        return False
    if c in owners:
        return True
    return any(_renders_in(child, owners) for child in layer_collection.children)


def unit_scale(ob) -> float:
    """Metres per scene unit (Scene.unit_settings.scale_length) of the first scene ob is in (the
    active scene's if it is in none)."""
    scenes = list(ob.users_scene) or [bpy.context.scene]
    return float(scenes[0].unit_settings.scale_length)
