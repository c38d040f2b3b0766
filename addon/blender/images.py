"""Blender boundary for images and UV-space mesh data: pixels as numpy arrays and back, a mesh's
loop triangles and corner UVs. Pixel arrays are (height, width, channels) float32 with row 0 at
the bottom (v = 0), Blender's own order."""

import numpy as np


def image_pixels(image) -> np.ndarray:
    """The image's pixels, (height, width, channels) float32 (one foreach_get)."""
    width, height = image.size
    channels = image.channels
    if width == 0 or height == 0:
        raise ValueError(f"image '{image.name}' has no pixels (size {width} x {height}; is its file missing?)")
    buf = np.empty(width * height * channels, dtype=np.float32)
    image.pixels.foreach_get(buf)
    return buf.reshape(height, width, channels)


def new_data_image(name: str, width: int, height: int, *, texel: str):
    """A new RGBA image for data (colour space Non-Color, alpha channel-packed, so no colour
    management or premultiplication touches the values). texel: 'RGBA8' (a byte buffer),
    'HALF' (float, saved as half float) or 'FLOAT' (float32)."""
    import bpy

    image = bpy.data.images.new(name, width, height, alpha=True, float_buffer=texel != "RGBA8", is_data=True)
    image.colorspace_settings.name = "Non-Color"
    image.alpha_mode = "CHANNEL_PACKED"
    if texel == "HALF":
        image.use_half_precision = True
    return image


def set_image_pixels(image, pixels: np.ndarray) -> None:
    """Writes (height, width, 4) float pixels into an RGBA image of that size (one foreach_set) and
    marks it changed; packs it so it is saved with the .blend."""
    width, height = image.size
    if pixels.shape != (height, width, image.channels):
        raise ValueError(f"image '{image.name}' is {width} x {height} x {image.channels}, pixels are {pixels.shape}")
    image.pixels.foreach_set(np.ascontiguousarray(pixels, dtype=np.float32).ravel())
    image.update()
    image.pack()


def loop_triangle_corners(mesh) -> np.ndarray:
    """(F, 3) int32 face-corner (loop) indices of the mesh's loop triangles."""
    mesh.calc_loop_triangles()
    tris = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", tris)
    return tris.reshape(-1, 3)


def corner_uvs(mesh, uv_map: str | None = None) -> np.ndarray:
    """(L, 2) float64 texture coordinates per face corner from the named (else the active) UV map."""
    from .meshes import mesh_corner_uvs

    if len(mesh.uv_layers) == 0:
        raise ValueError("has no UV map")
    return mesh_corner_uvs(mesh, uv_map).astype(np.float64)
