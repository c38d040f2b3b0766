"""The batch tool on production-like data (issue 19, items 8-11): real scripts/batch processes on
files from build/realdata (a generated Rigify human, pybullet_data meshes) and files cut short."""

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT

REAL = ROOT / "build" / "realdata"


@pytest.fixture(scope="module")
def batch_env(tmp_path_factory):
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp_path_factory.mktemp("batch-user")))
    env.pop("BLENDER_USER_RESOURCES", None)
    return env


def batch(env, *args, timeout=300):
    return subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=timeout)


def log_entries(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "rotkit-batch.jsonl").read_text().splitlines()]


def test_truncated_and_foreign_files_are_named_so_in_full_on_the_console_and_in_the_log(batch_env, tmp_path,
                                                                                        rigify_human):
    # A long folder name: the failure lines are long, and must still reach the console whole.
    inputs = tmp_path / ("production_assets_" * 8) / "characters"
    inputs.mkdir(parents=True)
    data = rigify_human.read_bytes()
    (inputs / "rig_cut.blend").write_bytes(data[: len(data) // 2])  # a copy cut short
    (inputs / "notes.blend").write_text("not a blend file, only named like one\n")
    r = batch(batch_env, "report", inputs, "-o", tmp_path / "out")
    assert r.returncode == 1, r.stdout + r.stderr
    log = {Path(e["input"]).name: e for e in log_entries(tmp_path / "out")}
    cut, notes = log["rig_cut.blend"]["error"], log["notes.blend"]["error"]
    assert cut.startswith("cannot open: truncated") and cut.endswith("(Blender: Missing DNA block)"), cut
    assert notes.startswith("cannot open: not a .blend file") and \
        notes.endswith("(Blender: File format is not supported)"), notes
    # The log keeps Blender's message whole, with the path it names.
    assert "Missing DNA block" in log["rig_cut.blend"]["detail"]
    assert str(inputs / "rig_cut.blend") in log["rig_cut.blend"]["detail"]
    for name, error in (("rig_cut.blend", cut), ("notes.blend", notes)):
        assert f"FAILED {name}: {error}\n" in r.stdout  # the summary line, whole
        assert f"{name}  " in r.stderr and f"FAILED: {error}\n" in r.stderr  # the progress line, whole


@pytest.fixture(scope="module")
def three_files(tmp_path_factory):
    import bpy

    folder = tmp_path_factory.mktemp("three")
    bpy.ops.wm.read_homefile(use_empty=True)
    for i in range(3):
        bpy.ops.wm.save_as_mainfile(filepath=str(folder / f"f{i}.blend"), copy=True)
    return folder


STOPS = [(0.1, signal.SIGINT, 130, "Ctrl-C"), (0.2, signal.SIGTERM, 143, "SIGTERM"),
         (0.3, signal.SIGHUP, 129, "SIGHUP"), (0.45, signal.SIGINT, 130, "Ctrl-C"),
         (0.6, signal.SIGTERM, 143, "SIGTERM"), (0.7, signal.SIGINT, 130, "Ctrl-C"),
         (0.8, signal.SIGHUP, 129, "SIGHUP"), (1.0, signal.SIGINT, 130, "Ctrl-C"),
         (1.2, signal.SIGTERM, 143, "SIGTERM")]


# A signal this test run ignores, the tool inherits ignored (test_batch.py's stop_case): skipped then.
STOPS = [pytest.param(*s, id=f"{s[0]}s-{s[3]}", marks=pytest.mark.skipif(
    signal.getsignal(s[1]) is signal.SIG_IGN, reason=f"{s[1].name} is ignored in this test run")) for s in STOPS]


@pytest.mark.parametrize("delay, sig, code, reason", STOPS)
def test_a_stop_while_the_tool_starts_gives_its_exit_code_a_summary_and_a_log_line_per_file(
        three_files, batch_env, tmp_path, delay, sig, code, reason):
    out = tmp_path / "out"
    t0 = time.monotonic()
    proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", str(three_files), "-o", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
    time.sleep(max(0.0, delay - (time.monotonic() - t0)))
    proc.send_signal(sig)  # the batch's own process, while it imports bpy and enables the extension
    sent = time.monotonic() - t0
    stdout, stderr = proc.communicate(timeout=120)
    assert "Traceback" not in stderr and "Segmentation" not in stderr, stderr
    summary = json.loads((out / "summary-report.json").read_text())
    if delay >= 1.0 and summary["interrupted"] is None:
        # A fast start (bpy 5.3 warm: the three files done in about 1 s): the stop came after the
        # summary was written. It changes nothing then: the run's own exit code, every file done
        # (it once ended the process with 143 during Blender's teardown).
        assert proc.returncode == 0 and summary["ok"] == 3, (sent, proc.returncode, summary, stderr)
        assert "INTERRUPTED" not in stdout, stdout
        return
    assert proc.returncode == code, (sent, stdout, stderr)
    assert summary["interrupted"]["reason"] == reason and summary["files"] == 3, summary
    assert f"INTERRUPTED ({reason})" in stdout, stdout
    run = [e for e in log_entries(out) if e["run"] == summary["run"]]
    # Every input has a line: those the stop came before say not_started (none ran at 0.1-0.8 s).
    assert sorted(e["input"] for e in run) == sorted(str(p) for p in three_files.glob("*.blend")), run
    assert {e["status"] for e in run} <= {"not_started", "ok", "interrupted"}, run
    never = [e["input"] for e in run if e["status"] == "not_started"]
    assert sorted(never) == summary["interrupted"]["not_started_files"]
    assert len(never) == summary["interrupted"]["not_started"]


@pytest.mark.skipif(signal.getsignal(signal.SIGTERM) is signal.SIG_IGN, reason="SIGTERM is ignored in this test run")
def test_a_stop_as_the_run_ends_is_either_a_stop_or_nothing_and_never_half_of_each(three_files, batch_env, tmp_path):
    """SIGTERM sent at moments around the end of a run (its own length measured first): the run
    either stopped (143, the summary says interrupted, and names every file) or finished (0, every
    file done); never a finished run's exit 143, nor a run without a summary. Both happened: a stop
    while the workers were being shut down skipped the summary and said "nothing was written", and
    one during Blender's teardown ended the process with 143 after the summary said done."""
    def run(delay=None):
        out = tmp_path / f"out-{delay}"
        shutil.rmtree(out, ignore_errors=True)
        t0 = time.monotonic()
        proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", str(three_files), "-o", str(out)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
        if delay is not None:
            time.sleep(max(0.0, delay - (time.monotonic() - t0)))
            proc.send_signal(signal.SIGTERM)
        stdout, stderr = proc.communicate(timeout=120)
        return time.monotonic() - t0, proc.returncode, out, stdout, stderr

    length, code, *_ = run()
    assert code == 0
    for frac in (0.8, 0.86, 0.9, 0.94, 0.97, 1.0, 0.92, 0.99):
        _, code, out, stdout, stderr = run(frac * length)
        assert "Traceback" not in stderr and "nothing was written" not in stderr, (frac, stderr)
        summary = json.loads((out / "summary-report.json").read_text())
        assert summary["files"] == 3, summary
        if summary["interrupted"] is None:
            assert code == 0 and summary["ok"] == 3 and "INTERRUPTED" not in stdout, (frac, code, summary)
        else:
            assert code == 143 and summary["interrupted"]["reason"] == "SIGTERM", (frac, code, summary)
            assert "INTERRUPTED (SIGTERM)" in stdout, stdout


def _rig_with_props(path: Path, rig_file: Path):
    """The Rigify human (220 WGT-* widget meshes without faces, in the excluded, unrendered collection
    WGTS_rig) with a 2 m cube prop in the scene and a closed helper cube in a collection hidden for render."""
    import bpy

    bpy.ops.wm.open_mainfile(filepath=str(rig_file), load_ui=False)
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(1.0, 2.0, 3.0))
    bpy.context.active_object.name = "Prop"
    helpers = bpy.data.collections.new("Helpers")
    bpy.context.scene.collection.children.link(helpers)
    helpers.hide_render = True
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    helper = bpy.context.active_object
    helper.name = "Helper"
    for c in list(helper.users_collection):
        c.objects.unlink(helper)
    helpers.objects.link(helper)
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    widgets = sorted(o.name for o in bpy.data.objects if o.type == "MESH" and not o.data.polygons)
    bpy.ops.wm.read_homefile(use_empty=True)
    return widgets


def test_inertia_on_a_rigify_file_skips_widget_meshes_and_optionally_hidden_helpers(batch_env, tmp_path,
                                                                                     rigify_human):
    src = tmp_path / "in" / "rig_props.blend"
    src.parent.mkdir()
    widgets = _rig_with_props(src, rigify_human)
    assert len(widgets) > 100 and all(w.startswith("WGT-") for w in widgets)  # (220 in 4.5's Rigify)
    r = batch(batch_env, "inertia", src, "-o", tmp_path / "all")
    assert r.returncode == 0, r.stdout + r.stderr
    result = json.loads((tmp_path / "all" / "rig_props.blend.inertia.json").read_text())["result"]
    assert result["errors"] == {}, list(result["errors"].items())[:3]  # no widget is a failure
    assert sorted(result["skipped_no_faces"]) == widgets and result["skipped_hidden"] == []
    assert set(result["objects"]) == {"Prop", "Helper"}
    assert abs(result["objects"]["Prop"]["mass"] - 8000.0) < 1e-9 and result["objects"]["Helper"]["mass"] == 1000.0
    assert f"skipped {len(widgets)} mesh(es) without faces" in r.stdout and "not computed" not in r.stdout
    csv_text = (tmp_path / "all" / "rig_props.blend.inertia.csv").read_text()
    assert "WGT-" not in csv_text  # no failure rows for them

    r = batch(batch_env, "inertia", src, "-o", tmp_path / "rendered", "--skip-hidden")
    assert r.returncode == 0, r.stdout + r.stderr
    result = json.loads((tmp_path / "rendered" / "rig_props.blend.inertia.json").read_text())["result"]
    assert set(result["objects"]) == {"Prop"} and result["errors"] == {}
    assert sorted(result["skipped_hidden"]) == sorted([*widgets, "Helper"])  # WGTS_rig is excluded, unrendered
    assert f"skipped {len(widgets) + 1} mesh(es) not rendered" in r.stdout


def _duck_and_crate(path: Path, unit_scale: float):
    """duck_vhacd.obj's 5 pieces (Blender's OBJ importer, each piece with its own object transform) and
    a 2-unit cube 'Crate', rotated and moved, in a scene of the given unit scale."""
    import bpy
    from test_inertia_pipeline import import_pieces

    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.unit_settings.scale_length = unit_scale
    pieces = import_pieces(REAL / "meshes" / "duck_vhacd.obj")
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(4, 1, 0), rotation=(0.5, 0.1, 0.9))
    bpy.context.active_object.name = "Crate"
    crate = np.array([tuple(bpy.context.active_object.matrix_world @ v.co)
                      for v in bpy.context.active_object.data.vertices])
    names = [p.name for p in pieces]
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    return names, crate


def test_inertia_exports_state_frame_and_units_and_one_body_matches_mujoco(batch_env, tmp_path):
    import csv
    import xml.etree.ElementTree as ET

    import trimesh
    from test_inertia_pipeline import mujoco_body, split_obj

    src = tmp_path / "in" / "duck.blend"
    src.parent.mkdir()
    names, crate = _duck_and_crate(src, 0.01)
    r = batch(batch_env, "inertia", src, "-o", tmp_path / "each", "--urdf", "--mjcf")
    assert r.returncode == 0, r.stdout + r.stderr
    out = tmp_path / "each"
    d = json.loads((out / "duck.blend.inertia.json").read_text())["result"]["objects"]["Crate"]
    assert d["frame"] == "world" and d["object_frame"]["frame"].startswith("object 'Crate'")
    u = d["units"]
    assert u["metres_per_unit"] == pytest.approx(0.01, rel=1e-7) and u["density_si"] == pytest.approx(1e9, rel=1e-6)
    si = trimesh.convex.convex_hull(crate * 0.01)  # the crate in metres, at the stated SI density
    si.density = u["density_si"]
    assert d["mass"] == pytest.approx(si.mass, rel=1e-6)
    assert np.allclose(np.array(d["inertia"]) * u["to_si"]["inertia"], si.moment_inertia, rtol=1e-5,
                       atol=1e-6 * np.abs(si.moment_inertia).max())
    with (out / "duck.blend.inertia.csv").open() as f:
        row = next(r for r in csv.DictReader(f) if r["object"] == "Crate")
    assert row["frame"] == "world" and float(row["metres_per_unit"]) == pytest.approx(0.01, rel=1e-7)
    for ext in ("urdf", "xml"):
        text = (out / f"duck.blend.inertia.{ext}").read_text()
        said = " ".join(part.split("-->")[0] for part in text.split("<!--")[1:])
        assert "Crate: frame object 'Crate'" in said and "1 unit = 0.01 m" in said, said
        ET.fromstring(text)

    # The five pieces as one body: MuJoCo's body of the five meshes; its <inertial> in the world frame.
    r = batch(batch_env, "inertia", src, "-o", tmp_path / "body", "--one-body", "Duck", "--objects",
              ",".join(names), "--mjcf")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads((tmp_path / "body" / "duck.blend.inertia.json").read_text())["result"]
    assert list(rec["objects"]) == ["Duck"] and rec["body"]["pieces"] == names and rec["errors"] == {}
    body = rec["objects"]["Duck"]
    mass, com, moments = mujoco_body(split_obj(REAL / "meshes" / "duck_vhacd.obj", tmp_path))
    assert abs(body["mass"] - mass) < 2e-6 * mass, (body["mass"], mass)
    assert np.allclose(body["principal_moments"], moments, rtol=5e-6)
    assert body["frame"] == "world" and body["object_frame"]["frame"] == "world"
    mj = ET.parse(tmp_path / "body" / "duck.blend.inertia.xml").getroot().find("worldbody/body/inertial")
    assert np.allclose([float(x) for x in mj.get("pos").split()], com, atol=2e-6)
    assert "Duck: frame world" in (tmp_path / "body" / "duck.blend.inertia.xml").read_text()
    assert "one body Duck of 5 object(s)" in r.stdout
