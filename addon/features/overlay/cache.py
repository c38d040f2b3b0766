"""Overlay geometry per (object, layer): flat line arrays built by rotkit, kept
until Blender data changes.

Entries hold numpy arrays only (never Blender objects), so a deleted object can
never be touched while drawing. They are rebuilt when a depsgraph update touches
a shown object, when the frame changes (animated objects), on undo/redo and when
the settings change; a file load clears everything. overlay_draw turns entries
into GPU batches inside its draw callback.
"""

import bpy
from bpy.app.handlers import persistent

from ...core.overlay import LAYERS
from ...ui.handlers import handler_set
from . import builders
from .builders import BUILDERS, screw_owner


class Cache:
    def __init__(self):
        self.clear()

    def clear(self):
        self.entries = {}  # (object session_uid, layer) -> Entry
        self.scene_uid = None  # session_uid of the scene the entries belong to
        self.dirty = set()  # session_uids whose entries are rebuilt on the next refresh
        self.all_dirty = False
        self.rebuilds = 0  # entries built so far (tests and the panel read it)
        builders.CORNER_FRAMES.clear()

    @property
    def frames(self):
        return sum(e.frames for e in self.entries.values())

    @property
    def total(self):
        return sum(e.total for e in self.entries.values())

    @property
    def capped(self):
        return self.total > self.frames

    def notes(self, names):
        """'Object: message' lines of entries with a message (names: session_uid -> name)."""
        return [
            f"{names.get(uid, '?')}: {e.message}" for (uid, _), e in sorted(self.entries.items()) if e.message
        ]


CACHE = Cache()


def invalidate_all():
    CACHE.all_dirty = True


def shown_objects(scene, view_layer):
    s = scene.rotkit_overlay
    out = []
    for ob in scene.objects:
        if ob.get("rotkit_overlay_bake") or not ob.visible_get(view_layer=view_layer):
            continue  # baked overlay geometry is not overlaid again
        if s.selected_only and not ob.select_get(view_layer=view_layer):
            continue
        out.append(ob)
    return out


def refresh(scene, depsgraph):
    """Brings the cache up to date for `scene`: builds missing and dirty entries, drops the rest."""
    s = scene.rotkit_overlay
    if CACHE.scene_uid != scene.session_uid:  # another scene: nothing cached applies
        CACHE.entries.clear()
        CACHE.scene_uid = scene.session_uid
    if not s.enabled:
        CACHE.entries.clear()
        builders.CORNER_FRAMES.clear()
        CACHE.dirty.clear()
        CACHE.all_dirty = False
        return
    budget = s.max_count
    keep = {}
    active = depsgraph.view_layer.objects.active
    active_uid = active.session_uid if active is not None else None
    for ob in shown_objects(scene, depsgraph.view_layer):
        uid = ob.session_uid
        stale = CACHE.all_dirty or uid in CACHE.dirty
        ob_eval = None
        for layer in LAYERS:
            if not getattr(s, layer):
                continue
            key = (uid, layer)
            if layer == "screw_axes" and uid != active_uid:
                # Drawn for the active object only. Making another object active touches neither
                # object in the depsgraph, so a former active object's entry is dropped here.
                continue
            entry = None if stale else CACHE.entries.get(key)
            if entry is not None and layer == "screw_axes" and entry.owner != screw_owner(ob):
                entry = None  # another active pose bone, or in or out of Pose Mode
            if entry is None:
                if ob_eval is None:
                    ob_eval = ob.evaluated_get(depsgraph)
                entry = BUILDERS[layer](ob, ob_eval, s, budget)
                CACHE.rebuilds += 1
            if entry is not None:
                keep[key] = entry
                budget -= entry.frames
    CACHE.entries = keep
    builders.keep_corner_frames({uid for uid, layer in keep if layer == "tangent_frames"})
    CACHE.dirty.clear()
    CACHE.all_dirty = False


def tag_redraw(context=None):
    wm = (context or bpy.context).window_manager
    for window in wm.windows if wm else ():
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


def _is_animated(ob):
    while ob is not None:
        if ob.animation_data or ob.constraints or ob.type == "ARMATURE":
            return True
        if any(m.type in {"ARMATURE", "HOOK", "LATTICE", "CURVE"} for m in getattr(ob, "modifiers", ())):
            return True
        keys = getattr(ob.data, "shape_keys", None)
        if keys is not None and keys.animation_data:
            return True
        ob = ob.parent
    return False


# --- handlers (persistent: they must survive file loads) --------------------


@persistent
def on_depsgraph_update(scene, depsgraph):
    if not scene.rotkit_overlay.enabled:
        return
    data_users = None
    for update in depsgraph.updates:
        original = update.id.original
        if isinstance(original, bpy.types.Object):
            CACHE.dirty.add(original.session_uid)
        elif isinstance(original, (bpy.types.Mesh, bpy.types.Armature)):
            if data_users is None:
                data_users = {}
                for ob in scene.objects:
                    if ob.data is not None:
                        data_users.setdefault(ob.data.session_uid, []).append(ob.session_uid)
            CACHE.dirty.update(data_users.get(original.session_uid, ()))
    refresh(scene, depsgraph)


@persistent
def on_frame_change(scene, depsgraph):
    if not scene.rotkit_overlay.enabled:
        return
    CACHE.dirty.update(ob.session_uid for ob in scene.objects if _is_animated(ob))
    refresh(scene, depsgraph)


@persistent
def on_load(*args):
    CACHE.clear()
    context = bpy.context
    if context.scene is not None and context.scene.rotkit_overlay.enabled:
        refresh(context.scene, context.evaluated_depsgraph_get())


@persistent
def on_undo(*args):
    # Undo restores data: objects may be new Python wrappers; rebuild all.
    invalidate_all()
    on_load()


_HANDLERS = (
    (bpy.app.handlers.depsgraph_update_post, on_depsgraph_update),
    (bpy.app.handlers.frame_change_post, on_frame_change),
    (bpy.app.handlers.load_post, on_load),
    (bpy.app.handlers.undo_post, on_undo),
    (bpy.app.handlers.redo_post, on_undo),
)


_register_handlers, _unregister_handlers = handler_set(_HANDLERS)


def register():
    _register_handlers()


def unregister():
    _unregister_handlers()
    CACHE.clear()
