import numpy as np
import pytest
import pytransform3d.transformations as pt
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import quat_dist, random_quats, random_transforms, screw_matrix

import rotkit


def _random_screws(rng, n, angles=None):
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    point = 2 * rng.normal(size=(n, 3))
    point -= np.sum(point * axis, axis=1, keepdims=True) * axis  # nearest the origin
    angle = rng.uniform(1e-3, np.pi - 1e-3, n) if angles is None else angles
    disp = rng.normal(size=n)
    return axis, point, angle, disp


def test_screw_parameters_recover_an_analytic_screw_and_match_pytransform3d(rng):
    axis, point, angle, disp = _random_screws(rng, 3000)
    dq = rotkit.dq_from_matrix(screw_matrix(axis, point, angle, disp))
    a, p, th, d = rotkit.screw_from_dq(dq)
    assert np.max(np.abs(a - axis)) < 1e-12
    assert np.max(np.abs(p - point)) < 1e-11
    assert np.max(np.abs(th - angle)) < 1e-14
    assert np.max(np.abs(d - disp)) < 1e-13
    for i in range(0, 3000, 10):
        q_pt, s_pt, h_pt, th_pt = pt.screw_parameters_from_dual_quaternion(dq[i])
        assert np.allclose(s_pt, a[i], atol=1e-12) and np.allclose(q_pt, p[i], atol=1e-11)
        assert th_pt == pytest.approx(th[i], abs=1e-14) and h_pt * th_pt == pytest.approx(d[i], abs=1e-12)
    # dq_from_screw is the inverse, and matches pytransform3d's construction
    back = rotkit.dq_from_screw(axis, point + 3.0 * axis, angle, disp)  # any point on the axis
    assert np.max(quat_dist(back, dq)) < 1e-14
    ref = pt.dual_quaternion_from_screw_parameters(point[0], axis[0], disp[0] / angle[0], angle[0])
    assert quat_dist(back[0], ref) < 1e-14


def test_screw_pure_translation_and_tiny_angles():
    a, p, th, d = rotkit.screw_from_dq(rotkit.dq_from_transform([1, 0, 0, 0], [0, 3, 4]))
    assert np.allclose(a, [0, 0.6, 0.8]) and np.allclose(p, 0) and th == 0 and d == pytest.approx(5)
    a, p, th, d = rotkit.screw_from_dq([1, 0, 0, 0, 0, 0, 0, 0])
    assert np.allclose(a, [0, 0, 1]) and th == 0 and d == 0
    # tiny angle: a real screw whose axis is far away (|t_perp| / angle), found without 0/0
    for angle in (1e-6, 1e-9, 1e-11):
        M = screw_matrix([0, 0, 1], [1.0, 0, 0], angle, 0.5)
        a, p, th, d = rotkit.screw_from_dq(rotkit.dq_from_matrix(M))
        assert th == pytest.approx(angle, rel=1e-9) and d == pytest.approx(0.5, rel=1e-12)
        assert np.allclose(p, [1, 0, 0], atol=1e-15 / angle)


def test_screw_near_pi(rng):
    for eps in (1e-3, 1e-8, 1e-13, 0.0):
        axis, point, _, disp = _random_screws(rng, 200)
        dq = rotkit.dq_from_matrix(screw_matrix(axis, point, np.full(200, np.pi - eps), disp))
        a, p, th, d = rotkit.screw_from_dq(dq)
        assert np.all(np.isfinite(a)) and np.all(np.isfinite(p))
        assert np.max(np.abs(th - (np.pi - eps))) < 1e-14 * 4
        M = screw_matrix(a, p, th, d)
        assert np.max(np.abs(rotkit.matrix_from_dq(dq) - M)) < 1e-13


@pytest.mark.parametrize(
    "angle", [0.0, 1e-14, 1e-10, 1e-6, 1e-3, 0.5, 2.0, np.pi - 1e-3, np.pi - 1e-8, np.pi - 1e-13]
)
def test_sclerp_follows_the_analytic_screw_path(rng, angle):
    # b = a * S(angle, d): ScLERP at t must be a * S(t angle, t d), built by numpy/SciPy.
    A = random_transforms(rng, 200)
    axis, point, _, disp = _random_screws(rng, 200)
    ang = np.full(200, angle)
    B = A @ screw_matrix(axis, point, ang, disp)
    a, b = rotkit.dq_from_matrix(A), rotkit.dq_from_matrix(B)
    for t in (0.0, 0.1, 0.5, 0.9, 1.0):
        want = A @ screw_matrix(axis, point, t * ang, t * disp)
        got = rotkit.matrix_from_dq(rotkit.dq_sclerp(a, b, t))
        # translation error scales with the distance of the axis (|point| ~ 2)
        assert np.max(np.abs(got - want)) < 5e-13, (angle, t)


def test_sclerp_matches_pytransform3d(rng):
    a = rotkit.dq_from_matrix(random_transforms(rng, 2000))
    b = rotkit.dq_from_matrix(random_transforms(rng, 2000))
    t = rng.uniform(0, 1, 2000)
    got = rotkit.dq_sclerp(a, b, t)
    # pytransform3d takes the path given (no short-path flip): hand it the short-path b
    bb = np.where(np.sum(a[:, :4] * b[:, :4], axis=1, keepdims=True) < 0, -b, b)
    worst = 0.0
    for i in range(0, 2000, 4):
        ref = pt.dual_quaternion_sclerp(a[i], bb[i], t[i])
        worst = max(worst, quat_dist(got[i], ref))
    assert worst < 1e-12


def test_sclerp_identities(rng):
    a = rotkit.dq_from_matrix(random_transforms(rng, 500))
    b = rotkit.dq_from_matrix(random_transforms(rng, 500))
    assert np.array_equal(rotkit.dq_sclerp(a, b, 0.0), a)
    sign = np.where(np.sum(a[:, :4] * b[:, :4], axis=1, keepdims=True) < 0, -1.0, 1.0)
    assert np.array_equal(rotkit.dq_sclerp(a, b, 1.0), sign * b)
    assert np.max(np.abs(rotkit.dq_sclerp(a, a, 0.37) - a)) < 1e-15 * 4
    assert np.max(np.abs(rotkit.dq_sclerp(a, -b, 0.37) - rotkit.dq_sclerp(a, b, 0.37))) < 1e-15 * 8
    # ScLERP of a -> b reversed is b -> a at 1 - t
    fwd = rotkit.dq_sclerp(a, b, 0.3)
    rev = rotkit.dq_sclerp(b, a, 0.7)
    assert np.max(quat_dist(fwd, rev)) < 1e-13
    # dq_pow composes: d^s d^t = d^(s+t)
    d = rotkit.dq_mul(rotkit.dq_conj(a), b)
    d = np.where(d[:, :1] < 0, -d, d)
    assert (
        np.max(np.abs(rotkit.dq_mul(rotkit.dq_pow(d, 0.25), rotkit.dq_pow(d, 0.5)) - rotkit.dq_pow(d, 0.75)))
        < 1e-13
    )


def test_sclerp_antipodal_one_ulp_and_non_unit(rng):
    a = rotkit.dq_from_matrix(random_transforms(rng, 1))[0]
    b = -a.copy()
    b[0] = np.nextafter(b[0], 0.0)
    for t in (0.0, 0.3, 1.0):
        s = rotkit.dq_sclerp(a, b, t)
        assert np.all(np.isfinite(s))
        assert quat_dist(s, a) < 1e-15 * 8  # -a is the same transform
    scaled = rotkit.dq_sclerp(2.0 * a, 0.5 * a, 0.5)
    assert quat_dist(scaled, a) < 1e-15 * 4


def _dlb_oracle(dqs, w):
    """Kavan's DLB written in numpy: sign against the largest weight, sum, full normalization."""
    pivot = dqs[np.argmax(w)]
    sign = np.where(dqs[:, :4] @ pivot[:4] < 0, -1.0, 1.0)
    unit = dqs / np.linalg.norm(dqs[:, :4], axis=1, keepdims=True)
    s = (sign * w)[:, None] * unit
    b = s.sum(axis=0)
    n = np.linalg.norm(b[:4])
    r, d = b[:4] / n, b[4:] / n
    return np.r_[r, d - (r @ d) * r]


def test_blend_matches_a_numpy_dlb_and_stays_rigid(rng):
    dqs = rotkit.dq_from_matrix(random_transforms(rng, 4000)).reshape(1000, 4, 8)
    dqs *= rng.choice([-1.0, 1.0], size=(1000, 4, 1))  # mixed hemispheres
    w = rng.dirichlet(np.ones(4), size=1000)
    got = rotkit.dq_blend(dqs, w)
    ref = np.array([_dlb_oracle(d, ww) for d, ww in zip(dqs, w, strict=False)])
    assert np.max(np.abs(got - ref)) < 1e-14
    assert np.max(np.abs(np.sum(got[:, :4] * got[:, 4:], axis=1))) < 1e-15 * 4
    # one weight 1: that transform, exactly up to sign
    one = rotkit.dq_blend(dqs, np.eye(4)[np.zeros(1000, int)])
    assert np.max(quat_dist(one, dqs[:, 0])) < 1e-15 * 4
    # two transforms: DLB agrees with ScLERP to first order for close inputs
    a = dqs[:, 0]
    close = rotkit.dq_sclerp(
        a, rotkit.dq_mul(a, rotkit.dq_from_transform([1, 1e-4, 0, 0], [1e-4, 0, 0])), 1.0
    )
    mid = rotkit.dq_blend(np.stack([a, close], axis=1), [0.5, 0.5])
    assert np.max(quat_dist(mid, rotkit.dq_sclerp(a, close, 0.5))) < 1e-8


@pytest.mark.parametrize("scale", [1e-160, 1e-300, 1e150, 1e300])
def test_blend_does_not_depend_on_the_weights_scale(rng, scale):
    # Tiny weights were refused as "weights cancel"; the blend of w and c w is the same for any c > 0.
    dqs = rotkit.dq_from_transform(random_quats(rng, 3), rng.normal(size=(3, 3)))
    w = np.array([0.2, 0.5, 0.3])
    assert np.max(np.abs(rotkit.dq_blend(dqs, w * scale) - rotkit.dq_blend(dqs, w))) < 1e-15


def test_dual_quaternions_of_any_magnitude_are_the_same_transform(rng):
    # A dual quaternion scaled past |real| = DBL_MAX (its squared norm overflowed: a zero real part, or NaN).
    dqs = rotkit.dq_from_transform(random_quats(rng, 3), rng.normal(size=(3, 3)))
    p = rng.normal(size=3)
    for scale in (1e160, 1.7e308 / 2):
        assert np.max(np.abs(rotkit.dq_apply(dqs * scale, p) - rotkit.dq_apply(dqs, p))) < 1e-14
        w = [0.2, 0.5, 0.3]
        assert np.max(np.abs(rotkit.dq_blend(dqs * scale, w) - rotkit.dq_blend(dqs, w))) < 1e-15


def test_blend_rejects_cancelling_weights():
    dq = rotkit.dq_from_transform([1, 0, 0, 0], [1, 2, 3])
    with pytest.raises(ValueError, match="argument 'weights' blend to a zero real part"):
        rotkit.dq_blend(np.stack([dq, dq]), [1.0, -1.0])
    with pytest.raises(ValueError, match="argument 'weights' must have 2 entries"):
        rotkit.dq_blend(np.stack([dq, dq]), [1.0, 0.0, 0.0])


@settings(max_examples=200, deadline=None)
@given(st.floats(0, np.pi), st.floats(-5, 5), st.floats(-0.5, 1.5))
def test_pow_is_scaled_screw_property(angle, disp, t):
    M = screw_matrix([0.2, -0.5, 0.8], [1.0, 2.0, 0.5], angle, disp)
    got = rotkit.matrix_from_dq(rotkit.dq_pow(rotkit.dq_from_matrix(M), t))
    want = screw_matrix([0.2, -0.5, 0.8], [1.0, 2.0, 0.5], t * angle, t * disp)
    if angle > np.pi - 1e-9:
        return  # a half turn is its own mirror: either way round is valid
    assert np.max(np.abs(got - want)) < 1e-12


def test_sclerp_float32_inputs_with_tiny_relative_angle():
    # float32 input is read exactly (as float64); a 1e-6 rad relative turn must
    # interpolate linearly, not collapse to 0 or blow up.
    a = rotkit.dq_from_transform([1, 0, 0, 0], [0, 0, 0]).astype(np.float32)
    b = rotkit.dq_from_transform(rotkit.quat_from_axis_angle([0, 0, 1], 1e-6), [1, 0, 0]).astype(np.float32)
    out = rotkit.dq_sclerp(a, b, 0.5)
    assert out.dtype == np.float64
    _, ang = rotkit.axis_angle_from_quat(out[:4])
    full = rotkit.quat_angle(a[:4].astype(float), b[:4].astype(float))
    assert ang == pytest.approx(0.5 * full, rel=1e-9)
    _, t = rotkit.transform_from_dq(out)
    assert np.allclose(t, [0.5, 0, 0], atol=1e-6)
