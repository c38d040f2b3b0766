"""Summation at 10^7 triangles, far from the origin: a polyhedral torus whose volume is exact.

The solid: a square cross-section (side s, radial span [R - s/2, R + s/2]) swept
along an N-gon; each of its N pieces is a prism over a planar trapezoid, so
V = N s (r2^2 - r1^2) sin(2 pi / N) / 2 exactly. 8 triangles per piece.
"""

import numpy as np

import rotkit


def square_torus(n, R=2.0, s=0.5, offset=(1.0e3, -2.0e3, 5.0e2)):
    theta = np.arange(n) * (2.0 * np.pi / n)
    r1, r2 = R - s / 2, R + s / 2
    corners = np.array([[r1, -s / 2], [r2, -s / 2], [r2, s / 2], [r1, s / 2]])  # (radius, z), counter-clockwise
    c, si = np.cos(theta), np.sin(theta)
    V = np.empty((n, 4, 3))
    V[:, :, 0] = corners[None, :, 0] * c[:, None]
    V[:, :, 1] = corners[None, :, 0] * si[:, None]
    V[:, :, 2] = corners[None, :, 1]
    V = V.reshape(-1, 3) + np.asarray(offset)
    i = np.arange(n)[:, None]
    j = (np.arange(n)[:, None] + 1) % n
    quads = []
    for k in range(4):
        a, b = 4 * i + k, 4 * i + (k + 1) % 4
        a2, b2 = 4 * j + k, 4 * j + (k + 1) % 4
        quads.append(np.hstack([a, a2, b2, b]))
    Q = np.concatenate(quads).astype(np.int32)
    T = np.concatenate([Q[:, [0, 1, 2]], Q[:, [0, 2, 3]]])
    volume = n * s * (r2**2 - r1**2) * np.sin(2 * np.pi / n) / 2
    return V, T, volume


def test_ten_million_triangles_far_from_the_origin():
    V, T, exact = square_torus(1_250_000)
    assert len(T) == 10_000_000
    r = rotkit.mass_properties(V, T)
    d = r.diagnostics
    assert d.closed and not d.inverted and d.boundary_edges == 0
    assert abs(r.volume - exact) / exact < 1e-11
    # The center of mass is the torus center (offset), by symmetry.
    assert np.allclose(r.center_of_mass, [1.0e3, -2.0e3, 5.0e2], rtol=0, atol=1e-9)
