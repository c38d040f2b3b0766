"""A mass-properties result stored on its object: float32 properties (Object.rotkit.mass, shown in
the panel and read by the other operators) and a full-precision copy of doubles
(Object["_rotkit_mass"], an ID property saved with the .blend; its leading '_' hides it in the
Custom Properties panel), which the exports read while it is still the stored result's."""

from mathutils import Matrix, Quaternion, Vector

from ...blender import scenes, transforms
from ...core import inertia

DOUBLES = "_rotkit_mass"
BODY = "_rotkit_body"  # a result of several objects as one body: their full names, one a line


def store(ob, r, mode, world_space, density, source, total_mass=None):
    """Write a result into ob.rotkit.mass (float32) and its full-precision copy ob["_rotkit_mass"]
    (doubles): computed at `density` (stored as is), from `source` (its fingerprint, see
    measure.source_fingerprint; '' for none). total_mass: scale mass and inertia to that mass
    (total-mass input; r computed at any density), the stored mass being exactly total_mass."""
    values = inertia.result_values(r, density, total_mass)
    p = ob.rotkit.mass
    p.valid = True
    p.world_space = world_space
    p.mode = mode
    p.source = source
    for key, value in values.items():
        setattr(p, key, value)
    p.box_clamped = r.box_clamped
    p.closed = r.diagnostics.closed
    p.inverted = r.diagnostics.inverted
    p.summary = inertia.summary(r.diagnostics)
    ob[DOUBLES] = inertia.make_record(values, source, world_space, mode)
    if BODY in ob:  # of an earlier one-body result (body.store_body sets it again for a new one)
        del ob[BODY]


def _float_values(p) -> dict:
    return {key: getattr(p, key) for key in inertia.SCALARS + inertia.VECTORS}


def full_precision(ob):
    """ob's full-precision record (a dict), if it is of the result ob.rotkit.mass holds, else None.

    None when it is missing or malformed, of another result (its source fingerprint, space or mode
    is not the stored one's), edited (its digest fails), or when the PropertyGroup was changed
    since (e.g. typed into the panel: its values are no longer the record's to float32 rounding).
    """
    group = ob.get(DOUBLES)
    if not hasattr(group, "to_dict"):
        return None
    p = ob.rotkit.mass
    record = group.to_dict()
    if not p.valid or not inertia.record_matches(record, _float_values(p), (p.source, p.world_space, p.mode)):
        return None
    return record


def stored_values(ob):
    """The numbers of ob's stored result: {name: float (mass, volume, area, density) or float64
    array}, names as in the PropertyGroup. From the full-precision record when it is this
    result's (full_precision), else the PropertyGroup's float32 values."""
    source = full_precision(ob)
    return inertia.as_arrays(source if source is not None else _float_values(ob.rotkit.mass))


def principal_frame(p):
    """The stored principal frame in the result's own space (translation = center of mass, no scale)."""
    return Matrix.Translation(Vector(p.center_of_mass)) @ Quaternion(p.principal_orientation).to_matrix().to_4x4()


def principal_frame_world(ob):
    """World matrix of the stored principal frame (translation = center of mass, no scale)."""
    p = ob.rotkit.mass
    return principal_frame(p) if p.world_space else ob.matrix_world @ principal_frame(p)


def object_frame_inertial(ob, values=None):
    """(pos (3,), quat [w, x, y, z], mass, principal moments) in ob's frame without scale, in
    doubles; of stored_values(ob) (or the given values)."""
    v = stored_values(ob) if values is None else values
    world = ob.rotkit.mass.world_space
    return inertia.object_frame_inertial(v, world, transforms.matrix_to_array(ob.matrix_world) if world else None)


def unscaled_note(ob) -> str:
    """inertia.unscaled_note of ob's stored result and its world scale."""
    _, _, scale = ob.matrix_world.decompose()
    return inertia.unscaled_note(ob.rotkit.mass.world_space, scale)


def export_entries(objects) -> list:
    """The exporters' entries (core.exporters) of objects with stored results."""
    entries = []
    for ob in objects:
        p = ob.rotkit.mass
        v = stored_values(ob)
        entry = {"name": ob.name_full, "mode": p.mode, "world_space": p.world_space, "values": v,
                 "box_clamped": p.box_clamped, "diagnostics": p.summary, "frame": object_frame_inertial(ob, v),
                 "object": ob.name_full, "unit_scale": scenes.unit_scale(ob)}
        if ob.get(BODY):
            entry["body_of"] = ob[BODY].split("\n")
        entries.append(entry)
    return entries

