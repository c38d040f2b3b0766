"""Quaternion tangent frames (QTangents) of face corners, on plain arrays: the stored attribute's
name and precisions, degenerate UV faces, the encoding with its fallbacks, and the decoding.

The frames come from Blender's tangent space (per face corner: tangent, bitangent sign, normal);
rotkit.qtangent_encode packs each into a unit quaternion [w, x, y, z] whose rotation has the
columns (T, N x T, N), with the handedness in the sign of w (docs/qtangent.md). The attribute
holds float32 quaternions; a precision other than FLOAT snaps them to a quantized format's grid
(snap), so an engine can pack them into that format without a further rounding.
"""

import numpy as np

import rotkit

# The corner attribute's name: glTF's exporter writes attributes whose names start with "_" as
# custom vertex attributes (Export > Data > Mesh > Attributes, export_attributes=True).
ATTRIBUTE = "_QTANGENT"

# name -> (rotkit quantizer format or None, label, description)
PRECISIONS = {
    "FLOAT": (None, "Float", "The float32 quaternion as encoded"),
    "INT16": ("int16", "Int16 Grid", "Snapped to 4 x int16 (round(32767 c)): packs into SHORT normalized exactly"),
    "RGBA8": ("rgba8", "RGBA8 Grid", "Snapped to 4 x 8-bit unorm (an orientation-map texel): 0.9 degrees"),
    "SMALLEST3": ("smallest3_1010102", "Smallest Three Grid",
                  "Snapped to 10-10-10-2 smallest three (32 bits; the handedness stays in the sign of w here, "
                  "the packed format does not carry it)"),
}

# Relative UV area below which a face's UV polygon counts as degenerate (zero area or collinear):
# |area| <= UV_DEGENERATE * perimeter^2. float32 UVs carry ~6e-8 relative precision.
UV_DEGENERATE = 1e-6


def degenerate_uv_faces(uvs: np.ndarray, face_sizes: np.ndarray) -> np.ndarray:
    """(F,) bool: faces whose UV polygon has (nearly) zero area: all corners on one point or on a line.

    uvs: (L, 2) per corner, faces' corners consecutive in face order; face_sizes: (F,) corners each.
    """
    uvs = np.asarray(uvs, dtype=np.float64)
    sizes = np.asarray(face_sizes, dtype=np.int64)
    if len(sizes) == 0:
        return np.zeros(0, dtype=bool)
    start = np.cumsum(sizes) - sizes
    nxt = np.arange(len(uvs)) + 1
    ends = start + sizes  # a face's last corner wraps to its first
    nxt[ends - 1] = start
    a, b = uvs, uvs[nxt]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    edge = np.linalg.norm(b - a, axis=1)
    area = 0.5 * np.abs(np.add.reduceat(cross, start))
    perimeter = np.add.reduceat(edge, start)
    return area <= UV_DEGENERATE * perimeter**2


class Encoded:
    """The corners' quaternions (L, 4) float32 and what needed a fallback."""

    __slots__ = ("degenerate_faces", "fallback_corners", "nonfinite_corners", "quaternions", "shared_corners")

    def __init__(self, quaternions, degenerate_faces, fallback_corners, nonfinite_corners, shared_corners=0):
        self.quaternions = quaternions
        self.degenerate_faces = degenerate_faces  # faces with zero-area or collinear UVs
        self.fallback_corners = fallback_corners  # corners given the fallback frame
        self.nonfinite_corners = nonfinite_corners  # corners whose input had NaN or inf
        self.shared_corners = shared_corners  # corners of degenerate faces keeping a neighbour's tangent

    def problems(self) -> list[str]:
        """What the store should report (empty when every frame came from the UV map)."""
        out = []
        if self.degenerate_faces:
            line = f"{self.degenerate_faces} face(s) with zero-area or collinear UVs (no tangent direction)"
            if self.shared_corners:
                line += (f"; {self.shared_corners} of their corners keep the tangent MikkTSpace shares with "
                         "the neighbouring faces at their vertex")
            out.append(line)
        if self.nonfinite_corners:
            out.append(f"{self.nonfinite_corners} corner(s) with non-finite tangents or normals")
        if self.fallback_corners:
            out.append(f"{self.fallback_corners} corner(s) got the fallback frame (tangent perpendicular to the "
                       "normal, right-handed)")
        return out


# A degenerate face's corner keeps its tangent when a corner of a proper face at the same vertex has
# the same sign and a tangent within this angle (rad) of it: MikkTSpace gave it that neighbour's.
SHARED_TANGENT = 1e-4


def shared_tangents(tangents, signs, vertex_indices, degenerate, usable) -> np.ndarray:
    """(L,) bool: the corners flagged in `degenerate` whose tangent and sign equal (within
    SHARED_TANGENT) those of some corner at the same vertex that is neither degenerate nor unusable:
    MikkTSpace gives a face without a UV direction the tangent of the vertex's other faces, which is a
    real tangent direction (continuous with them, and what engines and glTF's TANGENT get)."""
    out = np.zeros(len(tangents), dtype=bool)
    cand = np.flatnonzero(degenerate & usable)
    good = np.flatnonzero(~degenerate & usable)
    if len(cand) == 0 or len(good) == 0:
        return out
    vidx = np.asarray(vertex_indices, dtype=np.int64).reshape(-1)
    good = good[np.argsort(vidx[good], kind="stable")]
    gv = vidx[good]
    lo = np.searchsorted(gv, vidx[cand], "left")
    hi = np.searchsorted(gv, vidx[cand], "right")
    count = hi - lo
    pair_c = np.repeat(cand, count)  # every (degenerate corner, proper corner at its vertex) pair
    offset = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    pair_g = good[np.repeat(lo, count) + offset]
    a, b = tangents[pair_c], tangents[pair_g]
    ang = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
    match = (ang <= SHARED_TANGENT) & (signs[pair_c] == signs[pair_g])
    out[pair_c[match]] = True
    return out


def encode_corners(tangents, normals, signs, face_sizes, uvs, precision="FLOAT", vertex_indices=None) -> Encoded:
    """QTangents of face corners: (L, 3) tangents and normals, (L,) bitangent signs (Blender's),
    (F,) face sizes and (L, 2) UVs (to find degenerate UV faces), snapped to `precision`.

    Corners of faces with degenerate UVs (no tangent direction) get the fallback frame: the normal
    kept (+Z if it is zero too), the tangent rotkit's unit vector perpendicular to it, right-handed
    (sign +1) -- except, when `vertex_indices` (L,) are given, the corners whose tangent MikkTSpace
    took from a proper face at the same vertex (shared_tangents): they keep it. Corners with
    non-finite or zero input get the fallback frame too. The result is never NaN.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"unknown precision {precision!r} (one of {', '.join(PRECISIONS)})")
    t = np.array(tangents, dtype=np.float64).reshape(-1, 3)
    n = np.array(normals, dtype=np.float64).reshape(-1, 3)
    s = np.where(np.asarray(signs, dtype=np.float64).reshape(-1) < 0, -1.0, 1.0)
    bad_t = ~np.all(np.isfinite(t), axis=1)
    bad_n = ~np.all(np.isfinite(n), axis=1)
    t[bad_t | bad_n] = 0.0  # a frame with a broken input: the fallback
    n[bad_n] = 0.0
    faces = degenerate_uv_faces(uvs, face_sizes)
    on_degenerate = np.repeat(faces, np.asarray(face_sizes, dtype=np.int64))
    shared = np.zeros(len(t), dtype=bool)
    if vertex_indices is not None and on_degenerate.any():
        tn = np.linalg.norm(t, axis=1)
        nn = np.linalg.norm(n, axis=1)
        usable = (tn > 0.5) & (nn > 0.5)  # (unit vectors from Blender; zero ones are not tangents)
        usable &= np.linalg.norm(np.cross(t, n), axis=1) > 0.5 * np.maximum(tn * nn, 1e-300)  # not along N
        shared = shared_tangents(t, s, vertex_indices, on_degenerate, usable)
        on_degenerate &= ~shared
    t[on_degenerate] = 0.0
    s[on_degenerate | bad_t | bad_n] = 1.0
    q, mask = rotkit.qtangent_encode(t, n, s, return_degenerate=True)
    q = snap(q, precision)
    return Encoded(q.astype(np.float32), int(faces.sum()), int(np.count_nonzero(mask)),
                   int(np.count_nonzero(bad_t | bad_n)), int(np.count_nonzero(shared)))


def snap(q, precision):
    """q (L, 4) on the grid of `precision`'s quantizer: INT16 codes / 32767 and RGBA8 2 code / 255 - 1
    (what an engine packs back into the format exactly: round(32767 v), round(127.5 (v + 1))), not
    renormalized (|q| is 1 within the grid's step; decoding divides by it); SMALLEST3 the unit
    quaternion its code decodes to, with the sign of w kept (the format does not store it)."""
    fmt = PRECISIONS[precision][0]
    if fmt is None:
        return q
    codes = rotkit.qtangent_quantize(q, fmt)
    if fmt == "int16":
        return np.maximum(codes.astype(np.float64) / 32767.0, -1.0)
    if fmt == "rgba8":
        return codes.astype(np.float64) * (2.0 / 255.0) - 1.0
    return rotkit.qtangent_dequantize(codes, fmt, signs=np.where(q[..., 0] < 0, -1.0, 1.0))


def decode(quaternions):
    """(tangents, bitangents, normals, signs, valid) of stored QTangents (L, 4): unit T and N,
    B = sign N x T. Rows that hold no rotation (zero, e.g. corners added after the store, or
    non-finite) decode as the identity frame and are False in `valid`."""
    q = np.array(quaternions, dtype=np.float64).reshape(-1, 4)
    valid = np.all(np.isfinite(q), axis=1) & (np.einsum("ij,ij->i", q, q) > 1e-12)
    q[~valid] = (1.0, 0.0, 0.0, 0.0)
    t, n, s = rotkit.qtangent_decode(q)
    return t, s[:, None] * np.cross(n, t), n, s, valid
