"""rotkit.fitted_conversion / fitted_conversion_of_samples / fit_grid_times against SciPy's rotations and
numpy formulas: the new channels at the frames, their slopes, the original rotations, the check."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
ID = np.array([1.0, 0.0, 0.0, 0.0])


def wxyz(r: Rotation) -> np.ndarray:
    return np.roll(r.as_quat(), 1, axis=-1)


def linear_curves(frames, values):
    """LINEAR F-curve arrays of channels values (k, K) keyed at frames (K,)."""
    k, n = values.shape
    co = np.vstack([np.column_stack([frames, v]) for v in values])
    return dict(co=co, handle_left=co, handle_right=co, interpolation=np.ones(k * n, np.int32),
                key_counts=np.full(k, n, np.int32), extrapolation=np.zeros(k, np.int32))


def piecewise_linear(frames, values, t):
    return np.vstack([np.interp(t, frames, v) for v in values])


def test_the_grid_is_sorted_frames_their_neighbours_and_the_check_samples():
    every = np.array([0.0, 1.0, 2.0, 2.5, 4.0])
    kinks = np.array([1, 0, 0, 1, 1], np.int32)
    eps = 1e-3 * min(1.0, 0.5 * 8)
    check = np.r_[(every[:-1, None] + np.diff(every)[:, None] * (np.arange(8) / 8)).ravel(), every[-1]]
    want = np.sort(np.r_[check, every - eps, every + eps, every[kinks == 1] - 2 * eps, every[kinks == 1] + 2 * eps])
    assert np.array_equal(rotkit.fit_grid_times(every, kinks, 8), want)


@pytest.mark.parametrize("order", ORDERS)
def test_euler_keys_to_quaternions_and_back_against_scipy(order):
    # Linear XYZ keys of a brisk tumble; at every frame the converted channels are the rotation SciPy makes of
    # the keys there, their slopes SciPy's derivative of it (one-sided at the keys), and the originals at the
    # check samples SciPy's rotations there.
    rng = np.random.default_rng(4)
    kf = np.array([1.0, 5.0, 9.0, 14.0, 20.0])
    vals = rng.uniform(-2.5, 2.5, (3, len(kf)))
    every = np.arange(1.0, 21.0)
    kinks = np.isin(every, kf).astype(np.int32)
    r = rotkit.fitted_conversion(**linear_curves(kf, vals), rows=np.arange(3, dtype=np.int32), held=np.zeros(3),
                                 every=every, kinks=kinks, subframes=8, source_mode="XYZ", mode=order,
                                 delta_source=ID, delta_target=ID)

    def source(t):
        return Rotation.from_euler("xyz", piecewise_linear(kf, vals, t).T)

    ours = Rotation.from_euler(order.lower(), r["values"].T[:, ["XYZ".index(a) for a in order]])
    assert np.max((ours.inv() * source(every)).magnitude()) < 1e-6
    # Slopes: the channels moved along them by h either side of each frame are the rotation SciPy makes of
    # the keys there, to O(h^2) (one-sided at the keys: left before, right after); the motion moves by ~h.
    h = 1e-3
    cols = ["XYZ".index(a) for a in order]
    for side, key in ((-1, "left"), (1, "right")):
        moved = Rotation.from_euler(order.lower(), (r["values"] + side * h * r[key]).T[:, cols])
        off = (moved.inv() * source(every + side * h)).magnitude()
        still = (ours.inv() * source(every + side * h)).magnitude()
        moving = still > 1e-4
        assert np.max(off) < 1e-5 and np.all(off[moving] < 0.05 * still[moving]), (key, off.max())
    t = r["check_times"]
    assert np.allclose(t, np.r_[(every[:-1, None] + np.arange(8) / 8).ravel(), every[-1]])
    d = np.abs(np.sum(r["original"] * wxyz(source(t)), axis=1))
    assert np.all(d > 1 - 1e-12)
    # The check: Hermite curves in time through the values with those slopes, read as rotations, against SciPy.
    seg = np.clip(np.searchsorted(every, t, side="right") - 1, 0, len(every) - 2)
    u = t - every[seg]
    v32 = r["values"].astype(np.float32).astype(np.float64)
    now = ((2 * u**3 - 3 * u**2 + 1) * v32[:, seg] + (-2 * u**3 + 3 * u**2) * v32[:, seg + 1]
           + (u**3 - 2 * u**2 + u) * r["right"][:, seg] + (u**3 - u**2) * r["left"][:, seg + 1])
    herm = Rotation.from_euler(order.lower(), now.T[:, ["XYZ".index(a) for a in order]])
    assert np.allclose(r["angles"], (herm.inv() * source(t)).magnitude(), atol=1e-9)
    # ... and back to XYZ: the keys' rotations, on a continuous branch (no whole-turn jumps between frames).
    q = rotkit.fitted_conversion_of_samples(
        np.vstack([np.interp(rotkit.fit_grid_times(every, kinks, 8), every, v) for v in r["values"]]),
        every, kinks, 8, order, "XYZ", ID, ID)["values"]
    assert np.max(np.abs(np.diff(q, axis=1))) < 2 * np.pi - 1.0
    assert np.max((Rotation.from_euler("xyz", q.T).inv() * source(every)).magnitude()) < 1e-5


def test_a_fast_spin_keeps_its_turns_and_deltas_apply():
    # 2.9 rad a frame about Z as quaternion samples, with a delta rotation: XYZ channels carry the source
    # delta less the target's, z keeps every turn (29 rad over 10 frames) and its slope is the spin's.
    every = np.arange(0.0, 11.0)
    kinks = np.zeros(len(every), np.int32)
    t = rotkit.fit_grid_times(every, kinks, 8)
    spin = Rotation.from_rotvec(np.outer(2.9 * t, [0, 0, 1]))
    d = Rotation.from_rotvec([0.0, 0.0, 0.4])
    src = rotkit.quat_continuity(wxyz(spin)).T
    r = rotkit.fitted_conversion_of_samples(src, every, kinks, 8, "QUATERNION", "XYZ", wxyz(d), ID, dense=True)
    assert np.allclose(r["values"][2], 0.4 + 2.9 * every, atol=1e-5)
    assert np.allclose(r["left"][2], 2.9, atol=1e-5) and np.allclose(r["right"][2], 2.9, atol=1e-5)
    assert r["dense"].shape == (3, len(t)) and np.all(np.diff(r["dense"][2]) > 0)


def test_the_fused_pass_equals_sampling_first():
    rng = np.random.default_rng(9)
    kf = np.array([1.0, 3.0, 7.0, 12.0])
    vals = rng.normal(0, 1.5, (4, len(kf))) + np.array([[2.0], [0], [0], [0]])
    every = np.arange(1.0, 13.0)
    kinks = np.isin(every, kf).astype(np.int32)
    arrays = linear_curves(kf, vals)
    a = rotkit.fitted_conversion(**arrays, rows=np.arange(4, dtype=np.int32), held=np.zeros(4), every=every,
                                 kinks=kinks, subframes=8, source_mode="QUATERNION", mode="ZXY", delta_source=ID,
                                 delta_target=ID)
    src = rotkit.fcurves_sample(frames=rotkit.fit_grid_times(every, kinks, 8), **arrays)
    b = rotkit.fitted_conversion_of_samples(src, every, kinks, 8, "QUATERNION", "ZXY", ID, ID, check=True)
    for key in ("values", "original", "check_times"):
        assert np.array_equal(a[key], b[key]), key
    # The fused pass takes its slopes from the curves (analytic), the other from +-eps samples: O(eps^2) apart.
    for key in ("left", "right"):
        assert np.allclose(a[key], b[key], rtol=0, atol=1e-5), key
    assert np.allclose(a["angles"], b["angles"], rtol=0, atol=1e-6)


def bezier_curves(frames, values, slopes_in, slopes_out, reach=0.4):
    """BEZIER F-curve arrays of channels values (k, K) keyed at frames (K,), each key's handles `reach` of its
    neighbouring intervals long (not 1/3: x(t) is then a true cubic) and sloped slopes_in / slopes_out (k, K)."""
    k, n = values.shape
    gaps = np.diff(frames)
    before, after = reach * np.r_[gaps[0], gaps], reach * np.r_[gaps, gaps[-1]]
    co = np.vstack([np.column_stack([frames, v]) for v in values])
    pairs = zip(values, slopes_in, strict=True)
    hl = np.vstack([np.column_stack([frames - before, v - si * before]) for v, si in pairs])
    pairs = zip(values, slopes_out, strict=True)
    hr = np.vstack([np.column_stack([frames + after, v + so * after]) for v, so in pairs])
    return dict(co=co, handle_left=hl, handle_right=hr, interpolation=np.full(k * n, 2, np.int32),
                key_counts=np.full(k, n, np.int32), extrapolation=np.zeros(k, np.int32))


def bezier_values(arrays, t):
    """(k, T) values of bezier_curves' curves at times t (inside the keys), by bisection on x(u) (numpy; an
    evaluator of its own, not rotkit's)."""
    counts = arrays["key_counts"]
    out = []
    for c in range(len(counts)):
        sl = slice(int(counts[:c].sum()), int(counts[:c + 1].sum()))
        co, hl, hr = arrays["co"][sl], arrays["handle_left"][sl], arrays["handle_right"][sl]
        seg = np.clip(np.searchsorted(co[:, 0], t, side="right") - 1, 0, len(co) - 2)
        p0, p1, p2, p3 = co[seg], hr[seg], hl[seg + 1], co[seg + 1]
        lo, hi = np.zeros(len(t)), np.ones(len(t))
        for _ in range(80):
            u = 0.5 * (lo + hi)
            x = ((1 - u) ** 3 * p0[:, 0] + 3 * (1 - u) ** 2 * u * p1[:, 0] + 3 * (1 - u) * u**2 * p2[:, 0]
                 + u**3 * p3[:, 0])
            lo, hi = np.where(x < t, u, lo), np.where(x < t, hi, u)
        u = 0.5 * (lo + hi)
        out.append((1 - u) ** 3 * p0[:, 1] + 3 * (1 - u) ** 2 * u * p1[:, 1] + 3 * (1 - u) * u**2 * p2[:, 1]
                   + u**3 * p3[:, 1])
    return np.array(out)


def scipy_channels(rot: Rotation, mode: str, ref):
    """(k, M) channels in `mode` of SciPy rotations, each on the branch nearest ref (k, M): the quaternion's
    sign, the Euler solution (both of SciPy's, moved by whole turns), the axis-angle's sign and turn."""
    if mode == "QUATERNION":
        q = wxyz(rot).T
        return np.where(np.sum(q * ref, axis=0) < 0, -q, q)
    if mode == "AXIS_ANGLE":
        rv = rot.as_rotvec()
        ang = np.linalg.norm(rv, axis=1)
        ax = rv / ang[:, None]
        out = np.vstack([ang, ax.T])
        flip = np.sum(out[1:] * ref[1:], axis=0) < 0
        out = np.where(flip, -out, out)
        out[0] += 2 * np.pi * np.round((ref[0] - out[0]) / (2 * np.pi))
        return out
    cols = ["XYZ".index(a) for a in mode]
    a = np.empty((3, len(rot)))
    a[cols] = rot.as_euler(mode.lower()).T  # SciPy's extrinsic lower-case order: Blender's
    b = a.copy()
    i, j, k = cols
    b[i], b[j], b[k] = a[i] + np.pi, np.pi - a[j], a[k] + np.pi
    best = None
    for e in (a, b):
        e = e + 2 * np.pi * np.round((ref - e) / (2 * np.pi))
        best = e if best is None else np.where(np.abs(e - ref).sum(axis=0) < np.abs(best - ref).sum(axis=0), e, best)
    return best


def scipy_rotation(channels, mode: str) -> Rotation:
    if mode == "QUATERNION":
        return Rotation.from_quat(np.roll(channels.T, -1, axis=1))
    if mode == "AXIS_ANGLE":
        ax = channels[1:].T
        return Rotation.from_rotvec(ax / np.linalg.norm(ax, axis=1)[:, None] * channels[0][:, None])
    return Rotation.from_euler(mode.lower(), channels.T[:, ["XYZ".index(a) for a in mode]])


@pytest.mark.parametrize(("src_mode", "mode"), [("XYZ", "QUATERNION"), ("ZXY", "QUATERNION"), ("QUATERNION", "XYZ"),
                                                ("QUATERNION", "YZX"), ("XYZ", "ZYX"), ("XZY", "AXIS_ANGLE"),
                                                ("AXIS_ANGLE", "YXZ"), ("QUATERNION", "AXIS_ANGLE")])
def test_the_fused_pass_slopes_are_the_derivatives_scipy_finds(src_mode, mode):
    # Bezier source curves (x(t) a true cubic; handles broken at two keys: kinks), deltas on both sides: at
    # every frame the slopes of the new channels are the finite differences of SciPy's conversion of the
    # source (a numpy Bezier evaluator of its own), one-sided at the keys (left arriving, right leaving).
    rng = np.random.default_rng(21)
    kf = np.array([1.0, 6.0, 10.0, 17.0, 24.0])
    k_src = 3 if src_mode not in ("QUATERNION", "AXIS_ANGLE") else 4
    vals = rng.uniform(-1.2, 1.2, (k_src, len(kf)))
    if src_mode == "QUATERNION":
        vals[0] += 1.8
    if src_mode == "AXIS_ANGLE":
        vals[0] *= 2.0
        vals[1] += 1.5
    s_in = rng.uniform(-0.4, 0.4, vals.shape)
    s_out = s_in.copy()
    s_out[:, [1, 3]] = rng.uniform(-0.4, 0.4, (k_src, 2))  # kinks at keys 6 and 17
    arrays = bezier_curves(kf, vals, s_in, s_out)
    every = np.arange(1.0, 25.0)
    kinks = np.isin(every, kf).astype(np.int32)
    d_src = wxyz(Rotation.from_rotvec([0.2, -0.1, 0.3])) if src_mode != "QUATERNION" else ID
    d_dst = wxyz(Rotation.from_rotvec([-0.3, 0.25, 0.1])) if mode != "QUATERNION" else ID
    r = rotkit.fitted_conversion(**arrays, rows=np.arange(k_src, dtype=np.int32), held=np.zeros(k_src),
                                 every=every, kinks=kinks, subframes=8, source_mode=src_mode, mode=mode,
                                 delta_source=d_src, delta_target=d_dst)

    def target(t, ref):
        q_src = Rotation.from_quat(np.roll(d_src, -1)) * scipy_rotation(bezier_values(arrays, t), src_mode)
        return scipy_channels(Rotation.from_quat(np.roll(d_dst, -1)).inv() * q_src, mode, ref)

    inner = (every > kf[0]) & (every < kf[-1])
    e = every[inner]
    v = target(e, r["values"][:, inner])
    assert np.max((scipy_rotation(v, mode).inv() * scipy_rotation(r["values"][:, inner], mode)).magnitude()) < 1e-5
    h = 1e-4
    m1, p1 = target(e - h, v), target(e + h, v)
    m2, p2 = target(e - 2 * h, m1), target(e + 2 * h, p1)
    left, right = (3 * v - 4 * m1 + m2) / (2 * h), (-3 * v + 4 * p1 - p2) / (2 * h)
    scale = 1.0 + np.abs(left)
    assert np.max(np.abs(r["left"][:, inner] - left) / scale) < 1e-4
    assert np.max(np.abs(r["right"][:, inner] - right) / (1.0 + np.abs(right))) < 1e-4
    # ... and the kinks are kinks: both sides differ there, and agree bit for bit on the smooth frames.
    at_kinks = np.isin(e, kf[[1, 3]])
    assert np.all(np.max(np.abs(left - right), axis=0)[at_kinks] > 1e-3)
    smooth = ~np.isin(e, kf)
    assert np.array_equal(r["left"][:, inner][:, smooth], r["right"][:, inner][:, smooth])


def test_held_channels_and_bad_input():
    every = np.arange(1.0, 6.0)
    kinks = np.zeros(5, np.int32)
    arrays = linear_curves(np.array([1.0, 5.0]), np.array([[0.0, 2.0]]))
    # Only Z is animated; X and Y hold 0.3 and -0.2.
    r = rotkit.fitted_conversion(**arrays, rows=np.array([2], np.int32), held=np.array([0.3, -0.2, 9.0]),
                                 every=every, kinks=kinks, subframes=4, source_mode="XYZ", mode="QUATERNION",
                                 delta_source=ID, delta_target=ID)
    want = wxyz(Rotation.from_euler("xyz", np.column_stack([np.full(5, 0.3), np.full(5, -0.2), (every - 1) / 2])))
    assert np.allclose(np.abs(np.sum(r["values"].T * want, axis=1)), 1.0, atol=1e-12)
    with pytest.raises(ValueError, match="rows"):
        rotkit.fitted_conversion(**arrays, rows=np.array([3], np.int32), held=np.zeros(3), every=every, kinks=kinks,
                                 subframes=4, source_mode="XYZ", mode="QUATERNION", delta_source=ID, delta_target=ID)
    with pytest.raises(ValueError, match="mode"):
        rotkit.fitted_conversion_of_samples(np.zeros((3, 10)), every, kinks, 4, "XYZ", "EULER", ID, ID)
    t = rotkit.fit_grid_times(every, kinks, 4)
    zero = np.zeros((4, len(t)))
    zero[0] = np.where(t < 2.5, 1.0, -1.0)
    zero[0, np.argmin(np.abs(t - 3.0))] = 0.0
    with pytest.raises(ValueError, match="zero at time 3"):
        rotkit.fitted_conversion_of_samples(zero, every, kinks, 4, "QUATERNION", "XYZ", ID, ID)
    with pytest.raises(ValueError, match="ascending"):
        rotkit.fit_grid_times(np.array([1.0, 1.0]), np.zeros(2, np.int32), 4)


def test_the_check_measures_the_keys_against_the_source_and_catches_a_bad_fit():
    # The native check compares the Bezier keys' curves with the source itself (SciPy's rotations of a numpy
    # Bezier evaluation at the check samples), not with anything the fit made: with one key's slopes off by
    # 30% it finds the two intervals around that key astray, and how far, as SciPy does; elsewhere the same.
    rng = np.random.default_rng(5)
    kf = np.array([1.0, 7.0, 12.0, 20.0])
    vals = rng.uniform(-2.0, 2.0, (3, len(kf)))
    slopes = rng.uniform(-0.3, 0.3, vals.shape)
    arrays = bezier_curves(kf, vals, slopes, slopes)
    every = np.arange(1.0, 21.0)
    kinks = np.isin(every, kf).astype(np.int32)
    r = rotkit.fitted_conversion(**arrays, rows=np.arange(3, dtype=np.int32), held=np.zeros(3), every=every,
                                 kinks=kinks, subframes=8, source_mode="XYZ", mode="QUATERNION", delta_source=ID,
                                 delta_target=ID)
    t = r["check_times"]
    source = Rotation.from_euler("xyz", bezier_values(arrays, t).T)

    def scipy_check(left, right):
        seg = np.clip(np.searchsorted(every, t, side="right") - 1, 0, len(every) - 2)
        u = t - every[seg]
        v32 = r["values"].astype(np.float32).astype(np.float64)
        now = ((2 * u**3 - 3 * u**2 + 1) * v32[:, seg] + (-2 * u**3 + 3 * u**2) * v32[:, seg + 1]
               + (u**3 - 2 * u**2 + u) * right[:, seg] + (u**3 - u**2) * left[:, seg + 1])
        return (scipy_rotation(now, "QUATERNION").inv() * source).magnitude()

    assert np.allclose(r["angles"], scipy_check(r["left"], r["right"]), rtol=0, atol=1e-9)
    bad_l, bad_r = r["left"].copy(), r["right"].copy()
    bad_l[:, 9] *= 1.3
    bad_r[:, 9] *= 1.3
    bad = rotkit.hermite_angles(every, r["values"], bad_l, bad_r, t, "QUATERNION", ID, r["original"])
    assert np.allclose(bad, scipy_check(bad_l, bad_r), rtol=0, atol=1e-9)
    around = (t > every[8]) & (t < every[10])
    assert np.array_equal(bad[~around], r["angles"][~around])
    assert bad[around].max() > 3 * r["angles"][around].max() + np.radians(0.01)
