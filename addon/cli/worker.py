"""A batch worker: one process, bpy imported once, many files.

Reads jobs as JSON lines on stdin; answers each with one line on stdout that
starts with REPLY (Blender prints other lines there too). Every output is
written atomically, so a worker killed mid-file leaves none half-written.
"""

import json
import os
import sys
import time
import traceback
from pathlib import Path

from ..core import blend_files
from . import files
from .tasks import TASKS

REPLY = "@@rotkit-reply@@ "
READY = "@@rotkit-ready@@"  # printed once bpy and the add-on are loaded, before the first job


class OpenError(RuntimeError):
    """A file Blender would not open: the reason in a TD's words (core.blend_files.open_failure);
    `detail` keeps Blender's message whole, for the log."""

    def __init__(self, source: Path, message: str):
        try:
            size = source.stat().st_size
            with open(source, "rb") as f:
                head = f.read(blend_files.HEAD)
                f.seek(max(0, size - blend_files.TAIL))
                tail = f.read()
        except OSError as err:
            super().__init__(f"cannot open: {err.strerror or err} (Blender: {message.strip()})")
        else:
            reason = blend_files.blender_reason(message, str(source))
            super().__init__(f"cannot open: {blend_files.open_failure(head, tail, size, reason)}")
        self.detail = message.strip()


def _missing_libraries():
    import bpy

    return [
        lib.filepath
        for lib in bpy.data.libraries
        if lib.is_missing or not Path(bpy.path.abspath(lib.filepath)).exists()
    ]


# The last outputs this worker wrote: their cached pages are released once written back
# (files.drop_cached), so a run over a library does not fill memory with files it never reads.
_written: list[Path] = []


def _unchanged_since_planned(source: Path, job: dict, when: str) -> None:
    """The input is still the file the batch planned for (whether it needs a backup was decided
    from that): else nothing is written for it."""
    if files.stat_of(source) != job["source"]:
        raise RuntimeError(f"it changed {when}; nothing was written for it (run the batch again)")


def run_job(job: dict, phases: dict) -> dict:
    """Open, run the task, save; phases gets the seconds of open, task, save, record.

    Order: everything that takes space is written under temporary names first (the .blend,
    then its record), then renamed into place, the .blend first. In place, the input must still
    be the file the batch planned for, when opened and again just before it is replaced, and
    its backup is made just before that.
    """
    import bpy

    task = TASKS[job["task"]]
    source = Path(job["input"])
    in_place = bool(job.get("in_place"))
    t = time.perf_counter()
    if in_place:
        _unchanged_since_planned(source, job, "since the batch started")
    try:
        bpy.ops.wm.open_mainfile(filepath=str(source), load_ui=False)
    except RuntimeError as err:
        raise OpenError(source, str(err)) from None
    missing = _missing_libraries()
    if missing:
        raise RuntimeError(f"missing library file(s): {', '.join(missing)}")
    files.drop_cached(source)  # read once: Blender holds its own copy now
    phases["open"] = time.perf_counter() - t
    t = time.perf_counter()
    result = task.run(job)
    phases["task"] = time.perf_counter() - t
    t = time.perf_counter()
    record = {
        "tool": "rotation_toolkit",
        "task": task.name,
        "input": str(source),
        "source": job["source"],
        "options": job["options"],
        "outputs": job["outputs"],
        "run": os.environ.get(files.RUN_ENV, ""),  # which batch wrote it: a stop tells a file just finished
    }
    pending = None
    compress = job["options"].get("compress", "keep")
    # In place, a file the task did not change is left as it is (not rewritten, no backup), unless
    # its compression is to change. The record says so: it is then not a file this tool wrote.
    if task.writes_blend and in_place and not result.get("changed", True) and compress == "keep":
        result = dict(result, not_rewritten=True)
        record["left_as_is"] = job["source"]
    elif task.writes_blend:
        for earlier in _written:  # written back by now, mostly: their pages are freed for this save
            files.drop_cached(earlier)
        out = Path(job["outputs"]["blend"])
        pending = files.PendingBlend(out, compress, job["source"]["size"])
        record["written"] = pending.stat
        phases["save"] = time.perf_counter() - t
        t = time.perf_counter()
    record["result"] = result
    record_path = Path(job["outputs"]["json"])
    record_tmp = files.temp_path_for(record_path)
    try:
        record_tmp.write_text(json.dumps(record, indent=1, default=float))
        if pending is not None:
            if in_place:
                _unchanged_since_planned(source, job, "while it was being converted")
                if job.get("backup"):  # the input as it is, kept before it is replaced
                    files.backup_once(source)
            pending.commit()
            files.drop_cached(pending.final)  # starts writing it back
            _written[:] = [*_written[-3:], pending.final]
        os.replace(record_tmp, record_path)
    finally:
        record_tmp.unlink(missing_ok=True)
        if pending is not None:
            pending.discard()  # nothing left of a save that was not committed
    phases["record"] = time.perf_counter() - t
    return result


def _die_with_the_batch() -> None:
    """Linux: this worker gets SIGTERM when the batch process that started it ends, however it
    ends (a batch killed outright leaves no worker running on its own)."""
    try:
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGTERM))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def serve() -> int:
    _die_with_the_batch()
    if os.getppid() == 1:  # the batch is already gone
        return 0
    sys.stdout.write(READY + "\n")
    sys.stdout.flush()
    for line in sys.stdin:
        if not line.strip():
            continue
        job = json.loads(line)
        t0 = time.perf_counter()
        phases = {}
        try:
            result = run_job(job, phases)
            reply = {"ok": True, "result": result}
        except Exception as err:  # reported per file; the batch goes on
            # Our own errors read as sentences; others keep their type for the log.
            text = str(err) if isinstance(err, (ValueError, RuntimeError)) else f"{type(err).__name__}: {err}"
            reply = {"ok": False, "error": text.strip(),
                     "trace": traceback.format_exc(limit=4)}
            if getattr(err, "detail", None):
                reply["detail"] = err.detail  # what Blender said, whole (the log keeps it)
        reply["seconds"] = time.perf_counter() - t0
        reply["phases"] = {k: round(v, 4) for k, v in phases.items()}
        reply["input"] = job["input"]
        sys.stdout.write("\n" + REPLY + json.dumps(reply, default=float) + "\n")  # on a line of its own
        sys.stdout.flush()
    return 0
