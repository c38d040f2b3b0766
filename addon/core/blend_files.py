"""Why a .blend file would not open, in a pipeline TD's words: from the file's first and last bytes
and Blender's own message (kept, shortened, in parentheses).

A .blend starts with "BLENDER" (uncompressed), or is a zstd or gzip stream of one; an uncompressed
one ends with an "ENDB" block. Blender's message alone ("Missing DNA block", "File format is not
supported") does not say which of these went wrong.
"""

ZSTD_MAGIC = b"\x28\xb5\x2f\xfd"
GZIP_MAGIC = b"\x1f\x8b"
HEAD = 16  # bytes of the start read
TAIL = 64  # bytes of the end read: the ENDB block header is 24 bytes at most (and 32 in 5.x files)


def blender_reason(message: str, path: str) -> str:
    """Blender's error for opening `path` without its prefixes and the path it repeats:
    'Error: Loading "p" failed: Failed to read blend file 'p': Missing DNA block' -> 'Missing DNA block'."""
    text = message.strip().removeprefix("Error: ").strip()
    for quoted in (f'"{path}"', f"'{path}'"):
        text = text.replace(quoted, "")
    # What is left of the wrappers: 'Loading  failed: Failed to read blend file : Missing DNA block'.
    parts = [p.strip() for p in text.split(":") if p.strip()]
    wrappers = ("Loading  failed", "Loading failed", "Failed to read blend file")
    parts = [p for p in parts if p not in wrappers] or parts
    return ": ".join(parts).removesuffix(" in file").strip() or message.strip()


def open_failure(head: bytes, tail: bytes, size: int, blender_message: str) -> str:
    """Why the file whose first bytes are `head` and last bytes `tail` (`size` bytes in all) did not
    open, ending with Blender's own reason in parentheses."""
    why = f"(Blender: {blender_message})"
    if size == 0:
        return f"an empty file (0 bytes), not a .blend file {why}"
    if head.startswith(b"BLENDER"):
        if b"ENDB" not in tail:
            return (f"truncated: the file ({size} bytes) ends before the end block every .blend file has "
                    f"(a copy or download cut short?) {why}")
        return f"a damaged .blend file (its header and end block are there, its contents are not readable) {why}"
    if head.startswith(ZSTD_MAGIC) or head.startswith(GZIP_MAGIC):
        kind = "zstd" if head.startswith(ZSTD_MAGIC) else "gzip"
        return f"truncated or damaged: a {kind}-compressed file that does not unpack to a whole .blend file {why}"
    return f"not a .blend file: it does not start with Blender's header (\"BLENDER\") {why}"
