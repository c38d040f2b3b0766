"""rotkit.checksum against an independent pure-Python evaluation of its definition (the lanes,
steps and mix of rotkit/checksum.hpp written out with Python ints), and the properties a cache key
needs: any one-bit change, a reordering, a truncation change it."""

import numpy as np
import pytest

import rotkit

M64 = (1 << 64) - 1
ODD1, ODD2 = 0x9E3779B97F4A7C15, 0xD6E8FEB86659FD93


def _rotl(x, r):
    return ((x << r) | (x >> (64 - r))) & M64


def _step(lane, word):
    return (_rotl(lane ^ ((word * ODD2) & M64), 29) * ODD1) & M64


def _fmix(h):
    h ^= h >> 33
    h = (h * 0xFF51AFD7ED558CCD) & M64
    h ^= h >> 33
    h = (h * 0xC4CEB9FE1A85EC53) & M64
    return h ^ (h >> 33)


def _checksum64(data: bytes, seed: int) -> int:
    n = len(data)
    lanes = [seed ^ ODD1, seed ^ ODD2, (seed + ODD1) & M64, (seed - ODD2) & M64]
    whole = n - n % 32
    for i in range(0, whole, 32):
        for k in range(4):
            lanes[k] = _step(lanes[k], int.from_bytes(data[i + 8 * k:i + 8 * k + 8], "little"))
    for k, i in enumerate(range(whole, n, 8)):
        lanes[k] = _step(lanes[k], int.from_bytes(data[i:i + 8].ljust(8, b"\0"), "little"))
    h = _fmix(seed ^ ((n * ODD1) & M64))
    for k in range(4):
        h = (_fmix(h ^ _rotl(lanes[k], 7 * k + 1)) * ODD2) & M64
    return _fmix(h)


def _chain(arrays):
    h = 0
    for a in arrays:
        h = rotkit.checksum(a, h)
    return h


def _reference(arrays):
    h = 0
    for a in arrays:
        h = _checksum64(np.ascontiguousarray(a).tobytes(), h)
    return h


@pytest.mark.parametrize("sizes", [(0,), (1,), (7, 8, 9), (31, 32, 33), (100, 3), (1000,)])
def test_checksum_is_its_definition(rng, sizes):
    arrays = [rng.integers(0, 256, size=s, dtype=np.uint8) for s in sizes]
    assert _chain(arrays) == _reference(arrays)


def test_checksum_of_typed_and_strided_arrays_is_that_of_their_c_order_bytes(rng):
    a = rng.normal(size=(50, 3)).astype(np.float32)
    b = rng.integers(-5, 5, size=40).astype(np.int32)
    f = np.asfortranarray(rng.normal(size=(6, 5)))
    assert _chain([a, b, f]) == _reference([a, b, f])
    assert rotkit.checksum(a) == rotkit.checksum(a.view(np.uint8))  # bytes, not dtype


def test_checksum_changes_with_any_bit_order_or_length(rng):
    data = rng.integers(0, 256, size=203, dtype=np.uint8)
    base = rotkit.checksum(data)
    seen = {base}
    for byte in range(len(data)):
        for bit in (0, 3, 7):
            flipped = data.copy()
            flipped[byte] ^= 1 << bit
            seen.add(rotkit.checksum(flipped))
    assert len(seen) == 1 + 3 * len(data)
    a, b = data[:100], data[100:]
    assert _chain([a, b]) != _chain([b, a])
    assert rotkit.checksum(data[:-1]) != base
    assert rotkit.checksum(np.append(data, 0)) != base  # a trailing zero byte counts
    assert 0 <= base < 2**64
    assert rotkit.checksum(data, 5) != base
    assert rotkit.checksum(data, 2**64 - 1) == _checksum64(data.tobytes(), 2**64 - 1)
