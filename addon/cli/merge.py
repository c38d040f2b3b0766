"""`merge OUTDIR` (issue 23): the `--shard I/N` runs of a batch, joined into one log and summary.

For each task with shard summaries in OUTDIR (summary-<task>.shard-I-of-N.json, the latest run
of each shard), it writes summary-<task>.json as one run would have (its counts, files done,
skipped and failed), plus "shards" (each shard's run, or null for one that wrote no summary) and
"missing": every input that no shard finished, skipped or failed, found again from the inputs the
shards were given (the same discovery and partition as theirs), with the shard that had it. The
shards' logs are appended to rotkit-batch.jsonl, each line once however often merge runs.
Exit code 0 when every file is done or up to date, 1 when a file failed or is missing, 2 when
there is nothing to merge.
"""

import json
import sys
from pathlib import Path

from . import files, shards


def _load(path: Path) -> dict | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def merge_task(out_dir: Path, task: str, parts: list[dict]) -> dict:
    """The merged summary of one task's shard summaries (all of one N)."""
    count = parts[0]["shard"]["count"]
    inputs = parts[0]["shard"]["inputs"]
    by_index = {p["shard"]["index"]: p for p in parts}
    done, skipped, failures, in_progress = set(), set(), {}, {}
    for p in parts:
        done.update(p["done_files"])
        skipped.update(p["skipped_files"])
        failures.update(p["failures"])
        for f in (p.get("interrupted") or {}).get("in_progress", []):
            in_progress[f] = p["shard"]["index"]
    accounted = done | skipped | set(failures)
    found, _, _ = files.discover(inputs, exclude=out_dir)
    names = sorted({str(rel) for _, rel in found})
    shard_of = {name: i for i in range(1, count + 1) for name in shards.part_of(names, i, count)}
    missing = {}
    for src, rel in sorted(found, key=lambda f: str(f[1])):
        if str(src) in accounted:
            continue
        i = shard_of[str(rel)]
        if i not in by_index:
            why = f"shard {i}/{count} wrote no summary"
        elif str(src) in in_progress:
            why = f"interrupted in shard {i}/{count}"
        else:
            why = f"not processed by shard {i}/{count} (stopped before it, or found only since)"
        missing[str(src)] = why
    seconds = max((p.get("seconds") or 0.0) for p in parts)
    summary = {
        "task": task, "run": sorted(p["run"] for p in parts), "files": len(accounted) + len(missing),
        "ok": len(done), "skipped": len(skipped), "failed": len(failures), "done_files": sorted(done),
        "skipped_files": sorted(skipped), "interrupted": None, "seconds": seconds,
        "files_per_minute": round(60.0 * len(done) / seconds, 2) if seconds and done else None,
        "failures": failures, "missing": missing,
        "shards": {f"{i}/{count}": ({"run": by_index[i]["run"], "files": by_index[i]["files"],
                                      "ok": by_index[i]["ok"], "failed": by_index[i]["failed"],
                                      "interrupted": by_index[i].get("interrupted")}
                                     if i in by_index else None) for i in range(1, count + 1)},
        "inputs": inputs,
    }
    return summary


def merge_logs(out_dir: Path) -> int:
    """Append the shard logs' lines to rotkit-batch.jsonl, each line only once; lines appended."""
    log = out_dir / shards.log_name(None)
    have = set(log.read_text().splitlines()) if log.is_file() else set()
    new = []
    for part in sorted(out_dir.glob("rotkit-batch.shard-*-of-*.jsonl")):
        for line in part.read_text().splitlines():
            if line.strip() and line not in have:
                have.add(line)
                new.append(line)
    if new:
        with open(log, "a") as f:
            f.write("\n".join(new) + "\n")
    return len(new)


def main(argv) -> int:
    if len(argv) != 1 or argv[0].startswith("-"):
        print("usage: merge OUTDIR  (the output folder of `--shard I/N` runs)", file=sys.stderr)
        return 2
    out_dir = Path(argv[0]).resolve()
    groups: dict[tuple[str, int], list[dict]] = {}
    for path in sorted(out_dir.glob("summary-*.shard-*-of-*.json")):
        s = _load(path)
        if s is None or not isinstance(s.get("shard"), dict):
            print(f"merge: {path.name} is not a shard summary; left out", file=sys.stderr)
            continue
        groups.setdefault((s["task"], s["shard"]["count"]), []).append(s)
    if not groups:
        print(f"merge: no shard summaries (summary-<task>.shard-I-of-N.json) in {out_dir}", file=sys.stderr)
        return 2
    code = 0
    for (task, count), parts in sorted(groups.items()):
        summary = merge_task(out_dir, task, parts)
        files.atomic_write_text(out_dir / f"summary-{task}.json", json.dumps(summary, indent=1))
        absent = [k for k, v in summary["shards"].items() if v is None]
        note = f" (no summary from shard {', '.join(absent)})" if absent else ""
        print(f"{task}: {count} shard(s), {len(parts)} with a summary: {summary['files']} file(s): "
              f"{summary['ok']} done, {summary['skipped']} up to date, {summary['failed']} failed, "
              f"{len(summary['missing'])} missing{note}")
        for name, error in summary["failures"].items():
            print(f"  FAILED {name}: {error}")
        for name, why in summary["missing"].items():
            print(f"  MISSING {name}: {why}")
        if summary["failed"] or summary["missing"]:
            code = 1
    n = merge_logs(out_dir)
    print(f"{n} log line(s) added to {out_dir / shards.log_name(None)}")
    return code
