import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit


def _matrices(q):
    """[w, x, y, z] -> rotation matrices via SciPy (which is [x, y, z, w])."""
    return Rotation.from_quat(np.roll(q, -1, axis=-1)).as_matrix()


def _random_symmetric(rng, n):
    a = rng.normal(size=(n, 3, 3))
    return a + np.swapaxes(a, -1, -2)


def test_eigenvalues_match_numpy_eigh(rng):
    S = _random_symmetric(rng, 20000)
    q, lam = rotkit.diagonalize(S)
    ref = np.linalg.eigh(S)[0][:, ::-1]
    scale = np.abs(S).max(axis=(1, 2))
    assert np.max(np.abs(lam - ref) / scale[:, None]) < 1e-13
    R = _matrices(q)
    recon = R @ (lam[:, :, None] * np.swapaxes(R, -1, -2))
    assert np.max(np.abs(recon - S) / scale[:, None, None]) < 1e-12
    assert np.all(q[:, 0] >= 0)
    assert np.allclose(np.linalg.det(R), 1.0)


@pytest.mark.parametrize("scale", [2.0**1020, 2.0**-1000, 1e300])
def test_entries_near_the_double_range(rng, scale):
    # S + S^T and a - d overflowed: [[0, 9e307], [9e307, 0]] gave eigenvalues [0, 0, 0].
    S = _random_symmetric(rng, 200)
    S /= np.abs(S).max(axis=(1, 2), keepdims=True)  # entries up to 1, so S * scale stays finite
    q, lam = rotkit.diagonalize(S * scale)
    ref = np.linalg.eigh(S)[0][:, ::-1]  # numpy at unit size, scaled
    assert np.all(np.isfinite(lam)) and np.max(np.abs(lam / scale - ref)) < 1e-13
    R = _matrices(q)
    assert np.max(np.abs(R @ (ref[:, :, None] * np.swapaxes(R, -1, -2)) - S)) < 1e-12
    q2, lam2 = rotkit.diagonalize(np.array([[0, 9e307, 0], [9e307, 0, 0], [0, 0, 0.0]]))
    assert np.allclose(lam2, [9e307, 0, -9e307], rtol=1e-15)


def test_batch_shapes_and_dtypes(rng):
    S = _random_symmetric(rng, 12).reshape(3, 4, 3, 3)
    q, lam = rotkit.diagonalize(S)
    assert q.shape == (3, 4, 4) and lam.shape == (3, 4, 3)
    q32, lam32 = rotkit.diagonalize(S.astype(np.float32))
    assert q32.dtype == np.float64
    assert np.allclose(lam32, np.linalg.eigh(S.astype(np.float32).astype(np.float64))[0][..., ::-1], rtol=0, atol=1e-12)
    q1, lam1 = rotkit.diagonalize(S[0, 0])
    assert q1.shape == (4,) and lam1.shape == (3,)


def test_repeated_eigenvalues_reconstruct(rng):
    R = _matrices(rng.normal(size=(50, 4)))
    for lam in ([2, 2, 2], [3, 3, 1], [5, 1, 1]):
        S = R @ np.diag(lam) @ np.swapaxes(R, -1, -2)
        q, got = rotkit.diagonalize(S)
        assert np.allclose(got, lam, rtol=0, atol=1e-13)
        Rq = _matrices(q)
        assert np.allclose(Rq @ np.diag(lam) @ np.swapaxes(Rq, -1, -2), S, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros((3, 4)), r"argument 'S' must have shape \(\.\.\., 3, 3\), got \(3, 4\)"),
        (np.full((3, 3), np.nan), "argument 'S' contains NaN"),
        (np.array([[1, 0, 0], [0, np.inf, 0], [0, 0, 1]]), "argument 'S' contains inf"),
        (np.zeros((3, 3), dtype=complex), "must be a real-valued array"),
        (None, "argument 'S' is None"),
    ],
)
def test_bad_input_names_the_argument(bad, message):
    with pytest.raises(ValueError, match=message):
        rotkit.diagonalize(bad)


def test_releases_the_gil_during_batch_work(rng):
    """While one thread diagonalizes a large batch, Python code in another keeps running."""
    import threading

    S = _random_symmetric(rng, 1_000_000)
    started, done = threading.Event(), threading.Event()

    def work():
        started.set()
        rotkit.diagonalize(S)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
    t.join()
    # With the GIL held for the whole call this loop could not advance while it ran.
    assert ticks > 1000
