"""`--scheduler` from a desktop Blender (issue 23): Debian 13's `blender` 4.3 (the system Python 3.13)
runs `blender -b --command rotation_toolkit report ... --scheduler tcp://127.0.0.1:PORT` against a
real `dask scheduler` and real Dask workers (scripts/farm-worker, the bpy module of the chroot's
venv), started here on loopback and torn down here. Its outputs, summary, log and exit code are
those of a local run (`-j 2`) of the same Blender on the same files.

Blender's Python gets `distributed` the way docs/farm.md says: in the user scripts' `modules`
folder, which Blender puts on sys.path (it ignores PYTHONPATH). Here that folder is filled with the
venv's installed copies of distributed and its requirements (the pinned versions, what
`pip install --target` would put there; no network), never numpy, which Blender has its own of.
"""

import importlib.metadata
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
from packaging.requirements import Requirement

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SUMMARY_KEYS = ("task", "files", "ok", "skipped", "failed", "done_files", "skipped_files", "failures")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def requirements_of(name: str, seen: set[str]) -> None:
    """name and every distribution it requires (markers evaluated for this Python, no extras)."""
    key = name.lower().replace("_", "-")
    if key in seen:
        return
    seen.add(key)
    for text in importlib.metadata.distribution(name).requires or []:
        req = Requirement(text)
        if req.marker is None or req.marker.evaluate({"extra": ""}):
            requirements_of(req.name, seen)


def link_distributions(names: list[str], modules: Path) -> list[str]:
    """Symlink the installed files of these distributions (top-level packages, modules and their
    .dist-info) into modules/, as `pip install --target modules` would lay them out."""
    seen: set[str] = set()
    for name in names:
        requirements_of(name, seen)
    assert "numpy" not in seen, "distributed now requires numpy: it would shadow Blender's own"
    modules.mkdir(parents=True, exist_ok=True)
    for key in sorted(seen):
        dist = importlib.metadata.distribution(key)
        tops = {Path(str(f)).parts[0] for f in dist.files or [] if not str(f).startswith("..")}
        for top in tops:
            src = Path(dist.locate_file(top))
            if src.exists() and not (modules / top).exists() and top != "__pycache__":
                (modules / top).symlink_to(src)
    return sorted(seen)


def blender(env, *args, timeout=300):
    return subprocess.run(["blender", *map(str, args)], capture_output=True, text=True, env=env, timeout=timeout)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("cluster"))  # its workers start while the desktop is set up
    try:
        yield c
    finally:
        c.close()


@pytest.fixture(scope="module")
def desktop(tmp_path_factory, cluster):
    assert shutil.which("blender"), "blender is not installed: run scripts/setup_chroot"
    zip_path = os.environ.get("ROTKIT_EXTENSION_ZIP") or str(max(ROOT.glob("dist/rotation_toolkit-*.zip")))
    tmp = tmp_path_factory.mktemp("farm-desktop")
    user = tmp / "user"
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(user), HOME=str(tmp))
    env.pop("DISPLAY", None)
    r = blender(env, "--command", "extension", "install-file", "-r", "user_default", "-e", zip_path)
    assert r.returncode == 0, r.stdout + r.stderr
    # docs/farm.md's setup step: distributed in Blender's user scripts/modules folder.
    where = blender(env, "-b", "--python-expr",
                    "import bpy; print('@@' + bpy.utils.user_resource('SCRIPTS', path='modules'))")
    modules = Path(next(line[2:] for line in where.stdout.splitlines() if line.startswith("@@")))
    assert modules.is_relative_to(user), modules
    # Before it: a usage error that says where distributed goes.
    r = blender(env, "-b", "--command", "rotation_toolkit", "report", tmp, "-o", tmp / "none", "--scheduler",
                "tcp://127.0.0.1:1")
    assert r.returncode == 2 and f"install it into {modules}" in r.stderr, r.stdout + r.stderr
    linked = link_distributions(["distributed"], modules)
    assert {"dask", "distributed", "tornado", "cloudpickle"} <= set(linked)
    check = blender(env, "-b", "--python-expr",
                    "import distributed, numpy, sys; print('@@', distributed.__version__, distributed.__file__, "
                    "numpy.__file__)")
    line = next((x for x in check.stdout.splitlines() if x.startswith("@@")), None)
    assert line, check.stdout + check.stderr
    _, version, dist_file, numpy_file = line.split()
    assert version == importlib.metadata.version("distributed") and dist_file.startswith(str(modules))
    assert not numpy_file.startswith(str(modules))  # Blender's own numpy
    # The sample files, written by this Blender (the workers' newer bpy reads them too).
    inputs = tmp / "in"
    r = blender(env, "-b", "--python-exit-code", "1", "--python-expr",
                f"import sys; sys.path.insert(0, {str(ROOT / 'scripts')!r}); import samples; "
                f"samples.write_samples({str(inputs)!r})")
    assert r.returncode == 0, r.stdout + r.stderr
    (inputs / "broken.blend").write_bytes(b"BLENDER-v403" + b"\0" * 500)  # fails alike in both runs
    for i, src in enumerate(sorted(inputs.glob("[a-z]*_*.blend"))):
        shutil.copy(src, inputs / f"copy{i}.blend")
    cluster.wait_for(2)
    return {"env": env, "tmp": tmp, "inputs": inputs}


class Cluster:
    """A `dask scheduler` and scripts/farm-worker (2 Dask workers, 1 thread each) on 127.0.0.1."""

    def __init__(self, tmp: Path):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        dask = str(Path(sys.executable).parent / "dask")  # the chroot venv: bpy 5.x and distributed
        env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp / "worker-user"), ROTKIT_PYTHON=sys.executable)
        env.pop("BLENDER_USER_RESOURCES", None)
        self.logs = [open(tmp / "scheduler.log", "w"), open(tmp / "workers.log", "w")]
        self.scheduler = subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(self.port), "--no-dashboard"],
            stdout=subprocess.DEVNULL, stderr=self.logs[0], start_new_session=True)
        self.workers = subprocess.Popen(
            [str(ROOT / "scripts" / "farm-worker"), self.address, "--nworkers", "2", "--host", "127.0.0.1",
             "--no-dashboard", "--death-timeout", "30"],
            stdout=subprocess.DEVNULL, stderr=self.logs[1], env=env, start_new_session=True)
        self.workers_log = tmp / "workers.log"

    def wait_for(self, n: int, timeout: float = 180) -> None:
        from distributed import Client

        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                with Client(self.address, timeout=10, set_as_default=False) as c:
                    if len(c.scheduler_info(n_workers=-1)["workers"]) >= n:
                        return
            except OSError:
                pass
            assert self.workers.poll() is None, self.workers_log.read_text()[-3000:]
            time.sleep(1)
        raise AssertionError(f"{n} workers did not join in {timeout} s:\n{self.workers_log.read_text()[-3000:]}")

    def close(self) -> None:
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
        for f in self.logs:
            f.close()


def log_of(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "rotkit-batch.jsonl").read_text().splitlines()]


def test_a_desktop_blender_runs_the_batch_on_a_dask_cluster_as_it_runs_it_locally(desktop, cluster):
    env, tmp, inputs = desktop["env"], desktop["tmp"], desktop["inputs"]
    local, farm = tmp / "local", tmp / "farm"
    cmd = ("-b", "--command", "rotation_toolkit", "report", inputs)
    a = blender(env, *cmd, "-o", local, "-j", "2")
    b = blender(env, *cmd, "-o", farm, "--scheduler", cluster.address, "--chunk", "2")
    n = len(list(inputs.glob("*.blend")))
    assert a.returncode == b.returncode == 1, (a.stdout + a.stderr, b.stdout + b.stderr)  # broken.blend
    for r in (a, b):
        assert f"{n} file(s): {n - 1} done, 0 up to date, 1 failed" in r.stdout, r.stdout + r.stderr
    sa, sb = (json.loads((d / "summary-report.json").read_text()) for d in (local, farm))
    assert {k: sa[k] for k in SUMMARY_KEYS} == {k: sb[k] for k in SUMMARY_KEYS}
    names = sorted(p.name for p in local.glob("*.report.json"))
    assert len(names) == n - 1 and names == sorted(p.name for p in farm.glob("*.report.json"))
    for name in names:
        x, y = json.loads((local / name).read_text()), json.loads((farm / name).read_text())
        for k in ("result", "options", "source", "input", "task"):
            assert x[k] == y[k], (name, k)
    assert sorted(e["input"] for e in log_of(farm)) == sorted(e["input"] for e in log_of(local))
    # Really on the cluster: the files ran in the workers' bpy processes, whose logs are in the output.
    assert list(farm.glob("worker-farm-*.log")) and not list(farm.glob("worker-[0-9]*.log"))
    progress = [line for line in b.stderr.splitlines() if line.startswith("[")]
    assert len(progress) == n and progress[-1].startswith("[" + "#" * 24 + f"] {n}/{n}"), b.stderr
    assert not [p for p in farm.rglob("*") if ".rotkit-tmp-" in p.name]
    # A re-run on the cluster skips what is up to date, as locally.
    again = blender(env, *cmd, "-o", farm, "--scheduler", cluster.address)
    assert again.returncode == 1 and f"0 done, {n - 1} up to date, 1 failed" in again.stdout, again.stdout
