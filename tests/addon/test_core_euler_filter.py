"""core.euler_filter (key planning) and core.rotation_order (gimbal risk per order) on plain arrays.

Curves are evaluated by an F-curve evaluator written here (Blender's handle correction, the cubic's
time solved with numpy.roots), not by rotkit; orders are rated against SciPy's as_euler."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon.core import euler_filter, rotation_order

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def evaluate(keys, t):
    """An F-curve with constant extrapolation at time t (independent of rotkit's evaluator)."""
    co, hl, hr, ip = keys["co"], keys["handle_left"], keys["handle_right"], keys["interpolation"]
    if t <= co[0, 0]:
        return co[0, 1]
    if t >= co[-1, 0]:
        return co[-1, 1]
    j = int(np.searchsorted(co[:, 0], t, side="right")) - 1
    p0, p3 = co[j], co[j + 1]
    if ip[j] == 0:
        return p0[1]
    if ip[j] == 1:
        return p0[1] + (t - p0[0]) / (p3[0] - p0[0]) * (p3[1] - p0[1])
    p1, p2 = hr[j].copy(), hl[j + 1].copy()
    d1, d2 = p0 - p1, p3 - p2
    total = abs(d1[0]) + abs(d2[0])
    if total > p3[0] - p0[0]:
        f = (p3[0] - p0[0]) / total
        p1, p2 = p0 - f * d1, p3 - f * d2
    # x(u) = t as a cubic in u.
    c = [-p0[0] + 3 * p1[0] - 3 * p2[0] + p3[0], 3 * p0[0] - 6 * p1[0] + 3 * p2[0], -3 * p0[0] + 3 * p1[0],
         p0[0] - t]
    roots = np.roots(c)
    u = [r.real for r in roots if abs(r.imag) < 1e-9 and -1e-9 <= r.real <= 1 + 1e-9]
    u = min(max(u[0], 0.0), 1.0)
    m = 1 - u
    return m ** 3 * p0[1] + 3 * m * m * u * p1[1] + 3 * m * u * u * p2[1] + u ** 3 * p3[1]


def bezier_channel(rng, frames):
    co = np.column_stack([frames, rng.uniform(-3, 3, len(frames))])
    dx = np.diff(frames)
    left = np.r_[dx[0], dx] * rng.uniform(0.2, 0.6, len(frames))
    right = np.r_[dx, dx[-1]] * rng.uniform(0.2, 0.6, len(frames))
    slope = rng.uniform(-1, 1, len(frames))
    return {"co": co, "handle_left": co - np.column_stack([left, slope * left]),
            "handle_right": co + np.column_stack([right, slope * right]),
            "interpolation": np.full(len(frames), 2, dtype=np.int32)}


def test_sample_frames_every_whole_frame_and_every_key():
    got = euler_filter.sample_frames([np.array([1.5, 4.0]), np.array([2.0, 6.25])])
    assert got.tolist() == [1.5, 2, 3, 4, 5, 6, 6.25]


@pytest.mark.parametrize("interp", [2, 1, 0])
def test_plan_channel_adds_two_keys_where_its_map_changes_and_keeps_the_curve(interp):
    rng = np.random.default_rng(interp)
    keys = bezier_channel(rng, np.array([0.0, 7.5, 13.0, 20.0]))
    keys["interpolation"][:] = interp
    frames = euler_filter.sample_frames([keys["co"][:, 0]])
    a = np.ones(len(frames))
    b = np.where(frames >= 11, 2 * np.pi, 0.0)  # a whole turn from frame 11 on
    j = np.flatnonzero(frames >= 16)
    a[j], b[j] = -1.0, np.pi + 2 * np.pi  # the other set (middle channel) from 16 on
    p = euler_filter.plan_channel(keys, 0.0, frames, a, b, "C")
    assert p.added == 4 and not p.created
    x = p.keys["co"][:, 0]
    assert set(x[p.new].tolist()) == {10.0, 11.0, 15.0, 16.0}
    assert np.array_equal(x[~p.new], keys["co"][:, 0])
    # The new curve is the mapped old one at every sample and between them, except inside (10, 11), (15, 16).
    times = np.r_[frames, np.linspace(0, 20, 401)]
    times = times[~(((times > 10) & (times < 11)) | ((times > 15) & (times < 16)))]
    for t in times:
        i = int(np.argmin(np.abs(frames - t))) if t in frames else int(np.searchsorted(frames, t) - 1)
        want = a[i] * evaluate(keys, t) + b[i]
        assert evaluate(p.keys, t) == pytest.approx(want, abs=1e-9), t
    # Handles kept where their neighbours kept their map; frozen next to every change.
    assert p.frozen[np.isin(x, [7.5, 10, 11, 13, 15, 16, 20])].all()


def test_plan_channel_unchanged_and_unanimated():
    frames = np.arange(0.0, 10.0)
    assert euler_filter.plan_channel(None, 0.3, frames, np.ones(10), np.zeros(10), "C") is None
    a, b = np.ones(10), np.zeros(10)
    a[5:], b[5:] = -1.0, np.pi
    p = euler_filter.plan_channel(None, 0.3, frames, a, b, "C")
    assert p.created
    for t in np.linspace(0, 9, 91):
        if 4 < t < 5:
            continue
        want = 0.3 if t <= 4 else np.pi - 0.3
        assert evaluate(p.keys, t) == pytest.approx(want, abs=1e-12)


def test_plan_channel_refuses_to_split_an_eased_segment():
    keys = bezier_channel(np.random.default_rng(5), np.array([0.0, 10.0]))
    keys["interpolation"][:] = 3  # SINE
    frames = np.arange(0.0, 11.0)
    b = np.where(frames >= 5, 2 * np.pi, 0.0)
    with pytest.raises(euler_filter.EulerFilterError, match="C: its key at frame 0 eases"):
        euler_filter.plan_channel(keys, 0.0, frames, np.ones(11), b, "C")


@pytest.mark.parametrize("order", ORDERS)
def test_channel_maps_describe_the_filter(order):
    import rotkit

    rng = np.random.default_rng(9)
    src = rng.uniform(-7, 7, size=(200, 3))
    out, _, alt = rotkit.euler_filter(src, order)
    a, b = euler_filter.channel_maps(src, out, alt, order)
    assert np.abs(a * src + b - out).max() < 1e-9
    turns = (b - np.where(alt[:, None] == 1, np.pi, 0.0)) / (2 * np.pi)
    assert np.abs(turns - np.round(turns)).max() < 1e-12


def scipy_middle_margin(quats, order):
    """90 deg - |middle angle| by SciPy's as_euler (extrinsic, the order's axes), degrees."""
    r = Rotation.from_quat(np.roll(quats, -1, axis=1))
    with np.testing.suppress_warnings() as sup:
        sup.filter(UserWarning)  # gimbal lock warnings
        e = r.as_euler(order.lower(), degrees=True)
    return 90.0 - np.abs(e[:, 1])


def test_order_scores_match_scipy_and_pick_the_safest_order():
    rng = np.random.default_rng(3)
    t = np.linspace(0, 1, 300)
    # A motion whose Y swings to 80 degrees in XYZ: XYZ is risky, an order with Y first or last is not.
    e = np.column_stack([0.4 * np.sin(7 * t), np.radians(80) * np.sin(3 * t), 0.3 * np.cos(5 * t)])
    q = Rotation.from_euler("xyz", e).as_quat()
    q = np.roll(q, 1, axis=1) * np.where(rng.uniform(size=(300, 1)) < 0.5, -1, 1)  # [w, x, y, z], either sign
    scores = rotation_order.order_scores(q)
    assert [s.order for s in scores] == ORDERS
    for s in scores:
        ref = scipy_middle_margin(q, s.order)
        assert np.degrees(s.min_margin) == pytest.approx(ref.min(), abs=1e-6)
        assert np.degrees(s.mean_margin) == pytest.approx(ref.mean(), abs=1e-6)
    best = max(ORDERS, key=lambda o: scipy_middle_margin(q, o).min())
    assert rotation_order.best_order(scores, "XYZ") == best != "XYZ"
    rec = rotation_order.scores_record(scores, "XYZ")
    assert rec["best"] == best and rec["per_order"]["XYZ"]["min_margin_deg"] == pytest.approx(10.0, abs=0.05)


def test_best_order_ties_keep_the_current_order():
    q = np.array([[1.0, 0.0, 0.0, 0.0]] * 3)  # no rotation: every order 90 degrees from lock
    scores = rotation_order.order_scores(q)
    assert rotation_order.best_order(scores, "ZYX") == "ZYX"
    assert rotation_order.best_order(scores) == "XYZ"


def test_changed_intervals_cover_the_segments_next_to_every_change():
    rng = np.random.default_rng(4)
    keys = bezier_channel(rng, np.array([0.0, 4.0, 9.0, 14.0, 20.0]))
    frames = euler_filter.sample_frames([keys["co"][:, 0]])
    b = np.where(frames >= 17, 2 * np.pi, 0.0)  # keys added at 16 and 17, between the keys at 14 and 20
    p = euler_filter.plan_channel(keys, 0.0, frames, np.ones(len(frames)), b, "C")
    got = euler_filter.changed_intervals(frames, [p])
    # Frozen: 14 (next to the new 16), 16, 17, 20: the segments from the key before 14 (9) to 20.
    assert frames[:-1][got].tolist() == list(range(9, 20))
    between = euler_filter.subframes(frames, 4, skip=[16], only=got)
    assert between.min() > 9 and between.max() < 20 and not np.any((between > 16) & (between < 17))
