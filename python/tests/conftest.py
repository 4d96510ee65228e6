import os
import shutil

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The dexwrench CLI of the same build (ctest sets DEXWRENCH_CLI)."""
    path = os.environ.get("DEXWRENCH_CLI") or shutil.which("dexwrench")
    if not path:
        import dexwrench
        guess = os.path.join(os.path.dirname(dexwrench.__file__), "..", "..", "dexwrench")
        path = guess if os.path.exists(guess) else None
    if not path:
        pytest.skip("no dexwrench CLI (set DEXWRENCH_CLI)")
    return path


def sphere_contacts(m, seed, radius=0.05, batch=None):
    """m random points on a sphere with inward unit normals, (m, 3) or (batch, m, 3)."""
    rng = np.random.default_rng(seed)
    shape = (m, 3) if batch is None else (batch, m, 3)
    x = rng.normal(size=shape)
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    return radius * x, -x
