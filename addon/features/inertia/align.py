"""Operator: Align to Principal Axes (the origin to the center of mass, the axes onto the principal
frame, without moving the mesh or its children in the world)."""

import bpy
from bpy.props import EnumProperty
from mathutils import Matrix

from ...blender import action_api, transforms
from ...core import inertia
from ...ui import polls
from . import measure, store
from .operators import linked, mesh_objects, skewed
from .props import MODES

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
        return polls.object_mode_with(cls, context, mesh_objects(context), "Select at least one mesh object")

    def execute(self, context):
        depsgraph = context.evaluated_depsgraph_get()
        plans, failed = [], []
        for ob in mesh_objects(context):
            reason = linked(ob) or (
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
            stored = store.stored_values(ob)["density"] if ob.rotkit.mass.valid else 0.0
            density = stored if stored > 0 else 1.0
            try:
                r, _, _, _ = measure.compute(ob, depsgraph, self.mode, "WORLD", density)
            except ValueError as err:
                failed.append(f"{ob.name}: {inertia.reworded(str(err), 'ui')}")
                continue
            old = ob.matrix_world.copy()
            _, _, scale = old.decompose()
            uniform = max(scale) - min(scale) <= 1e-6 * max(abs(s) for s in scale)
            keep = list(scale) if uniform else [1.0, 1.0, 1.0]  # non-uniform scale goes into the mesh
            new = (
                Matrix.Translation(transforms.vec_to_blender(r.center_of_mass))
                @ transforms.quat_to_blender(r.principal_orientation).to_matrix().to_4x4()
                @ Matrix.Diagonal(keep + [1.0])
            )
            if ob.parent is not None and skewed((ob.parent.matrix_world @ ob.matrix_parent_inverse).inverted() @ new):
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
            store.store(ob, r, self.mode, True, density, measure.source_fingerprint(ob, depsgraph, True))
        return {"FINISHED"}


_classes = (ROTKIT_OT_align_principal,)


register, unregister = bpy.utils.register_classes_factory(_classes)
