"""Inertia tools in headless Blender, on the installed extension. Oracles: analytic
solids, trimesh and SciPy's qhull on Blender's own vertex data, mathutils."""

import json
import math
import xml.etree.ElementTree as ET

import bpy
import numpy as np
import pytest
import trimesh
from conftest import addon_module, operator_reports, relink_from_library, select_only
from mathutils import Euler, Matrix, Quaternion
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation


def _add(op, **kwargs):
    op(**kwargs)
    ob = bpy.context.active_object
    select_only(ob)
    return ob


def _world_arrays(ob):
    """Independent copy-out: mathutils per vertex, Blender's loop triangles."""
    mesh = ob.data
    mesh.calc_loop_triangles()
    V = np.array([tuple(ob.matrix_world @ v.co) for v in mesh.vertices])
    F = np.array([tuple(t.vertices) for t in mesh.loop_triangles])
    return V, F


def _compute(**kwargs):
    result, out = operator_reports(bpy.ops.object.rotkit_mass_properties, **kwargs)
    return result, out


def _inertia(p):
    return np.array(p.inertia).reshape(3, 3)


def test_registered():
    for op in (
        "rotkit_mass_properties",
        "rotkit_add_inertia_box",
        "rotkit_align_principal",
        "rotkit_set_rigid_body_mass",
    ):
        assert getattr(bpy.ops.object, op).get_rna_type() is not None
    assert bpy.ops.export_scene.rotkit_inertia.get_rna_type() is not None
    assert hasattr(bpy.types, "ROTKIT_PT_inertia")
    assert "mass" in bpy.types.Object.bl_rna.properties["rotkit"].fixed_type.properties


def test_cube_is_exact(scene):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0, location=(3, -2, 5), rotation=(0.3, 0.2, 0.1))
    result, out = _compute(density=2.0)
    assert result == {"FINISHED"} and "Cube: mass 16" in out and "copy-out" in out
    p = ob.rotkit.mass
    assert p.valid and p.world_space and p.closed
    assert p.volume == pytest.approx(8.0, rel=1e-6) and p.mass == pytest.approx(16.0, rel=1e-6)
    assert np.allclose(p.center_of_mass, (3, -2, 5), atol=1e-5)
    assert np.allclose(_inertia(p), np.eye(3) * 16.0 * 8 / 12, atol=1e-4)
    assert np.allclose(p.box_size, 2.0, atol=1e-5)


def test_uv_and_ico_sphere_against_trimesh_and_analytic(scene):
    for op, kw in (
        (bpy.ops.mesh.primitive_uv_sphere_add, {"segments": 64, "ring_count": 32}),
        (bpy.ops.mesh.primitive_ico_sphere_add, {"subdivisions": 5}),
    ):
        ob = _add(op, radius=1.5, location=(10, 0, 0), **kw)
        assert _compute()[0] == {"FINISHED"}
        p = ob.rotkit.mass
        V, F = _world_arrays(ob)
        truth = trimesh.triangles.mass_properties(V[F], density=1000.0)
        assert p.mass == pytest.approx(truth.mass, rel=1e-6)
        assert np.allclose(p.center_of_mass, truth.center_mass, atol=1e-5)
        assert np.allclose(_inertia(p), truth.inertia, atol=1e-6 * np.abs(truth.inertia).max())
        sphere = 4 / 3 * math.pi * 1.5**3
        assert p.volume == pytest.approx(sphere, rel=5e-3)  # inscribed polyhedron, O(h^2)
        bpy.data.objects.remove(ob)


def test_cylinder_prism_is_exact(scene):
    # Blender's cylinder has n-gon caps (through loop_triangles): the inscribed prism is exact.
    ob = _add(bpy.ops.mesh.primitive_cylinder_add, vertices=32, radius=1.0, depth=2.0)
    assert _compute(density=1.0)[0] == {"FINISHED"}
    p = ob.rotkit.mass
    assert p.volume == pytest.approx(0.5 * 32 * math.sin(2 * math.pi / 32) * 2.0, rel=1e-6)
    V, F = _world_arrays(ob)
    truth = trimesh.triangles.mass_properties(V[F])
    assert np.allclose(_inertia(p), truth.inertia, atol=1e-6)
    # Principal frame: the cylinder axis (z) has the smallest moment here (I_z = m r^2/2 < I_x).
    R = Quaternion(p.principal_orientation).to_matrix()
    assert abs(abs(R.col[2].z) - 1.0) < 1e-6


def test_suzanne_is_open(scene):
    ob = _add(bpy.ops.mesh.primitive_monkey_add)
    n = len(bpy.data.objects)
    result, out = _compute(mode="EXACT")
    assert result == {"ERROR"} and "Suzanne: mass_properties: mode 'exact' needs a closed" in out
    assert "open (" in out and "Mode: Shell" in out and "mode='" not in out and not ob.rotkit.mass.valid
    assert len(bpy.data.objects) == n
    assert _compute(mode="SHELL", density=3.0)[0] == {"FINISHED"}
    V, F = _world_arrays(ob)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum()
    assert ob.rotkit.mass.area == pytest.approx(area, rel=1e-6)
    assert ob.rotkit.mass.mass == pytest.approx(3.0 * area, rel=1e-6)
    assert _compute(mode="CONVEX", density=1.0)[0] == {"FINISHED"}
    assert ob.rotkit.mass.volume == pytest.approx(ConvexHull(V).volume, rel=1e-6)


def test_total_mass_and_object_space(scene):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0, location=(5, 5, 5))
    ob.scale = (2.0, 1.0, 1.0)
    bpy.context.view_layer.update()
    assert _compute(use_total_mass=True, total_mass=10.0, space="LOCAL")[0] == {"FINISHED"}
    p = ob.rotkit.mass
    assert not p.world_space and p.mass == pytest.approx(10.0)
    assert np.allclose(p.center_of_mass, 0.0, atol=1e-6) and p.density == pytest.approx(10.0)
    assert np.allclose(_inertia(p), np.eye(3) * 10 / 6, atol=1e-5)
    assert _compute(use_total_mass=True, total_mass=10.0, space="WORLD")[0] == {"FINISHED"}
    assert np.allclose(np.diag(_inertia(p)), [10 / 12 * 2, 10 / 12 * 5, 10 / 12 * 5], atol=1e-5)


def test_modifiers_are_applied(scene):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0)
    ob.modifiers.new("arr", "ARRAY").count = 2  # two closed cubes side by side
    result, out = _compute(density=1.0)
    assert result == {"FINISHED"}, out
    assert ob.rotkit.mass.volume == pytest.approx(16.0, rel=1e-6)
    assert np.allclose(ob.rotkit.mass.center_of_mass, (1, 0, 0), atol=1e-6)
    # Merged, the two inner faces share their edges with four faces: non-manifold.
    ob.modifiers["arr"].use_merge_vertices = True
    result, out = _compute(density=1.0)
    assert result == {"ERROR"} and "Cube:" in out and "non-manifold (4 edges" in out, out


def _nan_mesh(scene):
    mesh = bpy.data.meshes.new("nan")
    mesh.from_pydata(
        [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [], [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
    )
    mesh.vertices[3].co = (float("nan"), 0, 1)
    ob = bpy.data.objects.new("NaNMesh", mesh)
    scene.collection.objects.link(ob)
    return ob


def test_bad_input_reports_and_changes_nothing(scene, tmp_path):
    empty = bpy.data.objects.new("EmptyMesh", bpy.data.meshes.new("e"))
    scene.collection.objects.link(empty)
    select_only(empty)
    result, out = _compute()
    assert result == {"ERROR"} and "EmptyMesh: the mesh has no vertices" in out
    nan = _nan_mesh(scene)
    select_only(nan)
    result, out = _compute()
    assert result == {"ERROR"} and "NaNMesh: mass_properties: argument 'vertices' contains NaN" in out
    tri = bpy.data.meshes.new("tri")
    tri.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    one = bpy.data.objects.new("OneTriangle", tri)
    scene.collection.objects.link(one)
    select_only(one)
    result, out = _compute()
    assert result == {"ERROR"} and "OneTriangle:" in out and "open (3 boundary edges" in out
    # On a subdivided or limit mesh the edge counts are the refined mesh's, and the report says so.
    for kwargs in ({"subdivision_levels": 2}, {"limit_surface": True}):
        result, out = _compute(**kwargs)
        assert result == {"ERROR"} and "OneTriangle: after subdividing to level 2" in out, (kwargs, out)
    assert not any(o.rotkit.mass.valid for o in (empty, nan, one))

    # A linked (library) object: nothing may be written to it.
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.name = "LibCube"
    linked = relink_from_library(scene, bpy.context.active_object, tmp_path / "lib.blend")
    select_only(linked)
    n = len(bpy.data.objects)
    result, out = _compute()
    assert result == {"ERROR"} and "LibCube: is linked from library" in out
    assert len(bpy.data.objects) == n and not linked.rotkit.mass.valid
    result, out = operator_reports(bpy.ops.object.rotkit_principal_axes, add_empty=True)
    assert result == {"ERROR"} and "LibCube: is linked from library" in out
    assert len(bpy.data.objects) == n and not linked.rotkit.principal.valid


def test_add_inertia_box(scene):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0, location=(1, 2, 3))
    ob.scale = (3.0, 2.0, 1.0)
    ob.rotation_euler = (0.4, -0.2, 0.7)
    bpy.context.view_layer.update()
    assert not bpy.ops.object.rotkit_add_inertia_box.poll()  # nothing computed yet
    assert _compute()[0] == {"FINISHED"}
    result, out = operator_reports(bpy.ops.object.rotkit_add_inertia_box, parent=True)
    assert result == {"FINISHED"} and "Cube_inertia_box" in out
    box = bpy.data.objects["Cube_inertia_box"]
    assert box.parent is ob and box.empty_display_type == "CUBE"
    bpy.context.view_layer.update()
    # The empty's world matrix maps the [-1, 1] cube onto the object's (box-shaped) mesh.
    ours = np.array(box.matrix_world)
    corners = np.array([[sx, sy, sz, 1] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) @ ours.T
    cube = np.array([tuple(ob.matrix_world @ v.co) for v in ob.data.vertices])
    assert np.allclose(np.sort(corners[:, :3], axis=0), np.sort(cube, axis=0), atol=1e-5)
    # Moving the object carries the parented box.
    ob.location.x += 1
    bpy.context.view_layer.update()
    assert box.matrix_world.translation.x == pytest.approx(2.0, abs=1e-5)



@pytest.mark.parametrize("space", ["WORLD", "LOCAL"])
def test_a_parented_inertia_box_keeps_its_pose_under_non_uniform_scale(scene, space):
    """A box rotated inside a non-uniformly scaled object: parented, it must still be the unsheared box
    the result gives (world space), or exactly the object-space frame carried by the object (object space)."""
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0)
    ob.data.transform(Matrix.Rotation(0.5, 4, "Z") @ Matrix.Diagonal((2.0, 1.0, 0.5, 1.0)))
    ob.scale = (1.0, 3.0, 1.0)
    ob.rotation_euler = (0.2, 0.0, 0.3)
    ob.location = (1.0, -2.0, 0.5)
    bpy.context.view_layer.update()
    assert _compute(space=space)[0] == {"FINISHED"}
    p = ob.rotkit.mass
    half = np.diag([*(0.5 * np.array(p.box_size)), 1.0])
    frame = np.eye(4)
    frame[:3, :3] = Quaternion(p.principal_orientation).to_matrix()
    frame[:3, 3] = p.center_of_mass
    want = frame @ half if space == "WORLD" else np.array(ob.matrix_world) @ frame @ half
    for parent in (True, False):
        result, out = operator_reports(bpy.ops.object.rotkit_add_inertia_box, parent=parent)
        assert result == {"FINISHED"}, out
        box = bpy.data.objects[sorted(o.name for o in bpy.data.objects if o.name.startswith("Cube_inertia"))[-1]]
        assert (box.parent is ob) == parent
        bpy.context.view_layer.update()
        if space == "LOCAL" and not parent:  # a skewed box: no unparented empty can take it, and it says so
            assert "skews the object-space box" in out
            continue
        assert "skews" not in out
        assert np.allclose(np.array(box.matrix_world), want, atol=1e-5), (parent, np.array(box.matrix_world), want)
    if space == "WORLD":
        axes = want[:3, :3] / np.linalg.norm(want[:3, :3], axis=0)
        assert np.allclose(axes.T @ axes, np.eye(3), atol=1e-6)  # a box, not a parallelepiped


def test_align_to_principal_axes_keeps_the_mesh_in_place(scene):
    mesh = trimesh.creation.box(extents=[3.0, 2.0, 1.0])
    R = Rotation.from_euler("xyz", [0.5, 0.2, -0.4]).as_matrix()
    verts = np.asarray(mesh.vertices) @ R.T + [0.5, -0.25, 0.1]
    me = bpy.data.meshes.new("slab")
    me.from_pydata(verts.tolist(), [], mesh.faces.tolist())
    ob = bpy.data.objects.new("Slab", me)
    scene.collection.objects.link(ob)
    ob.location = (4, 0, 0)
    child = bpy.data.objects.new("Child", None)
    scene.collection.objects.link(child)
    child.parent = ob
    child.location = (0, 1, 0)
    select_only(ob)
    bpy.context.view_layer.update()
    before = np.array([tuple(ob.matrix_world @ v.co) for v in ob.data.vertices])
    child_before = child.matrix_world.copy()
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"FINISHED"} and "Slab: origin at the center of mass" in out
    bpy.context.view_layer.update()
    after = np.array([tuple(ob.matrix_world @ v.co) for v in ob.data.vertices])
    assert np.allclose(before, after, atol=1e-5)
    assert np.allclose(np.array(child.matrix_world), np.array(child_before), atol=1e-5)
    assert np.allclose(ob.matrix_world.translation, verts.mean(axis=0) + [4, 0, 0], atol=1e-5)
    # Local axes: longest side (smallest moment) is the third principal axis = local Z.
    local = np.array([tuple(v.co) for v in ob.data.vertices])
    assert np.allclose(np.ptp(local, axis=0), [1.0, 2.0, 3.0], atol=1e-5)
    # A shared mesh is refused, nothing moves.
    other = bpy.data.objects.new("Twin", ob.data)
    scene.collection.objects.link(other)
    m = ob.matrix_world.copy()
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"ERROR"} and "Slab: its mesh 'slab' is shared by 2 users" in out
    assert ob.matrix_world == m


def test_align_keeps_children_of_a_non_uniformly_scaled_object_and_refuses_animated_ones(scene):
    bpy.ops.mesh.primitive_cube_add(location=(3, 0, 0))
    body = bpy.context.object
    body.rotation_euler = (0.1, 0.2, 0.3)
    body.scale = (1.2, 0.8, 1.5)
    child = bpy.data.objects.new("Kid", None)
    scene.collection.objects.link(child)
    bpy.context.view_layer.update()
    child.parent = body
    child.matrix_world = Matrix.Translation((4, 1, 1))  # rotation identity, scale 1 in the world
    bpy.context.view_layer.update()
    kid_before = np.array(child.matrix_world)
    select_only(body)
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"FINISHED"}, out
    bpy.context.view_layer.update()
    # The child's world matrix is unchanged: turn, scale and place (not only its location).
    assert np.allclose(np.array(child.matrix_world), kid_before, atol=2e-6), np.array(child.matrix_world)
    # An object whose transform is keyed would be put back by its keys: refused, nothing changes.
    body.keyframe_insert("location", frame=1)
    world, mesh = np.array(body.matrix_world), [tuple(v.co) for v in body.data.vertices]
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"ERROR"} and f"{body.name}: its transform is animated (location)" in out, out
    assert np.array_equal(np.array(body.matrix_world), world) and [tuple(v.co) for v in body.data.vertices] == mesh
    # An open mesh: the UI's words for the advice.
    bpy.ops.mesh.primitive_monkey_add()
    select_only(bpy.context.object)
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"ERROR"} and "Mode: Shell" in out and "mode='" not in out, out


def test_align_keeps_vertex_parented_children_and_the_total_mass_and_refuses_what_it_cannot_place(scene):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    body = bpy.context.object
    tilt = Matrix.Rotation(0.5, 4, (1 / math.sqrt(2), 1 / math.sqrt(2), 0))
    body.data.transform(tilt @ Matrix.Diagonal((2, 0.7, 1.3, 1)))
    body.rotation_euler = (0.2, 0.3, 0.4)
    body.scale = (1, 2.5, 0.6)
    kid = bpy.data.objects.new("Kid3", None)
    scene.collection.objects.link(kid)
    kid.parent = body
    kid.parent_type = "VERTEX_3"
    kid.parent_vertices = (0, 3, 5)
    bpy.context.view_layer.update()
    kid_before = np.array(kid.matrix_world)
    select_only(body)
    assert _compute(use_total_mass=True, total_mass=7.0)[0] == {"FINISHED"}
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"FINISHED"}, out
    bpy.context.view_layer.update()
    assert np.allclose(np.array(kid.matrix_world), kid_before, atol=1e-5), np.array(kid.matrix_world) - kid_before
    assert abs(addon_module("features.inertia.store").stored_values(body)["mass"] - 7.0) < 1e-12
    # What Align cannot place is refused, nothing moved: an active constraint, a skewing parent.
    con = body.constraints.new("LIMIT_ROTATION")
    con.use_limit_x, con.max_x = True, 0.25
    world = np.array(body.matrix_world)
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"ERROR"} and "its constraints (Limit Rotation) act on its transform" in out, out
    body.constraints.remove(con)
    parent = bpy.data.objects.new("Stretch", None)
    scene.collection.objects.link(parent)
    parent.rotation_euler = (0.4, 0.0, 0.3)
    parent.scale = (1, 3, 0.5)
    bpy.context.view_layer.update()
    body.parent = parent  # no parent inverse: the parent's stretch acts on the body's rotated axes
    bpy.context.view_layer.update()
    world = np.array(body.matrix_world)
    result, out = operator_reports(bpy.ops.object.rotkit_align_principal)
    assert result == {"ERROR"} and "non-uniform scale would shear it" in out, out
    assert np.array_equal(np.array(body.matrix_world), world)


def test_diagnostics_summary_wording(scene):
    # One face flipped: no boundary edges, but misoriented (not "open (0 boundary edges)").
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.object
    cube.data.polygons[0].flip()
    cube.data.update()
    select_only(cube)
    assert _compute(mode="SHELL")[0] == {"FINISHED"}
    assert cube.rotkit.mass.summary.startswith("no boundary edges, 4 misoriented edges"), cube.rotkit.mass.summary
    # Vertices only (a convex hull of points): no faces.
    me = bpy.data.meshes.new("pts")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [], [])
    pts = bpy.data.objects.new("Pts", me)
    scene.collection.objects.link(pts)
    select_only(pts)
    assert _compute(mode="CONVEX")[0] == {"FINISHED"}
    assert pts.rotkit.mass.summary.startswith("no faces"), pts.rotkit.mass.summary
    assert abs(pts.rotkit.mass.volume - 1 / 6) < 1e-6


def test_an_unmet_limit_surface_tolerance_is_a_warning(scene):
    bpy.ops.mesh.primitive_cube_add()
    select_only(bpy.context.object)
    result, out = _compute(limit_surface=True, tolerance=1e-9)
    assert result == {"FINISHED"} and "Warning:" in out and "is above the tolerance 1e-09" in out, (result, out)


def test_export_file_name_follows_the_format():
    from types import SimpleNamespace

    op = addon_module("features.inertia.export").ROTKIT_OT_export_inertia
    for fmt, ext in (("URDF", ".urdf"), ("MJCF", ".xml"), ("JSON", ".json")):
        f = SimpleNamespace(filepath="/tmp/robot.json" if fmt != "JSON" else "/tmp/robot.urdf", format=fmt,
                            check_extension=True, filename_ext=op.filename_ext)
        op.check(f, None)
        assert f.filepath == "/tmp/robot" + ext, (fmt, f.filepath)


def test_oriented_box_on_bad_input_reports_once_without_a_traceback(scene):
    me = bpy.data.meshes.new("empty")
    ob = bpy.data.objects.new("Hollow", me)
    scene.collection.objects.link(ob)
    select_only(ob)
    n = len(bpy.data.objects)
    result, out = operator_reports(bpy.ops.object.rotkit_add_oriented_box)
    assert result == {"ERROR"} and "Hollow: the mesh has no vertices" in out, out
    assert "Traceback" not in out and "Python:" not in out, out
    assert len(bpy.data.objects) == n


def test_set_rigid_body_mass(scene):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0)
    assert not bpy.ops.object.rotkit_set_rigid_body_mass.poll()
    assert _compute(density=250.0)[0] == {"FINISHED"}
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass)
    assert result == {"FINISHED"} and "Cube: rigid body mass 2000" in out
    assert ob.rigid_body is not None and ob.rigid_body.mass == pytest.approx(2000.0)


def test_export_json_urdf_mjcf(scene, tmp_path):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0, location=(1, 2, 3), rotation=(0.3, 0.5, -0.2))
    ob.scale = (3.0, 2.0, 1.0)
    bpy.context.view_layer.update()
    assert _compute(density=1.0)[0] == {"FINISHED"}
    p = ob.rotkit.mass
    # Truth in the object's frame: a 3 x 2 x 1 box centered at the origin, axis-aligned.
    I_local = np.diag([(4 + 1) / 2, (9 + 1) / 2, (9 + 4) / 2])  # m = 6: m/12 (b^2 + c^2) ...
    for fmt, name in (("JSON", "i.json"), ("URDF", "i.urdf"), ("MJCF", "i.xml")):
        path = tmp_path / name
        result, out = operator_reports(bpy.ops.export_scene.rotkit_inertia, filepath=str(path), format=fmt)
        assert result == {"FINISHED"} and "Cube" in out
        if fmt == "JSON":
            data = json.loads(path.read_text())["Cube"]
            assert data["mass"] == pytest.approx(6.0, rel=1e-6)
            assert np.allclose(data["inertia"], _inertia(p))
            pos, q = data["object_frame"]["pos"], data["object_frame"]["quat_wxyz"]
            json_q = q
            moments = data["principal_moments"]
        elif fmt == "URDF":
            inertial = ET.parse(path).getroot().find("link/inertial")
            origin = inertial.find("origin")
            pos = [float(x) for x in origin.get("xyz").split()]
            rpy = [float(x) for x in origin.get("rpy").split()]
            q = list(Euler(rpy, "XYZ").to_quaternion())
            # URDF's rpy: R = Rz(y) Ry(p) Rx(r), i.e. extrinsic x-y-z (to mathutils' float32: this
            # frame is at gimbal lock, pitch -90 degrees, where float32 angles are off by ~1e-7) ...
            R_rpy = Rotation.from_euler("xyz", rpy).as_matrix()
            assert np.allclose(R_rpy, np.array(Quaternion(q).to_matrix()), atol=1e-6)
            # ... and in doubles the frame JSON gives, to the 10 digits written.
            assert np.allclose(R_rpy, Rotation.from_quat(json_q, scalar_first=True).as_matrix(), rtol=0, atol=1e-9)
            it = inertial.find("inertia")
            moments = [float(it.get(k)) for k in ("ixx", "iyy", "izz")]
            assert float(inertial.find("mass").get("value")) == pytest.approx(6.0, rel=1e-6)
        else:
            el = ET.parse(path).getroot().find("worldbody/body/inertial")
            pos = [float(x) for x in el.get("pos").split()]
            q = [float(x) for x in el.get("quat").split()]  # w first
            moments = [float(x) for x in el.get("diaginertia").split()]
        Rq = np.array(Quaternion(q).to_matrix())
        assert np.allclose(pos, 0.0, atol=1e-5), fmt
        assert np.allclose(Rq @ np.diag(moments) @ Rq.T, I_local, atol=1e-4), fmt
    bad = tmp_path / "missing" / "x.json"
    result, out = operator_reports(bpy.ops.export_scene.rotkit_inertia, filepath=str(bad), format="JSON")
    assert result == {"ERROR"} and "cannot write" in out


def test_unit_matrix_helpers_agree_with_mathutils():
    from importlib import import_module

    convert = import_module("bl_ext.user_default.rotation_toolkit.blender.transforms")
    m = Matrix.Rotation(0.3, 3, "X") @ Matrix.Rotation(0.7, 3, "Z")
    assert convert.array_to_matrix(convert.matrix_to_array(m)) == m


def test_the_exports_double_precision_decompose_is_blenders():
    """The exports take the object's frame apart in doubles: the location and rotation of
    mathutils' Matrix.decompose() (float32), to its precision, also for sheared and mirrored matrices."""
    io = addon_module("core.inertia")
    rng = np.random.default_rng(7)

    def unit_quat():
        return Quaternion(rng.normal(size=4)).normalized()

    matrices = [Matrix.Identity(4), Matrix.Diagonal((0.0, 0.0, 0.0, 1.0)), Matrix.Diagonal((-1.0, 1.0, 1.0, 1.0))]
    matrices += [Matrix.Rotation(math.pi, 4, axis) for axis in "XYZ"]
    for i in range(300):
        m = Matrix.LocRotScale(rng.normal(size=3) * 5, unit_quat(), rng.uniform(0.2, 3.0, 3) * rng.choice([-1, 1], 3))
        if i % 3 == 0:  # under a rotated, non-uniformly scaled parent: sheared
            m = Matrix.LocRotScale((0, 0, 0), unit_quat(), rng.uniform(0.2, 3.0, 3)) @ m
        matrices.append(m)
    for m in matrices:
        loc, rot, _ = m.decompose()
        our_loc, our_rot = io.loc_rot(m)
        assert np.array_equal(our_loc, np.array(loc)) and our_rot[0] >= 0.0
        assert min(np.linalg.norm(our_rot - rot), np.linalg.norm(our_rot + rot)) < 2e-6, (m, our_rot, rot)


class _Layout:
    """Records what a panel draws (headless Blender has no UI to draw into)."""

    def __init__(self, log):
        self.log = log

    def column(self, align=False):
        return self

    def operator(self, idname, **kwargs):
        self.log.append(("operator", idname))

    def label(self, text="", icon="NONE"):
        self.log.append(("label", text))

    def prop(self, data, name, **kwargs):
        getattr(data, name)  # the property must exist
        self.log.append(("prop", name))


def _draw_panel():
    log = []
    panel = type("P", (), {"layout": _Layout(log)})()
    bpy.types.ROTKIT_PT_inertia.draw(panel, bpy.context)
    return log


def test_panel_shows_tools_and_stored_results(scene):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0)
    log = _draw_panel()
    assert ("operator", "object.rotkit_mass_properties") in log and ("label", "Not computed yet") in log
    assert ("operator", "export_scene.rotkit_inertia") in log
    assert _compute(mode="SHELL")[0] == {"FINISHED"}
    log = _draw_panel()
    assert ("label", "Shell, world space") in log and ("label", "closed") in log
    assert {("prop", n) for n in ("mass", "center_of_mass", "principal_moments", "box_size")} <= set(log)
    assert ob.rotkit.mass.area == pytest.approx(24.0, rel=1e-6)


@pytest.mark.parametrize("primitive", ["cube", "torus", "monkey"])
def test_subdivision_matches_blenders_subsurf_modifier(scene, primitive):
    # The same cage, refined by rotkit (OpenSubdiv) inside the operator and by Blender's
    # Subdivision Surface modifier (not pushed to the limit surface) at the same level.
    op = getattr(bpy.ops.mesh, f"primitive_{primitive}_add")
    ours = _add(op)
    mode = "SHELL" if primitive == "monkey" else "EXACT"  # Suzanne is open
    assert _compute(mode=mode, subdivision_levels=2)[0] == {"FINISHED"}
    theirs = _add(op)
    mod = theirs.modifiers.new("sub", "SUBSURF")
    mod.levels = 2
    mod.use_limit_surface = False
    mod.boundary_smooth = "ALL"
    assert _compute(mode=mode)[0] == {"FINISHED"}
    a, b = ours.rotkit.mass, theirs.rotkit.mass
    assert a.mass == pytest.approx(b.mass, rel=1e-6)  # float32 positions in Blender
    assert a.area == pytest.approx(b.area, rel=1e-6)
    assert np.allclose(a.center_of_mass, b.center_of_mass, atol=1e-5)
    assert np.allclose(_inertia(a), _inertia(b), atol=1e-5 * np.abs(_inertia(b)).max())
    # And subdivision changes the result (the test can tell the two apart).
    subdivided_area = a.area
    select_only(ours)
    assert _compute(mode=mode)[0] == {"FINISHED"}
    assert ours.rotkit.mass.area != pytest.approx(subdivided_area, rel=1e-3)


def test_a_stored_result_that_no_longer_fits_is_not_used_silently(scene):
    """Scaling the object (or editing its mesh) after Compute Mass Properties: Set Rigid Body Mass
    refuses, naming the object; Add Inertia Box and Export warn; computing again clears it."""
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0)
    assert _compute(density=1000.0)[0] == {"FINISHED"}
    assert ob.rotkit.mass.mass == pytest.approx(1000.0, rel=1e-6)
    ob.scale = (2.0, 2.0, 2.0)
    bpy.context.view_layer.update()
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass, add_rigid_body=True)
    assert result == {"ERROR"} and "Cube: its mesh or transform changed since Compute Mass Properties" in out
    assert ob.rigid_body is None  # nothing changed
    result, out = operator_reports(bpy.ops.object.rotkit_add_inertia_box)
    assert result == {"FINISHED"} and "changed since Compute Mass Properties" in out
    assert _compute(density=1000.0)[0] == {"FINISHED"}
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass, add_rigid_body=True)
    assert result == {"FINISHED"}, out
    assert ob.rigid_body.mass == pytest.approx(8000.0, rel=1e-6)
    # A mesh edit is caught too, also for object-space results.
    assert _compute(density=1000.0, space="LOCAL")[0] == {"FINISHED"}
    ob.data.vertices[0].co.x += 0.25
    ob.data.update()
    bpy.context.view_layer.update()
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass)
    assert result == {"ERROR"} and "its mesh changed since" in out


@pytest.mark.parametrize("kind", ["blake2b", "crc_adler"])
def test_a_result_stored_by_an_earlier_version_is_still_recognised(scene, kind):
    """Files saved by earlier versions hold a BLAKE2b digest, or CRC-32 + Adler-32 (prefix "c2:"),
    of the evaluated positions (float32), the face and corner counts (int64) and in world space
    the transform (4 x 4 doubles, row-major): built here with hashlib and zlib, each still counts
    as fitting; an edit still makes it stale; computing again stores today's kind ("c3:")."""
    import hashlib
    import zlib

    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0)
    ob.location = (1.0, 2.0, 3.0)
    bpy.context.view_layer.update()
    assert _compute(density=1000.0)[0] == {"FINISHED"}
    assert ob.rotkit.mass.source.startswith("c3:") and len(ob.rotkit.mass.source) == 19
    me = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    pos = np.empty(len(me.vertices) * 3, np.float32)
    me.vertices.foreach_get("co", pos)
    data = b"".join([pos.tobytes(), np.array([len(me.polygons), len(me.loops)], np.int64).tobytes(),
                     np.array(ob.matrix_world, np.float64).tobytes()])
    if kind == "blake2b":
        ob.rotkit.mass.source = hashlib.blake2b(data, digest_size=16).hexdigest()
    else:
        ob.rotkit.mass.source = f"c2:{zlib.crc32(data):08x}{zlib.adler32(data):08x}"
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass, add_rigid_body=True)
    assert result == {"FINISHED"}, out
    ob.data.vertices[0].co.x += 0.25
    ob.data.update()
    bpy.context.view_layer.update()
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass)
    assert result == {"ERROR"} and "changed since Compute Mass Properties" in out, out
    assert _compute(density=1000.0)[0] == {"FINISHED"}
    assert ob.rotkit.mass.source.startswith("c3:")
    result, out = operator_reports(bpy.ops.object.rotkit_set_rigid_body_mass)
    assert result == {"FINISHED"}, out


def test_a_mirrored_object_is_not_reported_inverted(scene):
    """Negative scale turns the world-space mesh inside out; the diagnostics are of the mesh's own
    normals (here correct), and the mass is the mirrored solid's."""
    plain = _add(bpy.ops.mesh.primitive_cube_add, size=1.0, location=(0, 0, 0))
    plain.scale = (2.0, 1.0, 1.0)
    mirrored = _add(bpy.ops.mesh.primitive_cube_add, size=1.0, location=(4, 0, 0))
    mirrored.scale = (-2.0, 1.0, 1.0)
    flipped = _add(bpy.ops.mesh.primitive_cube_add, size=1.0, location=(8, 0, 0))
    flipped.scale = (-2.0, 1.0, 1.0)
    import bmesh

    bm = bmesh.new()
    bm.from_mesh(flipped.data)
    bmesh.ops.reverse_faces(bm, faces=bm.faces)
    bm.to_mesh(flipped.data)
    bm.free()
    bpy.context.view_layer.update()
    for ob in (plain, mirrored, flipped):
        select_only(ob)
        assert _compute(density=1.0)[0] == {"FINISHED"}
    assert not plain.rotkit.mass.inverted and not mirrored.rotkit.mass.inverted
    assert "inverted" not in mirrored.rotkit.mass.summary
    assert flipped.rotkit.mass.inverted  # its own normals point inward
    for ob in (mirrored, flipped):
        assert ob.rotkit.mass.volume == pytest.approx(2.0, rel=1e-6)
        assert np.allclose(ob.rotkit.mass.principal_moments, plain.rotkit.mass.principal_moments, rtol=1e-6)


def test_urdf_and_mjcf_escape_names_and_warn_about_unscaled_object_space_results(scene, tmp_path):
    import xml.etree.ElementTree as ET

    ob = _add(bpy.ops.mesh.primitive_cube_add, size=1.0)
    ob.name = 'A&B "q" <1>'
    assert _compute()[0] == {"FINISHED"}
    for fmt, ext, tag in (("URDF", ".urdf", "link"), ("MJCF", ".xml", "body")):
        path = tmp_path / f"out{ext}"
        result, out = operator_reports(bpy.ops.export_scene.rotkit_inertia, filepath=str(path), format=fmt)
        assert result == {"FINISHED"}, out
        names = [e.get("name") for e in ET.parse(path).getroot().iter(tag)]
        assert names == ['A&B "q" <1>']
        assert "object space" not in out
    ob.scale = (2.0, 1.0, 1.0)
    bpy.context.view_layer.update()
    assert _compute(space="LOCAL")[0] == {"FINISHED"}
    result, out = operator_reports(bpy.ops.export_scene.rotkit_inertia, filepath=str(tmp_path / "s.urdf"),
                                   format="URDF")
    assert result == {"FINISHED"} and "computed in object space, so the values are of the unscaled mesh" in out


CUBE_MASS = 1000.0 * 2.0**3  # Blender's primitive cube (size 2) at density 1000
CUBE_MOMENT = CUBE_MASS * (2.0**2 + 2.0**2) / 12  # m (a^2 + b^2) / 12 about every axis


def _exports(tmp_path, name="full"):
    """The Export operator's JSON, URDF and MJCF for the selected cube, parsed:
    {format: (mass, principal moments, text)} (JSON adds the record itself)."""
    got = {}
    for fmt, ext in (("JSON", ".json"), ("URDF", ".urdf"), ("MJCF", ".xml")):
        path = tmp_path / f"{name}{ext}"
        result, out = operator_reports(bpy.ops.export_scene.rotkit_inertia, filepath=str(path), format=fmt)
        assert result == {"FINISHED"}, out
        text = path.read_text()
        if fmt == "JSON":
            d = json.loads(text)["Cube"]
            got[fmt] = (d["mass"], d["principal_moments"], text, d)
        elif fmt == "URDF":
            inertial = ET.fromstring(text).find("link/inertial")
            it = inertial.find("inertia")
            got[fmt] = (float(inertial.find("mass").get("value")),
                        [float(it.get(k)) for k in ("ixx", "iyy", "izz")], text, inertial)
        else:
            el = ET.fromstring(text).find("worldbody/body/inertial")
            got[fmt] = (float(el.get("mass")), [float(x) for x in el.get("diaginertia").split()], text, el)
    return got


def _assert_full_precision(got):
    for fmt, (mass, moments, _text, _el) in got.items():
        assert mass == CUBE_MASS, fmt
        assert np.allclose(moments, CUBE_MOMENT, rtol=1e-9, atol=0), (fmt, moments)


def _assert_float32(got):
    """What the PropertyGroup holds: the moments to float32 rounding, not to 1e-9."""
    for fmt, (_mass, moments, _text, _el) in got.items():
        assert np.allclose(moments, CUBE_MOMENT, rtol=1e-7, atol=0), (fmt, moments)
        assert not np.allclose(moments, CUBE_MOMENT, rtol=1e-9, atol=0), (fmt, moments)


def _negative_zeros(value):
    if isinstance(value, dict):
        return sum(_negative_zeros(v) for v in value.values())
    if isinstance(value, list):
        return sum(_negative_zeros(v) for v in value)
    return int(isinstance(value, float) and value == 0.0 and math.copysign(1.0, value) < 0.0)


def test_exports_carry_the_full_precision_result_and_no_negative_zero(scene, tmp_path):
    """rotkit's doubles reach JSON, URDF and MJCF (the PropertyGroup holds float32: 5333.33349609375)."""
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0, location=(1, 2, 3))
    assert _compute(density=1000.0)[0] == {"FINISHED"}
    got = _exports(tmp_path)
    _assert_full_precision(got)
    d = got["JSON"][3]
    assert d["volume"] == 8.0 and d["area"] == 24.0 and d["density"] == 1000.0
    assert d["center_of_mass"] == [1.0, 2.0, 3.0]
    assert np.allclose(d["inertia"], np.eye(3) * CUBE_MOMENT, rtol=0, atol=1e-9 * CUBE_MOMENT)
    assert np.allclose(d["box_size"], 2.0, rtol=1e-12, atol=0)
    assert d["object_frame"] == {"pos": [0.0, 0.0, 0.0], "quat_wxyz": [1.0, 0.0, 0.0, 0.0],
                                 "frame": "object 'Cube' (its origin and axes, without scale)"}
    # Zero is written 0, never -0 (URDF's rpy came out "0 -0 0").
    assert _negative_zeros(json.loads(got["JSON"][2])) == 0
    origin = got["URDF"][3].find("origin")
    assert origin.get("xyz") == "0 0 0" and origin.get("rpy") == "0 0 0"
    assert got["MJCF"][3].get("pos") == "0 0 0" and got["MJCF"][3].get("quat") == "1 0 0 0"
    # The copy is an ID property of doubles, hidden from the Custom Properties panel (leading '_').
    assert ob["_rotkit_mass"]["principal_moments"].typecode == "d"
    # (before 5.0 the add-on's registered group shows up among them as "rotkit"; from 5.0 it does not)
    assert set(ob.keys()) - {"rotkit"} == {"_rotkit_mass"}


def test_full_precision_survives_save_and_reload_and_a_stale_copy_is_not_used(scene, tmp_path):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0, location=(1, 2, 3))
    assert _compute(density=1000.0)[0] == {"FINISHED"}
    path = tmp_path / "cube.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(path))
    ob = bpy.data.objects["Cube"]
    select_only(ob)
    _assert_full_precision(_exports(tmp_path, "reloaded"))

    # A copy whose stamp is not the stored result's: the PropertyGroup's values are exported.
    ob["_rotkit_mass"]["source"] = "0" * 32
    _assert_float32(_exports(tmp_path, "stale"))
    assert _compute(density=1000.0)[0] == {"FINISHED"}  # computing again writes a fresh copy
    _assert_full_precision(_exports(tmp_path, "again"))

    # A value edited in the copy, even within float32 rounding of the stored one: not used.
    ob["_rotkit_mass"]["principal_moments"] = [CUBE_MOMENT * (1 + 1e-9)] * 3
    _assert_float32(_exports(tmp_path, "edited_copy"))
    assert _compute(density=1000.0)[0] == {"FINISHED"}

    # A value edited in the panel (the PropertyGroup): the export follows it, not the copy.
    ob.rotkit.mass.mass = 9000.0
    for fmt, (mass, _moments, _text, _el) in _exports(tmp_path, "edited_panel").items():
        assert mass == 9000.0, fmt
    assert _compute(density=1000.0)[0] == {"FINISHED"}

    # Computing in another mode (the same mesh, the same fingerprint) replaces the copy too.
    assert _compute(mode="SHELL", density=1.0)[0] == {"FINISHED"}
    for fmt, (mass, moments, _text, _el) in _exports(tmp_path, "shell").items():
        assert mass == 24.0, fmt  # area 24 at 1 per unit area
        # A shell cube of side a and mass m: I = 5 m a^2 / 18 about every axis.
        assert np.allclose(moments, 5 * 24.0 * 4.0 / 18, rtol=1e-9, atol=0), (fmt, moments)


def test_total_mass_exports_exactly_that_mass(scene, tmp_path):
    ob = _add(bpy.ops.mesh.primitive_cube_add, size=2.0)
    ob.scale = (1.5, 1.0, 0.5)  # 3 x 2 x 1
    bpy.context.view_layer.update()
    assert _compute(use_total_mass=True, total_mass=7.0)[0] == {"FINISHED"}
    path = tmp_path / "m.json"
    result, out = operator_reports(bpy.ops.export_scene.rotkit_inertia, filepath=str(path), format="JSON")
    assert result == {"FINISHED"}, out
    d = json.loads(path.read_text())["Cube"]
    assert d["mass"] == 7.0 and d["density"] == pytest.approx(7.0 / 6.0, rel=1e-12)
    want = [7.0 / 12 * s for s in (3**2 + 2**2, 3**2 + 1**2, 2**2 + 1**2)]  # m (b^2 + c^2) / 12, descending
    assert np.allclose(d["principal_moments"], want, rtol=1e-9, atol=0)


def _points_mesh(name, points, location=(0.0, 0.0, 0.0)):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(p) for p in points], [], [])
    ob = bpy.data.objects.new(name, mesh)
    ob.location = location
    bpy.context.scene.collection.objects.link(ob)
    return ob


def test_principal_axes_say_which_axes_are_undefined(scene):
    """Issue 19: degenerate vertex sets give a warning naming the object and the undefined axes,
    and the stored result says so (no silent zeros). The oracle: numpy's covariance of Blender's
    own world-space vertices (an axis is undefined where turning the frame about another axis keeps
    it diagonal)."""
    edge = _points_mesh("Edge", [(0, 0, 0), (1, 2, 3)], (1, 0, 0))
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(4, 0, 0), rotation=(0.3, 0.2, 0.1))
    square = bpy.context.active_object
    square.name = "Square"
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(-4, 0, 0), rotation=(0.5, -0.4, 0.9))
    cube = bpy.context.active_object
    cube.name = "Cube"
    plank = _points_mesh("Plank", [(x, y, z) for x in (-2, 2) for y in (-0.5, 0.5) for z in (-0.25, 0.25)])
    for ob in bpy.context.scene.objects:
        ob.select_set(ob in (edge, square, cube, plank))
    bpy.context.view_layer.objects.active = plank
    bpy.context.view_layer.update()
    result, out = operator_reports(bpy.ops.object.rotkit_principal_axes, add_empty=True)
    assert result == {"FINISHED"}, out
    want = {"Edge": ((True, False, False), 1), "Square": ((False, False, True), 2),
            "Cube": ((False, False, False), 3), "Plank": ((True, True, True), 3)}
    for ob in (edge, square, cube, plank):
        V = np.array([tuple(ob.matrix_world @ v.co) for v in ob.data.vertices])
        C = np.cov(V.T, bias=True)
        p = ob.rotkit.principal
        R = np.array(Quaternion(p.orientation).to_matrix())
        free = []
        for a in range(3):
            turn = Rotation.from_rotvec(0.7 * np.eye(3)[a]).as_matrix()
            D = (R @ turn).T @ C @ (R @ turn)
            free.append(np.abs(D - np.diag(np.diag(D))).max() <= 1e-5 * np.abs(C).max())  # float32 vertices
        numpy_defined = tuple(not any(free[b] for b in range(3) if b != a) for a in range(3))
        assert tuple(p.defined) == numpy_defined == want[ob.name][0], (ob.name, tuple(p.defined), free)
        assert p.dimension == want[ob.name][1], ob.name
        assert np.allclose(p.variances, np.linalg.eigvalsh(C)[::-1], rtol=1e-5, atol=1e-6), ob.name
    lines = {ob.name: [line for line in out.splitlines() if f"{ob.name}:" in line]
             for ob in (edge, square, cube, plank)}
    assert any("Warning" in ln and "lie on a line: only the long axis is defined; the medium and short axes are "
               "arbitrary" in ln for ln in lines["Edge"]), out
    assert any("lie in a plane: only the short axis is defined; the long and medium axes are arbitrary" in ln
               for ln in lines["Square"]), out
    assert any("no axis is defined (all three variances are equal" in ln for ln in lines["Cube"]), out
    assert any("long axis (" in ln for ln in lines["Plank"]) and "arbitrary" not in "".join(lines["Plank"]), out
    assert bpy.data.objects.get("Edge_principal_axes") is not None  # the box still comes (a flat one)


def test_principal_axes_of_one_point_or_coincident_points_are_refused_by_name(scene):
    dot = _points_mesh("Dot", [(1, 2, 3)])
    same = _points_mesh("Same", [(1, 2, 3)] * 3)
    for ob in bpy.context.scene.objects:
        ob.select_set(ob in (dot, same))
    bpy.context.view_layer.objects.active = dot
    n = len(bpy.data.objects)
    result, out = operator_reports(bpy.ops.object.rotkit_principal_axes, add_empty=True)
    assert result == {"ERROR"}, out
    assert "Dot: the mesh has a single vertex: no axis is defined" in out, out
    assert "Same: all 3 vertices are at the same position: no axis is defined" in out, out
    assert "Traceback" not in out
    assert len(bpy.data.objects) == n and not dot.rotkit.principal.valid and not same.rotkit.principal.valid


def test_world_space_of_an_all_triangle_evaluated_mesh_matches_trimesh_on_mathutils_points(scene):
    # The fast read: an evaluated mesh of triangles only (Triangulate modifier) is read without its
    # face offsets, its float32 positions widened and moved to world space inside rotkit. The
    # oracle: to_mesh() of the evaluated object, each vertex moved by mathutils, Blender's loop
    # triangles, trimesh.
    ob = _add(bpy.ops.mesh.primitive_uv_sphere_add, segments=24, ring_count=12, radius=1.2)
    ob.modifiers.new("tri", "TRIANGULATE")
    ob.modifiers.new("arr", "ARRAY").count = 2
    ob.modifiers["arr"].relative_offset_displace = (1.5, 0.0, 0.0)  # two disjoint closed spheres
    ob.rotation_euler = Euler((0.3, -0.7, 1.1))
    ob.scale = (1.5, 0.6, 2.0)
    ob.location = (3.0, -2.0, 0.5)
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = ob.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        assert len(mesh.loops) == 3 * len(mesh.polygons)
        mesh.calc_loop_triangles()
        V = np.array([tuple(ob.matrix_world @ v.co) for v in mesh.vertices])
        F = np.array([tuple(t.vertices) for t in mesh.loop_triangles])
    finally:
        evaluated.to_mesh_clear()
    truth = trimesh.triangles.mass_properties(V[F], density=2.0)
    result, out = _compute(density=2.0, space="WORLD")
    assert result == {"FINISHED"}, out
    p = ob.rotkit.mass
    assert p.volume == pytest.approx(truth.volume, rel=1e-5)
    assert np.allclose(p.center_of_mass, truth.center_mass, atol=1e-5)
    assert np.allclose(_inertia(p), truth.inertia, atol=1e-5 * np.abs(truth.inertia).max())
    # The arrays read the fast way are Blender's own (the evaluated object's data, no copy).
    meshes = addon_module("blender.meshes")
    with meshes.evaluated_mesh(ob, depsgraph) as fast:
        assert np.array_equal(meshes.mesh_triangles(fast), F)
        co = np.array([tuple(v.co) for v in fast.vertices], dtype=np.float32)
        assert np.array_equal(meshes.mesh_positions(fast), co)


def _loop_triangles(mesh):
    mesh.calc_loop_triangles()
    return np.array([tuple(t.vertices) for t in mesh.loop_triangles], dtype=np.int32).reshape(-1, 3)


def test_quads_read_without_face_offsets_are_blenders_own_triangles(scene):
    # 4 corners a face, all quads (non-planar, so the split matters): read without the face
    # offsets, split as Blender's tessellation does. The oracle: Blender's loop triangles.
    meshes = addon_module("blender.meshes")
    rng = np.random.default_rng(4)
    n = 12
    xs, ys = np.meshgrid(np.arange(n + 1.0), np.arange(n + 1.0), indexing="ij")
    verts = np.stack([xs, ys, rng.uniform(-0.8, 0.8, xs.shape)], -1).reshape(-1, 3)
    quads = [(i * (n + 1) + j, (i + 1) * (n + 1) + j, (i + 1) * (n + 1) + j + 1, i * (n + 1) + j + 1)
             for i in range(n) for j in range(n)]
    quads = [q[k:] + q[:k] for q, k in zip(quads, rng.integers(0, 4, len(quads)), strict=True)]  # any first corner
    mesh = bpy.data.meshes.new("bumpy")
    mesh.from_pydata(verts.tolist(), [], quads)
    mesh.update()
    assert meshes._only_quads(mesh, meshes.mesh_corner_verts(mesh))
    assert np.array_equal(meshes.mesh_triangles(mesh), _loop_triangles(mesh))
    # 4 corners a face on average, but not quads: a triangle and a pentagon, in both orders, and a
    # triangle followed by a face that starts at the triangle's first vertex (a fan).
    cases = {
        "tri+pentagon": ([(0, 0, 0), (1, 0, 0), (1, 1, 0.3), (0, 1, 0), (-1, 0.5, 0.2), (0.5, -1, 0.1)],
                         [(0, 1, 2), (0, 2, 3, 4, 5)]),
        "pentagon+tri": ([(0, 0, 0), (1, 0, 0), (1, 1, 0.3), (0, 1, 0), (-1, 0.5, 0.2), (0.5, -1, 0.1)],
                         [(0, 2, 3, 4, 5), (0, 1, 2)]),
        "fan": ([(0, 0, 0), (1, 0, 0), (1, 1, 0.3), (0, 1, 0), (-1, 1, 0.2), (-1, 0, 0.1), (-1, -1, 0.4)],
                [(0, 1, 2), (0, 2, 3, 4, 5), (0, 5, 6, 1)]),
    }
    for name, (v, f) in cases.items():
        m = bpy.data.meshes.new(name)
        m.from_pydata(v, [], f)
        m.update()
        assert len(m.loops) == 4 * len(m.polygons), name
        assert not meshes._only_quads(m, meshes.mesh_corner_verts(m)), name
        assert np.array_equal(meshes.mesh_triangles(m), _loop_triangles(m)), name


def test_face_sizes_from_the_corners_edges_are_blenders(scene):
    """mesh_face_sizes (rotkit.face_sizes on '.corner_vert', '.corner_edge', '.edge_verts') against
    Blender's own polygon sizes (polygon.loop_total, per face) on mixed meshes: triangles, quads and
    n-gons, faces that start at the previous face's first vertex, a subdivided cube, a mesh after
    edits (dissolve, triangulate parts), pybullet_data's OBJ meshes; and mesh_triangles of the mixed
    ones against Blender's loop triangles."""
    import bmesh
    from conftest import realdata

    import rotkit

    meshes = addon_module("blender.meshes")

    def check(mesh, name):
        want = np.array([p.loop_total for p in mesh.polygons], dtype=np.int32)
        got = meshes.mesh_face_sizes(mesh)
        assert got.dtype == np.int32 and np.array_equal(got, want), name
        # from the corner arrays, not the item-by-item fallback
        cv = np.array([lp.vertex_index for lp in mesh.loops], np.int32)
        ce = np.array([lp.edge_index for lp in mesh.loops], np.int32)
        ev = np.array([tuple(e.vertices) for e in mesh.edges], np.int32)
        assert np.array_equal(rotkit.face_sizes(cv, ce, ev), want), name
        if want.max(initial=0) <= 4:
            assert np.array_equal(meshes.mesh_triangles(mesh), _loop_triangles(mesh)), name

    fan = bpy.data.meshes.new("fan")
    fan.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0.3), (0, 1, 0), (-1, 1, 0.2), (-1, 0, 0.1), (-1, -1, 0.4)], [],
                    [(0, 1, 2), (0, 2, 3, 4, 5), (0, 5, 6, 1), (0, 2, 3)])
    fan.validate()
    check(fan, "fan")
    mixed = bpy.data.meshes.new("mixed")
    bm = bmesh.new()
    bmesh.ops.create_cube(bm, size=1.0)
    bmesh.ops.subdivide_edges(bm, edges=bm.edges[:], cuts=2, use_grid_fill=True)
    bmesh.ops.triangulate(bm, faces=list(bm.faces)[::3])
    bmesh.ops.dissolve_edges(bm, edges=[e for e in bm.edges if e.is_manifold][::7])
    circle = bmesh.ops.create_circle(bm, cap_ends=True, segments=9, radius=0.3)
    bmesh.ops.translate(bm, verts=circle["verts"], vec=(3, 0, 0))
    bm.to_mesh(mixed)
    bm.free()
    sizes = [p.loop_total for p in mixed.polygons]
    assert min(sizes) == 3 and max(sizes) > 4 and 4 in sizes
    check(mixed, "mixed")
    tris_quads = bpy.data.meshes.new("tris_quads")
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=16, v_segments=8, radius=1.0)  # quads, triangle fans at the poles
    bm.to_mesh(tris_quads)
    bm.free()
    check(tris_quads, "uv sphere")
    for name in ("duck", "teddy2_VHACD_CHs", "torus_textured"):
        bpy.ops.wm.obj_import(filepath=str(realdata("meshes", f"{name}.obj")))
        check(bpy.context.selected_objects[0].data, name)
