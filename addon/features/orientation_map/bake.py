"""Bake Orientation Map for one object: Blender data through the boundary, the texels from core
(rotkit's rasterizer), the image written back. The one implementation the operator (and scripts)
call; times each phase."""

import time

import numpy as np

from ...blender import images, meshes
from ...core import orientation_map as om


def read_mesh(ob, depsgraph):
    """The evaluated mesh of ob as bake input: (uvs, tangents, normals, signs, triangles, uv map
    name), object space; ValueError naming the problem (no UV map, n-gons, no faces)."""
    evaluated = ob.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        if len(mesh.polygons) == 0:
            raise ValueError("has no faces to bake")
        frames = meshes.mesh_corner_tangents_native(mesh)  # raises for no UV map / n-gons / NaN
        uv_map = mesh.uv_layers.active.name
        uvs = images.corner_uvs(mesh, uv_map)
        triangles = images.loop_triangle_corners(mesh)
    finally:
        evaluated.to_mesh_clear()
    return uvs, frames["tangents"], frames["normals"], frames["bitangent_signs"], triangles, uv_map


def bake_object(ob, depsgraph, settings: om.BakeSettings, *, normal_map=None, image_name=None, progress=None):
    """Bake ob's orientation map into an image (made, or the same-named one of the same size and
    kind reused). Returns (image, BakeResult, times in seconds per phase). Raises ValueError before
    touching any data block when the input is unusable. progress(step) is called after each phase."""
    om.check_settings(settings)
    times = {}
    t0 = time.perf_counter()
    uvs, tangents, normals, signs, triangles, uv_map = read_mesh(ob, depsgraph)
    nmap = images.image_pixels(normal_map) if normal_map is not None else None
    times["read"] = time.perf_counter() - t0
    if progress:
        progress(1)
    t0 = time.perf_counter()
    result = om.bake(uvs, tangents, normals, signs, triangles, settings, normal_map=nmap)
    times["rasterize"] = time.perf_counter() - t0
    if progress:
        progress(2)
    t0 = time.perf_counter()
    image = _target_image(image_name or om.image_name(ob.name, settings), settings)
    images.set_image_pixels(image, result.pixels)
    image.use_fake_user = True  # kept by a save before any material uses it (Blender drops images nobody uses)
    for key, value in om.metadata(settings, uv_map, normal_map.name if normal_map else None).items():
        image[key] = value
    times["write"] = time.perf_counter() - t0
    if progress:
        progress(3)
    return image, result, times


def _target_image(name, settings):
    import bpy

    image = bpy.data.images.get(name)
    float_buffer = settings.texel != "RGBA8"
    if (image is not None and image.library is None and tuple(image.size) == (settings.width, settings.height)
            and image.is_float == float_buffer and image.channels == 4):
        image.use_half_precision = settings.texel == "HALF"
        return image
    return images.new_data_image(name, settings.width, settings.height, texel=settings.texel)


def coverage_summary(result) -> str:
    margin = int(np.sum((result.coverage > 0) & (result.coverage != 255)))
    return f"{100 * result.covered_fraction:.1f}% of texels inside UV islands, {margin} margin texels"
