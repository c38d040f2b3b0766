"""Several meshes as one rigid body: their mass properties combined, and the checks that say where
that sum is not the solid the user means (closed pieces that overlap count their common volume
twice; a mesh of several shells).

Each piece is measured on its own (rotkit.mass_properties, in one common frame: world space), so
an inside-out piece is flipped as itself instead of becoming a cavity of the others; the body is
the sum: mass and first moments add, inertias add about the body's center of mass (parallel axes).
That is exact for pieces that do not overlap, and what MuJoCo does for the mesh geoms of one body.

Overlap check (overlaps()): for each pair of closed pieces whose bounding boxes intersect, points
sampled on a regular grid in the boxes' intersection are tested against both convex hulls (cheap,
a necessary condition) and those left against both solids by their winding number (inside = 1,
outside = 0, for a closed mesh of any shape). The common volume is
estimated as the fraction of points inside both times the box volume. What it can miss: an overlap
thinner than the grid spacing (about (box volume / samples)^(1/3)), and pieces that only touch,
which are no overlap (a point exactly on both surfaces counts half).
"""

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

import rotkit

GRID = 24  # samples per side of a pair's common box (24^3 = 13824 points)
MIN_SHARE = 1e-3  # an estimated common volume below this share of the smaller piece is not reported


@dataclass
class Piece:
    """One closed or open mesh of the body, in the body's frame: vertices (V, 3) float64, triangles
    (T, 3) int, and its rotkit.mass_properties result (there)."""

    name: str
    vertices: np.ndarray
    triangles: np.ndarray
    result: object


@dataclass
class Body:
    """Combined mass properties, with the attribute names of rotkit.MassProperties (so the feature
    stores it like one), the piece names and the warnings."""

    volume: float
    area: float
    mass: float
    center_of_mass: np.ndarray  # (3,)
    inertia: np.ndarray  # (3, 3) about center_of_mass
    principal_moments: np.ndarray  # (3,) descending
    principal_orientation: np.ndarray  # (4,) [w, x, y, z], w >= 0: column i of its matrix is moment i's axis
    box_size: np.ndarray  # (3,) the solid box with the same mass and principal moments
    box_clamped: bool
    diagnostics: object  # summed counts, the fields of rotkit.MeshDiagnostics that core.inertia.summary reads
    pieces: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


def combine(pieces) -> Body:
    """The body made of `pieces` (Piece, all in one frame). Raises ValueError for no piece or a zero
    total mass."""
    if not pieces:
        raise ValueError("no piece to combine")
    masses = np.array([p.result.mass for p in pieces], dtype=np.float64)
    total = float(masses.sum())
    if not total > 0.0:
        raise ValueError("the pieces have no mass")
    centers = np.array([p.result.center_of_mass for p in pieces], dtype=np.float64)
    com = (masses[:, None] * centers).sum(axis=0) / total
    inertia = np.zeros((3, 3))
    for m, c, p in zip(masses, centers, pieces, strict=True):
        d = c - com
        inertia += np.asarray(p.result.inertia, dtype=np.float64) + m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    inertia = 0.5 * (inertia + inertia.T)
    q, moments = rotkit.diagonalize(inertia)
    box, clamped = box_of(total, moments)
    d = [p.result.diagnostics for p in pieces]
    diagnostics = SimpleNamespace(
        num_triangles=sum(x.num_triangles for x in d), closed=all(x.closed for x in d),
        boundary_edges=sum(x.boundary_edges for x in d), misoriented_edges=sum(x.misoriented_edges for x in d),
        nonmanifold_edges=sum(x.nonmanifold_edges for x in d), inverted=any(x.inverted for x in d),
        degenerate_triangles=sum(x.degenerate_triangles for x in d))
    return Body(volume=float(sum(p.result.volume for p in pieces)), area=float(sum(p.result.area for p in pieces)),
                mass=total, center_of_mass=com, inertia=inertia, principal_moments=np.asarray(moments),
                principal_orientation=np.asarray(q), box_size=box, box_clamped=clamped, diagnostics=diagnostics,
                pieces=[p.name for p in pieces])


def box_of(mass: float, moments) -> tuple[np.ndarray, bool]:
    """Full sides of the solid box with this mass and principal moments, s_i^2 = 6/m (I_j + I_k - I_i);
    a side whose square is negative beyond rounding is 0 and flagged (no solid has such moments)."""
    i = np.asarray(moments, dtype=np.float64)
    sq = 6.0 / mass * (i.sum() - 2.0 * i)
    tol = 1e-12 * 6.0 / mass * abs(i).sum()
    return np.sqrt(np.maximum(sq, 0.0)), bool(np.any(sq < -tol))


def shells(triangles, num_vertices: int) -> np.ndarray:
    """(V,) label of each vertex's shell (edge-connected triangles), labels 0..n-1 in order of first
    vertex; vertices in no triangle get their own labels."""
    labels = np.arange(num_vertices)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    if len(t):
        while True:  # label propagation: each triangle takes its corners' smallest label
            low = labels[t].min(axis=1)
            new = labels.copy()
            np.minimum.at(new, t.ravel(), np.repeat(low, 3))
            new = new[new]  # jump to the label's own label (pointer jumping: few rounds)
            if np.array_equal(new, labels):
                break
            labels = new
    _, dense = np.unique(labels, return_inverse=True)
    return dense


def split_shells(vertices, triangles) -> list[tuple[np.ndarray, np.ndarray]]:
    """The mesh's shells as separate meshes [(vertices (v, 3), triangles (t, 3))] (only vertices of
    triangles), in order of their first vertex."""
    v = np.asarray(vertices, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    if not len(t):
        return []
    label = shells(t, len(v))[t[:, 0]]
    out = []
    for s in np.unique(label):
        tri = t[label == s]
        used, local = np.unique(tri, return_inverse=True)
        out.append((v[used], local.reshape(-1, 3)))
    return out


def winding_numbers(points, vertices, triangles, chunk=4096) -> np.ndarray:
    """(N,) generalized winding numbers of points about the closed, outward (or inward: negative)
    mesh: 1 inside, 0 outside (the sum of the triangles' signed solid angles over 4 pi)."""
    p = np.asarray(points, dtype=np.float64)
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(triangles, dtype=np.int64)]  # (T, 3, 3)
    out = np.empty(len(p))
    step = max(1, chunk * 64 // max(len(tri), 1))
    for s in range(0, len(p), step):
        r = tri[None, :, :, :] - p[s:s + step, None, None, :]  # (n, T, 3, 3)
        a, b, c = r[:, :, 0], r[:, :, 1], r[:, :, 2]
        la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
        det = np.einsum("ntk,ntk->nt", a, np.cross(b, c))
        den = la * lb * lc + np.einsum("ntk,ntk->nt", a, b) * lc + np.einsum("ntk,ntk->nt", b, c) * la \
            + np.einsum("ntk,ntk->nt", c, a) * lb
        out[s:s + step] = np.arctan2(det, den).sum(axis=1) / (2.0 * np.pi)
    return out


def _hull_planes(vertices):
    """(normals (F, 3), offsets (F,)) of the outward faces of the vertices' convex hull (inside:
    n . x <= d, with a margin of rounding), or None when they span no solid."""
    v = np.asarray(vertices, dtype=np.float64)
    try:
        tri = rotkit.convex_hull(v)
    except ValueError:
        return None
    a, b, c = v[tri[:, 0]], v[tri[:, 1]], v[tri[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    size = float(np.ptp(v, axis=0).max())
    return n, np.einsum("ij,ij->i", n, a) + 1e-9 * size


def _in_hull(points, planes) -> np.ndarray:
    """(N,) whether each point is inside the hull (all True without planes: no test)."""
    if planes is None:
        return np.ones(len(points), dtype=bool)
    n, d = planes
    return np.all(points @ n.T <= d, axis=1)


def overlaps(pieces, grid=GRID, min_share=MIN_SHARE) -> list[tuple[str, str, float, float]]:
    """[(name a, name b, estimated common volume, its share of the smaller piece)] for the pairs of
    closed pieces (Piece; their result's diagnostics.closed) whose solids overlap, by sampled
    winding-number tests on a grid x grid x grid lattice in their common bounding box (see the
    module's note for what it can miss)."""
    closed = [p for p in pieces if p.result.diagnostics.closed and len(p.triangles)]
    boxes = [(p.vertices.min(axis=0), p.vertices.max(axis=0)) for p in closed]
    hulls = [_hull_planes(p.vertices) for p in closed]
    found = []
    for i in range(len(closed)):
        for j in range(i + 1, len(closed)):
            lo = np.maximum(boxes[i][0], boxes[j][0])
            hi = np.minimum(boxes[i][1], boxes[j][1])
            if np.any(hi <= lo):
                continue
            axes = [lo[k] + (np.arange(grid) + 0.5) * (hi[k] - lo[k]) / grid for k in range(3)]
            pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
            a, b = closed[i], closed[j]
            # A point inside both solids is inside both convex hulls: a cheap test first, the
            # winding numbers only for the points it leaves.
            inside = _in_hull(pts, hulls[i]) & _in_hull(pts, hulls[j])
            if inside.any():
                inside[inside] = np.abs(winding_numbers(pts[inside], a.vertices, a.triangles)) > 0.5
            if inside.any():
                inside[inside] = np.abs(winding_numbers(pts[inside], b.vertices, b.triangles)) > 0.5
            if not inside.any():
                continue
            common = float(inside.mean() * np.prod(hi - lo))
            smaller = min(abs(a.result.volume), abs(b.result.volume))
            if smaller > 0.0 and common / smaller >= min_share:
                found.append((a.name, b.name, common, common / smaller))
    return found
