"""Pins rotkit's array conventions against mathutils (Blender's own math)."""

import numpy as np
from mathutils import Euler, Matrix, Quaternion, Vector

import rotkit


def test_quaternion_arrays_are_w_first_like_mathutils():
    q = Quaternion(Vector((0.0, 0.0, 1.0)), np.pi / 2)  # +90 degrees about Z
    assert np.allclose(list(q), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    # Active rotation of a column vector: X goes to Y.
    assert np.allclose(list(q @ Vector((1, 0, 0))), [0, 1, 0], atol=1e-7)
    # mathutils composition q2 @ q1 applies q1 first, as in our convention.
    q1 = Quaternion((1, 0, 0), 0.7)
    q2 = Quaternion((0, 1, 0), -0.4)
    v = Vector((0.3, -1.2, 2.0))
    assert np.allclose(list((q2 @ q1) @ v), list(q2 @ (q1 @ v)), atol=1e-6)


def test_mathutils_matrix_is_row_major_like_numpy():
    m = Matrix(((1, 2, 3), (4, 5, 6), (7, 8, 9)))
    a = np.array(m)
    assert a[0, 1] == 2 and a[1, 0] == 4
    assert np.allclose(list(m @ Vector((1, 0, 0))), a[:, 0])  # M e_x is column 0


def test_diagonalize_frame_reads_directly_into_mathutils():
    rng = np.random.default_rng(3)
    for _ in range(200):
        R = Euler(rng.uniform(-np.pi, np.pi, 3).tolist(), "XYZ").to_matrix()
        lam = np.sort(rng.uniform(0.1, 5.0, 3))[::-1]
        S = np.array(R) @ np.diag(lam) @ np.array(R).T
        q, got = rotkit.diagonalize(S)  # S handed over row-major, as mathutils/numpy hold it
        assert np.allclose(got, np.linalg.eigh(S)[0][::-1], rtol=0, atol=1e-12)
        assert np.allclose(got, lam, rtol=0, atol=1e-6)  # mathutils matrices are float32
        Rq = Quaternion(q.tolist()).to_matrix()  # [w, x, y, z] straight into mathutils
        for i in range(3):
            # Each column is the eigenvector of eigenvalue i (up to sign).
            assert abs(abs(Rq.col[i].dot(R.col[i])) - 1.0) < 1e-6  # mathutils is float32
        assert Rq.determinant() > 0
