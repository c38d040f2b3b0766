"""Limit-surface frames: derivatives against central finite differences of the
OpenSubdiv limit positions; positions against Far's uniform refinement."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

import rotkit

CUBE_V = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float) * [
    1.0,
    0.7,
    0.4,
]
CUBE_F = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])


def _cage():
    return CUBE_V, np.full(6, 4), CUBE_F.ravel()


def test_counts_and_frames():
    fr = rotkit.limit_surface_frames(*_cage(), density=3)
    assert fr["positions"].shape == (6 * 9, 3)
    assert np.array_equal(np.bincount(fr["faces"]), np.full(6, 9))
    n = fr["normals"]
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    assert np.allclose(np.sum(n * fr["du"], axis=1), 0.0, atol=1e-9)
    assert np.allclose(
        n, np.cross(fr["du"], fr["dv"]) / np.linalg.norm(np.cross(fr["du"], fr["dv"]), axis=1)[:, None]
    )
    # Outward on a convex closed cage.
    assert np.all(np.sum(n * fr["positions"], axis=1) > 0)


@pytest.mark.parametrize("approx_level", [3, 6])
def test_derivatives_match_central_differences(approx_level):
    fr = rotkit.limit_surface_frames(*_cage(), density=4, approx_level=approx_level)
    h = 1e-5
    faces, uv = fr["faces"], fr["uv"]
    du_fd = (
        rotkit.limit_surface_evaluate(*_cage(), faces, uv + [h, 0], approx_level=approx_level)[0]
        - rotkit.limit_surface_evaluate(*_cage(), faces, uv - [h, 0], approx_level=approx_level)[0]
    ) / (2 * h)
    dv_fd = (
        rotkit.limit_surface_evaluate(*_cage(), faces, uv + [0, h], approx_level=approx_level)[0]
        - rotkit.limit_surface_evaluate(*_cage(), faces, uv - [0, h], approx_level=approx_level)[0]
    ) / (2 * h)
    scale = np.linalg.norm(fr["du"], axis=1).max()
    # Cell centers 1/8 from the valence-3 corners are outside the Gregory patches from level 3 on.
    assert np.abs(du_fd - fr["du"]).max() < 1e-6 * scale
    assert np.abs(dv_fd - fr["dv"]).max() < 1e-6 * scale
    p, du, _ = rotkit.limit_surface_evaluate(*_cage(), faces, uv, approx_level=approx_level)
    assert np.array_equal(p, fr["positions"]) and np.array_equal(du, fr["du"])


def test_positions_converge_with_uniform_refinement():
    fr = rotkit.limit_surface_frames(*_cage(), density=4)
    errors = []
    for level in (2, 4, 6):
        verts, _ = rotkit.subdivide(*_cage(), level)
        errors.append(cKDTree(verts).query(fr["positions"])[0].max())
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.01


def test_bad_input():
    with pytest.raises(ValueError, match="density must be in 1..64"):
        rotkit.limit_surface_frames(*_cage(), density=0)
    with pytest.raises(ValueError, match="out of range"):
        rotkit.limit_surface_frames(CUBE_V, [4], [0, 1, 2, 99])
    with pytest.raises(ValueError, match="face 6 is out of range"):
        rotkit.limit_surface_evaluate(*_cage(), [6], [[0.5, 0.5]])
    with pytest.raises(ValueError, match="'uv' must have shape"):
        rotkit.limit_surface_evaluate(*_cage(), [0, 1], [[0.5, 0.5]])
