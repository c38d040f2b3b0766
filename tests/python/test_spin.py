"""rotkit.spin_integrate / spin_energy / spin_momentum against independent oracles.

Oracles: SciPy solve_ivp (DOP853, rtol 1e-12) on Euler's equations in the body
frame plus the quaternion kinematics (written out here, never via rotkit), the
analytic steady precession of an axisymmetric body, and conservation laws.
Conventions: q body-to-world [w, x, y, z]; omega world-frame (rad/s).
"""

import numpy as np
import pytest
from oracles import hamilton, quat_dist, scipy_rot
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

import rotkit

METHODS = ["euler", "rk4", "implicit", "exact"]


def body_oracle(J, q0, omega0_world, times):
    """(q, omega_world) at `times` by DOP853 on J dw/dt = (J w) x w and dq/dt = 1/2 q (0, w) (body w).

    J: (3, 3) body-frame tensor (or (3,) moments)."""
    J = np.diag(J) if np.ndim(J) == 1 else np.asarray(J, float)
    Jinv = np.linalg.inv(J)
    q0 = np.asarray(q0, float) / np.linalg.norm(q0)
    w0 = scipy_rot(q0).inv().apply(omega0_world)

    def f(t, y):
        w, q = y[:3], y[3:]
        dw = Jinv @ np.cross(J @ w, w)
        dq = 0.5 * hamilton(q, np.r_[0.0, w])
        return np.r_[dw, dq]

    sol = solve_ivp(f, (0.0, times[-1]), np.r_[w0, q0], method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    q = sol.y[3:].T / np.linalg.norm(sol.y[3:].T, axis=-1, keepdims=True)
    return q, scipy_rot(q).apply(sol.y[:3].T)


def random_bodies(rng, n):
    """Moments in [1, 2] (always a triangle), random orientations, spins ~ N(0, 1.5)."""
    mom = rng.uniform(1.0, 2.0, (n, 3))
    q = rng.normal(size=(n, 4))
    return mom, q / np.linalg.norm(q, axis=-1, keepdims=True), rng.normal(scale=1.5, size=(n, 3))


def body_spin(q, omega):
    return scipy_rot(q).inv().apply(omega.reshape(-1, 3)).reshape(omega.shape)


# --------------------------------------------------------------------------- oracles


def test_exact_matches_solve_ivp_on_random_bodies(rng):
    mom, q0, w0 = random_bodies(rng, 24)
    times = np.linspace(0.0, 10.0, 21)
    q, w = rotkit.spin_integrate(mom, q0, w0, 0.5, 20, "exact")
    worst_q = worst_w = 0.0
    for i in range(len(mom)):
        qo, wo = body_oracle(mom[i], q0[i], w0[i], times)
        worst_q = max(worst_q, quat_dist(q[i], qo).max())
        worst_w = max(worst_w, np.abs(w[i] - wo).max() / np.linalg.norm(w0[i]))
    # (solve_ivp at rtol 1e-12 is itself good to ~1e-12 here: measured 2e-12 and 4e-12.)
    assert worst_q < 1e-10 and worst_w < 1e-10, (worst_q, worst_w)


@pytest.mark.parametrize(
    "moments, spin",
    [
        ([1.0, 2.0, 3.0], [0.3, 0.5, 0.7]),  # |L|^2 > 2 E I2: about the major axis
        ([1.0, 2.0, 3.0], [1.5, 0.5, 0.3]),  # |L|^2 < 2 E I2: about the minor axis
        ([0.01, 1.0, 1.005], [3.0, 0.5, 0.7]),  # a thin rod, moments 100:1
        ([1.0, 2.0, 3.0], [1e-6, 2.0, 1e-6]),  # next to the separatrix (k' ~ 1e-6)
        ([1.0, 2.0, 3.0], [1e-12, 2.0, -1e-12]),  # closer still (k' ~ 1e-12)
        ([1.0, 1.0, 2.0], [0.3, 0.5, 0.7]),  # axisymmetric, oblate
        ([2.0, 1.0, 2.0], [0.3, 0.5, 0.7]),  # axisymmetric, prolate
        ([1.0, 1.0, 1.8], [1.2, -0.7, 1e-9]),  # a coin tossed end over end, slight wobble
        ([2.0, 2.0, 2.0], [0.3, 0.5, 0.7]),  # a sphere
        ([1.0, 2.0, 3.0], [0.0, 0.0, 0.7]),  # steady about a principal axis
    ],
)
def test_exact_matches_solve_ivp_in_every_regime(rng, moments, spin):
    q0 = rng.normal(size=4)
    q0 /= np.linalg.norm(q0)
    w0 = scipy_rot(q0).apply(spin)
    times = np.linspace(0.0, 10.0, 41)
    q, w = rotkit.spin_integrate(moments, q0, w0, 0.25, 40, "exact")
    qo, wo = body_oracle(moments, q0, w0, times)
    assert quat_dist(q, qo).max() < 1e-10
    assert np.abs(w - wo).max() < 1e-10 * np.linalg.norm(w0)


def test_tensor_inertia_matches_the_oracle_on_the_full_tensor(rng):
    # J = R diag R^T with a random principal frame R: the oracle integrates with J itself.
    R = Rotation.random(random_state=1).as_matrix()
    J = R @ np.diag([1.3, 2.1, 2.9]) @ R.T
    J = 0.5 * (J + J.T)
    q0 = np.array([0.9, 0.1, -0.3, 0.2])
    w0 = np.array([0.4, -1.1, 0.8])
    times = np.linspace(0.0, 8.0, 17)
    for method, tol in [("exact", 1e-10), ("rk4", 1e-7)]:
        q, w = rotkit.spin_integrate(
            J, q0, w0, 0.5 if method == "exact" else 1e-3, 16 if method == "exact" else 8000, method
        )
        if method == "rk4":
            q, w = q[::500], w[::500]
        qo, wo = body_oracle(J, q0, w0, times)
        assert quat_dist(q, qo).max() < tol, method
        assert np.abs(w - wo).max() < tol, method


def test_rk4_converges_to_the_oracle_at_fourth_order(rng):
    mom, q0, w0 = np.array([1.0, 1.7, 2.4]), np.array([1.0, 0, 0, 0]), np.array([0.5, 1.0, -0.8])
    qo, wo = body_oracle(mom, q0, w0, np.array([0.0, 4.0]))
    errs = []
    for dt in [0.04, 0.02]:
        q, w = rotkit.spin_integrate(mom, q0, w0, dt, round(4.0 / dt), "rk4")
        errs.append(quat_dist(q[-1], qo[-1]))
    assert errs[1] < 1e-6 and 12 < errs[0] / errs[1] < 20, errs  # 2^4 = 16


def test_axisymmetric_body_precesses_steadily(rng):
    # I1 = I2 = a, I3 = c, body spin (wp, 0, w3) at t = 0: the body spin turns about e3
    # at W = (c - a) w3 / a, and q(t) = exp(t |L| / a about L) q0 exp(-t W about e3).
    a, c, wp, w3 = 1.0, 1.8, 0.6, 2.0
    q0 = Rotation.random(random_state=2)
    L = q0.apply([a * wp, 0.0, c * w3])
    W, rate = (c - a) * w3 / a, np.linalg.norm(L) / a
    t = np.linspace(0.0, 20.0, 81)
    want = (
        Rotation.from_rotvec(np.outer(rate * t, L / np.linalg.norm(L)))
        * q0
        * Rotation.from_rotvec(np.outer(-W * t, [0, 0, 1]))
    )
    want_q = np.roll(want.as_quat(), 1, axis=-1)
    want_wb = np.stack([wp * np.cos(W * t), wp * np.sin(W * t), np.full_like(t, w3)], axis=-1)
    for method, dt, tol in [("exact", 0.25, 1e-12), ("rk4", 1e-3, 1e-8)]:
        n = round(20.0 / dt)
        q, w = rotkit.spin_integrate([a, a, c], np.roll(q0.as_quat(), 1), q0.apply([wp, 0, w3]), dt, n, method)
        every = n // 80
        q, w = q[::every], w[::every]
        assert quat_dist(q, want_q).max() < tol, method
        assert np.abs(body_spin(q, w) - want_wb).max() < tol, method


# --------------------------------------------------------------------------- conservation


def test_exact_conserves_momentum_vector_and_energy_over_1e5_steps():
    mom = np.array([1.0, 2.0, 3.0])
    q0 = np.array([0.8, 0.2, -0.5, 0.1])
    w0 = np.array([0.5, -0.4, 0.6])
    q, w = rotkit.spin_integrate(mom, q0, w0, 1e-3, 100_000, "exact")
    E = rotkit.spin_energy(mom, q, w)
    L = rotkit.spin_momentum(mom, q, w)
    # The oracle for E and L: numpy on the returned states.
    R = scipy_rot(q).as_matrix()
    Jw = np.einsum("nij,j,nkj,nk->ni", R, mom, R, w)
    assert np.allclose(L, Jw, rtol=0, atol=1e-14)
    assert np.allclose(E, 0.5 * np.einsum("ni,ni->n", w, Jw), rtol=1e-14)
    assert np.abs(E / E[0] - 1).max() < 1e-12
    assert np.linalg.norm(L - L[0], axis=-1).max() < 1e-12 * np.linalg.norm(L[0])


def test_euler_gains_energy_and_drifts_toward_the_long_axis_rk4_does_not():
    # The slide: forward Euler's spin drifts toward a principal axis and gains
    # energy. With L held fixed (it is, exactly) E = |L|^2 / (2 D), D = |L|^2 / (2E)
    # the moment about the spin: E rises as the spin moves toward the axis of
    # least moment (the body's long axis, the major axis of its inertia ellipsoid).
    mom = np.array([1.0, 2.0, 3.0])
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    w0 = np.array([0.5, 0.5, 0.5])  # |L|^2 / (2E) = 2.33 > I2: circles the I = 3 axis
    dt, steps = 0.01, 20_000
    runs = {m: rotkit.spin_integrate(mom, q0, w0, dt, steps, m) for m in ["euler", "rk4", "exact"]}
    E = {m: rotkit.spin_energy(mom, *runs[m]) for m in runs}
    L = {m: np.linalg.norm(rotkit.spin_momentum(mom, *runs[m]), axis=-1) for m in runs}
    # Energy: Euler's rises (every 1000 steps), RK4's and the exact one's stay.
    assert np.all(np.diff(E["euler"][::1000]) > 0) and E["euler"][-1] > 1.2 * E["euler"][0]
    assert np.abs(E["rk4"] / E["rk4"][0] - 1).max() < 1e-8
    assert np.abs(E["exact"] / E["exact"][0] - 1).max() < 1e-13
    for m in runs:
        assert np.abs(L[m] / L[m][0] - 1).max() < 1e-13, m
    # The spin's direction in the body: its share along the least axis (x) grows
    # for Euler; |L|^2 / (2E) falls below I2, so it ends circling the least axis
    # (w_x keeps its sign over the last 2000 steps), which the exact solution never does.
    cos_x = {m: np.abs(body_spin(*runs[m])[:, 0]) / np.linalg.norm(runs[m][1], axis=-1) for m in runs}
    assert cos_x["euler"][-2000:].mean() > cos_x["euler"][:2000].mean() + 0.1
    assert abs(cos_x["exact"][-2000:].mean() - cos_x["exact"][:2000].mean()) < 0.02
    D_euler = L["euler"][-1] ** 2 / (2 * E["euler"][-1])
    assert D_euler < mom[1] < L["exact"][0] ** 2 / (2 * E["exact"][0])
    wx_late = body_spin(*runs["euler"])[-2000:, 0]
    assert np.all(wx_late > 0) or np.all(wx_late < 0)
    assert np.any(body_spin(*runs["exact"])[:, 0] > 0) and np.any(body_spin(*runs["exact"])[:, 0] < 0)


def test_implicit_is_stable_and_loses_energy():
    mom = np.array([1.0, 2.0, 3.0])
    w0 = np.array([0.5, 0.5, 0.5])
    for dt in [0.01, 0.1, 0.5]:
        q, w = rotkit.spin_integrate(mom, [1, 0, 0, 0], w0, dt, round(50 / dt), "implicit")
        E = rotkit.spin_energy(mom, q, w)
        assert np.all(np.isfinite(q)) and np.all(np.diff(E) < 1e-15), dt
        assert E[-1] < 0.99 * E[0], dt


# --------------------------------------------------------------------------- Dzhanibekov, big steps


def test_dzhanibekov_flip_exact_and_oracle_at_the_same_times():
    # A T-handle spun about its intermediate axis (y) with a 1e-2 wobble flips
    # over and back: the body-frame w_y changes sign, at the same times as the oracle's.
    mom = np.array([1.0, 2.6, 3.2])
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    w0 = np.array([1e-2, 10.0, 1e-2])
    dt, steps = 1e-3, 10_000
    q, w = rotkit.spin_integrate(mom, q0, w0, dt, steps, "exact")
    times = dt * np.arange(steps + 1)
    qo, wo = body_oracle(mom, q0, w0, times)
    wy, wyo = body_spin(q, w)[:, 1], body_spin(qo, wo)[:, 1]

    def crossings(y):
        i = np.nonzero(np.sign(y[1:]) != np.sign(y[:-1]))[0]
        return times[i] - y[i] * dt / (y[i + 1] - y[i])

    flips, flips_oracle = crossings(wy), crossings(wyo)
    assert len(flips) >= 3 and len(flips) == len(flips_oracle)
    assert np.abs(flips - flips_oracle).max() < 1e-7
    # (The flip amplifies the oracle's own error e^(3.3 t): 1e-8 near the separatrix.)
    assert np.abs(w - wo).max() < 1e-7 and quat_dist(q, qo).max() < 1e-7


def test_exact_is_independent_of_the_step(rng):
    mom, q0, w0 = random_bodies(rng, 5)
    q1, w1 = rotkit.spin_integrate(mom, q0, w0, 10.0, 1, "exact")
    qn, wn = rotkit.spin_integrate(mom, q0, w0, 1e-3, 10_000, "exact")
    assert quat_dist(q1[:, -1], qn[:, -1]).max() < 1e-13
    assert np.abs(w1[:, -1] - wn[:, -1]).max() < 1e-13
    for i in range(len(mom)):  # and both are the oracle's
        qo, wo = body_oracle(mom[i], q0[i], w0[i], np.array([0.0, 10.0]))
        assert quat_dist(q1[i, -1], qo[-1]) < 1e-10 and np.abs(w1[i, -1] - wo[-1]).max() < 1e-10


def test_big_steps_the_other_methods_drift_exact_does_not():
    mom = np.array([1.0, 2.0, 3.0])
    w0 = np.array([0.5, 0.5, 0.5])
    E0 = rotkit.spin_energy(mom, [1, 0, 0, 0], w0)
    drift = {}
    for m in METHODS:
        q, w = rotkit.spin_integrate(mom, [1, 0, 0, 0], w0, 0.2, 500, m)
        drift[m] = abs(rotkit.spin_energy(mom, q[-1], w[-1]) / E0 - 1)
    assert drift["exact"] < 1e-14
    assert min(drift["euler"], drift["rk4"], drift["implicit"]) > 1e-8


# --------------------------------------------------------------------------- shapes, batches, conventions


def test_shapes_broadcasting_and_batch_equals_single_calls(rng):
    mom, q0, w0 = random_bodies(rng, 8)
    mom, q0, w0 = mom.reshape(2, 4, 3), q0.reshape(2, 4, 4), w0.reshape(2, 4, 3)
    for m in METHODS:
        q, w = rotkit.spin_integrate(mom, q0, w0, 0.01, 7, m)
        assert q.shape == (2, 4, 8, 4) and w.shape == (2, 4, 8, 3) and q.dtype == np.float64
        assert np.array_equal(q[1, 2], rotkit.spin_integrate(mom[1, 2], q0[1, 2], w0[1, 2], 0.01, 7, m)[0])
        assert np.allclose(q[..., 0, :], q0) and np.array_equal(w[..., 0, :], w0)
    # trailing (3, 3) is a tensor, whatever it holds: three bodies' moments need a (3, 1, 3) array
    J = np.diag([1.0, 2.0, 3.0])
    assert rotkit.spin_integrate(J, q0[0, 0], w0[0, 0], 0.1, 2, "rk4")[0].shape == (3, 4)
    three = rotkit.spin_integrate(mom[0, :3, None], q0[0, :3, None], w0[0, :3, None], 0.1, 2, "rk4")[0]
    assert three.shape == (3, 1, 3, 4)
    # one inertia for many bodies, a tensor batch against a moments batch
    q, w = rotkit.spin_integrate([1.0, 2.0, 3.0], q0, w0, 0.01, 3, "exact")
    assert q.shape == (2, 4, 4, 4)
    assert rotkit.spin_energy(np.diag([1.0, 2.0, 3.0]), q, w).shape == (2, 4, 4)
    assert rotkit.spin_momentum([1.0, 2.0, 3.0], q, w).shape == (2, 4, 4, 3)
    assert isinstance(rotkit.spin_energy([1, 2, 3], [1, 0, 0, 0], [1, 0, 0]), float)
    # unit quaternion rows, consecutive rows on one hemisphere
    assert np.allclose(np.linalg.norm(q, axis=-1), 1, atol=1e-15)
    assert np.all(np.einsum("...i,...i->...", q[..., 1:, :], q[..., :-1, :]) >= 0)


def test_many_bodies_in_one_call_take_both_threads_and_agree(rng):
    mom, q0, w0 = random_bodies(rng, 10_000)
    q, w = rotkit.spin_integrate(mom, q0, w0, 1e-2, 20, "exact")
    for i in [0, 4999, 5000, 9999]:  # both halves of the split
        qi, wi = rotkit.spin_integrate(mom[i], q0[i], w0[i], 1e-2, 20, "exact")
        assert np.array_equal(q[i], qi) and np.array_equal(w[i], wi)


def test_energy_and_momentum_against_numpy(rng):
    R = Rotation.random(5, random_state=3)
    J = np.einsum("nij,nj,nkj->nik", R.as_matrix(), rng.uniform(1, 2, (5, 3)), R.as_matrix())
    J = 0.5 * (J + np.swapaxes(J, -1, -2))
    q = rng.normal(size=(5, 4))
    w = rng.normal(size=(5, 3))
    Rq = scipy_rot(q).as_matrix()
    L = np.einsum("nij,njk,nlk,nl->ni", Rq, J, Rq, w)
    assert np.allclose(rotkit.spin_momentum(J, q, w), L, atol=1e-14)
    assert np.allclose(rotkit.spin_energy(J, q, w), 0.5 * np.einsum("ni,ni->n", w, L), rtol=1e-14)
    # the 'exact' spin of a tensor body conserves both
    qs, ws = rotkit.spin_integrate(J, q, w, 0.7, 30, "exact")
    Ls = rotkit.spin_momentum(J[:, None], qs, ws)
    assert np.abs(Ls - L[:, None]).max() < 1e-13 * np.abs(L).max()


# --------------------------------------------------------------------------- bad input


GOOD = dict(inertia=[1.0, 2.0, 3.0], q0=[1.0, 0, 0, 0], omega0=[0.1, 0.2, 0.3], dt=0.01, steps=5)


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(inertia=[1.0, 0.0, 1.0]), "argument 'inertia' has a principal moment <= 0"),
        (dict(inertia=[1.0, -2.0, 2.0]), "argument 'inertia' has a principal moment <= 0"),
        (dict(inertia=[1.0, 1.0, 2.1]), "argument 'inertia' violates the triangle inequality"),
        (dict(inertia=[[1.0, 0.1, 0], [0, 1, 0], [0, 0, 1]]), "argument 'inertia' is not a symmetric tensor"),
        (dict(inertia=np.diag([1.0, 1.0, 3.0])), "argument 'inertia' violates the triangle inequality"),
        (dict(inertia=np.diag([1.0, -1.0, 1.0])), "argument 'inertia' has a principal moment <= 0"),
        (dict(inertia=[1.0, np.nan, 3.0]), "argument 'inertia' contains NaN"),
        (dict(inertia=[1.0, 2.0, np.inf]), "argument 'inertia' contains inf"),
        (dict(inertia=[1.0, 2.0]), "argument 'inertia' must have shape"),
        (dict(q0=[0.0, 0, 0, 0]), "argument 'q0' is a zero quaternion"),
        (dict(q0=[1.0, np.nan, 0, 0]), "argument 'q0' contains NaN"),
        (dict(q0=[1.0, 0, 0]), "argument 'q0' must have shape"),
        (dict(omega0=[0.0, np.inf, 0]), "argument 'omega0' contains inf"),
        (dict(omega0=[0.0, np.nan, 0]), "argument 'omega0' contains NaN"),
        (dict(omega0=np.zeros((2, 3)), q0=np.ones((3, 4))), "leading shapes do not broadcast"),
        (dict(steps=0), "argument 'steps' must be at least 1"),
        (dict(steps=-3), "argument 'steps' must be at least 1"),
        (dict(dt=np.nan), "argument 'dt' must be finite"),
        (dict(dt=np.inf), "argument 'dt' must be finite"),
        (dict(method="verlet"), "argument 'method' must be 'euler', 'rk4', 'implicit' or 'exact'"),
    ],
)
def test_spin_integrate_bad_input_names_the_argument(change, message):
    with pytest.raises(ValueError, match="spin_integrate: " + message.replace("(", r"\(")):
        rotkit.spin_integrate(**{**GOOD, **change})


def test_bad_body_in_a_batch_is_named_by_index():
    mom = np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [1.0, 1.0, 5.0], [1.0, 2.0, 3.0]])
    with pytest.raises(ValueError, match=r"argument 'inertia' violates the triangle inequality.* at index \(2,\)"):
        rotkit.spin_integrate(mom, [1, 0, 0, 0], [0, 0, 1], 0.1, 2, "exact")


@pytest.mark.parametrize("fn", [rotkit.spin_energy, rotkit.spin_momentum])
@pytest.mark.parametrize(
    "args, message",
    [
        (([1.0, 2.0, 4.0], [1, 0, 0, 0], [1, 0, 0]), "argument 'inertia' violates the triangle inequality"),
        (([1.0, 0.0, 1.0], [1, 0, 0, 0], [1, 0, 0]), "argument 'inertia' has a principal moment <= 0"),
        (([[1.0, 0, 0.2], [0, 1, 0], [0, 0, 1]], [1, 0, 0, 0], [1, 0, 0]), "argument 'inertia' is not a symmetric"),
        (([1.0, 2.0, 3.0], [0, 0, 0, 0], [1, 0, 0]), "argument 'q' is a zero quaternion"),
        (([1.0, 2.0, 3.0], [1, 0, 0, 0], [1, np.nan, 0]), "argument 'omega' contains NaN"),
        (([1.0, 2.0, 3.0], [1, 0, np.inf, 0], [1, 0, 0]), "argument 'q' contains inf"),
    ],
)
def test_energy_and_momentum_bad_input_names_the_argument(fn, args, message):
    with pytest.raises(ValueError, match=f"{fn.__name__}: {message}"):
        fn(*args)


def test_exact_satisfies_the_equations_of_motion_along_the_flip():
    # Along the Dzhanibekov flip the oracle's own error grows like e^(5.5 t): check
    # the exact solution locally instead, by 6th-order central differences at many
    # times: J dw/dt = (J w) x w (body) and dq/dt = 1/2 (0, omega) q (world).
    mom = np.array([1.0, 2.6, 3.2])
    q0, w0 = np.array([1.0, 0.0, 0.0, 0.0]), np.array([1e-2, 10.0, 1e-2])
    h, centers = 1e-4, np.linspace(0.5, 9.5, 37)
    offsets = np.array([-3, -2, -1, 1, 2, 3])
    weights = np.array([-1, 9, -45, 45, -9, 1]) / (60 * h)
    worst_w = worst_q = 0.0
    for tc in centers:
        # one step of dt = t: the exact state at t
        t = tc + offsets * h
        states = [rotkit.spin_integrate(mom, q0, w0, ti, 1, "exact") for ti in np.r_[tc, t]]
        q = np.array([s[0][-1] for s in states])
        w = np.array([s[1][-1] for s in states])
        q[1:] *= np.sign(np.einsum("i,ni->n", q[0], q[1:]))[:, None]  # one hemisphere
        wb = body_spin(q, w)
        dwb = weights @ wb[1:]
        dq = weights @ q[1:]
        worst_w = max(worst_w, np.abs(mom * dwb - np.cross(mom * wb[0], wb[0])).max() / (mom[1] * 100))
        worst_q = max(worst_q, np.abs(dq - 0.5 * hamilton(np.r_[0.0, w[0]], q[0])).max() / 10)
    assert worst_w < 1e-10 and worst_q < 1e-10, (worst_w, worst_q)  # measured 3e-12, 6e-12


@pytest.mark.parametrize("signs", [(1, 1, 1), (-1, 1, 1), (1, -1, -1), (-1, -1, 1)])
def test_exact_on_the_separatrix_itself(signs):
    # I = (0.5, 1, 1.125), body spin (0.75, y, 1): (I2 - I1) I1 w1^2 = (I3 - I2) I3 w3^2 in
    # binary, so |L|^2 = 2 E I2 exactly (k = 1: sn = tanh, cn = dn = sech): the spin
    # runs into the intermediate axis forever. Against the oracle over 10 s.
    mom = np.array([0.5, 1.0, 1.125])
    w0 = np.array([0.75, 0.25, 1.0]) * signs
    m = mom * w0
    assert np.dot(m, m) == np.dot(m, w0) * mom[1]  # on the separatrix, exactly
    times = np.linspace(0.0, 10.0, 41)
    q, w = rotkit.spin_integrate(mom, [1, 0, 0, 0], w0, 0.25, 40, "exact")
    qo, wo = body_oracle(mom, [1, 0, 0, 0], w0, times)
    assert quat_dist(q, qo).max() < 1e-10 and np.abs(w - wo).max() < 1e-10
    wb = body_spin(q, w)
    assert abs(wb[-1, 1]) > 0.99 * np.linalg.norm(m) / mom[1]  # at the intermediate axis by then
