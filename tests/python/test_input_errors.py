"""Input conversion at the boundary: long double arrays, integers that do not fit, uint64 indices."""

import numpy as np
import pytest
import trimesh
from test_batches import SIGNATURES

import rotkit

WIDE = np.finfo(np.longdouble).max > np.finfo(np.float64).max  # longdouble is wider than float64 (x86-64)
BOX = trimesh.creation.box()


def _arrays(r):
    """A result as a list of arrays: tuples, and the result classes by their fields."""
    if isinstance(r, tuple):
        return [np.asarray(x) for x in r]
    fields = {
        rotkit.PrincipalAxes: ["center", "variances", "orientation", "box_size", "box_center"],
        rotkit.MassProperties: ["mass", "center_of_mass", "inertia", "principal_orientation", "box_size"],
        rotkit.MeshDiagnostics: ["signed_volume", "closed", "boundary_edges"],
    }.get(type(r))
    return [np.asarray(getattr(r, f)) for f in fields] if fields else [np.asarray(r)]


def _long(a):
    """a as long double, nudged below float64 resolution (the cast rounds it back)."""
    return np.asarray(a, dtype=np.longdouble) * (1 + np.longdouble(2) ** -60)


def _same_as_float64(fn, *args):
    wide = [_long(a) for a in args]
    got, want = _arrays(fn(*wide)), _arrays(fn(*[a.astype(np.float64) for a in wide]))
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        assert g.dtype == w.dtype and np.array_equal(g, w)


@pytest.mark.parametrize("name, args, cores", SIGNATURES, ids=[s[0] for s in SIGNATURES])
def test_long_double_is_read_as_float64(name, args, cores):
    # Like float16/float32/int: converted once (rounded to nearest), the same result as float64 input.
    _same_as_float64(getattr(rotkit, name), *args)


def test_long_double_is_read_as_float64_by_the_mesh_and_batch_functions():
    v = np.asarray(BOX.vertices)
    _same_as_float64(lambda x: rotkit.mass_properties(x, BOX.faces), v)
    _same_as_float64(lambda x: rotkit.mesh_diagnostics(x, BOX.faces), v)
    _same_as_float64(rotkit.convex_hull, v)
    _same_as_float64(rotkit.principal_axes, v)
    _same_as_float64(rotkit.quat_rotate, [1.0, 0, 0, 0], v)
    _same_as_float64(rotkit.quat_continuity, [[1.0, 0, 0, 0], [-1, 0.1, 0, 0]])
    _same_as_float64(rotkit.dq_blend, [[1.0, 0, 0, 0, 0, 0.5, 0, 0], [0, 1, 0, 0, 0, 0, 0, 0]], [0.25, 0.75])
    _same_as_float64(rotkit.diagonalize, np.diag([3.0, 2, 1]))
    co = np.array([[0, 0], [10, 10.0]])
    ints = np.array([1, 1]), np.array([2]), np.array([0])
    _same_as_float64(lambda c, f: rotkit.fcurves_sample(c, c, c, *ints, f), co, np.array([2.5, 5]))


@pytest.mark.skipif(not WIDE, reason="longdouble is float64 here")
def test_long_double_beyond_float64_is_named():
    # A finite value that float64 cannot hold (it would read as inf) is refused by value and index.
    q = np.array([1, 0, 0, 0], dtype=np.longdouble)
    q[3] = np.longdouble("1e4000")
    with pytest.raises(
        ValueError,
        match=r"^quat_log: argument 'q' has 1e\+4000 at index \(3,\), too large for float64 \(at most 1.8e308\)$",
    ):
        rotkit.quat_log(q)
    q[3] = -np.longdouble("2e308")
    with pytest.raises(ValueError, match=r"^quat_slerp: argument 'b' has -2e\+308 at index \(3,\), too large"):
        rotkit.quat_slerp([1, 0, 0, 0], q, 0.5)
    v = np.array(BOX.vertices, dtype=np.longdouble)
    v[5, 1] = np.longdouble("1e400")
    for fn in (rotkit.mass_properties, rotkit.mesh_diagnostics):  # these check finiteness in the core
        with pytest.raises(ValueError, match=rf"^{fn.__name__}: argument 'vertices' has 1e\+400 at index \(5, 1\),"):
            fn(v, BOX.faces)
    # NaN and inf stay NaN and inf, named as they are for float64.
    q[3] = np.inf
    with pytest.raises(ValueError, match=r"^quat_log: argument 'q' contains inf at component 3$"):
        rotkit.quat_log(q)
    v[5, 1] = np.nan
    with pytest.raises(ValueError, match=r"^mass_properties: argument 'vertices' contains NaN at index \(5, 1\)$"):
        rotkit.mass_properties(v, BOX.faces)


@pytest.mark.parametrize("fn", [rotkit.mass_properties, rotkit.mesh_diagnostics])
def test_uint64_index_is_named_by_its_value(fn):
    v = np.asarray(BOX.vertices)
    name = fn.__name__
    for big in (2**64 - 1, 2**63):  # would read as int64 -1 and -2**63
        faces = BOX.faces.astype(np.uint64)
        faces[3, 1] = big
        with pytest.raises(
            ValueError, match=rf"^{name}: triangle 3 has vertex index {big} \(corner 1\), out of range for 8 vertices$"
        ):
            fn(v, faces)
        # The first index out of range is named, whichever check finds it.
        faces[2, 0] = 8
        with pytest.raises(ValueError, match=rf"^{name}: triangle 2 has vertex index 8 \(corner 0\), out of range"):
            fn(v, faces)
    # A NaN vertex is still named before the triangles.
    bad = v.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=rf"^{name}: argument 'vertices' contains NaN at index \(1, 2\)$"):
        fn(bad, faces)
    # In range, uint64 indices read as they are.
    ref = _arrays(fn(v, BOX.faces))
    for g, w in zip(_arrays(fn(v, BOX.faces.astype(np.uint64))), ref, strict=True):
        assert np.array_equal(g, w)


CO = np.array([[0, 0], [10, 10.0]])


def _sample(interpolation=(1, 1), key_counts=(2,), extrapolation=(0,)):
    return rotkit.fcurves_sample(CO, CO, CO, interpolation, key_counts, extrapolation, np.array([5.0]))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        # wrapped to 1 (LINEAR), 2 and 0 before
        ({"interpolation": np.array([1, 2**32 + 1], np.int64)}, r"'interpolation' has 4294967297 at index \(1,\)"),
        ({"interpolation": np.array([-(2**32) + 1, 1], np.int64)}, r"'interpolation' has -4294967295 at index \(0,\)"),
        ({"key_counts": np.array([2**32 + 2], np.int64)}, r"'key_counts' has 4294967298 at index \(0,\)"),
        ({"key_counts": np.array([2**64 - 1], np.uint64)}, r"'key_counts' has 18446744073709551615 at index \(0,\)"),
        ({"key_counts": np.array([2**31], np.uint32)}, r"'key_counts' has 2147483648 at index \(0,\)"),
        ({"extrapolation": np.array([2**32], np.int64)}, r"'extrapolation' has 4294967296 at index \(0,\)"),
    ],
)
def test_fcurve_ints_out_of_the_int_range_are_named(kwargs, message):
    with pytest.raises(ValueError, match=rf"^fcurves_sample: argument {message}, outside the 32-bit int range$"):
        _sample(**kwargs)


def test_negative_key_count_is_named_and_ints_in_range_read_as_they_are():
    # A negative key count is named as one (it was "no keyframes", like 0).
    with pytest.raises(ValueError, match=r"^fcurves_sample: curve 0 has a negative key count \(-3 in 'key_counts'\)$"):
        _sample(key_counts=np.array([-3], np.int64))
    with pytest.raises(ValueError, match=r"^fcurves_sample: curve 0 has no keyframes$"):
        _sample(key_counts=[0])
    want = _sample()
    assert np.array_equal(want, [[5.0]])
    for t in (np.int8, np.uint8, np.int16, np.uint32, np.int64, np.uint64):
        assert np.array_equal(_sample(np.array([1, 1], t), np.array([2], t), np.array([0], t)), want)
    # The ends of the int range pass the range check (and are then judged as values).
    with pytest.raises(ValueError, match=r"^fcurves_sample: curve 0 uses an interpolation mode other than"):
        _sample(interpolation=np.array([2**31 - 1, 1], np.int64))
    with pytest.raises(ValueError, match=r"^fcurves_sample: curve 0 has extrapolation -2147483648 \("):
        _sample(extrapolation=np.array([-(2**31)], np.int64))


def test_the_int_range_check_is_shared():
    # take_ints is the conversion of every 1-D integer argument: subdivide's face sizes too.
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    with pytest.raises(ValueError, match=r"^subdivide: argument 'face_sizes' has 4294967300 at index \(0,\), outside"):
        rotkit.subdivide(v, np.array([2**32 + 4], np.int64), np.array([0, 1, 3, 2]), 1)


def test_crease_edge_indices_past_the_int_range_are_named():
    # crease_edges was cast straight to int: vertex 2**32 + 1 read as vertex 1, a valid edge.
    cube_v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    sizes = np.full(6, 4)
    faces = np.array([0, 1, 3, 2, 4, 6, 7, 5, 0, 4, 5, 1, 2, 3, 7, 6, 0, 2, 6, 4, 1, 5, 7, 3])
    edges = np.array([[0, 2**32 + 1]], np.int64)
    message = r"^subdivide: argument 'crease_edges' has 4294967297 at index \(0, 1\), outside"
    with pytest.raises(ValueError, match=message):
        rotkit.subdivide(cube_v, sizes, faces, 1, crease_edges=edges, creases=[1.0])
    rotkit.subdivide(cube_v, sizes, faces, 1, crease_edges=np.array([[0, 1]], np.int64), creases=[1.0])
