"""The committed stubs are exactly what pybind11-stubgen makes of the built module."""

import os
import pathlib
import re
import subprocess
import sys

import rotkit

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUBS = ROOT / "native" / "python" / "rotkit" / "_native.pyi"


def _generate(out, modpath):
    env = dict(os.environ, ROTKIT_PYTHONPATH=str(modpath), PYTHON=sys.executable)
    subprocess.run([str(ROOT / "scripts" / "stubs"), str(out)], check=True, env=env, capture_output=True)
    return out.read_text()


def test_committed_stubs_are_up_to_date(tmp_path):
    generated = _generate(tmp_path / "_native.pyi", pathlib.Path(rotkit.__file__).parents[1])
    assert generated == STUBS.read_text(), (
        "stubs are stale: run scripts/stubs and commit native/python/rotkit/_native.pyi"
    )


def test_stubs_are_the_same_whatever_opensubdiv_the_build_links(tmp_path):
    # A build on another OS links another OpenSubdiv, and OPENSUBDIV_VERSION says so: the module
    # is imported here as that build would be (its version patched in first, by sitecustomize).
    site = tmp_path / "site"
    site.mkdir()
    (site / "rotkit").symlink_to(pathlib.Path(rotkit.__file__).parent)
    (site / "sitecustomize.py").write_text("import rotkit._native\nrotkit._native.OPENSUBDIV_VERSION = 'v9_8_7'\n")
    generated = _generate(tmp_path / "_native.pyi", site)
    assert "v9_8_7" not in generated
    assert generated == STUBS.read_text()
    assert "\nOPENSUBDIV_VERSION: str\n" in generated


def test_stubs_list_every_public_native_name():
    from rotkit import _native

    text = STUBS.read_text()
    for name in [n for n in rotkit.__all__ if hasattr(_native, n)]:
        assert f"def {name}(" in text or f"class {name}" in text or f"{name}:" in text, name


def test_stub_signatures_carry_real_types():
    # Arrays in, typed arrays (or tuples of them, or the result classes) out: no typing.Any, no bare tuple.
    signatures = [line for line in STUBS.read_text().splitlines() if line.lstrip().startswith("def ")]
    assert len(signatures) > 50
    assert [s for s in signatures if "typing.Any" in s] == []
    assert [s for s in signatures if re.search(r"-> tuple:|-> typing\.Any:|-> object:", s)] == []
    functions = [s for s in signatures if s.startswith("def ")]
    assert all("numpy.typing.ArrayLike" in s for s in functions), [s for s in functions if "ArrayLike" not in s]


def test_docstrings_have_numpydoc_parameters_and_returns_with_shapes():
    from rotkit import _native

    for name in rotkit.__all__:
        fn = getattr(_native, name, None)
        if not callable(fn) or isinstance(fn, type):
            continue
        doc = fn.__doc__
        assert "\nParameters\n----------\n" in doc, name
        assert "\nReturns\n-------\n" in doc, name
        params = doc.split("\nParameters\n----------\n")[1].split("\nReturns\n")[0]
        # Every parameter of the signature is described (alone or with its kin: "a, b : ...").
        first = doc.splitlines()[0]
        for arg in re.findall(r"[(,] ?(\w+):", first):
            assert re.search(rf"^(\w+, )*{arg}(, \w+)* : ", params, re.M), (name, arg)
        # Array arguments state their shape, e.g. "q : (..., 4) array_like, [w, x, y, z]".
        for line in re.findall(r"^\S.* : .*array_like.*$", params, re.M):
            assert re.search(r" : \(.*\) array_like|: array_like$", line), (name, line)
