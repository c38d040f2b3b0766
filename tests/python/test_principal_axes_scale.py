"""principal_axes far from the origin and at extreme scales. Oracles: an exactly known cloud (math.fsum of exact
products) and numpy on the unscaled cloud."""

import math

import numpy as np
import pytest
from oracles import scipy_rot
from scipy.spatial.transform import Rotation

import rotkit


@pytest.mark.parametrize("weight_scale", [None, 1.0, 1e300, 1e-310])
def test_center_and_variances_far_from_origin(weight_scale):
    # 10^5 points at 1e8 with a spread of 1e-3. Deviations on the grid of doubles there (2^-26), in +/- pairs
    # about a center on that grid: the points are exact, their (weighted) mean is the center exactly and the
    # covariance a correctly rounded sum of exact products. The old plain sum of raw coordinates put the
    # center 70 ulp off and the variances 3e-7 off; huge weights overflowed it, subnormal ones lost digits.
    rng = np.random.default_rng(3)
    grid = 2.0**-26
    v = np.round(rng.standard_normal((50000, 3)) * [3e-3, 2e-3, 1e-3] / grid) * grid
    center = np.array([1e8, -1e8, 1e8 + 0.5])
    pts = np.r_[center + v, center - v]
    w = np.tile(rng.integers(1, 4, size=len(v)).astype(float), 2)
    if weight_scale is None:
        w[:] = 1.0
    order = rng.permutation(len(pts))
    r = rotkit.principal_axes(pts[order], None if weight_scale is None else (w * weight_scale)[order])
    assert np.all(np.abs(r.center - center) <= np.spacing(1e8))
    half = w[: len(v)]
    cov = np.array([[math.fsum(half * v[:, a] * v[:, b]) for b in range(3)] for a in range(3)]) / math.fsum(half)
    truth = np.linalg.eigvalsh(cov)[::-1]
    assert np.allclose(r.variances, truth, rtol=1e-12, atol=0)


def _cloud():
    """A box-shaped cloud, sides 8 x 4 x 1, rotated and moved, and its frame and box by numpy."""
    rng = np.random.default_rng(8)
    R = Rotation.from_euler("xyz", [0.3, -0.7, 1.1]).as_matrix()
    pts = rng.uniform(-0.5, 0.5, size=(2000, 3)) * [8.0, 4.0, 1.0] @ R.T + [1.0, -2.0, 0.5]
    center = np.array([math.fsum(pts[:, k]) for k in range(3)]) / len(pts)
    ev, axes = np.linalg.eigh(np.cov((pts - center).T, bias=True))
    ev, axes = ev[::-1], axes[:, ::-1]
    proj = (pts - center) @ axes
    lo, hi = proj.min(axis=0), proj.max(axis=0)
    return pts, center, ev, axes, hi - lo, center + axes @ ((lo + hi) / 2)


@pytest.mark.parametrize("scale", [1e-300, 2.0**-1000, 1e-200, 1e-160, 1.0, 1e155, 1e160, 1e200, 2.0**1000, 1e300])
def test_frame_and_box_do_not_depend_on_scale(scale):
    # The covariance of the raw deviations overflowed from ~1e154 (variances [inf, nan, nan], orientation and
    # box NaN) and underflowed below ~1e-154 (an arbitrary frame).
    pts, center, ev, axes, size, box_center = _cloud()
    r = rotkit.principal_axes(pts * scale)
    assert np.all(np.isfinite(r.orientation))
    R = scipy_rot(r.orientation).as_matrix()
    assert np.allclose(np.abs(np.sum(R * axes, axis=0)), 1.0, rtol=0, atol=1e-12)
    assert np.allclose(r.center / scale, center, rtol=0, atol=1e-13)
    assert np.allclose(r.box_size / scale, size, rtol=1e-12, atol=0)
    assert np.allclose(r.box_center / scale, box_center, rtol=0, atol=1e-12)
    # The variances are length^2: inf where that is beyond the doubles, never NaN.
    with np.errstate(over="ignore", under="ignore"):
        expected = ev * scale * scale
    assert np.allclose(r.variances, expected, rtol=1e-12, atol=1e-320)
