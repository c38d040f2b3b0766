"""The batch tool end to end: real CLI, real worker processes, real files.

The samples are written by scripts/samples.py in this (bpy) process; the batch
runs as `scripts/batch` subprocesses with their own Blender user directory.
"""

import hashlib
import importlib
import json
import mmap
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import bpy
import numpy as np
import pytest
from conftest import MODULE, ROOT, fcurves, relink_from_library, rotation_angle
from mathutils import Euler, Quaternion

sys.path.insert(0, str(ROOT / "scripts"))
import samples  # noqa: E402


@pytest.fixture(scope="module")
def sample_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("samples")
    samples.write_samples(folder)
    bpy.ops.wm.read_homefile(use_empty=True)
    return folder


@pytest.fixture(scope="module")
def batch_env(tmp_path_factory):
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp_path_factory.mktemp("batch-user")))
    env.pop("BLENDER_USER_RESOURCES", None)
    return env


def batch(env, *args, timeout=300):
    return subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=timeout)


def digest(folder: Path) -> dict:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.glob("*.blend"))}


def test_report_over_a_folder_matches_blender_evaluation(sample_dir, batch_env, tmp_path):
    before = digest(sample_dir)
    r = batch(batch_env, "report", sample_dir, "-o", tmp_path / "out", "-j", "2")
    assert r.returncode == 0, r.stderr + r.stdout
    assert "4 file(s): 4 done, 0 up to date, 0 failed" in r.stdout
    assert digest(sample_dir) == before  # inputs untouched
    rec = json.loads((tmp_path / "out" / "objects_euler.blend.report.json").read_text())["result"]
    # Independent check: Blender's own F-curve evaluation of the middle (Y) angle, frame by frame.
    bpy.ops.wm.open_mainfile(filepath=str(sample_dir / "objects_euler.blend"))
    ob = bpy.data.objects["Gimbal"]
    fc = fcurves(ob).find("rotation_euler", index=1)
    frames = [f for f in range(1, 49) if abs(np.cos(fc.evaluate(f))) < np.sin(np.radians(5.0))]
    got = rec["objects"]["Gimbal"]["rotation_animation"]["object"]["gimbal_lock_frames"]
    assert [f for a, b in got for f in range(a, b + 1)] == frames and frames
    assert rec["objects"]["Spinner"]["rotation_animation"]["object"]["gimbal_lock_frames"] == []
    q = json.loads((tmp_path / "out" / "quaternion_keys.blend.report.json").read_text())["result"]
    assert q["objects"]["Flipper"]["rotation_animation"]["object"]["antipodal_key_pairs"] == [[1.0, 24.0], [24.0, 48.0]]
    rb = json.loads((tmp_path / "out" / "rigid_bodies.blend.report.json").read_text())["result"]
    assert rb["open_meshes_with_rigid_body"] == ["Suzanne"]
    arm = json.loads((tmp_path / "out" / "armature.blend.report.json").read_text())["result"]
    assert set(arm["objects"]["Rig"]["rotation_animation"]) == {
        'pose.bones["Bone0"]', 'pose.bones["Bone1"]', 'pose.bones["Bone2"]'}
    log = [json.loads(line) for line in (tmp_path / "out" / "rotkit-batch.jsonl").read_text().splitlines()]
    assert len(log) == 4 and all(e["ok"] for e in log)
    for e in log:  # per-file timing, split into phases (a report writes no .blend: no save)
        assert set(e["phases"]) == {"open", "task", "record"}, e
        assert 0 < sum(e["phases"].values()) <= e["seconds"] + 5e-4, e  # each rounded to 1e-4 s
    for p in (tmp_path / "out").glob("*.json"):  # records are readable like any other file
        assert stat.S_IMODE(p.stat().st_mode) & 0o044 == 0o044, p

    # A second run skips what is up to date; --force redoes it.
    again = batch(batch_env, "report", sample_dir, "-o", tmp_path / "out")
    assert again.returncode == 0 and "0 done, 4 up to date" in again.stdout
    forced = batch(batch_env, "report", sample_dir / "armature.blend", "-o", tmp_path / "out", "--force")
    assert "1 done, 0 up to date" in forced.stdout


def test_a_corrupt_file_is_recorded_and_the_batch_goes_on(sample_dir, batch_env, tmp_path):
    inputs = tmp_path / "in"
    inputs.mkdir()
    (inputs / "good.blend").write_bytes((sample_dir / "quaternion_keys.blend").read_bytes())
    (inputs / "broken.blend").write_bytes(b"BLENDER-v405" + os.urandom(2000))
    before = digest(inputs)
    r = batch(batch_env, "report", inputs, "-o", tmp_path / "out")
    assert r.returncode == 1
    assert "1 done, 0 up to date, 1 failed" in r.stdout and "FAILED broken.blend" in r.stdout
    assert (tmp_path / "out" / "good.blend.report.json").is_file()
    assert not (tmp_path / "out" / "broken.blend.report.json").exists()
    assert digest(inputs) == before
    summary = json.loads((tmp_path / "out" / "summary-report.json").read_text())
    assert summary["failed"] == 1 and str(inputs / "broken.blend") in summary["failures"]


def test_missing_input_and_unwritable_output_are_clear_errors(sample_dir, batch_env, tmp_path):
    # A missing input is a recorded failure; the good input is still processed.
    r = batch(batch_env, "report", tmp_path / "nope*.blend", sample_dir / "armature.blend", "-o", tmp_path / "o1")
    assert r.returncode == 1, r.stdout + r.stderr
    assert "no such file, folder or match" in r.stdout and "1 done" in r.stdout
    (tmp_path / "notes.txt").write_text("hello")
    r = batch(batch_env, "report", tmp_path / "notes.txt", "-o", tmp_path / "o2")
    assert r.returncode == 1 and "not a .blend file" in r.stdout
    (tmp_path / "emptydir").mkdir()
    r = batch(batch_env, "report", tmp_path / "emptydir", "-o", tmp_path / "o3")
    assert r.returncode == 2 and "no .blend files found" in r.stderr
    # No input found at all (a missing path, a glob matching nothing): a usage error, nothing run.
    for missing in (tmp_path / "nothing_here", tmp_path / "emptydir" / "*.blend"):
        r = batch(batch_env, "report", missing, "-o", tmp_path / "o4")
        assert r.returncode == 2, r.stdout + r.stderr
        assert f"no such file, folder or match: {missing}" in r.stderr and not r.stdout
        assert not (tmp_path / "o4" / "summary-report.json").exists()
    for p in (tmp_path / "o1", tmp_path / "o2", tmp_path / "o3"):
        shutil.rmtree(p, ignore_errors=True)
    ro = tmp_path / "readonly"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):  # root ignores permission bits: make the folder a file's child instead
            ro.chmod(0o700)
            blocker = tmp_path / "blocker"
            blocker.write_text("not a folder")
            target = blocker / "out"
        else:
            target = ro / "out"
        r = batch(batch_env, "report", sample_dir / "armature.blend", "-o", target)
        assert r.returncode == 2 and "cannot create the output folder" in r.stderr
        assert not list(tmp_path.rglob("*.report.json"))
    finally:
        ro.chmod(0o700)


def test_a_worker_killed_mid_file_leaves_no_partial_output(sample_dir, batch_env, tmp_path):
    # A timeout far below the time to open a file makes the watchdog kill the worker mid-file.
    r = batch(batch_env, "report", sample_dir, "-o", tmp_path / "out", "--timeout", "0.001")
    assert r.returncode == 1
    assert "worker timed out after 0.001 s while processing this file" in r.stdout
    out = tmp_path / "out"
    leftovers = [p for p in out.rglob("*") if ".rotkit-tmp-" in p.name]
    assert leftovers == []
    for p in out.glob("*.report.json"):
        json.loads(p.read_text())  # whatever exists is complete


def test_the_timeout_counts_the_file_not_the_worker_start(sample_dir, batch_env, tmp_path):
    # Starting a worker (importing bpy, enabling the add-on) takes longer than this; a
    # report on a sample file takes a few milliseconds.
    r = batch(batch_env, "report", sample_dir, "-o", tmp_path / "out", "--timeout", "0.4", "-j", "2")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "4 done, 0 up to date, 0 failed" in r.stdout


def children(pid: int) -> list[int]:
    r = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    return [int(x) for x in r.stdout.split()]


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return not Path(f"/proc/{pid}/stat").read_text().split(") ")[-1].startswith("Z")


def stop_case(sig, *rest):
    """A stop signal's test case, skipped where this test run ignores that signal, so the tool it starts
    inherits it ignored: under `nohup` (SIGHUP: the tool keeps it ignored, as nohup asks; see
    test_under_nohup_*) or run as a shell's background job (SIGINT: scripts/batch, a shell, cannot trap
    a signal ignored when it starts)."""
    return pytest.param(sig, *rest, marks=pytest.mark.skipif(
        signal.getsignal(sig) is signal.SIG_IGN, reason=f"{signal.Signals(sig).name} is ignored in this test run"))


@pytest.mark.parametrize("sig, code, reason", [stop_case(signal.SIGINT, 130, "Ctrl-C"),
                                               stop_case(signal.SIGTERM, 143, "SIGTERM"),
                                               stop_case(signal.SIGHUP, 129, "SIGHUP")])
def test_ctrl_c_sigterm_and_sighup_stop_cleanly(sample_dir, batch_env, tmp_path, sig, code, reason):
    many = tmp_path / "many"
    many.mkdir()
    n = 60  # enough that Ctrl-C lands mid-run even when this machine is busy
    for i in range(n):
        (many / f"f{i:02d}.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    before = digest(many)
    proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", str(many), "-o", str(tmp_path / "out")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
    # Wait for the first finished file, then interrupt.
    first = proc.stderr.readline()
    assert f"1/{n}" in first, first
    workers = children(proc.pid)
    assert workers
    proc.send_signal(sig)  # to the batch process only, as `timeout` and job schedulers do
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, (out, err)
    assert f"interrupted ({reason}): workers stopped" in err
    assert digest(many) == before
    written = list((tmp_path / "out").glob("*.report.json"))
    assert 1 <= len(written) < n
    for p in written:
        json.loads(p.read_text())
    assert not [p for p in (tmp_path / "out").rglob("*") if ".rotkit-tmp-" in p.name]
    # The summary is written and says what was cut short; a file in progress is not a failure.
    summary = json.loads((tmp_path / "out" / "summary-report.json").read_text())
    assert summary["failed"] == 0 and summary["ok"] == len(written)
    stopped = summary["interrupted"]
    assert len(stopped["in_progress"]) + stopped["not_started"] + len(written) == n, summary
    assert summary["files"] == n and stopped["reason"] == reason, summary
    assert f"report: {n} file(s)" in out and f"INTERRUPTED ({reason})" in out
    log = [json.loads(line) for line in (tmp_path / "out" / "rotkit-batch.jsonl").read_text().splitlines()]
    assert all(e["ok"] or e.get("interrupted") for e in log), log
    assert "FAILED" not in out and "INTERRUPTED" in out
    time.sleep(0.2)
    # No worker process of this batch survives the interrupt.
    assert not [pid for pid in workers if alive(pid)]


def test_under_nohup_a_hangup_does_not_stop_the_batch(sample_dir, batch_env, tmp_path):
    """`nohup scripts/batch ...` and then the terminal closes: SIGHUP to the whole process group (the
    wrapper, the tool, its workers) mid-run. The tool keeps SIGHUP ignored, as nohup asked, and
    finishes every file with exit code 0."""
    many = tmp_path / "many"
    many.mkdir()
    n = 8
    for i in range(n):
        (many / f"f{i}.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    proc = subprocess.Popen(["nohup", str(ROOT / "scripts" / "batch"), "report", str(many), "-o",
                             str(tmp_path / "out")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=batch_env, start_new_session=True)
    try:
        first = proc.stderr.readline()
        while first and f"/{n}" not in first:  # nohup's own line first, where it writes one
            first = proc.stderr.readline()
        assert f"1/{n}" in first, first
        os.killpg(proc.pid, signal.SIGHUP)  # as a closing terminal does to its session
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 0, (out, err)
    assert "INTERRUPTED" not in out and "interrupted" not in err, (out, err)
    summary = json.loads((tmp_path / "out" / "summary-report.json").read_text())
    assert summary["ok"] == n and summary["failed"] == 0 and not summary.get("interrupted"), summary
    assert len(list((tmp_path / "out").glob("*.report.json"))) == n


def test_a_stop_while_the_workers_start_is_an_interruption_not_a_failure(sample_dir, batch_env, tmp_path):
    many = tmp_path / "many"
    many.mkdir()
    for i in range(6):
        (many / f"f{i}.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    # A missing input is recorded at once, before any worker is ready: the moment to stop.
    proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", str(many), str(tmp_path / "nope.blend"),
                             "-o", str(tmp_path / "out"), "-j", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
    assert "nope.blend" in proc.stderr.readline()
    time.sleep(0.3)  # the workers are importing bpy
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, (out, err)
    summary = json.loads((tmp_path / "out" / "summary-report.json").read_text())
    assert summary["files"] == 7 and list(summary["failures"]) == [str(tmp_path / "nope.blend")], summary
    assert "could not start" not in out + err


def test_temporaries_of_other_live_runs_are_kept_and_those_of_dead_runs_removed(sample_dir, batch_env, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    live = out / f".x.blend.rotkit-tmp-20260101T000000-{os.getpid()}-abc.blend"  # this test process: alive
    dead_pid = 4_000_000  # above any pid_max: no such process
    dead = out / f".y.blend.rotkit-tmp-20260101T000000-{dead_pid}-abc.blend"
    live.write_bytes(b"partial")
    dead.write_bytes(b"partial")
    r = batch(batch_env, "report", sample_dir / "armature.blend", "-o", out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert live.exists() and not dead.exists()


def test_a_closed_console_stops_the_batch_and_the_summary_says_so(sample_dir, batch_env, tmp_path):
    # `scripts/batch ... 2>&1 | head -1`: the reader goes away after the first line.
    many = tmp_path / "many"
    many.mkdir()
    n = 40
    for i in range(n):
        (many / f"f{i:02d}.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", str(many), "-o", str(tmp_path / "out")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=batch_env)
    assert b"1/" in proc.stderr.readline()
    proc.stderr.close()
    proc.stdout.close()
    assert proc.wait(timeout=120) == 141  # 128 + SIGPIPE, as a tool killed by the closed pipe
    summary = json.loads((tmp_path / "out" / "summary-report.json").read_text())
    stopped = summary["interrupted"]
    assert summary["files"] == n and stopped["reason"] == "the console output was closed", summary
    written = list((tmp_path / "out" / "").glob("*.report.json"))
    assert summary["ok"] == len(written) and len(stopped["in_progress"]) + stopped["not_started"] + len(written) == n
    log = [json.loads(line) for line in (tmp_path / "out" / "rotkit-batch.jsonl").read_text().splitlines()]
    # Every input has a line, those never started too (status not_started).
    assert len(log) == n and sum(e["status"] == "not_started" for e in log) == stopped["not_started"]
    assert not [p for p in (tmp_path / "out").rglob("*") if ".rotkit-tmp-" in p.name]


def test_a_full_disk_is_named_as_such_and_leaves_nothing(sample_dir, batch_env, tmp_path):
    full = tmp_path / "full"
    full.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=700k", "tmpfs", str(full)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip("cannot mount a small tmpfs here (needs root)")
    try:
        r = batch(batch_env, "convert-rotation", sample_dir, "--to", "QUATERNION", "--compress", "none",
                  "-o", full / "out")
        assert r.returncode == 1, r.stdout + r.stderr
        failed = [line for line in r.stdout.splitlines() if "FAILED" in line]
        assert failed and all("no space left on the device" in line for line in failed), r.stdout
        leftovers = [p.name for p in (full / "out").iterdir() if p.suffix == ".blend" or ".rotkit-tmp-" in p.name]
        written = [p.name for p in (full / "out").glob("*.convert-rotation.json")]
        # Every .blend there is complete (a record says it was written), no temporary is left.
        assert sorted(leftovers) == sorted(n.removesuffix(".convert-rotation.json") for n in written), leftovers
    finally:
        subprocess.run(["umount", str(full)], check=True)


def test_broken_links_and_folders_named_blend(sample_dir, batch_env, tmp_path):
    inputs = tmp_path / "in"
    (inputs / "dir.blend").mkdir(parents=True)
    (inputs / "dir.blend" / "inner.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    (inputs / "dangling.blend").symlink_to(tmp_path / "gone.blend")
    r = batch(batch_env, "report", inputs, "-o", tmp_path / "out")
    # The broken link is one failing input; the folder named .blend is searched, not taken as a file.
    assert r.returncode == 1, r.stdout + r.stderr
    assert "2 file(s): 1 done, 0 up to date, 1 failed" in r.stdout, r.stdout
    assert f"dangling.blend: is a symbolic link to {tmp_path / 'gone.blend'}, which does not exist" in r.stdout
    assert "FAILED dir.blend" not in r.stdout
    assert (tmp_path / "out" / "dir.blend" / "inner.blend.report.json").is_file()
    # Named directly, alone: the same clear failure, not a crash.
    r = batch(batch_env, "report", inputs / "dangling.blend", "-o", tmp_path / "out2")
    assert r.returncode == 1 and "which does not exist" in r.stdout, r.stdout + r.stderr


def test_outputs_another_task_wrote_or_that_changed_are_never_replaced(sample_dir, batch_env, tmp_path):
    src = sample_dir / "objects_euler.blend"
    out = tmp_path / "mix"
    r = batch(batch_env, "convert-rotation", src, "--to", "QUATERNION", "-o", out)
    assert r.returncode == 0, r.stdout + r.stderr
    converted = out / "objects_euler.blend"
    mine = hashlib.sha256(converted.read_bytes()).hexdigest()
    # Another task into the same folder would replace the converted file: refused, file kept.
    r = batch(batch_env, "bake-screw", src, "-o", out)
    assert r.returncode == 1 and "is not the file bake-screw last wrote there" in r.stdout, r.stdout + r.stderr
    assert hashlib.sha256(converted.read_bytes()).hexdigest() == mine
    # An output changed since it was written (here: bytes appended) is neither up to date nor replaced.
    with open(converted, "ab") as f:
        f.write(b"edited")
    edited = hashlib.sha256(converted.read_bytes()).hexdigest()
    r = batch(batch_env, "convert-rotation", src, "--to", "QUATERNION", "-o", out)
    assert r.returncode == 1 and "0 up to date" in r.stdout and "changed since" in r.stdout, r.stdout
    assert hashlib.sha256(converted.read_bytes()).hexdigest() == edited
    # --force replaces it; then the output is what the record says, and a re-run is up to date.
    r = batch(batch_env, "convert-rotation", src, "--to", "QUATERNION", "-o", out, "--force")
    assert r.returncode == 0 and "1 done" in r.stdout, r.stdout + r.stderr
    r = batch(batch_env, "convert-rotation", src, "--to", "QUATERNION", "-o", out)
    assert r.returncode == 0 and "0 done, 1 up to date" in r.stdout, r.stdout
    # A missing extra output (inertia's CSV) makes the record out of date too.
    r = batch(batch_env, "inertia", sample_dir / "rigid_bodies.blend", "-o", tmp_path / "in1", "--mode", "convex")
    assert r.returncode == 0, r.stdout + r.stderr
    (tmp_path / "in1" / "rigid_bodies.blend.inertia.csv").unlink()
    r = batch(batch_env, "inertia", sample_dir / "rigid_bodies.blend", "-o", tmp_path / "in1", "--mode", "convex")
    assert r.returncode == 0 and "1 done, 0 up to date" in r.stdout, r.stdout
    assert (tmp_path / "in1" / "rigid_bodies.blend.inertia.csv").is_file()


def test_cli_command_is_registered_with_blender():
    # Desktop Blender's `--command rotation_toolkit` dispatches to the same main.
    import importlib

    cli = importlib.import_module(f"{MODULE}.cli")
    assert cli._handle is not None
    assert cli._execute(["--help"]) == 0


def test_missing_library_is_a_recorded_failure(sample_dir, batch_env, tmp_path):
    lib = tmp_path / "lib.blend"
    bpy.ops.wm.read_homefile(use_empty=True)
    ob = bpy.data.objects.new("Shared", None)
    bpy.context.scene.collection.objects.link(ob)
    bpy.data.libraries.write(str(lib), {ob})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(str(lib), link=True) as (src, dst):
        dst.objects = ["Shared"]
    bpy.context.scene.collection.objects.link(bpy.data.objects["Shared"])
    user = tmp_path / "in" / "user.blend"
    user.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(user), check_existing=False)
    bpy.ops.wm.read_homefile(use_empty=True)
    lib.unlink()
    r = batch(batch_env, "report", user, "-o", tmp_path / "out")
    assert r.returncode == 1
    assert "missing library file(s)" in r.stdout and "lib.blend" in r.stdout
    assert not (tmp_path / "out" / "user.blend.report.json").exists()


def test_in_place_keeps_a_backup_and_is_atomic(sample_dir, batch_env, tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    target = work / "objects_euler.blend"
    target.write_bytes((sample_dir / "objects_euler.blend").read_bytes())
    original = hashlib.sha256(target.read_bytes()).hexdigest()
    r = batch(batch_env, "convert-rotation", target, "--to", "QUATERNION", "--keys", "every", "--in-place",
              "-o", tmp_path / "records")
    assert r.returncode == 0, r.stdout + r.stderr
    backup = work / "objects_euler.rotkit-backup.blend"
    assert hashlib.sha256(backup.read_bytes()).hexdigest() == original
    assert hashlib.sha256(target.read_bytes()).hexdigest() != original
    bpy.ops.wm.open_mainfile(filepath=str(target))
    assert {o.rotation_mode for o in bpy.data.objects} == {"QUATERNION"}
    assert not [p for p in work.iterdir() if ".rotkit-tmp-" in p.name]
    # Re-running is a no-op: the file is what the last run wrote.
    again = batch(batch_env, "convert-rotation", target, "--to", "QUATERNION", "--keys", "every", "--in-place",
                  "-o", tmp_path / "records")
    assert "0 done, 1 up to date" in again.stdout


def test_in_place_leaves_a_file_it_does_not_change_alone(sample_dir, batch_env, tmp_path):
    # rigid_bodies.blend has no animation: converting it changes nothing, so it is not rewritten
    # and gets no backup; the animated file next to it is converted and backed up.
    work = tmp_path / "work"
    work.mkdir()
    for name in ("rigid_bodies.blend", "objects_euler.blend"):
        shutil.copy2(sample_dir / name, work / name)
    still = work / "rigid_bodies.blend"
    before = (hashlib.sha256(still.read_bytes()).hexdigest(), still.stat().st_mtime_ns)
    r = batch(batch_env, "convert-rotation", work, "--to", "QUATERNION", "--in-place", "-o", tmp_path / "rec")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "rigid_bodies.blend: 0 animated target(s)" in r.stdout and "left as it was (no backup)" in r.stdout
    assert (hashlib.sha256(still.read_bytes()).hexdigest(), still.stat().st_mtime_ns) == before
    assert sorted(p.name for p in work.glob("*.rotkit-backup*.blend")) == ["objects_euler.rotkit-backup.blend"]
    # ... and a re-run finds both up to date.
    again = batch(batch_env, "convert-rotation", work, "--to", "QUATERNION", "--in-place", "-o", tmp_path / "rec")
    assert "0 done, 2 up to date" in again.stdout, again.stdout
    # Left as it was is not written by the tool: the file edited since gets its backup before a
    # later run replaces it.
    bpy.ops.wm.open_mainfile(filepath=str(still))
    bpy.data.objects[0].location.x += 1.0
    bpy.ops.wm.save_as_mainfile(filepath=str(still), check_existing=False)
    bpy.ops.wm.read_homefile(use_empty=True)
    edited = hashlib.sha256(still.read_bytes()).hexdigest()
    r = batch(batch_env, "convert-rotation", still, "--to", "QUATERNION", "--in-place", "-o", tmp_path / "rec")
    assert "left as it was" in r.stdout, r.stdout  # still nothing animated
    r = batch(batch_env, "convert-rotation", still, "--to", "QUATERNION", "--in-place", "--compress", "zstd",
              "-o", tmp_path / "rec")
    assert r.returncode == 0 and "left as it was" not in r.stdout, r.stdout  # a new compression is a change
    assert still.read_bytes()[:4] == b"\x28\xb5\x2f\xfd"
    backups = [hashlib.sha256(p.read_bytes()).hexdigest() for p in work.glob("rigid_bodies.rotkit-backup*.blend")]
    assert edited in backups, backups


def test_killed_blend_writers_leave_inputs_and_no_partial_blends(sample_dir, batch_env, tmp_path):
    before = digest(sample_dir)
    r = batch(batch_env, "convert-rotation", sample_dir, "--to", "ZYX", "--keys", "every", "-o", tmp_path / "out",
              "--timeout", "0.001")
    assert r.returncode == 1
    assert digest(sample_dir) == before
    out = tmp_path / "out"
    assert not [p for p in out.rglob("*") if ".rotkit-tmp-" in p.name]
    for blend in out.glob("*.blend"):  # whatever was written is a whole file Blender opens
        bpy.ops.wm.open_mainfile(filepath=str(blend))


def test_outputs_and_backups_are_never_read_back_as_inputs(sample_dir, batch_env, tmp_path):
    nest = tmp_path / "nest"
    nest.mkdir()
    (nest / "rig.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    for _ in range(2):
        r = batch(batch_env, "convert-rotation", nest, "--to", "xyz", "-o", nest / "conv", "--force")
        assert r.returncode == 0 and "1 file(s)" in r.stdout, r.stdout + r.stderr
    assert not (nest / "conv" / "conv").exists()
    shutil.rmtree(nest / "conv")
    for _ in range(2):
        r = batch(batch_env, "convert-rotation", nest / "rig.blend", "--to", "QUATERNION", "--in-place", "--force",
                  "-o", tmp_path / "rec")
        assert r.returncode == 0, r.stdout + r.stderr
    r = batch(batch_env, "convert-rotation", nest, "--to", "QUATERNION", "--in-place", "--force",
              "-o", tmp_path / "rec")
    assert "1 file(s)" in r.stdout  # the backup is not an input
    assert sorted(p.name for p in nest.glob("*.blend")) == ["rig.blend", "rig.rotkit-backup.blend"]
    assert hashlib.sha256((nest / "rig.rotkit-backup.blend").read_bytes()).hexdigest() == hashlib.sha256(
        (sample_dir / "armature.blend").read_bytes()).hexdigest()
    # A backup named explicitly is refused out loud, not dropped without a word.
    r = batch(batch_env, "report", nest / "rig.rotkit-backup.blend", nest / "rig.blend", "-o", tmp_path / "rep")
    assert r.returncode == 1 and "1 done, 0 up to date, 1 failed" in r.stdout, r.stdout
    assert "is a backup made by --in-place" in r.stdout


def test_fidelity_tolerance_linked_objects_and_nan_findings(sample_dir, batch_env, tmp_path):
    # Sparse keys with automatic handles change the motion: over --tolerance the file fails, nothing is written.
    r = batch(batch_env, "convert-rotation", sample_dir / "armature.blend", "--to", "QUATERNION", "--keys", "source",
              "--handles", "auto", "-o", tmp_path / "sparse")
    assert r.returncode == 1 and "more than --tolerance 0.01" in r.stdout
    assert not (tmp_path / "sparse" / "armature.blend").exists()
    # With fitted handles (the default) the source keys get the fewest more that keep --tolerance between frames.
    r = batch(batch_env, "convert-rotation", sample_dir / "armature.blend", "--to", "QUATERNION", "--keys", "source",
              "-o", tmp_path / "sparse-fitted")
    assert r.returncode == 0, r.stdout + r.stderr
    res = json.loads((tmp_path / "sparse-fitted" / "armature.blend.convert-rotation.json").read_text())["result"]
    assert res["max_angle_error_subframe_deg"] <= 0.01 and res["keys_total"] > 0, res
    # --objects is comma-separated, and options are case-insensitive.
    r = batch(batch_env, "bake-screw", "--objects", "Gimbal,Spinner", sample_dir / "objects_euler.blend",
              "--keys", "adaptive", "--angle-tolerance", "0.5", "-o", tmp_path / "bake")
    assert r.returncode == 0, r.stdout + r.stderr
    baked = json.loads((tmp_path / "bake" / "objects_euler.blend.bake-screw.json").read_text())["result"]["baked"]
    assert sorted(baked) == ["Gimbal", "Spinner"]
    # The keys reported per target are those its F-curves have in the written file.
    # World space is for objects: an armature's bones are skipped and counted, the file is not failed.
    r = batch(batch_env, "bake-screw", sample_dir / "armature.blend", "--space", "world", "-o", tmp_path / "bake-w")
    assert r.returncode == 0 and "0 target(s) baked" in r.stdout, r.stdout + r.stderr
    res = json.loads((tmp_path / "bake-w" / "armature.blend.bake-screw.json").read_text())["result"]
    assert len(res["skipped_bones_world_space"]) == 3 and "skipped 3 pose bone(s)" in r.stdout, res
    r = batch(batch_env, "bake-screw", sample_dir / "armature.blend", "-o", tmp_path / "bake-arm")
    assert r.returncode == 0, r.stdout + r.stderr
    res = json.loads((tmp_path / "bake-arm" / "armature.blend.bake-screw.json").read_text())["result"]
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "bake-arm" / "armature.blend"))
    curves = fcurves(bpy.data.objects["Rig"])
    for label, n in res["keys_per_target"].items():
        bone = label.split(":", 1)[1]  # "Rig:Bone0"
        mine = [fc for fc in curves if f'"{bone}"' in fc.data_path]
        assert mine and all(len(fc.keyframe_points) == n for fc in mine), (label, n)
    assert res["keys_total"] == sum(res["keys_per_target"].values())
    assert f"{next(iter(res['keys_per_target'].values()))} keys per channel" in r.stdout
    # A linked object is skipped (and named); the local one is converted. A NaN key is a finding in report.
    lib = tmp_path / "lib.blend"
    bpy.ops.wm.open_mainfile(filepath=str(sample_dir / "quaternion_keys.blend"))
    bpy.data.libraries.write(str(lib), {bpy.data.objects["Flipper"]})
    bpy.ops.wm.open_mainfile(filepath=str(sample_dir / "objects_euler.blend"))
    with bpy.data.libraries.load(str(lib), link=True) as (src, dst):
        dst.objects = ["Flipper"]
    bpy.context.scene.collection.objects.link(bpy.data.objects["Flipper"])
    fcurves(bpy.data.objects["Spinner"]).find("rotation_euler", index=0) \
        .keyframe_points[1].co.y = float("nan")
    shot = tmp_path / "shot" / "shot.blend"
    shot.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(shot), check_existing=False)
    r = batch(batch_env, "report", shot, "-o", tmp_path / "rep")
    assert r.returncode == 0 and "Spinner: rotation_euler[0] has a NaN or inf key" in r.stdout, r.stdout
    r = batch(batch_env, "convert-rotation", shot, "--to", "QUATERNION", "--objects", "Gimbal,Flipper",
              "-o", tmp_path / "conv")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "skipped linked: Flipper" in r.stdout


def test_inertia_reports_every_mesh_against_analytic_and_trimesh(sample_dir, batch_env, tmp_path):
    import csv

    import trimesh

    r = batch(batch_env, "inertia", sample_dir / "rigid_bodies.blend", "-o", tmp_path / "exact", "--urdf", "--mjcf")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads((tmp_path / "exact" / "rigid_bodies.blend.inertia.json").read_text())["result"]
    cube = rec["objects"]["Cube"]  # the default 2 x 2 x 2 cube at density 1000
    moment = 8000.0 * (4 + 4) / 12  # m (a^2 + b^2) / 12
    # Full precision (not the float32 the object's PropertyGroup keeps: 5333.33349609375).
    assert cube["mass"] == 8000.0 and cube["volume"] == 8.0
    assert np.allclose(cube["principal_moments"], moment, rtol=1e-9, atol=0)
    assert np.allclose(cube["inertia"], np.eye(3) * moment, rtol=0, atol=1e-9 * moment)
    assert "open" in rec["errors"]["Suzanne"] and "--mode shell" in rec["errors"]["Suzanne"]
    with (tmp_path / "exact" / "rigid_bodies.blend.inertia.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert {row["object"] for row in rows} == {"Cube", "Suzanne"}
    row = next(row for row in rows if row["object"] == "Cube")
    assert float(row["mass"]) == 8000.0
    assert np.allclose([float(row[k]) for k in ("I1", "I2", "I3")], moment, rtol=1e-9, atol=0)
    import xml.etree.ElementTree as ET

    urdf = ET.parse(tmp_path / "exact" / "rigid_bodies.blend.inertia.urdf").getroot().find("link/inertial")
    assert float(urdf.find("mass").get("value")) == 8000.0
    assert np.allclose([float(urdf.find("inertia").get(k)) for k in ("ixx", "iyy", "izz")], moment, rtol=1e-9, atol=0)
    assert urdf.find("origin").get("rpy") == "0 0 0"  # zero, never -0
    mjcf = ET.parse(tmp_path / "exact" / "rigid_bodies.blend.inertia.xml").getroot().find("worldbody/body/inertial")
    assert mjcf.get("quat") == "1 0 0 0" and float(mjcf.get("mass")) == 8000.0
    assert np.allclose([float(x) for x in mjcf.get("diaginertia").split()], moment, rtol=1e-9, atol=0)

    r = batch(batch_env, "inertia", sample_dir / "rigid_bodies.blend", "-o", tmp_path / "convex", "--mode", "convex",
              "--objects", "Suzanne")
    assert r.returncode == 0, r.stdout + r.stderr
    got = json.loads((tmp_path / "convex" / "rigid_bodies.blend.inertia.json").read_text())["result"]["objects"]
    bpy.ops.wm.open_mainfile(filepath=str(sample_dir / "rigid_bodies.blend"))
    ob = bpy.data.objects["Suzanne"]
    pts = np.array([ob.matrix_world @ v.co for v in ob.data.vertices])
    hull = trimesh.convex.convex_hull(pts)
    hull.density = 1000.0
    assert abs(got["Suzanne"]["mass"] - hull.mass) < 1e-4 * hull.mass
    want = np.sort(np.linalg.eigvalsh(hull.moment_inertia))[::-1]
    assert np.allclose(got["Suzanne"]["principal_moments"], want, rtol=1e-4)


def test_same_named_inputs_keep_separate_outputs_and_symlinks_work(sample_dir, batch_env, tmp_path):
    for sub in ("a", "b"):
        (tmp_path / "shots" / sub).mkdir(parents=True)
        (tmp_path / "shots" / sub / "scene.blend").write_bytes((sample_dir / "armature.blend").read_bytes())
    (tmp_path / "links").mkdir()
    (tmp_path / "links" / "linked.blend").symlink_to(tmp_path / "shots" / "a" / "scene.blend")
    r = batch(batch_env, "convert-rotation", "--to", "QUATERNION", "-o", tmp_path / "out", "-j", "2",
              str(tmp_path / "shots") + "/**/*.blend")
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "out" / "a" / "scene.blend").is_file() and (tmp_path / "out" / "b" / "scene.blend").is_file()
    r = batch(batch_env, "report", tmp_path / "links", "-o", tmp_path / "rep")
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "rep" / "linked.blend.report.json").is_file()


def test_outputs_keep_the_inputs_compression(sample_dir, batch_env, tmp_path):
    """A converted file is saved as its input was: zstd-compressed or plain."""
    inputs = tmp_path / "in"
    inputs.mkdir()
    bpy.ops.wm.open_mainfile(filepath=str(sample_dir / "objects_euler.blend"))
    bpy.ops.wm.save_as_mainfile(filepath=str(inputs / "packed.blend"), copy=True, compress=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(inputs / "plain.blend"), copy=True, compress=False)
    bpy.ops.wm.read_homefile(use_empty=True)
    zstd, plain = b"\x28\xb5\x2f\xfd", b"BLENDER"
    assert (inputs / "packed.blend").read_bytes()[:4] == zstd
    assert (inputs / "plain.blend").read_bytes()[:7] == plain
    r = batch(batch_env, "convert-rotation", inputs, "--to", "QUATERNION", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "out" / "packed.blend").read_bytes()[:4] == zstd
    assert (tmp_path / "out" / "plain.blend").read_bytes()[:7] == plain

    # The default (keep) is not stored, so a re-run with it is up to date.
    same = batch(batch_env, "convert-rotation", inputs, "--to", "QUATERNION", "-o", tmp_path / "out")
    assert same.returncode == 0 and "0 done, 2 up to date" in same.stdout, same.stdout
    record = json.loads((tmp_path / "out" / "plain.blend.convert-rotation.json").read_text())
    assert "compress" not in record["options"]
    # --compress overrides the input's setting, and a changed setting makes the output out of date.
    again = batch(batch_env, "convert-rotation", inputs, "--to", "QUATERNION", "-o", tmp_path / "out",
                  "--compress", "zstd")
    assert again.returncode == 0 and "2 done, 0 up to date" in again.stdout, again.stdout + again.stderr
    assert (tmp_path / "out" / "plain.blend").read_bytes()[:4] == zstd
    none = batch(batch_env, "convert-rotation", inputs, "--to", "QUATERNION", "-o", tmp_path / "none",
                 "--compress", "none")
    assert none.returncode == 0, none.stdout + none.stderr
    assert (tmp_path / "none" / "packed.blend").read_bytes()[:7] == plain
    # Compressed or not, the converted motion is the same.
    action_api = importlib.import_module(f"{MODULE}.blender.action_api")
    curves = {}
    for path in (tmp_path / "out" / "plain.blend", tmp_path / "none" / "packed.blend"):
        bpy.ops.wm.open_mainfile(filepath=str(path))
        rows = []
        for ob in bpy.data.objects:
            for fc in action_api.fcurves(ob) or ():
                co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
                fc.keyframe_points.foreach_get("co", co)
                rows.append((ob.name, fc.data_path, fc.array_index, co.tobytes()))
        curves[path] = sorted(rows)
        bpy.ops.wm.read_homefile(use_empty=True)
    a, b = curves.values()
    assert a and a == b


def addon_fcurves(ob):
    return importlib.import_module(f"{MODULE}.blender.action_api").fcurves(ob)


def _resident_pages(path: Path) -> int:
    """Pages of path in the page cache (mincore on a shared read-only mapping)."""
    import ctypes
    import mmap

    libc = ctypes.CDLL(None, use_errno=True)
    libc.mmap.restype = ctypes.c_void_p
    libc.mmap.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_long]
    libc.munmap.argtypes = [ctypes.c_void_p, ctypes.c_size_t]
    libc.mincore.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p]
    size = path.stat().st_size
    pages = (size + mmap.PAGESIZE - 1) // mmap.PAGESIZE
    fd = os.open(path, os.O_RDONLY)
    try:
        addr = libc.mmap(None, size, mmap.PROT_READ, mmap.MAP_SHARED, fd, 0)
        assert addr not in (None, ctypes.c_void_p(-1).value), os.strerror(ctypes.get_errno())
        vec = ctypes.create_string_buffer(pages)
        try:
            assert libc.mincore(addr, size, vec) == 0, os.strerror(ctypes.get_errno())
        finally:
            libc.munmap(addr, size)
    finally:
        os.close(fd)
    return sum(b & 1 for b in vec.raw)


def test_drop_cached_releases_a_files_pages_and_keeps_its_content(tmp_path):
    """The batch's page-cache hint (files.drop_cached): written-back pages leave memory, data stays."""
    files = importlib.import_module(f"{MODULE}.cli.files")
    path = tmp_path / "big.bin"
    data = np.random.default_rng(5).bytes(16 << 20)
    with open(path, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    total = (len(data) + mmap.PAGESIZE - 1) // mmap.PAGESIZE
    fs = subprocess.run(["stat", "-f", "-c", "%T", str(path)], capture_output=True, text=True).stdout.strip()
    if fs in ("tmpfs", "ramfs") or _resident_pages(path) <= total // 2:
        pytest.skip(f"{tmp_path} is on {fs or 'a filesystem'} whose written pages are not in the page cache "
                    "to release (the hint does nothing there)")
    files.drop_cached(path)
    assert _resident_pages(path) < total // 20
    assert hashlib.sha256(path.read_bytes()).digest() == hashlib.sha256(data).digest()
    files.drop_cached(tmp_path / "missing.bin")  # a hint: a missing file is no error


@pytest.mark.parametrize("args", [
    ("inertia", "--density", "-5"), ("inertia", "--density", "nan"), ("inertia", "--limit-surface", "--tolerance", "0"),
    ("convert-rotation", "--to", "XYZ", "--step", "0"), ("convert-rotation", "--to", "XYZ", "--tolerance", "-1"),
    ("bake-screw", "--angle-tolerance", "0"), ("report", "-j", "0"), ("report", "--timeout", "-2"),
])
def test_invalid_option_values_are_usage_errors(sample_dir, batch_env, tmp_path, args):
    """A value no file could use stops the run before any file (exit code 2), naming the option."""
    task, *rest = args
    r = batch(batch_env, task, sample_dir, "-o", tmp_path / "out", *rest)
    assert r.returncode == 2, r.stdout + r.stderr
    option = rest[-2]  # the flag whose value is bad
    assert f"argument {option}" in r.stderr or f"/{option}" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, says", [
    (("convert-rotation", "--to", "XYZ", "--step", "3"), "--step applies only with --keys step (got --keys every)"),
    (("bake-screw", "--keys", "adaptive", "--step", "3"), "--step applies only with --keys step (got --keys adaptive)"),
    (("report", "--gimbal-threshold", "100"), "--gimbal-threshold must be below 90 degrees"),
    (("convert-rotation", "--to", "XYZ", "--objects", " , "), "needs at least one object name"),
])
def test_options_that_do_not_go_together_are_usage_errors(sample_dir, batch_env, tmp_path, args, says):
    """Not silently ignored: the run stops before any file (exit code 2) and says why."""
    task, *rest = args
    r = batch(batch_env, task, sample_dir, "-o", tmp_path / "out", *rest)
    assert r.returncode == 2 and says in r.stderr, r.stdout + r.stderr
    assert not (tmp_path / "out").exists()
    ok = batch(batch_env, "convert-rotation", sample_dir / "armature.blend", "--to", "XYZ", "--keys", "step",
               "--step", "3", "--tolerance", "10", "-o", tmp_path / "ok") if task == "convert-rotation" else None
    assert ok is None or ok.returncode == 0, ok.stdout + ok.stderr


def test_inertia_records_whether_the_limit_surface_tolerance_was_reached(sample_dir, batch_env, tmp_path):
    r = batch(batch_env, "inertia", sample_dir / "rigid_bodies.blend", "--mode", "shell", "--limit-surface",
              "--tolerance", "1e-12", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stdout + r.stderr
    record = json.loads(next((tmp_path / "out").glob("*.inertia.json")).read_text())
    accuracy = record["result"]["limit_surface"]
    assert accuracy, record["result"]
    for entry in accuracy.values():
        assert entry["tolerance_reached"] is (entry["estimated_relative_error"] <= 1e-12)
        assert entry["tolerance_reached"] is False  # 1e-12 is out of reach by level 7


def test_in_place_keeps_every_earlier_state_and_spares_read_only_files(sample_dir, batch_env, tmp_path):
    """A second --in-place run on a file edited since the first backs the edited state up too
    (rig.rotkit-backup-2.blend), keeping the first backup; a read-only file is refused, unchanged."""
    nest = tmp_path / "nest"
    nest.mkdir()
    rig = nest / "rig.blend"
    rig.write_bytes((sample_dir / "armature.blend").read_bytes())
    original = rig.read_bytes()
    r = batch(batch_env, "convert-rotation", rig, "--to", "QUATERNION", "--in-place", "-o", tmp_path / "rec")
    assert r.returncode == 0, r.stdout + r.stderr
    bpy.ops.wm.open_mainfile(filepath=str(rig))  # the user edits the converted file
    bpy.data.objects[0].location.x += 1.0
    bpy.ops.wm.save_mainfile()
    bpy.ops.wm.read_homefile(use_empty=True)
    edited = rig.read_bytes()
    r = batch(batch_env, "convert-rotation", rig, "--to", "XYZ", "--in-place", "-o", tmp_path / "rec")
    assert r.returncode == 0, r.stdout + r.stderr
    assert (nest / "rig.rotkit-backup.blend").read_bytes() == original
    assert (nest / "rig.rotkit-backup-2.blend").read_bytes() == edited
    ro = nest / "ro.blend"
    ro.write_bytes(original)
    ro.chmod(0o444)
    r = batch(batch_env, "convert-rotation", ro, "--to", "XYZ", "--in-place", "-o", tmp_path / "rec2")
    assert r.returncode == 1 and "is read-only; --in-place leaves it alone" in r.stdout, r.stdout
    assert ro.read_bytes() == original and stat.S_IMODE(ro.stat().st_mode) == 0o444
    assert not (nest / "ro.rotkit-backup.blend").exists()


def test_paths_blender_would_cut_are_refused(sample_dir, batch_env, tmp_path):
    deep = tmp_path
    while len(os.fsencode(str(deep))) < 1040:
        deep = deep / ("d" * 60)
    deep.mkdir(parents=True)
    (deep / "x.blend").write_bytes((sample_dir / "objects_euler.blend").read_bytes())
    r = batch(batch_env, "report", deep / "x.blend", "-o", tmp_path / "out")
    assert r.returncode == 1 and "longer than Blender's limit of 1023 bytes" in r.stdout, r.stdout
    assert not any((tmp_path / "out").rglob("*.blend"))


def test_the_log_says_each_files_status_and_run(sample_dir, batch_env, tmp_path):
    out = tmp_path / "out"
    for _ in range(2):
        r = batch(batch_env, "report", sample_dir, "-o", out)
        assert r.returncode == 0, r.stdout + r.stderr
    lines = [json.loads(x) for x in (out / "rotkit-batch.jsonl").read_text().splitlines()]
    runs = sorted({x["run"] for x in lines})
    assert len(runs) == 2 and len(lines) == 8
    assert [x["status"] for x in lines if x["run"] == runs[0]] == ["ok"] * 4
    assert [x["status"] for x in lines if x["run"] == runs[1]] == ["skipped"] * 4
    summary = json.loads((out / "summary-report.json").read_text())
    assert summary["run"] == runs[1] and len(summary["skipped_files"]) == 4 and summary["done_files"] == []


def test_a_linked_object_and_a_local_one_of_the_same_name_are_both_measured(sample_dir, batch_env, tmp_path):
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    bpy.context.active_object.name = "Crate"
    relink_from_library(bpy.context.scene, bpy.context.active_object, tmp_path / "lib.blend")
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(5, 0, 0))
    bpy.context.active_object.name = "Crate"
    (tmp_path / "in").mkdir()
    shot = tmp_path / "in" / "shot.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(shot))
    bpy.ops.wm.read_homefile(use_empty=True)
    r = batch(batch_env, "inertia", shot, "-o", tmp_path / "out", "--density", "1", "--urdf")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads(next((tmp_path / "out").glob("*.inertia.json")).read_text())
    masses = {k: v["mass"] for k, v in rec["result"]["objects"].items()}
    assert len(masses) == 2 and masses["Crate"] == pytest.approx(8.0, rel=1e-6)
    assert [m for k, m in masses.items() if k != "Crate"] == [pytest.approx(1.0, rel=1e-6)]
    import xml.etree.ElementTree as ET

    names = [e.get("name") for e in ET.parse(next((tmp_path / "out").glob("*.urdf"))).getroot().iter("link")]
    assert len(set(names)) == 2


def test_objects_outside_the_active_scene_use_their_own_scene(sample_dir, batch_env, tmp_path):
    """A file with two scenes: an object only in the second (frames 1-200, the active one has 1-48) is
    converted out to its own scene's end, reported over its range, and measured with its modifiers."""
    import bmesh

    bpy.ops.wm.read_homefile(use_empty=True)
    a = bpy.context.scene
    a.frame_start, a.frame_end = 1, 48
    b = bpy.data.scenes.new("SceneB")
    b.frame_start, b.frame_end = 1, 200
    spin = bpy.data.objects.new("OnlyB", None)
    b.collection.objects.link(spin)
    for f, z in ((1, 0.0), (20, 1.0)):
        spin.rotation_euler = (0.2, 0.1, z)
        spin.keyframe_insert("rotation_euler", frame=f)
    for fc in addon_fcurves(spin):
        fc.extrapolation = "LINEAR"
    me = bpy.data.meshes.new("cube")
    bm = bmesh.new()
    bmesh.ops.create_cube(bm, size=1.0)
    bm.to_mesh(me)
    bm.free()
    arr = bpy.data.objects.new("OnlyBArray", me)
    b.collection.objects.link(arr)
    arr.modifiers.new("arr", "ARRAY").count = 3
    (tmp_path / "in").mkdir()
    path = tmp_path / "in" / "scenes.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    expected = Euler((0.2, 0.1, 1.0 + 180 / 19), "XYZ").to_quaternion()  # linear: +1/19 rad a frame
    bpy.ops.wm.read_homefile(use_empty=True)

    r = batch(batch_env, "convert-rotation", path, "--to", "QUATERNION", "-o", tmp_path / "conv")
    assert r.returncode == 0, r.stdout + r.stderr
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "conv" / "scenes.blend"))
    curves = {fc.array_index: fc for fc in addon_fcurves(bpy.data.objects["OnlyB"])
              if fc.data_path == "rotation_quaternion"}
    got = Quaternion([curves[i].evaluate(200.0) for i in range(4)]).normalized()  # Blender's curve evaluation
    assert rotation_angle(got, expected) < 1e-4, (got, expected)
    bpy.ops.wm.read_homefile(use_empty=True)

    r = batch(batch_env, "report", path, "-o", tmp_path / "rep")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads(next((tmp_path / "rep").glob("*.report.json")).read_text())["result"]
    assert rec["objects"]["OnlyB"]["frame_range"] == [1, 200] and rec["objects"]["OnlyB"]["scenes"] == ["SceneB"]

    r = batch(batch_env, "inertia", path, "-o", tmp_path / "mass", "--density", "1000")
    assert r.returncode == 0, r.stdout + r.stderr
    rec = json.loads(next((tmp_path / "mass").glob("*.inertia.json")).read_text())["result"]
    assert rec["objects"]["OnlyBArray"]["mass"] == pytest.approx(3000.0, rel=1e-6)


def test_a_file_finished_just_before_a_stop_counts_as_done(tmp_path):
    # The worker renames the record in last; a stop that kills it before its reply arrives found a
    # complete file recorded as "interrupted, no output was written" (the summary said 1 done, 2 written).
    runner = importlib.import_module(f"{MODULE}.cli.runner")
    out = tmp_path / "a.blend.report.json"
    job = {"input": str(tmp_path / "a.blend"), "outputs": {"json": str(out)}}
    assert runner.committed_by("run-1", job) is None  # no record
    out.write_text(json.dumps({"input": job["input"], "run": "run-0", "result": {}}))
    assert runner.committed_by("run-1", job) is None  # an earlier run's
    out.write_text(json.dumps({"input": job["input"], "run": "run-1", "result": {"objects": 3}}))
    assert runner.committed_by("run-1", job)["result"] == {"objects": 3}
    out.write_text(json.dumps({"input": str(tmp_path / "b.blend"), "run": "run-1"}))
    assert runner.committed_by("run-1", job) is None  # another input's
    out.write_text("{not json")
    assert runner.committed_by("run-1", job) is None


FAKE_WORKER = r"""
import json, os, sys, time
from pathlib import Path
print(sys.argv[1], flush=True)  # ready
job = json.loads(sys.stdin.readline())
run = os.environ["ROTKIT_BATCH_RUN"]
made = []
for final in map(Path, job["outputs"].values()):  # begun, never renamed in: as a worker killed mid-save
    tmp = final.parent / f".{final.name}.rotkit-tmp-{run}-x1y2"
    made += [tmp, tmp.with_name(tmp.name + ".blend1")]
src = Path(job["input"])
made.append(src.parent / f".{src.stem}.rotkit-backup.blend.rotkit-tmp-{run}-b3c4")
for p in made:
    p.write_text("partial")
print("made", len(made), flush=True)
time.sleep(60)
"""


def test_a_worker_that_dies_mid_file_leaves_none_of_its_temporaries(tmp_path, monkeypatch):
    # The watchdog killed a worker that had begun its outputs; their temporaries stayed (seen once
    # in test_a_worker_killed_mid_file_leaves_no_partial_output, where the kill usually comes first).
    # A stand-in worker makes them and hangs; the batch's own Worker kills it at the timeout.
    runner = importlib.import_module(f"{MODULE}.cli.runner")
    worker_mod = importlib.import_module(f"{MODULE}.cli.worker")
    monkeypatch.setattr(runner, "worker_command", lambda: [sys.executable, "-c", FAKE_WORKER, worker_mod.READY])
    monkeypatch.setenv("ROTKIT_BATCH_RUN", "20261216T000000-1")
    src, out = tmp_path / "in" / "walk.blend", tmp_path / "out"
    src.parent.mkdir()
    src.write_text("input")
    out.mkdir()
    job = {"input": str(src), "in_place": True,
           "outputs": {"json": str(out / "walk.blend.report.json"), "blend": str(src)}}
    # Others' temporaries: another file's, another run's, and a finished output: all kept.
    kept = [out / ".other.blend.report.json.rotkit-tmp-20261216T000000-1-zz",
            out / ".walk.blend.report.json.rotkit-tmp-20261215T000000-2-zz",
            src.parent / ".other.rotkit-backup.blend.rotkit-tmp-20261216T000000-1-zz",
            out / "done.blend.report.json"]
    for p in kept:
        p.write_text("keep")
    worker = runner.Worker(0, tmp_path)
    try:
        reply = worker.process(job, 3.0)
    finally:
        worker.stop()
        if worker.log:
            worker.log.close()
    assert reply["ok"] is False and "timed out after 3 s" in reply["error"]
    assert "made 5" in (tmp_path / "worker-0.log").read_text()  # it did make them before the kill
    left = sorted(p.name for p in tmp_path.rglob("*") if p.is_file() and p.name != "worker-0.log")
    assert left == sorted([src.name] + [p.name for p in kept])
