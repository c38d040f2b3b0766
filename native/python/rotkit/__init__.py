"""Rotation Toolkit core: rotation math on numpy arrays, no Blender needed.

Conventions (docs/conventions.md): Hamilton quaternions [w, x, y, z], active
rotations of column vectors (v' = R v), right-handed, radians; dual quaternions
[rw, rx, ry, rz, dw, dx, dy, dz] with dual = 1/2 (0, t) real; matrices row-major.
Every function takes float32 or float64 arrays with any leading batch shape
and returns float64.
"""

from rotkit._native import (
    OPENSUBDIV_VERSION,
    PrincipalAxes,
    diagonalize,
    principal_axes,
    subdivide,
)
from rotkit._native import (
    MassProperties,
    MeshDiagnostics,
    MeshError,
    convex_hull,
    mass_properties,
    mesh_diagnostics,
)

__version__ = "0.1.0"

__all__ = [
    "OPENSUBDIV_VERSION",
    "PrincipalAxes",
    "diagonalize",
    "principal_axes",
    "subdivide",
    "MassProperties",
    "MeshDiagnostics",
    "MeshError",
    "convex_hull",
    "mass_properties",
    "mesh_diagnostics",
]
