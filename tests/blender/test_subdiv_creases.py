"""Subdivision with creases and limit placement vs Blender's own Subdivision Surface modifier,
and mass properties of the limit surface to a stated accuracy."""

import bpy
import numpy as np
import pytest
import trimesh
from conftest import operator_reports
from scipy.spatial import cKDTree

import rotkit


def creased_cube(scene, creases=(1.0, 0.7, 0.35)):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    ob = bpy.context.active_object
    mesh = ob.data
    attr = mesh.attributes.new("crease_edge", "FLOAT", "EDGE")
    values = np.zeros(len(mesh.edges), dtype=np.float32)
    values[[0, 3, 5]] = creases
    attr.data.foreach_set("value", values)
    mesh.update()
    return ob


def cage(mesh):
    v = np.array([vert.co for vert in mesh.vertices], dtype=np.float64)
    sizes = np.array([p.loop_total for p in mesh.polygons])
    idx = np.array([mesh.loops[i].vertex_index for p in mesh.polygons for i in p.loop_indices])
    crease = np.array([e.vertices[:] for e in mesh.edges])
    w = np.zeros(len(mesh.edges))
    mesh.attributes["crease_edge"].data.foreach_get("value", w)
    keep = w > 0
    if not keep.any():
        return v, sizes, idx, None, None
    return v, sizes, idx, crease[keep], w[keep]


def modifier_vertices(ob, level, limit):
    mod = ob.modifiers.new("Subdiv", "SUBSURF")
    mod.levels = level
    mod.use_limit_surface = limit
    mod.quality = 6
    dg = bpy.context.evaluated_depsgraph_get()
    ev = ob.evaluated_get(dg)
    m = ev.to_mesh()
    out = np.array([v.co for v in m.vertices], dtype=np.float64)
    ev.to_mesh_clear()
    ob.modifiers.remove(mod)
    return out


@pytest.mark.parametrize(
    "limit, level, creases",
    [
        (False, 3, (1.0, 0.7, 0.35)),
        (True, 3, (0.0, 0.0, 0.0)),
        # Limit points next to semi-sharp creases (sharpness 10 c^2 = 4.9 for c = 0.7) match also at
        # levels below the sharpness (before the fix they were up to 1.6e-2 off at level 3).
        (True, 1, (1.0, 0.7, 0.35)),
        (True, 3, (1.0, 0.7, 0.35)),
        (True, 6, (1.0, 0.7, 0.35)),
    ],
)
def test_creases_and_limit_match_blenders_modifier(scene, limit, level, creases):
    ob = creased_cube(scene, creases)
    v, sizes, idx, ce, cw = cage(ob.data)
    ours, quads = rotkit.subdivide(v, sizes, idx, level, crease_edges=ce, creases=cw, limit=limit)
    theirs = modifier_vertices(ob, level, limit)
    assert len(ours) == len(theirs)
    dist, _ = cKDTree(theirs).query(ours)
    assert dist.max() < 1e-5, dist.max()  # Blender's positions are float32
    if ce is not None:  # the creases matter: without them the surface is clearly elsewhere
        smooth, _ = rotkit.subdivide(v, sizes, idx, level, limit=limit)
        assert cKDTree(theirs).query(smooth)[0].max() > 1e-2


def test_limit_surface_mass_to_a_stated_accuracy(scene):
    ob = creased_cube(scene)
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob
    result, out = operator_reports(bpy.ops.object.rotkit_mass_properties, limit_surface=True, tolerance=1e-4,
                                   density=1.0)
    assert result == {"FINISHED"}, out
    assert "limit surface at level" in ob.rotkit.mass.summary
    # Independent: trimesh on Blender's own modifier output at level 6 on the limit surface.
    mod = ob.modifiers.new("Subdiv", "SUBSURF")
    mod.levels, mod.use_limit_surface, mod.quality = 6, True, 6
    ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get())
    m = ev.to_mesh()
    m.calc_loop_triangles()
    verts = np.array([x.co for x in m.vertices])
    tris = np.array([t.vertices[:] for t in m.loop_triangles])
    ev.to_mesh_clear()
    ob.modifiers.remove(mod)
    ref = trimesh.Trimesh(verts, tris, process=False)
    assert abs(ob.rotkit.mass.mass - ref.volume) / ref.volume < 3e-4  # stated 1e-4, level 6 itself is ~1e-4 off
    assert 0.0 < ob.rotkit.mass.mass < 8.0  # inside the 2x2x2 cage


def test_bad_creases_are_named():
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    with pytest.raises(ValueError, match="crease edge 0 names vertex 9"):
        rotkit.subdivide(v, [4], [0, 1, 2, 3], 1, crease_edges=[[0, 9]], creases=[1.0])
    with pytest.raises(ValueError, match="give both"):
        rotkit.subdivide(v, [4], [0, 1, 2, 3], 1, crease_edges=[[0, 1]])
