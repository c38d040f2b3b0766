"""Undo of every operator of the add-on, in the desktop Blender of the window test (issue 19, item 6):
driver.py runs run(DIR) on the test's order "undo" and writes DIR/undo.json.

Only a real window has an undo stack (a background Blender has none). On a scene of its own (added
to the window test's file), each operator runs as a user's click would (with an undo push); then
Edit > Undo (`ed.undo`) must give back exactly the scene of before, and Edit > Redo (`ed.redo`)
exactly the scene of after: object transforms and rotation modes, F-curve keys and handles,
custom and add-on properties, rigid bodies, mesh vertices, and how many objects, meshes, actions...
there are. The state is read from Blender's own data here (snapshot()), not from the add-on. The
chain goes on from the redone state, so each operator finds what the one before made (a mass to
set, a screw blend to bake).
"""

import importlib.util
import math
import os
import time

import bpy

COLLECTIONS = ("objects", "meshes", "actions", "armatures", "curves", "collections", "materials", "cameras",
               "lights", "node_groups", "images", "texts")


def _context():
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": win, "screen": win.screen, "area": area, "region": region}


def _value(v):
    """An RNA or ID-property value as plain, exactly comparable data."""
    if hasattr(v, "to_dict"):
        return _value(v.to_dict())
    if hasattr(v, "to_list"):
        return _value(v.to_list())
    if isinstance(v, dict):
        return {k: _value(x) for k, x in sorted(v.items())}
    if isinstance(v, bpy.types.ID):
        return ("ID", type(v).__name__, v.name)
    if isinstance(v, (str, bytes, bool, int, float)) or v is None:
        return v
    try:
        return [_value(x) for x in v]
    except TypeError:
        return repr(v)


def _rna(ptr, depth=0):
    """Every property of an RNA struct (a property group), nested groups and collections included."""
    if ptr is None or depth > 4:
        return None
    out = {}
    for prop in ptr.bl_rna.properties:
        name = prop.identifier
        if name == "rna_type" or (name == "name" and depth):
            continue
        if not hasattr(ptr, name):  # declared but not readable here (e.g. a class's annotation only)
            out[name] = "<unreadable>"
            continue
        if prop.type == "POINTER":
            v = getattr(ptr, name)
            out[name] = ("ID", v.name) if isinstance(v, bpy.types.ID) else _rna(v, depth + 1) if v is not None else None
        elif prop.type == "COLLECTION":
            out[name] = [_rna(x, depth + 1) for x in getattr(ptr, name)]
        else:
            out[name] = _value(getattr(ptr, name))
    return out


def _custom(idblock):
    """User custom properties (and, before Blender 5, those of registered properties too)."""
    return {k: _value(idblock[k]) for k in sorted(idblock.keys())}


def _transform(t):
    d = {k: _value(getattr(t, k)) for k in ("location", "rotation_mode", "rotation_euler", "rotation_quaternion",
                                            "rotation_axis_angle", "scale")}
    d["euler_order"] = t.rotation_euler.order
    return d


def _fcurves(action):
    fcs = getattr(action, "fcurves", None)
    if fcs is None:  # Blender 5: layered actions
        fcs = [fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags
               for fc in bag.fcurves]
    out = []
    for fc in fcs:
        keys = [(tuple(k.co), tuple(k.handle_left), tuple(k.handle_right), k.interpolation, k.handle_left_type,
                 k.handle_right_type, k.easing) for k in fc.keyframe_points]
        out.append({"path": fc.data_path, "index": fc.array_index, "group": fc.group.name if fc.group else None,
                    "keys": keys, "extrapolation": fc.extrapolation, "modifiers": len(fc.modifiers),
                    "mute": fc.mute, "lock": fc.lock})
    return sorted(out, key=lambda f: (f["path"], f["index"]))


def _attributes(mesh):
    """The mesh's own (not internal '.') attributes: name, domain, type and values."""
    out = {}
    for a in mesh.attributes:
        if a.name.startswith("."):
            continue
        values = []
        for item in a.data:
            v = getattr(item, "value", None)
            if v is None:
                v = getattr(item, "color", None)
            values.append(_value(v))
        out[a.name] = (a.domain, a.data_type, values)
    return out


def snapshot():
    scene = bpy.context.window_manager.windows[0].scene
    # Animated properties hold what the last evaluation wrote (or a script's last set value) until
    # the next one: evaluate the current frame first, so they are the scene's, compared alike.
    scene.frame_set(scene.frame_current)
    state = {"counts": {c: len(getattr(bpy.data, c)) for c in COLLECTIONS}}
    state["scene"] = {"frame": scene.frame_current, "custom": _custom(scene), "objects": sorted(scene.objects.keys()),
                      "rotkit": {p.identifier: _rna(getattr(scene, p.identifier)) for p in scene.bl_rna.properties
                                 if p.identifier.startswith("rotkit")}}
    obs = {}
    for ob in bpy.data.objects:
        d = _transform(ob)
        d.update(type=ob.type, parent=ob.parent.name if ob.parent else None, parent_type=ob.parent_type,
                 matrix_world=_value(ob.matrix_world), matrix_basis=_value(ob.matrix_basis),
                 matrix_parent_inverse=_value(ob.matrix_parent_inverse), data=ob.data.name if ob.data else None,
                 custom=_custom(ob), rotkit=_rna(ob.rotkit) if hasattr(ob, "rotkit") else None,
                 selected=ob.select_get() if ob.name in scene.objects else None,
                 modifiers=[(m.name, m.type) for m in ob.modifiers],
                 constraints=[(c.name, c.type) for c in ob.constraints],
                 empty=(ob.empty_display_type, ob.empty_display_size) if ob.type == "EMPTY" else None,
                 rigid_body=None if ob.rigid_body is None else {k: _value(getattr(ob.rigid_body, k)) for k in (
                     "type", "mass", "collision_shape", "enabled")})
        ad = ob.animation_data
        d["animation"] = None if ad is None else {
            "action": ad.action.name if ad.action else None,
            "nla": [(t.name, [(s.name, s.action.name if s.action else None) for s in t.strips]) for t in ad.nla_tracks],
            "drivers": len(ad.drivers)}
        if ob.pose is not None:
            d["pose"] = {pb.name: dict(_transform(pb), custom=_custom(pb), matrix_basis=_value(pb.matrix_basis),
                                       constraints=[(c.name, c.type) for c in pb.constraints])
                         for pb in ob.pose.bones}
        obs[ob.name] = d
    state["objects"] = obs
    state["actions"] = {a.name: {"fcurves": _fcurves(a), "users": a.users, "fake_user": a.use_fake_user,
                                 "custom": _custom(a)} for a in bpy.data.actions}
    state["meshes"] = {m.name: {"co": [tuple(v.co) for v in m.vertices], "polygons": len(m.polygons),
                                "edges": len(m.edges), "users": m.users, "custom": _custom(m),
                                "attributes": _attributes(m),
                                "materials": [x.name if x else None for x in m.materials]} for m in bpy.data.meshes}
    state["images"] = {i.name: (tuple(i.size), i.users, _custom(i)) for i in bpy.data.images}
    state["curves"] = {c.name: {"splines": [[tuple(p.co) for p in s.points] + [tuple(p.co) for p in s.bezier_points]
                                            for s in c.splines], "bevel": c.bevel_depth} for c in bpy.data.curves}
    state["armatures"] = {a.name: {b.name: (tuple(b.head_local), tuple(b.tail_local), b.use_connect,
                                            b.parent.name if b.parent else None) for b in a.bones}
                          for a in bpy.data.armatures}
    return state


def differences(a, b, path="", out=None, limit=12):
    """Where two snapshots differ (paths and values), at most `limit` of them."""
    out = [] if out is None else out
    if len(out) >= limit:
        return out
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b), key=str):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: {'missing before' if k not in a else 'missing after'}")
            else:
                differences(a[k], b[k], f"{path}/{k}", out, limit)
    elif isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            differences(x, y, f"{path}[{i}]", out, limit)
    elif a != b:
        out.append(f"{path}: {a!r} != {b!r}"[:300])
    return out


# The scene the chain works on: a box mesh (mass properties, principal axes, align), an animated
# empty (object-level convert / bake), an armature with keyed pose bones (pose-level convert /
# bake), two targets and a follower (screw blend).


def _key(target, frames):
    for frame, loc, rot in frames:
        target.location = loc
        target.rotation_euler = rot
        target.keyframe_insert("location", frame=frame)
        target.keyframe_insert("rotation_euler", frame=frame)


def build_scene():
    scene = bpy.context.window_manager.windows[0].scene
    coll = scene.collection
    scene.rotkit_overlay.enabled = True  # Bake Overlay needs it (the window test turned it off before)
    mesh = bpy.data.meshes.new("UndoBox")
    corners = [(x, y, z) for x in (-1.5, 1.5) for y in (-0.5, 0.5) for z in (-0.25, 0.25)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    mesh.from_pydata(corners, [], faces)
    box = bpy.data.objects.new("UndoBox", mesh)
    box.location = (6.0, 0.0, 1.0)
    box.rotation_euler = (0.3, -0.2, 0.5)
    box["note"] = "user property"
    coll.objects.link(box)

    mover = bpy.data.objects.new("UndoMover", None)
    coll.objects.link(mover)
    _key(mover, [(1, (6, 3, 0), (0, 0, 0)), (11, (7, 3.5, 0.5), (0.4, 0.2, 1.2)), (21, (8, 3, 1), (0.8, -0.3, 2.0))])
    mover2 = bpy.data.objects.new("UndoScrew", None)
    coll.objects.link(mover2)
    mover2.rotation_mode = "ZXY"
    _key(mover2, [(1, (5, -3, 0), (0, 0, 0)), (21, (5.5, -2.5, 1.0), (0.2, 0.1, math.radians(90)))])

    arm = bpy.data.armatures.new("UndoRig")
    rig = bpy.data.objects.new("UndoRig", arm)
    rig.location = (8.0, -2.0, 0.0)
    coll.objects.link(rig)
    targets = [bpy.data.objects.new(f"UndoTarget{i}", None) for i in (1, 2)]
    follower = bpy.data.objects.new("UndoFollower", None)
    for i, t in enumerate(targets):
        coll.objects.link(t)
        t.location = (4.0 + i, -4.0, 0.0)
        t.rotation_euler = (0.0, 0.0, 0.6 * (i + 1))
        t.keyframe_insert("rotation_euler", frame=1)
        t.rotation_euler = (0.3 * i, 0.0, 1.2 * (i + 1))
        t.keyframe_insert("rotation_euler", frame=21)
    coll.objects.link(follower)

    # Tangent frames and orientation maps: a box with a UV square on each face.
    uv_mesh = bpy.data.meshes.new("UndoUV")
    uv_mesh.from_pydata(corners, [], faces)
    uv = uv_mesh.uv_layers.new(name="UVMap")
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    for poly in uv_mesh.polygons:
        for i, li in enumerate(poly.loop_indices):
            uv.data[li].uv = square[i]
    uv_ob = bpy.data.objects.new("UndoUV", uv_mesh)
    uv_ob.location = (0.0, 6.0, 0.0)
    coll.objects.link(uv_ob)
    image = bpy.data.images.new("UndoMap", 8, 8, alpha=True, float_buffer=True)
    image["rotkit_space"] = "OBJECT"
    # Free spin: its own closed box (the first box gets a rigid body at the end of the chain).
    spin_mesh = bpy.data.meshes.new("UndoSpin")
    spin_mesh.from_pydata([(x, 2 * y, 0.5 * z) for x, y, z in corners], [], faces)
    spin_ob = bpy.data.objects.new("UndoSpin", spin_mesh)
    spin_ob.location = (0.0, -6.0, 1.0)
    coll.objects.link(spin_ob)
    # Euler discontinuities: Z jumps from 170 to -170 degrees between two keys.
    flip = bpy.data.objects.new("UndoFlip", None)
    coll.objects.link(flip)
    for frame, z in ((1, 150.0), (2, 170.0), (3, -170.0), (4, -150.0)):
        flip.rotation_euler = (0.1, 0.2, math.radians(z))
        flip.keyframe_insert("rotation_euler", frame=frame)
    return box, rig


def _bones(rig, ctx):
    """Two keyed pose bones (made in Edit Mode, keyed in Pose Mode)."""
    view_layer = bpy.context.window_manager.windows[0].view_layer
    for ob in view_layer.objects:
        ob.select_set(ob == rig)
    view_layer.objects.active = rig
    with bpy.context.temp_override(**ctx):
        bpy.ops.object.mode_set(mode="EDIT")
        for i, name in enumerate(("Root", "Arm")):
            b = rig.data.edit_bones.new(name)
            b.head, b.tail = (0.0, 0.0, float(i)), (0.0, 0.0, float(i) + 1.0)
            if i:
                b.parent = rig.data.edit_bones["Root"]
        bpy.ops.object.mode_set(mode="POSE")
        for pb, mode in zip(rig.pose.bones, ("XYZ", "QUATERNION"), strict=False):
            pb.rotation_mode = mode
            for frame, a in ((1, 0.0), (11, 0.7), (21, 1.4)):
                pb.location = (0.1 * a, 0.0, 0.05 * a)
                pb.rotation_euler = (a, 0.2 * a, -0.5 * a)
                pb.rotation_quaternion = (math.cos(a / 2), 0.0, math.sin(a / 2), 0.0)
                pb.keyframe_insert("location", frame=frame)
                pb.keyframe_insert("rotation_quaternion" if mode == "QUATERNION" else "rotation_euler", frame=frame)
        bpy.ops.object.mode_set(mode="OBJECT")


def _select(names, active):
    view_layer = bpy.context.window_manager.windows[0].view_layer
    for ob in view_layer.objects:
        ob.select_set(ob.name in names)
    view_layer.objects.active = bpy.data.objects[active]


def steps(tmp):
    """(label, how to get there: selection names, active, mode or None, pose bones to select,
    operator id, its properties, whether it pushes an undo step)."""
    box, rig, mover, screw = "UndoBox", "UndoRig", "UndoMover", "UndoScrew"
    return [
        ("principal axes", [box], box, "OBJECT", None, "object.rotkit_principal_axes", {"add_empty": True}, True),
        ("oriented box", [box], box, "OBJECT", None, "object.rotkit_add_oriented_box", {"space": "LOCAL"}, True),
        ("mass properties", [box], box, "OBJECT", None, "object.rotkit_mass_properties", {}, True),
        ("inertia box", [box], box, "OBJECT", None, "object.rotkit_add_inertia_box", {}, True),
        ("export inertia", [box], box, "OBJECT", None, "export_scene.rotkit_inertia",
         {"filepath": os.path.join(tmp, "undo-inertia.json"), "format": "JSON"}, False),
        ("align principal", [box], box, "OBJECT", None, "object.rotkit_align_principal", {}, True),
        ("convert objects", [mover], mover, "OBJECT", None, "anim.rotkit_convert_rotation", {"mode": "QUATERNION"},
         True),
        ("bake screw objects", [screw], screw, "OBJECT", None, "anim.rotkit_bake_screw", {}, True),
        ("bake screw bones", [rig], rig, "POSE", ["Root", "Arm"], "anim.rotkit_bake_screw", {"keys": "ADAPTIVE"},
         True),
        ("convert bones", [rig], rig, "POSE", ["Root", "Arm"], "anim.rotkit_convert_rotation", {"mode": "ZXY"},
         True),
        ("screw blend setup", ["UndoTarget1", "UndoTarget2", "UndoFollower"], "UndoFollower", "OBJECT", None,
         "object.rotkit_screw_blend_setup", {}, True),
        ("screw blend bake", ["UndoFollower"], "UndoFollower", "OBJECT", None, "object.rotkit_screw_blend_bake", {},
         True),
        ("euler filter", ["UndoFlip"], "UndoFlip", "OBJECT", None, "anim.rotkit_euler_filter", {}, True),
        ("store qtangents", ["UndoUV"], "UndoUV", "OBJECT", None, "object.rotkit_store_qtangents", {}, True),
        ("bake orientation map", ["UndoUV"], "UndoUV", "OBJECT", None, "object.rotkit_bake_orientation_map",
         {"width": 32, "height": 32}, True),
        ("orientation material", ["UndoUV"], "UndoUV", "OBJECT", None, "object.rotkit_orientation_material",
         {"image": "UndoMap"}, True),
        ("bake free spin", ["UndoSpin"], "UndoSpin", "OBJECT", None, "object.rotkit_bake_free_spin",
         {"frame_start": 1, "frame_end": 40}, True),
        ("spin report", ["UndoSpin"], "UndoSpin", "OBJECT", None, "object.rotkit_spin_report",
         {"filepath": os.path.join(tmp, "undo-spin.png")}, False),
        ("bake overlay", [box, mover], mover, "OBJECT", None, "object.rotkit_bake_overlay", {}, True),
        # Last: a rigid body puts the box under the scene's simulation, which moves it on every frame
        # change by its point cache (frame-stepping operators after it would compare the cache).
        ("rigid body mass", [box], box, "OBJECT", None, "object.rotkit_set_rigid_body_mass", {}, True),
    ]


def _op(idname):
    mod, name = idname.split(".")
    return getattr(getattr(bpy.ops, mod), name)


def run(tmp):
    ctx = _context()
    results = {"steps": [], "blender": bpy.app.version_string,
               "matplotlib": importlib.util.find_spec("matplotlib") is not None}
    t0 = time.monotonic()
    with bpy.context.temp_override(**ctx):
        box, rig = build_scene()
        _bones(rig, ctx)
        bpy.ops.ed.undo_push(message="undo test scene")
        for label, names, active, mode, bones, idname, props, pushes in steps(tmp):
            entry = {"step": label, "operator": idname}
            results["steps"].append(entry)
            if bpy.context.mode != mode:
                bpy.ops.object.mode_set(mode="OBJECT")
            _select(names, active)
            if mode != "OBJECT":
                bpy.ops.object.mode_set(mode=mode)
            if bones is not None:
                for pb in bpy.data.objects[active].pose.bones:
                    pb.bone.select = pb.name in bones
            bpy.ops.ed.undo_push(message=f"before {label}")
            before = snapshot()
            op = _op(idname)
            if not op.poll():
                entry["error"] = f"poll failed: {op.poll_message if hasattr(op, 'poll_message') else ''}"
                continue
            try:
                entry["result"] = sorted(op("EXEC_DEFAULT", True, **props))
            except RuntimeError as err:  # the operator reported an error (and must have changed nothing)
                entry["result"], entry["reported"] = ["CANCELLED"], str(err)
            after = snapshot()
            entry["changed"] = len(differences(before, after, limit=1000))
            if not pushes:
                entry["unchanged"] = differences(before, after)
                continue
            bpy.ops.ed.undo()
            entry["undo"] = differences(before, snapshot())
            bpy.ops.ed.redo()
            entry["redo"] = differences(after, snapshot())
        if bpy.context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
    results["seconds"] = time.monotonic() - t0
    return results
