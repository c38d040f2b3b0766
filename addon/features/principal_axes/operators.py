"""Operators: Compute Principal Axes, Add Oriented Box (Blender data through the boundary, math in rotkit)."""

import bpy
from bpy.props import BoolProperty, EnumProperty

import rotkit

from ...blender import meshes, transforms
from ...core import inertia as core_inertia
from ...ui import polls


def _mesh_objects(context):
    return [ob for ob in context.selected_objects if ob.type == "MESH"]


class ROTKIT_OT_principal_axes(bpy.types.Operator):
    """Compute the principal axes (long, medium, short) of the selected meshes' vertices"""

    bl_idname = "object.rotkit_principal_axes"
    bl_label = "Compute Principal Axes"
    bl_options = {"REGISTER", "UNDO"}

    space: EnumProperty(
        name="Space",
        items=(("WORLD", "World", "Vertices in world space"), ("LOCAL", "Local", "Vertices in object space")),
        default="WORLD",
    )
    add_empty: BoolProperty(
        name="Add Box Empty",
        default=False,
        description="Add a cube empty at the principal frame, scaled to the oriented bounding box",
    )

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, _mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        return _principal_axes(self, context, self.space, self.add_empty)


def _principal_axes(op, context, space, add_empty):
    """Compute Principal Axes for the selected meshes (and add their box empties): the one
    implementation of both operators; reports through op."""
    depsgraph = context.evaluated_depsgraph_get()
    done, failed = [], []
    for ob in _mesh_objects(context):
        if ob.library is not None:  # its stored result could not be saved with this file
            failed.append(f"{ob.name}: is linked from library '{ob.library.filepath}' and cannot be changed")
            continue
        try:
            result = _compute(ob, depsgraph, space)
        except ValueError as err:
            failed.append(f"{ob.name}: {err}")
            continue
        _store(ob, result, space)
        if add_empty:
            _add_empty(context, ob, result, space)
        done.append((ob, result))

    for message in failed:
        op.report({"ERROR"}, message)
    if not done:
        return {"CANCELLED"}
    for ob, r in done:
        variances = f"variances {r.variances[0]:.4g} / {r.variances[1]:.4g} / {r.variances[2]:.4g}"
        undefined = core_inertia.undefined_axes(r.defined, r.dimension)
        if undefined:
            op.report({"WARNING"}, f"{ob.name}: {undefined}; {variances}")
            continue
        axis = transforms.quat_to_blender(r.orientation).to_matrix().col[0]
        op.report({"INFO"}, f"{ob.name}: long axis ({axis.x:.3f}, {axis.y:.3f}, {axis.z:.3f}), {variances}")
    return {"FINISHED"}


def _compute(ob, depsgraph, space):
    with meshes.evaluated_mesh(ob, depsgraph) as mesh:
        points = meshes.mesh_vertices(mesh)
    if len(points) == 0:
        raise ValueError("the mesh has no vertices")
    if len(points) == 1:
        raise ValueError("the mesh has a single vertex: no axis is defined (needs vertices that span a line)")
    if space == "WORLD":
        points = transforms.transform_points(ob.matrix_world, points)
    try:
        return rotkit.principal_axes(points)
    except ValueError as err:  # all vertices at one position: rotkit's wording, in a mesh's words
        if "same position" in str(err):
            raise ValueError(f"all {len(points)} vertices are at the same position: no axis is defined") from None
        raise


def _store(ob, r, space):
    p = ob.rotkit.principal
    p.valid = True
    p.world_space = space == "WORLD"
    p.center = r.center
    p.orientation = r.orientation
    p.variances = r.variances
    p.box_center = r.box_center
    p.box_size = r.box_size
    p.defined = [bool(x) for x in r.defined]
    p.dimension = int(r.dimension)


def _add_empty(context, ob, r, space):
    empty = bpy.data.objects.new(f"{ob.name}_principal_axes", None)
    empty.empty_display_type = "CUBE"
    empty.empty_display_size = 1.0
    empty.rotation_mode = "QUATERNION"
    empty.rotation_quaternion = transforms.quat_to_blender(r.orientation)
    empty.location = transforms.vec_to_blender(r.box_center)
    # A cube empty spans [-1, 1]: scale by half the box size (tiny floor so
    # a flat cloud still gives an invertible matrix).
    empty.scale = [max(0.5 * s, 1e-6) for s in r.box_size]
    if space == "LOCAL":
        empty.parent = ob
    context.collection.objects.link(empty)


class ROTKIT_OT_add_oriented_box(bpy.types.Operator):
    """Add an oriented bounding box (a cube empty) from the principal axes of each selected mesh's vertices"""

    bl_idname = "object.rotkit_add_oriented_box"
    bl_label = "Add Oriented Bounding Box"
    bl_options = {"REGISTER", "UNDO"}

    space: EnumProperty(
        name="Space",
        items=(("WORLD", "World", "A free empty in world space"), ("LOCAL", "Local", "Parented to the object")),
        default="WORLD",
    )

    @classmethod
    def poll(cls, context):
        return ROTKIT_OT_principal_axes.poll(context)

    def execute(self, context):
        # The same computation as Compute Principal Axes (a geometric frame, not a mass frame), run
        # here rather than as a nested operator, so a failure is reported once, without a traceback.
        return _principal_axes(self, context, self.space, True)


_classes = (ROTKIT_OT_principal_axes, ROTKIT_OT_add_oriented_box)


register, unregister = bpy.utils.register_classes_factory(_classes)
