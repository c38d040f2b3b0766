import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import hamilton, quat_dist, random_quats, scipy_rot, wxyz
from scipy.spatial.transform import Rotation

import rotkit


def test_mul_matches_scipy_composition_order(rng):
    a, b = random_quats(rng, 5000), random_quats(rng, 5000)
    got = rotkit.quat_mul(a, b)
    # a * b applies b first: SciPy's ra * rb also applies rb first.
    assert np.max(quat_dist(got, wxyz(scipy_rot(a) * scipy_rot(b)))) < 1e-15
    assert np.allclose(got, hamilton(a, b), atol=1e-15)
    assert np.allclose(rotkit.quat_mul([0, 1, 0, 0], [0, 0, 1, 0]), [0, 0, 0, 1])  # i j = k


def test_conj_and_rotate_match_scipy(rng):
    q = random_quats(rng, 5000) * rng.uniform(0.1, 10, size=(5000, 1))  # non-unit: normalized
    v = rng.normal(size=(5000, 3))
    assert np.allclose(rotkit.quat_conj(q), q * [1, -1, -1, -1])
    assert np.max(np.abs(rotkit.quat_rotate(q, v) - scipy_rot(q).apply(v))) < 1e-14
    # one rotation, many vectors (broadcast)
    assert np.allclose(rotkit.quat_rotate(q[0], v), scipy_rot(q[0]).apply(v), atol=1e-14)


def test_matrix_round_trip_and_scipy(rng):
    q = random_quats(rng, 20000)
    q[::4] = rotkit.quat_mul(q[::4], [1e-9, 1, 0, 0])  # angles near pi: every Shepperd branch
    M = rotkit.matrix_from_quat(q)
    assert np.max(np.abs(M - scipy_rot(q).as_matrix())) < 1e-15 * 8
    back = rotkit.quat_from_matrix(M)
    assert np.all(back[:, 0] >= 0)
    assert np.max(quat_dist(back, q)) < 1e-15 * 4
    M4 = rotkit.matrix_from_quat(q, size=4)
    assert M4.shape == (20000, 4, 4) and np.allclose(M4[:, :3, :3], M) and np.allclose(M4[:, 3], [0, 0, 0, 1])
    assert np.max(quat_dist(rotkit.quat_from_matrix(M4), q)) < 1e-14


def test_scaled_and_sheared_matrices_give_the_nearest_rotation(rng):
    q = random_quats(rng, 2000)
    R = scipy_rot(q).as_matrix()
    scale = rng.uniform(0.01, 100, size=(2000, 3))
    shear = np.eye(3) + 0.05 * rng.normal(size=(2000, 3, 3))
    M = R @ (shear * scale[:, None, :])
    # Oracle: the orthonormal polar factor from numpy's SVD, M = U S V^T -> U V^T.
    U, _, Vt = np.linalg.svd(M)
    polar = U @ Vt
    assert np.all(np.linalg.det(polar) > 0)
    got = rotkit.matrix_from_quat(rotkit.quat_from_matrix(M))
    assert np.max(np.abs(got - polar)) < 1e-12
    # Uniform scale of a pure rotation is simply removed.
    assert np.max(quat_dist(rotkit.quat_from_matrix(3.5 * R), q)) < 1e-14


@pytest.mark.parametrize(
    "scales, tol",
    [
        ([1e7, 1, 1], 1e-8),  # well-conditioned but one large scale: was refused as singular
        ([1e12, 1, 1], 1e-3),
        ([1e4, 1e-2, 1e-2], 1e-9),
        ([1, 1, 1e-11], 1e-14),
        ([1, 1e-10, 1e-10], 1e-5),  # det +1e-20: was called a reflection
        ([1e154, 2e154, 3e154], 1e-14),  # |M|_F overflows
        ([1e-170, 2e-170, 3e-170], 1e-14),  # |M|_F underflows
        ([1e300, 1e299, 2e300], 1e-14),
    ],
)
def test_any_magnitude_and_conditioning_gives_the_polar_factor(rng, scales, tol):
    # M = R1 (R2^T diag(s) R2): the polar factor is R1 exactly; also checked against numpy's SVD
    # of the matrix scaled to 1. tol: what the matrix itself determines, ~1e-16 s1 / (s2 + s3).
    q1, q2 = random_quats(rng, 20), random_quats(rng, 20)
    R1, R2 = scipy_rot(q1).as_matrix(), scipy_rot(q2).as_matrix()
    M = R1 @ (np.swapaxes(R2, -1, -2) @ (np.asarray(scales, float)[:, None] * R2))
    U, _, Vt = np.linalg.svd(M / np.abs(M).max(axis=(1, 2), keepdims=True))
    got = rotkit.matrix_from_quat(rotkit.quat_from_matrix(M))
    assert np.max(np.abs(got - U @ Vt)) < tol
    assert np.max(np.abs(got - R1)) < tol
    # The same with one axis mirrored is a reflection, whatever its scale.
    with pytest.raises(ValueError, match="negative determinant"):
        rotkit.quat_from_matrix(M @ np.diag([1.0, 1.0, -1.0]))


@pytest.mark.parametrize("small", [1e-14, 1e-16, 0.0])
def test_rank_deficient_to_working_precision_is_singular(rng, small):
    R1, R2 = scipy_rot(random_quats(rng, 2)).as_matrix()
    for s in ([1, 1, small], [1, small, small], [1e9, 1, small * 1e9]):
        M = R1 @ R2.T @ np.diag(s) @ R2
        with pytest.raises(ValueError, match="singular"):
            rotkit.quat_from_matrix(M)


def test_slightly_non_orthogonal_matches_scipy(rng):
    q = random_quats(rng, 2000)
    M = scipy_rot(q).as_matrix() + 1e-7 * rng.normal(size=(2000, 3, 3))
    # SciPy's from_matrix returns the closest rotation as well.
    assert np.max(quat_dist(rotkit.quat_from_matrix(M), wxyz(Rotation.from_matrix(M)))) < 1e-12


@pytest.mark.parametrize(
    "M, message",
    [
        (np.diag([1.0, 1.0, -1.0]), "negative determinant"),
        (np.diag([1.0, 1.0, 0.0]), "singular"),
        (np.zeros((3, 3)), "singular"),
        (np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1.0]]), "not affine"),
        (np.zeros((2, 3, 2)), r"must have shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\)"),
    ],
)
def test_quat_from_matrix_rejects(M, message):
    with pytest.raises(ValueError, match="quat_from_matrix: argument 'M' " + ".*" + message):
        rotkit.quat_from_matrix(M)


def test_axis_angle_matches_scipy_rotvec(rng):
    q = random_quats(rng, 20000)
    axis, angle = rotkit.axis_angle_from_quat(q)
    rv = scipy_rot(q).as_rotvec()
    assert np.max(np.abs(axis * angle[:, None] - rv)) < 1e-14
    assert np.all((angle >= 0) & (angle <= np.pi))
    back = rotkit.quat_from_axis_angle(axis * rng.uniform(0.5, 2, size=(20000, 1)), angle)
    assert np.max(quat_dist(back, q)) < 1e-15 * 4
    a0, g0 = rotkit.axis_angle_from_quat([1.0, 0, 0, 0])
    assert np.array_equal(a0, [1, 0, 0]) and g0 == 0.0


def test_tiny_angles_keep_precision_float32_and_float64():
    for angle in [1e-3, 1e-8, 1e-20, 1e-300]:
        q = rotkit.quat_from_axis_angle([0, 0, 1], angle)
        axis, got = rotkit.axis_angle_from_quat(q)
        assert got == pytest.approx(angle, rel=1e-15, abs=0)  # (approx adds abs=1e-12 unless told)
        assert np.allclose(axis, [0, 0, 1])
    # float32 input: the float32 value itself, converted exactly, is what counts.
    q32 = np.array([1.0, 3e-6, 0, 0], dtype=np.float32)
    _, got = rotkit.axis_angle_from_quat(q32)
    q64 = q32.astype(np.float64)
    assert got == pytest.approx(2 * np.arctan2(q64[1], q64[0]), rel=1e-15, abs=0)
    assert got > 0  # acos(0.99999...) in float32 would round to 0


def test_log_exp(rng):
    q = random_quats(rng, 10000) * rng.uniform(0.1, 10, size=(10000, 1))
    lg = rotkit.quat_log(q)
    assert np.allclose(lg[:, 0], np.log(np.linalg.norm(q, axis=1)), atol=1e-15)
    # For unit q, the vector part is half SciPy's rotation vector (for w >= 0).
    u = q / np.linalg.norm(q, axis=1, keepdims=True)
    u = np.where(u[:, :1] < 0, -u, u)
    assert np.max(np.abs(2 * rotkit.quat_log(u)[:, 1:] - scipy_rot(u).as_rotvec())) < 1e-14
    assert np.max(np.abs(rotkit.quat_exp(lg) - q) / np.linalg.norm(q, axis=1, keepdims=True)) < 1e-14
    # near zero vector part: series, no 0/0
    assert np.allclose(rotkit.quat_exp([0, 1e-200, 0, 0]), [1, 1e-200, 0, 0], rtol=0, atol=0)
    assert np.allclose(rotkit.quat_log([2.0, 1e-200, 0, 0]), [np.log(2), 0.5e-200, 0, 0], rtol=1e-15, atol=0)
    assert np.allclose(rotkit.quat_log([-1.0, 0, 0, 0]), [0, np.pi, 0, 0])


def test_quat_angle_uses_atan2(rng):
    a, b = random_quats(rng, 10000), random_quats(rng, 10000)
    ref = (scipy_rot(a).inv() * scipy_rot(b)).magnitude()
    assert np.max(np.abs(rotkit.quat_angle(a, b) - ref)) < 1e-14
    assert np.allclose(rotkit.quat_angle(a, -b), rotkit.quat_angle(a, b), atol=1e-15)
    # acos(dot) would lose everything here: angle 1e-10 between nearly equal rotations
    q = rotkit.quat_from_axis_angle([1, 2, 3], 0.7)
    q2 = rotkit.quat_mul(q, rotkit.quat_from_axis_angle([0, 0, 1], 1e-10))
    assert rotkit.quat_angle(q, q2) == pytest.approx(1e-10, rel=1e-6, abs=0)
    assert isinstance(rotkit.quat_angle(q, q2), float)
    # and near pi
    q3 = rotkit.quat_mul(q, rotkit.quat_from_axis_angle([0, 0, 1], np.pi - 1e-9))
    assert rotkit.quat_angle(q, q3) == pytest.approx(np.pi - 1e-9, abs=1e-15)


@pytest.mark.parametrize("small", [1e-8, 1e-10, 1e-12, 1e-14])
def test_quat_angle_keeps_relative_precision_of_small_angles(small):
    # The angle between the two double quaternions, from a* b in long double (11 more bits than the
    # double product, whose vector part carries ~1e-16 absolute rounding: 2.6e-5 relative at 1e-12 before).
    a = rotkit.quat_from_axis_angle([1, 2, 3], 0.7)
    b = rotkit.quat_mul(a, rotkit.quat_from_axis_angle([0, 0, 1], small))
    al, bl = a.astype(np.longdouble), b.astype(np.longdouble)
    al, bl = al / np.sqrt((al * al).sum()), bl / np.sqrt((bl * bl).sum())
    d = hamilton(al * [1, -1, -1, -1], bl)
    exact = float(2 * np.arctan2(np.sqrt((d[1:] ** 2).sum()), abs(d[0])))
    assert rotkit.quat_angle(a, b) == pytest.approx(exact, rel=1e-6 * 1e-12 / small + 1e-12, abs=0)


@pytest.mark.parametrize("scale", [1e154, 1e160, 1e300, 1.7e308])  # (|q| itself past DBL_MAX at 1.7e308)
def test_huge_quaternions_are_rotations_not_zero(scale):
    # |q|^2 overflows; the rotation is the same. ("a zero quaternion (norm 0)" before.)
    q = np.array([1.0, 1.0, 0.0, 0.0])
    r = Rotation.from_quat([1.0, 0, 0, 1.0])
    assert np.allclose(rotkit.matrix_from_quat(q * scale), r.as_matrix(), atol=1e-15)
    assert np.allclose(rotkit.quat_rotate(q * scale, [0, 1, 0]), r.apply([0, 1, 0]), atol=1e-15)
    assert np.allclose(rotkit.euler_from_quat(q * scale, "XYZ"), r.as_euler("xyz"), atol=1e-15)
    assert rotkit.quat_log(q * scale)[0] == pytest.approx(np.log(np.sqrt(2)) + np.log(scale), rel=1e-15)
    assert np.allclose(rotkit.quat_slerp(q * scale, [1.0, 0, 0, 0], 0.0), q / np.sqrt(2), atol=1e-15)
    with pytest.raises(ValueError, match="zero quaternion"):
        rotkit.quat_rotate([1e-160, 0, 0, 0], [1, 0, 0])  # below |q| ~ 1.5e-154, as documented


def test_exp_and_nlerp_at_huge_magnitudes():
    # exp of a pure vector u: (cos|u|, sin|u| u/|u|); |u|^2 overflowed to NaN above ~1.3e154.
    for u in (1e150, 1e155, 1e200):
        assert np.allclose(rotkit.quat_exp([0.0, u, 0, 0]), [np.cos(u), np.sin(u), 0, 0], atol=1e-15)
    # nlerp with t far outside [0, 1] is still unit (it gave the zero quaternion past ~1e154).
    a, b = [1.0, 0, 0, 0], rotkit.quat_from_axis_angle([1, 0, 0], 0.5)
    for t in (1e150, 1e160, -1e300):
        got = rotkit.quat_nlerp(a, b, t)
        want = ((1 - t) / abs(t)) * np.array(a) + np.sign(t) * b  # (1 - t) a + t b, scaled by 1 / |t|
        assert np.allclose(got, want / np.linalg.norm(want), atol=1e-15)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.floats(-10, 10), min_size=4, max_size=4), st.lists(st.floats(-10, 10), min_size=3, max_size=3)
)
def test_rotate_preserves_length_property(qv, v):
    q = np.array(qv)
    if np.dot(q, q) < 1e-6:
        return
    out = rotkit.quat_rotate(q, v)
    assert np.linalg.norm(out) == pytest.approx(np.linalg.norm(v), rel=1e-13, abs=1e-13)
    assert np.allclose(out, scipy_rot(q).apply(v), atol=1e-12)
