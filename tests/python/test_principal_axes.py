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
