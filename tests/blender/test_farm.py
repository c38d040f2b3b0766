"""The batch tool on a Dask cluster and in shards (issue 23): real `dask scheduler` and `dask worker`
processes (scripts/farm-worker) on 127.0.0.1, started and torn down here; the real scripts/batch.

Faults are placed with a test-only sitecustomize.py on the workers' PYTHONPATH: an audit hook in
each bpy worker process that, when the process opens an input named hold.blend (the worker's
drop_cached, right after Blender has read the file and before any output is written), writes
its pid to a marker and waits (once per test); and that SIGKILLs the process that opens
poison.blend (a file that kills every worker it lands on). The product has no test hook.
"""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import samples  # noqa: E402

HOOK = r'''
import os, sys, time
_dir = os.environ.get("ROTKIT_TEST_FAULTS")
def _hook(event, args):
    if event != "open" or not _dir or not args or not isinstance(args[0], (str, os.PathLike)):
        return
    name = os.path.basename(os.fspath(args[0]))
    if name == "hold.blend" and not os.path.exists(os.path.join(_dir, "held")):
        with open(os.path.join(_dir, "held.tmp"), "w") as f:
            f.write(str(os.getpid()))
        os.replace(os.path.join(_dir, "held.tmp"), os.path.join(_dir, "held"))
        while not os.path.exists(os.path.join(_dir, "release")):
            time.sleep(0.05)
    elif name == "poison.blend":
        os.kill(os.getpid(), 9)
if _dir:
    sys.addaudithook(_hook)
'''


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """A scheduler and a farm-worker process (2 Dask workers of 1 thread) on loopback."""

    def __init__(self, tmp: Path, user_dir: Path, faults: Path, workers: int = 2):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        hook_dir = tmp / "hook"
        hook_dir.mkdir(exist_ok=True)
        (hook_dir / "sitecustomize.py").write_text(HOOK)
        env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(user_dir), ROTKIT_TEST_FAULTS=str(faults),
                   PYTHONPATH=str(hook_dir))
        env.pop("BLENDER_USER_RESOURCES", None)
        self.logs = tmp / f"cluster-{self.port}"
        self.logs.mkdir()
        dask = str(Path(sys.executable).parent / "dask")  # the bpy environment under test (its venv)
        self.files = [open(self.logs / "scheduler.log", "w"), open(self.logs / "workers.log", "w")]
        self.scheduler = subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(self.port), "--no-dashboard"],
            stdout=subprocess.DEVNULL, stderr=self.files[0], start_new_session=True)
        self.workers = subprocess.Popen(
            [str(ROOT / "scripts" / "farm-worker"), self.address, "--nworkers", str(workers), "--host", "127.0.0.1",
             "--no-dashboard", "--death-timeout", "30"],
            stdout=subprocess.DEVNULL, stderr=self.files[1], env=env, start_new_session=True)
        try:
            self.wait_for(workers)
        except BaseException:
            self.close()
            raise

    def info(self) -> dict:
        from distributed import Client

        with Client(self.address, timeout=10, set_as_default=False) as c:
            return c.scheduler_info(n_workers=-1)["workers"]

    def wait_for(self, n: int, timeout: float = 180):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                if len(self.info()) >= n:
                    return
            except OSError:
                pass
            assert self.workers.poll() is None, (self.logs / "workers.log").read_text()[-3000:]
            time.sleep(1)
        log = (self.logs / "workers.log").read_text()[-3000:]
        raise AssertionError(f"{n} workers did not join in {timeout} s:\n{log}")

    def close(self):
        for proc in (self.workers, self.scheduler):
            if proc.poll() is None:
                try:
                    os.killpg(proc.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        for proc in (self.workers, self.scheduler):
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=10)
        for f in self.files:
            f.close()


@pytest.fixture(scope="module")
def sample_dir(tmp_path_factory):
    import bpy

    folder = tmp_path_factory.mktemp("samples")
    samples.write_samples(folder)
    bpy.ops.wm.read_homefile(use_empty=True)
    return folder


@pytest.fixture(scope="module")
def batch_env(tmp_path_factory):
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp_path_factory.mktemp("batch-user")))
    env.pop("BLENDER_USER_RESOURCES", None)
    return env


@pytest.fixture(scope="module")
def worker_user(tmp_path_factory):
    return tmp_path_factory.mktemp("worker-user")


@pytest.fixture
def cluster(tmp_path, worker_user):
    faults = tmp_path / "faults"
    faults.mkdir()
    c = Cluster(tmp_path, worker_user, faults)
    c.faults = faults
    try:
        yield c
    finally:
        c.close()
        (faults / "release").write_text("")  # a held process that outlived its worker goes on and ends


def batch(env, *args, timeout=300):
    return subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=timeout)


def copies(sample_dir: Path, folder: Path, names: list[str]) -> Path:
    """The sample files, again and again, under the given names."""
    folder.mkdir(parents=True)
    srcs = sorted(sample_dir.glob("*.blend"))
    for i, name in enumerate(names):
        shutil.copy(srcs[i % len(srcs)], folder / name)
    return folder


def leftovers(*folders: Path) -> list[str]:
    return [str(p) for f in folders for p in f.rglob("*") if ".rotkit-tmp-" in p.name]


def log_of(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "rotkit-batch.jsonl").read_text().splitlines()]


def same_records(a: Path, b: Path, task: str) -> None:
    """Every record in a has a twin in b with the same result, options and source."""
    ra = sorted(p.name for p in a.glob(f"*.{task}.json"))
    assert ra and ra == sorted(p.name for p in b.glob(f"*.{task}.json"))
    for name in ra:
        x, y = json.loads((a / name).read_text()), json.loads((b / name).read_text())
        for k in ("result", "options", "source", "input", "task"):
            assert x[k] == y[k], (name, k)


SUMMARY_KEYS = ("task", "files", "ok", "skipped", "failed", "done_files", "skipped_files", "failures")


def test_a_cluster_run_matches_a_local_run(sample_dir, batch_env, cluster, tmp_path):
    inputs = copies(sample_dir, tmp_path / "in", [f"f{i:02d}.blend" for i in range(10)])
    (inputs / "broken.blend").write_bytes(b"BLENDER-v405" + b"\0" * 500)  # fails alike in both
    for task, extra in (("report", []), ("convert-rotation", ["--to", "QUATERNION"])):
        local, farm = tmp_path / f"local-{task}", tmp_path / f"farm-{task}"
        a = batch(batch_env, task, inputs, "-o", local, "-j", "2", *extra)
        b = batch(batch_env, task, inputs, "-o", farm, "--scheduler", cluster.address, "--chunk", "3", *extra)
        assert a.returncode == b.returncode == 1, b.stdout + b.stderr
        assert "11 file(s): 10 done, 0 up to date, 1 failed" in b.stdout, b.stdout + b.stderr
        sa, sb = (json.loads((d / f"summary-{task}.json").read_text()) for d in (local, farm))
        assert {k: sa[k] for k in SUMMARY_KEYS} == {k: sb[k] for k in SUMMARY_KEYS}
        same_records(local, farm, task)
        if task == "convert-rotation":
            assert sorted(p.name for p in local.glob("*.blend")) == sorted(p.name for p in farm.glob("*.blend"))
        progress = [line for line in b.stderr.splitlines() if line.startswith("[")]
        assert len(progress) == 11 and progress[-1].startswith("[" + "#" * 24 + "] 11/11")  # one line a file
        assert sorted(e["input"] for e in log_of(farm)) == sorted(e["input"] for e in log_of(local))
        assert leftovers(farm, inputs) == []
        again = batch(batch_env, task, inputs, "-o", farm, "--scheduler", cluster.address, *extra)
        assert "0 done, 10 up to date, 1 failed" in again.stdout, again.stdout + again.stderr


def wait_for(path: Path, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < deadline, f"{path} did not appear"
        time.sleep(0.05)


def parent_of(pid: int) -> int:
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def test_a_worker_killed_mid_file_is_retried_elsewhere_and_nothing_is_written_twice(
        sample_dir, batch_env, cluster, tmp_path):
    # One chunk: a0 a1 a2 hold; the worker on it is SIGKILLed while hold.blend is open in its bpy process.
    names = ["a0.blend", "a1.blend", "a2.blend", "hold.blend", "x0.blend", "x1.blend", "x2.blend", "x3.blend"]
    inputs = copies(sample_dir, tmp_path / "in", names)
    out = tmp_path / "out"
    env = dict(batch_env)
    proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "convert-rotation", inputs, "--to", "QUATERNION",
                             "-o", out, "--scheduler", cluster.address, "--chunk", "4"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        wait_for(cluster.faults / "held")
        bpy_pid = int((cluster.faults / "held").read_text())
        dask_worker = parent_of(bpy_pid)
        # a file being written (its hidden temporary) is not a finished output yet
        before = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in out.glob("*.blend*")
                  if not p.name.startswith(".")}
        assert {f"a{i}.blend{x}" for i in range(3) for x in ("", ".convert-rotation.json")} <= set(before), before
        assert not (out / "hold.blend").exists()
        os.kill(dask_worker, signal.SIGKILL)
        stdout, stderr = proc.communicate(timeout=240)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, stdout + stderr
    assert "8 file(s): 8 done, 0 up to date, 0 failed" in stdout
    after = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in out.glob("*.blend*") if p.name in before}
    assert after == before  # written once: not again by the chunk's second run
    rec = json.loads((out / "hold.blend.convert-rotation.json").read_text())
    assert rec["written"] == {"mtime_ns": (out / "hold.blend").stat().st_mtime_ns,
                              "size": (out / "hold.blend").stat().st_size}
    log = log_of(out)
    assert sorted(e["input"] for e in log) == sorted(str(inputs / n) for n in names)  # one line a file
    assert all(e["status"] == "ok" for e in log)
    assert leftovers(out, inputs) == []


def test_a_file_that_kills_every_worker_fails_after_its_tries_and_the_batch_goes_on(
        sample_dir, batch_env, cluster, tmp_path):
    inputs = copies(sample_dir, tmp_path / "in", ["a.blend", "b.blend", "c.blend", "d.blend", "poison.blend"])
    out = tmp_path / "out"
    r = batch(batch_env, "report", inputs, "-o", out, "--scheduler", cluster.address, "--tries", "2", "--chunk", "2")
    assert r.returncode == 1, r.stdout + r.stderr
    assert "5 file(s): 4 done, 0 up to date, 1 failed" in r.stdout, r.stdout + r.stderr
    summary = json.loads((out / "summary-report.json").read_text())
    why = summary["failures"][str(inputs / "poison.blend")]
    assert "-9" in why and "on each of its 2 tries" in why, why  # SIGKILL, each time
    assert leftovers(out, inputs) == []


def test_the_scheduler_dying_stops_the_batch_and_a_rerun_resumes(sample_dir, batch_env, worker_user, tmp_path):
    names = ["a0.blend", "a1.blend", "hold.blend", "x0.blend", "x1.blend", "x2.blend"]
    inputs = copies(sample_dir, tmp_path / "in", names)
    out = tmp_path / "out"
    faults = tmp_path / "faults"
    faults.mkdir()
    first = Cluster(tmp_path, worker_user, faults)
    try:
        proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", inputs, "-o", out, "--scheduler",
                                 first.address, "--chunk", "3"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
        try:
            wait_for(faults / "held")
            os.killpg(first.scheduler.pid, signal.SIGKILL)
            t0 = time.monotonic()
            stdout, stderr = proc.communicate(timeout=120)
            took = time.monotonic() - t0
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        assert proc.returncode == 75, stdout + stderr
        assert f"lost the Dask scheduler at {first.address}" in stderr and "run the same command again" in stderr
        assert took < 60
        summary = json.loads((out / "summary-report.json").read_text())
        assert summary["interrupted"]["reason"].startswith("lost the Dask scheduler")
        done_first = set(summary["done_files"])
        assert str(inputs / "hold.blend") not in done_first
    finally:
        first.close()
    held = int((faults / "held").read_text())
    if Path(f"/proc/{held}").exists():  # not released: it must not finish the file after the batch stopped
        os.kill(held, signal.SIGKILL)
    assert leftovers(out, inputs) == []
    second = Cluster(tmp_path, worker_user, faults)
    try:
        r = batch(batch_env, "report", inputs, "-o", out, "--scheduler", second.address)
    finally:
        second.close()
    assert r.returncode == 0, r.stdout + r.stderr
    summary = json.loads((out / "summary-report.json").read_text())
    # Resumed: what the first run finished is not done again (nor what a worker finished as the
    # scheduler died, unheard); the file held when it died is done now.
    assert done_first <= set(summary["skipped_files"])
    assert set(summary["done_files"]) | set(summary["skipped_files"]) == {str(inputs / n) for n in names}
    assert str(inputs / "hold.blend") in summary["done_files"]
    assert leftovers(out, inputs) == []


def test_an_unreachable_scheduler_is_a_clear_error(sample_dir, batch_env, tmp_path):
    r = batch(batch_env, "report", sample_dir, "-o", tmp_path / "out", "--scheduler", f"tcp://127.0.0.1:{free_port()}")
    assert r.returncode == 75, r.stdout + r.stderr
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:" in r.stderr
    assert not list((tmp_path / "out").glob("*.report.json"))


def test_shards_cover_every_file_once_and_merge_to_the_same_summary(sample_dir, batch_env, tmp_path):
    inputs = copies(sample_dir, tmp_path / "in", [f"s{i:02d}.blend" for i in range(7)])
    (inputs / "sub").mkdir()
    shutil.copy(sample_dir / "armature.blend", inputs / "sub" / "s00.blend")  # same name, another folder
    (inputs / "broken.blend").write_bytes(b"BLENDER-v405" + b"\0" * 500)
    single, sharded = tmp_path / "single", tmp_path / "sharded"
    one = batch(batch_env, "report", inputs, "-o", single)
    assert one.returncode == 1, one.stdout + one.stderr
    procs = [subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", inputs, "-o", sharded, "--shard", f"{i}/3"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
             for i in (1, 2, 3)]
    outs = [p.communicate(timeout=300) for p in procs]
    parts = [json.loads((sharded / f"summary-report.shard-{i}-of-3.json").read_text()) for i in (1, 2, 3)]
    assert sum(p["files"] for p in parts) == 9, outs
    assert not set(parts[0]["done_files"]) & set(parts[1]["done_files"])  # every file once
    assert sorted(len(log_of_shard(sharded, i)) for i in (1, 2, 3)) == [3, 3, 3]
    m = batch(batch_env, "merge", sharded)
    assert m.returncode == 1, m.stdout + m.stderr  # broken.blend failed
    assert "9 file(s): 8 done, 0 up to date, 1 failed, 0 missing" in m.stdout, m.stdout
    merged = json.loads((sharded / "summary-report.json").read_text())
    want = json.loads((single / "summary-report.json").read_text())
    assert {k: merged[k] for k in SUMMARY_KEYS} == {k: want[k] for k in SUMMARY_KEYS}
    assert merged["missing"] == {}
    assert len(log_of(sharded)) == 9
    assert batch(batch_env, "merge", sharded).returncode == 1 and len(log_of(sharded)) == 9  # merged once
    same_records(single, sharded, "report")

    # A shard that never ran: its files are named as missing.
    (sharded / "summary-report.shard-2-of-3.json").unlink()
    m = batch(batch_env, "merge", sharded)
    merged = json.loads((sharded / "summary-report.json").read_text())
    assert sorted(merged["missing"]) == sorted(parts[1]["done_files"] + list(parts[1]["failures"]))
    assert set(merged["missing"].values()) == {"shard 2/3 wrote no summary"}
    assert m.returncode == 1 and "3 missing (no summary from shard 2/3)" in m.stdout, m.stdout


def log_of_shard(out: Path, i: int) -> list[dict]:
    return [json.loads(line) for line in (out / f"rotkit-batch.shard-{i}-of-3.jsonl").read_text().splitlines()]


def test_a_run_removes_only_its_own_machines_dead_runs_temporaries(sample_dir, batch_env, tmp_path):
    # Shards on several machines write one folder; a pid says nothing about another machine's processes.
    import importlib

    from conftest import MODULE

    files = importlib.import_module(f"{MODULE}.cli.files")
    out = tmp_path / "out"
    out.mkdir()
    dead_pid = 4_000_000  # above any pid_max: no such process here
    other = "h" + ("0" if files.host_tag()[1] != "0" else "1") * 8
    elsewhere = out / f".a.blend.rotkit-tmp-20260101T000000-{dead_pid}-{other}-abcd1234.blend"
    here = out / f".b.blend.rotkit-tmp-20260101T000000-{dead_pid}-{files.host_tag()}-abcd1234.blend"
    for p in (elsewhere, here):
        p.write_bytes(b"partial")
    r = batch(batch_env, "report", sample_dir / "armature.blend", "-o", out)
    assert r.returncode == 0, r.stdout + r.stderr
    assert elsewhere.exists() and not here.exists()
    run = json.loads((out / "summary-report.json").read_text())["run"]
    assert run.endswith("-" + files.host_tag())


def test_sigterm_stops_a_cluster_run_like_a_local_one(sample_dir, batch_env, cluster, tmp_path):
    inputs = copies(sample_dir, tmp_path / "in", ["a0.blend", "hold.blend", "x0.blend", "x1.blend", "x2.blend"])
    out = tmp_path / "out"
    proc = subprocess.Popen([str(ROOT / "scripts" / "batch"), "report", inputs, "-o", out, "--scheduler",
                             cluster.address, "--chunk", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=batch_env)
    try:
        wait_for(cluster.faults / "held")
        held = int((cluster.faults / "held").read_text())
        proc.send_signal(signal.SIGTERM)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 143, stdout + stderr
    assert "interrupted (SIGTERM)" in stderr
    summary = json.loads((out / "summary-report.json").read_text())
    assert str(inputs / "hold.blend") in summary["interrupted"]["in_progress"]
    assert summary["files"] == 5 and str(inputs / "hold.blend") not in summary["done_files"]
    assert not (out / "hold.blend.report.json").exists()
    deadline = time.monotonic() + 10
    while Path(f"/proc/{held}").exists() and time.monotonic() < deadline:  # the workers were told to stop
        time.sleep(0.1)
    assert not Path(f"/proc/{held}").exists() or "Z" in Path(f"/proc/{held}/stat").read_text().split(")")[-1][:3]
    assert leftovers(out, inputs) == []
    log = log_of(out)
    assert str(inputs / "hold.blend") in [e["input"] for e in log if e["status"] == "interrupted"]
