"""The overlay's SpaceView3D draw handler (POST_VIEW).

GPU objects (shader, batches) are created lazily inside the callback, never at
import or register time: background Blender has no GPU. Batches are cached per
cache entry and rebuilt only when overlay_cache replaced that entry; the
callback otherwise only binds and draws.
"""

import bpy
import gpu

from . import cache as overlay_cache

_handle = None
_shader = None
_batches = {}  # (session_uid, layer) -> (Entry the batch was built from, GPUBatch)


def _make_batch(shader, entry):
    from gpu_extras.batch import batch_for_shader

    return batch_for_shader(shader, "LINES", {"pos": entry.positions, "color": entry.colors})


def _batch_for(key, entry):
    cached = _batches.get(key)
    if cached is not None and cached[0] is entry:
        return cached[1]
    batch = _make_batch(_shader, entry)
    _batches[key] = (entry, batch)
    return batch


def draw():
    """The POST_VIEW callback."""
    draw_in(bpy.context)


def draw_in(context):
    """Draws the cached overlay in context's region (context: scene and region)."""
    global _shader
    scene = context.scene
    if scene is None or not scene.rotkit_overlay.enabled:
        return
    cache = overlay_cache.CACHE
    entries = cache.entries if cache.scene_uid == scene.session_uid else {}  # built for another scene
    for key in [k for k in _batches if k not in entries]:
        del _batches[key]  # objects deleted or no longer shown: no stale drawing
    if not entries:
        return
    if _shader is None:
        _shader = gpu.shader.from_builtin("POLYLINE_SMOOTH_COLOR")
    region = context.region
    gpu.state.blend_set("ALPHA")
    gpu.state.depth_test_set("LESS_EQUAL")
    _shader.bind()
    _shader.uniform_float("viewportSize", (region.width, region.height))
    _shader.uniform_float("lineWidth", scene.rotkit_overlay.line_width)
    for key, entry in entries.items():
        if len(entry.positions):
            _batch_for(key, entry).draw(_shader)
    gpu.state.depth_test_set("NONE")
    gpu.state.blend_set("NONE")


def register():
    global _handle
    if _handle is None:
        _handle = bpy.types.SpaceView3D.draw_handler_add(draw, (), "WINDOW", "POST_VIEW")


def unregister():
    global _handle, _shader
    if _handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_handle, "WINDOW")
        _handle = None
    _batches.clear()
    _shader = None
