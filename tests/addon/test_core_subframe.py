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


def quat_curves(every):
    """The fast spin as four Bezier quaternion curves keyed on every frame (slopes by central differences,
    handles at a third of the key intervals), as the keyframe arrays fcurves_sample takes."""
    h = 1e-4
    v = quat_source(every)
    slope = (quat_source(every + h) - quat_source(every - h)) / (2 * h)
    hl, hr = fitting.fitted_handles(every, v, slope, slope)
    return fitting.curve_arrays(every, v, hl, hr)


@pytest.mark.parametrize(("mode", "tol", "rounds"), [("XYZ", TOL, 64), ("ZXY", TOL, 64), ("AXIS_ANGLE", TOL, 64),
                                                    ("YZX", TOL / 50, 3), ("XZY", TOL / 50, 64)])
def test_keys_between_frames_of_a_measured_every_frame_pass_are_the_general_loops(mode, tol, rounds):
    # Keys on every frame measured by the native pass (fs.angles) take choose_keys' interval-by-interval
    # refinement; without the measurement the general loop runs. Both must place the same keys, and the
    # result must keep the tolerance at 64 samples a frame against the source curves.
    every = np.arange(1.0, 31.0)
    arrays = quat_curves(every)
    rows = np.arange(4, dtype=np.int32)
    held = np.array([1.0, 0.0, 0.0, 0.0])
    fs, grid = fitting.convert_fitted_curves(arrays, rows, held, every, np.ones(len(every), bool), "QUATERNION",
                                             mode, ID, ID, check=True)
    assert fs.angles is not None and np.any(fs.angles > tol)  # some frame intervals stray

    curves = fitting.KeySubsetSampler(arrays)

    def sample(t):
        out = np.repeat(held[:, None], len(t), axis=1)
        out[rows] = curves(t)
        return out

    more = fitting.SourceSampler(sample, grid, None, "QUATERNION", mode, ID, ID, keys=fs.values)
    fast = fitting.choose_keys("every", every, every, fs, grid, mode, ID, tol, 1, more, max_rounds=rounds)
    plain_fs = fitting.FittedSource(fs.values, fs.left, fs.right, fs.original, None, None)
    slow = fitting.choose_keys("every", every, every, plain_fs, grid, mode, ID, tol, 1, more, max_rounds=rounds)
    assert fast.subframe_keys > 0 and fast.subframe_keys == slow.subframe_keys
    for a, b in ((fast.frames, slow.frames), (fast.values, slow.values), (fast.left, slow.left),
                 (fast.right, slow.right)):
        np.testing.assert_array_equal(a, b)
    assert fast.subframe == slow.subframe and fast.worst_time == slow.worst_time
    # Independently: the new curves against the source's rotations (their own evaluation, quaternions
    # normalized) at 64 samples a frame.
    hl, hr = fitting.fitted_handles(fast.frames, fast.values, fast.left, fast.right)
    fine = np.arange(1.0, 30.0 + 1e-9, 1 / 64)
    got = rotation_modes.quats_from_channels(fitting.evaluate_curves(fitting.curve_arrays(
        fast.frames, fast.values, hl, hr), fine), mode)
    src = fitting.evaluate_curves(arrays, fine).T
    src /= np.linalg.norm(src, axis=1)[:, None]
    worst = float(np.max(rotkit.quat_angle(got, src)))
    if rounds >= 64:
        assert worst < 1.25 * tol
    else:  # stopped after `rounds` rounds: some interval still strays, as the report says
        assert fast.subframe > tol and worst >= fast.subframe * 0.9


def test_a_key_subset_samples_like_all_keys():
    every = np.arange(1.0, 301.0)
    arrays = quat_curves(every)
    for t in (np.array([5.25, 5.5, 17.125, 200.0]), np.array([-3.0, 0.5, 300.0, 310.0]), np.array([150.5])):
        sub = fitting.KeySubsetSampler(arrays).subset(t)
        assert len(sub["co"]) < len(arrays["co"]) / 4
        np.testing.assert_array_equal(fitting.evaluate_curves(sub, t), fitting.evaluate_curves(arrays, t))
    # Linear extrapolation past the ends uses the end keys' handles: kept.
    lin = dict(arrays, extrapolation=np.ones(4, dtype=np.int32))
    t = np.array([-3.0, 310.0])
    np.testing.assert_array_equal(fitting.KeySubsetSampler(lin)(t),
                                  fitting.evaluate_curves(lin, t))


def test_a_key_subset_of_curves_keyed_at_different_frames():
    a, b = quat_curves(np.arange(1.0, 201.0)), quat_curves(np.arange(1.0, 301.0, 1.5))
    both = {name: np.concatenate([a[name][:2 * 200], b[name][2 * 200:]]) for name in ("co", "handle_left",
                                                                                      "handle_right", "interpolation")}
    both.update(key_counts=np.array([200, 200, 200, 200], dtype=np.int32), extrapolation=np.zeros(4, np.int32))
    t = np.array([3.3, 77.7, 150.01, 199.5, 250.0])
    sub = fitting.KeySubsetSampler(both).subset(t)
    assert len(sub["co"]) < len(both["co"]) / 4
    np.testing.assert_array_equal(fitting.evaluate_curves(sub, t), fitting.evaluate_curves(both, t))
