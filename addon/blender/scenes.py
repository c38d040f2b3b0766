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
