"""Operator "Bake Overlay to Geometry": the overlay's current lines as real
meshes of thin tubes with emissive materials (one per line color), for renders."""

import bpy
import numpy as np
from bpy.props import FloatProperty, IntProperty

import rotkit

from ...blender import materials, meshes
from ...core.overlay import LAYERS
from . import cache as overlay_cache

COLLECTION = "Rotation Overlay Bake"
BAKED = "rotkit_overlay_bake"  # custom property marking baked objects (the overlay skips them)


def emission_material(rgba) -> bpy.types.Material:
    """The shared emissive material of one line color (created once per color)."""
    r, g, b, _ = (float(c) for c in rgba)
    name = f"RotKit Overlay {round(r * 255):02X}{round(g * 255):02X}{round(b * 255):02X}"
    mat = bpy.data.materials.get(name)
    if mat is not None:
        return mat
    mat = materials.new_material(name)
    mat.diffuse_color = (r, g, b, 1.0)
    nodes = mat.node_tree.nodes
    nodes.clear()
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (r, g, b, 1.0)
    emission.inputs["Strength"].default_value = 2.0
    out = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(emission.outputs["Emission"], out.inputs["Surface"])
    return mat


class ROTKIT_OT_bake_overlay(bpy.types.Operator):
    """Turn the overlay's current layers into mesh objects (thin emissive tubes) for renders and screenshots"""

    bl_idname = "object.rotkit_bake_overlay"
    bl_label = "Bake Overlay to Geometry"
    bl_options = {"REGISTER", "UNDO"}

    radius: FloatProperty(name="Radius", default=0.01, min=1e-5, soft_max=0.1, subtype="DISTANCE")
    sides: IntProperty(name="Sides", default=6, min=3, max=32)

    @classmethod
    def poll(cls, context):
        if context.scene is None or not context.scene.rotkit_overlay.enabled:
            cls.poll_message_set("Turn on the Rotation overlay first")
            return False
        if context.mode != "OBJECT":
            cls.poll_message_set("Switch to Object Mode")
            return False
        return True

    def execute(self, context):
        scene = context.scene
        overlay_cache.refresh(scene, context.evaluated_depsgraph_get())
        by_layer = {}
        for (_, layer), entry in overlay_cache.CACHE.entries.items():
            if len(entry.positions):
                by_layer.setdefault(layer, []).append(entry)
        if not by_layer:
            self.report({"WARNING"}, "The overlay draws nothing: turn on a layer with something to show")
            return {"CANCELLED"}
        collection = bpy.data.collections.get(COLLECTION)
        if collection is None:
            collection = bpy.data.collections.new(COLLECTION)
        if collection.name not in scene.collection.children:
            scene.collection.children.link(collection)
        segments = 0
        made = []
        for layer in LAYERS:
            if layer not in by_layer:
                continue
            positions = np.concatenate([e.positions for e in by_layer[layer]])
            colors = np.concatenate([e.colors for e in by_layer[layer]])[0::2]  # one color per segment
            verts, quads = rotkit.line_tubes(positions, radius=self.radius, sides=self.sides)
            palette, slot = np.unique(colors, axis=0, return_inverse=True)
            name = f"Overlay {layer.replace('_', ' ').title()}"
            mesh = meshes.mesh_from_quads(name, verts, quads, np.repeat(slot.ravel(), self.sides))
            for rgba in palette:
                mesh.materials.append(emission_material(rgba))
            ob = bpy.data.objects.new(name, mesh)
            ob[BAKED] = True
            collection.objects.link(ob)
            made.append(ob.name)
            segments += len(colors)
        self.report({"INFO"}, f"Baked {segments} overlay line{'s' if segments != 1 else ''} into {len(made)} "
                              f"object{'s' if len(made) != 1 else ''}: {', '.join(made)}")
        return {"FINISHED"}


_classes = (ROTKIT_OT_bake_overlay,)


register, unregister = bpy.utils.register_classes_factory(_classes)
