"""core.screw on analytic motions (no Blender)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from addon.core import screw
from addon.core.screw import BakeOptions, Deltas


def test_screw_params_of_an_analytic_screw():
    # About the line through (1, 2, 0) along Z: 90 degrees and 0.5 along the axis.
    frames = np.array([3.0, 9.0])
    p0 = np.array([3.0, 2.0, 0.0])
    c = np.array([1.0, 2.0, 0.0])
    p1 = c + Rotation.from_euler("z", 90, degrees=True).apply(p0 - c) + [0, 0, 0.5]
    q = np.array([[1.0, 0, 0, 0], [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]])
    p = screw.screw_params(frames, np.column_stack([p0, p1]), q, "world space")
    assert abs(p.angle - np.pi / 2) < 1e-12 and abs(p.displacement - 0.5) < 1e-12
    assert np.allclose(p.axis, [0, 0, 1]) and np.allclose(p.point[:2], [1, 2])
    assert abs(p.pitch - 0.5 / (np.pi / 2)) < 1e-12 and (p.frame_a, p.frame_b) == (3.0, 9.0)


def test_interpolate_scale_is_log_linear_and_keeps_signs():
    keys = np.array([[1.0, 4.0], [-2.0, -8.0], [1.0, -1.0]])
    u = np.array([0.0, 0.5, 1.0])
    s = screw.interpolate_scale(keys, np.zeros(3, int), u)
    assert np.allclose(s[0], [1, 2, 4]) and np.allclose(s[1], [-2, -4, -8])
    assert np.allclose(s[2], [1, 0, -1])  # the sign changes: linear


def test_segment_params_and_ease():
    keys = np.array([0.0, 10.0, 20.0])
    frames = np.array([0.0, 5.0, 10.0, 15.0, 20.0])
    seg, u = screw.segment_params(keys, frames)
    assert seg.tolist() == [0, 0, 1, 1, 1] and np.allclose(u, [0, 0.5, 0, 0.5, 1])
    # An ease-in channel (t^2 on the first segment): the screw follows its progress.
    at_f = np.array([[0.0, 0.25, 1.0, 1.5, 2.0]])
    at_k = np.array([[0.0, 1.0, 2.0]])
    _, u = screw.segment_params(keys, frames, (at_f, at_k))
    assert np.allclose(u, [0, 0.25, 0, 0.5, 1])


def test_deltas_compose_and_invert():
    d = Deltas.of([1.0, 2.0, 3.0], rotkit.quat_from_euler([0.3, 0.2, 0.1], "XYZ"), [2.0, 0.0, 1.0])
    loc = np.random.default_rng(3).normal(size=(3, 4))
    q = np.random.default_rng(4).normal(size=(4, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    s = np.abs(np.random.default_rng(5).normal(size=(3, 4))) + 0.5
    loc_e, q_e, s_e = screw.with_deltas(d, loc, q, s)
    assert np.allclose(loc_e, loc + [[1], [2], [3]]) and np.allclose(s_e[1], 0.0)
    back = screw.without_deltas(d, loc_e, q_e, s_e, s)
    assert np.allclose(back[0], loc) and np.allclose(np.abs(np.sum(back[1] * q, axis=1)), 1.0)
    assert np.allclose(back[2], s)  # the zero delta scale axis takes the channels' own
    assert Deltas.of([0, 0, 0], [1, 0, 0, 0], [1, 1, 1]) is None


def test_bake_frames_every_step():
    keys = np.array([0.5, 10.0])
    assert screw.bake_frames(keys, BakeOptions()).tolist() == [0.5] + list(range(1, 11))
    assert screw.bake_frames(keys, BakeOptions(keys="STEP", step=4)).tolist() == [0.5, 1, 5, 9, 10]


def test_adaptive_frames_keep_a_linear_motion_to_its_keys_and_refine_a_curve():
    keys = np.array([0.0, 100.0])
    frames = np.arange(0.0, 101.0)
    t = np.vstack([frames / 100.0, np.zeros_like(frames), np.zeros_like(frames)])
    q = np.tile([1.0, 0, 0, 0], (len(frames), 1))
    rot = np.zeros((3, len(frames)))
    s = np.ones((3, len(frames)))
    opts = BakeOptions(keys="ADAPTIVE", distance_tolerance=1e-3)
    assert screw.adaptive_frames(keys, frames, q, t, s, "XYZ", rot, opts).sum() == 2
    t[1] = np.sin(np.pi * frames / 100.0)  # a bump: needs keys in between
    chosen = screw.adaptive_frames(keys, frames, q, t, s, "XYZ", rot, opts)
    approx = np.interp(frames, frames[chosen], t[1][chosen])
    assert 2 < chosen.sum() < 60 and np.max(np.abs(approx - t[1])) <= 1e-3


@pytest.mark.parametrize("mode, rot, long", [
    ("XYZ", [[0.0, 3.5, 3.6], [0, 0, 0], [0, 0, 0]], "0-1"),
    ("QUATERNION", [[1.0, -0.9], [0, 0.1], [0, 0], [0, 0]], "0-1"),
    ("XYZ", [[0.0, 1.0, 2.0], [0, 0, 0], [0, 0, 0]], None),
])
def test_long_turns_are_named(mode, rot, long):
    keys = np.arange(len(rot[0]), dtype=float)
    out = screw.long_turns("Cube", mode, keys, np.array(rot, dtype=float))
    assert (out == []) if long is None else (f"between keys {long} " in out[0] and out[0].startswith("Cube:"))
