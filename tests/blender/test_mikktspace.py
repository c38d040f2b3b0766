"""rotkit.mikktspace_tangents against Blender's own Mesh.calc_tangents (the independent oracle: its
MikkTSpace, per loop), on primitives, edited meshes (mirrored UVs, quads + triangles, flat and smooth
shading, custom normals, faces without UV area, degenerate triangles) and pybullet_data's OBJ meshes.
The inputs are read here with the plain API (not the add-on's readers); every sign must equal
Blender's and every tangent lie within BOUND of Blender's."""

import bmesh
import bpy
import numpy as np
import pytest
from conftest import realdata

import rotkit

# Worst angle (rad) between our tangent and Blender's: both are float32 MikkTSpace with the same
# weights, so they agree to float rounding (about 1.2e-7 rad seen on 4.2, 4.5 and 5.2).
BOUND = 1e-6


def inputs(mesh):
    nv, nl = len(mesh.vertices), len(mesh.loops)
    pos = np.empty(nv * 3, np.float32)
    mesh.vertices.foreach_get("co", pos)
    corner = np.empty(nl, np.int32)
    mesh.loops.foreach_get("vertex_index", corner)
    sizes = np.empty(len(mesh.polygons), np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    normals = np.empty(nl * 3, np.float32)
    mesh.corner_normals.foreach_get("vector", normals)
    uvs = np.empty(nl * 2, np.float32)
    mesh.uv_layers.active.uv.foreach_get("vector", uvs)
    return pos.reshape(-1, 3), corner, sizes, normals.reshape(-1, 3), uvs.reshape(-1, 2)


def blender_tangents(mesh):
    mesh.calc_tangents(uvmap=mesh.uv_layers.active.name)
    nl = len(mesh.loops)
    t = np.empty(nl * 3, np.float32)
    mesh.loops.foreach_get("tangent", t)
    s = np.empty(nl, np.float32)
    mesh.loops.foreach_get("bitangent_sign", s)
    mesh.free_tangents()
    return t.reshape(-1, 3), s


def check(name, ob):
    """Our tangents and signs against Blender's on ob's mesh; returns the worst angle."""
    mesh = ob.data
    t, s = rotkit.mikktspace_tangents(*inputs(mesh))
    bt, bs = blender_tangents(mesh)
    assert t.dtype == np.float32 and t.shape == (len(mesh.loops), 3) and s.shape == (len(mesh.loops),)
    a, b = t.astype(np.float64), bt.astype(np.float64)
    ang = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
    worst = float(ang.max())
    print(f"mikktspace {bpy.app.version_string} {name}: {len(s)} corners, worst {worst:.2e} rad")
    assert np.array_equal(s, bs), f"{name}: {int(np.sum(s != bs))} signs differ"
    assert worst <= BOUND, f"{name}: worst angle {worst:.3e} rad at corner {int(ang.argmax())}"
    return worst


def active():
    return bpy.context.active_object


def test_uv_sphere_flat_and_smooth(scene):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12)
    check("uv sphere flat", active())
    bpy.ops.object.shade_smooth()
    check("uv sphere smooth", active())


def test_suzanne_default_and_smart_uvs(scene):
    bpy.ops.mesh.primitive_monkey_add()
    ob = active()
    check("suzanne", ob)
    bpy.ops.object.shade_smooth()
    check("suzanne smooth", ob)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project()
    bpy.ops.object.mode_set(mode="OBJECT")
    check("suzanne smart uv", ob)


def test_cube_with_seams(scene):
    bpy.ops.mesh.primitive_cube_add()
    check("cube", active())


def test_grid_with_mirrored_uvs_has_negative_signs(scene):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=20, y_subdivisions=20)
    ob = active()
    mesh = ob.data
    co = np.empty(len(mesh.vertices) * 3, np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    corner = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", corner)
    uv = np.stack([np.abs(co[corner, 0]), co[corner, 1]], axis=1).astype(np.float32)  # u = |x|
    mesh.uv_layers.active.uv.foreach_set("vector", uv.ravel())
    check("grid mirrored", ob)
    _, s = rotkit.mikktspace_tangents(*inputs(mesh))
    assert np.any(s < 0) and np.any(s > 0)


def test_quads_and_triangles_smooth_and_custom_normals(scene):
    bpy.ops.mesh.primitive_torus_add()
    ob = active()
    bm = bmesh.new()
    bm.from_mesh(ob.data)
    bmesh.ops.triangulate(bm, faces=list(bm.faces)[::3])
    bm.to_mesh(ob.data)
    bm.free()
    sizes = np.empty(len(ob.data.polygons), np.int32)
    ob.data.polygons.foreach_get("loop_total", sizes)
    assert set(sizes.tolist()) == {3, 4}
    check("torus quads+tris flat", ob)
    bpy.ops.object.shade_smooth()
    check("torus quads+tris smooth", ob)
    rng = np.random.default_rng(1)
    n = rng.normal(size=(len(ob.data.loops), 3)) * 0.3 + np.array([0.0, 0.0, 1.0])
    ob.data.normals_split_custom_set((n / np.linalg.norm(n, axis=1, keepdims=True)).tolist())
    check("torus custom normals", ob)


def test_faces_without_uv_area_and_degenerate_triangles(scene):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=8, y_subdivisions=8)
    ob = active()
    uv = ob.data.uv_layers.active.data
    for p in ob.data.polygons:
        if p.index % 5 == 0:  # all UVs at one point: no UV direction at all
            for li in p.loop_indices:
                uv[li].uv = (0.3, 0.3)
        elif p.index % 7 == 0:  # one UV edge collapsed: one triangle without UV area
            li = list(p.loop_indices)
            uv[li[1]].uv = uv[li[0]].uv
    check("grid zero-UV faces", ob)
    bpy.ops.mesh.primitive_uv_sphere_add(location=(4, 0, 0))
    ob = active()
    mesh = ob.data
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bmesh.ops.triangulate(bm, faces=list(bm.faces)[::2])
    bm.to_mesh(mesh)
    bm.free()
    for v in list(mesh.vertices)[::17]:  # onto a neighbour, not merged: degenerate triangles
        v.co = mesh.vertices[min(v.index + 1, len(mesh.vertices) - 1)].co
    mesh.update()
    bpy.ops.object.shade_smooth()
    check("sphere with degenerate triangles", ob)


@pytest.mark.parametrize("name", ["duck", "torus_textured", "soccerball", "sphere_smooth", "cube"])
def test_pybullet_meshes(scene, name):
    bpy.ops.wm.obj_import(filepath=str(realdata("meshes", f"{name}.obj")))
    ob = bpy.context.selected_objects[0]
    assert len(ob.data.uv_layers) > 0
    check(name, ob)


def test_ngons_are_refused_like_blender(scene):
    bpy.ops.mesh.primitive_cylinder_add(vertices=8)  # two octagon caps
    pos, corner, sizes, normals, uvs = inputs(active().data)
    assert sizes.max() == 8
    with pytest.raises(ValueError, match="has 8 corners"):
        rotkit.mikktspace_tangents(pos, corner, sizes, normals, uvs)
    with pytest.raises(ValueError, match="corner_uvs"):
        rotkit.mikktspace_tangents(pos, corner, sizes, normals, uvs[:-1])
