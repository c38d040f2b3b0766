"""Store Tangent Frames as Quaternions: the `_QTANGENT` corner attribute against Blender's own
tangents (per corner, through mathutils' loop.tangent / bitangent / normal), through Blender's
bundled glTF exporter (the .gltf and .bin read back here with json and numpy, compared with the
TANGENT and NORMAL the exporter writes itself), and the overlay's frames decoded from it."""

import json
import math
import sys

import addon_utils
import bmesh
import bpy
import numpy as np
import pytest
from conftest import MODULE, addon_module, operator_reports, relink_from_library, select_only
from scipy.spatial import cKDTree

# Worst angle of T or N from the input frame per precision (docs/qtangent.md's bounds: the bias,
# plus the quantizer's grid), plus float32 storage and Blender's float32 tangents (2e-6).
BOUNDS = {"FLOAT": 6.104e-5 + 2e-6, "INT16": 1.221e-4 + 2e-6, "RGBA8": 1.575e-2 + 2e-6, "SMALLEST3": 4.931e-3 + 2e-6}


def angles(a, b):
    """Angles (rad) between rows of a and b, float64 (atan2 of |a x b| and a . b)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("ij,ij->i", a, b))


def mirrored_sphere(scene, name="Sphere", location=(0, 0, 0)):
    """A smooth UV sphere (quads, triangle fans at the poles) whose faces with x < 0 have their UVs
    mirrored in u: left-handed tangent frames there, and seams where the islands meet."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bm.loops.layers.uv.new("UVMap")
    bmesh.ops.create_uvsphere(bm, u_segments=16, v_segments=8, radius=1.0, calc_uvs=True)
    bm.to_mesh(mesh)
    bm.free()
    mesh.shade_smooth()  # shared normals: the exporter merges corners that agree, and splits at seams
    uv = mesh.uv_layers.active.data
    for poly in mesh.polygons:
        if poly.center.x < 0:
            for li in poly.loop_indices:
                uv[li].uv.x = 1.0 - uv[li].uv.x
    ob = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(ob)
    ob.location = location
    return ob


def blender_frames(mesh):
    """Blender's own corner frames through mathutils (per loop, not the add-on's bulk reader):
    T made perpendicular to N here (qtangent_encode does Gram-Schmidt), B, N, sign."""
    mesh.calc_tangents()
    t = np.array([tuple(lp.tangent) for lp in mesh.loops], np.float64)
    b = np.array([tuple(lp.bitangent) for lp in mesh.loops], np.float64)
    n = np.array([tuple(lp.normal) for lp in mesh.loops], np.float64)
    s = np.array([lp.bitangent_sign for lp in mesh.loops], np.float64)
    mesh.free_tangents()
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    t -= np.einsum("ij,ij->i", t, n)[:, None] * n
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return t, b, n, s


def stored(mesh):
    attr = mesh.attributes["_QTANGENT"]
    field = "value" if attr.data_type == "QUATERNION" else "color"
    flat = np.empty(len(mesh.loops) * 4, np.float32)
    attr.data.foreach_get(field, flat)
    return flat.reshape(-1, 4).astype(np.float64)


def frames_of(q):
    """T, B, N and sign of [w, x, y, z] rows by the rotation-matrix formula (numpy, not rotkit):
    columns of R(q / |q|) are (T, N x T, N); the sign of w is the handedness; B = sign (N x T)."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    col0 = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], axis=1)
    col1 = np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)], axis=1)
    col2 = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)
    sign = np.where(w < 0, -1.0, 1.0)
    return col0, sign[:, None] * col1, col2, sign


@pytest.mark.parametrize("precision", list(BOUNDS))
def test_stored_frames_are_blenders_tangents_within_the_bound(scene, precision):
    ob = mirrored_sphere(scene)
    select_only(ob)
    result, out = operator_reports(bpy.ops.object.rotkit_store_qtangents, precision=precision)
    assert result == {"FINISHED"}, out
    mesh = ob.data
    attr = mesh.attributes["_QTANGENT"]
    assert attr.domain == "CORNER"
    assert attr.data_type == ("QUATERNION" if bpy.app.version >= (4, 3, 0) else "FLOAT_COLOR")
    q = stored(mesh)
    t, b, n, s = blender_frames(mesh)
    assert np.all(np.isfinite(q))
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol={"INT16": 1e-4, "RGBA8": 1e-2}.get(precision, 1e-6))
    assert (s < 0).sum() > len(s) // 4 and (s > 0).sum() > len(s) // 4  # both handednesses present
    qt, qb, qn, qs = frames_of(q)
    assert np.array_equal(qs, s)  # the handedness is the sign of w
    assert angles(qt, t).max() <= BOUNDS[precision]
    assert angles(qn, n).max() <= BOUNDS[precision]
    # Blender's own bitangent (loop.bitangent, not recomputed) within the bound too: the handedness kept.
    assert angles(qb, b).max() <= 2 * BOUNDS[precision] + 1e-5
    if precision == "INT16":  # on the int16 grid: packs into SHORT normalized without a further rounding
        assert np.abs(q * 32767 - np.round(q * 32767)).max() < 2e-3  # float32 of k / 32767
    if precision == "RGBA8":
        codes = (q + 1) * 127.5
        assert np.abs(codes - np.round(codes)).max() < 1e-3


def test_bad_meshes_are_named_and_left_unchanged(scene, capfd):
    def add(name, build):
        mesh = bpy.data.meshes.new(name)
        bm = bmesh.new()
        build(bm)
        bm.to_mesh(mesh)
        bm.free()
        ob = bpy.data.objects.new(name, mesh)
        scene.collection.objects.link(ob)
        return ob

    no_uv = add("NoUV", lambda bm: bmesh.ops.create_cube(bm, size=1.0))

    def ngon(bm):
        bm.loops.layers.uv.new("UVMap")
        bmesh.ops.create_circle(bm, cap_ends=True, segments=7, calc_uvs=True)

    disc = add("Ngon", ngon)
    select_only(no_uv, disc)
    result, out = operator_reports(bpy.ops.object.rotkit_store_qtangents)
    assert result in ({"CANCELLED"}, {"ERROR"}), out
    assert "NoUV: the mesh 'NoUV' has no UV map" in out, out
    assert "Ngon: the mesh 'Ngon' has 1 n-gons" in out, out
    assert "_QTANGENT" not in no_uv.data.attributes and "_QTANGENT" not in disc.data.attributes

    def degenerate(bm):
        bm.loops.layers.uv.new("UVMap")
        bmesh.ops.create_grid(bm, x_segments=3, y_segments=1, size=1.0, calc_uvs=True)

    grid = add("Degenerate", degenerate)
    uv = grid.data.uv_layers.active.data
    polys = grid.data.polygons
    for li in polys[0].loop_indices:  # every corner on one point: zero area
        uv[li].uv = (0.5, 0.5)
    for k, li in enumerate(polys[1].loop_indices):  # on a line: collinear
        uv[li].uv = (0.1 * k, 0.2 * k)
    select_only(grid, no_uv)
    result, out = operator_reports(bpy.ops.object.rotkit_store_qtangents)
    assert result in ({"FINISHED"}, {"ERROR"}), out  # NoUV fails, Degenerate is stored
    assert "Degenerate: 2 face(s) with zero-area or collinear UVs" in out, out
    assert "Degenerate: 8 corner(s) got the fallback frame" in out, out
    q = stored(grid.data)
    assert np.all(np.isfinite(q)) and np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)
    qt, _, qn, qs = frames_of(q)
    _, _, n, _ = blender_frames(grid.data)
    assert angles(qn, n).max() < 1e-4  # the normal is kept
    fallback = np.r_[list(polys[0].loop_indices), list(polys[1].loop_indices)]
    assert np.all(qs[fallback] == 1.0)  # the fallback frame is right-handed, T perpendicular to N
    assert np.abs(np.einsum("ij,ij->i", qt, qn)).max() < 1e-6
    good = np.setdiff1d(np.arange(len(q)), fallback)
    t, _, _, s = blender_frames(grid.data)
    assert angles(qt[good], t[good]).max() < BOUNDS["FLOAT"] and np.array_equal(qs[good], s[good])


def test_a_linked_mesh_is_named_and_the_local_one_stored(scene, tmp_path):
    linked = relink_from_library(scene, mirrored_sphere(scene, "Linked"), tmp_path / "lib.blend")
    local = mirrored_sphere(scene, "Local")
    select_only(local, linked)
    result, out = operator_reports(bpy.ops.object.rotkit_store_qtangents)
    assert "Linked [lib.blend]: the mesh 'Linked' is linked from library" in out and "nothing stored" in out, out
    assert "_QTANGENT" not in linked.data.attributes and "_QTANGENT" in local.data.attributes


def test_poll_says_why_and_the_operator_is_undoable(scene):
    op = bpy.ops.object.rotkit_store_qtangents
    assert not op.poll()  # nothing selected
    ob = mirrored_sphere(scene)
    select_only(ob)
    assert op.poll()
    bpy.ops.object.mode_set(mode="EDIT")
    assert not op.poll()
    bpy.ops.object.mode_set(mode="OBJECT")
    cls = bpy.types.OBJECT_OT_rotkit_store_qtangents if hasattr(bpy.types, "OBJECT_OT_rotkit_store_qtangents") \
        else next(c for c in bpy.types.Operator.__subclasses__() if c.__name__ == "ROTKIT_OT_store_qtangents")
    assert {"REGISTER", "UNDO"} <= set(cls.bl_options)
    panel = next(c for c in bpy.types.Panel.__subclasses__() if c.__name__ == "ROTKIT_PT_qtangents")
    assert panel.bl_category == "Rotation"
    entries = [getattr(f, "__module__", "") for f in bpy.types.VIEW3D_MT_object._dyn_ui_initialize()]
    assert f"{MODULE}.features.qtangents.operators" in entries


# --- glTF


GLTF_TYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
GLTF_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def read_accessor(doc, binaries, index):
    """An accessor of a .gltf as a (count, components) array (plain json + numpy; strides kept)."""
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = np.dtype(GLTF_TYPES[acc["componentType"]])
    k = GLTF_SIZES[acc["type"]]
    stride = view.get("byteStride", dtype.itemsize * k)
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    raw = binaries[view["buffer"]]
    out = np.empty((acc["count"], k), dtype)
    for row in range(acc["count"]):
        out[row] = np.frombuffer(raw, dtype, k, start + row * stride)
    if acc.get("normalized"):
        raise AssertionError("normalized accessors are not expected here")
    return out


def read_gltf(path):
    doc = json.loads(path.read_text())
    binaries = [(path.parent / b["uri"]).read_bytes() for b in doc["buffers"]]
    return doc, binaries


def yup_to_blender(v):
    """glTF's +Y up axes -> Blender's +Z up: (x, y, z) -> (x, -z, y)."""
    return np.stack([v[:, 0], -v[:, 2], v[:, 1]], axis=1)


@pytest.fixture
def gltf_exporter():
    was = "io_scene_gltf2" in bpy.context.preferences.addons
    addon_utils.enable("io_scene_gltf2", default_set=True)
    yield
    if not was:
        addon_utils.disable("io_scene_gltf2", default_set=True)


@pytest.mark.parametrize("precision", ["FLOAT", "INT16", "RGBA8", "SMALLEST3"])
def test_the_attribute_survives_gltf_export(scene, gltf_exporter, tmp_path, precision):
    ob = mirrored_sphere(scene, location=(1, 2, 3))
    select_only(ob)
    assert bpy.ops.object.rotkit_store_qtangents(precision=precision) == {"FINISHED"}
    path = tmp_path / "sphere.gltf"
    bpy.ops.export_scene.gltf(filepath=str(path), export_format="GLTF_SEPARATE", use_selection=True,
                              export_attributes=True, export_tangents=True, export_normals=True,
                              export_materials="NONE")
    doc, binaries = read_gltf(path)
    (prim,) = doc["meshes"][0]["primitives"]
    attrs = prim["attributes"]
    assert "_QTANGENT" in attrs, attrs
    acc = doc["accessors"][attrs["_QTANGENT"]]
    assert acc["type"] == "VEC4" and acc["componentType"] == 5126
    q = read_accessor(doc, binaries, attrs["_QTANGENT"]).astype(np.float64)
    pos = yup_to_blender(read_accessor(doc, binaries, attrs["POSITION"]).astype(np.float64))
    nrm = yup_to_blender(read_accessor(doc, binaries, attrs["NORMAL"]).astype(np.float64))
    tan4 = read_accessor(doc, binaries, attrs["TANGENT"]).astype(np.float64)
    tan = yup_to_blender(tan4[:, :3])
    uv = read_accessor(doc, binaries, attrs["TEXCOORD_0"]).astype(np.float64)
    # The custom attribute keeps Blender's object axes (the exporter converts only its own vectors).
    qt, _, qn, qs = frames_of(q)
    # The exporter rounds its NORMAL and TANGENT to 4 decimals (io_scene_gltf2 ROUNDING_DIGIT, to merge
    # vertices): each off by up to sqrt(3) 5e-5 = 8.7e-5 rad, T also through the rounded N it is made
    # perpendicular to. The _QTANGENT attribute is written as stored (float32, not rounded).
    bound = BOUNDS[precision] + 2 * 8.7e-5
    gs = tan - np.einsum("ij,ij->i", tan, nrm)[:, None] * nrm
    assert angles(qn, nrm).max() <= bound
    assert angles(qt, gs).max() <= bound
    assert np.array_equal(qs, np.sign(tan4[:, 3]))  # handedness: w's sign is glTF's TANGENT.w
    assert (qs < 0).sum() > 0 and (qs > 0).sum() > 0
    # Against Blender's corners: every corner's frame is at a glTF vertex with its position, UV and normal.
    mesh = ob.data
    t, _, n, s = blender_frames(mesh)
    vidx = np.array([lp.vertex_index for lp in mesh.loops])
    corner_pos = np.array([tuple(v.co) for v in mesh.vertices])[vidx]
    corner_uv = np.array([tuple(d.uv) for d in mesh.uv_layers.active.data])
    corner_uv[:, 1] = 1.0 - corner_uv[:, 1]  # glTF's v runs down
    tree = cKDTree(np.hstack([pos, uv, nrm]))
    worst = 0.0
    for i, near in enumerate(tree.query_ball_point(np.hstack([corner_pos, corner_uv, n]), r=1e-3)):
        assert near, f"corner {i} has no glTF vertex"
        err = [max(angles(qt[[j]], t[[i]])[0], angles(qn[[j]], n[[i]])[0]) for j in near if qs[j] == s[i]]
        assert err, f"corner {i}: no glTF vertex of its handedness"
        worst = max(worst, min(err))
    assert worst <= BOUNDS[precision]
    # docs/qtangent.md's recipe for glTF's Y-up axes: q' = r q, r a -90 degree turn about X; then w' gets the
    # handedness (the sign of w) back, at least the bias: q' or -q', and |w'| raised to the bias with the
    # vector part rescaled. Its frames are then the exporter's own NORMAL and TANGENT as written (Y up).
    r = np.array([math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0])
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    qy = np.stack([r[0] * w - r[1] * x, r[0] * x + r[1] * w, r[0] * y - r[1] * z, r[0] * z + r[1] * y], axis=1)
    qy *= np.where(qy[:, 0] < 0, -1.0, 1.0)[:, None]  # w' >= 0
    bias = 1 / 32767
    small = qy[:, 0] < bias
    qy[small, 1:] *= np.sqrt((1 - bias**2) / np.einsum("ij,ij->i", qy[small, 1:], qy[small, 1:]))[:, None]
    qy[small, 0] = bias
    qy *= np.where(q[:, 0] < 0, -1.0, 1.0)[:, None]  # the handedness
    yt, _, yn, ys = frames_of(qy)
    nrm_y = read_accessor(doc, binaries, attrs["NORMAL"]).astype(np.float64)
    tan_y = tan4[:, :3] - np.einsum("ij,ij->i", tan4[:, :3], nrm_y)[:, None] * nrm_y
    assert angles(yn, nrm_y).max() <= bound and angles(yt, tan_y).max() <= bound
    assert np.array_equal(ys, np.sign(tan4[:, 3]))
    assert len(mesh.vertices) < len(q) < len(mesh.loops)  # corners merged, split at the seams and the mirror line
    # What glTF holds is the attribute itself, float32 bit for bit (no rounding, no axis change).
    assert {r.tobytes() for r in q.astype(np.float32)} == {r.tobytes() for r in stored(mesh).astype(np.float32)}


# --- the overlay


def test_overlay_draws_the_frames_decoded_from_the_attribute(scene):
    """The overlay's 'Stored QTangents' layer: the lines of the frames decoded from _QTANGENT equal the
    lines of Blender's tangent frames (the Tangent Frames layer) within the stored precision."""
    cache = sys.modules[f"{MODULE}.features.overlay.cache"]
    ob = mirrored_sphere(scene, location=(1, -2, 0.5))
    ob.rotation_euler = (0.3, -0.2, 0.9)
    s = scene.rotkit_overlay
    s.enabled = True
    for layer in addon_module("core.overlay").LAYERS:
        setattr(s, layer, False)
    s.qtangent_frames = True
    s.frame_size = 0.25
    bpy.context.view_layer.update()
    e = cache.CACHE.entries.get((ob.session_uid, "qtangent_frames"))
    assert e is not None and e.frames == 0 and "no attribute '_QTANGENT'" in e.message
    select_only(ob)
    s.tangent_frames = True
    for precision in ("FLOAT", "RGBA8"):  # the second store is seen by the cache (a depsgraph update)
        assert bpy.ops.object.rotkit_store_qtangents(precision=precision) == {"FINISHED"}
        bpy.context.view_layer.update()
        stored_lines = cache.CACHE.entries[(ob.session_uid, "qtangent_frames")]
        blender_lines = cache.CACHE.entries[(ob.session_uid, "tangent_frames")]
        assert stored_lines.frames == blender_lines.frames == len(ob.data.loops)
        a = stored_lines.positions.reshape(-1, 3, 2, 3).astype(np.float64)
        b = blender_lines.positions.reshape(-1, 3, 2, 3).astype(np.float64)
        assert np.allclose(a[:, :, 0], b[:, :, 0], atol=1e-5)  # same origins
        # Each axis line turned by at most the bound (chord of the angle at Frame Size), T, B and N.
        chord = 2 * 0.25 * math.sin(BOUNDS[precision] / 2) + 2e-5
        assert np.linalg.norm(a[:, :, 1] - b[:, :, 1], axis=-1).max() <= 2 * chord
        assert np.linalg.norm(a[:, :, 1] - b[:, :, 1], axis=-1)[:, [0, 2]].max() <= chord
        assert np.array_equal(stored_lines.colors, blender_lines.colors)  # same handedness colours
        if precision == "RGBA8":  # coarser than Float: these are the RGBA8 frames, not the Float ones still
            assert np.linalg.norm(a[:, :, 1] - b[:, :, 1], axis=-1).max() > 2 * 0.25 * math.sin(1e-3 / 2)


@pytest.mark.parametrize("name", ["duck", "torus_textured", "soccerball"])
def test_imported_meshes_with_their_own_normals(scene, name):
    """pybullet_data's OBJ meshes through Blender's OBJ importer (custom split normals on two of them,
    UVs with seams): the stored frames are Blender's tangents within the FLOAT bound, per corner."""
    from conftest import realdata

    bpy.ops.wm.obj_import(filepath=str(realdata("meshes", f"{name}.obj")))
    ob = bpy.context.selected_objects[0]
    select_only(ob)
    result, out = operator_reports(bpy.ops.object.rotkit_store_qtangents, precision="FLOAT")
    assert result == {"FINISHED"}, out
    q = stored(ob.data)
    t, b, n, s = blender_frames(ob.data)
    qt, qb, qn, qs = frames_of(q)
    assert np.all(np.isfinite(q)) and len(q) == len(ob.data.loops) > 1000
    assert np.array_equal(qs, s)
    assert angles(qn, n).max() <= BOUNDS["FLOAT"], angles(qn, n).max()
    assert angles(qt, t).max() <= BOUNDS["FLOAT"], angles(qt, t).max()
