"""The committed stubs are exactly what pybind11-stubgen makes of the built module."""

import os
import pathlib
import subprocess
import sys

import rotkit

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_committed_stubs_are_up_to_date(tmp_path):
    out = tmp_path / "_native.pyi"
    env = dict(
        os.environ, ROTKIT_PYTHONPATH=str(pathlib.Path(rotkit.__file__).parents[1]), PYTHON=sys.executable
    )
    subprocess.run([str(ROOT / "scripts" / "stubs"), str(out)], check=True, env=env, capture_output=True)
    committed = (ROOT / "native" / "python" / "rotkit" / "_native.pyi").read_text()
    assert out.read_text() == committed, (
        "stubs are stale: run scripts/stubs and commit native/python/rotkit/_native.pyi"
    )


def test_stubs_list_every_public_native_name():
    from rotkit import _native

    text = (ROOT / "native" / "python" / "rotkit" / "_native.pyi").read_text()
    for name in [n for n in rotkit.__all__ if hasattr(_native, n)]:
        assert f"def {name}(" in text or f"class {name}" in text or f"{name}:" in text, name
