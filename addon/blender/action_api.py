"""Blender's action API differences, isolated here and nowhere else.

- Blender 4.2 / 4.3: an Action holds its F-curves directly (Action.fcurves).
- Blender 4.4+: slotted (layered) actions. An ID animates through
  AnimData.action + AnimData.action_slot; the F-curves live in the channelbag
  of that slot in the action's first layer/strip. Action.fcurves still exists
  as a legacy proxy in 4.4 / 4.5 and is gone in 5.0.

Everything else in the add-on asks this module for F-curves.
"""

import bpy

# True on 4.4+ (slotted actions). Tests flip it to run the legacy path on 4.5.
LAYERED = hasattr(bpy.types, "ActionSlot")


def action_of(id_data):
    ad = getattr(id_data, "animation_data", None)
    return ad.action if ad is not None else None


def sharing_objects(id_data) -> list:
    """Other objects animated by the same F-curves as id_data: the same action (on 4.4+,
    through the same slot). Rewriting id_data's curves would change their motion too."""
    ad = getattr(id_data, "animation_data", None)
    action = ad.action if ad is not None else None
    if action is None or action.users < 2:
        return []
    slot = getattr(ad, "action_slot", None) if LAYERED else None
    out = []
    for ob in bpy.data.objects:
        other = ob.animation_data
        if ob == id_data or other is None or other.action != action:
            continue
        if LAYERED and slot is not None and other.action_slot is not None and \
                other.action_slot.identifier != slot.identifier:
            continue  # another slot of the same action: other curves
        out.append(ob)
    return out


def shared_action_errors(targets, label=lambda ob: ob.name) -> list:
    """One message per target object whose F-curves also animate an object outside `targets`
    (objects whose .ob is in the list count as inside)."""
    inside = {t.ob.name for t in targets}
    errors, seen = [], set()
    for t in targets:
        ob = t.ob
        if ob.name in seen:
            continue
        seen.add(ob.name)
        outside = sorted(o.name for o in sharing_objects(ob) if o.name not in inside)
        if outside:
            errors.append(f"{label(ob)}: its action '{ob.animation_data.action.name}' also animates "
                          f"{', '.join(outside)}, which would change too; include them, or give "
                          f"{ob.name} its own action first (Object > Relations > Make Single User > "
                          "Object Animation)")
    return errors


def curves_key(target) -> tuple | None:
    """What identifies the F-curves that animate a target (a Target: .ob, .path): its action, the
    slot (4.4+) and the owner's path. Targets with the same key are moved by the same curves."""
    ad = target.ob.animation_data
    if ad is None or ad.action is None:
        return None
    slot = getattr(ad, "action_slot", None)
    return ad.action.name, slot.identifier if slot is not None else "", target.path


def _same_slot(slot, strip) -> bool:
    """(4.4+) Whether an NLA strip plays the action through `slot`: another slot is other curves."""
    other = getattr(strip, "action_slot", None)
    return slot is None or other is None or other.identifier == slot.identifier


def played_by_nla_errors(targets) -> list:
    """One message per target action that an NLA strip of any object also plays: rewriting the
    action's curves (a conversion, a bake) would change that strip's motion too."""
    errors, seen = [], set()
    for t in targets:
        action = action_of(t.ob)
        if action is None or action.name in seen:
            continue
        seen.add(action.name)
        slot = getattr(t.ob.animation_data, "action_slot", None)
        users = [f"{ob.name} ({track.name}/{strip.name})" for ob in bpy.data.objects
                 if ob.animation_data is not None for track in ob.animation_data.nla_tracks
                 for strip in track.strips
                 if strip.action == action and _same_slot(slot, strip) and not (track.mute or strip.mute)]
        if users:
            errors.append(f"{t.label}: its action '{action.name}' is also played by the NLA strip(s) of "
                          f"{', '.join(users)}, which would change too; give it its own action first")
    return errors


def _channelbag(id_data, create=False):
    ad = id_data.animation_data
    action, slot = ad.action, ad.action_slot
    if slot is None:
        if not create:
            return None
        slot = action.slots.new(id_type=id_data.id_type, name=id_data.name)
        ad.action_slot = slot
    if not action.layers:
        if not create:
            return None
        action.layers.new("Layer")
    layer = action.layers[0]
    if not layer.strips:
        if not create:
            return None
        layer.strips.new(type="KEYFRAME")
    return layer.strips[0].channelbag(slot, ensure=create)


def fcurves(id_data):
    """The F-curve collection animating id_data, or None when it has no action."""
    action = action_of(id_data)
    if action is None:
        return None
    if LAYERED:
        bag = _channelbag(id_data)
        return bag.fcurves if bag is not None else None
    return action.fcurves


def ensure_action(id_data, name=None):
    """The action of id_data, created (with a slot on 4.4+) when missing."""
    ad = id_data.animation_data or id_data.animation_data_create()
    if ad.action is None:
        ad.action = bpy.data.actions.new(name or f"{id_data.name}Action")
    if LAYERED:
        _channelbag(id_data, create=True)
    return ad.action


def find_fcurve(id_data, data_path, index):
    curves = fcurves(id_data)
    return curves.find(data_path, index=index) if curves is not None else None


def ensure_fcurve(id_data, data_path, index, group=""):
    """The F-curve for (data_path, index), created when missing."""
    ensure_action(id_data)
    curves = fcurves(id_data)
    found = curves.find(data_path, index=index)
    if found is not None:
        return found
    if LAYERED:
        fc = curves.new(data_path, index=index)
        if group:
            bag = _channelbag(id_data)
            fc.group = bag.groups.get(group) or bag.groups.new(group)
        return fc
    return curves.new(data_path, index=index, action_group=group)


def remove_fcurve(id_data, fcurve):
    fcurves(id_data).remove(fcurve)


def curves_on(id_data, paths, size: int = 4) -> list:
    """The F-curves of id_data's action on `paths` (indices 0..size-1), found by path: a bone's few
    curves without walking an armature's whole action."""
    curves = fcurves(id_data)
    if curves is None:
        return []
    found = (curves.find(p, index=i) for p in sorted(paths) for i in range(size))
    return [fc for fc in found if fc is not None]


def locked_fcurves(id_data, paths) -> list[str]:
    """'path[index]' of the F-curves of id_data's action on `paths` that are locked (Graph Editor's lock)."""
    return [f"{fc.data_path}[{fc.array_index}]" for fc in curves_on(id_data, paths) if fc.lock]


def _strip_fcurves(strip):
    """The F-curves an NLA strip plays: its action's (on 4.4+, those of the strip's slot)."""
    action = strip.action
    if action is None:
        return []
    if not LAYERED:
        return list(action.fcurves)
    slot = getattr(strip, "action_slot", None)
    out = []
    for layer in action.layers:
        for s in layer.strips:
            bags = [s.channelbag(slot)] if slot is not None else list(getattr(s, "channelbags", []))
            for bag in bags:
                if bag is not None:
                    out.extend(bag.fcurves)
    return out


def nla_strips_on(id_data, paths) -> list[str]:
    """'track/strip' names of id_data's unmuted NLA strips whose action animates any of `paths`."""
    ad = getattr(id_data, "animation_data", None)
    if ad is None:
        return []
    found = []
    for track in ad.nla_tracks:
        if track.mute:
            continue
        for strip in track.strips:
            if not strip.mute and any(fc.data_path in paths for fc in _strip_fcurves(strip)):
                found.append(f"{track.name}/{strip.name}")
    return found


def playback_state(ob):
    """What plays on ob (its active action and slot, its NLA tracks' mute states), to put back later."""
    ad = ob.animation_data
    if ad is None:
        return ob, None, None, []
    return ob, ad.action, getattr(ad, "action_slot", None), [(track, track.mute) for track in ad.nla_tracks]


def restore_playback(state) -> None:
    ob, action, slot, tracks = state
    ad = ob.animation_data
    if ad is None:
        return
    ad.action = action
    if LAYERED and slot is not None and ad.action_slot != slot:
        ad.action_slot = slot
    for track, mute in tracks:
        track.mute = mute


def actions_played(objects) -> list:
    """[(action, [(object, slot or None)])]: every action the objects play, the active one or in an NLA
    strip (muted or not), in order of first use, with the slot each object plays it through (4.4+)."""
    out = {}
    for ob in objects:
        ad = ob.animation_data
        if ad is None:
            continue
        found = [(ad.action, getattr(ad, "action_slot", None))] if ad.action is not None else []
        found += [(strip.action, getattr(strip, "action_slot", None)) for track in ad.nla_tracks
                  for strip in track.strips if strip.action is not None]
        for action, slot in found:
            users = out.setdefault(action.name, (action, []))[1]
            if all(o != ob for o, _ in users):
                users.append((ob, slot))
    return list(out.values())


def mute_nla(objects) -> None:
    """Mute every NLA track of the objects (restore_playback undoes it)."""
    for ob in objects:
        if ob.animation_data is not None:
            for track in ob.animation_data.nla_tracks:
                track.mute = True


def assign(users, action) -> None:
    """Make `action` the active action of each (object, slot) of users, through that slot on 4.4+."""
    for ob, slot in users:
        ad = ob.animation_data
        ad.action = action
        if LAYERED and slot is not None and ad.action_slot != slot:
            ad.action_slot = slot
