"""A batch worker: one process, bpy imported once, many files.

Reads jobs as JSON lines on stdin; answers each with one line on stdout that
starts with REPLY (Blender prints other lines there too). Every output is
written atomically, so a worker killed mid-file leaves none half-written.
"""

import json
import sys
import time
import traceback
from pathlib import Path

from . import files
from .tasks import TASKS

REPLY = "@@rotkit-reply@@ "
READY = "@@rotkit-ready@@"  # printed once bpy and the add-on are loaded, before the first job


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


def run_job(job: dict, phases: dict) -> dict:
    """Open, run the task, save; phases gets the seconds of open, task, save, record."""
    import bpy

    task = TASKS[job["task"]]
    source = Path(job["input"])
    t = time.perf_counter()
    try:
        bpy.ops.wm.open_mainfile(filepath=str(source), load_ui=False)
    except RuntimeError as err:
        raise RuntimeError(f"cannot open: {str(err).removeprefix('Error: ').strip()}") from None
    missing = _missing_libraries()
    if missing:
        raise RuntimeError(f"missing library file(s): {', '.join(missing)}")
    files.drop_cached(source)  # read once: Blender holds its own copy now
    phases["open"] = time.perf_counter() - t
    t = time.perf_counter()
    result = task.run(job)
    phases["task"] = time.perf_counter() - t
    t = time.perf_counter()
    # In place, a file the task did not change is left as it is: not rewritten, no backup.
    unchanged_in_place = job.get("in_place") and not result.get("changed", True)
    if task.writes_blend and not unchanged_in_place:
        for earlier in _written:  # written back by now, mostly: their pages are freed for this save
            files.drop_cached(earlier)
        if job.get("backup"):  # in place: the input as it is, kept before it is replaced
            files.backup_once(source)
        out = Path(job["outputs"]["blend"])
        files.atomic_save_blend(out, job["options"].get("compress", "keep"), job["source"]["size"])
        files.drop_cached(out)  # starts writing it back
        _written[:] = [*_written[-3:], out]
        phases["save"] = time.perf_counter() - t
    elif unchanged_in_place:
        result = dict(result, not_rewritten=True)
    t = time.perf_counter()
    record = {
        "tool": "rotation_toolkit",
        "task": task.name,
        "input": str(source),
        "source": job["source"],
        "options": job["options"],
        "outputs": job["outputs"],
        "result": result,
    }
    if task.writes_blend:
        st = Path(job["outputs"]["blend"]).stat()
        record["written"] = {"mtime_ns": st.st_mtime_ns, "size": st.st_size}
    files.atomic_write_text(Path(job["outputs"]["json"]), json.dumps(record, indent=1, default=float))
    phases["record"] = time.perf_counter() - t
    return result


def serve() -> int:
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
        reply["seconds"] = time.perf_counter() - t0
        reply["phases"] = {k: round(v, 4) for k, v in phases.items()}
        reply["input"] = job["input"]
        sys.stdout.write("\n" + REPLY + json.dumps(reply, default=float) + "\n")  # on a line of its own
        sys.stdout.flush()
    return 0
