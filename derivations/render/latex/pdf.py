"""Compiling the standalone document into a PDF with pdflatex, in a sandbox.

>>> failed_log_path(Path("/tmp/build")).name
'build-pdflatex.log'
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Iterable
from pathlib import Path

from .fragments import FRAGMENT_ORDER


def latex_errors(log: str) -> str:
    """The error lines of a pdflatex log: each line starting with "!" and the lines up to its "l.NN" line."""
    lines = log.splitlines()
    out: list[str] = []
    for k, line in enumerate(lines):
        if line.startswith("!"):
            out.append(line)
            for follow in lines[k + 1 : k + 6]:
                out.append(follow)
                if follow.startswith("l."):
                    break
    return "\n".join(out) or "\n".join(lines[-25:])


def failed_log_path(out: Path) -> Path:
    """Where a failed build's pdflatex log is kept: beside the output folder (which is left as it was).

    >>> failed_log_path(Path("/tmp/build")).as_posix()
    '/tmp/build-pdflatex.log'
    """
    out = out.resolve()
    return out.parent / f"{out.name}-pdflatex.log"


def compile_pdf(
    folder: Path,
    *,
    keep_log: Path | None = None,
    source: str = "paper_tables.tex",
    inputs: Iterable[str] | None = None,
) -> str | None:
    """Compile ``folder/source`` into ``folder/<stem>.pdf`` with pdflatex, in a sandbox: a fresh temporary
    folder holding copies of ``source`` and the ``inputs`` (default: the fragments of
    :data:`FRAGMENT_ORDER` that ``folder`` holds) and nothing else, shell escape off (``-no-shell-escape``),
    reading and writing paranoid (``openin_any=p``, ``openout_any=p``: no absolute paths, no ``..``, no dot
    files) and ``TEXMFOUTPUT`` unset.  Only the PDF is copied out; the sandbox is removed.

    pdflatex runs again only when its log asks to rerun (the document has no cross references, so one run
    gives the final bytes); the PDF is reproducible (no date, no ID: SOURCE_DATE_EPOCH,
    ``\\pdftrailerid{}``, ``\\pdfinfoomitdate``).  Returns a notice when pdflatex is not installed, else None.

    On a LaTeX error raises RuntimeError with the log's error lines; the whole log is copied to ``keep_log``.
    On success a stale ``keep_log`` is removed.
    """
    exe = shutil.which("pdflatex")
    if exe is None:
        return "pdflatex not found: paper_tables.pdf not written (install texlive-latex-base/-recommended)"
    env = {k: v for k, v in os.environ.items() if k not in ("TEXMFOUTPUT", "shell_escape")}
    env.update(
        SOURCE_DATE_EPOCH=os.environ.get("SOURCE_DATE_EPOCH", "0"),
        FORCE_SOURCE_DATE="1",
        openout_any="p",
        openin_any="p",
        shell_escape="f",
    )
    stem = Path(source).stem
    names = [source, *(inputs if inputs is not None else (n for n in FRAGMENT_ORDER if (folder / n).is_file()))]
    with tempfile.TemporaryDirectory(prefix="derivations-pdflatex-") as tmp:
        box = Path(tmp)
        for name in dict.fromkeys(names):
            if Path(name).name != name or name.startswith("."):
                raise ValueError(f"compile_pdf: {name!r} is not a plain file name")
            shutil.copyfile(folder / name, box / name)
        log = box / f"{stem}.log"
        for _ in range(3):
            proc = subprocess.run(
                [exe, "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error", source],
                cwd=box,
                stdin=subprocess.DEVNULL,
                capture_output=True,
                text=True,
                errors="replace",
                timeout=300,
                env=env,
            )
            if proc.returncode != 0:
                text = log.read_text(errors="replace") if log.is_file() else proc.stdout
                kept = ""
                if keep_log is not None:
                    keep_log.parent.mkdir(parents=True, exist_ok=True)
                    keep_log.write_text(text)
                    kept = f"\nthe full log is kept in {keep_log}"
                raise RuntimeError(f"pdflatex failed on {source}:\n{latex_errors(text)}{kept}")
            if "Rerun to get" not in (log.read_text(errors="replace") if log.is_file() else ""):
                break
        pdf = box / f"{stem}.pdf"
        if not pdf.is_file() or pdf.is_symlink():
            raise RuntimeError(f"pdflatex wrote no {pdf.name} for {source}:\n{latex_errors(proc.stdout)}")
        shutil.copyfile(pdf, folder / pdf.name)
    if keep_log is not None:
        keep_log.unlink(missing_ok=True)
    return None
