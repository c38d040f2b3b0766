"""The Blender half of scripts/bench_qtangent.py, run in a child bpy process with the built extension
installed into a temporary user directory (argv: zip, corners, peer corners, repeat, JSON out path).

On one mesh of about --corners face corners (a wavy grid of quads, UVs mirrored on half of it):
reading Blender's tangents (calc_tangents + foreach_get of tangent, bitangent_sign, normal),
rotkit.qtangent_encode of what was read, a mathutils loop doing the same encoding, and the Store
Tangent Frames as Quaternions operator end to end. Then the error table through the attribute and
through Blender's bundled glTF exporter for each precision, on a UV sphere with mirrored islands.
"""

import contextlib
import io
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import bpy
import numpy as np

BLENDER = bpy.app.version_string  # bpy is imported first: addon_utils, bmesh and mathutils come with it
import addon_utils  # noqa: E402
import bmesh  # noqa: E402
import mathutils  # noqa: E402

zip_path, n_corners, peer_n, repeat, out_path = sys.argv[-5:]
n_corners, peer_n, repeat = int(n_corners), int(peer_n), int(repeat)
with contextlib.redirect_stdout(io.StringIO()):
    bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
import rotkit  # noqa: E402  (the extension's wheel, installed just now)

BIAS = rotkit.QTANGENT_BIAS


def best(fn, k=repeat):
    times, out = [], None
    for _ in range(k):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def wavy_grid(side):
    """side x side quads, z a wave, UVs the grid's (u mirrored where x < 0: left-handed frames)."""
    g = np.linspace(-1.0, 1.0, side + 1)
    x, y = np.meshgrid(g, g, indexing="ij")
    z = 0.1 * np.sin(4 * x) * np.cos(3 * y)
    verts = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(side), np.arange(side), indexing="ij")
    a = (i * (side + 1) + j).ravel()
    quads = np.stack([a, a + side + 1, a + side + 2, a + 1], axis=1)
    me = bpy.data.meshes.new("Grid")
    me.vertices.add(len(verts))
    me.vertices.foreach_set("co", verts.astype(np.float32).ravel())
    me.loops.add(quads.size)
    me.loops.foreach_set("vertex_index", quads.astype(np.int32).ravel())
    me.polygons.add(len(quads))
    me.polygons.foreach_set("loop_start", np.arange(0, quads.size, 4, dtype=np.int32))
    me.update(calc_edges=True)
    uv = (verts[quads.ravel(), :2] + 1) / 2
    left = verts[quads.ravel(), 0] < 0
    uv[left, 0] = 1.0 - uv[left, 0]
    me.uv_layers.new(name="UVMap").uv.foreach_set("vector", uv.astype(np.float32).ravel())
    ob = bpy.data.objects.new("Grid", me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def read_tangents(me):
    me.calc_tangents()
    n = len(me.loops)
    t = np.empty(n * 3, np.float32)
    s = np.empty(n, np.float32)
    nn = np.empty(n * 3, np.float32)
    me.loops.foreach_get("tangent", t)
    me.loops.foreach_get("bitangent_sign", s)
    me.loops.foreach_get("normal", nn)
    me.free_tangents()
    return t.reshape(-1, 3), nn.reshape(-1, 3), s


def mathutils_loop(tangents, normals, signs):
    Vector, Matrix = mathutils.Vector, mathutils.Matrix
    out = []
    for t, n, s in zip(tangents.tolist(), normals.tolist(), signs.tolist(), strict=True):
        N = Vector(n).normalized()
        T = Vector(t)
        T = (T - N * N.dot(T)).normalized()
        q = Matrix((T, N.cross(T), N)).transposed().to_quaternion()
        if q.w < 0:
            q.negate()
        if q.w < BIAS:
            k = math.sqrt((1 - BIAS * BIAS) / (q.x * q.x + q.y * q.y + q.z * q.z))
            q = mathutils.Quaternion((BIAS, q.x * k, q.y * k, q.z * k))
        if s < 0:
            q.negate()
        out.append(tuple(q))
    return np.array(out)


def speed():
    bpy.ops.wm.read_homefile(use_empty=True)
    ob = wavy_grid(max(1, round(math.sqrt(n_corners / 4))))
    me = ob.data
    bpy.context.view_layer.objects.active = ob
    ob.select_set(True)
    read_s, (t, n, s) = best(lambda: read_tangents(me))
    enc_s, q = best(lambda: rotkit.qtangent_encode(t, n, s))
    m = min(peer_n, len(s))
    peer_s, q_peer = best(lambda: mathutils_loop(t[:m], n[:m], s[:m]), 1)
    peer_scaled = peer_s * len(s) / m
    store_runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):
            result = bpy.ops.object.rotkit_store_qtangents()
        store_runs.append(time.perf_counter() - t0)
        assert result == {"FINISHED"}, result
    store_s = min(store_runs)
    return {
        "corners": len(s), "mirrored_corners": int((s < 0).sum()),
        "read_blender_tangents_s": round(read_s, 4), "rotkit_qtangent_encode_s": round(enc_s, 4),
        f"mathutils_loop_s (scaled from {m} corners)": round(peer_scaled, 3),
        "store_operator_s": round(store_s, 4),
        "encode_vs_mathutils_speedup": round(peer_scaled / enc_s, 1),
        "encode_over_read": round(enc_s / read_s, 3),
        "store_operator_over_read": round(store_s / read_s, 2),
        "targets": "encode >= 50x the mathutils loop; encode within 3x of the read (encode_over_read <= 3)",
        "max_abs_diff_vs_mathutils": float(np.abs(q[:m] - q_peer).max()),
    }


GLTF_TYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
GLTF_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def accessor(doc, binaries, index):
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = np.dtype(GLTF_TYPES[acc["componentType"]])
    k = GLTF_SIZES[acc["type"]]
    stride = view.get("byteStride", dtype.itemsize * k)
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    raw = np.frombuffer(binaries[view["buffer"]], np.uint8)
    rows = raw[start:start + stride * (acc["count"] - 1) + dtype.itemsize * k]
    return np.lib.stride_tricks.as_strided(rows, (acc["count"], k * dtype.itemsize), (stride, 1)) \
        .copy().view(dtype).reshape(acc["count"], k).astype(np.float64)


def angles(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("ij,ij->i", a, b))


def frames_of(q):
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    t = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], axis=1)
    n = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)
    return t, n, np.where(w < 0, -1.0, 1.0)


def yup_to_blender(v):
    return np.stack([v[:, 0], -v[:, 2], v[:, 1]], axis=1)


def errors_through_gltf():
    addon_utils.enable("io_scene_gltf2", default_set=True)
    rows = []
    for precision in ("FLOAT", "INT16", "RGBA8", "SMALLEST3"):
        bpy.ops.wm.read_homefile(use_empty=True)
        me = bpy.data.meshes.new("Sphere")
        bm = bmesh.new()
        bm.loops.layers.uv.new("UVMap")
        bmesh.ops.create_uvsphere(bm, u_segments=64, v_segments=32, radius=1.0, calc_uvs=True)
        bm.to_mesh(me)
        bm.free()
        me.shade_smooth()
        uv = me.uv_layers.active.data
        for poly in me.polygons:
            if poly.center.x < 0:
                for li in poly.loop_indices:
                    uv[li].uv.x = 1.0 - uv[li].uv.x
        ob = bpy.data.objects.new("Sphere", me)
        bpy.context.scene.collection.objects.link(ob)
        bpy.context.view_layer.objects.active = ob
        ob.select_set(True)
        with contextlib.redirect_stdout(io.StringIO()):
            assert bpy.ops.object.rotkit_store_qtangents(precision=precision) == {"FINISHED"}
        attr = me.attributes["_QTANGENT"]
        kind = attr.data_type
        flat = np.empty(len(me.loops) * 4, np.float32)
        attr.data.foreach_get("value" if kind == "QUATERNION" else "color", flat)
        stored = flat.reshape(-1, 4)
        qt, qn, qs = frames_of(stored.astype(np.float64))
        t, n, s = (a.astype(np.float64) for a in read_tangents(me))
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        t -= np.einsum("ij,ij->i", t, n)[:, None] * n
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "s.gltf"
            with contextlib.redirect_stdout(io.StringIO()):
                bpy.ops.export_scene.gltf(filepath=str(path), export_format="GLTF_SEPARATE", use_selection=True,
                                          export_attributes=True, export_tangents=True, export_materials="NONE")
            doc = json.loads(path.read_text())
            binaries = [(path.parent / b["uri"]).read_bytes() for b in doc["buffers"]]
        a = doc["meshes"][0]["primitives"][0]["attributes"]
        gq = accessor(doc, binaries, a["_QTANGENT"])
        bit_exact = {r.tobytes() for r in gq.astype(np.float32)} == {r.tobytes() for r in stored}
        gt, gn, gs = frames_of(gq)
        tan4 = accessor(doc, binaries, a["TANGENT"])
        nrm = yup_to_blender(accessor(doc, binaries, a["NORMAL"]))
        tan = yup_to_blender(tan4[:, :3])
        tan -= np.einsum("ij,ij->i", tan, nrm)[:, None] * nrm  # the exporter rounds both to 4 decimals
        rows.append({
            "precision": precision, "attribute_type": kind, "corners": len(s), "gltf_vertices": len(gs),
            "attribute_worst_T_rad": float(angles(qt, t).max()), "attribute_worst_N_rad": float(angles(qn, n).max()),
            "attribute_handedness_kept": bool(np.array_equal(qs, s)),
            "gltf_attribute_bit_exact": bit_exact,
            "gltf_worst_T_rad_vs_exporter_TANGENT": float(angles(gt, tan).max()),
            "gltf_worst_N_rad_vs_exporter_NORMAL": float(angles(gn, nrm).max()),
            "gltf_handedness_kept": bool(np.array_equal(gs, np.sign(tan4[:, 3]))),
        })
    return rows


result = {"blender": bpy.app.version_string, "speed": speed(), "through_attribute_and_gltf": errors_through_gltf()}
Path(out_path).write_text(json.dumps(result))
sys.stdout.flush()
import os  # noqa: E402

os._exit(0)
