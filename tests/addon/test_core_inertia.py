"""core.inertia and core.exporters on plain values (no Blender): the stored record's checks, the
object frame, and the exported numbers against SciPy and xml parsing."""

import json
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from addon.core import exporters, inertia

RNG = np.random.default_rng(5)


def _result(mass=2.0):
    d = SimpleNamespace(num_triangles=12, closed=True, boundary_edges=0, misoriented_edges=0, nonmanifold_edges=0,
                        inverted=False, degenerate_triangles=0)
    return SimpleNamespace(mass=mass, volume=1.0, area=6.0, center_of_mass=[0.1, 0.2, 0.3],
                           inertia=np.diag([1.0, 2.0, 3.0]) * mass, principal_moments=[mass, 2.0 * mass, 3.0 * mass],
                           principal_orientation=[1.0, 0.0, 0.0, 0.0], box_size=[1.0, 2.0, 3.0], diagnostics=d,
                           box_clamped=False)


def test_quat_from_axes_matches_scipy_on_rotations():
    for r in Rotation.random(200, random_state=1):
        q = inertia.quat_from_axes(r.as_matrix())
        x, y, z, w = r.as_quat()
        assert min(np.linalg.norm(q - [w, x, y, z]), np.linalg.norm(q + [w, x, y, z])) < 1e-12


def test_loc_rot_takes_the_mirror_out():
    m = np.eye(4)
    m[:3, :3] = Rotation.from_euler("z", 30, degrees=True).as_matrix() @ np.diag([-2.0, 1.0, 1.0])
    m[:3, 3] = [1, 2, 3]
    loc, q = inertia.loc_rot(m)
    assert np.array_equal(loc, [1, 2, 3]) and abs(np.linalg.norm(q) - 1) < 1e-15
    # the negated axes: a proper rotation whose matrix is -(the normalized columns)
    axes = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0)
    x, y, z, w = Rotation.from_matrix(-axes).as_quat()
    assert min(np.linalg.norm(q - [w, x, y, z]), np.linalg.norm(q + [w, x, y, z])) < 1e-12


def test_record_matches_only_its_own_result():
    values = inertia.result_values(_result(), 1000.0)
    record = inertia.make_record(values, "abc", True, "EXACT")
    as_float32 = {k: np.float32(v) if np.ndim(v) == 0 else np.asarray(v, np.float32) for k, v in values.items()}
    assert inertia.record_matches(record, as_float32, ("abc", True, "EXACT"))
    assert not inertia.record_matches(record, as_float32, ("abd", True, "EXACT"))  # another source
    edited = dict(record, mass=3.0)
    assert not inertia.record_matches(edited, as_float32, ("abc", True, "EXACT"))  # the digest fails
    typed = dict(as_float32, mass=np.float32(2.5))
    assert not inertia.record_matches(record, typed, ("abc", True, "EXACT"))  # the float copy changed
    assert not inertia.record_matches({"source": "abc"}, as_float32, ("abc", True, "EXACT"))  # malformed


def test_total_mass_scales_mass_and_inertia():
    v = inertia.result_values(_result(mass=2.0), 1.0, total_mass=5.0)
    assert v["mass"] == 5.0 and np.allclose(v["principal_moments"], [5, 10, 15])


def test_words():
    assert inertia.reworded("use mode='shell' here", "ui") == "use Mode: Shell here"
    assert inertia.reworded("use mode='shell' here", "cli") == "use --mode shell here"
    assert inertia.summary(_result().diagnostics) == "closed"
    assert "object space" in inertia.unscaled_note(False, (2.0, 1.0, 1.0))
    assert inertia.unscaled_note(True, (2.0, 1.0, 1.0)) == ""


@pytest.fixture
def entries():
    q = Rotation.from_euler("xyz", [0.3, -0.2, 1.1])
    x, y, z, w = q.as_quat()
    values = inertia.as_arrays(inertia.result_values(_result(), 1000.0))
    frame = ([0.5, -0.25, 0.0], [w, x, y, z], 2.0, [2.0, 4.0, 6.0])
    return [{"name": "Crate [props.blend]", "mode": "EXACT", "world_space": False, "values": values,
             "box_clamped": False, "diagnostics": "closed", "frame": frame}], q


def test_urdf_rpy_is_fixed_axis_xyz(entries):
    e, q = entries
    link = ET.fromstring(exporters.export_urdf(e)).find("link")
    assert link.get("name") == "Crate [props.blend]"
    rpy = [float(v) for v in link.find("inertial/origin").get("rpy").split()]
    assert np.allclose(Rotation.from_euler("xyz", rpy).as_matrix(), q.as_matrix(), atol=1e-9)
    assert float(link.find("inertial/mass").get("value")) == 2.0


def test_mjcf_and_json(entries):
    e, q = entries
    body = ET.fromstring(exporters.export_mjcf(e)).find("worldbody/body")
    w, x, y, z = (float(v) for v in body.find("inertial").get("quat").split())
    assert np.allclose(Rotation.from_quat([x, y, z, w]).as_matrix(), q.as_matrix(), atol=1e-9)
    d = json.loads(exporters.export_json(e))["Crate [props.blend]"]
    assert d["space"] == "object" and d["inertia"] == [[2.0, 0.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 6.0]]
    text = exporters.export_csv({"Crate": d}, {"Broken": "the mesh has no faces"}, "EXACT")
    rows = [r.split(",") for r in text.strip().splitlines()]
    assert rows[0] == exporters.CSV_COLUMNS and all(len(r) == len(rows[0]) for r in rows)
    assert rows[2][0] == "Broken" and rows[2][exporters.CSV_COLUMNS.index("error")] == "the mesh has no faces"


@pytest.mark.parametrize("local, words", [
    ([[0, 0, 0], [1, 0, 0], [3, 0, 0]], "the vertices lie on a line: only the long axis is defined; the medium and "
                                        "short axes are arbitrary"),
    ([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], "the vertices lie in a plane: only the short axis is defined; "
                                                      "the long and medium axes are arbitrary"),
    ([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], "no axis is defined (all three variances are "
                                                                     "equal"),
    ([[x, y, z] for x in (-4, 4) for y in (-1, 1) for z in (-1, 1)], "only the long axis is defined; the medium and "
                                                                     "short axes are arbitrary"),
])
def test_undefined_principal_axes_in_words(local, words):
    # rotkit's flags for shapes whose repeated variances are known, turned and moved; then the report's words.
    pts = np.array(local, dtype=float) @ Rotation.from_euler("xyz", [0.4, -0.3, 1.2]).as_matrix().T + [5, -2, 1]
    r = rotkit.principal_axes(pts)
    got = inertia.undefined_axes(r.defined, r.dimension)
    assert got is not None and words in got, got
    box = rotkit.principal_axes(np.array([[x, y, z] for x in (-2, 2) for y in (-1, 1) for z in (-0.5, 0.5)], float))
    assert inertia.undefined_axes(box.defined, box.dimension) is None
