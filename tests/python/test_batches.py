"""The shape rules shared by every function (docs/conventions.md, "Batches") and bad input."""

import numpy as np
import pytest
from oracles import random_quats

import rotkit

Q = [1.0, 0.0, 0.0, 0.0]
DQ = [1.0, 0, 0, 0, 0, 0.5, 0, 0]

# name, arguments (one valid single value each), expected output core shapes
SIGNATURES = [
    ("quat_mul", (Q, Q), [(4,)]),
    ("quat_conj", (Q,), [(4,)]),
    ("quat_rotate", (Q, [1.0, 2, 3]), [(3,)]),
    ("matrix_from_quat", (Q,), [(3, 3)]),
    ("quat_from_matrix", (np.eye(3),), [(4,)]),
    ("quat_from_axis_angle", ([0, 0, 1.0], 0.5), [(4,)]),
    ("axis_angle_from_quat", (Q,), [(3,), ()]),
    ("quat_from_euler", ([0.1, 0.2, 0.3],), [(4,)]),
    ("euler_from_quat", (Q,), [(3,)]),
    ("quat_slerp", (Q, Q, 0.5), [(4,)]),
    ("quat_nlerp", (Q, Q, 0.5), [(4,)]),
    ("quat_between", ([1.0, 0, 0], [0, 1.0, 0]), [(4,)]),
    ("swing_twist", (Q, [0, 0, 1.0]), [(4,), (4,)]),
    ("quat_log", (Q,), [(4,)]),
    ("quat_exp", ([0, 0.1, 0, 0],), [(4,)]),
    ("quat_angle", (Q, Q), [()]),
    ("dq_from_transform", (Q, [1.0, 2, 3]), [(8,)]),
    ("transform_from_dq", (DQ,), [(4,), (3,)]),
    ("dq_from_matrix", (np.eye(4),), [(8,)]),
    ("matrix_from_dq", (DQ,), [(4, 4)]),
    ("dq_mul", (DQ, DQ), [(8,)]),
    ("dq_conj", (DQ,), [(8,)]),
    ("dq_apply", (DQ, [1.0, 2, 3]), [(3,)]),
    ("dq_normalize", (DQ,), [(8,)]),
    ("screw_from_dq", (DQ,), [(3,), (3,), (), ()]),
    ("dq_from_screw", ([0, 0, 1.0], [1.0, 0, 0], 0.5, 0.1), [(8,)]),
    ("dq_pow", (DQ, 0.5), [(8,)]),
    ("dq_sclerp", (DQ, DQ, 0.5), [(8,)]),
    ("qtangent_encode", ([1.0, 0.2, 0], [0, 0.1, 1.0], -1.0), [(4,)]),
    ("qtangent_decode", ([0.5, 0.5, -0.5, 0.5],), [(3,), (3,), ()]),
]


def _outs(r):
    return list(r) if isinstance(r, tuple) else [r]


@pytest.mark.parametrize("name, args, cores", SIGNATURES, ids=[s[0] for s in SIGNATURES])
def test_single_batched_broadcast_and_float32(name, args, cores):
    fn = getattr(rotkit, name)
    single = _outs(fn(*args))
    assert [np.shape(o) for o in single] == [c for c in cores]
    assert all(np.asarray(o).dtype == np.float64 for o in single)
    # every argument batched to (2, 3): same values, batch shape in front
    batched = [np.broadcast_to(np.asarray(a, dtype=float), (2, 3) + np.shape(a)) for a in args]
    out = _outs(fn(*batched))
    for o, s, c in zip(out, single, cores, strict=False):
        assert o.shape == (2, 3) + c
        assert np.allclose(o, s)
    # first argument batched (2, 1), the others (3,): broadcast to (2, 3)
    mixed = [np.broadcast_to(np.asarray(args[0], float), (2, 1) + np.shape(args[0]))] + [
        np.broadcast_to(np.asarray(a, float), (3,) + np.shape(a)) for a in args[1:]
    ]
    if len(args) > 1:
        for o, c in zip(_outs(fn(*mixed)), cores, strict=False):
            assert o.shape == (2, 3) + c
    # float32 in, float64 out, same result to float32 precision of the inputs
    out32 = _outs(fn(*[np.asarray(a, dtype=np.float32) for a in args]))
    for o, s in zip(out32, single, strict=False):
        assert np.asarray(o).dtype == np.float64 and np.allclose(o, s, atol=1e-6)


@pytest.mark.parametrize("name, args, cores", SIGNATURES, ids=[s[0] for s in SIGNATURES])
def test_nan_inf_and_shape_errors_name_the_argument(name, args, cores):
    fn = getattr(rotkit, name)
    pyname = fn.__doc__.split("(")[1].split(")")[0]  # pybind11 signature line: name(a: ..., b: ...)
    argnames = [p.split(":")[0].strip() for p in pyname.split(",")]
    for i in range(len(args)):
        a = np.array(args[i], dtype=float)
        bad = a.copy()
        bad.flat[0] = np.nan
        with pytest.raises(ValueError, match=f"{name}: argument '{argnames[i]}' contains NaN"):
            fn(*args[:i], bad, *args[i + 1 :])
        bad.flat[0] = np.inf
        with pytest.raises(ValueError, match=f"argument '{argnames[i]}' contains inf"):
            fn(*args[:i], bad, *args[i + 1 :])
        if a.ndim >= 1:
            wrong = np.zeros(a.shape[:-1] + (a.shape[-1] + 1,))
            with pytest.raises(ValueError, match=f"argument '{argnames[i]}' must have shape"):
                fn(*args[:i], wrong, *args[i + 1 :])
        with pytest.raises(ValueError, match=f"argument '{argnames[i]}' must be a real-valued array"):
            fn(*args[:i], np.array(args[i], dtype=complex), *args[i + 1 :])


def test_broadcast_mismatch_lists_the_shapes():
    with pytest.raises(ValueError, match=r"quat_mul: leading shapes do not broadcast: 'a' \(2,\) 'b' \(3,\)"):
        rotkit.quat_mul(np.ones((2, 4)), np.ones((3, 4)))


@pytest.mark.parametrize(
    "call, message",
    [
        (
            lambda: rotkit.quat_rotate([0, 0, 0, 0], [1, 2, 3]),
            "quat_rotate: argument 'q' is a zero quaternion",
        ),
        (lambda: rotkit.quat_slerp(Q, [0, 0, 0, 0], 0.5), "quat_slerp: argument 'b' is a zero quaternion"),
        (lambda: rotkit.quat_angle([0, 0, 0, 0], Q), "quat_angle: argument 'a' is a zero quaternion"),
        (lambda: rotkit.matrix_from_quat([0, 0, 0, 0]), "argument 'q' is a zero quaternion"),
        (lambda: rotkit.euler_from_quat([0, 0, 0, 0]), "argument 'q' is a zero quaternion"),
        (lambda: rotkit.quat_log([0, 0, 0, 0]), "argument 'q' is a zero quaternion"),
        (lambda: rotkit.quat_from_axis_angle([0, 0, 0], 1.0), "argument 'axis' is a zero-length vector"),
        (lambda: rotkit.quat_between([1, 0, 0], [0, 0, 0]), "argument 'v1' is a zero-length vector"),
        (lambda: rotkit.swing_twist(Q, [0, 0, 0]), "argument 'axis' is a zero-length vector"),
        (lambda: rotkit.dq_from_screw([0, 0, 0], [0, 0, 0], 1, 1), "argument 'axis' is a zero-length vector"),
        (lambda: rotkit.dq_sclerp(DQ, np.zeros(8), 0.5), "argument 'b' has a zero real part"),
        (lambda: rotkit.matrix_from_quat(Q, size=5), "argument 'size' must be 3 or 4"),
        (lambda: rotkit.quat_mul(None, Q), "argument 'a' is None"),
        (lambda: rotkit.quat_exp([800.0, 0, 0, 0]), "argument 'p' has a real part above 709"),
    ],
)
def test_degenerate_values_are_rejected(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_bad_element_index_is_reported(rng):
    q = random_quats(rng, 12).reshape(3, 4, 4)
    q[2, 1] = 0
    with pytest.raises(ValueError, match=r"argument 'q' is a zero quaternion .* at index \(2, 1\)"):
        rotkit.quat_rotate(q, [1.0, 0, 0])


def test_t_broadcasts_like_any_leading_dimension(rng):
    # The Batches rule: t is a scalar-core argument; N pairs at M times -> (N, M, 8).
    a = rotkit.dq_from_transform(random_quats(rng, 5), rng.normal(size=(5, 3)))
    b = rotkit.dq_from_transform(random_quats(rng, 5), rng.normal(size=(5, 3)))
    t = np.linspace(0, 1, 7)
    grid = rotkit.dq_sclerp(a[:, None], b[:, None], t)
    assert grid.shape == (5, 7, 8)
    for i in range(5):
        for j in range(7):
            assert np.array_equal(grid[i, j], rotkit.dq_sclerp(a[i], b[i], t[j]))
    assert rotkit.dq_sclerp(a, b, 0.5).shape == (5, 8)
    assert rotkit.quat_slerp(a[:, None, :4], b[:, None, :4], t).shape == (5, 7, 4)
    with pytest.raises(ValueError, match="leading shapes do not broadcast"):
        rotkit.dq_sclerp(a, b, t)  # (5,) vs (7,): explicit axes needed
    # non-contiguous and integer inputs are accepted
    assert np.allclose(
        rotkit.quat_conj(np.asarray(a[:, ::2][:, :4])), rotkit.quat_conj(a[:, ::2][:, :4].copy())
    )
    assert np.allclose(rotkit.quat_conj(np.array([1, 0, 0, 0])), [1, 0, 0, 0])


def test_empty_batches(rng):
    assert rotkit.quat_mul(np.zeros((0, 4)), np.zeros((0, 4))).shape == (0, 4)
    assert rotkit.dq_sclerp(np.zeros((0, 8)), np.zeros((0, 8)), 0.5).shape == (0, 8)


def test_every_public_name_is_documented():
    for name in rotkit.__all__:
        obj = getattr(rotkit, name)
        if callable(obj) and not isinstance(obj, type):
            assert obj.__doc__ and len(obj.__doc__) > 80, name
