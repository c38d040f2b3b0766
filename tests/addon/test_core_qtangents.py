"""core.qtangents on plain arrays (no Blender): degenerate UV faces, the fallbacks, the grids,
checked against SciPy's rotations and numpy formulas."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon.core import qtangents


def test_degenerate_uv_faces_are_zero_area_or_collinear_at_any_scale():
    sizes = np.array([3, 4, 4, 3, 3])
    uvs = np.array([
        [0, 0], [1, 0], [0, 1],  # a triangle: fine
        [0.5, 0.5], [0.5, 0.5], [0.5, 0.5], [0.5, 0.5],  # one point
        [0, 0], [0.1, 0.2], [0.2, 0.4], [0.3, 0.6],  # a line
        [0, 0], [1e-4, 0], [0, 1e-4],  # tiny but a real triangle (the test is relative)
        [0, 0], [1, 0], [2, 1e-9],  # a sliver, collinear to float32 precision
    ], dtype=np.float64)
    assert qtangents.degenerate_uv_faces(uvs, sizes).tolist() == [False, True, True, False, True]
    assert qtangents.degenerate_uv_faces(np.zeros((0, 2)), np.zeros(0, int)).shape == (0,)


def random_frames(rng, n):
    r = Rotation.random(n, random_state=rng).as_matrix()
    signs = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    return r[:, :, 0], r[:, :, 2], signs


@pytest.mark.parametrize("precision, bound", [("FLOAT", 6.2e-5), ("INT16", 1.23e-4), ("RGBA8", 1.58e-2),
                                              ("SMALLEST3", 4.94e-3)])
def test_encoded_frames_decode_within_their_bound(precision, bound):
    rng = np.random.default_rng(3)
    t, n, s = random_frames(rng, 3000)
    sizes = np.full(1000, 3)
    uvs = np.tile([[0, 0], [1, 0], [0, 1]], (1000, 1)).astype(float)
    enc = qtangents.encode_corners(t, n, s, sizes, uvs, precision)
    assert enc.quaternions.dtype == np.float32 and enc.problems() == []
    dt, db, dn, ds, valid = qtangents.decode(enc.quaternions)
    assert valid.all() and np.array_equal(ds, s)

    def ang(a, b):
        return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))

    assert ang(dt, t).max() <= bound + 1e-6 and ang(dn, n).max() <= bound + 1e-6
    assert ang(db, s[:, None] * np.cross(n, t)).max() <= 2 * bound + 1e-6
    if precision == "INT16":  # on the grid: k / 32767 in float32
        k = enc.quaternions.astype(np.float64) * 32767
        assert np.abs(k - np.round(k)).max() < 2e-3
    if precision == "RGBA8":
        k = (enc.quaternions.astype(np.float64) + 1) * 127.5
        assert np.abs(k - np.round(k)).max() < 1e-3


def test_fallbacks_never_nan_and_are_reported():
    t = np.array([[1, 0, 0], [np.nan, 0, 0], [0, 0, 1], [1, 0, 0], [0, 1, 0], [0, 0, 0]], float)
    n = np.array([[0, 0, 1], [0, 0, 1], [0, 0, 1], [0, np.inf, 0], [0, 0, 1], [0, 0, 1]], float)
    s = np.array([-1, -1, 1, -1, -1, 1], float)
    sizes = np.array([3, 3])
    uvs = np.array([[0, 0], [1, 0], [0, 1], [0, 0], [1, 1], [2, 2]], float)  # face 1 collinear
    enc = qtangents.encode_corners(t, n, s, sizes, uvs)
    q = enc.quaternions
    assert np.all(np.isfinite(q)) and np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-6)
    dt, _, dn, ds, _ = qtangents.decode(q)
    assert ds.tolist() == [-1, 1, 1, 1, 1, 1]  # fallbacks are right-handed
    assert np.allclose(dn[[0, 1, 2, 4, 5]], [0, 0, 1]) and np.allclose(dn[3], [0, 0, 1])  # inf normal: +Z
    assert np.allclose(np.einsum("ij,ij->i", dt, dn), 0, atol=1e-7)
    assert enc.degenerate_faces == 1 and enc.nonfinite_corners == 2 and enc.fallback_corners == 5
    text = " ".join(enc.problems())
    assert "1 face(s) with zero-area or collinear UVs" in text and "2 corner(s) with non-finite" in text
    with pytest.raises(ValueError, match="unknown precision"):
        qtangents.encode_corners(t, n, s, sizes, uvs, "HALF")


def test_zero_rows_decode_as_invalid():
    q = np.array([[0, 0, 0, 0], [np.nan, 0, 0, 1], [-0.5, 0.5, 0.5, 0.5]], np.float32)
    dt, _, dn, ds, valid = qtangents.decode(q)
    assert valid.tolist() == [False, False, True] and ds[2] == -1
    m = Rotation.from_quat([0.5, 0.5, 0.5, -0.5]).as_matrix()  # scipy orders [x, y, z, w]
    assert np.allclose(dt[2], m[:, 0]) and np.allclose(dn[2], m[:, 2])


def test_degenerate_faces_keep_the_tangent_their_vertex_shares_with_proper_faces():
    # Face 0 proper (vertices 0 1 2); face 1 collinear in UV (vertices 1 2 3). At vertex 1 face 1's
    # corner has face 0's tangent and sign (MikkTSpace shared it): kept. At vertex 2 the tangent is
    # face 0's but the sign is not; at vertex 3 there is no proper face: both get the fallback.
    t0 = np.array([0.6, 0.8, 0.0])
    t = np.array([t0, t0, [1, 0, 0], t0, t0, [0, 1, 0]], float)
    n = np.tile([0.0, 0.0, 1.0], (6, 1))
    s = np.array([-1, -1, -1, -1, 1, -1], float)
    sizes = np.array([3, 3])
    uvs = np.array([[0, 0], [1, 0], [0, 1], [0, 0], [1, 1], [2, 2]], float)
    verts = np.array([0, 1, 2, 1, 2, 3])
    enc = qtangents.encode_corners(t, n, s, sizes, uvs, vertex_indices=verts)
    dt, _, dn, ds, _ = qtangents.decode(enc.quaternions)
    ang = np.arctan2(np.linalg.norm(np.cross(dt[3], t0)), dt[3] @ t0)
    assert ang < 1e-6 and ds[3] == -1  # kept: Blender's tangent and handedness
    assert ds[4] == 1 and ds[5] == 1 and abs(dt[4] @ dn[4]) < 1e-7  # fallbacks: right-handed
    assert enc.shared_corners == 1 and enc.fallback_corners == 2 and enc.degenerate_faces == 1
    assert "1 of their corners keep the tangent MikkTSpace shares" in " ".join(enc.problems())
    without = qtangents.encode_corners(t, n, s, sizes, uvs)  # no vertex indices: every corner falls back
    assert without.shared_corners == 0 and without.fallback_corners == 3
