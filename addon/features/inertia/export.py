"""Operator: Export Inertia (JSON, or the <inertial> blocks of URDF or MJCF, in object frames)."""

import bpy
from bpy.props import EnumProperty, StringProperty
from bpy_extras.io_utils import ExportHelper

from ...core.exporters import EXPORTERS
from . import measure, store
from .operators import with_results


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
        if not with_results(context):
            cls.poll_message_set("Select a mesh with computed mass properties (Compute Mass Properties)")
            return False
        return True

    def check(self, context):
        # The file browser's extension follows the format (.json, .urdf, .xml).
        self.filename_ext = EXPORTERS[self.format][1]
        return ExportHelper.check(self, context)

    def execute(self, context):
        objects = with_results(context)
        depsgraph = context.evaluated_depsgraph_get()
        for ob in objects:
            stale = measure.stale_reason(ob, depsgraph)
            if stale:
                self.report({"WARNING"}, f"{ob.name}: {stale} (exported as stored)")
            why = store.unscaled_note(ob)
            if why and self.format != "JSON":
                self.report({"WARNING"}, f"{ob.name}: {why}")
        writer, _ = EXPORTERS[self.format]
        text = writer(store.export_entries(objects))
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


_classes = (ROTKIT_OT_export_inertia,)


register, unregister = bpy.utils.register_classes_factory(_classes)
