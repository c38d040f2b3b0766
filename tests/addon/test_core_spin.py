"""core.spin (Bake Free Spin's logic) without Blender: the channels reproduce the world motion through a
parent space and delta transforms (composed here with SciPy's rotations), the velocities of two poses,
the drift series, bad input; the Spin Report's PNG (features/spin/plot.py, matplotlib)."""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon.core import spin
from addon.core.screw import Deltas


def _rot(q):
    return Rotation.from_quat(np.roll(np.asarray(q, dtype=np.float64), -1, axis=-1))


def _basis(loc, q, scale, d: Deltas | None):
    """Blender's matrix_basis with deltas: T(loc + dloc) R(dq) R(q) S(scale * dscale)."""
    m = np.eye(4)
    dl, dq, ds = (np.zeros(3), [1.0, 0, 0, 0], np.ones(3)) if d is None else (d.location, d.rotation, d.scale)
    m[:3, :3] = (_rot(dq) * _rot(q)).as_matrix() @ np.diag(np.asarray(scale) * ds)
    m[:3, 3] = np.asarray(loc) + dl
    return m


BODY = spin.Body(2.0, np.array([0.3, -0.2, 1.1]), np.array([1.0, 2.0, 2.5]),
                 Rotation.from_euler("xyz", [0.3, 0.2, -0.4]).as_quat()[[3, 0, 1, 2]])


@pytest.mark.parametrize("mirror", [False, True])
@pytest.mark.parametrize("with_deltas", [False, True])
def test_channels_move_the_object_along_the_world_motion(mirror, with_deltas):
    opts = spin.SpinOptions(1, 30, 24.0, substeps=4)
    motion = spin.simulate(BODY, [1.0, 4.0, -2.0], [0.5, 0.0, -1.0], opts)
    p = np.eye(4)
    p[:3, :3] = 1.7 * Rotation.from_euler("zyx", [0.5, -0.3, 1.2]).as_matrix() @ np.diag([1, 1, -1 if mirror else 1])
    p[:3, 3] = [2.0, -1.0, 0.5]
    d = Deltas(np.array([0.1, 0.2, -0.3]), Rotation.from_euler("x", 0.4).as_quat()[[3, 0, 1, 2]],
               np.array([1.0, 1.5, 0.5])) if with_deltas else None
    loc0, q0, scale = np.array([0.4, 0.5, -0.6]), Rotation.from_euler("y", 1.0).as_quat()[[3, 0, 1, 2]], [2.0, 1.0, 3.0]
    loc, q = spin.channels(motion, p, loc0, q0, d, "Ob")
    w0 = p @ _basis(loc0, q0, scale, d)
    c0 = motion.center[0]
    for k in range(len(motion.frames)):
        dk = np.eye(4)  # x -> c_k + Q_k (x - c_0)
        dk[:3, :3] = _rot(motion.rotation[k]).as_matrix()
        dk[:3, 3] = motion.center[k] - dk[:3, :3] @ c0
        got = p @ _basis(loc[:, k], q[k], scale, d)
        assert np.abs(got - dk @ w0).max() < 1e-12, k


def test_simulate_samples_once_a_frame_and_moves_the_center_linearly():
    opts = spin.SpinOptions(5, 15, 30.0, substeps=3, method="rk4")
    m = spin.simulate(BODY, [0.0, 3.0, 0.0], [1.0, 2.0, 3.0], opts)
    assert np.array_equal(m.frames, np.arange(5.0, 16.0))
    assert np.allclose(m.center - BODY.center, np.outer(np.arange(11) / 30.0, [1, 2, 3]), atol=1e-15)
    assert np.allclose(m.rotation[0], [1, 0, 0, 0])
    assert np.all(np.einsum("ij,ij->i", m.rotation[1:], m.rotation[:-1]) > 0)


def test_exact_needs_no_substeps_and_rk4_converges_to_it():
    """The exact method is evaluated once a frame whatever the sub-steps (its closed form); RK4 with
    sub-steps approaches it (fourth order: 2x the sub-steps, ~16x closer)."""
    w0 = spin.world_omega([0.3, 5.0, 0.2], "LOCAL", BODY.frame)
    one = spin.simulate(BODY, w0, [0, 0, 0], spin.SpinOptions(1, 49, 24.0, substeps=1))
    eight = spin.simulate(BODY, w0, [0, 0, 0], spin.SpinOptions(1, 49, 24.0, substeps=8))
    assert np.abs(one.rotation - eight.rotation).max() < 1e-13
    errs = []
    for sub in (4, 8):
        rk = spin.simulate(BODY, w0, [0, 0, 0], spin.SpinOptions(1, 49, 24.0, substeps=sub, method="rk4"))
        errs.append(np.abs(rk.rotation - one.rotation).max())
    assert 10 < errs[0] / errs[1] < 24, errs


def test_velocities_from_two_poses():
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    q_a = Rotation.from_rotvec(-0.05 * axis) * Rotation.from_euler("z", 0.3)
    q_b = Rotation.from_rotvec(0.05 * axis) * Rotation.from_euler("z", 0.3)
    w, v = spin.velocities_from_poses(q_a.as_quat()[[3, 0, 1, 2]], -q_b.as_quat()[[3, 0, 1, 2]], [0, 0, 0], [1, 2, 3],
                                      0.5)
    assert np.allclose(w, 0.2 * axis, atol=1e-14) and np.allclose(v, [2, 4, 6])


def test_world_omega_in_local_axes():
    q = Rotation.from_euler("z", 90, degrees=True).as_quat()[[3, 0, 1, 2]]
    assert np.allclose(spin.world_omega([1.0, 0, 0], "LOCAL", q), [0, 1, 0])
    assert np.allclose(spin.world_omega([1.0, 0, 0], "WORLD", q), [1, 0, 0])


def test_bad_input():
    with pytest.raises(spin.SpinError, match="frame range 5-5 is empty"):
        spin.SpinOptions(5, 5, 24.0).check()
    with pytest.raises(spin.SpinError, match="sub-steps"):
        spin.SpinOptions(1, 5, 24.0, substeps=0).check()
    with pytest.raises(spin.SpinError, match="three finite"):
        spin.simulate(BODY, [np.nan, 0, 0], [0, 0, 0], spin.SpinOptions(1, 5, 24.0))
    with pytest.raises(spin.SpinError, match="Ob: its parent space is scaled unevenly"):
        spin.parent_similarity(np.diag([1.0, 2.0, 1.0, 1.0]), "Ob")
    r = SimpleNamespace(mass=0.0, principal_moments=[0, 0, 0], center_of_mass=[0, 0, 0],
                        principal_orientation=[1, 0, 0, 0])
    with pytest.raises(spin.SpinError, match="Flat: its mesh encloses no volume"):
        spin.Body.of(r, "Flat")


def test_drift_series_show_what_each_method_does():
    # Near the intermediate axis: forward Euler gains energy, the implicit step loses it, exact keeps it.
    omega = spin.world_omega([0.05, 6.0, 0.02], "LOCAL", BODY.frame)
    d = spin.drift(BODY, omega, 1 / 120, 1200)
    assert d.energy["euler"][-1] > 1e-3 and d.energy["implicit"][-1] < -1e-4
    assert np.abs(d.energy["exact"]).max() < 1e-12 and np.abs(d.momentum["exact"]).max() < 1e-12
    assert np.abs(d.energy["rk4"]).max() < np.abs(d.energy["euler"]).max()
    # The polhode of the exact spin stays on the energy ellipsoid w . J w = 2 E.
    wb = d.body_omega["exact"]
    assert np.allclose(np.einsum("ij,j,ij->i", wb, BODY.moments, wb), 2 * d.energy0, rtol=1e-12)


def test_report_png(tmp_path):
    from addon.features.spin import plot

    d = spin.drift(BODY, [0.1, 5.0, 0.0], 1 / 60, 120)
    path = plot.write_png(d, tmp_path / "r.png", title="test")
    data = (tmp_path / "r.png").read_bytes()
    assert path.endswith("r.png") and data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
