"""What ``python build_paper_tables.py`` runs: prove the claims, write LaTeX, a report, the Coq certificates
(``proofs/``) and (if possible) a PDF.

Usage::

    python build_paper_tables.py [--paper FILE] [--out DIR] [--only LABEL ...] [--check] [--quiet] [--no-pdf]
                                 [--fail-on-errata]

``--paper FILE`` checks that manuscript (Markdown as extracted, or LaTeX) instead of the shipped
transcription; the build then also writes ``paper_corrected.md`` (or ``.tex``), the manuscript with every
erratum's display replaced by the derived form, and ``paper_corrected.diff`` against the input.

Exit status: 0 when no claim failed (errata are findings, not failures), 1 when
a claim failed, ``--check`` found a difference, or ``--fail-on-errata`` found an
erratum or an unread display, 2 for bad arguments (unknown label, unwritable
DIR, unreadable manuscript).  Outputs are written to a temporary folder and moved
into place only when everything succeeded, so a failed run leaves the previous
outputs as they were.  The ``.tex`` files are byte-identical from run to run;
times appear only in ``report.json``.

>>> main(["--only", "(99)", "--quiet"])
2
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from . import __version__
from .claims import STATUSES, Record, labels, select, summary, verify_all
from .coq import PROOFS_DIR
from .coq import export as coq_export
from .correct import corrected_manuscript, unified_diff
from .latex import FRAGMENT_ORDER, document, fragments
from .paper import Manuscript, read_manuscript, shipped

__all__ = ["main", "render", "PAPER", "write_outputs"]

PAPER = 'F. Thomas, "Approaching Dual Quaternions From Matrix Algebra", IEEE Transactions on Robotics'
EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit 2 with the message, as argparse does, but testable
        self.print_usage(sys.stderr)
        raise _UsageError(message)


class _UsageError(Exception):
    pass


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="build_paper_tables.py", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--paper",
        metavar="FILE",
        help="the manuscript to check: Markdown as extracted, or LaTeX (default: the shipped transcription)",
    )
    p.add_argument("--out", default="build", help="output folder (default: build/)")
    p.add_argument(
        "--only", nargs="+", metavar="LABEL", help="prove only these labels or claim ids, e.g. '(23)' 'Table I'"
    )
    p.add_argument(
        "--check", action="store_true", help="write nothing; compare with DIR and exit 1 naming differing files"
    )
    p.add_argument("--quiet", action="store_true", help="no per-claim lines")
    p.add_argument("--no-pdf", action="store_true", help="do not run pdflatex even if it is available")
    p.add_argument(
        "--fail-on-errata",
        action="store_true",
        help="exit 1 when any claim is an erratum, unread or failed (for an author's CI), naming them on stderr",
    )
    return p


def render(
    records: Sequence[Record], *, total_seconds: float, manuscript: Manuscript | None = None
) -> dict[str, bytes]:
    """Every output file (name -> bytes) except the PDF: LaTeX, report.json and the corrected manuscript."""
    m = manuscript if manuscript is not None else shipped()
    files = {name: text.encode("utf-8") for name, text in fragments(records).items()}
    files["paper_tables.tex"] = document(PAPER).encode("utf-8")
    corrected, uncorrected = corrected_manuscript(m, records)
    ext = ".tex" if m.format == "latex" else ".md"
    files[f"paper_corrected{ext}"] = corrected.encode("utf-8")
    header = "".join(f"# not corrected: {u}\n" for u in uncorrected)
    files["paper_corrected.diff"] = (header + unified_diff(m.source, corrected, f"paper{ext}")).encode("utf-8")
    report = {
        "paper": PAPER,
        "manuscript": {"name": "shipped transcription" if m is shipped() else Path(m.name).name, "format": m.format},
        "generated_by": f"derivations {__version__} (build_paper_tables.py)",
        "claims": [r.as_json() for r in records],
        "summary": {**summary(records)["counts"], "claims": len(records), "total_seconds": round(total_seconds, 3)},
    }
    files["report.json"] = (json.dumps(report, indent=2, sort_keys=False, ensure_ascii=False) + "\n").encode("utf-8")
    files.update(coq_export(records))  # proofs/: the Coq certificates (see derivations.coq)
    return files


def _compile_pdf(folder: Path, log: object) -> str | None:
    """Run pdflatex twice in folder; return an error message or None."""
    exe = shutil.which("pdflatex")
    if exe is None:
        return "pdflatex not found: paper_tables.pdf not written (install texlive-latex-base/-recommended)"
    for _ in range(2):
        proc = subprocess.run(
            [exe, "-interaction=nonstopmode", "-halt-on-error", "paper_tables.tex"],
            cwd=folder,
            capture_output=True,
            text=True,
            timeout=300,
        )
        if proc.returncode != 0:
            tail = "\n".join(proc.stdout.splitlines()[-25:])
            raise RuntimeError(f"pdflatex failed on paper_tables.tex:\n{tail}")
    for junk in ("paper_tables.aux", "paper_tables.log", "paper_tables.out"):
        (folder / junk).unlink(missing_ok=True)
    del log
    return None


def write_outputs(files: dict[str, bytes], out: Path, *, pdf: bool, say) -> None:  # noqa: ANN001
    """Write into a temporary folder beside ``out``, compile, then replace ``out``'s files atomically-ish."""
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".build-", dir=out.parent))
    try:
        for name, data in files.items():
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_bytes(data)
        if pdf:
            msg = _compile_pdf(tmp, say)
            if msg:
                say(msg)
        out.mkdir(parents=True, exist_ok=True)
        _move_into_place(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _move_into_place(new: Path, out: Path) -> None:
    """Replace out's files by new's; on any failure restore every file of out as it was, then re-raise."""
    backup = Path(tempfile.mkdtemp(prefix=".previous-", dir=out.parent))
    placed: list[str] = []  # names whose new file is in out
    saved: list[str] = []  # names whose previous file is in backup
    try:
        for item in sorted(new.iterdir()):
            target = out / item.name
            if target.exists():
                os.replace(target, backup / item.name)
                saved.append(item.name)
            os.replace(item, target)
            placed.append(item.name)
    except OSError:
        for name in placed:
            if (out / name).is_dir():
                shutil.rmtree(out / name)
            else:
                (out / name).unlink(missing_ok=True)
        for name in saved:
            os.replace(backup / name, out / name)
        raise
    finally:
        shutil.rmtree(backup, ignore_errors=True)


def _check(files: dict[str, bytes], out: Path) -> list[str]:
    differ = []
    for name, data in files.items():
        if name == "report.json" or name.startswith(PROOFS_DIR + "/"):
            continue  # report.json carries the times; proofs/ is checked by coqc in tests/test_coq.py
        target = out / name
        if not target.is_file() or target.read_bytes() != data:
            differ.append(name)
    return differ


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    try:
        args = _parser().parse_args(list(argv) if argv is not None else None)
    except _UsageError as exc:
        print(f"build_paper_tables.py: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    out = Path(args.out)
    try:
        select(args.only)
    except ValueError as exc:
        print(f"build_paper_tables.py: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if not args.check:
        problem = _unwritable(out)
        if problem:
            print(f"build_paper_tables.py: error: cannot write to {out}: {problem}", file=sys.stderr)
            return EXIT_USAGE
    try:
        manuscript = read_manuscript(Path(args.paper)) if args.paper else shipped()
    except (OSError, ValueError) as exc:
        print(f"build_paper_tables.py: error: cannot read the manuscript --paper {args.paper}: {exc}", file=sys.stderr)
        return EXIT_USAGE

    def say(msg: str) -> None:
        if not args.quiet:
            print(msg, flush=True)

    def progress(rec: Record) -> None:
        say(f"{rec.label:>22}  {rec.status:<10} {rec.seconds * 1000:8.1f} ms  {rec.id}")

    start = time.perf_counter()
    if args.only:
        records = verify_all(args.only, progress=progress, paper=manuscript)
        all_records = None
    else:
        records = verify_all(progress=progress, paper=manuscript)
        all_records = records
    total = time.perf_counter() - start
    counts = summary(records)["counts"]
    say(f"\n{len(records)} claims in {total:.2f} s: " + ", ".join(f"{counts[k]} {k}" for k in STATUSES))
    for r in records:
        if r.status == "unread":
            print(f"UNREAD {r.label} ({r.id}): {r.residual}", file=sys.stderr)
    findings = [r for r in records if r.status in ("erratum", "unread", "failed")]
    errata_exit = EXIT_FAILED if args.fail_on_errata and findings else EXIT_OK
    if args.fail_on_errata and findings:
        print(
            f"--fail-on-errata: {len(findings)} claim(s) not verified: "
            + "; ".join(f"{r.status} {r.id}" for r in findings),
            file=sys.stderr,
        )
    failed = counts["failed"] > 0
    if failed:
        for r in records:
            if r.status == "failed":
                print(f"FAILED {r.label} ({r.id}): {r.residual}", file=sys.stderr)
    if all_records is None:
        say("(--only: proofs run; tables need every claim, so nothing is written)")
        return EXIT_FAILED if failed else errata_exit
    files = render(all_records, total_seconds=total, manuscript=manuscript)
    if args.check:
        differ = _check(files, out)
        for name in differ:
            print(f"differs: {out / name}", file=sys.stderr)
        if differ:
            print(
                f"--check: {len(differ)} file(s) differ from {out}; regenerate with "
                f"python build_paper_tables.py --out {out} --no-pdf",
                file=sys.stderr,
            )
            return EXIT_FAILED
        checked = [n for n in files if n != "report.json" and not n.startswith(PROOFS_DIR + "/")]
        say(f"--check: all {len(checked)} files in {out} (all but report.json and proofs/) are up to date")
        return EXIT_FAILED if failed else errata_exit
    if failed:
        print("claims failed: outputs left as they were", file=sys.stderr)
        return EXIT_FAILED
    try:
        write_outputs(files, out, pdf=not args.no_pdf, say=say)
    except (RuntimeError, OSError, subprocess.TimeoutExpired) as exc:
        print(f"build_paper_tables.py: {exc}\noutputs in {out} left as they were", file=sys.stderr)
        return EXIT_FAILED
    say(
        f"wrote {len(files)} files"
        + ("" if args.no_pdf or not shutil.which("pdflatex") else " and paper_tables.pdf")
        + f" to {out}/ in {time.perf_counter() - start:.2f} s"
    )
    return errata_exit


def _unwritable(out: Path) -> str | None:
    if out.exists() and not out.is_dir():
        return "exists and is not a folder"
    probe = out if out.exists() else next((p for p in out.parents if p.exists()), Path("."))
    if not probe.is_dir():
        return f"{probe} is not a folder"
    if not os.access(probe, os.W_OK | os.X_OK):
        return f"{probe} is not writable"
    return None


__all__ += ["FRAGMENT_ORDER", "labels"]


if __name__ == "__main__":  # python -m derivations.build
    sys.exit(main())
