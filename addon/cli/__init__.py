"""Rotation Toolkit's command line: one implementation, two entry points.

- Desktop Blender: `blender -b --command rotation_toolkit <subcommand> ...`
  (registered with bpy.utils.register_cli_command while the add-on is enabled).
- The bpy module, no Blender binary: `scripts/batch <subcommand> ...`.
"""

import argparse
import os
import sys

from . import dask_engine, shards
from .task import positive, positive_int
from .tasks import TASKS

_handle = None


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=os.environ.get("ROTKIT_PROG", "blender -b --command rotation_toolkit"),
        description="Run a Rotation Toolkit task over many .blend files (each in a worker process).",
    )
    sub = parser.add_subparsers(dest="task", required=True, metavar="SUBCOMMAND")
    parser.task_parsers = {}
    for task in TASKS.values():
        p = sub.add_parser(task.name, help=task.help, description=task.help)
        parser.task_parsers[task.name] = p
        p.add_argument("inputs", nargs="+", help=".blend files, folders (searched recursively) or globs")
        p.add_argument("-o", "--output", default="rotkit-out",
                       help="folder for outputs, records and logs (default ./rotkit-out); files inside it are "
                            "never taken as inputs")
        if task.writes_blend:
            p.add_argument("--in-place", action="store_true",
                           help="overwrite the inputs instead of writing copies to --output (a "
                                "<name>.rotkit-backup.blend copy is made first and kept)")
            p.add_argument("--compress", default="keep", type=str.lower, choices=("keep", "zstd", "none"),
                           help="how written .blend files are compressed: as their input (default), zstd "
                                "(about 10x smaller with a key on every frame) or not at all")
        p.add_argument("-j", "--jobs", type=positive_int, default=1, help="worker processes (default 1)")
        p.add_argument("--force", action="store_true",
                       help="redo files whose outputs are up to date, and replace outputs this task did not write "
                            "last (another task's, or changed since)")
        p.add_argument("--timeout", type=positive, default=None, metavar="S", help="give up on a file after S seconds")
        p.add_argument("-q", "--quiet", action="store_true", help="no progress or summary output")
        task.add_arguments(p)
        dask_engine.add_arguments(p)  # --scheduler, --chunk, --tries (issue 23)
        shards.add_arguments(p)  # --shard I/N
    sub.add_parser("merge", help="join the logs and summaries of `--shard I/N` runs in OUTDIR")
    return parser


def main(argv, early_signals=None) -> int:
    argv = list(argv)
    if argv[:1] == ["_worker"]:
        from . import worker

        return worker.serve()
    if argv[:1] == ["merge"]:  # issue 23: scripts/batch merge OUTDIR
        from . import merge

        return merge.main(argv[1:])
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "in_place"):
        args.in_place = False
    task = TASKS[args.task]
    why = task.validate(args) or dask_engine.validate(args)
    if why:
        parser.task_parsers[args.task].error(why)  # a usage error: exit code 2
    from . import runner

    try:
        return runner.run(task, args, early_signals, engine=dask_engine.Farm(args) if args.scheduler else None)
    except (FileNotFoundError, ValueError) as err:
        print(f"rotation_toolkit: error: {err}", file=sys.stderr)
        return 2


def _execute(argv, early_signals=None) -> int:
    """The command line; early_signals: stop signals noted before it ran (scripts/batch notes them from
    its first line on, while bpy is imported), which stop the batch as soon as its log is set up."""
    try:
        return main(argv, early_signals)
    except SystemExit as exit_:  # argparse --help / usage errors
        return exit_.code if isinstance(exit_.code, int) else 1


def register():
    global _handle
    import bpy

    _handle = bpy.utils.register_cli_command("rotation_toolkit", _execute)


def unregister():
    global _handle
    import bpy

    if _handle is not None:
        bpy.utils.unregister_cli_command(_handle)
        _handle = None
