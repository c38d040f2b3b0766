"""Inertia on production-like data (issue 19, items 9, 10, 12), in headless Blender: Rigify's
widget meshes in a selection, the exports' frame and unit statements, several objects as one body.
Oracles: MuJoCo's compiler (mujoco), trimesh, analytic solids."""

import time
from pathlib import Path

import bpy
import numpy as np
import pytest
import trimesh
from conftest import ROOT, addon_module, operator_reports, select_only
from mathutils import Matrix, Quaternion, Vector
from scipy.spatial import ConvexHull, Delaunay

REAL = ROOT / "build" / "realdata"
MESHES = REAL / "meshes"


def _compute(**kwargs):
    return operator_reports(bpy.ops.object.rotkit_mass_properties, **kwargs)


def test_widget_meshes_in_a_selection_are_skipped_with_one_line(scene, rigify_human):
    bpy.ops.wm.open_mainfile(filepath=str(rigify_human), load_ui=False)
    widgets = [o for o in bpy.data.objects if o.name.startswith("WGT-")][:40]
    for w in widgets:  # into the view layer, so they can be selected with the rig's props
        bpy.context.scene.collection.objects.link(w)
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    cube = bpy.context.active_object
    select_only(cube, *widgets)
    result, out = _compute(density=1000.0)
    assert result == {"FINISHED"}, out
    assert cube.rotkit.mass.valid and abs(cube.rotkit.mass.mass - 8000.0) < 1e-2
    lines = [line for line in out.splitlines() if "WGT-" in line]
    assert len(lines) == 1 and "Skipped 40 mesh(es) without faces" in lines[0], out
    assert "ERROR" not in out, out
    assert not any(w.rotkit.mass.valid for w in widgets)
    # Only widgets selected: refused, with the one line.
    select_only(*widgets)
    result, out = _compute(density=1000.0)
    assert result != {"FINISHED"} and "Skipped 40 mesh(es) without faces" in out, out
    assert all(line.count("WGT-") == 3 for line in out.splitlines() if "WGT-" in line), out  # one line
    bpy.ops.wm.read_homefile(use_empty=True)


# --- Several objects as one body, against MuJoCo's compiler (item 12) ---

VHACD = ["duck_vhacd.obj", "teddy2_VHACD_CHs.obj", "lego_vhacd.obj"]


def split_obj(path: Path, folder: Path) -> list[Path]:
    """The OBJ's objects ('o' blocks) as separate OBJ files (face indices are global in OBJ: renumbered)."""
    pieces, verts, offset = [], [], 0
    current = None
    for line in path.read_text().splitlines():
        if line.startswith("o "):
            if current is not None:
                pieces.append(current)
            offset += len(verts)
            verts = []
            current = {"v": verts, "f": [], "offset": offset}
        elif line.startswith("v ") and current is not None:
            verts.append(line)
        elif line.startswith("f ") and current is not None:
            idx = [int(x.split("/")[0]) for x in line.split()[1:]]
            current["f"].append("f " + " ".join(str(i - current["offset"]) for i in idx))
    pieces.append(current)
    out = []
    for i, p in enumerate(pieces):
        f = folder / f"{path.stem}_{i}.obj"
        f.write_text("\n".join(p["v"] + p["f"]) + "\n")
        out.append(f)
    return out


def mujoco_body(objs: list[Path], density=1000.0):
    """MuJoCo's mass, center of mass and principal moments (descending) of one body whose geoms are
    the OBJ meshes (inertia 'exact': the closed meshes' solids), at the world origin."""
    import mujoco

    assets = "".join(f'<mesh name="m{i}" file="{p}" inertia="exact"/>' for i, p in enumerate(objs))
    geoms = "".join(f'<geom type="mesh" mesh="m{i}" density="{density}"/>' for i in range(len(objs)))
    xml = (f'<mujoco><asset>{assets}</asset><worldbody><body name="b"><freejoint/>{geoms}</body>'
           "</worldbody></mujoco>")
    model = mujoco.MjModel.from_xml_string(xml)
    return (float(model.body_mass[1]), np.array(model.body_ipos[1], dtype=np.float64),
            np.sort(np.array(model.body_inertia[1], dtype=np.float64))[::-1])


def import_pieces(path: Path):
    """Blender's own OBJ importer, axes as in the file (Y forward, Z up: no conversion); then each piece
    gets its own object transform with its mesh moved back, so the world positions stay the file's
    and only code that applies each object's world matrix measures them right."""
    before = set(bpy.data.objects)
    bpy.ops.wm.obj_import(filepath=str(path), forward_axis="Y", up_axis="Z")
    obs = sorted(set(bpy.data.objects) - before, key=lambda o: o.name)
    rng = np.random.default_rng(7)
    for ob in obs:
        m = Matrix.LocRotScale(Vector(rng.normal(size=3)), Quaternion(rng.normal(size=4)).normalized(), None)
        world = ob.matrix_world.copy()
        ob.matrix_world = m
        ob.data.transform(m.inverted() @ world)
    bpy.context.view_layer.update()
    return obs


def convex_common_volume(va, vb, n=40000, seed=3):
    """Independent: the common volume of two convex pieces by Monte Carlo with SciPy's Delaunay tests."""
    lo, hi = np.maximum(va.min(0), vb.min(0)), np.minimum(va.max(0), vb.max(0))
    if np.any(hi <= lo):
        return 0.0
    pts = np.random.default_rng(seed).uniform(lo, hi, size=(n, 3))
    inside = (Delaunay(va).find_simplex(pts) >= 0) & (Delaunay(vb).find_simplex(pts) >= 0)
    return float(inside.mean() * np.prod(hi - lo))


def _world_vertices(ob):
    return np.array([tuple(ob.matrix_world @ v.co) for v in ob.data.vertices], dtype=np.float64)


@pytest.mark.parametrize("name", VHACD)
def test_convex_decomposition_pieces_as_one_body_equal_mujocos_body(scene, tmp_path, name):
    path = MESHES / name
    objs = split_obj(path, tmp_path)
    obs = import_pieces(path)
    assert len(obs) == len(objs) > 1
    select_only(*obs)
    t0 = time.perf_counter()
    result, out = _compute(density=1000.0, one_body=True)
    seconds = time.perf_counter() - t0
    assert result == {"FINISHED"}, out
    p = obs[0].rotkit.mass
    got = addon_module("features.inertia.store").stored_values(obs[0])
    mass, com, moments = mujoco_body(objs)
    rel_mass = abs(got["mass"] - mass) / mass
    size = np.linalg.norm(np.ptp(np.vstack([_world_vertices(o) for o in obs]), axis=0))
    rel_com = np.linalg.norm(got["center_of_mass"] - com) / size
    rel_moments = np.max(np.abs(got["principal_moments"] - moments) / moments)
    print(f"{name}: {len(obs)} pieces, mass {got['mass']:.9g} vs MuJoCo {mass:.9g}: rel {rel_mass:.1e}; "
          f"com rel {rel_com:.1e}; moments rel {rel_moments:.1e}; operator {seconds:.2f} s")
    # Blender keeps positions in float32: about 1e-7 relative, MuJoCo reads the file's decimals.
    assert rel_mass < 2e-6 and rel_com < 2e-6 and rel_moments < 5e-6
    assert p.world_space and obs[0]["_rotkit_body"].split("\n") == [o.name_full for o in obs]
    # The overlap warnings name exactly the pairs whose solids clearly share volume (SciPy's test).
    warned = {tuple(sorted(line.split(": ", 1)[-1].split(" overlap")[0].split(" and "))): line
              for line in out.splitlines() if " overlap (about" in line}
    verts = {o.name_full: _world_vertices(o) for o in obs}
    vols = {o.name_full: ConvexHull(verts[o.name_full]).volume for o in obs}
    clear, apart = 0, 0
    for i, a in enumerate(obs):
        for b in obs[i + 1:]:
            pair = tuple(sorted((a.name_full, b.name_full)))
            common = convex_common_volume(verts[pair[0]], verts[pair[1]])
            share = common / min(vols[pair[0]], vols[pair[1]])
            if share > 0.02:
                clear += 1
                assert pair in warned, (pair, share, list(warned))
            elif share == 0.0:
                apart += 1
                assert pair not in warned, (pair, warned[pair])
    print(f"{name}: {len(warned)} overlap warnings; SciPy: {clear} pairs share > 2%, {apart} share nothing")


def test_single_pieces_and_a_mesh_of_two_shells_against_mujoco(scene, tmp_path):
    path = MESHES / "duck_vhacd.obj"
    objs = split_obj(path, tmp_path)
    obs = import_pieces(path)
    for ob, obj in zip(obs, objs, strict=True):  # each piece alone: the plain operator, world space
        select_only(ob)
        result, out = _compute(density=1000.0)
        assert result == {"FINISHED"}, out
        got = addon_module("features.inertia.store").stored_values(ob)
        mass, com, moments = mujoco_body([obj])
        assert abs(got["mass"] - mass) < 2e-6 * mass and np.max(np.abs(got["principal_moments"] - moments)
                                                                / moments) < 5e-6, (ob.name, got, mass, moments)
    # Two pieces joined into one mesh: two shells, named in a warning; the body is still MuJoCo's.
    names = [o.name for o in obs]
    select_only(obs[0], obs[1])
    bpy.ops.object.join()  # into obs[0]; obs[1] is gone
    select_only(*[bpy.data.objects[n] for n in names if n in bpy.data.objects])
    result, out = _compute(density=1000.0, one_body=True)
    assert result == {"FINISHED"}, out
    assert f"{obs[0].name} has 2 separate shells" in out, out
    got = addon_module("features.inertia.store").stored_values(obs[0])
    mass, _, moments = mujoco_body(objs)
    assert abs(got["mass"] - mass) < 2e-6 * mass


def test_one_body_with_a_total_mass_and_its_density(scene):
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    a = bpy.context.active_object
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(5, 0, 0))
    b = bpy.context.active_object
    select_only(a, b)
    result, out = _compute(one_body=True, use_total_mass=True, total_mass=9.0)
    assert result == {"FINISHED"}, out
    v = addon_module("features.inertia.store").stored_values(a)
    assert v["mass"] == 9.0 and abs(v["density"] - 1.0) < 1e-12  # 9 over 1 + 8 cubic units
    # Analytic: the two cubes' center of mass and moments about it (parallel axes).
    com = (1.0 * 0.0 + 8.0 * 5.0) / 9.0
    assert np.allclose(v["center_of_mass"], [com, 0, 0], atol=1e-6)
    ixx = 1.0 * 2 / 12 + 8.0 * 8 / 12
    iyy = ixx + 1.0 * com**2 + 8.0 * (5.0 - com) ** 2
    assert np.allclose(sorted(v["principal_moments"]), sorted([ixx, iyy, iyy]), rtol=1e-6)


def test_one_body_refuses_a_selection_with_a_piece_it_cannot_measure(scene):
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    cube = bpy.context.active_object
    bpy.ops.mesh.primitive_monkey_add(location=(3, 0, 0))  # open: exact mode refuses it
    monkey = bpy.context.active_object
    select_only(cube, monkey)
    result, out = _compute(density=1000.0, one_body=True)
    assert result != {"FINISHED"} and monkey.name in out and "not computed" in out, out
    assert not cube.rotkit.mass.valid  # nothing stored


# --- Every export states its frame and units (item 10) ---


def _xml_comments(text: str) -> str:
    return " ".join(part.split("-->")[0] for part in text.split("<!--")[1:])


@pytest.mark.parametrize("fmt", ["JSON", "URDF", "MJCF"])
def test_the_export_operator_states_frame_and_units(scene, tmp_path, fmt):
    import json

    scene.unit_settings.scale_length = 0.01  # a centimetre scene
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(1, 2, 3), rotation=(0.3, 0.2, 0.1))
    cube = bpy.context.active_object
    cube.name = "Crate"
    select_only(cube)
    assert _compute(density=1000.0, mode="SHELL", space="LOCAL")[0] == {"FINISHED"}
    path = tmp_path / f"crate.{fmt.lower()}"
    assert bpy.ops.export_scene.rotkit_inertia(filepath=str(path), format=fmt) == {"FINISHED"}
    text = path.read_text()
    if fmt == "JSON":
        d = json.loads(text)["Crate"]
        assert d["frame"].startswith("object 'Crate'") and d["object_frame"]["frame"].startswith("object 'Crate'")
        u = d["units"]
        assert u["metres_per_unit"] == pytest.approx(0.01, rel=1e-6) and u["density_per"] == "area"
        assert "kg/m^2" in u["density"] and u["density_si"] == pytest.approx(1000.0 / 0.01**2, rel=1e-6)
        # SI, independently: the shell's area in m^2 (trimesh) times the stated density per m^2.
        v = np.array([tuple(x.co) for x in cube.data.vertices]) * 0.01
        m = trimesh.convex.convex_hull(v)
        assert d["mass"] * u["to_si"]["mass"] == pytest.approx(m.area * u["density_si"], rel=1e-6)
    else:
        said = _xml_comments(text)
        assert "Crate: frame object 'Crate' (its origin and axes, without scale)" in said, said
        assert "1 unit = 0.01 m" in said and "multiply lengths by 0.01 and inertia by 0.0001" in said, said
        assert "per square scene unit" in said and "kg/m^2" in said, said
