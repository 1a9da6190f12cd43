"""Shared fixtures (the proved records, computed once per test session) and the ``slow`` marker.

``python -m pytest -m "not slow"`` leaves out what starts whole proof runs in fresh processes, executes the
notebooks, runs pdflatex or a browser.  Each slow test is marked where it is written (``@pytest.mark.slow``
on the test, or ``pytestmark`` in its file).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from derivations.claims import verify_all

# The command line reuses proved records from the user's proof cache; tests that change the code under test in
# the process (monkeypatch) would reuse records of the unchanged code, and could leave records of the changed
# code behind.  The suite runs without it (subprocesses inherit this); tests/claims/test_cache.py turns it on in a
# folder of its own.
os.environ["DERIVATIONS_NO_CACHE"] = "1"


@pytest.fixture(scope="session")
def records():
    return {rec.id: rec for rec in verify_all()}


@pytest.fixture
def modules_loaded_by() -> Callable[[str], list[str]]:
    """Run ``code`` in a fresh Python process; return the sympy and derivations modules it loaded, sorted."""

    def run(code: str) -> list[str]:
        script = (
            "import sys\n" + code + "\nprint(*sorted(m for m in sys.modules if m == 'sympy' or "
            "m.startswith(('sympy.', 'derivations.'))))\n"
        )
        root = Path(__file__).resolve().parents[1]
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=root, check=True)
        return done.stdout.split()

    return run
