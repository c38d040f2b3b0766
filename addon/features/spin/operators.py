"""Operators: Bake Free Spin, Spin Report (and their entries in Object > Animation)."""

import math
from pathlib import Path

import bpy
from bpy.props import EnumProperty, FloatVectorProperty, IntProperty, StringProperty

from ...blender import scenes
from ...core import spin
from ...ui import polls
from . import bake, plot

SOURCES = (
    ("WORLD", "World Axes", "The angular velocity as entered, in world axes"),
    ("LOCAL", "Local Axes", "The angular velocity as entered, in the object's own axes at the first frame"),
    ("ANIMATION", "From Animation", "Angular and linear velocity from the object's animation at the first frame"),
)
METHODS = (
    ("EXACT", "Exact", "The closed-form torque-free solution: no drift at any step"),
    ("RK4", "RK4", "Classical Runge-Kutta (small energy drift)"),
    ("IMPLICIT", "Implicit", "A gyroscopic-implicit step as physics engines use (loses energy)"),
    ("EULER", "Forward Euler", "The textbook step (gains energy, drifts toward the major axis)"),
)


def mesh_objects(context):
    return [ob for ob in context.selected_objects if ob.type == "MESH"]


def _names(names, most=8) -> str:
    names = list(names)
    return ", ".join(names[:most]) + (f", ... (+{len(names) - most} more)" if len(names) > most else "")


class ROTKIT_OT_bake_free_spin(bpy.types.Operator):
    """Key the free flight of the selected meshes: torque-free spin about the center of mass (from the mesh's """ \
        """inertia), the center moving in a straight line"""

    bl_idname = "object.rotkit_bake_free_spin"
    bl_label = "Bake Free Spin"
    bl_options = {"REGISTER", "UNDO"}

    source: EnumProperty(name="Initial Spin", items=SOURCES, default="WORLD")
    angular_velocity: FloatVectorProperty(name="Angular Velocity", size=3, default=(0.0, 0.0, 2.0 * math.pi),
                                          description="Initial angular velocity, radians per second")
    linear_velocity: FloatVectorProperty(name="Velocity", size=3, default=(0.0, 0.0, 0.0), subtype="VELOCITY",
                                         description="Initial velocity of the center of mass, world axes, units "
                                                     "per second")
    frame_start: IntProperty(name="Start", default=1, description="First frame (the initial state is the object's "
                             "pose there)")
    frame_end: IntProperty(name="End", default=250)
    substeps: IntProperty(name="Sub-steps", default=8, min=1, soft_max=64, max=4096,
                          description="Integration steps per frame (RK4, implicit, Euler; the exact method is "
                                      "its closed form at every frame and needs none)")
    method: EnumProperty(name="Method", items=METHODS, default="EXACT")

    @classmethod
    def poll(cls, context):
        return polls.object_mode_with(cls, context, mesh_objects(context), "Select at least one mesh object")

    def invoke(self, context, event):
        self.frame_start = context.scene.frame_current
        self.frame_end = max(context.scene.frame_end, self.frame_start + 1)
        return self.execute(context)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "source")
        if self.source != "ANIMATION":
            layout.prop(self, "angular_velocity")
            layout.prop(self, "linear_velocity")
        col = layout.column(align=True)
        col.prop(self, "frame_start")
        col.prop(self, "frame_end")
        layout.prop(self, "substeps")
        layout.prop(self, "method")

    def execute(self, context):
        scene = context.scene
        fps = scene.render.fps / scene.render.fps_base
        opts = spin.SpinOptions(self.frame_start, self.frame_end, fps, self.substeps, self.method.lower())
        vel = bake.Velocity(self.source, tuple(self.angular_velocity), tuple(self.linear_velocity))
        objects = mesh_objects(context)
        active = context.evaluated_depsgraph_get()
        plans, errors = bake.bake(scene, objects, vel, opts, lambda ob: scenes.depsgraph_for(ob, active))
        for e in errors:
            self.report({"ERROR"}, e)
        if errors:
            self.report({"ERROR"}, "Nothing was changed")
            return {"CANCELLED"}
        for p in plans:
            if p.notes:
                self.report({"INFO"}, f"{p.ob.name}: spins {'; '.join(p.notes)}")
        self.report({"INFO"}, f"Baked free spin of {_names(p.ob.name for p in plans)}: frames "
                              f"{opts.frame_start}-{opts.frame_end}, {opts.substeps} sub-steps, {opts.method}")
        return {"FINISHED"}


class ROTKIT_OT_spin_report(bpy.types.Operator):
    """Write a picture of the energy and angular-momentum drift of the four integration methods on the active """ \
        """object's baked free spin, and its polhode"""

    bl_idname = "object.rotkit_spin_report"
    bl_label = "Spin Report"
    bl_options = {"REGISTER"}

    filepath: StringProperty(name="File", subtype="FILE_PATH", default="")
    filter_glob: StringProperty(default="*.png", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        ob = context.active_object
        if ob is None or ob.type != "MESH":
            cls.poll_message_set("Make a mesh object active")
            return False
        if bake.recorded(ob) is None:
            cls.poll_message_set(f"{ob.name} has no baked free spin (Bake Free Spin first)")
            return False
        return True

    def invoke(self, context, event):
        if not self.filepath:
            self.filepath = bpy.path.clean_name(f"spin_report_{context.active_object.name}") + ".png"
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        ob = context.active_object
        if not self.filepath:
            self.report({"ERROR"}, "Choose a file to write the report to")
            return {"CANCELLED"}
        path = Path(bpy.path.abspath(self.filepath))
        if path.suffix.lower() != ".png":
            path = path.with_suffix(".png")
        if not path.parent.is_dir():
            self.report({"ERROR"}, f"{ob.name}: the folder {path.parent} does not exist")
            return {"CANCELLED"}
        body, omega0, opts = bake.recorded(ob)
        steps = (opts.frame_end - opts.frame_start) * opts.substeps
        try:
            drift = spin.drift(body, omega0, opts.dt, steps)
            plot.write_png(drift, path, title=f"{ob.name}: free spin, {spin.intermediate_axis_note(body, omega0)}")
        except (spin.SpinError, plot.PlotError) as err:
            self.report({"ERROR"}, f"{ob.name}: {err}")
            return {"CANCELLED"}
        worst = ", ".join(f"{m} {abs(drift.energy[m]).max():.1e}" for m in spin.METHODS)
        self.report({"INFO"}, f"{ob.name}: wrote {path} (largest relative energy drift: {worst})")
        return {"FINISHED"}


def menu(self, context):
    self.layout.separator()
    self.layout.operator(ROTKIT_OT_bake_free_spin.bl_idname)
    self.layout.operator(ROTKIT_OT_spin_report.bl_idname)


_classes = (ROTKIT_OT_bake_free_spin, ROTKIT_OT_spin_report)
_register, _unregister = bpy.utils.register_classes_factory(_classes)


def register():
    _register()
    bpy.types.VIEW3D_MT_object_animation.append(menu)


def unregister():
    bpy.types.VIEW3D_MT_object_animation.remove(menu)
    _unregister()
