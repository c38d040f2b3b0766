"""core.blend_files: why a file did not open, from its bytes (real .blend files: those Blender ships
inside the bpy package, read as bytes without importing bpy)."""

import importlib.util
from pathlib import Path

from addon.core import blend_files

_BPY = importlib.util.find_spec("bpy")
assert _BPY is not None and _BPY.origin, "the bpy package is needed for its .blend files (scripts/setup)"
RIG = max(Path(_BPY.origin).parent.glob("*/scripts/startup/bl_app_templates_system/*/startup.blend"),
          key=lambda p: p.stat().st_size)  # a real .blend (zstd-compressed) written by Blender itself


def test_blenders_message_loses_its_wrappers_and_the_repeated_path():
    p = "/data/shots/a b/rig.blend"
    raw = f"Error: Loading \"{p}\" failed: Failed to read blend file '{p}': Missing DNA block\n"
    assert blend_files.blender_reason(raw, p) == "Missing DNA block"
    assert blend_files.blender_reason(f'Error: File format is not supported in file "{p}"\n', p) == \
        "File format is not supported"


def test_a_truncated_real_blend_is_called_truncated():
    data = RIG.read_bytes()
    assert blend_files.open_failure(data[:16], data[-64:], len(data), "x").startswith("a damaged")  # whole file
    cut = data[: len(data) // 3]
    msg = blend_files.open_failure(cut[:16], cut[-64:], len(cut), "Missing DNA block")
    assert msg.startswith("truncated") and msg.endswith("(Blender: Missing DNA block)"), msg


def test_other_files_are_named_as_not_blend_files():
    msg = blend_files.open_failure(b"hello world\n", b"hello world\n", 12, "File format is not supported")
    assert msg.startswith("not a .blend file") and "(Blender: File format is not supported)" in msg
    assert blend_files.open_failure(b"", b"", 0, "File format is not supported").startswith("an empty file")
    zst = blend_files.open_failure(blend_files.ZSTD_MAGIC + b"\0" * 12, b"\0" * 64, 1000, "Missing DNA block")
    assert zst.startswith("truncated or damaged: a zstd-compressed file")
