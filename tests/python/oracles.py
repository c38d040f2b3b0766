"""Conversions to the independent oracles' layouts (written out, never via rotkit)."""

import numpy as np
from scipy.spatial.transform import Rotation


def scipy_rot(q):
    """rotkit [w, x, y, z] -> SciPy Rotation (SciPy is scalar-last [x, y, z, w])."""
    return Rotation.from_quat(np.roll(np.asarray(q, dtype=float), -1, axis=-1))


def wxyz(rot):
    """SciPy Rotation -> [w, x, y, z]."""
    return np.roll(rot.as_quat(), 1, axis=-1)


def random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def quat_dist(a, b):
    """Largest component difference up to the q ~ -q ambiguity, per row."""
    return np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))


def hamilton(a, b):
    """Hamilton product of [w, x, y, z] arrays, written out (oracle for tests)."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )
