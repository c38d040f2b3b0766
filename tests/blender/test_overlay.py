"""The viewport overlay in headless Blender: settings, cache, handlers, layers.

No GPU here: the draw callback is never run; what it would draw (the cache's
line arrays) is checked against mathutils and Blender's own data.
"""

import math
import sys

import addon_utils
import blender_session
import bmesh
import bpy
import numpy as np
import pytest
from conftest import MODULE, Installed, handler_snapshot
from mathutils import Matrix, Quaternion, Vector
from scipy.spatial import cKDTree


def cache_module():
    return sys.modules[f"{MODULE}.features.overlay.cache"]


def entries(layer):
    return {uid: e for (uid, lay), e in cache_module().CACHE.entries.items() if lay == layer}


def entry(ob, layer):
    return cache_module().CACHE.entries.get((ob.session_uid, layer))


def segments(e):
    """(frames, 3 axes, 2 ends, 3) positions and (frames, 3, 4) colors of a 6-vertex-per-frame entry."""
    return e.positions.reshape(-1, 3, 2, 3).astype(np.float64), e.colors.reshape(-1, 3, 2, 4)[:, :, 0]


@pytest.fixture(autouse=True)
def no_tracebacks(capfd):
    """Blender prints exceptions raised in handlers instead of propagating them: fail on any."""
    yield
    out, err = capfd.readouterr()
    assert "Traceback" not in err + out, err + out


@pytest.fixture
def overlay(scene):
    s = scene.rotkit_overlay
    s.enabled = True
    for layer in ("object_triads", "bone_triads", "tangent_frames", "limit_frames", "principal_boxes"):
        setattr(s, layer, False)
    yield s


def add_mesh_object(scene, name, bm_fn, location=(0, 0, 0)):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bm_fn(bm)
    bm.to_mesh(mesh)
    bm.free()
    ob = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(ob)
    ob.location = location
    return ob


def cube(bm):
    bm.loops.layers.uv.new("UVMap")
    bmesh.ops.create_cube(bm, size=2.0, calc_uvs=True)


def test_registered_with_handlers_and_draw_handler():
    assert hasattr(bpy.types.Scene, "rotkit_overlay")
    assert hasattr(bpy.types, "ROTKIT_PT_overlay")
    assert bpy.types.ROTKIT_PT_overlay.bl_category == "Rotation"
    mod = cache_module()
    assert mod.on_depsgraph_update in bpy.app.handlers.depsgraph_update_post
    assert mod.on_frame_change in bpy.app.handlers.frame_change_post
    assert mod.on_load in bpy.app.handlers.load_post
    assert sys.modules[f"{MODULE}.features.overlay.draw"]._handle is not None


def _popover_draw_funcs():
    return [getattr(f, "__module__", "") for f in bpy.types.VIEW3D_PT_overlay._dyn_ui_initialize()]


def test_disable_removes_overlay_handlers_and_settings():
    assert f"{MODULE}.features.overlay.panel" in _popover_draw_funcs()
    try:
        addon_utils.disable(MODULE, default_set=True)
        assert not any(m.startswith(MODULE) for m in _popover_draw_funcs())
        assert not hasattr(bpy.types.Scene, "rotkit_overlay")
        assert not hasattr(bpy.types, "ROTKIT_PT_overlay")
        assert not hasattr(bpy.types, "ROTKIT_PG_overlay")
        assert sys.modules[f"{MODULE}.features.overlay.draw"]._handle is None
        assert handler_snapshot() == Installed.handlers_before
    finally:
        addon_utils.enable(MODULE, default_set=True)
    assert hasattr(bpy.types.Scene, "rotkit_overlay")
    assert sys.modules[f"{MODULE}.features.overlay.draw"]._handle is not None


def test_object_triads_follow_transforms(scene, overlay):
    a = bpy.data.objects.new("A", None)
    b = bpy.data.objects.new("B", None)
    for ob in (a, b):
        scene.collection.objects.link(ob)
    a.location, a.rotation_euler, a.scale = (1, 2, 3), (0.3, -0.2, 1.1), (2, 1, 0.5)
    b.location = (-4, 0, 1)
    overlay.size = 0.5
    overlay.object_triads = True
    bpy.context.view_layer.update()
    assert set(entries("object_triads")) == {a.session_uid, b.session_uid}

    def expect(ob):
        seg, col = segments(entry(ob, "object_triads"))
        mw = ob.matrix_world
        for axis in range(3):
            tip = mw.translation + 0.5 * mw.to_3x3().col[axis].normalized()  # world units: unit axes
            assert np.allclose(seg[0, axis, 0], mw.translation, atol=1e-5)
            assert np.allclose(seg[0, axis, 1], tip, atol=1e-5)
            assert np.allclose(col[0, axis], [1.0 * (axis == 0), 1.0 * (axis == 1), 1.0 * (axis == 2), 1])

    expect(a)
    expect(b)
    rebuilds = cache_module().CACHE.rebuilds
    a.location.x += 5
    bpy.context.view_layer.update()
    expect(a)
    assert cache_module().CACHE.rebuilds == rebuilds + 1  # only the moved object was rebuilt

    overlay.size_mode = "RELATIVE"
    seg, _ = segments(entry(a, "object_triads"))
    assert np.allclose(seg[0, 2, 1] - seg[0, 2, 0], 0.5 * a.matrix_world.to_3x3().col[2], atol=1e-5)

    overlay.selected_only = True
    b.select_set(True)
    bpy.context.view_layer.update()
    assert set(entries("object_triads")) == {b.session_uid}


def _armature(scene, n_bones):
    ob = blender_session.add_armature(
        scene, "Rig", [(f"B{i}", (0, 0, i), (0.3 * math.sin(i), 0.2, i + 1)) for i in range(n_bones)], chain=True)
    ob.location, ob.rotation_euler = (2, -1, 0.5), (0.2, 0.1, -0.4)
    for i, pb in enumerate(ob.pose.bones):
        pb.rotation_mode = "XYZ"
        pb.rotation_euler = (0.1 * i, -0.05 * i, 0.2)
    return ob


def test_bone_triads_match_pose_matrices(scene, overlay):
    ob = _armature(scene, 6)
    overlay.bone_triads = True
    overlay.size = 0.25
    bpy.context.view_layer.update()
    seg, col = segments(entry(ob, "bone_triads"))
    assert seg.shape[0] == 6
    for i, pb in enumerate(ob.pose.bones):
        m = ob.matrix_world @ pb.matrix  # mathutils, independent of the foreach_get path
        assert np.allclose(seg[i, :, 0], [m.translation] * 3, atol=1e-4)
        for axis in range(3):
            assert np.allclose(
                seg[i, axis, 1], m.translation + 0.25 * m.to_3x3().col[axis].normalized(), atol=1e-4
            )
    # Y is along the bone (Blender's convention), drawn green.
    y_dir = seg[:, 1, 1] - seg[:, 1, 0]
    bone_dir = np.array([(ob.matrix_world @ pb.tail) - (ob.matrix_world @ pb.head) for pb in ob.pose.bones])
    cos = np.sum(y_dir * bone_dir, axis=1) / np.linalg.norm(y_dir, axis=1) / np.linalg.norm(bone_dir, axis=1)
    assert np.allclose(cos, 1.0, atol=1e-4)
    assert np.allclose(col[:, 1], [0, 1, 0, 1])


def test_frame_change_rebuilds_animated_objects(scene, overlay):
    ob = bpy.data.objects.new("Anim", None)
    still = bpy.data.objects.new("Still", None)
    scene.collection.objects.link(ob)
    scene.collection.objects.link(still)
    ob.location = (0, 0, 0)
    ob.keyframe_insert("location", frame=1)
    ob.location = (10, 0, 0)
    ob.keyframe_insert("location", frame=11)
    overlay.object_triads = True
    scene.frame_set(1)
    assert np.allclose(segments(entry(ob, "object_triads"))[0][0, 0, 0], (0, 0, 0), atol=1e-5)
    still_entry = entry(still, "object_triads")
    scene.frame_set(11)
    assert np.allclose(segments(entry(ob, "object_triads"))[0][0, 0, 0], (10, 0, 0), atol=1e-5)
    assert entry(still, "object_triads") is still_entry  # not animated: not rebuilt


def test_tangent_frames_match_blender_tangents_and_handedness(scene, overlay):
    ob = add_mesh_object(scene, "Cube", cube, location=(1, 2, 3))
    ob.rotation_euler = (0.4, 0.0, 0.7)
    mesh = ob.data
    # Mirror the UVs of face 0 in u: its frames become left-handed.
    uv = mesh.uv_layers.active.data
    for li in mesh.polygons[0].loop_indices:
        uv[li].uv.x = 1.0 - uv[li].uv.x
    overlay.tangent_frames = True
    overlay.frame_size = 0.2
    bpy.context.view_layer.update()
    e = entry(ob, "tangent_frames")
    seg, col = segments(e)
    assert seg.shape[0] == len(mesh.loops) == e.frames == e.total

    mesh.calc_tangents()
    mw = ob.matrix_world
    rot = mw.to_3x3()
    signs = np.array([loop.bitangent_sign for loop in mesh.loops])
    assert set(signs[list(mesh.polygons[0].loop_indices)]) == {-1.0}
    assert np.sum(signs < 0) == 4
    for i, loop in enumerate(mesh.loops):
        origin = mw @ mesh.vertices[loop.vertex_index].co
        assert np.allclose(seg[i, :, 0], [origin] * 3, atol=1e-5)
        # Blender's own bitangent (not recomputed here) gives the direction of the green axis.
        for axis, vec in enumerate((loop.tangent, loop.bitangent, loop.normal)):
            assert np.allclose(seg[i, axis, 1] - seg[i, axis, 0], 0.2 * (rot @ vec).normalized(), atol=1e-4)
    left = col[signs < 0]
    right = col[signs > 0]
    assert np.allclose(right[:, 0], [1, 0, 0, 1]) and np.allclose(right[:, 2], [0, 0, 1, 1])
    assert np.allclose(left, [list(overlay.left_x), list(overlay.left_y), list(overlay.left_z)])
    assert not np.allclose(left[0], right[0])

    # Per vertex: one frame each, that of the vertex's first corner.
    overlay.tangent_domain = "VERTEX"
    vseg, _ = segments(entry(ob, "tangent_frames"))
    assert vseg.shape[0] == len(mesh.vertices)
    first = {}
    for i, loop in enumerate(mesh.loops):
        first.setdefault(loop.vertex_index, i)
    for v in range(len(mesh.vertices)):
        assert np.allclose(vseg[v], seg[first[v]], atol=1e-6)
    mesh.free_tangents()


def builders_module():
    return sys.modules[f"{MODULE}.features.overlay.builders"]


def expected_frames(ob, size):
    """(corners, 3 axes, 2 ends, 3) world-space lines from Blender's own tangents (mathutils, per
    loop): T by the linear part, N by its inverse transpose, B = sign * (N x T) of those (as a
    shader builds it, glTF's rule), with the sign negated by a mirroring matrix."""
    mesh = ob.data
    mesh.calc_tangents()
    mw = ob.matrix_world
    rot = mw.to_3x3()
    flip = -1.0 if rot.determinant() < 0 else 1.0
    out = []
    for loop in mesh.loops:
        o = mw @ mesh.vertices[loop.vertex_index].co
        t = (rot @ loop.tangent).normalized()
        n = (rot.inverted().transposed() @ loop.normal).normalized()
        b = (flip * loop.bitangent_sign * n.cross(t)).normalized()
        out.append([[tuple(o), tuple(o + size * v)] for v in (t, b, n)])
    mesh.free_tangents()
    return np.array(out)


def test_tangent_frames_follow_moves_without_recomputing_and_edits_with(scene, overlay):
    """Moving (or animating) an object leaves its object-space frames: they are reused (the cached
    arrays are the same objects) and drawn at the new place; an edit of the mesh's positions, UVs or
    normals computes them again. Both against Blender's tangents at that moment (mathutils)."""
    ob = add_mesh_object(scene, "Sphere", lambda bm: (bm.loops.layers.uv.new("UVMap"), bmesh.ops.create_uvsphere(
        bm, u_segments=12, v_segments=6, radius=1.0, calc_uvs=True)))
    overlay.tangent_frames = True
    overlay.frame_size = 0.3
    bpy.context.view_layer.update()
    seg, _ = segments(entry(ob, "tangent_frames"))
    assert np.allclose(seg, expected_frames(ob, 0.3), atol=1e-4)
    frames = builders_module().CORNER_FRAMES[ob.session_uid][1]
    ob.location = (2.0, -1.0, 0.5)
    ob.rotation_euler = (0.3, -0.6, 1.1)
    ob.scale = (1.0, -2.0, 0.5)  # non-uniform and mirroring
    bpy.context.view_layer.update()
    seg, _ = segments(entry(ob, "tangent_frames"))
    assert builders_module().CORNER_FRAMES[ob.session_uid][1] is frames  # reused
    assert np.allclose(seg, expected_frames(ob, 0.3), atol=1e-4)
    for edit in ("position", "uv", "smooth"):
        if edit == "position":
            ob.data.vertices[3].co.z += 0.4
        elif edit == "uv":
            for d in ob.data.uv_layers.active.data[:6]:
                d.uv.x += 0.05
        else:
            ob.data.shade_smooth()
        ob.data.update()
        bpy.context.view_layer.update()
        now = builders_module().CORNER_FRAMES[ob.session_uid][1]
        assert now is not frames, edit  # computed again
        frames = now
        seg, _ = segments(entry(ob, "tangent_frames"))
        assert np.allclose(seg, expected_frames(ob, 0.3), atol=1e-4), edit
    overlay.tangent_frames = False
    bpy.context.view_layer.update()
    assert ob.session_uid not in builders_module().CORNER_FRAMES  # not shown: dropped


def test_tangent_layer_without_uvs_says_why(scene, overlay):
    ob = add_mesh_object(scene, "NoUV", lambda bm: bmesh.ops.create_cube(bm, size=1.0))

    def ngon_disc(bm):
        bm.loops.layers.uv.new("UVMap")
        bmesh.ops.create_circle(bm, cap_ends=True, segments=7, calc_uvs=True)

    ngon = add_mesh_object(scene, "Ngon", ngon_disc)
    overlay.tangent_frames = True
    bpy.context.view_layer.update()
    e = entry(ob, "tangent_frames")
    assert e.frames == 0 and len(e.positions) == 0
    assert "no UV map" in e.message
    assert "n-gons" in entry(ngon, "tangent_frames").message
    names = {o.session_uid: o.name for o in scene.objects}
    assert any(
        line.startswith("NoUV: tangent frames: the mesh has no UV map")
        for line in cache_module().CACHE.notes(names)
    )


def test_limit_frames_lie_on_blenders_limit_surface(scene, overlay):
    import rotkit

    def squashed_cube(bm):
        bmesh.ops.create_cube(bm, size=2.0)
        bm.verts.ensure_lookup_table()
        bm.verts[0].co += Vector((0.3, -0.2, 0.4))

    ob = add_mesh_object(scene, "Smooth", squashed_cube)
    mod = ob.modifiers.new("Subdivision", "SUBSURF")
    mod.levels = 5
    mod.use_limit_surface = True
    bpy.context.view_layer.update()
    dg = bpy.context.evaluated_depsgraph_get()
    ev = ob.evaluated_get(dg).to_mesh()
    blender = np.array([v.co for v in ev.vertices])
    ob.evaluated_get(dg).to_mesh_clear()
    verts = np.array([v.co for v in ob.data.vertices])
    sizes = np.array([p.loop_total for p in ob.data.polygons])
    idx = np.array([loop.vertex_index for loop in ob.data.loops])
    # Quads: cell centers of a 16 x 16 grid are level-5 vertices.
    fr = rotkit.limit_surface_frames(verts, sizes, idx, density=16)
    dist = cKDTree(blender).query(fr["positions"])[0]
    assert dist.max() < 1e-5, dist.max()  # float32 agreement (2.8e-7 when written)

    # Without limit-surface placement, Blender's vertices converge to ours as the level grows.
    mod.use_limit_surface = False
    fr = rotkit.limit_surface_frames(verts, sizes, idx, density=4)
    errors = []
    for level in (2, 4, 6):
        mod.levels = level
        bpy.context.view_layer.update()
        ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh()
        pts = np.array([v.co for v in ev.vertices])
        ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh_clear()
        errors.append(cKDTree(pts).query(fr["positions"])[0].max())
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-3, errors


def test_limit_frame_layer_for_subdivided_meshes(scene, overlay):
    ob = add_mesh_object(scene, "Sub", cube, location=(0, 0, 2))
    ob.rotation_euler = (0.3, 0.5, -0.2)
    plain = add_mesh_object(scene, "Plain", cube)
    mod = ob.modifiers.new("Subdivision", "SUBSURF")
    mod.levels = 3
    mod.use_limit_surface = True
    overlay.limit_frames = True
    overlay.limit_density = 2  # cell centers 1/4, 3/4: level-3 vertices
    overlay.frame_size = 0.1
    bpy.context.view_layer.update()
    assert entry(plain, "limit_frames") is None
    seg, col = segments(entry(ob, "limit_frames"))
    assert seg.shape[0] == 6 * 4
    origins = seg[:, 0, 0]
    # World space: on Blender's own subdivided surface, transformed by matrix_world.
    dg = bpy.context.evaluated_depsgraph_get()
    ev = ob.evaluated_get(dg).to_mesh()
    blender = np.array([ob.matrix_world @ v.co for v in ev.vertices])
    ob.evaluated_get(dg).to_mesh_clear()
    dist = cKDTree(blender).query(origins)[0]
    assert dist.max() < 1e-5, dist.max()
    n = seg[:, 2, 1] - seg[:, 2, 0]
    center = np.array(ob.matrix_world.translation)
    assert np.allclose(np.linalg.norm(n, axis=1), 0.1, atol=1e-5)
    assert np.all(np.sum(n * (origins - center), axis=1) > 0)  # outward
    t = seg[:, 0, 1] - seg[:, 0, 0]
    assert np.allclose(np.sum(t * n, axis=1), 0, atol=1e-6)
    assert np.allclose(col[:, 0], [1, 0, 0, 1])


def test_principal_boxes_from_stored_axes(scene, overlay):
    ob = add_mesh_object(scene, "Plank", cube)
    p = ob.rotkit.principal
    p.valid, p.world_space = True, True
    p.center = p.box_center = (1, 2, 3)
    q = Matrix.Rotation(0.6, 3, Vector((1, 1, 0)).normalized()).to_quaternion()
    p.orientation = q
    p.box_size = (4, 2, 1)
    overlay.principal_boxes = True
    bpy.context.view_layer.update()
    e = entry(ob, "principal_boxes")
    assert len(e.positions) == 24 + 6
    R = q.to_matrix()
    corners = [
        Vector((1, 2, 3)) + R @ Vector((sx * 2, sy * 1, sz * 0.5))
        for sx in (-1, 1)
        for sy in (-1, 1)
        for sz in (-1, 1)
    ]
    d = np.linalg.norm(e.positions[:24, None].astype(float) - np.array(corners)[None], axis=2)
    assert d.min(axis=1).max() < 1e-5
    tips = e.positions[24 + 1 :: 2]  # the axes reach the box faces
    assert np.allclose(tips, [Vector((1, 2, 3)) + R.col[i] * s for i, s in enumerate((2, 1, 0.5))], atol=1e-5)

    # Stored in object space: the box follows the object.
    p.world_space = False
    ob.location = (10, 0, 0)
    ob.rotation_euler = (0, 0, math.pi / 2)
    bpy.context.view_layer.update()
    moved = entry(ob, "principal_boxes").positions.astype(float)
    expected = [ob.matrix_world @ Vector(v) for v in e.positions.astype(float)]
    assert np.allclose(moved, expected, atol=1e-5)


def test_cap_thins_out_and_says_so(scene, overlay):
    ob = _armature(scene, 20)
    overlay.bone_triads = True
    overlay.max_count = 5
    bpy.context.view_layer.update()
    e = entry(ob, "bone_triads")
    assert (e.frames, e.total) == (5, 20)
    assert "showing 5 of 20" in e.message
    assert cache_module().CACHE.capped



def test_the_cap_counts_object_triads_too(scene, overlay):
    """Max Frames is a budget over every object: one triad per object counts against it as well."""
    for i in range(12):
        ob = bpy.data.objects.new(f"E{i:02d}", None)
        scene.collection.objects.link(ob)
        ob.location.x = i
    overlay.object_triads = True
    overlay.max_count = 5
    bpy.context.view_layer.update()
    cache = cache_module().CACHE
    assert (cache.frames, cache.total) == (5, 12) and cache.capped
    names = {o.session_uid: o.name for o in scene.objects}
    assert len(cache.notes(names)) == 7 and all("showing 0 of 1" in n for n in cache.notes(names))

def test_bad_input_raises_nothing(scene, overlay):
    def non_manifold(bm):
        v = [bm.verts.new(c) for c in ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1))]
        bm.faces.new((v[0], v[1], v[2]))
        bm.faces.new((v[1], v[0], v[3]))
        bm.faces.new((v[0], v[1], v[4]))  # three faces on edge 0-1
        bm.loops.layers.uv.new("UV")

    ob = add_mesh_object(scene, "NonManifold", non_manifold)
    ob.modifiers.new("Subdivision", "SUBSURF")
    empty_mesh = add_mesh_object(scene, "Nothing", lambda bm: None)
    empty_mesh.modifiers.new("Subdivision", "SUBSURF")
    for layer in ("object_triads", "tangent_frames", "limit_frames", "principal_boxes"):
        setattr(overlay, layer, True)
    bpy.context.view_layer.update()
    assert entry(ob, "object_triads") is not None
    assert "no faces" in entry(empty_mesh, "limit_frames").message

    # Deleted while shown: its entries go.
    uid = ob.session_uid
    bpy.data.objects.remove(ob)
    bpy.context.view_layer.update()
    assert not [k for k in cache_module().CACHE.entries if k[0] == uid]


def test_file_load_and_undo_while_on(scene, overlay, tmp_path):
    ob = bpy.data.objects.new("Saved", None)
    scene.collection.objects.link(ob)
    overlay.object_triads = True
    bpy.context.view_layer.update()
    path = str(tmp_path / "overlay.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert cache_module().CACHE.entries == {}  # no stale entries from the old file
    bpy.ops.wm.open_mainfile(filepath=path)
    loaded = bpy.data.objects["Saved"]
    assert bpy.context.scene.rotkit_overlay.enabled
    assert entry(loaded, "object_triads") is not None  # rebuilt on load_post
    cache_module().on_undo()  # what undo_post runs
    assert entry(loaded, "object_triads") is not None
    bpy.context.scene.rotkit_overlay.enabled = False
    assert cache_module().CACHE.entries == {}


def test_bake_overlay_to_geometry(scene, overlay):
    from conftest import operator_reports

    overlay.enabled = False
    assert not bpy.ops.object.rotkit_bake_overlay.poll()
    overlay.enabled = True
    ob = add_mesh_object(scene, "Cube", cube)
    ob.location = (1, 0, 0)
    overlay.object_triads = True
    overlay.tangent_frames = True
    overlay.size = 1.0
    bpy.context.view_layer.update()
    n_tangent = len(ob.data.loops)
    result, out = operator_reports(bpy.ops.object.rotkit_bake_overlay, radius=0.01, sides=5)
    assert result == {"FINISHED"}, out
    assert f"Baked {3 + 3 * n_tangent} overlay lines into 2 objects" in out
    baked = bpy.data.collections["Rotation Overlay Bake"].objects
    triads = baked["Overlay Object Triads"]
    assert triads["rotkit_overlay_bake"]
    mesh = triads.data
    assert len(mesh.polygons) == 3 * 5 and len(mesh.vertices) == 3 * 10
    # Each tube's material is the emissive color of its axis, and it runs along that axis.
    co = np.array([v.co for v in mesh.vertices]).reshape(3, 10, 3)
    for axis in range(3):
        poly = mesh.polygons[5 * axis]
        mat = mesh.materials[poly.material_index]
        emission = mat.node_tree.nodes["Emission"].inputs["Color"].default_value
        assert np.allclose(emission[:3], np.eye(3)[axis])
        along = co[axis, 5:].mean(axis=0) - co[axis, :5].mean(axis=0)
        assert np.allclose(along, np.eye(3)[axis], atol=1e-5)
    assert len(baked["Overlay Tangent Frames"].data.polygons) == 3 * n_tangent * 5
    # Baked objects are not overlaid themselves.
    bpy.context.view_layer.update()
    assert entry(triads, "object_triads") is None
    # Nothing to bake: a clear warning, nothing created.
    overlay.object_triads = overlay.tangent_frames = False
    n = len(bpy.data.objects)
    result, out = operator_reports(bpy.ops.object.rotkit_bake_overlay)
    assert result == {"CANCELLED"} and "draws nothing" in out
    assert len(bpy.data.objects) == n


class _Recorder:
    """Stands in for gpu (no GPU in background mode) and records what the callback does."""

    def __init__(self):
        self.calls = []
        self.shader = self
        self.state = self

    def __getattr__(self, name):
        def record(*args, **kwargs):
            self.calls.append(name)
            return self

        return record


def test_draw_callback_builds_batches_once_per_cache_entry(scene, overlay, monkeypatch):
    from types import SimpleNamespace

    draw = sys.modules[f"{MODULE}.features.overlay.draw"]
    fake = _Recorder()
    made = []
    monkeypatch.setattr(draw, "gpu", fake)
    monkeypatch.setattr(
        draw, "_make_batch", lambda shader, e: made.append(e) or SimpleNamespace(draw=lambda s: None)
    )
    monkeypatch.setattr(draw, "_shader", None)
    a = bpy.data.objects.new("A", None)
    b = bpy.data.objects.new("B", None)
    scene.collection.objects.link(a)
    scene.collection.objects.link(b)
    overlay.object_triads = True
    bpy.context.view_layer.update()
    ctx = SimpleNamespace(scene=scene, region=SimpleNamespace(width=640, height=480))
    draw.draw_in(ctx)
    draw.draw_in(ctx)
    assert len(made) == 2  # one batch per entry, reused on the second redraw
    a.location.x = 3
    bpy.context.view_layer.update()
    draw.draw_in(ctx)
    assert len(made) == 3 and made[-1] is entry(a, "object_triads")  # only the moved object's batch
    bpy.data.objects.remove(b)
    bpy.context.view_layer.update()
    draw.draw_in(ctx)
    assert set(draw._batches) == {(a.session_uid, "object_triads")}  # the deleted object's batch is gone
    assert fake.calls.count("from_builtin") == 1


def test_entries_belong_to_one_scene(scene, overlay, monkeypatch):
    from types import SimpleNamespace

    a = bpy.data.objects.new("InA", None)
    scene.collection.objects.link(a)
    overlay.object_triads = True
    bpy.context.view_layer.update()
    assert entry(a, "object_triads") is not None
    other = bpy.data.scenes.new("Other")
    other.rotkit_overlay.enabled = True
    other.rotkit_overlay.object_triads = True
    b = bpy.data.objects.new("InB", None)
    other.collection.objects.link(b)
    cache = cache_module()
    other.view_layers[0].update()  # creates that scene's depsgraph (and runs the handlers for it)
    cache.refresh(other, other.view_layers[0].depsgraph)
    assert set(cache.CACHE.entries) == {(b.session_uid, "object_triads")}
    # Drawing the first scene now draws nothing rather than the other scene's lines.
    draw = sys.modules[f"{MODULE}.features.overlay.draw"]
    made = []
    monkeypatch.setattr(draw, "gpu", _Recorder())
    monkeypatch.setattr(
        draw, "_make_batch", lambda shader, e: made.append(e) or SimpleNamespace(draw=lambda s: None)
    )
    draw.draw_in(SimpleNamespace(scene=scene, region=SimpleNamespace(width=10, height=10)))
    assert made == []
    bpy.data.scenes.remove(other)


class _Layout:
    """Records the labels a panel's draw() writes (Blender's layout needs a UI)."""

    def __init__(self, labels):
        self.labels = labels
        self.active = True

    def label(self, text="", **kwargs):
        self.labels.append(text)

    def __getattr__(self, name):
        return lambda *args, **kwargs: self


def test_panel_shows_cap_and_reasons(scene, overlay):
    from types import SimpleNamespace

    _armature(scene, 12)
    add_mesh_object(scene, "NoUV", lambda bm: bmesh.ops.create_cube(bm, size=1.0))
    overlay.bone_triads = overlay.tangent_frames = True
    overlay.max_count = 4
    bpy.context.view_layer.update()
    labels = []
    panel = SimpleNamespace(layout=_Layout(labels))
    bpy.types.ROTKIT_PT_overlay.draw(panel, SimpleNamespace(scene=scene))
    assert any(t.startswith("Capped: 4 of 12 frames") for t in labels), labels
    assert any(t.startswith("NoUV: tangent frames: the mesh has no UV map") for t in labels), labels


def test_overlay_popover_entry_draws(scene, overlay):
    from types import SimpleNamespace

    labels = []
    sys.modules[f"{MODULE}.features.overlay.panel"].draw_popover(SimpleNamespace(layout=_Layout(labels)), bpy.context)
    assert labels == ["Rotation"]


def test_modes_and_edits_while_every_layer_is_on(scene, overlay):
    for layer in ("object_triads", "bone_triads", "tangent_frames", "limit_frames", "principal_boxes"):
        setattr(overlay, layer, True)
    ob = add_mesh_object(scene, "Edited", cube)
    ob.modifiers.new("Subdivision", "SUBSURF")
    rig = _armature(scene, 3)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.transform.translate(value=(0, 0, 1))
    bpy.ops.mesh.subdivide()
    bpy.ops.object.mode_set(mode="OBJECT")
    seg, _ = segments(entry(ob, "limit_frames"))
    assert seg[:, 0, 0, 2].min() > 0.0  # rebuilt from the moved cage
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="POSE")
    rig.pose.bones[0].rotation_euler = (1.0, 0, 0)
    bpy.context.view_layer.update()
    bpy.ops.object.mode_set(mode="OBJECT")
    m = rig.matrix_world @ rig.pose.bones[0].matrix
    seg, _ = segments(entry(rig, "bone_triads"))
    assert np.allclose(seg[0, 2, 1] - seg[0, 2, 0], overlay.size * m.to_3x3().col[2].normalized(), atol=1e-4)
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.object.delete()
    assert cache_module().CACHE.entries == {}


def _blender_angular_velocity(scene, world_matrix, frame, h=0.5):
    """omega (rad/s) from Blender's own world matrices at frame -+ h (mathutils), same difference."""
    fps = scene.render.fps / scene.render.fps_base
    q = []
    for f in (frame - h, frame + h):
        scene.frame_set(math.floor(f), subframe=f - math.floor(f))
        q.append(world_matrix().to_3x3().normalized().to_quaternion())
    d = q[1] @ q[0].inverted()
    if d.w < 0:
        d.negate()
    scene.frame_set(frame)
    return np.array(d.axis) * d.angle / (2 * h / fps)


def test_angular_velocity_of_animated_objects_and_bones(scene, overlay):
    parent = bpy.data.objects.new("Parent", None)
    spin = bpy.data.objects.new("Spin", None)
    still = bpy.data.objects.new("Still", None)
    for ob in (parent, spin, still):
        scene.collection.objects.link(ob)
    spin.parent = parent
    parent.rotation_euler = (math.pi / 2, 0, 0.3)
    spin.location = (1, 0, 0)
    spin.rotation_mode = "QUATERNION"
    axis = Vector((1, 2, 2)).normalized()
    for frame, angle in ((1, 0.0), (11, 1.5)):
        spin.rotation_quaternion = Quaternion(axis, angle)
        spin.keyframe_insert("rotation_quaternion", frame=frame)
    rig = _armature(scene, 2)
    bone = rig.pose.bones[1]
    for frame, z in ((1, 0.0), (11, -0.8)):
        bone.rotation_euler = (0.2, 0.0, z)
        rig.keyframe_insert('pose.bones["B1"].rotation_euler', frame=frame)
    overlay.angular_velocity = True
    overlay.velocity_scale = 0.5
    scene.frame_set(4)
    assert entry(still, "angular_velocity") is None

    e = entry(spin, "angular_velocity")
    shaft = (e.positions[1] - e.positions[0]).astype(float)
    assert np.allclose(e.positions[0], spin.matrix_world.translation, atol=1e-5)
    omega = _blender_angular_velocity(scene, lambda: spin.matrix_world, 4)
    assert np.linalg.norm(omega) > 1.0
    assert np.allclose(shaft, 0.5 * omega, rtol=1e-4, atol=1e-4), (shaft, omega)
    # About the keyed axis, carried into world axes by the parent.
    world_axis = parent.matrix_world.to_3x3().normalized() @ axis
    assert abs(np.dot(shaft / np.linalg.norm(shaft), world_axis)) > 1 - 1e-5

    e = entry(rig, "angular_velocity")
    assert e.frames == 1  # only the animated bone
    seg = (e.positions[1] - e.positions[0]).astype(float)
    w_fd = _blender_angular_velocity(scene, lambda: rig.matrix_world @ rig.pose.bones[1].matrix, 4)
    assert np.allclose(seg, 0.5 * w_fd, rtol=1e-4, atol=1e-4), (seg, w_fd)
    assert np.allclose(e.positions[0], (rig.matrix_world @ rig.pose.bones[1].matrix).translation, atol=1e-4)
