"""convex_hull is combinatorial: scaling the points must not change the hull. Oracle: qhull (SciPy) on the
unscaled points (qhull itself overflows from ~1e77)."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

import rotkit


@pytest.mark.parametrize("scale", [1e-300, 2.0**-1000, 1e-100, 1e-90, 1.0, 1e77, 1e100, 2.0**1000, 1e300])
def test_hull_does_not_depend_on_scale(scale):
    # Below ~1e-80 the old code's normals underflowed (only the starting tetrahedron came out), above ~1e77
    # they overflowed ("all points are coplanar").
    pts = np.random.default_rng(5).standard_normal((200, 3))
    qh = ConvexHull(pts)
    hull = rotkit.convex_hull(pts * scale)
    assert sorted(map(tuple, np.sort(hull, axis=1))) == sorted(map(tuple, np.sort(qh.simplices, axis=1)))
    # Outward: each triangle's normal agrees with the normal of qhull's facet on the same corners.
    facet = {tuple(sorted(s)): eq[:3] for s, eq in zip(qh.simplices, qh.equations, strict=True)}
    tri = pts[hull]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert all(np.dot(n, facet[tuple(sorted(t))]) > 0 for n, t in zip(normals, hull, strict=True))


@pytest.mark.parametrize("scale", [2.0**-1000, 2.0**1000])
def test_hull_does_not_depend_on_scale_far_from_origin(scale):
    # Power-of-two scales keep the moved points exact, so qhull of the unscaled ones is the truth.
    pts = np.random.default_rng(6).standard_normal((300, 3)) * [3.0, 1.0, 0.5] + [1e4, -3e3, 5e2]
    hull = rotkit.convex_hull(pts * scale)
    assert sorted(map(tuple, np.sort(hull, axis=1))) == sorted(map(tuple, np.sort(ConvexHull(pts).simplices, axis=1)))
