"""Rotation Toolkit core: rotation math on numpy arrays, no Blender needed.

Conventions (docs/conventions.md): Hamilton quaternions [w, x, y, z], active
rotations of column vectors (v' = R v), right-handed, radians; dual quaternions
[rw, rx, ry, rz, dw, dx, dy, dz] with dual = 1/2 (0, t) real; matrices row-major.
Every function takes float32 or float64 arrays with any leading batch shape
and returns float64.
"""

from rotkit._native import (
    DEFAULT_AXIS_COLORS,
    DEFAULT_LEFT_HANDED_COLORS,
    OPENSUBDIV_VERSION,
    PrincipalAxes,
    angular_velocity_lines,
    box_lines,
    diagonalize,
    limit_surface_evaluate,
    limit_surface_frames,
    line_tubes,
    principal_axes,
    subdivide,
    tangent_frame_lines,
    triad_lines,
    triad_lines_from_quats,
)

__version__ = "0.1.0"

__all__ = [
    "OPENSUBDIV_VERSION",
    "PrincipalAxes",
    "diagonalize",
    "principal_axes",
    "subdivide",
    "DEFAULT_AXIS_COLORS",
    "DEFAULT_LEFT_HANDED_COLORS",
    "angular_velocity_lines",
    "box_lines",
    "limit_surface_evaluate",
    "limit_surface_frames",
    "line_tubes",
    "tangent_frame_lines",
    "triad_lines",
    "triad_lines_from_quats",
]
