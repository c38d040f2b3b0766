"""`--shard I/N` (issue 23): a deterministic part of the inputs, for command-line farms.

N farm tasks each run `... --shard I/N` (I = 1..N) over the same inputs; together they cover every
file once. The inputs found are sorted by their output path (their path below the folder or glob
they were found in) and the k-th distinct output path goes to shard (k mod N) + 1, so files that
would write the same outputs land in the same shard (which refuses the second, as one run does).
Inputs that name nothing, or that are refused as the tool's own files, are reported by shard 1.
Each shard writes its own log and summary (two machines never append to one file); `merge`
(merge.py) joins them.
"""

import argparse
import os
import re
from pathlib import Path

_SPEC = re.compile(r"^(\d+)/(\d+)$")


def parse(text: str) -> tuple[int, int]:
    """'I/N' -> (I, N), 1 <= I <= N (an argparse type)."""
    m = _SPEC.match(text.strip())
    if not m or not (1 <= int(m.group(1)) <= int(m.group(2))):
        raise argparse.ArgumentTypeError(f"expected I/N with 1 <= I <= N, e.g. 3/8 (got {text!r})")
    return int(m.group(1)), int(m.group(2))


def add_arguments(parser) -> None:
    parser.add_argument("--shard", type=parse, default=None, metavar="I/N",
                        help="process only part I of N of the sorted inputs (farm tasks 1..N cover them all; "
                             "each writes its own log and summary: join them with `merge OUTDIR`)")


def select(found, missing, refused, shard):
    """The part of discover()'s (found, missing, refused) that shard (I, N) or None processes."""
    if shard is None:
        return found, missing, refused
    i, n = shard
    mine = set(part_of(sorted({str(rel) for _, rel in found}), i, n))
    found = [(src, rel) for src, rel in found if str(rel) in mine]
    return (found, missing, refused) if i == 1 else (found, [], [])


def part_of(names: list[str], i: int, n: int) -> list[str]:
    """Shard i of n of the sorted names: every n-th one, from the (i-1)-th."""
    return names[i - 1::n]


def tag(shard) -> str:
    return f"shard-{shard[0]}-of-{shard[1]}"


def log_name(shard) -> str:
    return "rotkit-batch.jsonl" if shard is None else f"rotkit-batch.{tag(shard)}.jsonl"


def summary_name(task: str, described: dict | None) -> str:
    if described is None:
        return f"summary-{task}.json"
    return f"summary-{task}.{tag((described['index'], described['count']))}.json"


def worker_name(shard, i: int) -> str:
    """A local worker's log name: shards on several machines never write one worker-N.log."""
    return str(i) if shard is None else f"{tag(shard)}-{i}"


def describe(args) -> dict | None:
    """What `merge` needs to know about a shard's run: which part, and of which inputs (absolute,
    so that the merge finds the same files wherever it runs from)."""
    if args.shard is None:
        return None
    return {"index": args.shard[0], "count": args.shard[1],
            "inputs": [os.path.abspath(str(p)) for p in args.inputs], "output": str(Path(args.output).resolve())}
