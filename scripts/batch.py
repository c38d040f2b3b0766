"""Entry point of scripts/batch: the extension's command line through the bpy module.

Installs dist/rotation_toolkit-*.zip into a private Blender user directory
(ROTKIT_BATCH_USER_DIR, default build/batch-user) when it is missing or older
than the zip, enables it, and hands the arguments to its cli.main.
"""

import contextlib
import glob
import importlib
import io
import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
USER_DIR = Path(os.environ.get("ROTKIT_BATCH_USER_DIR", ROOT / "build" / "batch-user")).resolve()
STAMP = USER_DIR / "installed-from.txt"
ZIPS = sorted(glob.glob(str(ROOT / "dist" / "rotation_toolkit-*.zip")))
WANTED = f"{ZIPS[-1]} {os.stat(ZIPS[-1]).st_mtime_ns}" if ZIPS else ""
if not STAMP.is_file() or STAMP.read_text() != WANTED:
    # A rebuilt zip keeps its wheel's version, and Blender does not re-extract a wheel
    # of the same version: start from an empty user directory instead.
    shutil.rmtree(USER_DIR, ignore_errors=True)
USER_DIR.mkdir(parents=True, exist_ok=True)
os.environ["BLENDER_USER_RESOURCES"] = str(USER_DIR)

import bpy  # noqa: E402, I001  (after BLENDER_USER_RESOURCES)
import addon_utils  # noqa: E402

MODULE = "bl_ext.user_default.rotation_toolkit"


def ensure_extension() -> None:
    if not ZIPS:
        sys.exit("batch: no extension zip in dist/: run scripts/build")
    installed = USER_DIR / "extensions" / "user_default" / "rotation_toolkit"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        if not installed.is_dir() or not STAMP.is_file():
            bpy.ops.extensions.package_install_files(filepath=ZIPS[-1], repo="user_default", enable_on_install=True)
            STAMP.write_text(WANTED)
        addon_utils.enable(MODULE, default_set=True)
    if MODULE not in bpy.context.preferences.addons:
        sys.exit(f"batch: could not enable the extension from {ZIPS[-1]}:\n{buf.getvalue()}")


if __name__ == "__main__":
    ensure_extension()
    cli = importlib.import_module(MODULE + ".cli")
    sys.exit(cli._execute(sys.argv[1:]))
