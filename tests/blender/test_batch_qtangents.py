"""The batch tool's `qtangents` subcommand end to end: real scripts/batch processes on files
written here; the stored attribute read back from the written .blend files and checked against
Blender's own tangents (mathutils, per loop) in this process."""

import json
import os
import subprocess
from pathlib import Path

import bmesh
import bpy
import numpy as np
import pytest
from conftest import ROOT


@pytest.fixture(scope="module")
def batch_env(tmp_path_factory):
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp_path_factory.mktemp("batch-user")))
    env.pop("BLENDER_USER_RESOURCES", None)
    return env


def batch(env, *args, timeout=300):
    return subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=timeout)


def add_mesh(name, build):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    build(bm)
    bm.to_mesh(mesh)
    bm.free()
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def sphere(bm):
    bm.loops.layers.uv.new("UVMap")
    bmesh.ops.create_uvsphere(bm, u_segments=12, v_segments=6, radius=1.0, calc_uvs=True)


def cube_uv(bm):
    bm.loops.layers.uv.new("UVMap")
    bmesh.ops.create_cube(bm, size=1.0, calc_uvs=True)


def ngon(bm):
    bm.loops.layers.uv.new("UVMap")
    bmesh.ops.create_circle(bm, cap_ends=True, segments=7, calc_uvs=True)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("qt-inputs")
    bpy.ops.wm.read_homefile(use_empty=True)
    s = add_mesh("Sphere", sphere)
    uv = s.data.uv_layers.active.data
    for poly in s.data.polygons:  # mirrored island: left-handed frames
        if poly.center.x < 0:
            for li in poly.loop_indices:
                uv[li].uv.x = 1.0 - uv[li].uv.x
    add_mesh("Box", cube_uv)
    add_mesh("Helper", lambda bm: bmesh.ops.create_cube(bm, size=0.2))  # no UV map: skipped, listed
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / "props.blend"), check_existing=False)
    bpy.ops.wm.read_homefile(use_empty=True)
    add_mesh("Cube", cube_uv)
    add_mesh("Disc", ngon)
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / "ngon.blend"), check_existing=False)
    bpy.ops.wm.read_homefile(use_empty=True)
    return folder


def frames(mesh):
    mesh.calc_tangents()
    t = np.array([tuple(lp.tangent) for lp in mesh.loops])
    n = np.array([tuple(lp.normal) for lp in mesh.loops])
    s = np.array([lp.bitangent_sign for lp in mesh.loops])
    mesh.free_tangents()
    t -= np.einsum("ij,ij->i", t, n)[:, None] * n
    return t / np.linalg.norm(t, axis=1, keepdims=True), n, s


def decoded(mesh):
    attr = mesh.attributes["_QTANGENT"]
    flat = np.empty(len(mesh.loops) * 4, np.float32)
    attr.data.foreach_get("value" if attr.data_type == "QUATERNION" else "color", flat)
    q = flat.reshape(-1, 4).astype(np.float64)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    t = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], axis=1)
    n = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)
    return t, n, np.where(w < 0, -1.0, 1.0)


def worst(a, b):
    return float(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b)).max())


def test_qtangents_over_files_stores_blenders_frames_and_names_what_it_skips(files, batch_env, tmp_path):
    out = tmp_path / "out"
    r = batch(batch_env, "qtangents", files, "--precision", "int16", "-o", out)
    # ngon.blend fails as a whole (Disc has an n-gon): nothing written for it; props.blend is stored.
    assert r.returncode == 1, r.stdout + r.stderr
    assert "2 file(s): 1 done, 0 up to date, 1 failed" in r.stdout, r.stdout
    assert "Disc: the mesh 'Disc' has 1 n-gons" in r.stdout and "--skip-invalid" in r.stdout, r.stdout
    assert not (out / "ngon.blend").exists()
    rec = json.loads((out / "props.blend.qtangents.json").read_text())["result"]
    assert sorted(rec["stored"]) == ["Box", "Sphere"] and rec["skipped_no_uv"] == ["Helper"]
    assert rec["precision"] == "INT16" and "skipped (no UV map): Helper" in r.stdout
    bpy.ops.wm.open_mainfile(filepath=str(out / "props.blend"))
    assert "_QTANGENT" not in bpy.data.objects["Helper"].data.attributes
    for name in ("Sphere", "Box"):
        mesh = bpy.data.objects[name].data
        t, n, s = frames(mesh)
        qt, qn, qs = decoded(mesh)
        assert worst(qt, t) <= 1.24e-4 and worst(qn, n) <= 1.24e-4  # the int16 bound (docs/qtangent.md)
        assert np.array_equal(qs, s)
        assert rec["stored"][name]["corners"] == len(mesh.loops)
        assert rec["stored"][name]["mirrored_corners"] == int((s < 0).sum())
    assert rec["stored"]["Sphere"]["mirrored_corners"] > 0
    # The input is untouched; a second run is up to date.
    bpy.ops.wm.open_mainfile(filepath=str(files / "props.blend"))
    assert "_QTANGENT" not in bpy.data.objects["Sphere"].data.attributes
    again = batch(batch_env, "qtangents", files / "props.blend", "--precision", "int16", "-o", out)
    assert "0 done, 1 up to date" in again.stdout, again.stdout + again.stderr
    bpy.ops.wm.read_homefile(use_empty=True)


def test_skip_invalid_stores_the_others_and_lists_the_reason(files, batch_env, tmp_path):
    out = tmp_path / "out"
    r = batch(batch_env, "qtangents", files / "ngon.blend", "--skip-invalid", "-o", out)
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads((out / "ngon.blend.qtangents.json").read_text())["result"]
    assert list(rec["stored"]) == ["Cube"] and "n-gons" in rec["skipped_invalid"]["Disc"]
    bpy.ops.wm.open_mainfile(filepath=str(out / "ngon.blend"))
    assert "_QTANGENT" in bpy.data.objects["Cube"].data.attributes
    assert "_QTANGENT" not in bpy.data.objects["Disc"].data.attributes
    # Named objects: a missing one is an error naming it; a named mesh without a UV map is invalid, not skipped.
    r = batch(batch_env, "qtangents", files / "props.blend", "--objects", "Sphere,Nope", "-o", tmp_path / "o2")
    assert r.returncode == 1 and "no objects named Nope" not in r.stdout and "no object named Nope" in r.stdout, \
        r.stdout
    r = batch(batch_env, "qtangents", files / "props.blend", "--objects", "Helper", "-o", tmp_path / "o3")
    assert r.returncode == 1 and "Helper: the mesh 'Helper' has no UV map" in r.stdout, r.stdout
    bpy.ops.wm.read_homefile(use_empty=True)


def test_bake_map_packs_each_stored_meshs_orientation_map(files, batch_env, tmp_path):
    """--bake-map: every stored mesh's orientation map in the written .blend (packed, kept without a
    material); its texels decode to Blender's own tangent frames interpolated at the texel centres
    (numpy, test_orientation_map's reference), within RGBA8's bound."""
    from test_orientation_map import blender_frames_at_texels, decode, pixels_of

    out = tmp_path / "out"
    r = batch(batch_env, "qtangents", files / "props.blend", "--bake-map", "--map-size", "48x32", "--map-margin", "2",
              "-o", out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 orientation map(s) baked (48 x 32, rgba8, object space), packed" in r.stdout, r.stdout
    rec = json.loads((out / "props.blend.qtangents.json").read_text())
    assert rec["options"]["bake_map"] == {"width": 48, "height": 32, "space": "OBJECT", "texel": "RGBA8", "margin": 2}
    maps = rec["result"]["maps"]
    assert sorted(maps) == ["Box", "Sphere"]
    bpy.ops.wm.open_mainfile(filepath=str(out / "props.blend"))
    for name in ("Sphere", "Box"):
        image = bpy.data.images[maps[name]["image"]]
        assert image.packed_file is not None and tuple(image.size) == (48, 32)
        assert image["rotkit_orientation_map"] == "qtangent_xyzw_unorm" and image["rotkit_texel"] == "RGBA8"
        mask, T, N, S = blender_frames_at_texels(bpy.data.objects[name], 48, 32)
        assert mask.sum() > 100
        t, n, s = decode(pixels_of(image))
        assert worst(n[mask], N[mask]) < 0.0158 and worst(t[mask], T[mask]) < 0.0158
        assert np.array_equal(s[mask], S[mask])
    # A run without --bake-map is a different job (the options decide the output): not up to date.
    again = batch(batch_env, "qtangents", files / "props.blend", "-o", out)
    assert "1 done" in again.stdout, again.stdout + again.stderr
    # --map-* without --bake-map is a usage error.
    bad = batch(batch_env, "qtangents", files / "props.blend", "--map-texel", "half", "-o", tmp_path / "o4")
    assert bad.returncode == 2 and "--map-texel needs --bake-map" in bad.stdout + bad.stderr, bad.stdout + bad.stderr
    bpy.ops.wm.read_homefile(use_empty=True)


@pytest.mark.parametrize("args", [["--precision", "half"], ["--objects", ","], ["--bake-map", "--map-size", "0"],
                                  ["--bake-map", "--map-size", "2x3x4"], ["--bake-map", "--map-margin", "-1"]])
def test_bad_option_values_are_usage_errors(files, batch_env, tmp_path, args):
    r = batch(batch_env, "qtangents", files, *args, "-o", tmp_path / "out")
    assert r.returncode == 2, r.stdout + r.stderr
    assert not Path(tmp_path / "out").exists() or not list(Path(tmp_path / "out").iterdir())


def test_a_rigify_rig_names_a_few_widgets_in_one_line_and_all_in_the_record(rigify_human, batch_env, tmp_path):
    """A generated Rigify human: hundreds of widget meshes without UV maps, none stored. The summary
    stays one short line (a few named, the rest counted); the record lists every one of them."""
    r = batch(batch_env, "qtangents", rigify_human, "-o", tmp_path / "out")
    assert r.returncode == 0, r.stdout + r.stderr
    line = next(ln for ln in r.stdout.splitlines() if "skipped (no UV map)" in ln)
    assert len(line) < 300 and " more)" in line, line
    rec = json.loads((tmp_path / "out" / f"{rigify_human.name}.qtangents.json").read_text())["result"]
    bpy.ops.wm.open_mainfile(filepath=str(rigify_human))
    no_uv = sorted(ob.name for ob in bpy.data.objects if ob.type == "MESH" and not ob.data.uv_layers)
    assert len(no_uv) > 100 and sorted(rec["skipped_no_uv"]) == no_uv and rec["stored"] == {}
    bpy.ops.wm.read_homefile(use_empty=True)
