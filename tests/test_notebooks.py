"""The teaching notebooks: committed without outputs, and each one runs top to bottom.

Each notebook is executed by :func:`derivations.render.notebooks.execute_notebook` (the runner of
``tools/render_notebooks.py`` too): a fresh ``python3`` kernel, from the ``notebooks`` folder, with the checked-out
``derivations`` first on ``PYTHONPATH``.  Any cell that raises fails the test (nbclient's CellExecutionError names
the cell).  Per-cell timeout: 120 s.  The notebooks run two at a time (``NOTEBOOK_WORKERS`` to change it): each
kernel is a separate process.

Skipped, with the reason, when nbclient or the ``python3`` kernel is not installed.
"""

from __future__ import annotations

import copy
import html.parser
import importlib.util
import json
import os
import re
import shutil
import subprocess
import time
import urllib.parse
from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from derivations.render.notebooks import execute_notebook

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
EXPECTED = [
    "00_index",
    "01_isoclinic_II",
    "02_digression_III",
    "03_rotations_IV",
    "04_translations_V",
    "05_kinematics_VI",
    "06_examples_VII",
    "07_appendix_cayley",
    "08_sclerp",  # beyond the paper: the dual-quaternion library's ScLERP between the poses of Section VII
]
CELL_TIMEOUT = 120
#: notebooks executed at the same time (one kernel process each); NOTEBOOK_WORKERS overrides
WORKERS = int(os.environ.get("NOTEBOOK_WORKERS", min(2, os.cpu_count() or 1)))


def test_one_notebook_per_part_of_the_paper() -> None:
    assert [p.stem for p in NOTEBOOKS] == EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_committed_without_outputs(path: Path) -> None:
    nb = json.loads(path.read_text(encoding="utf-8"))
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    dirty = [
        i
        for i, cell in enumerate(nb["cells"])
        if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count") is not None)
    ]
    assert not dirty, f"{path.name}: cells {dirty} have outputs or execution counts; clear them before committing"


def _kernel_or_skip() -> None:
    pytest.importorskip("nbclient")
    pytest.importorskip("nbformat")
    pytest.importorskip("ipykernel")
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        KernelSpecManager().get_kernel_spec("python3")
    except NoSuchKernel:
        pytest.skip("no python3 Jupyter kernel installed")


#: answers of the wrong shape or type a reader may type into any exercise
ODD_ANSWERS = ("nonsense", 7, -1.5, (1, 2), (1, 2, 3, 4, 5), ("a", "b", "c", "d"), [])

#: appended to every notebook run: each exercise's check answers every odd input with a verdict, never a traceback
PROBE = f"""
import inspect as _inspect
_checks = {{n: f for n, f in dict(globals()).items() if n.startswith("check_exercise_") and callable(f)}}
for _name, _check in sorted(_checks.items()):
    _arity = len([p for p in _inspect.signature(_check).parameters.values() if p.name != "quiet"])
    for _odd in {ODD_ANSWERS!r}:
        _got = _check(*([_odd] * _arity), quiet=True)
        assert _got in (True, False), (_name, _odd, _got)
print("probed:", sorted(_checks))
"""


def _execute(path: Path, replace: dict[str, str] | None = None) -> tuple[float, Any]:
    """Run one notebook with the probe cell (``PROBE``) appended; (wall time in seconds, executed notebook).

    ``replace`` maps a cell tag to new source for the cells so tagged (another input for an exercise).
    """
    start = time.perf_counter()
    # raises CellExecutionError, naming the cell and the error, on any error
    nb = execute_notebook(path, timeout=CELL_TIMEOUT, replace=replace, append=[PROBE])
    seconds = time.perf_counter() - start
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, f"{path.name}: error outputs {errors}"
    return seconds, nb


@pytest.mark.slow
def test_a_notebook_run_in_a_thread_leaves_no_event_loop_open() -> None:
    """The runner closes the event loop it executes in: a loop left open in a worker thread is collected later,
    in whatever test is running then, as ResourceWarnings (an unclosed loop and its socket pair)."""
    import gc
    import warnings

    _kernel_or_skip()
    with ThreadPoolExecutor(max_workers=1) as pool:
        pool.submit(execute_notebook, NOTEBOOK_DIR / "00_index.ipynb", timeout=CELL_TIMEOUT).result()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ResourceWarning)
        gc.collect()
    assert not [str(w.message) for w in caught if "unclosed event loop" in str(w.message)]


@pytest.fixture(scope="module")
def executions() -> Iterator[dict[Path, Future[tuple[float, Any]]]]:
    """Start every notebook at once, WORKERS kernels at a time (each kernel is its own process)."""
    _kernel_or_skip()
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        yield {path: pool.submit(_execute, path) for path in NOTEBOOKS}


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(path: Path, executions: dict[Path, Future[tuple[float, Any]]]) -> None:
    seconds, _ = executions[path].result()  # re-raises the notebook's CellExecutionError here
    print(f"{path.name}: executed in {seconds:.1f} s")


def _render_tool() -> Any:
    spec = importlib.util.spec_from_file_location("render_notebooks", ROOT / "tools" / "render_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_rendered_page(path: Path, executions: dict[Path, Future[tuple[float, Any]]]) -> None:
    """tools/render_notebooks.py's page: figures embedded, links to the sibling pages, no helper code shown."""
    pytest.importorskip("nbconvert")
    _, nb = executions[path].result()
    html = _render_tool().to_html(nb)
    assert html.lstrip().lower().startswith("<!doctype html")
    assert not re.search(r'href="\d\d_\w+\.ipynb', html), "a link still points at a notebook, not its page"
    assert "def paper_tex" not in html, "the hide-input helper cell is shown"
    has_figure = any("image/png" in o.get("data", {}) for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert not has_figure or "data:image/png;base64," in html


@pytest.mark.slow
def test_every_notebook_has_its_exercises_probed(executions: dict[Path, Future[tuple[float, Any]]]) -> None:
    """The probe ran in each notebook with exercises and found their checks (so the odd answers were tried)."""
    found = {}
    for path, future in executions.items():
        _, nb = future.result()
        out = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.output_type == "stream")
        found[path.stem] = out.count("check_exercise_")
    assert found.pop("00_index") == 0
    assert found.pop("08_sclerp") == 0  # a worked example, without exercises
    assert all(n >= 2 for n in found.values()), sorted(found.items())


#: other matrices for notebook 07's "choose your matrix" cell: its two commented suggestions and a dual one of ours
OTHER_MATRICES = {
    "3d-rotation": "S = rotation_about_axis((0, 0, 1), sp.pi / 3)",
    "rigid-motion": "S = rotation4d_from_homogeneous(translation((1, 2, 3)) * rotation_x(sp.pi / 2))",
    "isoclinic-no-r0": (
        "S = left_isoclinic((0, sp.Rational(3, 5), 0, sp.Rational(4, 5)))"
        " * right_isoclinic((0, 0, sp.Rational(5, 13), sp.Rational(12, 13)))"
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(OTHER_MATRICES))
def test_notebook_07_works_for_other_matrices(name: str) -> None:
    """Every step, exercise and solution of the appendix notebook holds for a matrix other than the default."""
    _kernel_or_skip()
    path = NOTEBOOK_DIR / "07_appendix_cayley.ipynb"
    imports = (
        "from derivations.core.motions import (rotation4d_from_homogeneous, rotation_about_axis, rotation_x,\n"
        "    translation)\n"
    )
    _, nb = _execute(path, replace={"choose-matrix": imports + OTHER_MATRICES[name] + "\nS = sp.Matrix(S)\nS"})
    chosen = next(c for c in nb.cells if "choose-matrix" in c.metadata.get("tags", []))
    assert OTHER_MATRICES[name] in chosen.source


def test_notebook_07_suggestions_are_the_ones_tested() -> None:
    """The commented suggestions of the "choose your matrix" cell are among OTHER_MATRICES (so each is run)."""
    nb = json.loads((NOTEBOOK_DIR / "07_appendix_cayley.ipynb").read_text(encoding="utf-8"))
    cell = next(c for c in nb["cells"] if "choose-matrix" in c["metadata"].get("tags", []))
    suggestions = re.findall(r"^#\s*\d\.[^:\n]*:[ \t]*(S = .*)$", "".join(cell["source"]), re.M)
    assert len(suggestions) == 2
    for sug in suggestions:
        assert sug.strip() in OTHER_MATRICES.values(), sug


# ----------------------------------------------------------------------------- the offline site in a browser


class _Page(html.parser.HTMLParser):
    """What the test reads of a page's DOM: links, ids, classes, and the text outside scripts, styles and code."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[str] = []
        self.ids: set[str] = set()
        self.classes: list[str] = []
        self.text: list[str] = []
        self.imgs: list[dict[str, str | None]] = []
        self._skip = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        self.classes.extend((a.get("class") or "").split())
        for key in ("href", "src"):
            if a.get(key) and not a[key].startswith("data:"):
                self.links.append(a[key])
        if tag == "img":
            self.imgs.append(a)
        if tag in ("script", "style", "pre", "code"):  # not what a reader sees as typeset text
            self._skip += 1

    def handle_endtag(self, tag: str) -> None:
        if tag in ("script", "style", "pre", "code"):
            self._skip -= 1

    def handle_data(self, data: str) -> None:
        if not self._skip:
            self.text.append(data)


def _dom(browser: str, page: Path) -> _Page:
    """The page's DOM after its scripts ran (MathJax included), from headless Chromium."""
    proc = subprocess.run(
        [
            browser,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--virtual-time-budget=60000",
            "--dump-dom",
            page.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    parsed = _Page()
    parsed.feed(proc.stdout)
    return parsed


@pytest.mark.slow
def test_offline_site_renders_its_formulas_and_every_link_resolves(
    tmp_path: Path, executions: dict[Path, Future[tuple[float, Any]]]
) -> None:
    """tools/render_notebooks.py's site, opened in headless Chromium with no network: MathJax (from the folder)
    typesets every formula of the index and of a notebook, and every link, script and anchor resolves."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium not on PATH (CI installs Debian's chromium)")
    tool = _render_tool()
    try:
        mathjax = tool.find_mathjax()
    except FileNotFoundError as exc:
        pytest.skip(str(exc))
    executed = []
    for path in NOTEBOOKS:
        _, nb = executions[path].result()
        nb = copy.deepcopy(nb)
        nb.cells = nb.cells[:-1]  # the probe cell added by the tests
        executed.append((path, nb))
    site = tmp_path / "site"
    assert tool.write_site(site, executed, mathjax) == 0
    assert (site / "paper" / "report.json").is_file()
    for name in ("index.html", "07_appendix_cayley.html"):
        page = _dom(browser, site / name)
        text = "".join(page.text)
        assert "mjx-chtml" in page.classes, f"{name}: MathJax typeset nothing"
        assert "mjx-merror" not in page.classes and "MathJax_Error" not in page.classes, f"{name}: a MathJax error"
        assert "Math Processing Error" not in text
        for raw in ("$$", "\\begin{", "\\mathbf"):
            assert raw not in text, f"{name}: raw TeX {raw!r} left in the page"
        for link in page.links:
            assert not re.match(r"[a-z]+://", link), f"{name}: {link} needs the network"
            target, _, anchor = link.partition("#")
            if target:
                assert (site / urllib.parse.unquote(target.split("?")[0])).is_file(), f"{name}: {link} is broken"
            elif anchor:
                assert {anchor, urllib.parse.unquote(anchor)} & page.ids, f"{name}: anchor {link} is broken"
        for img in page.imgs:
            assert img.get("alt") and "no description" not in img["alt"].lower(), f"{name}: a figure without alt text"
    index = _Page()
    index.feed((site / "index.html").read_text(encoding="utf-8"))
    for path in NOTEBOOKS:
        assert f"{path.stem}.html" in index.links
    if shutil.which("pdflatex"):
        assert "paper/paper_tables.pdf" in index.links
    assert "paper/report.json" in index.links


@pytest.mark.slow
def test_a_notebook_runs_without_kernel_noise(capfd: pytest.CaptureFixture[str]) -> None:
    """The kernel talks over IPC and is shut down by the runner: ipykernel warns neither that its traffic is
    unencrypted (TCP) nor that its parent has exited (a kernel left behind)."""
    execute_notebook(NOTEBOOK_DIR / "00_index.ipynb", timeout=CELL_TIMEOUT)
    err = capfd.readouterr().err
    assert "WARNING" not in err, err


def test_the_site_copies_a_finished_paper_build(tmp_path: Path) -> None:
    """``--paper-build DIR``: the site takes the PDF and report of a finished build instead of proving again, and a
    folder that is not a build is refused with a message naming it."""
    tool = _render_tool()
    build = tmp_path / "build"
    build.mkdir()
    (build / "report.json").write_text("{}", encoding="utf-8")
    (build / "paper_tables.pdf").write_bytes(b"%PDF-1.5 a stand-in")
    tool.copy_paper_build(build, tmp_path / "site" / "paper")
    assert (tmp_path / "site" / "paper" / "paper_tables.pdf").read_bytes() == b"%PDF-1.5 a stand-in"
    assert (tmp_path / "site" / "paper" / "report.json").is_file()
    with pytest.raises(ValueError, match="no report.json"):
        tool.copy_paper_build(tmp_path / "empty", tmp_path / "site2")
    assert tool.main(["--site", str(tmp_path / "s3"), "--paper-build", str(tmp_path / "nowhere")]) == 2
