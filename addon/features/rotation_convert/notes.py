"""What a rotation-mode conversion tells besides its fidelity: rotation locks and readers of the
rotation order that the new mode changes, and targets whose rotation a driver sets."""

import bpy

from ...core.rotation_modes import channel_path, rotation_channel_paths
from ...core.targets import Target


def lock_notes(targets, mode) -> list[str]:
    """Targets whose rotation locks (the lock buttons of the transform tools, which do not change
    the animation) will hold other channels once in `mode`: one note each, to be shown as a warning."""
    def used(owner, m):
        locks = [a for a, on in zip("XYZ", owner.lock_rotation, strict=True) if on]
        if m in ("QUATERNION", "AXIS_ANGLE") and owner.lock_rotations_4d and owner.lock_rotation_w:
            locks.insert(0, "W")
        return locks

    notes = []
    for t in targets:
        old, new = used(t.owner, t.owner.rotation_mode), used(t.owner, mode)
        if t.owner.rotation_mode == mode or not (old or new):
            continue
        notes.append(f"{t.label}: its rotation lock buttons ({', '.join(new or old)}) lock the {_mode_name(mode)} "
                     f"channels from now on, which are not the axes they locked in {_mode_name(t.owner.rotation_mode)}"
                     " (the animation is kept as it was); check them in the Transform panel")
    return notes


def _mode_name(mode: str) -> str:
    return {"QUATERNION": "Quaternion", "AXIS_ANGLE": "Axis Angle"}.get(mode, f"{mode} Euler")


_ORDER_PROPS = {"LIMIT_ROTATION": ("euler_order",), "COPY_ROTATION": ("euler_order",),
                "TRANSFORM": ("from_rotation_mode", "to_euler_order")}


def order_notes(targets, mode) -> list[str]:
    """Targets whose rotation something reads in the target's own rotation order (an Euler order
    'Default'/'Auto' of its constraints, a driver's Transform Channel in Auto Euler, a driver reading
    the rotation channels themselves): a conversion keeps the motion but changes what those read.
    One note each, to be shown as a warning."""
    notes = []
    # Every driver variable target in the file, once: (where, variable type, target).
    reads = [(f"driver {idb.name}:{drv.data_path}", var.type, tg)
             for idb in (*bpy.data.objects, *bpy.data.shape_keys, *bpy.data.materials, *bpy.data.meshes)
             if getattr(idb, "animation_data", None) is not None for drv in idb.animation_data.drivers
             for var in drv.driver.variables for tg in var.targets if tg.id is not None]
    for t in targets:
        if t.owner.rotation_mode == mode:
            continue
        readers = [f"constraint '{c.name}'" for c in getattr(t.owner, "constraints", ())
                   if not c.mute and any(getattr(c, a, None) == "AUTO" for a in _ORDER_PROPS.get(c.type, ()))]
        prefix = channel_path(t.path, "rotation_")
        bone = t.owner.name if t.path else ""
        for where, kind, tg in reads:
            if tg.id != t.ob:
                continue
            if kind == "TRANSFORMS" and tg.transform_type.startswith("ROT") and tg.rotation_mode == "AUTO" and \
                    (tg.bone_target or "") == bone:
                readers.append(where)
            elif kind == "SINGLE_PROP" and tg.data_path.startswith(prefix):
                readers.append(where)
        if readers:
            notes.append(f"{t.label}: {', '.join(sorted(set(readers)))} read(s) its rotation in its own rotation "
                         f"order or channels, which become {mode}'s: the motion is kept, what they read is not; "
                         "check them")
    return notes


def driven_rotation(target: Target) -> str:
    """'rotation_euler[1], ...' of the target's rotation channels that a driver sets, or ''."""
    ad = target.ob.animation_data
    if ad is None:
        return ""
    paths = rotation_channel_paths(target.path)
    return ", ".join(f"{d.data_path.rsplit('.', 1)[-1]}[{d.array_index}]" for d in ad.drivers if d.data_path in paths)


def split_driven(targets, skipped=None):
    """(targets to convert, {label: why}): targets whose rotation a driver sets (Rigify's helper bones) are
    taken out (a conversion would change what the driver writes into), and listed; skipped: a dict to
    add them to."""
    skipped = {} if skipped is None else skipped
    keep = []
    for t in targets:
        why = driven_rotation(t)
        if why:
            skipped[t.label] = f"its rotation is driven ({why})"
        else:
            keep.append(t)
    return keep, skipped
