"""Execute the teaching notebooks and render them to HTML.

Usage: python tools/render_notebooks.py [--out build/notebooks]

Options (all optional)::

    --out DIR           where the pages go (default build/notebooks, relative to the repository root)
    --timeout SECONDS   per-cell timeout of the kernel (default 120)
    --mathjax-url URL   MathJax 2 script for the pages (default: nbconvert's, loaded from the web when the page is
                        opened); for offline reading point it at a local copy, e.g. Debian's libjs-mathjax:
                        file:///usr/share/javascript/mathjax/MathJax.js?config=TeX-AMS_CHTML-full,Safe
    NAME ...            only these notebooks (stem or file name, e.g. 03_rotations_IV)

Every notebook under ``notebooks/`` is executed in a fresh ``python3`` kernel, from the notebooks folder, with
the repository root first on ``PYTHONPATH`` (so the checked-out ``derivations`` is the one imported), and
written to ``<out>/<name>.html`` with nbconvert's ``HTMLExporter``.  Links from one notebook to another
(``02_digression_III.ipynb``) are rewritten to the rendered pages (``02_digression_III.html``), and the input
of cells tagged ``hide-input`` (the helper cell of each notebook) is left out of the pages.  The committed
notebooks are not modified.

Prints each notebook's execution time.  If a notebook fails, says which notebook and which cell, with the
error, renders the others, and exits with status 1.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"


def notebook_paths(names: list[str] | None = None) -> list[Path]:
    """The notebooks to render, in order; ValueError naming an unknown one."""
    paths = sorted(NOTEBOOKS.glob("*.ipynb"))
    if not names:
        return paths
    by_stem = {p.stem: p for p in paths}
    out = []
    for name in names:
        stem = Path(name).stem
        if stem not in by_stem:
            raise ValueError(f"no notebook {name!r} in {NOTEBOOKS} (have: {', '.join(sorted(by_stem))})")
        out.append(by_stem[stem])
    return out


def execute(path: Path, timeout: int = 120):  # noqa: ANN201 - returns an nbformat NotebookNode
    """Execute one notebook in a fresh kernel from its folder; return the executed notebook node.

    Raises nbclient's CellExecutionError (naming the cell and the error) if a cell fails.
    """
    import nbformat
    from nbclient import NotebookClient

    env_path = os.environ.get("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + ([env_path] if env_path else []))
    try:
        nb = nbformat.read(path, as_version=4)
        client = NotebookClient(
            nb,
            timeout=timeout,
            kernel_name="python3",
            allow_errors=False,
            resources={"metadata": {"path": str(path.parent)}},
        )
        client.execute()
    finally:
        if env_path:
            os.environ["PYTHONPATH"] = env_path
        else:
            os.environ.pop("PYTHONPATH", None)
    return nb


#: cells tagged so (each notebook's helper cell) show their outputs only in the pages
HIDE_INPUT_TAG = "hide-input"
_ANSI = re.compile(r"\x1b\[[0-9;]*m")  # the colours of IPython's tracebacks
_LINK = re.compile(r'href="(\d\d_[A-Za-z0-9_]+)\.ipynb(#[^"]*)?"')


def to_html(nb, mathjax_url: str | None = None) -> str:  # noqa: ANN001 - an nbformat NotebookNode
    """The notebook as one HTML page; links to sibling notebooks point at their pages, hide-input cells show no code."""
    from nbconvert import HTMLExporter
    from traitlets.config import Config

    config = Config()
    config.TagRemovePreprocessor.enabled = True
    config.TagRemovePreprocessor.remove_input_tags = {HIDE_INPUT_TAG}
    exporter = HTMLExporter(config=config)
    if mathjax_url:
        exporter.mathjax_url = mathjax_url
    body, _ = exporter.from_notebook_node(nb)
    return _LINK.sub(lambda m: f'href="{m.group(1)}.html{m.group(2) or ""}"', body)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="build/notebooks", help="output folder (default build/notebooks)")
    parser.add_argument("--timeout", type=int, default=120, help="per-cell timeout in seconds (default 120)")
    parser.add_argument("--mathjax-url", default=None, help="MathJax 2 script URL for the pages")
    parser.add_argument("names", nargs="*", help="only these notebooks")
    args = parser.parse_args(argv)

    out = Path(args.out)
    if not out.is_absolute():
        out = ROOT / out
    out.mkdir(parents=True, exist_ok=True)
    try:
        paths = notebook_paths(args.names)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if not paths:
        print(f"error: no notebooks in {NOTEBOOKS}", file=sys.stderr)
        return 2

    failed = []
    total = 0.0
    for path in paths:
        start = time.perf_counter()
        try:
            nb = execute(path, timeout=args.timeout)
        except Exception as exc:  # nbclient's CellExecutionError, a dead kernel, a timeout
            seconds = time.perf_counter() - start
            failed.append(path.name)
            print(f"FAILED  {path.name}  after {seconds:5.1f} s", flush=True)
            print(f"{type(exc).__name__}: {_ANSI.sub('', str(exc))}", file=sys.stderr, flush=True)
            continue
        seconds = time.perf_counter() - start
        total += seconds
        target = out / f"{path.stem}.html"
        target.write_text(to_html(nb, args.mathjax_url), encoding="utf-8")
        print(
            f"{seconds:5.1f} s  {path.name} -> {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}",
            flush=True,
        )
    print(f"{total:5.1f} s  in all ({len(paths) - len(failed)} of {len(paths)} notebooks rendered)")
    if failed:
        print(f"error: {len(failed)} notebook(s) failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
