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


def screw_matrix(axis, point, angle, displacement):
    """4x4 of rotating by angle about the line point + s axis, then sliding along it (numpy/SciPy only)."""
    axis = np.asarray(axis, dtype=float)
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    R = Rotation.from_rotvec(u * np.asarray(angle)[..., None]).as_matrix()
    p = np.asarray(point, dtype=float)
    t = p - np.einsum("...ij,...j->...i", R, p) + np.asarray(displacement)[..., None] * u
    M = np.zeros(R.shape[:-2] + (4, 4))
    M[..., :3, :3] = R
    M[..., :3, 3] = t
    M[..., 3, 3] = 1
    return M


def random_transforms(rng, n, scale=3.0):
    M = np.zeros((n, 4, 4))
    M[:, :3, :3] = Rotation.random(n, random_state=rng.integers(1 << 31)).as_matrix()
    M[:, :3, 3] = scale * rng.normal(size=(n, 3))
    M[:, 3, 3] = 1
    return M
