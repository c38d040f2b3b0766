"""Entry point of scripts/batch: the extension's command line through the bpy module.

Installs dist/rotation_toolkit-*.zip into a private Blender user directory
(ROTKIT_BATCH_USER_DIR, default build/batch-user) when it is missing or older
than the zip, enables it, and hands the arguments to its cli.main.

Ctrl-C, SIGTERM and SIGHUP are noted from the first line on (importing bpy takes about a second;
an exception raised into the middle of it breaks the import, or crashes Blender's C code) and
handed to the batch, which stops as soon as its log is set up: the promised exit code, a summary,
and a log line for every file (status not_started).
"""

import signal

EARLY_SIGNALS = []  # stop signals that came while the tool started


def _note(signum, frame):
    EARLY_SIGNALS.append(signum)


for _sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
    # SIGHUP ignored when the tool starts stays ignored: `nohup` asks that a closed terminal not stop
    # the run (the batch's own rule too). Not so SIGINT: bash starts the background job it runs this
    # as (scripts/batch) with SIGINT ignored, and passes the user's Ctrl-C on to it.
    if _sig != signal.SIGHUP or signal.getsignal(_sig) is not signal.SIG_IGN:
        signal.signal(_sig, _note)


def _tell_the_wrapper() -> None:
    """scripts/batch holds stop signals until it knows these handlers are in place: tell it (SIGUSR1),
    and ask for SIGTERM should it be killed outright (Linux), which then stops the batch cleanly."""
    import os

    name = os.environ.pop("ROTKIT_READY_SIGNAL", "")
    if not name:  # run as `python scripts/batch.py`: no wrapper
        return
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != 1:
        os.kill(os.getppid(), getattr(signal, f"SIG{name}"))


_tell_the_wrapper()

import contextlib  # noqa: E402  (after the signal handlers)
import glob  # noqa: E402
import importlib  # noqa: E402
import io  # noqa: E402
import os  # noqa: E402
import shutil  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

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
    code = cli._execute(sys.argv[1:], early_signals=EARLY_SIGNALS)
    # The run is over and its summary written: a stop from now on changes nothing. Ignored, it
    # cannot end the process with 128 + its number during Blender's teardown either (Python's
    # finalization sets the handlers it installed back to the default, which would kill us, but
    # leaves ignored signals ignored), so the exit code is the run's.
    for _sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(_sig, signal.SIG_IGN)
    if bpy.app.version[:2] == (4, 2):
        # bpy 4.2 as a module crashes after Python is finalized (a segmentation fault in bpy_class_free)
        # when a registered property has an update callback, as the add-on's do: the work is done and
        # written, so leave without the exit handlers, with the tool's own exit code.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code if isinstance(code, int) else 1)
    sys.exit(code)
