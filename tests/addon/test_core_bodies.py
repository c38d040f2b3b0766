"""core.bodies: several meshes as one body (against analytic solids and trimesh), the overlap check
(against analytic common volumes) and shells; core.exporters' frame and unit statements."""

import csv
import io
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import trimesh

import rotkit
from addon.core import bodies, exporters, inertia


def box(lo, hi):
    """An outward, closed axis-aligned box: (8, 3) vertices, (12, 3) triangles."""
    m = trimesh.creation.box(bounds=[lo, hi])
    return np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces, dtype=np.int64)


def octahedron(center, r):
    v = np.array(center, dtype=np.float64) + r * np.array(
        [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
    f = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    return v, f


def piece(name, vf, density=1000.0):
    v, f = vf
    return bodies.Piece(name, v, f, rotkit.mass_properties(v, f, density=density))


def test_two_boxes_make_the_body_trimesh_and_the_parallel_axis_theorem_give():
    a, b = box([0, 0, 0], [1, 2, 3]), box([4, -1, 0.5], [6, 0, 1.5])
    body = bodies.combine([piece("A", a), piece("B", b)])
    both = trimesh.util.concatenate([trimesh.Trimesh(*a), trimesh.Trimesh(*b)])
    both.density = 1000.0
    assert abs(body.mass - 1000.0 * (6 + 2)) < 1e-9 * body.mass
    assert np.allclose(body.center_of_mass, both.center_mass, rtol=0, atol=1e-12)
    assert np.allclose(body.inertia, both.moment_inertia, rtol=1e-12, atol=1e-9)
    want = np.sort(np.linalg.eigvalsh(both.moment_inertia))[::-1]
    assert np.allclose(body.principal_moments, want, rtol=1e-12)
    r = rotkit.matrix_from_quat(body.principal_orientation)
    assert np.allclose(r @ np.diag(body.principal_moments) @ r.T, body.inertia, rtol=0, atol=1e-9 * want[0])
    box_m = body.mass / 12.0 * np.array([s[1] ** 2 + s[2] ** 2 for s in (body.box_size[[0, 1, 2]],
                                                                         body.box_size[[1, 0, 2]],
                                                                         body.box_size[[2, 0, 1]])])
    assert np.allclose(box_m, body.principal_moments, rtol=1e-9) and not body.box_clamped
    assert body.pieces == ["A", "B"] and body.diagnostics.closed


def test_an_inside_out_piece_is_flipped_as_itself_not_a_cavity_of_the_others():
    v, f = box([0, 0, 0], [1, 1, 1])
    w, g = box([3, 0, 0], [4, 1, 1])
    body = bodies.combine([piece("A", (v, f)), piece("B", (w, g[:, ::-1]))])
    assert abs(body.mass - 2000.0) < 1e-9 and body.diagnostics.inverted


def test_overlap_is_found_and_estimated_where_the_solids_share_volume():
    cube = piece("Cube", box([0, 0, 0], [1, 1, 1]))
    octa = piece("Octa", octahedron([1.0, 0.5, 0.5], 0.5))  # half of it inside the cube
    found = bodies.overlaps([cube, octa])
    assert len(found) == 1 and found[0][:2] == ("Cube", "Octa")
    common = 0.5 * (4.0 / 3.0) * 0.5**3  # half the octahedron
    assert abs(found[0][2] - common) < 0.05 * common, found
    assert abs(found[0][3] - 0.5) < 0.05


def test_pieces_that_touch_or_are_apart_do_not_overlap():
    a = piece("A", box([0, 0, 0], [1, 1, 1]))
    touching = piece("B", box([1, 0, 0], [2, 1, 1]))
    inside_box_only = piece("C", octahedron([1.45, 1.45, 0.5], 0.5))  # bounding boxes overlap, solids do not
    assert bodies.overlaps([a, touching, inside_box_only]) == []


def test_winding_numbers_and_shells():
    v, f = box([0, 0, 0], [1, 1, 1])
    w = bodies.winding_numbers([[0.5, 0.5, 0.5], [1.5, 0.5, 0.5], [0.99, 0.01, 0.5]], v, f)
    assert np.allclose(w, [1, 0, 1], atol=1e-9)
    v2, f2 = box([3, 0, 0], [4, 1, 1])
    verts, tris = np.vstack([v, v2]), np.vstack([f, f2 + len(v)])
    assert len(set(bodies.shells(tris, len(verts)))) == 2
    parts = bodies.split_shells(verts, tris)
    assert [len(p[0]) for p in parts] == [8, 8] and np.allclose(parts[1][0].min(axis=0), [3, 0, 0])
    assert len(bodies.split_shells(v, f)) == 1


def _entry(unit_scale, mode="EXACT", world=True, name="Crate"):
    v, f = box([0, 0, 0], [2, 2, 2])
    r = rotkit.mass_properties(v, f, density=1000.0, mode=mode.lower())
    values = inertia.as_arrays(inertia.result_values(r, 1000.0))
    return {"name": name, "mode": mode, "world_space": world, "values": values, "box_clamped": False,
            "diagnostics": "closed", "frame": inertia.object_frame_inertial(values, False), "object": name,
            "unit_scale": unit_scale}, v


@pytest.mark.parametrize("scale", [1.0, 0.01])
def test_every_export_states_its_frame_and_units_and_the_si_factors_are_right(scale):
    e, v = _entry(scale)
    d = json.loads(exporters.export_json([e]))["Crate"]
    assert d["frame"] == "world" and d["object_frame"]["frame"].startswith("object 'Crate'")
    u = d["units"]
    # Independent: the same cube in metres, with the density stated in kg/m^3 (trimesh).
    si = trimesh.Trimesh(v * scale, trimesh.creation.box(bounds=[[0, 0, 0], [2, 2, 2]]).faces)
    si.density = u["density_si"]
    assert abs(u["density_si"] - 1000.0 / scale**3) <= 1e-12 * u["density_si"]
    assert abs(d["mass"] * u["to_si"]["mass"] - si.mass) < 1e-9 * si.mass
    assert abs(d["volume"] * u["to_si"]["volume"] - si.volume) < 1e-12 * si.volume
    assert np.allclose(np.array(d["inertia"]) * u["to_si"]["inertia"], si.moment_inertia, rtol=1e-9, atol=1e-12)
    assert np.allclose(np.array(d["center_of_mass"]) * u["to_si"]["length"], si.center_mass, rtol=1e-12)
    assert f"1 unit = {scale:g} m" in u["length"] and "kg/m^3" in u["density"]
    for text in (exporters.export_urdf([e]), exporters.export_mjcf([e])):
        ET.fromstring(text)  # still well-formed
        head = text.split("<robot")[0] if "<robot" in text else text.split("<mujoco")[0]
        assert "Crate: frame object 'Crate'" in head and f"1 unit = {scale:g} m" in head
        assert ("SI as written" in head) == (scale == 1.0)
        if scale != 1.0:
            assert "multiply lengths by 0.01 and inertia by 0.0001" in head
    rows = list(csv.DictReader(io.StringIO(exporters.export_csv({"Crate": d}, {}, "EXACT"))))
    assert rows[0]["frame"] == "world" and float(rows[0]["metres_per_unit"]) == scale
    assert rows[0]["density_unit"] == "kg per cubic scene unit"


def test_shell_mode_states_a_density_per_area_and_object_space_names_the_object():
    e, _ = _entry(0.5, mode="SHELL", world=False)
    d = json.loads(exporters.export_json([e]))["Crate"]
    assert d["units"]["density_per"] == "area" and "kg/m^2" in d["units"]["density"]
    assert d["units"]["density_si"] == 1000.0 / 0.25 and d["frame"].startswith("object 'Crate'")
    rows = list(csv.DictReader(io.StringIO(exporters.export_csv({"Crate": d}, {}, "SHELL"))))
    assert rows[0]["density_unit"] == "kg per square scene unit"
