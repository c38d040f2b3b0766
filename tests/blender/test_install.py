"""The extension as a user installs it: real zip, real installer, isolated user dir."""

import sys
import zipfile
from pathlib import Path

import addon_utils
import bpy
import numpy as np
from conftest import MODULE, USER_DIR, Installed, handler_snapshot, operator_reports


def test_zip_bundles_a_self_contained_wheel():
    with zipfile.ZipFile(Installed.zip_path) as z:
        wheels = sorted(n for n in z.namelist() if n.startswith("wheels/") and n.endswith(".whl"))
        assert "blender_manifest.toml" in z.namelist()
        manifest = z.read("blender_manifest.toml").decode()
        # One wheel per Python generation Blender ships (4.2-4.5: 3.11, 5.x: 3.13), both for glibc 2.28.
        assert [w.split("-")[2] for w in wheels] == ["cp311", "cp313"], wheels
        assert all(w.endswith("-manylinux_2_28_x86_64.whl") for w in wheels), wheels
        assert all(f'"./{w}"' in manifest for w in wheels), manifest
        mine = next(w for w in wheels if f"-cp{sys.version_info.major}{sys.version_info.minor}-" in w)
        with z.open(mine) as f, zipfile.ZipFile(f) as wheel:
            names = wheel.namelist()
    assert not any("libosdCPU" in n for n in names), names  # OpenSubdiv is linked in statically
    assert any(n.startswith("rotkit/_native.") and n.endswith(".so") for n in names)
    # Typed (PEP 561): type checkers read rotkit/_native.pyi once the wheel is installed.
    assert {"rotkit/py.typed", "rotkit/_native.pyi"} <= set(names)


def test_installed_and_enabled_in_isolated_user_dir():
    assert not Installed.rotkit_findable_before, "rotkit must not be importable before the extension installs"
    assert Installed.result == {"FINISHED"}
    assert MODULE in bpy.context.preferences.addons
    assert MODULE in sys.modules
    import rotkit

    path = Path(rotkit.__file__).resolve()
    assert USER_DIR.resolve() in path.parents, path
    assert Path(sys.prefix).resolve() not in path.parents


def test_opensubdiv_resolves_from_inside_the_extension():
    import rotkit

    native = Path(rotkit._native.__file__)
    assert USER_DIR.resolve() in native.resolve().parents, native
    # OpenSubdiv is inside the module (static): no libosdCPU comes from the extension (bpy maps its own).
    maps = Path("/proc/self/maps").read_text().splitlines()
    assert not [line for line in maps if "libosdCPU" in line and str(USER_DIR.resolve()) in line]
    assert not [line for line in maps if "libosdCPU" in line and "/usr/lib" in line]
    assert rotkit.OPENSUBDIV_VERSION.startswith("v3_")
    # ... and it works: a cube's Catmull-Clark limit surface has the right topology.
    quads = rotkit.subdivide(np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float),
                             np.full(6, 4), np.array([0, 1, 3, 2, 4, 6, 7, 5, 0, 4, 5, 1, 2, 3, 7, 6, 0, 2, 6, 4,
                                                      1, 5, 7, 3]), 1)[1]
    assert quads.shape == (24, 4)


def test_operators_and_panels_registered():
    assert bpy.ops.object.rotkit_principal_axes.get_rna_type().identifier == "OBJECT_OT_rotkit_principal_axes"
    assert hasattr(bpy.types, "ROTKIT_PT_principal_axes")
    assert hasattr(bpy.types.Object, "rotkit")


def test_operator_matches_independent_covariance(scene):
    rng = np.random.default_rng(5)
    local = rng.normal(size=(500, 3)) * [3.0, 1.5, 0.4]
    mesh = bpy.data.meshes.new("cloud")
    mesh.from_pydata(local.tolist(), [], [])
    ob = bpy.data.objects.new("Cloud", mesh)
    scene.collection.objects.link(ob)
    ob.location = (10.0, -4.0, 2.0)
    ob.rotation_euler = (0.4, -0.3, 1.2)
    bpy.context.view_layer.objects.active = ob
    ob.select_set(True)
    bpy.context.view_layer.update()

    result, out = operator_reports(bpy.ops.object.rotkit_principal_axes, add_empty=True)
    assert result == {"FINISHED"}
    assert "Cloud: long axis" in out

    # Independent truth: numpy on world-space float32 vertices, via mathutils matrices.
    verts = np.array([ob.matrix_world @ v.co for v in mesh.vertices])
    cov = np.cov(verts.T, bias=True)
    evals, evecs = np.linalg.eigh(cov)
    p = ob.rotkit.principal
    assert p.valid
    assert np.allclose(p.center, verts.mean(axis=0), rtol=0, atol=1e-4)
    assert np.allclose(p.variances, evals[::-1], rtol=1e-4, atol=0)
    long_axis = np.array(p.orientation.to_matrix().col[0])
    assert abs(abs(long_axis @ evecs[:, -1]) - 1.0) < 1e-4

    empty = bpy.data.objects["Cloud_principal_axes"]
    assert empty.empty_display_type == "CUBE"
    # The empty's local X is the long axis; its scale spans the box (half sizes).
    ex = np.array(empty.matrix_world.to_3x3().col[0])
    assert abs(abs(ex @ evecs[:, -1]) - np.linalg.norm(ex)) < 1e-3
    proj = (verts - np.array(empty.location)) @ evecs[:, ::-1]
    assert np.allclose(np.abs(proj).max(axis=0), np.array(empty.scale), rtol=1e-3)


def test_operator_poll_and_bad_input(scene):
    # No mesh selected: poll fails with a message.
    assert not bpy.ops.object.rotkit_principal_axes.poll()
    mesh = bpy.data.meshes.new("empty")
    ob = bpy.data.objects.new("EmptyMesh", mesh)
    scene.collection.objects.link(ob)
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob
    assert bpy.ops.object.rotkit_principal_axes.poll()
    n_objects = len(bpy.data.objects)
    result, out = operator_reports(bpy.ops.object.rotkit_principal_axes, add_empty=True)
    assert result == {"ERROR"} and "EmptyMesh: the mesh has no vertices" in out
    assert len(bpy.data.objects) == n_objects and not ob.rotkit.principal.valid


def test_disable_leaves_nothing_behind():
    try:
        addon_utils.disable(MODULE, default_set=True)
        assert MODULE not in bpy.context.preferences.addons
        for name in ("ROTKIT_PT_principal_axes", "ROTKIT_PG_principal_axes", "ROTKIT_PG_object"):
            assert not hasattr(bpy.types, name), name
        assert not hasattr(bpy.types.Object, "rotkit")
        try:
            bpy.ops.object.rotkit_principal_axes.get_rna_type()
            registered = True
        except KeyError:
            registered = False
        assert not registered
        assert handler_snapshot() == Installed.handlers_before
    finally:
        addon_utils.enable(MODULE, default_set=True)
    assert MODULE in bpy.context.preferences.addons
    assert hasattr(bpy.types.Object, "rotkit")


def test_add_oriented_box_is_the_principal_box(scene):
    rng = np.random.default_rng(9)
    mesh = bpy.data.meshes.new("pts")
    mesh.from_pydata((rng.normal(size=(300, 3)) * [2.0, 0.7, 0.2]).tolist(), [], [])
    ob = bpy.data.objects.new("Pts", mesh)
    scene.collection.objects.link(ob)
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob
    assert operator_reports(bpy.ops.object.rotkit_add_oriented_box)[0] == {"FINISHED"}
    box = bpy.data.objects["Pts_principal_axes"]
    verts = np.array([v.co for v in mesh.vertices])
    # Every vertex lies inside the box (its local coordinates within [-1, 1]), and touches each face pair.
    local = (np.array(box.matrix_world.inverted()) @ np.c_[verts, np.ones(len(verts))].T).T[:, :3]
    assert np.abs(local).max() < 1 + 1e-5
    assert np.allclose(np.abs(local).max(axis=0), 1.0, atol=1e-5)
