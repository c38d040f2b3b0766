"""Tests of the add-on without Blender: its layering (read from the source) and its core/ logic,
imported as the package `addon` from this checkout with rotkit from the built wheel."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ADDON = ROOT / "addon"
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


@pytest.fixture(scope="session", autouse=True)
def no_blender():
    """core/ must run without Blender: these tests fail if importing it pulled bpy or mathutils in."""
    yield
    leaked = sorted(m for m in ("bpy", "mathutils", "gpu", "bpy_extras") if m in sys.modules)
    assert not leaked, f"the add-on's core imported {leaked}"
