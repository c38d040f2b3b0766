"""The batch subcommands. Each runs inside a worker with the input file open.

A task declares its options (argparse), whether it writes a .blend, and a
`run(job)` that returns a JSON-able result. The runner writes every task's
record (<output>.<task>.json) and, for tasks that change the file, the
.blend itself, both atomically.
"""

from .. import analysis


class Task:
    name = ""
    help = ""
    writes_blend = False

    def add_arguments(self, parser):
        pass

    def options(self, args) -> dict:
        """The options that decide this task's output (used for up-to-date checks)."""
        return {}

    def run(self, job) -> dict:
        raise NotImplementedError

    def summary(self, result) -> str:
        """One short line for the human summary."""
        return ""


class ReportTask(Task):
    name = "report"
    help = "rotation modes, animated channels, gimbal-lock frames, antipodal quaternion keys, open rigid bodies"

    def add_arguments(self, parser):
        parser.add_argument("--gimbal-threshold", type=float, default=5.0, metavar="DEG",
                            help="report frames whose middle Euler angle is within DEG of +-90 degrees (default 5)")

    def options(self, args):
        return {"gimbal_threshold": args.gimbal_threshold}

    def run(self, job):
        return analysis.report(job["options"]["gimbal_threshold"])

    def summary(self, result):
        gimbal = sum(
            len(t.get("gimbal_lock_frames", []))
            for o in result["objects"].values()
            for t in o.get("rotation_animation", {}).values()
        )
        antipodal = sum(
            len(t.get("antipodal_key_pairs", []))
            for o in result["objects"].values()
            for t in o.get("rotation_animation", {}).values()
        )
        modes = ", ".join(f"{k} {v}" for k, v in result["rotation_modes"].items())
        return (f"modes: {modes}; gimbal-lock ranges {gimbal}; antipodal key pairs {antipodal}; "
                f"open rigid bodies {len(result['open_meshes_with_rigid_body'])}")


TASKS = {t.name: t for t in (ReportTask(),)}
