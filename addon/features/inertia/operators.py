"""Inertia operators: Compute Mass Properties, Add Inertia Box, Set Rigid Body Mass.

Densities are in mass per cubic scene unit (shell: per square unit); the scene's unit scale is
not applied.
"""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty
from mathutils import Matrix

from ...core import inertia
from ...ui import polls
from . import body, measure, store
from .props import MODES

SPACES = (
    ("WORLD", "World", "Vertices in world space (object transform applied, scale included)"),
    ("LOCAL", "Object", "The mesh's own coordinates (object transform ignored)"),
)

# Copy-out and compute times of the last Compute Mass Properties run, per object (seconds).
LAST_TIMINGS = {}


def mesh_objects(context):
    return [ob for ob in context.selected_objects if ob.type == "MESH"]


def with_results(context):
    return [ob for ob in mesh_objects(context) if ob.rotkit.mass.valid]


def linked(ob):
    """Why ob cannot be changed (linked from a library), or ''."""
    if ob.library is not None:
        return f"is linked from library '{ob.library.filepath}' and cannot be changed"
    return ""


NEEDS_RESULTS = "Select a mesh with computed mass properties (Compute Mass Properties)"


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
    one_body: BoolProperty(
        name="One Body",
        default=False,
        description="Measure the selected meshes together as one rigid body (e.g. convex decomposition pieces), each "
        "in its own world transform; stored on the active object, in world space. Warns where closed pieces overlap "
        "(their common volume counts twice) or a mesh has several shells",
    )

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        if self.one_body:
            return self._execute_body(context)
        depsgraph = context.evaluated_depsgraph_get()
        done, failed = [], []
        LAST_TIMINGS.clear()
        skipped = measure.Skipped([], [])
        for ob in mesh_objects(context):
            reason = linked(ob)
            if reason:
                failed.append(f"{ob.name}: {reason}")
                continue
            try:
                m = measure.measure_or_skip(
                    ob, depsgraph, self.mode, self.space, skipped, density=self.density,
                    total_mass=self.total_mass if self.use_total_mass else None,
                    levels=0 if self.limit_surface else self.subdivision_levels,
                    limit_tolerance=self.tolerance if self.limit_surface else None)
            except ValueError as err:
                failed.append(f"{ob.name}: {inertia.reworded(str(err), 'ui')}")
                continue
            if m is None:
                continue
            if m.level is not None:
                note = f"; limit surface at level {m.level}, estimated error {m.estimate:.1e}"
                if m.estimate > self.tolerance:
                    note += f" (tolerance {self.tolerance:g} not reached)"
                    self.report({"WARNING"}, f"{ob.name}: the limit surface's estimated relative error "
                                             f"{m.estimate:.1e} is above the tolerance {self.tolerance:g} at the "
                                             f"finest level ({m.level}); the result is stored with that error")
                ob.rotkit.mass.summary += note
            LAST_TIMINGS[ob.name] = (m.copy_seconds, m.compute_seconds)
            done.append((ob, m.copy_seconds, m.compute_seconds))
        for message in failed:
            self.report({"ERROR"}, message)
        if skipped.line():  # one line for them all: a Rigify selection has hundreds of widgets
            self.report({"WARNING"} if done or failed else {"ERROR"}, "S" + skipped.line()[1:])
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

    def _execute_body(self, context):
        """One Body: all selected meshes as one rigid body, stored on the active one (or the first)."""
        if self.limit_surface or self.subdivision_levels:
            self.report({"ERROR"}, "One Body measures the evaluated meshes as they are: turn off Subdivision "
                                   "Levels and Limit Surface")
            return {"CANCELLED"}
        obs = mesh_objects(context)
        refused = [f"{ob.name}: {linked(ob)}" for ob in obs if linked(ob)]
        if refused:
            for message in refused:
                self.report({"ERROR"}, message)
            return {"CANCELLED"}
        depsgraph = context.evaluated_depsgraph_get()
        density = 1.0 if self.use_total_mass else self.density  # a total mass scales the result measured at 1
        try:
            b, errors, faceless = body.measure_body(obs, lambda ob: depsgraph, self.mode, density)
        except ValueError as err:
            self.report({"ERROR"}, inertia.reworded(str(err), "ui"))
            return {"CANCELLED"}
        if errors:  # a body without one of its pieces is another body: nothing is stored
            for name, err in errors.items():
                self.report({"ERROR"}, f"{name}: {inertia.reworded(err, 'ui')} (the body is not computed)")
            return {"CANCELLED"}
        target = context.active_object if context.active_object in obs else obs[0]
        if faceless:
            self.report({"WARNING"}, "S" + inertia.skipped_line(faceless, [])[1:])
        body.store_body(target, b, self.mode, density, self.total_mass if self.use_total_mass else None, depsgraph)
        for warning in b.warnings:
            self.report({"WARNING"}, warning)
        p = target.rotkit.mass
        m = p.principal_moments
        self.report({"INFO"}, f"{target.name}: one body of {len(b.pieces)} objects: mass {p.mass:.6g}, principal "
                              f"moments {m[0]:.4g} / {m[1]:.4g} / {m[2]:.4g} (world space)")
        return {"FINISHED"}


def skewed(m) -> bool:
    """The 3x3 part of m has axes that are not perpendicular (beyond float32 rounding)."""
    cols = [m.col[i].xyz.normalized() for i in range(3)]
    return max(abs(cols[0].dot(cols[1])), abs(cols[0].dot(cols[2])), abs(cols[1].dot(cols[2]))) > 1e-5


def _parent_local(ob, p, half):
    """(matrix_parent_inverse, matrix_basis) that put a child of ob at the inertia box, or None.

    Object-space results are a frame in ob's own space: identity inverse, the frame as
    basis. World-space ones: ob's inverse world matrix, then the world frame.
    """
    if not p.world_space:
        return Matrix.Identity(4), store.principal_frame(p) @ half
    if abs(ob.matrix_world.determinant()) < 1e-30:
        return None
    return ob.matrix_world.inverted(), store.principal_frame_world(ob) @ half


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
        return polls.object_mode_with(cls, context, with_results(context), NEEDS_RESULTS)

    def execute(self, context):
        added = []
        depsgraph = context.evaluated_depsgraph_get()
        for ob in with_results(context):
            p = ob.rotkit.mass
            stale = measure.stale_reason(ob, depsgraph)
            if stale:
                self.report({"WARNING"}, f"{ob.name}: {stale} (the box is of the stored result)")
            empty = bpy.data.objects.new(f"{ob.name}_inertia_box", None)
            empty.empty_display_type = "CUBE"
            empty.empty_display_size = 1.0
            empty.rotation_mode = "QUATERNION"
            # A cube empty spans [-1, 1]: scale by half the sides (tiny floor keeps the matrix invertible).
            half = Matrix.Diagonal([max(0.5 * s, 1e-6) for s in p.box_size] + [1.0])
            context.collection.objects.link(empty)
            world = store.principal_frame_world(ob) @ half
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
                if skewed(world):
                    self.report({"WARNING"}, f"{ob.name}: its non-uniform scale skews the object-space box, which an "
                                             "unparented empty cannot show; parent it, or compute in world space")
            added.append(empty.name)
            if p.box_clamped:
                self.report({"WARNING"}, f"{ob.name}: the moments fit no solid box; a side was clamped to 0")
        self.report({"INFO"}, "Added " + ", ".join(added))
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
        return polls.object_mode_with(cls, context, with_results(context), NEEDS_RESULTS)

    def execute(self, context):
        done = 0
        depsgraph = context.evaluated_depsgraph_get()
        for ob in with_results(context):
            reason = linked(ob) or measure.stale_reason(ob, depsgraph)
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


_classes = (ROTKIT_OT_mass_properties, ROTKIT_OT_add_inertia_box, ROTKIT_OT_set_rigid_body_mass)


register, unregister = bpy.utils.register_classes_factory(_classes)
