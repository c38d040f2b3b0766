"""core.checksum: the same numbers as zlib over the arrays' bytes, any dtype and layout, empty ones
included; any changed byte or order changes them."""

import zlib

import numpy as np

from addon.core import checksum


def test_crc_adler_is_zlibs_over_the_bytes():
    rng = np.random.default_rng(1)
    a = rng.random((500, 3)).astype(np.float32)
    b = np.arange(40, dtype=np.int32).reshape(10, 4)[:, ::2]  # not contiguous: its C-order bytes
    data = a.tobytes() + np.ascontiguousarray(b).tobytes()
    assert checksum.crc_adler(a, b) == (zlib.crc32(data), zlib.adler32(data))
    assert checksum.crc_adler(np.zeros((0, 3), np.float32)) == (0, 1)  # empty: nothing added
    assert checksum.crc_adler(np.zeros((0, 3), np.float32), a) == checksum.crc_adler(a)
    c = a.copy()
    c[123, 1] = np.nextafter(c[123, 1], 2.0, dtype=np.float32)  # one ulp
    assert checksum.crc_adler(c, b) != checksum.crc_adler(a, b)
    assert checksum.crc_adler(b, a) != checksum.crc_adler(a, b)
