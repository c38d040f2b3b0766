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


# A square pyramid: one quad and four triangles (valence-3 base corners, a valence-4 apex), outward.
PYRAMID_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], dtype=float)
PYRAMID_F = [[0, 3, 2, 1], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]


def _catmull_clark(V, faces):
    """One level of Catmull-Clark in float64, written out from the rules (closed manifold cage):
    face points are the faces' centroids; an edge point is the mean of the edge's ends and its two
    face points; a vertex of valence n moves to (F + 2 R + (n - 3) V) / n (F: mean of its face
    points, R: mean of its edges' midpoints). Returns (points, quads (corner, edge, face, edge))."""
    V = np.asarray(V, dtype=float)
    face_pts = np.array([V[f].mean(axis=0) for f in faces])
    edge_faces = {}
    for fi, f in enumerate(faces):
        for a, b in zip(f, f[1:] + f[:1], strict=True):
            edge_faces.setdefault((min(a, b), max(a, b)), []).append(fi)
    edge_id = {e: i for i, e in enumerate(edge_faces)}
    edge_pts = np.array([(V[a] + V[b] + face_pts[fs].sum(axis=0)) / 4 for (a, b), fs in edge_faces.items()])
    around_f = [[] for _ in V]
    mids = [[] for _ in V]
    for fi, f in enumerate(faces):
        for a in f:
            around_f[a].append(fi)
    for a, b in edge_faces:
        mids[a].append((V[a] + V[b]) / 2)
        mids[b].append((V[a] + V[b]) / 2)
    moved = np.array([(face_pts[fs].mean(axis=0) + 2 * np.mean(m, axis=0) + (len(m) - 3) * V[i]) / len(m)
                      for i, (fs, m) in enumerate(zip(around_f, mids, strict=True))])
    nv, nf = len(V), len(faces)
    edge = {e: nv + nf + i for e, i in edge_id.items()}
    quads = [[a, edge[min(a, b), max(a, b)], nv + fi, edge[min(p, a), max(p, a)]]
             for fi, f in enumerate(faces) for p, a, b in zip(f[-1:] + f[:-1], f, f[1:] + f[:1], strict=True)]
    return np.vstack([moved, face_pts, edge_pts]), quads


def _limit_points(V, quads):
    """Catmull-Clark limit positions of the vertices of a closed, consistently oriented quad mesh:
    (n^2 V + 4 sum(edge neighbours) + sum(diagonal neighbours)) / (n (n + 5)) at valence n."""
    q = np.asarray(quads)
    n = np.bincount(q.ravel(), minlength=len(V))[:, None].astype(float)
    edges, diagonals = np.zeros_like(V), np.zeros_like(V)
    np.add.at(edges, q, V[np.roll(q, -1, axis=1)])  # each directed edge once: each neighbour once
    np.add.at(diagonals, q, V[np.roll(q, -2, axis=1)])
    return (n * n * V + 4 * edges + diagonals) / (n * (n + 5))


def _canonical(quads):
    """Quads as a set, each rotated to start at its smallest index (orientation kept)."""
    return {tuple(np.roll(q, -int(np.argmin(q)))) for q in np.asarray(quads)}


@pytest.mark.parametrize("offset", [0.0, 1e4, 1e6])
@pytest.mark.parametrize("limit", [False, True])
def test_positions_are_double_accurate_far_from_the_origin(offset, limit):
    """Against a float64 Catmull-Clark written out here (and its limit masks for limit=True):
    the same points to double rounding of the coordinates (a few 1e-16 relative), the same quads.
    Float weights in the refinement were ~4e-8 of the distance from the origin off (0.04 at 10^6)."""
    from scipy.spatial import cKDTree

    for V, faces in ((CUBE_V / 2, CUBE_F.tolist()), (PYRAMID_V, PYRAMID_F)):
        V = V + offset
        sizes, indices = [len(f) for f in faces], np.concatenate(faces)
        ref, ref_faces = V, faces
        for level in (1, 2, 3):
            ref, ref_faces = _catmull_clark(ref, ref_faces)
            expected = _limit_points(ref, ref_faces) if limit else ref
            got, quads = rotkit.subdivide(V, sizes, indices, level, limit=limit)
            assert got.shape == expected.shape
            dist, nearest = cKDTree(expected).query(got)
            assert dist.max() <= 4e-15 * (1.0 + offset), (level, dist.max())
            assert len(set(nearest)) == len(expected)  # one to one
            assert _canonical(nearest[quads]) == _canonical(ref_faces), level


def test_level_zero_is_the_cage_and_refuses_faces_that_are_not_quads():
    """Level 0 returns the cage itself, which the quads-only result can hold only if every face is a
    quad; it used to drop the other faces silently (a pyramid kept 1 of its 5, a tetrahedron none)."""
    v, q = rotkit.subdivide(CUBE_V, np.full(6, 4), CUBE_F.ravel(), 0)
    assert np.array_equal(v, CUBE_V) and np.array_equal(q, CUBE_F)
    sizes, indices = [len(f) for f in PYRAMID_F], np.concatenate(PYRAMID_F)
    for limit in (False, True):
        with pytest.raises(ValueError, match=r"level 0 returns the cage's faces as quads, but face 1 has 3 corners"):
            rotkit.subdivide(PYRAMID_V, sizes, indices, 0, limit=limit)
    tetrahedron = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    with pytest.raises(ValueError, match=r"face 0 has 3 corners; use level >= 1"):
        rotkit.subdivide(tetrahedron, np.full(4, 3), [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3], 0)
    # Level 1 refines every face into quads: 4 of the base quad, 3 of each triangle.
    _, q = rotkit.subdivide(PYRAMID_V, sizes, indices, 1)
    assert q.shape == (4 + 4 * 3, 4)
