"""The preload of a Dask worker that runs batch files (issue 23): `dask worker ... --preload farm_worker`
(scripts/farm-worker passes it). dask_setup runs once in each worker process's main thread: it installs
and enables the extension as scripts/batch does (its own Blender user directory, ROTKIT_BATCH_USER_DIR),
so the add-on's cli.dask_tasks can be imported; the files themselves run in bpy processes of their own
(addon/cli/dask_tasks.py says why). Nothing happens at import: `dask worker` imports the preload in its
own process too, and bpy imported there would be on the workers' sys.path before the real bpy.
Workers starting together take turns (a lock file), as they share the user directory.
"""

import fcntl
import importlib
import os
from pathlib import Path


def dask_setup(worker) -> None:
    user = Path(os.environ.get("ROTKIT_BATCH_USER_DIR", Path(__file__).resolve().parents[1] / "build" / "batch-user"))
    user.parent.mkdir(parents=True, exist_ok=True)
    with open(user.with_name(user.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        import batch  # sets BLENDER_USER_RESOURCES, imports bpy

        batch.ensure_extension()
        importlib.import_module(batch.MODULE + ".cli.dask_tasks")
