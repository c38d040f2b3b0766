"""Mesh attributes in and out of Blender, in bulk: face corner UVs and face sizes, and float4
quaternion corner attributes (the QTangents' `_QTANGENT`).

Blender 4.2, 4.5 and 5.2 all have the QUATERNION attribute type (four float32 [w, x, y, z],
through `value`), but only from 4.3 on does the bundled glTF exporter write it (a VEC4 float
accessor); 4.2's exporter skips it and writes FLOAT_COLOR (four float32, through `color`, not
clamped). So the attribute is QUATERNION on 4.3 and later and FLOAT_COLOR on 4.2; readers take
either. There is no 4 x int16 attribute type (INT16_2D has two components, is missing in 4.2,
and the exporter skips it), hence the float attribute snapped to a quantizer's grid.
"""

import bpy
import numpy as np

FLOAT4_TYPES = {"QUATERNION": "value", "FLOAT_COLOR": "color"}  # data_type -> its foreach field


def quaternion_type() -> str:
    """The float4 attribute type this Blender's glTF exporter writes: QUATERNION from 4.3 on."""
    return "QUATERNION" if bpy.app.version >= (4, 3, 0) else "FLOAT_COLOR"


def corner_uvs(mesh) -> np.ndarray:
    """(L, 2) float64 UVs of the active UV map per face corner; ValueError without a UV map."""
    from .meshes import mesh_corner_uvs

    if len(mesh.uv_layers) == 0:
        raise ValueError("has no UV map (tangent frames come from a UV map's tangent space)")
    return mesh_corner_uvs(mesh).astype(np.float64)


def write_corner_quaternions(mesh, name: str, q: np.ndarray):
    """Stores (L, 4) [w, x, y, z] per face corner as a QUATERNION corner attribute `name`,
    replacing an attribute of that name of another type or domain."""
    q = np.ascontiguousarray(q, dtype=np.float32).reshape(-1)
    if len(q) != 4 * len(mesh.loops):
        raise ValueError(f"needs {len(mesh.loops)} quaternions (one per face corner), got {len(q) // 4}")
    kind = quaternion_type()
    attr = mesh.attributes.get(name)
    if attr is not None and (attr.data_type != kind or attr.domain != "CORNER"):
        mesh.attributes.remove(attr)
        attr = None
    if attr is None:
        attr = mesh.attributes.new(name, kind, "CORNER")
    attr.data.foreach_set(FLOAT4_TYPES[kind], q)
    mesh.update()


def read_corner_quaternions(mesh, name: str) -> np.ndarray:
    """(L, 4) float32 of the QUATERNION corner attribute `name`; ValueError naming what is wrong."""
    attr = mesh.attributes.get(name)
    if attr is None:
        raise ValueError(f"has no attribute '{name}' (Store Tangent Frames as Quaternions makes it)")
    if attr.data_type not in FLOAT4_TYPES or attr.domain != "CORNER":
        raise ValueError(f"has '{name}' as a {attr.data_type} {attr.domain} attribute, not a float4 (QUATERNION "
                         "or FLOAT_COLOR) per face corner")
    flat = np.empty(len(mesh.loops) * 4, dtype=np.float32)
    attr.data.foreach_get(FLOAT4_TYPES[attr.data_type], flat)
    return flat.reshape(-1, 4)


def has_corner_quaternions(mesh, name: str) -> bool:
    attr = mesh.attributes.get(name)
    return attr is not None and attr.data_type in FLOAT4_TYPES and attr.domain == "CORNER"
