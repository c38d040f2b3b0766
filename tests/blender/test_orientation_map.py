"""Bake Orientation Map and the "Orientation Map" node group.

Oracles: the texels are decoded with the quaternion-to-matrix formula written out here and compared
with Blender's own tangent frames at the texel centres (interpolated by numpy from mesh.calc_tangents()
and the corner normals), and the node group's outputs, baked by Cycles' Emit bake, with the numpy
decode of the same texels.
"""

import bpy
import numpy as np
import pytest
from conftest import addon_module, operator_reports, select_only
from mathutils import Matrix, Quaternion


def decode(pixels):
    """RGBA = (x, y, z, w) / 2 + 1/2 -> T = R(q) X, N = R(q) Z and sign(w), float64."""
    x, y, z, w = np.moveaxis(2.0 * pixels.astype(np.float64) - 1.0, -1, 0)
    r = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / r, x / r, y / r, z / r
    t = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], -1)
    n = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], -1)
    return t, n, np.where(w < 0, -1.0, 1.0)


def pixels_of(image):
    w, h = image.size
    buf = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(buf)
    return buf.reshape(h, w, 4)


def add_sphere(scene, name="Sphere", segments=16, rings=8):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=segments, ring_count=rings, radius=1.0)
    ob = bpy.context.active_object
    ob.name = name
    bpy.ops.object.shade_smooth()
    return ob


def bake(ob, **kw):
    select_only(ob)
    return operator_reports(bpy.ops.object.rotkit_bake_orientation_map, **kw)


def blender_frames_at_texels(ob, width, height):
    """Blender's tangent frames (calc_tangents, corner normals) interpolated at every texel centre
    inside a UV triangle, by numpy: (texel mask, T, N, sign), skipping centres within 1e-4 of an edge."""
    me = ob.data
    me.calc_tangents()
    me.calc_loop_triangles()
    n = len(me.loops)
    t = np.array([lp.tangent for lp in me.loops])
    nn = np.array([lp.normal for lp in me.loops])
    s = np.array([lp.bitangent_sign for lp in me.loops])
    uv = np.array([d.uv for d in me.uv_layers.active.data])
    tris = np.array([tri.loops[:] for tri in me.loop_triangles])
    assert len(uv) == n
    i, j = np.meshgrid(np.arange(width), np.arange(height), indexing="xy")
    c = np.stack([(i + 0.5) / width, (j + 0.5) / height], -1).reshape(-1, 2)
    mask = np.zeros(len(c), bool)
    T = np.zeros((len(c), 3))
    N = np.zeros((len(c), 3))
    S = np.zeros(len(c))
    for tri in tris:
        p = uv[tri]
        m = np.stack([p[1] - p[0], p[2] - p[0]], 1)
        if abs(np.linalg.det(m)) < 1e-12:
            continue
        l12 = np.linalg.solve(m, (c - p[0]).T).T
        lam = np.column_stack([1 - l12.sum(1), l12])
        inside = (lam > 1e-4).all(1)
        mask |= inside
        T[inside] = lam[inside] @ t[tri]
        N[inside] = lam[inside] @ nn[tri]
        S[inside] = np.where(s[tri].sum() < 0, -1.0, 1.0)
    N[mask] /= np.linalg.norm(N[mask], axis=1, keepdims=True)
    T[mask] -= (T[mask] * N[mask]).sum(1, keepdims=True) * N[mask]
    T[mask] /= np.linalg.norm(T[mask], axis=1, keepdims=True)
    me.free_tangents()
    return mask.reshape(height, width), T.reshape(height, width, 3), N.reshape(height, width, 3), S.reshape(height,
                                                                                                          width)


@pytest.mark.parametrize("texel, tol", [("FLOAT", 1e-5), ("RGBA8", 0.0158)])
def test_texels_are_blenders_tangent_frames(scene, texel, tol):
    ob = add_sphere(scene)
    result, out = bake(ob, width=48, height=32, margin=2, texel=texel)
    assert result == {"FINISHED"}, out
    image = bpy.data.images[f"Sphere_orientation_object_{texel.lower()}"]
    assert image["rotkit_orientation_map"] == "qtangent_xyzw_unorm" and image["rotkit_texel"] == texel
    assert image.colorspace_settings.name == "Non-Color" and image.alpha_mode == "CHANNEL_PACKED"
    assert image.is_float == (texel != "RGBA8")
    mask, T, N, S = blender_frames_at_texels(ob, 48, 32)
    assert mask.sum() > 0.8 * 48 * 32
    t, n, s = decode(pixels_of(image))
    # angles between the decoded and Blender's vectors (RGBA8: within its 0.0158 rad bound)
    ang_n = np.arctan2(np.linalg.norm(np.cross(n[mask], N[mask]), axis=1), (n[mask] * N[mask]).sum(1))
    ang_t = np.arctan2(np.linalg.norm(np.cross(t[mask], T[mask]), axis=1), (t[mask] * T[mask]).sum(1))
    assert ang_n.max() < tol and ang_t.max() < tol, (ang_n.max(), ang_t.max())
    np.testing.assert_array_equal(s[mask], S[mask])


@pytest.mark.parametrize("texel", ["RGBA8", "HALF", "FLOAT"])
def test_a_baked_map_survives_save_and_reload(scene, tmp_path, texel):
    """No material uses the image yet: Blender drops images nobody uses when it saves, so the bake
    must keep it (fake user) and pack it; its texels come back as baked (RGBA8: exactly; float: to
    the half float's precision or exactly)."""
    ob = add_sphere(scene)
    result, out = bake(ob, width=24, height=16, margin=2, texel=texel)
    assert result == {"FINISHED"}, out
    name = f"Sphere_orientation_object_{texel.lower()}"
    before = pixels_of(bpy.data.images[name]).copy()
    path = tmp_path / "baked.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    assert name in bpy.data.images, [im.name for im in bpy.data.images]
    image = bpy.data.images[name]
    assert image.packed_file is not None and image["rotkit_texel"] == texel
    after = pixels_of(image)
    tol = {"RGBA8": 0.0, "HALF": 1e-3, "FLOAT": 0.0}[texel]
    assert np.abs(after - before).max() <= tol


def test_mirrored_islands_keep_their_handedness(scene):
    bpy.ops.mesh.primitive_plane_add(size=2)
    ob = bpy.context.active_object
    uv = ob.data.uv_layers.active.data
    for d in uv:  # mirror the island in u: every corner's bitangent sign becomes -1
        d.uv = (1.0 - d.uv[0], d.uv[1])
    result, out = bake(ob, width=16, height=16, margin=0, texel="RGBA8")
    assert result == {"FINISHED"}, out
    px = pixels_of(bpy.data.images["Plane_orientation_object_rgba8"])
    ob.data.calc_tangents()
    assert all(lp.bitangent_sign == -1 for lp in ob.data.loops)
    t, n, s = decode(px)
    assert (s == -1).all() and (px[..., 3] <= 127 / 255 + 1e-6).all()
    np.testing.assert_allclose(n.reshape(-1, 3), np.tile([0, 0, 1.0], (256, 1)), atol=0.016)
    # mirrored in u: the tangent (direction of increasing u) is -X
    np.testing.assert_allclose(t.reshape(-1, 3), np.tile([-1.0, 0, 0], (256, 1)), atol=0.016)


def test_normal_map_perturbs_the_normal(scene):
    bpy.ops.mesh.primitive_plane_add(size=2)
    ob = bpy.context.active_object
    nmap = bpy.data.images.new("bumps", 8, 8, float_buffer=True)
    m = np.zeros((8, 8, 4), np.float32)
    m[..., :3] = (0.8, 0.5, 0.9)  # n = (0.6, 0, 0.8): tilted toward +T (= +X)
    m[..., 3] = 1.0
    nmap.pixels.foreach_set(m.ravel())
    result, out = bake(ob, width=8, height=8, margin=0, texel="FLOAT", normal_map="bumps")
    assert result == {"FINISHED"}, out
    t, n, s = decode(pixels_of(bpy.data.images["Plane_orientation_object_float"]))
    want = np.array([0.6, 0.0, 0.8])
    np.testing.assert_allclose(n.reshape(-1, 3), np.tile(want, (64, 1)), atol=1e-5)
    np.testing.assert_allclose(t.reshape(-1, 3), np.tile([0.8, 0.0, -0.6], (64, 1)), atol=1e-5)


def test_bad_input_is_reported_and_changes_nothing(scene):
    bpy.ops.mesh.primitive_plane_add(size=2)
    ob = bpy.context.active_object
    ob.data.uv_layers.remove(ob.data.uv_layers[0])
    ob.data.update()
    images_before = len(bpy.data.images)
    result, out = bake(ob, width=8, height=8)
    assert result in ({"CANCELLED"}, {"ERROR"}) and "Plane: has no UV map" in out
    assert len(bpy.data.images) == images_before
    result, out = bake(ob, width=8, height=8, normal_map="missing")
    assert "no image named 'missing'" in out
    # poll: nothing selected
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    assert not bpy.ops.object.rotkit_bake_orientation_map.poll()


def _emit_bake(ob, source, output, size, tangent_space=False):
    """Cycles' Emit bake of 0.5 * group output + 0.5 into a new float image; returns its pixels."""
    nodes_mod = addon_module("features.orientation_map.nodes")
    mat = nodes_mod.new_material("decode")
    nt = mat.node_tree
    for node in list(nt.nodes):
        nt.nodes.remove(node)
    tex = nodes_mod.texel_node(nt.nodes, source, interpolation="Closest")
    group = nt.nodes.new("ShaderNodeGroup")
    group.node_tree = nodes_mod.build_tangent_group() if tangent_space else nodes_mod.orientation_map_group()
    nt.links.new(tex.outputs["Color"], group.inputs["Color"])
    nt.links.new(tex.outputs["Alpha"], group.inputs["Alpha"])
    half = nt.nodes.new("ShaderNodeVectorMath")
    half.operation = "MULTIPLY_ADD"
    half.inputs[1].default_value = (0.5, 0.5, 0.5)
    half.inputs[2].default_value = (0.5, 0.5, 0.5)
    nt.links.new(group.outputs[output], half.inputs[0])
    emit = nt.nodes.new("ShaderNodeEmission")
    nt.links.new(half.outputs[0], emit.inputs["Color"])
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    nt.links.new(emit.outputs[0], out.inputs["Surface"])
    target_image = bpy.data.images.new(f"baked_{output}", size, size, float_buffer=True)
    target = nt.nodes.new("ShaderNodeTexImage")
    target.image = target_image
    nt.nodes.active = target
    ob.data.materials.clear()
    ob.data.materials.append(mat)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    select_only(ob)
    bpy.ops.object.bake(type="EMIT", margin=0, use_clear=True)
    return pixels_of(target_image)


def test_node_group_decodes_like_numpy_in_a_cycles_emit_bake(scene):
    size = 64
    ob = add_sphere(scene)
    result, out = bake(ob, width=size, height=size, margin=4, texel="HALF")
    assert result == {"FINISHED"}, out
    source = bpy.data.images["Sphere_orientation_object_half"]
    # A rotated object: the group's Vector Transform (object -> world) must turn both vectors.
    rot = Quaternion((0.3, -0.5, 0.8), 0.9)
    ob.rotation_mode = "QUATERNION"
    ob.rotation_quaternion = rot
    bpy.context.view_layer.update()
    R = np.array(Matrix(ob.matrix_world).to_3x3(), dtype=np.float64)
    t, n, _ = decode(pixels_of(source))
    coverage_ok = np.zeros((size, size), bool)
    mask, *_ = blender_frames_at_texels(ob, size, size)
    # texels well inside the islands: the 3 x 3 neighbourhood inside too (Cycles' own rasterization
    # decides the edge texels differently)
    inner = mask.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            inner &= np.roll(np.roll(mask, dy, 0), dx, 1)
    coverage_ok[inner] = True
    assert coverage_ok.sum() > 0.5 * size * size
    for output, want in (("Normal", n @ R.T), ("Tangent", t @ R.T)):
        baked = _emit_bake(ob, source, output, size)
        got = 2.0 * baked[..., :3].astype(np.float64) - 1.0
        err = np.abs(got[coverage_ok] - want[coverage_ok]).max()
        assert err < 2e-3, (output, err)
        # the test can fail: the unrotated vectors are far off
        assert np.abs(got[coverage_ok] - (n if output == "Normal" else t)[coverage_ok]).max() > 0.3


def test_principled_bsdf_takes_the_decoded_normal_and_tangent(scene):
    ob = add_sphere(scene)
    bake(ob, width=16, height=16)
    select_only(ob)
    result, out = operator_reports(bpy.ops.object.rotkit_orientation_material, image="Sphere_orientation_object_rgba8")
    assert result == {"FINISHED"}, out
    nt = ob.data.materials[0].node_tree
    bsdf = next(n for n in nt.nodes if n.type == "BSDF_PRINCIPLED")
    group = next(n for n in nt.nodes if n.type == "GROUP")
    linked = {(lk.from_node.name, lk.from_socket.name, lk.to_socket.name) for lk in nt.links if lk.to_node == bsdf}
    assert (group.name, "Normal", "Normal") in linked and (group.name, "Tangent", "Tangent") in linked
    assert bsdf.inputs["Anisotropic"].default_value > 0.5


def test_tangent_space_group_matches_the_object_space_bake(scene):
    """A tangent-space map (frames relative to the mesh's own, from a normal map) decoded by the
    tangent-space group in Cycles, against the numpy decode of the object-space map baked from the
    same normal map, turned to world space."""
    size = 64
    ob = add_sphere(scene, segments=32, rings=16)
    nmap = bpy.data.images.new("bumps", size, size, float_buffer=True)
    v, u = np.mgrid[0:size, 0:size] + 0.5
    m = np.stack([0.35 * np.sin(6 * np.pi * u / size), 0.35 * np.cos(4 * np.pi * v / size), np.ones_like(u)], -1)
    m /= np.linalg.norm(m, axis=-1, keepdims=True)
    nmap.pixels.foreach_set(np.concatenate([0.5 * m + 0.5, np.ones((size, size, 1))], -1).astype(np.float32).ravel())
    for space in ("OBJECT", "TANGENT"):
        result, out = bake(ob, width=size, height=size, margin=4, texel="FLOAT", space=space, normal_map="bumps")
        assert result == {"FINISHED"}, out
    rot = Quaternion((0.3, -0.5, 0.8), 0.9)
    ob.rotation_mode = "QUATERNION"
    ob.rotation_quaternion = rot
    bpy.context.view_layer.update()
    R = np.array(Matrix(ob.matrix_world).to_3x3(), dtype=np.float64)
    t, n, _ = decode(pixels_of(bpy.data.images["Sphere_orientation_object_float"]))
    mask, *_ = blender_frames_at_texels(ob, size, size)
    inner = mask.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            inner &= np.roll(np.roll(mask, dy, 0), dx, 1)
    source = bpy.data.images["Sphere_orientation_tangent_float"]
    for output, want in (("Normal", n @ R.T), ("Tangent", t @ R.T)):
        got = 2.0 * _emit_bake(ob, source, output, size, tangent_space=True)[..., :3].astype(np.float64) - 1.0
        err = np.abs(got[inner] - want[inner]).max()
        # Cycles' Normal Map node takes its own interpolated tangent, not made perpendicular to the
        # normal as the bake's basis is: 1.7e-3 (N) and 5.6e-3 (T) here on a 32 x 16 sphere.
        assert err < 1e-2, (output, err)
        assert np.abs(got[inner] - (n if output == "Normal" else t)[inner]).max() > 0.3  # unrotated: far off


def test_material_for_a_tangent_space_map_uses_the_tangent_space_group(scene):
    ob = add_sphere(scene)
    bake(ob, width=16, height=16, space="TANGENT")
    select_only(ob)
    result, out = operator_reports(bpy.ops.object.rotkit_orientation_material,
                                   image="Sphere_orientation_tangent_rgba8")
    assert result == {"FINISHED"}, out
    group = next(n for n in ob.data.materials[0].node_tree.nodes if n.type == "GROUP")
    assert group.node_tree.name.startswith("Orientation Map (Tangent Space)")
    maps = [n for n in group.node_tree.nodes if n.type == "NORMAL_MAP"]
    assert len(maps) == 2 and all(n.space == "TANGENT" and n.uv_map == "UVMap" for n in maps)
    # a mesh without that UV map is refused, and keeps its material
    ob.data.uv_layers.active.name = "Other"
    before = ob.data.materials[0]
    result, out = operator_reports(bpy.ops.object.rotkit_orientation_material,
                                   image="Sphere_orientation_tangent_rgba8")
    assert "does not have" in out and ob.data.materials[0] == before


@pytest.mark.parametrize("name", ["duck", "torus_textured"])
def test_imported_meshes_bake_to_blenders_frames(scene, name):
    """pybullet_data's textured OBJ meshes through Blender's OBJ importer (their own UV layouts and
    normals): the texels decode to Blender's frames at the texel centres, within RGBA8's bound."""
    from conftest import realdata

    bpy.ops.wm.obj_import(filepath=str(realdata("meshes", f"{name}.obj")))
    ob = bpy.context.selected_objects[0]
    result, out = bake(ob, width=64, height=64, margin=2, texel="RGBA8")
    assert result == {"FINISHED"}, out
    image = bpy.data.images[f"{ob.name}_orientation_object_rgba8"]
    mask, T, N, S = blender_frames_at_texels(ob, 64, 64)
    assert mask.sum() > 200
    t, n, s = decode(pixels_of(image))
    ang_n = np.arctan2(np.linalg.norm(np.cross(n[mask], N[mask]), axis=1), (n[mask] * N[mask]).sum(1))
    ang_t = np.arctan2(np.linalg.norm(np.cross(t[mask], T[mask]), axis=1), (t[mask] * T[mask]).sum(1))
    assert ang_n.max() < 0.0158 and ang_t.max() < 0.0158, (ang_n.max(), ang_t.max())
    np.testing.assert_array_equal(s[mask], S[mask])
