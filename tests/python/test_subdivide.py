import numpy as np
import pytest

import rotkit

CUBE_V = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
# Outward-facing quads of that cube (vertex index = 4x + 2y + z with 0/1 coordinates).
CUBE_F = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])


def test_counts_follow_catmull_clark():
    for level in range(4):
        v, q = rotkit.subdivide(CUBE_V, np.full(6, 4), CUBE_F.ravel(), level)
        faces = 6 * 4**level
        assert q.shape == (faces, 4)
        # Closed genus-0 quad mesh: V - E + F = 2 and E = 2F.
        assert len(v) == 2 + faces


def test_first_level_points_match_catmull_clark_rules():
    v, _ = rotkit.subdivide(CUBE_V, np.full(6, 4), CUBE_F.ravel(), 1)
    # Hand-derived for the cube: corners move to (5/9)(+-1), face points stay on the faces.
    corner = v[np.argmin(np.linalg.norm(v - [1, 1, 1], axis=1))]
    assert np.allclose(corner, [5 / 9] * 3)
    assert np.any(np.all(np.isclose(v, [1, 0, 0]), axis=1))
    # Edge points of the cube: average of endpoints and adjacent face points -> (3/4, 3/4, 0).
    assert np.any(np.all(np.isclose(v, [0.75, 0.75, 0]), axis=1))


def test_bad_topology_is_reported():
    with pytest.raises(ValueError, match="out of range"):
        rotkit.subdivide(CUBE_V, [4], [0, 1, 2, 99], 1)
    with pytest.raises(ValueError, match="face_sizes sum to 8 but there are 4 face indices"):
        rotkit.subdivide(CUBE_V, [4, 4], [0, 1, 2, 3], 1)
    with pytest.raises(ValueError, match="has 2 corners"):
        rotkit.subdivide(CUBE_V, [2], [0, 1], 1)
    with pytest.raises(ValueError, match="level must be in 0..8"):
        rotkit.subdivide(CUBE_V, [4], [0, 1, 3, 2], 9)


def test_crease_values_outside_blenders_range_are_refused():
    edges = np.array([[0, 1], [1, 3]])
    for bad, message in (([2.0, 0.5], r"must be within \[0, 1\].*got 2.0+ at index 0"),
                         ([0.5, -0.1], r"must be within \[0, 1\].*at index 1"),
                         ([np.nan, 0.5], r"'creases' contains NaN at index \(0,\)")):
        with pytest.raises(ValueError, match=message):
            rotkit.subdivide(CUBE_V, np.full(6, 4), CUBE_F.ravel(), 1, crease_edges=edges, creases=bad)
    v, _ = rotkit.subdivide(CUBE_V, np.full(6, 4), CUBE_F.ravel(), 1, crease_edges=edges, creases=[0.0, 1.0])
    assert np.all(np.isfinite(v))


@pytest.mark.parametrize("crease", [0.5, 0.6, 0.8])
def test_limit_points_with_semi_sharp_creases_lie_on_the_surface(crease):
    """limit=True puts every vertex on the limit surface also where a semi-sharp crease (Blender crease
    < 1: OpenSubdiv sharpness 10 c^2) has not decayed by the requested level. Reference: plain
    (not limit) refinement to level 8, which converges to the surface (level 7 is within 3e-3 of it
    at crease 0.8; an unfixed limit was 0.08-0.16 off)."""
    from scipy.spatial import cKDTree

    edges = np.array(sorted({tuple(sorted((f[k], f[(k + 1) % 4]))) for f in CUBE_F for k in range(4)}))
    creases = np.full(len(edges), crease)
    sizes = np.full(6, 4)
    fine, _ = rotkit.subdivide(CUBE_V, sizes, CUBE_F.ravel(), 8, crease_edges=edges, creases=creases)
    tree = cKDTree(fine)
    for level in (1, 2, 3):
        v, q = rotkit.subdivide(CUBE_V, sizes, CUBE_F.ravel(), level, crease_edges=edges, creases=creases, limit=True)
        assert len(v) == 2 + 6 * 4**level and q.shape == (6 * 4**level, 4)
        dist, _ = tree.query(v)
        assert dist.max() < 2e-3, (level, dist.max())
    # The same faces as without limit: only positions move.
    _, q_plain = rotkit.subdivide(CUBE_V, sizes, CUBE_F.ravel(), 2, crease_edges=edges, creases=creases)
    _, q_limit = rotkit.subdivide(CUBE_V, sizes, CUBE_F.ravel(), 2, crease_edges=edges, creases=creases, limit=True)
    assert np.array_equal(q_plain, q_limit)
