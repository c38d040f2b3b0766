import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit


def _R(q):
    return Rotation.from_quat(np.roll(q, -1)).as_matrix()


def test_recovers_a_known_frame_far_from_origin(rng):
    # A box-shaped cloud with sides 8 x 4 x 1, rotated and moved far away.
    local = rng.uniform(-0.5, 0.5, size=(20000, 3)) * [8.0, 4.0, 1.0]
    true_R = Rotation.from_euler("xyz", [0.3, -0.7, 1.1]).as_matrix()
    offset = np.array([1e5, -2e5, 3e4])
    pts = local @ true_R.T + offset
    r = rotkit.principal_axes(pts)
    assert np.allclose(r.center, pts.mean(axis=0), rtol=0, atol=1e-8)
    cov = np.cov(pts.T, bias=True)
    assert np.allclose(r.variances, np.linalg.eigh(cov)[0][::-1], rtol=1e-9)
    R = _R(r.orientation)
    # Axes agree with the true frame up to the sign of each axis.
    assert np.allclose(np.abs(np.sum(R * true_R, axis=0)), 1.0, atol=1e-3)
    assert np.linalg.det(R) > 0
    # The box: in the frame, the points span box_size and are centred on box_center.
    proj = (pts - r.box_center) @ R
    assert np.allclose(proj.max(axis=0) - proj.min(axis=0), r.box_size, rtol=0, atol=1e-8)
    assert np.allclose(proj.max(axis=0), r.box_size / 2, rtol=0, atol=1e-8)


def test_weights_equal_repeated_points(rng):
    pts = rng.normal(size=(50, 3))
    w = rng.integers(1, 4, size=50)
    a = rotkit.principal_axes(pts, w.astype(float))
    b = rotkit.principal_axes(np.repeat(pts, w, axis=0))
    assert np.allclose(a.center, b.center, rtol=0, atol=1e-13)
    assert np.allclose(a.variances, b.variances, rtol=1e-12, atol=0)


@pytest.mark.parametrize(
    "points, weights, message",
    [
        (np.zeros((0, 3)), None, "'points' is empty"),
        (np.zeros((4, 2)), None, r"'points' must have shape \(n, 3\), got \(4, 2\)"),
        (np.zeros((2, 4, 3)), None, r"'points' must have shape \(n, 3\)"),
        (np.array([[0, 0, np.nan]]), None, r"'points' contains NaN at index \(0, 2\)"),
        (np.zeros((3, 3)), np.zeros(2), r"'weights' must have shape \(3,\)"),
        (np.zeros((3, 3)), np.array([1.0, -1.0, 1.0]), "negative value at 1"),
        (np.zeros((3, 3)), np.zeros(3), "sums to zero"),
    ],
)
def test_bad_input(points, weights, message):
    with pytest.raises(ValueError, match=message):
        rotkit.principal_axes(points, weights)


# Degenerate clouds (issue 19): which axes the points do not determine. The oracle is numpy's
# covariance: an axis pair is undefined exactly when turning the frame within that pair keeps the
# covariance diagonal (the points fit every such frame equally well).


def _turned(local, rng):
    R = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
    return local @ R.T + rng.uniform(-50, 50, size=3), R


def _regular_polygon(k):
    t = 2 * np.pi * np.arange(k) / k
    return np.stack([np.cos(t), np.sin(t), np.zeros(k)], axis=1)


def _corners(sx, sy, sz):
    return np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)], dtype=float)


SHAPES = {
    # name: (points in their own frame, defined (long, medium, short), dimension)
    "two points": (np.array([[-1.0, 0, 0], [2.0, 0, 0]]), (True, False, False), 1),
    "collinear": (np.array([[0.0, 0, 0], [0.5, 0, 0], [3.0, 0, 0], [-7.0, 0, 0], [1.1, 0, 0]]),
                  (True, False, False), 1),
    "rectangle": (_corners(2, 1, 0)[::2], (True, True, True), 2),
    "square": (_corners(1, 1, 0)[::2], (False, False, True), 2),
    "hexagon": (_regular_polygon(6), (False, False, True), 2),
    "triangle": (_regular_polygon(3), (False, False, True), 2),
    "scalene triangle": (np.array([[0.0, 0, 0], [3.0, 0, 0], [0.4, 1.0, 0]]), (True, True, True), 2),
    "square rod": (_corners(4, 1, 1), (True, False, False), 3),
    "slab": (_corners(4, 4, 1), (False, False, True), 3),
    "cube": (_corners(1, 1, 1), (False, False, False), 3),
    "tetrahedron": (np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]), (False, False, False), 3),
    "box": (_corners(2, 1, 0.5), (True, True, True), 3),
}


def _stays_diagonal(C, R, axis):
    """Whether turning frame R about its column `axis` (by an arbitrary angle) keeps R^T C R diagonal."""
    turn = Rotation.from_rotvec(0.7 * np.eye(3)[axis]).as_matrix()
    D = (R @ turn).T @ C @ (R @ turn)
    return np.abs(D - np.diag(np.diag(D))).max() <= 1e-9 * np.abs(C).max()


@pytest.mark.parametrize("name", SHAPES)
def test_degenerate_clouds_say_which_axes_are_undefined(rng, name):
    local, want_defined, want_dim = SHAPES[name]
    pts, true_R = _turned(local, rng)
    r = rotkit.principal_axes(pts)
    assert r.defined == want_defined and all(type(x) is bool for x in r.defined), r
    assert r.dimension == want_dim
    # numpy's covariance: the variances, and that the frame diagonalizes it
    C = np.cov(pts.T, bias=True)
    assert np.allclose(r.variances, np.linalg.eigvalsh(C)[::-1], rtol=0, atol=1e-12 * np.trace(C))
    R = _R(r.orientation)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-14) and np.linalg.det(R) > 0
    D = R.T @ C @ R
    assert np.abs(D - np.diag(np.diag(D))).max() <= 1e-12 * np.trace(C)
    # An axis is undefined iff a turn about another axis keeps the covariance diagonal.
    free = [_stays_diagonal(C, R, a) for a in range(3)]  # turning about a mixes the other two
    undefined_by_numpy = [any(free[b] for b in range(3) if b != a) for a in range(3)]
    assert [not d for d in r.defined] == undefined_by_numpy, (free, r)
    # A defined axis is numpy's eigenvector (unique up to sign there); the box still spans the points.
    vectors = np.linalg.eigh(C)[1][:, ::-1]
    for a in range(3):
        if r.defined[a]:
            assert abs(R[:, a] @ vectors[:, a]) == pytest.approx(1.0, abs=1e-9), a
    if name != "scalene triangle":  # the others are built in their principal frame: turned by true_R
        for a in range(3):
            if r.defined[a]:
                assert abs(R[:, a] @ true_R[:, a]) == pytest.approx(1.0, abs=1e-9), a
    proj = (pts - r.box_center) @ R
    assert np.allclose(proj.max(axis=0) - proj.min(axis=0), r.box_size, rtol=0, atol=1e-9)


def test_random_coplanar_cloud_has_every_axis_and_the_normal_as_short_axis(rng):
    local = rng.normal(size=(500, 3)) * [3.0, 1.0, 0.0]
    pts, true_R = _turned(local, rng)
    r = rotkit.principal_axes(pts)
    assert r.dimension == 2 and all(r.defined)
    assert abs(_R(r.orientation)[:, 2] @ true_R[:, 2]) == pytest.approx(1.0, abs=1e-12)
    assert r.box_size[2] <= 1e-12
    generic = rotkit.principal_axes(rng.normal(size=(100, 3)) * [3.0, 2.0, 1.0])
    assert generic.dimension == 3 and all(generic.defined)


def test_tolerance_decides_near_ties(rng):
    pts, _ = _turned(_corners(4, 1, 0.999), rng)  # variances 16, 1, 0.998
    assert all(rotkit.principal_axes(pts).defined)
    assert rotkit.principal_axes(pts, tol=1e-3).defined == (True, False, False)
    # float32 noise in a symmetric mesh (a cube's vertices rounded to float32 after a turn) stays
    # under the default tolerance: no axis is claimed from rounding errors.
    cube32, _ = _turned(_corners(1, 1, 1), rng)
    assert not any(rotkit.principal_axes(cube32.astype(np.float32).astype(float)).defined)
    with pytest.raises(ValueError, match=r"'tol' must be in \[0, 1\)"):
        rotkit.principal_axes(pts, tol=1.0)
    with pytest.raises(TypeError):
        rotkit.principal_axes(pts, None, 1e-3)  # keyword-only


@pytest.mark.parametrize(
    "points, weights, message",
    [
        ([[1.0, 2.0, 3.0]], None, "a single point: no axis is defined"),
        ([[1.0, 2.0, 3.0]] * 4, None, "all 4 points are at the same position: no axis is defined"),
        ([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [5.0, 0, 0]], [1.0, 2.0, 0.0],
         "all 2 points of positive weight are at the same position"),
        ([[1.0, 2.0, 3.0], [5.0, 0, 0]], [0.0, 1.0], "only one point has a positive weight"),
    ],
)
def test_no_axis_at_all_is_an_error_naming_the_case(points, weights, message):
    with pytest.raises(ValueError, match=f"principal_axes: {message}"):
        rotkit.principal_axes(np.array(points), None if weights is None else np.array(weights))
