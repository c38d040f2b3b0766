"""The add-on's three layers hold (docs/development.md, "Add-on layout"), checked on its source:
each check also runs on a copy with a planted violation, so it is shown to be able to fail."""

import os
import shutil
import subprocess
import sys

import pytest
from conftest import ADDON
from layering import array_moves_outside_boundary, cycles, long_modules, violations


def test_layers_hold():
    assert violations(ADDON) == []


def test_no_import_cycles():
    assert cycles(ADDON) == []


def test_only_the_boundary_moves_blender_data_into_arrays():
    assert array_moves_outside_boundary(ADDON) == []


def test_long_modules_say_why():
    assert long_modules(ADDON) == []


def test_core_imports_without_blender():
    # In a fresh interpreter: every core/ module imports, and neither bpy nor mathutils comes with it.
    names = [f"addon.core.{p.stem}" for p in sorted((ADDON / "core").glob("*.py")) if p.stem != "__init__"]
    code = ("import importlib, sys\n"
            f"for n in {names!r}: importlib.import_module(n)\n"
            "print(sorted(m for m in ('bpy', 'mathutils', 'gpu', 'bpy_extras') if m in sys.modules))")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ADDON.parent), *sys.path])}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert len(names) >= 8 and out.stdout.strip() == "[]", out.stdout + out.stderr


@pytest.fixture
def planted(tmp_path):
    """A copy of the add-on's source to plant a violation in: plant(relative path, line)."""
    copy = tmp_path / "addon"
    shutil.copytree(ADDON, copy, ignore=shutil.ignore_patterns("__pycache__"))

    def plant(rel, line):
        p = copy / rel
        p.write_text(p.read_text() + "\n" + line + "\n")
        return copy

    return plant


@pytest.mark.parametrize("rel, line, says", [
    ("core/screw.py", "import bpy", "core/ must not import Blender"),
    ("core/screw.py", "from mathutils import Matrix", "core/ must not import Blender"),
    ("core/screw.py", "from ..blender import poses", "core/ imports only core/"),
    ("features/overlay/cache.py", "from ..screw_bake import bake", "a feature must not import another feature"),
    ("features/overlay/cache.py", "from ...features.inertia import store", "a feature must not import another"),
    ("blender/poses.py", "from ..features.screw_bake import bake", "must not import a feature"),
    ("ui/polls.py", "from ..blender import poses", "ui/ takes Blender's UI objects"),
    ("features/rotation_convert/convert.py", "from ...blender.keys import _bezt_view", "private name(s) _bezt_view"),
])
def test_a_planted_violation_is_found(planted, rel, line, says):
    found = violations(planted(rel, line))
    assert len(found) == 1 and says in found[0], found


def test_a_planted_cycle_is_found(planted):
    # a late (function-level) import keeps a cycle alive at run time; it is still one
    root = planted("core/rotation_modes.py", "def _late():\n    from . import screw  # noqa")
    assert cycles(root) == [["addon.core.rotation_modes", "addon.core.screw"]]


def test_a_planted_array_move_is_found(planted):
    code = "def _read(fc, buf):\n    fc.keyframe_points.foreach_get('co', buf)"
    root = planted("features/screw_bake/bake.py", code)
    where = f"addon.features.screw_bake.bake:{_last_line(root)}"
    assert array_moves_outside_boundary(root) == [f"{where} calls foreach_get"]


def test_a_planted_long_module_is_found(planted):
    root = planted("core/findings.py", "\n" * 400)
    assert [m.split(":")[0] for m in long_modules(root)] == ["addon.core.findings"]


def _last_line(root):
    return (root / "features/screw_bake/bake.py").read_text().count("\n")
