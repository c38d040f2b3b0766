"""Pins rotkit's array conventions against mathutils (Blender's own math)."""

import numpy as np
from conftest import rotation_angle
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


def test_euler_sequence_matches_mathutils_compatible_chain():
    rng = np.random.default_rng(8)
    for order in ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"):
        # A smooth motion that spins several turns and passes within 4 degrees of gimbal lock
        # (at exact lock the first/last split is arbitrary and mathutils' float32 differs).
        t = np.linspace(0, 1, 400)
        angles = np.column_stack([7 * t, 1.5 * np.sin(3 * t), -9 * t + rng.normal() * 0.1])
        quats = [Euler(a.tolist(), order).to_quaternion() for a in angles]
        got = rotkit.euler_sequence_from_quat(np.array([list(q) for q in quats]), order, start=angles[0])
        for i, q in enumerate(quats):
            # Each step picks the solution mathutils picks from the same previous set.
            prev = Euler((angles[0] if i == 0 else got[i - 1]).tolist(), order)
            assert np.abs(np.array(q.to_euler(order, prev)) - got[i]).max() < 2e-3, (order, i)
            assert rotation_angle(Euler(got[i].tolist(), order).to_quaternion(), q) < 1e-5
        assert np.abs(np.diff(got, axis=0)).max() < 0.5
