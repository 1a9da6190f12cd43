"""Shared fixtures (the proved records, computed once per test session) and the ``slow`` marker.

``python -m pytest -m "not slow"`` leaves out what starts whole proof runs in fresh processes, executes the
notebooks, runs pdflatex or a browser.  Tests in this folder mark themselves with ``@pytest.mark.slow``; the
notebook and browser tests, whose files other work owns, are marked here by name.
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
# code behind.  The suite runs without it (subprocesses inherit this); tests/test_cache.py turns it on in a
# folder of its own.
os.environ["DERIVATIONS_NO_CACHE"] = "1"

#: Substrings of test node ids that are slow although their files carry no marker.
SLOW_BY_NAME = (
    "test_notebook_executes",
    "test_rendered_page",
    "browser",
    "chromium",
    "test_every_notebook_has_its_exercises_probed",  # executes every notebook
    "test_notebook_07_works_for_other_matrices",  # executes a notebook
    "test_offline_site",  # renders the site, opens it in Chromium
    "test_every_exported_file_compiles",  # coqc on every certificate
    "test_a_flipped_sign_in_one_lemma_is_rejected",  # coqc, after the whole export is checked
    "test_a_changed_definition_is_rejected",  # coqc on Defs.v and Section II
    "test_the_kernel_rejects_every_verdict_a_wrong_product_changed",  # a faulty build, then coqc
    "during_pdflatex",  # real builds interrupted while pdflatex runs
)


@pytest.hookimpl(tryfirst=True)  # before -m deselects by marker
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if any(name in item.nodeid for name in SLOW_BY_NAME):
            item.add_marker(pytest.mark.slow)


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
