"""scripts/setup stops with a message naming a missing prerequisite (checked with PATH shims)."""

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _shim(tmp_path, name, body):
    path = tmp_path / name
    path.write_text("#!/bin/sh\n" + body + "\n")
    path.chmod(0o755)


def _run_setup(tmp_path):
    env = dict(os.environ, PATH=f"{tmp_path}:/usr/bin:/bin")
    return subprocess.run(["bash", str(ROOT / "scripts" / "setup")], capture_output=True, text=True, env=env)


def test_low_disk_is_named(tmp_path):
    _shim(tmp_path, "df", 'echo "Filesystem 1024-blocks Used Available Capacity Mounted"; '
          'echo "/dev/x 1000000 999000 1000 99% /work"')
    r = _run_setup(tmp_path)
    assert r.returncode == 1
    assert "less than 3 GB free on /work (0 MB)" in r.stderr


def test_missing_packages_without_root_are_named(tmp_path):
    # This machine kind has no sudo, so a non-root user cannot install Debian packages.
    _shim(tmp_path, "dpkg-query", "exit 1")  # nothing installed
    _shim(tmp_path, "id", "echo 1000")  # not root
    r = _run_setup(tmp_path)
    assert r.returncode == 1
    assert "not root" in r.stderr
    assert "libglm-dev" in r.stderr and "libosd-dev" in r.stderr
