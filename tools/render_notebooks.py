"""Execute the teaching notebooks and render them to HTML.

Usage: python tools/render_notebooks.py [--out build/notebooks] [--site DIR]

Options (all optional)::

    --out DIR           where the pages go (default build/notebooks, relative to the repository root)
    --paper-build DIR   with --site: copy the paper's outputs from a finished build instead of building again
    --site DIR          an offline site in DIR instead: the pages, an index.html linking each of them, the PDF and
                        report.json of build_paper_tables.py (in DIR/paper/), and MathJax copied into DIR/mathjax/
                        from --mathjax-dir; it reads with no network (open DIR/index.html)
    --mathjax-dir DIR   MathJax 2 to copy for --site (default: Debian's libjs-mathjax, /usr/share/javascript/mathjax,
                        else node_modules/mathjax of the npm package "mathjax@2")
    --timeout SECONDS   per-cell timeout of the kernel (default 120)
    --mathjax-url URL   MathJax 2 script for the pages (default: nbconvert's, loaded from the web when the page is
                        opened); for offline reading point it at a local copy, e.g. Debian's libjs-mathjax:
                        file:///usr/share/javascript/mathjax/MathJax.js?config=TeX-AMS_CHTML-full,Safe
    NAME ...            only these notebooks (stem or file name, e.g. 03_rotations_IV)

Every notebook under ``notebooks/`` is executed by :func:`derivations.render.notebooks.execute_notebook` (the
runner the tests use: a fresh ``python3`` kernel, from the notebooks folder, with the checked-out ``derivations``
first on ``PYTHONPATH``), and written to ``<out>/<name>.html`` with nbconvert's ``HTMLExporter``.  Links from one
notebook to another (``02_digression_III.ipynb``) are rewritten to the rendered pages (``02_digression_III.html``),
and the input of cells tagged ``hide-input`` (the helper cell of each notebook) is left out of the pages.  The
committed notebooks are not modified.

With ``--site`` the pages load nothing from the web: MathJax comes from the folder, nbconvert's require.js (used
only by widgets, which these notebooks do not have) is left out, and every figure carries the ``alt`` text of its
cell's metadata.

Prints each notebook's execution time.  If a notebook fails, says which notebook and which cell, with the
error, renders the others, and exits with status 1.
"""

from __future__ import annotations

import argparse
import html
import json
import re
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
if str(ROOT) not in sys.path:  # run as a script from a checkout: import the checked-out package
    sys.path.insert(0, str(ROOT))

from derivations.render.notebooks import execute_notebook  # noqa: E402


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


#: cells tagged so (each notebook's helper cell) show their outputs only in the pages
HIDE_INPUT_TAG = "hide-input"
_ANSI = re.compile(r"\x1b\[[0-9;]*m")  # the colours of IPython's tracebacks
_LINK = re.compile(r'href="(\d\d_[A-Za-z0-9_]+)\.ipynb(#[^"]*)?"')


#: a figure of the page, with the alt text nbconvert may have put ("No description has been provided ...")
_IMG = re.compile(r'<img (?:alt="[^"]*" )?(?=(?:class="[^"]*" )?src="data:image/)')
_REQUIRE_JS = re.compile(r'<script src="[^"]*require[^"]*\.js"></script>\s*')


def figure_alts(nb) -> list[str]:  # noqa: ANN001 - an nbformat NotebookNode
    """The alt text of each figure of the notebook, in page order: its cell's ``alt`` metadata."""
    alts = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for out in cell.get("outputs", []):
            if any(k.startswith("image/") for k in out.get("data", {})):
                alts.append(cell.metadata.get("alt") or "a figure of this notebook (no description given)")
    return alts


def to_html(nb, mathjax_url: str | None = None, offline: bool = False) -> str:  # noqa: ANN001 - a NotebookNode
    """The notebook as one HTML page; links to sibling notebooks point at their pages, hide-input cells show no code,
    figures carry their alt text; ``offline``: no script is loaded from the web (MathJax from ``mathjax_url``)."""
    from nbconvert import HTMLExporter
    from traitlets.config import Config

    config = Config()
    config.TagRemovePreprocessor.enabled = True
    config.TagRemovePreprocessor.remove_input_tags = {HIDE_INPUT_TAG}
    exporter = HTMLExporter(config=config)
    if mathjax_url:
        exporter.mathjax_url = mathjax_url
    body, _ = exporter.from_notebook_node(nb)
    body = _LINK.sub(lambda m: f'href="{m.group(1)}.html{m.group(2) or ""}"', body)
    alts = iter(figure_alts(nb))
    body = _IMG.sub(lambda m: f'<img alt="{html.escape(next(alts, "a figure"), quote=True)}" ', body)
    if offline:
        body = _REQUIRE_JS.sub("", body)
    return body.replace("</head>", NO_MATH_SCROLLBARS + "</head>", 1)


#: Display math as wide as the page scrolls sideways only, and never gets a vertical scrollbar of its own (nbconvert's
#: CSS gives every output area ``overflow: auto``, and MathJax's CommonHTML boxes are a pixel taller than their line)
NO_MATH_SCROLLBARS = (
    "<style>.jp-OutputArea-output.jp-RenderedLatex, .jp-OutputArea-output.jp-RenderedMarkdown,"
    " .MJXc-display, .MathJax_Display { overflow-x: auto; overflow-y: hidden; padding-bottom: 2px; }</style>\n"
)


# ----------------------------------------------------------------------------- the offline site

#: where MathJax 2 may be installed: Debian's libjs-mathjax, the npm package (mathjax@2)
MATHJAX_DIRS = (Path("/usr/share/javascript/mathjax"), ROOT / "node_modules" / "mathjax")
#: what the pages use of MathJax 2: the combined TeX/CommonHTML configuration, its extensions and TeX fonts
MATHJAX_PARTS = (
    "MathJax.js",
    "config/TeX-AMS_CHTML-full.js",
    "config/Safe.js",
    "extensions",
    "jax/input/TeX",
    "jax/element",
    "jax/output/CommonHTML",
    "fonts/HTML-CSS/TeX/woff",
    "localization/en",
)
SITE_MATHJAX_URL = "mathjax/MathJax.js?config=TeX-AMS_CHTML-full,Safe"


def find_mathjax(given: str | None = None) -> Path:
    """The MathJax 2 folder to copy; FileNotFoundError saying how to install one."""
    candidates = [Path(given)] if given else list(MATHJAX_DIRS)
    for d in candidates:
        if (d / "MathJax.js").is_file():
            return d
    raise FileNotFoundError(
        "MathJax 2 not found in " + ", ".join(str(d) for d in candidates) + ": install Debian's libjs-mathjax "
        "(apt-get install libjs-mathjax) or the npm package (npm install mathjax@2), or pass --mathjax-dir"
    )


def copy_mathjax(source: Path, site: Path) -> None:
    """Copy the parts of MathJax the pages use into site/mathjax."""
    target = site / "mathjax"
    for part in MATHJAX_PARTS:
        src = source / part
        if src.is_dir():
            shutil.copytree(src, target / part, dirs_exist_ok=True)
        elif src.is_file():
            (target / part).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target / part)


def notebook_title(nb) -> str:  # noqa: ANN001 - an nbformat NotebookNode
    """The first heading of the notebook (its title), else its name."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            m = re.search(r"^#\s+(.+)$", cell.source, re.M)
            if m:
                return m.group(1).strip()
    return nb.metadata.get("title", "notebook")


def index_html(pages: list[tuple[str, str]], paper: Path, note: str = "") -> str:
    """The site's index: every page, the PDF and report.json (those that exist), the summary of the report."""
    items = "\n".join(f'<li><a href="{html.escape(href)}">{html.escape(title)}</a></li>' for href, title in pages)
    files = []
    if (paper / "paper_tables.pdf").is_file():
        files.append(
            '<li><a href="paper/paper_tables.pdf">paper_tables.pdf</a>: every table and identity of the '
            "paper, typeset from its exact derivation, with the errata</li>"
        )
    if (paper / "report.json").is_file():
        files.append(
            '<li><a href="paper/report.json">report.json</a>: every claim with its status, printed and '
            "derived forms (LaTeX and sympy <code>srepr</code>), versions and source commit</li>"
        )
    summary = ""
    if (paper / "report.json").is_file():
        s = json.loads((paper / "report.json").read_text(encoding="utf-8"))["summary"]
        summary = (
            f"<p>{s['claims']} claims: {s['verified']} verified, {s['erratum']} errata, {s['definition']} "
            f"definitions, {s['failed']} failed.</p>"
        )
    return rf"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Approaching dual quaternions from matrix algebra, re-derived</title>
<script type="text/x-mathjax-config">
MathJax.Hub.Config({{tex2jax: {{inlineMath: [["$", "$"]], displayMath: [["$$", "$$"]], processEscapes: true}},
                    messageStyle: "none"}});
</script>
<script src="{SITE_MATHJAX_URL}"></script>
<style>body {{ font-family: sans-serif; max-width: 48em; margin: 2em auto; line-height: 1.5; }}</style>
</head>
<body>
<h1>F. Thomas, &ldquo;Approaching Dual Quaternions From Matrix Algebra&rdquo;, re-derived</h1>
<p>A 4D rotation is the product of a left- and a right-isoclinic rotation,
$$\mathbf S = \mathbf R^L(l)\,\mathbf R^R(r),$$
and a rigid motion $\mathbf M$ becomes one through the map $\mathcal F$ of (33). The notebooks follow the paper part
by part; every matrix in them comes from the <code>derivations</code> toolkit.</p>
<h2>Notebooks</h2>
<ol>
{items}
</ol>
<h2>The paper's tables and identities</h2>
<ul>
{chr(10).join(files) or "<li>(not built)</li>"}
</ul>
{summary}
{f"<p>{html.escape(note)}</p>" if note else ""}
<p>This folder works offline: MathJax is served from <code>mathjax/</code>.</p>
</body>
</html>
"""


#: what the site copies of a finished build folder (``--paper-build``): the PDF, the report and the LaTeX
PAPER_OUTPUTS = ("paper_tables.pdf", "report.json", "paper_tables.tex", "errata.tex")


def copy_paper_build(build: Path, target: Path) -> None:
    """The outputs of a finished ``build_paper_tables.py`` run in ``build`` copied to ``target`` (ValueError, naming
    what is missing, for a folder that is not one)."""
    if not (build / "report.json").is_file():
        raise ValueError(f"--paper-build {build}: no report.json there (run build_paper_tables.py --out {build})")
    target.mkdir(parents=True, exist_ok=True)
    for name in PAPER_OUTPUTS:
        if (build / name).is_file():
            shutil.copy2(build / name, target / name)


def write_site(site: Path, executed: list[tuple[Path, object]], mathjax: Path, paper_build: Path | None = None) -> int:
    """The offline site from executed notebooks: their pages, the paper's outputs in site/paper (copied from
    ``paper_build``, or built by build_paper_tables.py), MathJax and index.html; the exit status of the paper's
    build (0 when copied)."""
    from derivations.cli import main as build_main

    site.mkdir(parents=True, exist_ok=True)
    copy_mathjax(mathjax, site)
    pages = []
    for path, nb in executed:
        (site / f"{path.stem}.html").write_text(to_html(nb, SITE_MATHJAX_URL, offline=True), encoding="utf-8")
        pages.append((f"{path.stem}.html", notebook_title(nb)))
    if paper_build is not None:
        copy_paper_build(paper_build, site / "paper")
        status = 0
    else:
        status = build_main(["--out", str(site / "paper"), "--quiet"])
    note = "" if status == 0 else "build_paper_tables.py failed: the paper's outputs may be missing or stale."
    (site / "index.html").write_text(index_html(pages, site / "paper", note), encoding="utf-8")
    return status


def build_site(site: Path, paths: list[Path], timeout: int, mathjax: Path, paper_build: Path | None = None) -> int:
    """Execute the notebooks and write the offline site (:func:`write_site`); return the exit status."""
    failed, executed = [], []
    for path in paths:
        start = time.perf_counter()
        try:
            executed.append((path, execute_notebook(path, timeout=timeout)))
        except Exception as exc:  # nbclient's CellExecutionError, a dead kernel, a timeout
            failed.append(path.name)
            print(f"FAILED  {path.name}: {type(exc).__name__}: {_ANSI.sub('', str(exc))}", file=sys.stderr)
            continue
        print(f"{time.perf_counter() - start:5.1f} s  {path.name}", flush=True)
    status = write_site(site, executed, mathjax, paper_build)
    print(f"site: {site / 'index.html'} ({len(executed)} notebooks)")
    if failed:
        print(f"error: {len(failed)} notebook(s) failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed or status != 0 else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="build/notebooks", help="output folder (default build/notebooks)")
    parser.add_argument("--timeout", type=int, default=120, help="per-cell timeout in seconds (default 120)")
    parser.add_argument("--mathjax-url", default=None, help="MathJax 2 script URL for the pages")
    parser.add_argument("--site", default=None, metavar="DIR", help="write an offline site (index, PDF, MathJax)")
    parser.add_argument("--mathjax-dir", default=None, metavar="DIR", help="MathJax 2 folder copied by --site")
    parser.add_argument(
        "--paper-build",
        default=None,
        metavar="DIR",
        help="with --site: copy the paper's outputs from this finished build",
    )
    parser.add_argument("names", nargs="*", help="only these notebooks")
    args = parser.parse_args(argv)
    if args.site:
        paper_build = Path(args.paper_build) if args.paper_build else None
        try:
            paths = notebook_paths(args.names)
            mathjax = find_mathjax(args.mathjax_dir)
            if paper_build is not None and not (paper_build / "report.json").is_file():
                raise ValueError(f"--paper-build {paper_build}: no report.json there (run build_paper_tables.py first)")
        except (ValueError, FileNotFoundError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        site = Path(args.site)
        return build_site(site if site.is_absolute() else Path.cwd() / site, paths, args.timeout, mathjax, paper_build)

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
            nb = execute_notebook(path, timeout=args.timeout)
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
