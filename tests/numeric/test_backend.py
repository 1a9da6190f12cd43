"""derivations.numeric._backend: when numba is used, and how its kernels are compiled."""

from __future__ import annotations

import pytest


def test_numba_availability_is_a_bool():
    """Kills backend/_numba_available/return#1 (None for False): the backend choice reads a bool."""
    from derivations.numeric import _backend

    assert isinstance(_backend._numba_available(), bool)


def test_the_numba_kernel_is_cached_on_disk_and_releases_the_gil():
    """Kills backend/_numba_dq_kernel/truth#1 and truth#2 (cache=True, nogil=True made False)."""
    import importlib.util

    from derivations.numeric import _backend

    if importlib.util.find_spec("numba") is None:
        pytest.skip("numba is not installed: the numpy block path runs")
    kernel = _backend._numba_dq_kernel()
    assert kernel.stats.cache_path is not None  # compiled code is written to and read from disk
    assert kernel.targetoptions["nogil"] is True


def test_the_ski_rental_rule_as_documented():
    """Kills backend/<module>/const#2 and const#3, backend/backend/not#1 and binop#1, backend/_numba_available/
    cmp#1: in a fresh process (kernel not loaded), a batch takes the numba kernel once it, added to what the
    numpy path has already done there, reaches 2**20 elements (docs/batches.md's figure); smaller ones take numpy."""
    import os
    import subprocess
    import sys

    code = (
        "import numpy as np, derivations.numeric as nm\n"
        "print(nm.NUMBA_BREAK_EVEN == 2**20, nm.backend(2**20 - 1), nm.backend(2**20), nm.backend())\n"
        "nm.dual_quaternion_from_homogeneous(np.broadcast_to(np.eye(4), (1000, 4, 4)))\n"
        "print(nm.backend(2**20 - 1000 - 1), nm.backend(2**20 - 1000))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "DERIVATIONS_NUMERIC_BACKEND"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    import importlib.util

    if importlib.util.find_spec("numba") is not None:  # decided here, not by the code under test
        assert done.stdout.split() == ["True", "numpy", "numba", "numba", "numpy", "numba"]
    else:
        assert done.stdout.split() == ["True", "numpy", "numpy", "numpy", "numpy", "numpy"]
