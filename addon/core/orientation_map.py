"""Orientation maps (no Blender): what a bake stores and how an image says what it holds.

A texel holds the QTangent q = [w, x, y, z] of the surface frame (rotkit.qtangent_encode:
columns T, B, N; w < 0 for mirrored frames) as RGBA = (x, y, z, w) / 2 + 1/2 (docs/orientation_map.md).
The image's name ends in the encoding (e.g. `Disc_orientation_object_rgba8`) and its custom
properties state it in full (`metadata()`), so a pipeline reading the image knows what it holds.
"""

from dataclasses import dataclass, field

import numpy as np

import rotkit

SPACES = ("OBJECT", "TANGENT")
TEXELS = ("RGBA8", "HALF", "FLOAT")

# The custom-property keys an orientation-map image carries.
ENCODING_KEY = "rotkit_orientation_map"
ENCODING = "qtangent_xyzw_unorm"  # RGBA = (x, y, z, w) / 2 + 1/2 of the QTangent [w, x, y, z]


@dataclass
class BakeSettings:
    width: int = 1024
    height: int = 1024
    margin: int = 16
    space: str = "OBJECT"  # SPACES
    texel: str = "RGBA8"  # TEXELS


@dataclass
class BakeResult:
    pixels: np.ndarray  # (height, width, 4) float32, what the image holds
    coverage: np.ndarray  # (height, width) uint8, as rotkit.orientation_map_bake
    zero_area_triangles: int
    warnings: list[str] = field(default_factory=list)

    @property
    def covered_fraction(self) -> float:
        return float(np.mean(self.coverage == 0))


def image_name(object_name: str, settings: BakeSettings) -> str:
    """The default image name: object, 'orientation', space, texel format."""
    return f"{object_name}_orientation_{settings.space.lower()}_{settings.texel.lower()}"


def metadata(settings: BakeSettings, uv_map: str, normal_map: str | None) -> dict:
    """The custom properties that state the encoding of an orientation-map image."""
    return {
        ENCODING_KEY: ENCODING,
        "rotkit_layout": "RGBA = (x, y, z, w) / 2 + 1/2 of q = [w, x, y, z]; R(q) columns (T, N x T, N); "
                         "w < 0: mirrored (B = -N x T)",
        "rotkit_space": settings.space,
        "rotkit_texel": settings.texel,
        "rotkit_uv_map": uv_map,
        "rotkit_normal_map": normal_map or "",
        "rotkit_margin": settings.margin,
    }


def check_settings(settings: BakeSettings) -> None:
    """ValueError naming the first setting out of range."""
    if settings.space not in SPACES:
        raise ValueError(f"space must be one of {SPACES}, got {settings.space!r}")
    if settings.texel not in TEXELS:
        raise ValueError(f"texel format must be one of {TEXELS}, got {settings.texel!r}")
    for side in ("width", "height"):
        v = getattr(settings, side)
        if not 1 <= v <= 16384:
            raise ValueError(f"image {side} must be 1..16384, got {v}")
    if not 0 <= settings.margin <= 254:
        raise ValueError(f"margin must be 0..254, got {settings.margin}")


def bake(uvs, tangents, normals, signs, triangles, settings: BakeSettings, normal_map=None) -> BakeResult:
    """The texels of an orientation map (rotkit.orientation_map_bake) as the image stores them: for
    'HALF' rounded to float16 (what a half-float file keeps), for 'RGBA8' the 8-bit codes / 255."""
    check_settings(settings)
    if len(triangles) == 0:
        raise ValueError("has no faces to bake")
    pixels, coverage, zero = rotkit.orientation_map_bake(
        uvs, tangents, normals, signs, triangles, settings.width, settings.height, margin=settings.margin,
        space=settings.space.lower(), encoding="rgba8" if settings.texel == "RGBA8" else "float",
        normal_map=normal_map)
    if settings.texel == "HALF":
        pixels = pixels.astype(np.float16).astype(np.float32)
    result = BakeResult(pixels, coverage, int(zero))
    if zero:
        result.warnings.append(f"{zero} of {len(triangles)} triangles have zero UV area and were not drawn")
    if not (coverage == 0).any():
        result.warnings.append("no texel centre lies inside a UV triangle (UVs outside 0..1, or islands too small)")
    return result
