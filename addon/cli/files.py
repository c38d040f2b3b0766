"""Input discovery and atomic, never-half-written outputs."""

import filecmp
import glob
import hashlib
import os
import re
import shutil
import socket
import stat
import tempfile
import time
from pathlib import Path

TMP_MARK = ".rotkit-tmp-"
BACKUP_SUFFIX = ".rotkit-backup.blend"


_BACKUP = re.compile(r"\.rotkit-backup(?:-(\d+))?\.blend$")  # name.rotkit-backup[-N].blend
BLENDER_PATH_MAX = 1023  # bytes: Blender cuts longer paths (FILE_MAX), and would open or write another file


def _is_backup(name: str) -> bool:
    return _BACKUP.search(name) is not None


def _ours(f: Path) -> bool:
    """Files this tool writes itself (temporaries, --in-place backups): never inputs."""
    return TMP_MARK in f.name or _is_backup(f.name)


def too_long(path: Path, margin: int = 0) -> bool:
    """path (plus `margin` bytes for a temporary name) is longer than Blender can take."""
    return len(os.fsencode(str(path))) + margin > BLENDER_PATH_MAX


def discover(inputs, exclude: Path | None = None):
    """(found, missing, refused): (file, relative output path) for every .blend named by
    files, folders (recursive) or globs; the inputs that matched nothing; and
    (file, why) for files named explicitly that are the tool's own (a backup, a
    temporary, or inside the output folder), which are never processed.

    Files found in a folder keep their path below it; loose files and glob hits keep
    their path below the common folder of all of them, so same-named files from
    different folders never share an output. Files under `exclude` (the output
    folder) and the tool's own backups and temporaries are left out, so outputs
    are never read back as inputs. Symbolic links are followed for reading but
    named as found.
    """
    found, missing, loose, refused = {}, [], [], []
    exclude = exclude.resolve() if exclude is not None else None

    def add(f: Path, root: Path | None, explicit=False):
        r = f.resolve()
        inside = exclude is not None and (r == exclude or exclude in r.parents)
        if _ours(r) or inside:
            if explicit:
                why = ("is inside the output folder" if inside else
                       "is a backup made by --in-place (copy it to another name to process it)"
                       if _is_backup(r.name) else "is a temporary file of this tool")
                refused.append((str(f), why))
            return
        if r in found:
            return
        if root is None:
            loose.append((r, f.absolute()))
            found[r] = None
        else:
            found[r] = f.absolute().relative_to(root.absolute())

    def dangling(f: Path) -> bool:
        """f is a symbolic link to nothing: recorded as refused (a failing input, not a crash)."""
        if f.is_symlink() and not f.exists():
            refused.append((str(f), f"is a symbolic link to {os.readlink(f)}, which does not exist"))
            return True
        return False

    for item in inputs:
        p = Path(item)
        if p.is_dir():
            for f in sorted(p.rglob("*.blend")):
                if not dangling(f) and f.is_file():  # a folder named *.blend is searched, not taken
                    add(f, p)
        elif p.is_file():
            add(p, None, explicit=True)
        elif not dangling(p):
            hits = sorted(glob.glob(item, recursive=True))
            if not hits:
                missing.append(item)
            for h in hits:
                hp = Path(h)
                if not dangling(hp) and hp.is_file():
                    add(hp, None)
    if loose:
        base = Path(os.path.commonpath([str(a.parent) for _, a in loose]))
        for r, a in loose:
            found[r] = a.relative_to(base)
    return list(found.items()), missing, refused


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def stat_of(path: Path) -> dict:
    """The size and modification time by which records know a file."""
    st = path.stat()
    return {"mtime_ns": st.st_mtime_ns, "size": st.st_size}


RUN_ENV = "ROTKIT_BATCH_RUN"  # the run's id, "<time>-<pid of the batch>": in every temporary's name


def run_id() -> str:
    return os.environ.get(RUN_ENV, f"solo-{os.getpid()}")


def temp_path_for(final: Path, suffix: str = "") -> Path:
    """A new, unique, empty file beside final, named so that remove_temporaries finds it:
    .<final's name>.rotkit-tmp-<run id>-<random><suffix>, so a run removes only its own.

    Its permissions are those of an ordinarily created file (mkstemp's are 0600),
    so the renamed output is readable like any other file.
    """
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{final.name}{TMP_MARK}{run_id()}-", suffix=suffix, dir=final.parent)
    os.close(fd)
    os.chmod(name, 0o666 & ~_umask())
    return Path(name)


def atomic_write_text(final: Path, text: str) -> None:
    tmp = temp_path_for(final)
    try:
        tmp.write_text(text)
        os.replace(tmp, final)
    finally:
        tmp.unlink(missing_ok=True)


# Blender's save error names errno as it is after its clean-up, not the write's: a full disk
# comes out as one of these.
_STALE_ERRORS = ("File exists", "Success")


def save_error(folder: Path, blender_says: str, input_size: int = 0) -> str:
    """The message for a failed save: a device with less free space than the input (or 1 MiB),
    or one Blender's stale message points to, is named as probably full, with its free space."""
    text = blender_says.removeprefix("Error: ").strip()
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        free = None
    if free is not None and free < max(1 << 20, input_size):
        return (f"cannot write the output: no space left on the device ({free / 2**20:.1f} MiB free in {folder}, "
                f"the input alone is {input_size / 2**20:.1f} MiB); nothing was written (Blender said: {text})")
    if free is not None and text in _STALE_ERRORS:
        return (f"cannot write the output in {folder}: probably no space left on the device ({free / 2**20:.1f} MiB "
                f"free after the failed write; the output may be much larger than the input); nothing was "
                f"written (Blender said: {text})")
    return f"cannot write the output in {folder}: {text}; nothing was written"


class PendingBlend:
    """The open file saved beside final under a temporary name: commit() renames it into place,
    discard() removes it. Saved first, so everything that needs space is written before any
    output is replaced."""

    def __init__(self, final: Path, compress: str = "keep", input_size: int = 0):
        import bpy

        self.final = final
        self.tmp = temp_path_for(final, suffix=".blend")
        try:
            # Without a `compress` argument Blender keeps the opened file's own setting, so a
            # compressed input gives a compressed output and an uncompressed one stays so.
            extra = {} if compress == "keep" else {"compress": compress == "zstd"}
            try:
                bpy.ops.wm.save_as_mainfile(filepath=str(self.tmp), copy=True, check_existing=False, **extra)
            except RuntimeError as err:
                raise RuntimeError(save_error(final.parent, str(err), input_size)) from None
            if not self.tmp.is_file() or self.tmp.stat().st_size == 0:
                raise RuntimeError(f"Blender did not write {self.tmp}")
            if final.exists():  # in place: the file keeps its permissions
                os.chmod(self.tmp, stat.S_IMODE(final.stat().st_mode))
        except BaseException:
            self.discard()
            raise
        finally:
            for stray in self.tmp.parent.glob(glob.escape(self.tmp.name) + "?*"):  # Blender's .blend1 / @ files
                stray.unlink(missing_ok=True)
        self.stat = stat_of(self.tmp)  # kept by the rename

    def commit(self) -> None:
        os.replace(self.tmp, self.final)

    def discard(self) -> None:
        self.tmp.unlink(missing_ok=True)


def drop_cached(path: Path) -> None:
    """Tell the kernel that path's cached pages will not be read again (posix_fadvise
    DONTNEED; a hint, errors ignored). Clean pages are released at once; dirty ones start
    writing back and are released by a later call, once written. The file is unchanged.

    Why: a batch reads each input and writes each output once. Cached, they would fill
    memory, and every new page the kernel has to find costs time (on the VMs this was
    built on, ~11 us for a page the host has taken back: 0.8 s for a 289 MB save).
    """
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
    except (OSError, AttributeError):
        pass
    finally:
        os.close(fd)


def backup_once(path: Path) -> Path:
    """A backup of path as it is now: path.rotkit-backup.blend, or, when that holds an earlier
    state (a later --in-place run on a changed file), the next free .rotkit-backup-N.blend. An
    identical backup is reused. Every earlier state is kept."""
    first = path.with_name(path.stem + BACKUP_SUFFIX)
    numbered = {}
    for p in path.parent.glob(f"{glob.escape(path.stem)}.rotkit-backup-*.blend"):
        m = _BACKUP.search(p.name)
        if m and m.group(1) and p.name[:m.start()] == path.stem:
            numbered[int(m.group(1))] = p
    existing = ([first] if first.exists() else []) + [numbered[n] for n in sorted(numbered)]
    size = path.stat().st_size
    for backup in reversed(existing):  # the newest first: the likeliest to be the same
        if backup.stat().st_size == size and filecmp.cmp(path, backup, shallow=False):
            return backup
    backup = first if not existing else path.with_name(
        f"{path.stem}.rotkit-backup-{max(numbered, default=1) + 1}.blend")  # after the highest: in order
    tmp = temp_path_for(backup)
    try:
        shutil.copy2(path, tmp)
        os.replace(tmp, backup)
    finally:
        tmp.unlink(missing_ok=True)
    return backup


# run id "<time>-<pid>-h<host>" ("<time>-<pid>" before farms): a pid only says something on its own machine
_TMP_RUN = re.compile(re.escape(TMP_MARK) + r"([0-9T]+)-(\d+)-(?:(h[0-9a-f]{8})-)?")


def host_tag() -> str:
    """This machine in a run id: 'h' and 8 hex digits of its name's hash."""
    return "h" + hashlib.sha1(socket.gethostname().encode()).hexdigest()[:8]


def new_run_id() -> str:
    """A batch run's id, "<time>-<pid>-h<host>": in its temporaries' names, records and log lines."""
    return f"{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}-{host_tag()}"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # someone else's: alive
        return True
    return True


def remove_job_temporaries(job: dict, run: str | None = None) -> int:
    """Delete the temporary files run (this one by default) left for job's outputs: those of a
    worker that died mid-file (timed out or crashed). Every temporary is named after the output
    it becomes (temp_path_for), in place also a backup of the input, so other files' are kept."""
    mark = TMP_MARK + (run or run_id()) + "-"
    starts: dict[Path, list[str]] = {}
    for final in map(Path, job["outputs"].values()):
        starts.setdefault(final.parent, []).append(f".{final.name}{mark}")  # also Blender's .blend1 beside it
    if job.get("in_place"):
        src = Path(job["input"])
        starts.setdefault(src.parent, []).append(f".{src.stem}{BACKUP_SUFFIX.removesuffix('.blend')}")
    n = 0
    for folder, names in starts.items():
        for p in folder.glob(f".*{glob.escape(mark)}*"):
            if any(p.name.startswith(name) for name in names) and p.is_file():
                p.unlink(missing_ok=True)
                n += 1
    return n


def remove_temporaries(folder: Path, run: str | None = None, recursive: bool = True) -> int:
    """Delete the temporary files of run (a run id) under folder, or, with run None, those of
    runs of this machine whose batch process is gone (left by a killed batch); never another
    live run's, nor those of runs started on other machines (shards writing the same folder)."""
    n = 0
    if not folder.is_dir():
        return n
    for p in (folder.rglob if recursive else folder.glob)(f"*{TMP_MARK}*"):
        m = _TMP_RUN.search(p.name)
        if run is not None:
            mine = TMP_MARK + run + "-" in p.name
        else:
            mine = m is not None and m.group(3) in (None, host_tag()) and not _alive(int(m.group(2)))
        if mine and p.is_file():
            p.unlink(missing_ok=True)
            n += 1
    return n
