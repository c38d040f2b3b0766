"""Headless Blender test session.

Before bpy is imported, BLENDER_USER_RESOURCES points at a fresh temporary
folder, so Blender's user directory is isolated. At session start the built
extension zip (ROTKIT_EXTENSION_ZIP, else dist/rotation_toolkit-*.zip) is
installed through Blender's own extension API and enabled; every Blender test
then uses the add-on and the rotkit wheel exactly as a user's Blender would.
"""

import contextlib
import glob
import importlib.util
import io
import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

assert "bpy" not in sys.modules, "tests/blender must run in their own process (bpy imported too early)"
USER_DIR = Path(tempfile.mkdtemp(prefix="rotkit-blender-user-"))
os.environ["BLENDER_USER_RESOURCES"] = str(USER_DIR)

import bpy  # noqa: E402, I001  (must come after the environment is set)
import addon_utils  # noqa: E402  (importable once bpy is)

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))  # blender_session.add_armature, samples
REPO = "user_default"
MODULE = f"bl_ext.{REPO}.rotation_toolkit"


def _zip_path() -> Path:
    env = os.environ.get("ROTKIT_EXTENSION_ZIP")
    if env:
        return Path(env).resolve()
    hits = sorted(glob.glob(str(ROOT / "dist" / "rotation_toolkit-*.zip")))
    if not hits:
        raise RuntimeError("no extension zip: run scripts/build first")
    return Path(hits[-1])


class Installed:
    """What the session-start install saw (read by tests/blender/test_install.py)."""

    zip_path: Path
    rotkit_findable_before: bool
    output: str
    result: set
    handlers_before: dict


def handler_snapshot() -> dict:
    """Every app handler list and the draw handlers we could leave, by name."""
    snap = {}
    for name in dir(bpy.app.handlers):
        value = getattr(bpy.app.handlers, name)
        if isinstance(value, list):
            snap[name] = [getattr(f, "__module__", "") for f in value]
    return snap


def install_extension() -> None:
    Installed.zip_path = _zip_path()
    Installed.handlers_before = handler_snapshot()
    Installed.rotkit_findable_before = importlib.util.find_spec("rotkit") is not None
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        Installed.result = bpy.ops.extensions.package_install_files(
            filepath=str(Installed.zip_path), repo=REPO, enable_on_install=True
        )
    Installed.output = buf.getvalue()
    # The installer reports most failures as printed ERROR lines, not exceptions.
    errors = [line for line in Installed.output.splitlines() if line.startswith("ERROR")]
    if errors or MODULE not in bpy.context.preferences.addons:
        raise RuntimeError(f"installing {Installed.zip_path} failed:\n{Installed.output}")


def pytest_sessionstart(session):
    install_extension()


def pytest_sessionfinish(session, exitstatus):
    if MODULE in bpy.context.preferences.addons:
        addon_utils.disable(MODULE, default_set=True)
    shutil.rmtree(USER_DIR, ignore_errors=True)


@pytest.fixture
def scene():
    """An empty scene in Object Mode (the add-on stays enabled)."""
    bpy.ops.wm.read_homefile(use_empty=True)
    yield bpy.context.scene
    bpy.ops.wm.read_homefile(use_empty=True)



def select_only(*obs):
    """Select exactly these objects, the first active. (The view layer is updated first: objects
    linked since its last update get their bases then, and selecting before that does nothing.)"""
    import bpy

    bpy.context.view_layer.update()
    names = {o.name for o in obs}
    for o in bpy.context.view_layer.objects:
        o.select_set(o.name in names)
    bpy.context.view_layer.objects.active = obs[0]


def share_action(scene, name, mode, action):
    """A new empty in rotation mode `mode` animated by `action` (through its first slot on 4.4+)."""
    import bpy

    ob = bpy.data.objects.new(name, None)
    scene.collection.objects.link(ob)
    ob.rotation_mode = mode
    ob.animation_data_create()
    ob.animation_data.action = action
    if hasattr(ob.animation_data, "action_slot"):
        ob.animation_data.action_slot = action.slots[0]
    return ob

def rotation_angle(a, b) -> float:
    """Angle in [0, pi] between two rotations given as quaternions (mathutils or [w, x, y, z]), in
    float64 from their components. (mathutils' rotation_difference().angle works in float32 and
    reads every difference below ~5e-4 rad as 0: a test against it cannot fail there.)"""
    import numpy as np

    p, q = np.array(list(a), dtype=np.float64), np.array(list(b), dtype=np.float64)
    p, q = p / np.linalg.norm(p), q / np.linalg.norm(q)
    if np.dot(p, q) < 0:
        q = -q
    return float(4 * np.arctan2(np.linalg.norm(p - q), np.linalg.norm(p + q)))


def operator_reports(op, **kwargs):
    """Run an operator and return (result, printed report lines)."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        try:
            result = op(**kwargs)
        except RuntimeError as err:  # operators that report ERROR raise in background mode
            result = {"ERROR"}
            print(str(err))
    return result, buf.getvalue()


def select_bone(pb, state: bool = True) -> None:
    """Select a pose bone: PoseBone.select on 5.0+, Bone.select before (removed in 5.0)."""
    if hasattr(pb, "select"):
        pb.select = state
    else:
        pb.bone.select = state


def fcurves(ob):
    """The F-curves animating ob, through the add-on's action API (Action.fcurves is gone in 5.0;
    on 4.4+ they are the channelbag of ob's slot)."""
    return addon_module("blender.action_api").fcurves(ob)


def new_fcurve(ob, data_path: str, index: int = 0):
    """ob's F-curve for (data_path, index), made (with its action, and slot on 4.4+) when missing."""
    return addon_module("blender.action_api").ensure_fcurve(ob, data_path, index)


def addon_module(name: str):
    """A submodule of the installed add-on, e.g. addon_module("blender.keys")."""
    import importlib

    return importlib.import_module(f"{MODULE}.{name}")


def relink_from_library(scene, ob, lib_path):
    """Move ob into a library file at lib_path and link it back into scene: a linked object."""
    import bpy

    name = ob.name
    bpy.data.libraries.write(str(lib_path), {ob})
    bpy.data.objects.remove(ob)
    with bpy.data.libraries.load(str(lib_path), link=True) as (_src, dst):
        dst.objects = [name]
    scene.collection.objects.link(dst.objects[0])
    return dst.objects[0]
