"""core.conversion's sub-frame fitting and core.screw's turn splitting, on analytic motions checked with
SciPy (no Blender)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from addon.core import fitting, rotation_modes, screw

ORDERS = rotation_modes.EULER_ORDERS
TOL = np.radians(0.01)
ID = rotation_modes.IDENTITY_Q


def wxyz(r: Rotation) -> np.ndarray:
    return np.roll(r.as_quat(), 1, axis=-1)


def fast_motion(t):
    """A fast tumbling spin: 1.8 rad a frame about a wobbling axis (SciPy rotations at frames t)."""
    axis = np.column_stack([0.3 * np.sin(0.4 * t), 0.2 * np.cos(0.3 * t), np.ones_like(t)])
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    return Rotation.from_rotvec(axis * (1.8 * t)[:, None]) * Rotation.from_euler("x", (0.5 * np.sin(0.7 * t))[:, None])


def quat_source(t):
    """The fast motion as continuous quaternion channels (4, M)."""
    return rotkit.quat_continuity(wxyz(fast_motion(np.asarray(t, dtype=np.float64)))).T


def fitted_conversion(mode, every, density="every", tolerance=TOL, start=None):
    grid = fitting.subframe_grid(every)
    src = quat_source(grid.times)
    if start is not None:  # the first sample's hemisphere as given
        src = src * np.sign(src[0, 0])
    fs = fitting.convert_fitted(src, grid, "QUATERNION", mode, ID, ID)
    more = fitting.SourceSampler(quat_source, grid, fs.dense, "QUATERNION", mode, ID, ID)
    fk = fitting.choose_keys(density, every[[0, -1]], every, fs, grid, mode, ID, tolerance, 1, more)
    hl, hr = fitting.fitted_handles(fk.frames, fk.values, fk.left, fk.right)
    return fk, fitting.curve_arrays(fk.frames, fk.values, hl, hr)


def worst_angle(arrays, mode, t):
    now = fitting.evaluate_curves(arrays, t)
    q = rotation_modes.quats_from_channels(now, mode)
    return float(np.max(rotkit.quat_angle(q, wxyz(fast_motion(t)))))


@pytest.mark.parametrize("mode", ["QUATERNION", "AXIS_ANGLE", *ORDERS])
def test_fitted_keys_follow_a_fast_spin_between_frames(mode):
    every = np.arange(1.0, 21.0)
    fine = np.arange(1.0, 20.0 + 1e-9, 1 / 64)  # 64 a frame: finer than the fit's own check
    fk, arrays = fitted_conversion(mode, every)
    # Linear keys on every frame (the conversion before) are exact at the frames only.
    linear = fitting.curve_arrays(every, fk.values[:, np.isin(fk.frames, every)], interpolation="LINEAR")
    assert worst_angle(linear, mode, every) < 1e-5 and worst_angle(linear, mode, fine) > np.radians(1.0)
    assert worst_angle(arrays, mode, every) < 1e-5
    # Every key interval is checked at 8 samples at least; the peaks between them stay near the tolerance.
    assert worst_angle(arrays, mode, fine) < 1.25 * TOL, np.degrees(worst_angle(arrays, mode, fine))
    assert fk.subframe_keys > 0  # 103 degrees a frame: keys between frames where a frame's curve strays
    grid = fitting.subframe_grid(every)
    assert worst_angle(arrays, mode, grid.times[grid.check]) < np.radians(0.01) + 1e-9


@pytest.mark.parametrize("mode", ["QUATERNION", "XYZ", "ZXY"])
def test_adaptive_keys_are_fewer_and_keep_the_tolerance(mode):
    every = np.arange(1.0, 41.0)
    grid = fitting.subframe_grid(every)
    t_check = grid.times[grid.check]
    tol = np.radians(0.05)
    dense, arrays = fitted_conversion(mode, every, "every", tol)
    sparse, arrays_a = fitted_conversion(mode, every, "adaptive", tol)
    assert worst_angle(arrays_a, mode, t_check) <= tol and worst_angle(arrays, mode, t_check) <= tol
    assert len(sparse.frames) <= len(dense.frames)


def test_one_sided_slopes_of_a_kink_and_a_smooth_curve():
    every = np.arange(0.0, 6.0)
    grid = fitting.subframe_grid(every)
    t = grid.times
    v = np.vstack([np.sin(t), np.abs(t - 3.0)])
    left, right = fitting.one_sided_slopes(v, grid)
    assert np.allclose(left[0], np.cos(every), atol=1e-6) and np.allclose(right[0], np.cos(every), atol=1e-6)
    assert left[1, 3] == pytest.approx(-1.0) and right[1, 3] == pytest.approx(1.0)


def test_fitted_handles_make_a_cubic_hermite_in_time():
    # Keys of t^3 with its exact slopes: the Bezier curves through the handles are t^3 itself.
    f = np.array([0.0, 1.0, 3.0, 3.5])
    hl, hr = fitting.fitted_handles(f, f[None] ** 3, 3 * f[None] ** 2, 3 * f[None] ** 2)
    t = np.linspace(0, 3.5, 200)
    got = fitting.evaluate_curves(fitting.curve_arrays(f, f[None] ** 3, hl, hr), t)[0]
    assert np.allclose(got, t ** 3, atol=1e-4 * 43)  # float32 keys


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("frames", [10, 4])  # 102 and 255 degrees a frame
def test_a_1020_degree_spin_keeps_its_turns_in_every_order(order, frames):
    every = np.arange(0.0, frames + 1.0)
    grid = fitting.subframe_grid(every)
    z = np.radians(1020.0) * grid.times / frames
    src = np.vstack([0.05 * np.sin(grid.times), 0.03 * np.cos(grid.times), z])  # XYZ Euler, nearly about Z
    fs = fitting.convert_fitted(src, grid, "XYZ", order, ID, ID)
    zi = order.index("Z")
    assert np.degrees(fs.values[2, -1] - fs.values[2, 0]) == pytest.approx(1020.0, abs=5.0), order
    # ... and the round trip back to XYZ gives the source's angles (SciPy's rotations agree on the way).
    q = rotation_modes.quats_from_channels(fs.values, order)
    r = Rotation.from_euler(order.lower(), fs.values.T[:, [("XYZ".index(a)) for a in order]])
    assert np.allclose(rotkit.quat_angle(q, wxyz(r)), 0, atol=1e-9) and zi >= 0
    back = fitting.convert_fitted(np.vstack([np.interp(grid.times, every, v) for v in fs.values]), grid,
                                     order, "XYZ", ID, ID)
    assert np.allclose(back.values, src[:, grid.at], atol=1e-6)


def test_turn_frames_are_the_fewest_whole_frames_within_half_a_turn():
    keys = np.array([0.0, 10.0, 12.0])
    times = screw.turn_samples(keys)
    angle = np.where(times <= 10, 3 * np.pi * times / 10, 3 * np.pi + 0.1 * (times - 10))
    q = wxyz(Rotation.from_rotvec(np.outer(angle, [0, 0, 1])))
    added = screw.turn_frames(keys, times, q)
    assert added.tolist() == [3.0, 6.0, 9.0]  # 3 pi in 10 frames: under pi needs 4 pieces of whole frames
    cut = np.r_[0.0, added, 10.0]
    assert np.all(np.diff(3 * np.pi * cut / 10) < np.pi)
    assert len(screw.turn_frames(np.array([0.0, 10.0]), screw.turn_samples([0.0, 10.0]),
                                 wxyz(Rotation.from_rotvec(np.outer(np.linspace(0, 3, 81), [1, 0, 0]))))) == 0
