"""Inertia operators: compute mass properties, add the inertia box, align to the
principal axes, set the rigid-body mass, export JSON / URDF / MJCF.

Blender data goes through convert.py only; the mathematics is rotkit's.
Densities are in mass per cubic scene unit (shell: per square unit); the
scene's unit scale is not applied.
"""

import hashlib
import json
import math
import time
from xml.sax.saxutils import quoteattr

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper
from mathutils import Matrix, Quaternion, Vector

import rotkit

from . import action_api, convert, polls
from .inertia_props import MODES

SPACES = (
    ("WORLD", "World", "Vertices in world space (object transform applied, scale included)"),
    ("LOCAL", "Object", "The mesh's own coordinates (object transform ignored)"),
)

# Copy-out and compute times of the last Compute Mass Properties run, per object (seconds).
LAST_TIMINGS = {}


NEEDS_RESULTS = "Select a mesh with computed mass properties (Compute Mass Properties)"


def _mesh_objects(context):
    return [ob for ob in context.selected_objects if ob.type == "MESH"]


def _with_results(context):
    return [ob for ob in _mesh_objects(context) if ob.rotkit.mass.valid]


def _linked(ob):
    """Why ob cannot be changed (linked from a library), or ''."""
    if ob.library is not None:
        return f"is linked from library '{ob.library.filepath}' and cannot be changed"
    return ""


def compute(ob, depsgraph, mode="EXACT", space="WORLD", density=1.0, levels=0):
    """rotkit.mass_properties of ob's evaluated mesh; returns (result, copy_seconds, compute_seconds,
    source): source is the mesh's fingerprint (source_fingerprint), from the positions read here.

    levels > 0: the evaluated mesh is first refined by uniform Catmull-Clark
    subdivision (rotkit.subdivide, OpenSubdiv) to that level.

    Raises ValueError naming the problem (empty mesh, NaN, open mesh in exact mode, ...).
    """
    t0 = time.perf_counter()
    evaluated = ob.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        points = convert.mesh_positions(mesh)
        source = _fingerprint(ob, mesh, points, space == "WORLD")
        if levels > 0:
            sizes, indices = convert.mesh_polygons(mesh)
        else:
            triangles = convert.mesh_triangles(mesh, points)
    finally:
        evaluated.to_mesh_clear()
    if len(points) == 0:
        raise ValueError("the mesh has no vertices")
    if levels > 0:
        if len(sizes) == 0:
            raise ValueError("the mesh has no faces to subdivide")
        points, quads = rotkit.subdivide(points, sizes, indices, levels)
        triangles = convert.quads_to_triangles(quads)
    if len(triangles) == 0 and mode != "CONVEX":
        raise ValueError("the mesh has no faces")
    if space == "WORLD":
        points = convert.transform_points(ob.matrix_world, points)
        triangles = _unmirrored(ob, triangles)
    t1 = time.perf_counter()
    result = _mass(points, triangles, density, mode, levels)
    return result, t1 - t0, time.perf_counter() - t1, source


def _unmirrored(ob, triangles):
    """A mirroring transform (negative determinant) turns the mesh inside out in world space:
    the winding is reversed with it, so 'inverted' still describes the mesh's own normals."""
    return triangles[:, ::-1] if ob.matrix_world.determinant() < 0.0 else triangles


def source_fingerprint(ob, depsgraph, world_space: bool) -> str:
    """What a stored result was computed from: the evaluated mesh's positions and face layout,
    and in world space the object's transform (see stale_reason)."""
    evaluated = ob.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        return _fingerprint(ob, mesh, convert.mesh_positions(mesh), world_space)
    finally:
        evaluated.to_mesh_clear()


def _fingerprint(ob, mesh, positions, world_space: bool) -> str:
    h = hashlib.blake2b(positions.tobytes(), digest_size=16)
    h.update(np.array([len(mesh.polygons), len(mesh.loops)], dtype=np.int64).tobytes())
    if world_space:
        h.update(np.array(ob.matrix_world, dtype=np.float64).tobytes())
    return h.hexdigest()


def stale_reason(ob, depsgraph) -> str:
    """Why ob's stored result no longer fits it, or '' (also when it has no fingerprint)."""
    p = ob.rotkit.mass
    if not p.source or source_fingerprint(ob, depsgraph, p.world_space) == p.source:
        return ""
    what = "mesh or transform" if p.world_space else "mesh"
    return f"its {what} changed since Compute Mass Properties; compute again"


def reworded(message: str, style: str) -> str:
    """rotkit's advice in the words of where it is read: the UI's Mode menu ("ui") or the
    batch tool's --mode option ("cli"); rotkit itself says mode='shell'."""
    for mode in ("shell", "convex", "exact"):
        message = message.replace(f"mode='{mode}'", f"Mode: {mode.title()}" if style == "ui" else f"--mode {mode}")
    return message


def _mass(points, triangles, density, mode, level):
    """rotkit.mass_properties; a mesh error of a subdivided mesh says so (its edge counts are
    the refined mesh's, not the cage's)."""
    try:
        return rotkit.mass_properties(points, triangles, density=density, mode=mode.lower())
    except rotkit.MeshError as err:
        if level > 0:
            raise rotkit.MeshError(f"after subdividing to level {level} (counts are of the refined mesh): {err}") \
                from None
        raise


def compute_limit(ob, mode="EXACT", space="WORLD", density=1.0, tolerance=1e-4, max_level=7):
    """Mass properties of the Catmull-Clark limit surface of ob's cage, to a stated accuracy.

    The cage is the object's own mesh (its modifiers not applied) with its edge
    creases. Levels 2, 3, ... are refined with every vertex moved onto the limit
    surface (watertight, exactly on the surface); the error falls by about 4 per
    level (second order), so |m_L - m_(L-1)| / 3 estimates the error of level L.
    Stops when that is below tolerance * mass. Returns (result, level,
    estimated relative error). Raises ValueError naming the problem.
    """
    mesh = ob.data
    points = convert.mesh_positions(mesh)
    if len(points) == 0:
        raise ValueError("the mesh has no vertices")
    sizes, indices = convert.mesh_polygons(mesh)
    if len(sizes) == 0:
        raise ValueError("the mesh has no faces to subdivide")
    edges, creases = convert.mesh_creases(mesh)
    if space == "WORLD":
        points = convert.transform_points(ob.matrix_world, points)
    prev, est = None, float("inf")
    for level in range(2, max_level + 1):
        v, quads = rotkit.subdivide(points, sizes, indices, level, crease_edges=edges, creases=creases, limit=True)
        triangles = convert.quads_to_triangles(quads)
        r = _mass(v, _unmirrored(ob, triangles) if space == "WORLD" else triangles, density, mode, level)
        if prev is not None:
            est = abs(r.mass - prev.mass) / 3.0 / max(abs(r.mass), 1e-300)
            if est <= tolerance:
                return r, level, est
        prev = r
    return r, max_level, est


def summary(d):
    if d.num_triangles == 0:
        return "no faces"
    parts = ["closed" if d.closed else f"open ({d.boundary_edges} boundary edges)" if d.boundary_edges
             else "no boundary edges"]
    if d.misoriented_edges:
        parts.append(f"{d.misoriented_edges} misoriented edges")
    if d.nonmanifold_edges:
        parts.append(f"{d.nonmanifold_edges} non-manifold edges")
    if d.inverted:
        parts.append("inverted (normals inward; flipped)")
    if d.degenerate_triangles:
        parts.append(f"{d.degenerate_triangles} degenerate triangles")
    return ", ".join(parts)


# The stored result at full precision: rotkit's doubles beside the float32 PropertyGroup
# ob.rotkit.mass (which the UI shows and the other operators read). An ID property of the
# object, saved with the .blend file; its leading '_' hides it in the Custom Properties panel.
# The exports read it through stored_values, which uses it only while it is the stored result's.
DOUBLES = "_rotkit_mass"
_SCALARS = ("density", "volume", "area", "mass")
_VECTORS = ("center_of_mass", "inertia", "principal_moments", "principal_orientation", "box_size")
_FLT_MAX = float(np.finfo(np.float32).max)
_FLT_MIN = float(np.finfo(np.float32).tiny)


def store(ob, r, mode, world_space, density, source, total_mass=None):
    """Write a result into ob.rotkit.mass (float32) and its full-precision copy ob["_rotkit_mass"]
    (doubles): computed at `density` (stored as is), from `source` (its fingerprint, see
    source_fingerprint; '' for none). total_mass: scale mass and inertia to that mass (total-mass
    input; r computed at any density), the stored mass being exactly total_mass."""
    scale = 1.0 if total_mass is None else total_mass / r.mass
    values = {
        "density": float(density),
        "volume": float(r.volume) if math.isfinite(r.volume) else 0.0,
        "area": float(r.area),
        "mass": float(r.mass if total_mass is None else total_mass),
        "center_of_mass": np.asarray(r.center_of_mass, dtype=np.float64).tolist(),
        # row-major, as rotkit returns it
        "inertia": (np.asarray(r.inertia, dtype=np.float64) * scale).ravel().tolist(),
        "principal_moments": (np.asarray(r.principal_moments, dtype=np.float64) * scale).tolist(),
        # [w, x, y, z] both sides
        "principal_orientation": np.asarray(r.principal_orientation, dtype=np.float64).tolist(),
        "box_size": np.asarray(r.box_size, dtype=np.float64).tolist(),
    }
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
    p.summary = summary(r.diagnostics)
    record = {"source": source, "world_space": bool(world_space), "mode": mode, **values}
    record["digest"] = _digest(record)
    ob[DOUBLES] = record


def _digest(record) -> str:
    """Checksum of a full-precision record (all but its digest): a copy edited by hand fails it."""
    text = json.dumps({k: v for k, v in record.items() if k != "digest"}, sort_keys=True)
    return hashlib.blake2b(text.encode(), digest_size=16).hexdigest()


def _rounds_to(stored, double) -> bool:
    """The float32 value(s) `stored` are `double` put into a FloatProperty (clamped to the float
    range, rounded: at most half a float32 step apart; subnormals within the smallest normal)."""
    want = np.clip(np.asarray(double, dtype=np.float64), -_FLT_MAX, _FLT_MAX)
    got = np.asarray(stored, dtype=np.float64)
    return got.shape == want.shape and bool(np.all(np.abs(got - want) <= 2.0**-23 * np.abs(want) + _FLT_MIN))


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
    try:
        if not p.valid or (record["source"], record["world_space"], record["mode"]) != (
            p.source, p.world_space, p.mode
        ):
            return None
        if record["digest"] != _digest(record):
            return None
        for key in _SCALARS:
            if not isinstance(record[key], float) or not _rounds_to(getattr(p, key), record[key]):
                return None
        for key in _VECTORS:
            if not _rounds_to(getattr(p, key), np.asarray(record[key], dtype=np.float64)):
                return None
    except (KeyError, TypeError, ValueError):
        return None
    return record


def stored_values(ob):
    """The numbers of ob's stored result: {name: float (mass, volume, area, density) or float64
    array}, names as in the PropertyGroup. From the full-precision record when it is this
    result's (full_precision), else the PropertyGroup's float32 values."""
    source = full_precision(ob)
    if source is None:
        p = ob.rotkit.mass
        source = {key: getattr(p, key) for key in _SCALARS + _VECTORS}
    values = {key: float(source[key]) for key in _SCALARS}
    values.update((key, np.array(source[key], dtype=np.float64)) for key in _VECTORS)
    return values


def principal_frame(p):
    """The stored principal frame in the result's own space (translation = center of mass, no scale)."""
    return Matrix.Translation(Vector(p.center_of_mass)) @ Quaternion(p.principal_orientation).to_matrix().to_4x4()


def principal_frame_world(ob):
    """World matrix of the stored principal frame (translation = center of mass, no scale)."""
    p = ob.rotkit.mass
    return principal_frame(p) if p.world_space else ob.matrix_world @ principal_frame(p)


class ROTKIT_OT_mass_properties(bpy.types.Operator):
    """Compute mass, center of mass, inertia tensor and principal frame of the selected meshes (modifiers applied)"""

    bl_idname = "object.rotkit_mass_properties"
    bl_label = "Compute Mass Properties"
    bl_options = {"REGISTER", "UNDO"}

    mode: EnumProperty(name="Mode", items=MODES, default="EXACT")
    space: EnumProperty(name="Space", items=SPACES, default="WORLD")
    use_total_mass: BoolProperty(
        name="Total Mass", default=False, description="Give each object's total mass instead of a density"
    )
    density: FloatProperty(
        name="Density", default=1000.0, min=1e-12, description="Mass per cubic unit (shell: per square unit)"
    )
    total_mass: FloatProperty(name="Mass", default=1.0, min=1e-12, description="Total mass of each object")
    subdivision_levels: IntProperty(
        name="Subdivision Levels",
        default=0,
        min=0,
        max=6,
        description="Refine the evaluated mesh by Catmull-Clark subdivision (OpenSubdiv) to this level first",
    )
    limit_surface: BoolProperty(
        name="Limit Surface",
        default=False,
        description="Integrate the Catmull-Clark limit surface of the object's own mesh (with its creases), "
        "refining until the estimated error is below the tolerance",
    )
    tolerance: FloatProperty(
        name="Tolerance", default=1e-4, min=1e-9, max=0.1, description="Relative accuracy of the mass (limit surface)"
    )

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        depsgraph = context.evaluated_depsgraph_get()
        done, failed = [], []
        LAST_TIMINGS.clear()
        for ob in _mesh_objects(context):
            reason = _linked(ob)
            if reason:
                failed.append(f"{ob.name}: {reason}")
                continue
            density = 1.0 if self.use_total_mass else self.density
            note = ""
            try:
                if self.limit_surface:
                    t0 = time.perf_counter()
                    r, level, est = compute_limit(ob, self.mode, self.space, density, self.tolerance)
                    t_copy, t_compute = 0.0, time.perf_counter() - t0
                    source = source_fingerprint(ob, depsgraph, self.space == "WORLD")
                    note = f"; limit surface at level {level}, estimated error {est:.1e}"
                    if est > self.tolerance:
                        note += f" (tolerance {self.tolerance:g} not reached)"
                        self.report({"WARNING"}, f"{ob.name}: the limit surface's estimated relative error "
                                                 f"{est:.1e} is above the tolerance {self.tolerance:g} at the "
                                                 f"finest level ({level}); the result is stored with that error")
                else:
                    r, t_copy, t_compute, source = compute(
                        ob, depsgraph, self.mode, self.space, density, self.subdivision_levels
                    )
            except ValueError as err:
                failed.append(f"{ob.name}: {reworded(str(err), 'ui')}")
                continue
            # With a total mass: integrate at density 1, then scale (mass and inertia are linear in it).
            if self.use_total_mass:
                store(ob, r, self.mode, self.space == "WORLD", self.total_mass / r.mass, source, self.total_mass)
            else:
                store(ob, r, self.mode, self.space == "WORLD", self.density, source)
            ob.rotkit.mass.summary += note
            LAST_TIMINGS[ob.name] = (t_copy, t_compute)
            done.append((ob, t_copy, t_compute))
        for message in failed:
            self.report({"ERROR"}, message)
        if not done:
            return {"CANCELLED"}
        for ob, t_copy, t_compute in done:
            p = ob.rotkit.mass
            m = p.principal_moments
            self.report(
                {"INFO"},
                f"{ob.name}: mass {p.mass:.6g}, principal moments {m[0]:.4g} / {m[1]:.4g} / {m[2]:.4g}, "
                f"{p.summary} (copy-out {1e3 * t_copy:.1f} ms, compute {1e3 * t_compute:.1f} ms)",
            )
        return {"FINISHED"}


def _skewed(m) -> bool:
    """The 3x3 part of m has axes that are not perpendicular (beyond float32 rounding)."""
    cols = [m.col[i].xyz.normalized() for i in range(3)]
    return max(abs(cols[0].dot(cols[1])), abs(cols[0].dot(cols[2])), abs(cols[1].dot(cols[2]))) > 1e-5


def _parent_local(ob, p, half):
    """(matrix_parent_inverse, matrix_basis) that put a child of ob at the inertia box, or None.

    Object-space results are a frame in ob's own space: identity inverse, the frame as
    basis. World-space ones: ob's inverse world matrix, then the world frame.
    """
    if not p.world_space:
        return Matrix.Identity(4), principal_frame(p) @ half
    if abs(ob.matrix_world.determinant()) < 1e-30:
        return None
    return ob.matrix_world.inverted(), principal_frame_world(ob) @ half


class ROTKIT_OT_add_inertia_box(bpy.types.Operator):
    """Add a cube empty at each selected object's principal frame, sized to its equivalent inertia box"""

    bl_idname = "object.rotkit_add_inertia_box"
    bl_label = "Add Inertia Box"
    bl_options = {"REGISTER", "UNDO"}

    parent: BoolProperty(
        name="Parent", default=True, description="Parent the box to its object (keeping its pose)"
    )

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _with_results(context), NEEDS_RESULTS)

    def execute(self, context):
        added = []
        depsgraph = context.evaluated_depsgraph_get()
        for ob in _with_results(context):
            p = ob.rotkit.mass
            stale = stale_reason(ob, depsgraph)
            if stale:
                self.report({"WARNING"}, f"{ob.name}: {stale} (the box is of the stored result)")
            empty = bpy.data.objects.new(f"{ob.name}_inertia_box", None)
            empty.empty_display_type = "CUBE"
            empty.empty_display_size = 1.0
            empty.rotation_mode = "QUATERNION"
            # A cube empty spans [-1, 1]: scale by half the sides (tiny floor keeps the matrix invertible).
            half = Matrix.Diagonal([max(0.5 * s, 1e-6) for s in p.box_size] + [1.0])
            context.collection.objects.link(empty)
            world = principal_frame_world(ob) @ half
            if self.parent:
                # Keep the pose exactly, whatever the object's scale: through the parent
                # inverse, as Blender's Keep Transform does. (Setting matrix_world under a
                # non-uniformly scaled parent would lose the shear it takes, and skew the box.)
                local = _parent_local(ob, p, half)
                if local is None:
                    self.report({"WARNING"}, f"{ob.name}: its matrix is singular; the box is not parented")
                    empty.matrix_world = world
                else:
                    empty.parent = ob
                    empty.matrix_parent_inverse, empty.matrix_basis = local
            else:
                empty.matrix_world = world
                if _skewed(world):
                    self.report({"WARNING"}, f"{ob.name}: its non-uniform scale skews the object-space box, which an "
                                             "unparented empty cannot show; parent it, or compute in world space")
            added.append(empty.name)
            if p.box_clamped:
                self.report({"WARNING"}, f"{ob.name}: the moments fit no solid box; a side was clamped to 0")
        self.report({"INFO"}, "Added " + ", ".join(added))
        return {"FINISHED"}


_TRANSFORM_PATHS = ("location", "rotation_euler", "rotation_quaternion", "rotation_axis_angle", "scale",
                    "delta_location", "delta_rotation_euler", "delta_rotation_quaternion", "delta_scale")


def _not_settable(ob) -> str:
    """Why setting ob's world matrix would not put it there (constraints, a non-object parent), or ''."""
    active = [c.name for c in ob.constraints if getattr(c, "enabled", not getattr(c, "mute", False))]
    if active:
        return (f"its constraints ({', '.join(active)}) act on its transform, so the new origin would not stay "
                "where it is set; disable them first")
    if ob.parent is not None and ob.parent_type in ("VERTEX", "VERTEX_3"):
        return (f"it is parented to vertices of {ob.parent.name}, whose frame is only known once evaluated; "
                "align it unparented")
    return ""


def _animated_transform(ob) -> str:
    """Why ob's transform cannot be re-based (keys, drivers or NLA strips on it), or ''."""
    curves = [fc for fc in action_api.curves_on(ob, _TRANSFORM_PATHS) if not fc.mute and not fc.is_empty]
    ad = ob.animation_data
    driven = sorted({d.data_path for d in ad.drivers if d.data_path in _TRANSFORM_PATHS}) if ad else []
    strips = action_api.nla_strips_on(ob, _TRANSFORM_PATHS)
    what = sorted({fc.data_path for fc in curves}) + driven
    if not (what or strips):
        return ""
    return (f"its transform is animated ({', '.join(what) if what else 'NLA strips ' + ', '.join(strips)}): the "
            "animation would undo the new origin at the next frame; align an unanimated copy, or parent the "
            "object to an animated empty")


class ROTKIT_OT_align_principal(bpy.types.Operator):
    """Move each selected object's origin to its center of mass and turn its axes onto the principal frame, without moving the mesh in the world"""  # noqa: E501 (the tooltip)

    bl_idname = "object.rotkit_align_principal"
    bl_label = "Align to Principal Axes"
    bl_options = {"REGISTER", "UNDO"}

    mode: EnumProperty(name="Mode", items=MODES, default="EXACT")

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        depsgraph = context.evaluated_depsgraph_get()
        plans, failed = [], []
        for ob in _mesh_objects(context):
            reason = _linked(ob) or (
                f"its mesh '{ob.data.name}' is linked from a library" if ob.data.library is not None else ""
            )
            if not reason and ob.data.users > 1:
                reason = f"its mesh '{ob.data.name}' is shared by {ob.data.users} users (make it single-user first)"
            if not reason and ob.matrix_world.determinant() <= 0.0:
                reason = "its transform is mirrored or singular (negative or zero scale)"
            if not reason:
                reason = _animated_transform(ob) or _not_settable(ob)
            if reason:
                failed.append(f"{ob.name}: {reason}")
                continue
            # The stored density at full precision (a total mass stays exactly that mass).
            stored = stored_values(ob)["density"] if ob.rotkit.mass.valid else 0.0
            density = stored if stored > 0 else 1.0
            try:
                r, _, _, _ = compute(ob, depsgraph, self.mode, "WORLD", density)
            except ValueError as err:
                failed.append(f"{ob.name}: {reworded(str(err), 'ui')}")
                continue
            old = ob.matrix_world.copy()
            _, _, scale = old.decompose()
            uniform = max(scale) - min(scale) <= 1e-6 * max(abs(s) for s in scale)
            keep = list(scale) if uniform else [1.0, 1.0, 1.0]  # non-uniform scale goes into the mesh
            new = (
                Matrix.Translation(convert.vec_to_blender(r.center_of_mass))
                @ convert.quat_to_blender(r.principal_orientation).to_matrix().to_4x4()
                @ Matrix.Diagonal(keep + [1.0])
            )
            if ob.parent is not None and _skewed((ob.parent.matrix_world @ ob.matrix_parent_inverse).inverted() @ new):
                failed.append(f"{ob.name}: its parent's non-uniform scale would shear it on the principal axes "
                              "(its channels cannot hold that); align it unparented, or under an unscaled parent")
                continue
            plans.append((ob, r, old, new, density))
        for message in failed:
            self.report({"ERROR"}, message)
        if not plans:
            return {"CANCELLED"}
        # Children keep their world matrix, whatever their parent type: each one's parent inverse takes
        # the change (mpi' = mpi B W1^-1 W0 B^-1, W0 / W1 its world matrix before / after, B its basis).
        children = [(c, c.matrix_world.copy()) for ob, *_ in plans for c in ob.children]
        for ob, _r, old, new, _density in plans:
            ob.data.transform(new.inverted() @ old, shape_keys=True)
            ob.matrix_world = new
            if ob.modifiers:
                self.report(
                    {"WARNING"}, f"{ob.name}: has modifiers; those that use the origin now act differently"
                )
            self.report({"INFO"}, f"{ob.name}: origin at the center of mass, axes on the principal frame")
        context.view_layer.update()
        for child, w0 in children:
            basis = child.matrix_basis
            w1 = child.matrix_world
            if abs(basis.determinant()) > 0.0 and abs(w1.determinant()) > 0.0:
                child.matrix_parent_inverse = (child.matrix_parent_inverse @ basis @ w1.inverted() @ w0
                                               @ basis.inverted())
        context.view_layer.update()
        depsgraph = context.evaluated_depsgraph_get()
        for ob, r, _old, _new, density in plans:  # stored once the moved mesh is evaluated (its fingerprint)
            store(ob, r, self.mode, True, density, source_fingerprint(ob, depsgraph, True))
        return {"FINISHED"}


class ROTKIT_OT_set_rigid_body_mass(bpy.types.Operator):
    """Set each selected object's rigid-body mass from its computed mass (adds a rigid body if needed)"""

    bl_idname = "object.rotkit_set_rigid_body_mass"
    bl_label = "Set Rigid Body Mass"
    bl_options = {"REGISTER", "UNDO"}

    add_rigid_body: BoolProperty(
        name="Add Rigid Body", default=True, description="Add one where there is none"
    )

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _with_results(context), NEEDS_RESULTS)

    def execute(self, context):
        done = 0
        depsgraph = context.evaluated_depsgraph_get()
        for ob in _with_results(context):
            reason = _linked(ob) or stale_reason(ob, depsgraph)
            if not reason and ob.rigid_body is None and not self.add_rigid_body:
                reason = "has no rigid body (enable Add Rigid Body)"
            if reason:
                self.report({"ERROR"}, f"{ob.name}: {reason}")
                continue
            if ob.rigid_body is None:
                with context.temp_override(object=ob, active_object=ob, selected_objects=[ob]):
                    bpy.ops.rigidbody.object_add()
            mass = ob.rotkit.mass.mass
            ob.rigid_body.mass = mass
            if abs(ob.rigid_body.mass - mass) > 1e-6 * mass:
                self.report({"WARNING"}, f"{ob.name}: Blender limits the mass to {ob.rigid_body.mass:.6g}")
            self.report({"INFO"}, f"{ob.name}: rigid body mass {ob.rigid_body.mass:.6g}")
            done += 1
        return {"FINISHED"} if done else {"CANCELLED"}


def unscaled_note(ob) -> str:
    """'' unless ob's stored result is in object space while ob is scaled: then its values are
    the unscaled mesh's, not the solid the object shows (URDF/MJCF would carry them as they are)."""
    p = ob.rotkit.mass
    _, _, scale = ob.matrix_world.decompose()
    if p.world_space or all(abs(s - 1.0) <= 1e-6 for s in scale):
        return ""
    return (f"computed in object space, so the values are of the unscaled mesh; the object's scale "
            f"({', '.join(f'{s:.4g}' for s in scale)}) is not in them (compute in world space for the scaled solid)")


def _quat_from_matrix(m):
    """[w, x, y, z] of the 3x3 m (unit columns, not mirrored), normalized, in doubles: the
    classic branch on the largest of w, x, y, z (Shepperd's method, which Blender's decompose
    also uses, so the frame is the one Blender shows); each branch takes a square root >= 1."""
    if m[2, 2] < 0.0:
        if m[0, 0] > m[1, 1]:
            s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
            s = -s if m[2, 1] < m[1, 2] else s
            q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[1, 0] + m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s)
        else:
            s = 2.0 * math.sqrt(1.0 - m[0, 0] + m[1, 1] - m[2, 2])
            s = -s if m[0, 2] < m[2, 0] else s
            q = ((m[0, 2] - m[2, 0]) / s, (m[1, 0] + m[0, 1]) / s, 0.25 * s, (m[2, 1] + m[1, 2]) / s)
    elif m[0, 0] < -m[1, 1]:
        s = 2.0 * math.sqrt(1.0 - m[0, 0] - m[1, 1] + m[2, 2])
        s = -s if m[1, 0] < m[0, 1] else s
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] + m[1, 2]) / s, 0.25 * s)
    else:  # also a zero matrix (zero scale): no rotation
        s = 2.0 * math.sqrt(1.0 + m[0, 0] + m[1, 1] + m[2, 2])
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    q = np.array(q, dtype=np.float64)
    return q / np.linalg.norm(q)


def _loc_rot(matrix):
    """matrix.decompose()'s location and rotation [w, x, y, z] in doubles (mathutils' are float32):
    the 3x3 part's columns normalized, all negated if that leaves a mirror, to a quaternion as
    Blender does it. (Not rotkit.quat_from_matrix: for a sheared matrix, e.g. under a rotated,
    non-uniformly scaled parent, its nearest rotation is another frame than Blender's.)"""
    m = np.array(matrix, dtype=np.float64)
    axes = m[:3, :3].copy()
    lengths = np.linalg.norm(axes, axis=0)
    axes = np.where(lengths > 1e-35, axes / np.where(lengths > 1e-35, lengths, 1.0), 0.0)
    if np.linalg.det(axes) < 0.0:
        axes = -axes
    return m[:3, 3].copy(), _quat_from_matrix(axes)


def object_frame_inertial(ob, values=None):
    """(pos (3,), quat [w, x, y, z], mass, principal moments) in ob's frame without scale, in
    doubles; of stored_values(ob) (or the given values)."""
    p = ob.rotkit.mass
    v = stored_values(ob) if values is None else values
    pos, q = v["center_of_mass"], v["principal_orientation"]
    if p.world_space:  # world result -> the object's (unscaled) frame
        loc, rot = _loc_rot(ob.matrix_world)
        back = rotkit.quat_conj(rot)  # rot is a unit quaternion: its inverse
        pos = rotkit.quat_rotate(back, pos - loc)
        q = rotkit.quat_mul(back, q)
    q = q / np.linalg.norm(q)
    if q[0] < 0.0:
        q = -q
    return _plain(pos), _plain(q), _plain(v["mass"]), _plain(v["principal_moments"])


def _plain(x):
    """Python float(s) for output; zero as 0.0, never -0.0."""
    if np.ndim(x):
        return [_plain(e) for e in x]
    x = float(x)
    return 0.0 if x == 0.0 else x


def export_json(objects):
    out = {}
    for ob in objects:
        p = ob.rotkit.mass
        v = stored_values(ob)
        pos, q, mass, moments = object_frame_inertial(ob, v)
        out[ob.name_full] = {  # with ' [library]' for a linked object: names stay unique
            "mode": p.mode.lower(),
            "space": "world" if p.world_space else "object",
            "density": _plain(v["density"]),
            "volume": _plain(v["volume"]),
            "area": _plain(v["area"]),
            "mass": mass,
            "center_of_mass": _plain(v["center_of_mass"]),
            "inertia": _plain(v["inertia"].reshape(3, 3)),
            "principal_moments": moments,
            "principal_orientation_wxyz": _plain(v["principal_orientation"]),
            "box_size": _plain(v["box_size"]),
            "box_clamped": p.box_clamped,
            "diagnostics": p.summary,
            "object_frame": {"pos": pos, "quat_wxyz": q},
        }
    return json.dumps(out, indent=2)


def _f(x):
    """A number for URDF / MJCF: 10 significant digits; zero is 0, never -0."""
    return f"{_plain(x):.10g}"


def export_urdf(objects):
    lines = ['<?xml version="1.0"?>', '<robot name="rotation_toolkit_inertials">']
    for ob in objects:
        pos, q, mass, moments = object_frame_inertial(ob)
        # URDF rpy: fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll),
        # which is Blender's 'XYZ' Euler order.
        rpy = rotkit.euler_from_quat(np.asarray(q), "XYZ")
        lines += [
            f"  <link name={quoteattr(ob.name_full)}>",
            "    <inertial>",
            f'      <origin xyz="{" ".join(map(_f, pos))}" rpy="{" ".join(map(_f, rpy))}"/>',
            f'      <mass value="{_f(mass)}"/>',
            f'      <inertia ixx="{_f(moments[0])}" ixy="0" ixz="0" iyy="{_f(moments[1])}" iyz="0" '
            f'izz="{_f(moments[2])}"/>',
            "    </inertial>",
            "  </link>",
        ]
    return "\n".join(lines + ["</robot>", ""])


def export_mjcf(objects):
    lines = ['<mujoco model="rotation_toolkit_inertials">', "  <worldbody>"]
    for ob in objects:
        pos, q, mass, moments = object_frame_inertial(ob)
        lines += [
            f"    <body name={quoteattr(ob.name_full)}>",
            (
                f'      <inertial pos="{" ".join(map(_f, pos))}" quat="{" ".join(map(_f, q))}" mass="{_f(mass)}" '
                f'diaginertia="{" ".join(map(_f, moments))}"/>'
            ),  # MJCF quat is w-first, like rotkit
            "    </body>",
        ]
    return "\n".join(lines + ["  </worldbody>", "</mujoco>", ""])


EXPORTERS = {"JSON": (export_json, ".json"), "URDF": (export_urdf, ".urdf"), "MJCF": (export_mjcf, ".xml")}


class ROTKIT_OT_export_inertia(bpy.types.Operator, ExportHelper):
    """Export the selected objects' mass properties: JSON, or the <inertial> blocks of URDF or MJCF (object frames)"""

    bl_idname = "export_scene.rotkit_inertia"
    bl_label = "Export Inertia"
    bl_options = {"REGISTER"}

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json;*.urdf;*.xml", options={"HIDDEN"})
    format: EnumProperty(
        name="Format",
        items=(
            ("JSON", "JSON", "Everything, per object"),
            (
                "URDF",
                "URDF",
                "<inertial> per link: origin xyz + rpy of the principal frame, diagonal inertia",
            ),
            ("MJCF", "MJCF", "<inertial> per body: pos, quat (w first), mass, diaginertia"),
        ),
        default="JSON",
    )

    @classmethod
    def poll(cls, context):
        if not _with_results(context):
            cls.poll_message_set("Select a mesh with computed mass properties (Compute Mass Properties)")
            return False
        return True

    def check(self, context):
        # The file browser's extension follows the format (.json, .urdf, .xml).
        self.filename_ext = EXPORTERS[self.format][1]
        return ExportHelper.check(self, context)

    def execute(self, context):
        objects = _with_results(context)
        depsgraph = context.evaluated_depsgraph_get()
        for ob in objects:
            stale = stale_reason(ob, depsgraph)
            if stale:
                self.report({"WARNING"}, f"{ob.name}: {stale} (exported as stored)")
            why = unscaled_note(ob)
            if why and self.format != "JSON":
                self.report({"WARNING"}, f"{ob.name}: {why}")
        writer, _ = EXPORTERS[self.format]
        text = writer(objects)
        try:
            with open(self.filepath, "w", encoding="utf-8") as f:
                f.write(text)
        except OSError as err:
            self.report({"ERROR"}, f"cannot write {self.filepath}: {err.strerror}")
            return {"CANCELLED"}
        self.report(
            {"INFO"}, f"Wrote {self.format} for {', '.join(ob.name for ob in objects)} to {self.filepath}"
        )
        return {"FINISHED"}


_classes = (
    ROTKIT_OT_mass_properties,
    ROTKIT_OT_add_inertia_box,
    ROTKIT_OT_align_principal,
    ROTKIT_OT_set_rigid_body_mass,
    ROTKIT_OT_export_inertia,
)


register, unregister = bpy.utils.register_classes_factory(_classes)
