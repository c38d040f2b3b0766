"""Checksums of array data at memory speed, for telling whether Blender data changed (not for
security): CRC-32 and Adler-32 of the arrays' bytes, 64 bits together (zlib: ~1.7 ms for the 6 MB
of a 10^6-triangle mesh's positions, where BLAKE2b takes 15 ms)."""

import zlib

import numpy as np


def crc_adler(*arrays) -> tuple[int, int]:
    """(CRC-32, Adler-32) of the arrays' bytes in order (C order; empty arrays add nothing)."""
    crc, adler = 0, 1
    for a in arrays:
        data = np.ascontiguousarray(a).reshape(-1).view(np.uint8)
        crc, adler = zlib.crc32(data, crc), zlib.adler32(data, adler)
    return crc, adler
