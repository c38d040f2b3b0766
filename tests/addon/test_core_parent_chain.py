"""core.parent_chain without Blender: against numpy's inverse and SciPy's rotations. (Against
Blender's own Matrix.decompose / LocRotScale and frame_set: tests/blender/test_parent_chain.py.)"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon.core import parent_chain


def random_affines(rng, n):
    m = np.zeros((n, 4, 4))
    m[:, :3, :3] = rng.normal(size=(n, 3, 3))
    m[:, :3, 3] = rng.normal(size=(n, 3))
    m[:, 3, 3] = 1.0
    return m


def test_affine_inverse_is_numpys():
    rng = np.random.default_rng(1)
    m = random_affines(rng, 200)
    assert np.abs(parent_chain.affine_inverse(m) - np.linalg.inv(m)).max() < 1e-9


def test_affine_inverse_refuses_a_singular_matrix():
    m = random_affines(np.random.default_rng(2), 3)
    m[1, :3, 2] = 0.0  # a zero scale on one axis
    with pytest.raises(ValueError, match="singular"):
        parent_chain.affine_inverse(m)


def test_local_matrices_are_t_r_s():
    rng = np.random.default_rng(3)
    loc, scale = rng.normal(size=(3, 50)), rng.uniform(-2, 2, size=(3, 50))
    r = Rotation.random(50, random_state=4)
    q = r.as_quat()[:, [3, 0, 1, 2]]  # SciPy's [x, y, z, w] -> [w, x, y, z]
    m = parent_chain.local_matrices(loc, q, scale)
    want = np.zeros((50, 4, 4))
    want[:, :3, :3] = r.as_matrix() @ (np.eye(3) * scale.T[:, None, :])
    want[:, :3, 3], want[:, 3, 3] = loc.T, 1.0
    assert np.abs(m - want).max() < 1e-12


def test_decompose_recovers_rotation_and_scale_of_unsheared_matrices():
    rng = np.random.default_rng(5)
    loc, scale = rng.normal(size=(3, 100)), rng.uniform(0.2, 3, size=(3, 100))
    scale[:, ::4] *= -1.0  # mirrored: Blender gives all axes negated and another rotation
    r = Rotation.random(100, random_state=6)
    m = parent_chain.local_matrices(loc, r.as_quat()[:, [3, 0, 1, 2]], scale)
    t, q, s = parent_chain.decompose(m)
    assert np.abs(t - loc).max() < 1e-12
    assert np.all(q[:, 0] >= 0.0) and np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-12
    back = parent_chain.local_matrices(t, q, s)  # whatever the split, the same matrix
    assert np.abs(back - m).max() < 1e-9
    plain = np.prod(np.sign(scale), axis=0) > 0
    assert np.abs(s[:, plain] - np.abs(scale[:, plain])).max() < 1e-12
    assert np.all(s[:, ~plain] < 0)


def test_normalized_quats_as_blender_normalizes():
    q = parent_chain.normalized_quats([[0.0, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0]])
    assert np.array_equal(q[0], [0.0, 1.0, 0.0, 0.0]) and np.allclose(q[1], [1, 0, 0, 0]) and np.allclose(q[2], 0.5)
