"""scripts/batch bake-spin: the baked file's motion (opened and evaluated by Blender) against the DOP853
oracle of test_spin; bad input named, nothing written; usage errors."""

import json
import os
import subprocess

import bpy
import numpy as np
import pytest
from conftest import ROOT
from test_spin import add_t_handle, assert_matches, evaluated, oracle, t_handle_inertia, world_matrix


@pytest.fixture(scope="module")
def batch_env(tmp_path_factory):
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp_path_factory.mktemp("batch-user")))
    env.pop("BLENDER_USER_RESOURCES", None)
    return env


def batch(env, *args):
    return subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args)], capture_output=True, text=True, env=env,
                          timeout=300)


def test_bake_spin_file_matches_the_oracle(scene, batch_env, tmp_path):
    ob = add_t_handle(scene)
    ob.location = (0.0, 1.0, 2.0)
    ob.rotation_euler = (0.2, 0.1, -0.3)
    plane = bpy.data.objects.new("Plane", bpy.data.meshes.new("Plane"))
    plane.data.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0)], [], [(0, 1, 2)])
    scene.collection.objects.link(plane)
    w0 = world_matrix(ob)
    src = tmp_path / "toss.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    r = batch(batch_env, "bake-spin", src, "--objects", "T", "--omega", "6,0,0.3", "--axes", "local",
              "--velocity", "0,0,1", "--frames", "1:49", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads((tmp_path / "out" / "toss.blend.bake-spin.json").read_text())["result"]
    com, inertia = t_handle_inertia()
    assert np.allclose(rec["baked"]["T"]["center_of_mass"], (w0 @ np.r_[com, 1.0])[:3], atol=1e-6)
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "out" / "toss.blend"))
    baked = bpy.data.objects["T"]
    frames = np.arange(1, 50)
    omega = w0[:3, :3] @ np.array([6.0, 0.0, 0.3])
    assert_matches(evaluated(bpy.context.scene, baked, frames),
                   oracle(w0, com, inertia, omega, np.array([0.0, 0.0, 1.0]), (frames - 1) / 24.0))
    # An open mesh: the file fails, naming it, and nothing is written.
    r = batch(batch_env, "bake-spin", src, "--objects", "T,Plane", "--omega", "1,2,3", "-o", tmp_path / "bad")
    assert r.returncode == 1 and "Plane" in r.stdout + r.stderr and "closed mesh" in r.stdout + r.stderr
    assert not (tmp_path / "bad" / "toss.blend").exists()
    # Usage errors.
    r = batch(batch_env, "bake-spin", src, "--objects", "T", "-o", tmp_path / "u")
    assert r.returncode == 2 and "--omega X,Y,Z is needed" in r.stderr
    r = batch(batch_env, "bake-spin", src, "--objects", "T", "--omega", "1,2", "-o", tmp_path / "u")
    assert r.returncode == 2 and "three finite numbers" in r.stderr
