"""rotkit.mikktspace_tangents through the binding: on a planar sheet (z = 0, normals +Z) with an affine
UV map uv = A (x, y) + b every corner's MikkTSpace tangent is the direction of dp/du, A^-1 e1, and the
sign that of det A (closed form); shapes, dtypes and errors. Blender's calc_tangents is the oracle on
curved and real meshes (tests/blender/test_mikktspace.py)."""

import numpy as np
import pytest

import rotkit


def sheet(n, a, b, rng):
    """An n x n grid of quads on z = 0 (vertices jittered in the plane), flat normals +Z, UVs affine."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="xy")
    xy = np.stack([i, j], axis=-1).reshape(-1, 2).astype(np.float64)
    inner = (xy[:, 0] > 0) & (xy[:, 0] < n - 1) & (xy[:, 1] > 0) & (xy[:, 1] < n - 1)
    xy[inner] += rng.uniform(-0.2, 0.2, size=(int(inner.sum()), 2))
    pos = np.column_stack([xy, np.zeros(len(xy))]).astype(np.float32)
    cells = [(r, c) for r in range(n - 1) for c in range(n - 1)]
    quads = [(r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c) for r, c in cells]
    corner = np.array(quads, np.int32).ravel()
    uvs = (pos[corner, :2].astype(np.float64) @ np.asarray(a).T + b).astype(np.float32)
    normals = np.tile(np.float32([0, 0, 1]), (len(corner), 1))
    return pos, corner, np.full(len(quads), 4, np.int32), normals, uvs


def test_affine_uvs_give_the_closed_form_tangent_and_sign():
    rng = np.random.default_rng(3)
    for _ in range(10):
        a = rng.uniform(-2, 2, size=(2, 2))
        if abs(np.linalg.det(a)) < 0.2:
            continue
        pos, corner, sizes, normals, uvs = sheet(12, a, rng.uniform(-1, 1, 2), rng)
        t, s = rotkit.mikktspace_tangents(pos, corner, sizes, normals, uvs)
        assert t.dtype == np.float32 and t.shape == (len(corner), 3) and s.shape == (len(corner),)
        want = np.append(np.linalg.inv(a)[:, 0], 0.0)
        want /= np.linalg.norm(want)
        ang = np.arctan2(np.linalg.norm(np.cross(t, want), axis=1), t.astype(np.float64) @ want)
        assert ang.max() < 2e-5
        assert np.all(s == np.sign(np.linalg.det(a)))


def test_bad_input_is_a_clear_value_error():
    rng = np.random.default_rng(0)
    pos, corner, sizes, normals, uvs = sheet(3, np.eye(2), np.zeros(2), rng)
    with pytest.raises(ValueError, match="face 1 has 5 corners"):
        rotkit.mikktspace_tangents(pos, corner, np.int32([4, 5, 3, 4]), normals, uvs)
    with pytest.raises(ValueError, match="sum to 15 corners"):
        rotkit.mikktspace_tangents(pos, corner, np.int32([4, 4, 4, 3]), normals, uvs)
    bad = corner.copy()
    bad[2] = 99
    with pytest.raises(ValueError, match="corner 2 has vertex 99"):
        rotkit.mikktspace_tangents(pos, bad, sizes, normals, uvs)
    nan = uvs.copy()
    nan[5, 1] = np.nan
    with pytest.raises(ValueError, match="corner 5 has a NaN"):
        rotkit.mikktspace_tangents(pos, corner, sizes, normals, nan)
    with pytest.raises(ValueError, match="'positions' must have shape"):
        rotkit.mikktspace_tangents(pos[:, :2], corner, sizes, normals, uvs)
    with pytest.raises(ValueError, match="'corner_normals' must have shape"):
        rotkit.mikktspace_tangents(pos, corner, sizes, normals[:-1], uvs)
