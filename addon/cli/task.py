"""What every batch subcommand is (Task: its options, outputs and run inside a worker) and the
option value types they share (argparse types: a bad value is a usage error, exit code 2)."""

import argparse
import math
from pathlib import Path


class Task:
    name = ""
    help = ""
    writes_blend = False

    def add_arguments(self, parser):
        pass

    def options(self, args) -> dict:
        """The options that decide this task's output (used for up-to-date checks)."""
        return {}

    def validate(self, args) -> str | None:
        """Why these option values do not go together (a usage error), or None."""
        return None

    def extra_outputs(self, record: Path, options: dict) -> dict:
        """Files the task writes besides its record and the .blend, by name (job["outputs"])."""
        return {}

    def run(self, job) -> dict:
        raise NotImplementedError

    def summary(self, result) -> str:
        """One short line for the human summary."""
        return ""


def object_names(value: str) -> list[str]:
    """--objects takes a comma-separated list (so it cannot swallow the input paths)."""
    names = [n.strip() for n in value.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"needs at least one object name, got {value!r} (leave --objects out "
                                         "for every object)")
    return names


def no_such_objects(names) -> str:
    return f"no object{'s' if len(names) > 1 else ''} named {', '.join(names)} in this file"


def upper(value: str) -> str:
    return value.upper()


def positive(value: str) -> float:
    """A positive, finite number (argparse type: anything else is a usage error, exit code 2)."""
    try:
        x = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not a number") from None
    if not (x > 0 and math.isfinite(x)):
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {value}")
    return x


def positive_int(value: str) -> int:
    try:
        n = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return n
