"""Tests of the rotkit wheel without Blender; oracles are numpy/SciPy/etc."""

import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)
