"""The batch tool on production-like data (issue 19, items 8-11): real scripts/batch processes on
files from build/realdata (a generated Rigify human, pybullet_data meshes) and files cut short."""

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from conftest import ROOT

REAL = ROOT / "build" / "realdata"
RIG = REAL / "rigify_human.blend"
needs_real = pytest.mark.skipif(not RIG.is_file(), reason="build/realdata: run scripts/fetch_data.py")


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


@needs_real
def test_truncated_and_foreign_files_are_named_so_in_full_on_the_console_and_in_the_log(batch_env, tmp_path):
    # A long folder name: the failure lines are long, and must still reach the console whole.
    inputs = tmp_path / ("production_assets_" * 8) / "characters"
    inputs.mkdir(parents=True)
    data = RIG.read_bytes()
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


@pytest.mark.parametrize("delay, sig, code, reason", STOPS, ids=[f"{d}s-{r}" for d, _, _, r in STOPS])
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
    assert proc.returncode == code, (sent, stdout, stderr)
    assert "Traceback" not in stderr and "Segmentation" not in stderr, stderr
    summary = json.loads((out / "summary-report.json").read_text())
    assert summary["interrupted"]["reason"] == reason and summary["files"] == 3, summary
    assert f"INTERRUPTED ({reason})" in stdout, stdout
    run = [e for e in log_entries(out) if e["run"] == summary["run"]]
    # Every input has a line: those the stop came before say not_started (none ran at 0.1-0.8 s).
    assert sorted(e["input"] for e in run) == sorted(str(p) for p in three_files.glob("*.blend")), run
    assert {e["status"] for e in run} <= {"not_started", "ok", "interrupted"}, run
    never = [e["input"] for e in run if e["status"] == "not_started"]
    assert sorted(never) == summary["interrupted"]["not_started_files"]
    assert len(never) == summary["interrupted"]["not_started"]

