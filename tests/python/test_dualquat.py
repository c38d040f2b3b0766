import numpy as np
import pytest
import pytransform3d.transformations as pt
from oracles import quat_dist, random_quats, random_transforms

import rotkit


def test_layout_matches_pytransform3d(rng):
    # pytransform3d: (pw, px, py, pz, qw, qx, qy, qz), real then dual, both w-first,
    # dual = 1/2 t real: the same layout as rotkit, checked here rather than assumed.
    q, t = random_quats(rng, 2000), rng.normal(size=(2000, 3))
    got = rotkit.dq_from_transform(q, t)
    ref = np.array([pt.dual_quaternion_from_pq(np.r_[tt, qq]) for tt, qq in zip(t, q, strict=False)])
    assert np.max(np.abs(got - ref)) < 1e-15 * 4
    q2, t2 = rotkit.transform_from_dq(got)
    assert np.max(np.abs(q2 - q)) < 1e-15 and np.max(np.abs(t2 - t)) < 1e-14


def test_matrix_round_trip_against_pytransform3d(rng):
    M = random_transforms(rng, 2000)
    dq = rotkit.dq_from_matrix(M)
    ref = np.array([pt.dual_quaternion_from_transform(m) for m in M])
    assert np.max(quat_dist(dq, ref)) < 1e-14
    assert np.max(np.abs(rotkit.matrix_from_dq(dq) - M)) < 1e-14
    assert np.all(dq[:, 0] >= 0)


def test_mul_is_matrix_product_and_conj_inverts(rng):
    A, B = random_transforms(rng, 1000), random_transforms(rng, 1000)
    a, b = rotkit.dq_from_matrix(A), rotkit.dq_from_matrix(B)
    assert np.max(np.abs(rotkit.matrix_from_dq(rotkit.dq_mul(a, b)) - A @ B)) < 1e-13
    assert np.max(np.abs(rotkit.matrix_from_dq(rotkit.dq_conj(a)) - np.linalg.inv(A))) < 1e-13
    ident = rotkit.dq_mul(a, rotkit.dq_conj(a))
    assert np.allclose(ident, [1, 0, 0, 0, 0, 0, 0, 0], atol=1e-15 * 8)


def test_apply_matches_matrix_and_broadcasts(rng):
    M = random_transforms(rng, 500)
    dq = rotkit.dq_from_matrix(M)
    p = rng.normal(size=(500, 3))
    ref = np.einsum("nij,nj->ni", M[:, :3, :3], p) + M[:, :3, 3]
    assert np.max(np.abs(rotkit.dq_apply(dq, p) - ref)) < 1e-14
    many = rotkit.dq_apply(dq[0], p)  # one transform, many points
    assert np.allclose(many, p @ M[0, :3, :3].T + M[0, :3, 3], atol=1e-14)
    pts = rotkit.dq_apply(dq[:, None, :], p[None, :7, :])  # (500, 7, 3)
    assert pts.shape == (500, 7, 3)


def test_normalize_makes_real_dot_dual_zero(rng):
    dq = rotkit.dq_from_matrix(random_transforms(rng, 1000))
    bad = dq * rng.uniform(0.2, 5, size=(1000, 1))
    bad[:, 4:] += 0.1 * rng.normal(size=(1000, 4))  # real . dual != 0: not a rigid transform
    # Normalizing by the real part alone (the common mistake) leaves real . dual != 0
    naive = bad / np.linalg.norm(bad[:, :4], axis=1, keepdims=True)
    assert np.max(np.abs(np.sum(naive[:, :4] * naive[:, 4:], axis=1))) > 1e-3
    n = rotkit.dq_normalize(bad)
    assert np.allclose(np.linalg.norm(n[:, :4], axis=1), 1.0, atol=1e-15)
    assert np.max(np.abs(np.sum(n[:, :4] * n[:, 4:], axis=1))) < 1e-15 * 4
    # the result is a rigid transform: pytransform3d accepts it as a unit dq
    for x in n[:50]:
        assert not pt.dual_quaternion_requires_renormalization(x, tolerance=1e-12)
    # and an already-unit dq is unchanged
    assert np.max(np.abs(rotkit.dq_normalize(dq) - dq)) < 1e-15 * 2


@pytest.mark.parametrize(
    "fn, args, message",
    [
        (rotkit.dq_normalize, ([0, 0, 0, 0, 1, 0, 0, 0],), "argument 'dq' has a zero real part"),
        (rotkit.dq_apply, (np.zeros(8), [1, 2, 3]), "argument 'dq' has a zero real part"),
        (rotkit.dq_from_matrix, (np.diag([1, 1, -1, 1.0]),), "argument 'M' has a negative determinant"),
        (rotkit.dq_from_matrix, (np.eye(3),), r"argument 'M' must have shape \(\.\.\., 4, 4\)"),
        (rotkit.dq_from_transform, ([0, 0, 0, 0], [1, 2, 3]), "argument 'q' is a zero quaternion"),
    ],
)
def test_bad_dual_quaternions(fn, args, message):
    with pytest.raises(ValueError, match=message):
        fn(*args)
