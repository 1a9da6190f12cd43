"""What ``python build_paper_tables.py`` runs: prove the claims, write LaTeX, a report, the Coq certificates
(``proofs/``) and (if possible) a PDF.

Usage (``derivations`` is the installed command; ``python -m derivations`` and ``python build_paper_tables.py``
run the same)::

    derivations [build] [--paper FILE] [--out DIR] [--only LABEL ...] [--check] [--quiet] [--no-pdf]
                        [--fail-on-errata] [--list] [--no-cache]
    derivations check [PAPER] [--format text|json|github|sarif] [--only LABEL ...] [--list] [--no-cache]

Both reuse the records of claims proved before against the same printed forms by the same code, from the
proof cache in the user's cache folder (:mod:`derivations.claims.cache`); ``--no-cache`` (or
``$DERIVATIONS_NO_CACHE``) proves every claim and neither reads nor writes it.

``derivations check PAPER`` proves every claim against that manuscript (default: the shipped transcription),
writes nothing, and prints one line per erratum, unread or failed claim at the manuscript's file, line and column,
then a summary (:mod:`derivations.render.diagnostics`; ``--format`` json, github for workflow annotations, sarif
for code scanning); exit 1 when there is any, 0 when every claim is verified or a definition.  ``--list`` prints
every claim (its label, id, the place of its printed forms in the manuscript and its title) and proves nothing.

``--paper FILE`` checks that manuscript (Markdown as extracted, or LaTeX) instead of the shipped
transcription; the build then also writes ``paper_corrected.md`` (or ``.tex``), the manuscript with every
erratum's display replaced by the derived form, byte for byte the input elsewhere (its line endings, CRLF,
LF or mixed, kept), and ``paper_corrected.diff``, which names the input (``a/FILE``, ``b/FILE``: FILE as
given when it is a relative path inside the current folder, else its file name) and which ``patch -p1``
applies to it.

Exit status: 0 when no claim failed (errata are findings, not failures), 1 when
a claim failed, a worker process died, ``--check`` found a difference, a write failed, or
``--fail-on-errata`` found an erratum or an unread display, 2 for bad arguments
(unknown label, an output folder that cannot be written, ``--check`` of a
missing folder, another build holding DIR, an unreadable manuscript), 130 on
Ctrl-C (SIGINT), 143 on SIGTERM.

Nothing written is lost: DIR is checked before any proof runs (a folder is
created and removed in DIR and beside it, so a read-only mount or an immutable
folder is refused with exit 2 even for root); the new outputs are written to a
sibling folder ``.build-NAME.new`` beside DIR (so on DIR's file system), the
PDF is compiled, and the two folders are swapped by renaming, with Ctrl-C and
SIGTERM held back during the two renames.  When DIR is a mount point, which
cannot be renamed, the lock and the new folder are inside it and its entries
are swapped one by one.  On any error or signal before the swap DIR is left as
it was and the sibling removed (a build killed by SIGKILL leaves
``.build-NAME.*``; the next build into DIR restores or removes it).  Builds
into the same DIR take a lock (``.build-NAME.lock``); a second one is refused.
Files in DIR that the build does not write are kept, in the folders it writes
into too (``proofs/mine.v``); only the files it writes are replaced, and a
``paper_tables.pdf`` of an earlier build never survives a build without one.
The ``.tex`` files are byte-identical from run to run; times appear only in
``report.json``.  A file the build writes with the bytes DIR holds already is
carried over with its modification time (``make`` in ``proofs/`` re-checks only
what changed).

The claims and the renderers run in forked workers
(:func:`derivations.core.parallel.fork_map`): a worker that dies (``kill -9``,
the out-of-memory killer) ends the build with exit 1 and a message naming the
claim; the first Ctrl-C or SIGTERM stops every worker.  pdflatex runs in a
fresh temporary folder holding only the document's ``.tex`` files, with shell
escape off and paranoid reading and writing (``openin_any=p``,
``openout_any=p``); only the PDF is copied out
(:func:`derivations.render.latex.compile_pdf`).

>>> main(["--only", "(99)", "--quiet"])
2
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from .claims import CLAIM_SECONDS, STATUSES, Record, labels, registry, select, summary, verify_all
from .claims.cache import ProofCache
from .claims.cache import default_dir as default_cache_dir
from .core.parallel import WorkerDiedError
from .paper import Manuscript, UnreadError, read_manuscript, shipped
from .render import diagnostics
from .render.coq import PROOFS_DIR
from .render.correct import read_as_written
from .render.folder import PDF, BuildBusyError, check_outputs, out_problem, output_lock, write_outputs
from .render.outputs import render

__all__ = ["main", "list_claims"]


EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
EXIT_SIGINT, EXIT_SIGTERM = 128 + signal.SIGINT, 128 + signal.SIGTERM

#: the program's name in messages and --help (set by :func:`main`: ``derivations``, ``build_paper_tables.py``, ...)
PROG = "derivations"
_prog = PROG

DESCRIPTION = (
    "Prove the claims of F. Thomas, 'Approaching Dual Quaternions From Matrix Algebra', and write LaTeX tables, "
    "report.json, the corrected manuscript and (with pdflatex) paper_tables.pdf to DIR. Exit status: 0 no claim "
    "failed, 1 a claim failed, --check found a difference, a write failed or --fail-on-errata found errata, "
    "2 bad arguments, 130 Ctrl-C, 143 SIGTERM."
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # exit 2 with the message, as argparse does, but testable
        self.print_usage(sys.stderr)
        raise _UsageError(message)


class _UsageError(Exception):
    pass


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread like KeyboardInterrupt for SIGINT."""


def _seconds(text: str) -> float:
    """A positive number of seconds (argparse's type for --claim-seconds)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not (0 < value < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a positive, finite number of seconds, got {text!r}")
    return value


def _epilog(prog: str) -> str:
    return (
        "commands:\n"
        f"  {prog} check [PAPER]\n"
        "      prove the claims against PAPER (default: the shipped transcription), write nothing, print a line\n"
        "      per erratum, unread or failed claim (file:line:col: message) and a summary; exit 1 when there is\n"
        f"      any (--format text|json|github|sarif; see {prog} check --help)\n"
        f"  {prog} [build]\n"
        "      the build (the default), with the options above\n"
        f"  {prog} --list\n"
        "      the claims: label, id, the place of the printed forms in the manuscript, title"
    )


def _parser(prog: str | None = None) -> argparse.ArgumentParser:
    prog = prog or _prog
    base = prog.removesuffix(" build")
    p = _Parser(
        prog=prog,
        usage=f"{base} [build] [options]\n       {base} check [PAPER] [--format FORMAT] [--only LABEL ...]\n"
        f"       {base} --list [--paper FILE]",
        description=textwrap.fill(DESCRIPTION, 100),
        epilog=_epilog(base),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--paper",
        metavar="FILE",
        help="the manuscript to check: Markdown as extracted, or LaTeX (default: the shipped transcription)",
    )
    p.add_argument("--out", default="build", metavar="DIR", help="output folder (default: build)")
    p.add_argument(
        "--only", nargs="+", metavar="LABEL", help="prove only these labels or claim ids, e.g. '(23)' 'Table I'"
    )
    p.add_argument(
        "--check",
        action="store_true",
        help="write nothing; compare the .tex files with those in DIR and exit 1 naming the differing files",
    )
    p.add_argument("--quiet", action="store_true", help="no per-claim lines (the summary and notices go to stderr)")
    p.add_argument("--no-pdf", action="store_true", help="do not run pdflatex even if it is available")
    p.add_argument(
        "--claim-seconds",
        type=_seconds,
        default=CLAIM_SECONDS,
        metavar="S",
        help=f"stop a claim after S seconds and report it unread (default: {CLAIM_SECONDS:g})",
    )
    p.add_argument(
        "--fail-on-errata",
        action="store_true",
        help="exit 1 when any claim is an erratum, unread or failed (for an author's CI), naming them on stderr",
    )
    p.add_argument(
        "--list",
        action="store_true",
        help="print every claim (label, id, place of its printed forms in the manuscript, title); prove nothing",
    )
    _cache_option(p)
    return p


def _cache_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--no-cache",
        action="store_true",
        help="prove every claim: neither read nor write the proof cache (default: reuse the records of claims "
        f"proved before against the same printed forms by the same code, kept in {_cache_dir_shown()})",
    )


def _cache_dir_shown() -> str:
    home = os.path.expanduser("~")
    where = str(default_cache_dir())
    return "~" + where[len(home) :] if home not in ("", "/") and where.startswith(home + os.sep) else where


def _check_parser(prog: str) -> argparse.ArgumentParser:
    p = _Parser(
        prog=f"{prog} check",
        description="Prove every claim against a manuscript and print what an author must fix, as a compiler "
        "reports errors: one line per erratum, unread or failed claim at the manuscript's file:line:col (entries "
        "numbered from 1, printed and derived as sympy prints them, the values at an exact counterexample), then a "
        "summary.  Writes nothing.  Exit status: 0 every claim verified or a definition, 1 an erratum, an unread "
        "or a failed claim, 2 bad arguments.",
    )
    p.add_argument(
        "paper",
        nargs="?",
        metavar="PAPER",
        help="the manuscript: Markdown as extracted, or LaTeX (default: the shipped transcription)",
    )
    p.add_argument(
        "--format",
        choices=diagnostics.FORMATS,
        default="text",
        help="text (file:line:col: message), json, github (workflow annotations) or sarif (SARIF 2.1.0); default: text",
    )
    p.add_argument(
        "--only", nargs="+", metavar="LABEL", help="check only these labels or claim ids, e.g. '(23)' 'Table I'"
    )
    p.add_argument(
        "--claim-seconds",
        type=_seconds,
        default=CLAIM_SECONDS,
        metavar="S",
        help=f"stop a claim after S seconds and report it unread (default: {CLAIM_SECONDS:g})",
    )
    p.add_argument(
        "--list",
        action="store_true",
        help="print every claim (label, id, place of its printed forms in PAPER, title); prove nothing",
    )
    _cache_option(p)
    return p


def _on_sigterm(signum: int, frame: object) -> None:
    raise _Terminated()


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    """Command-line entry point (the ``derivations`` command); returns the exit status (130 after Ctrl-C, 143
    after SIGTERM).  ``argv`` defaults to ``sys.argv[1:]``; a first argument ``check`` runs
    :func:`check`'s command, ``build`` (or none) the build; ``prog`` is the name messages and ``--help`` give
    the program (``build_paper_tables.py`` and ``python -m derivations`` pass theirs)."""
    global _prog
    args = list(sys.argv[1:] if argv is None else argv)
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _on_sigterm) if in_main_thread else None
    before, _prog = _prog, prog
    try:
        if args[:1] == ["check"]:
            return _main_check(args[1:])
        if args[:1] == ["build"]:
            return _main(args[1:], f"{prog} build")
        return _main(args)
    except KeyboardInterrupt:
        print(f"{_prog}: interrupted (SIGINT); earlier outputs left as they were", file=sys.stderr)
        return EXIT_SIGINT
    except _Terminated:
        print(f"{_prog}: terminated (SIGTERM); earlier outputs left as they were", file=sys.stderr)
        return EXIT_SIGTERM
    except WorkerDiedError as exc:  # kill -9, the out-of-memory killer, os._exit in a claim
        print(f"{_prog}: {exc}; earlier outputs left as they were", file=sys.stderr)
        return EXIT_FAILED
    finally:
        _prog = before
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous)


def _error(msg: str) -> int:
    print(f"{_prog}: error: {msg}", file=sys.stderr)
    return EXIT_USAGE


def _unknown_labels(wanted: Sequence[str] | None) -> str | None:
    """Why ``--only`` names no claim (the labels unknown, and how to list the known ones), or None."""
    if not wanted:
        return None
    try:
        select(wanted)
    except ValueError:
        known = set(labels()) | {c.id for c in registry()}
        unknown = [w for w in wanted if w not in known]
        files = [w for w in unknown if Path(w).is_file()]
        if files:  # derivations check --only (26) paper.md: --only took the manuscript too
            return (
                f"{files[0]!r} is a file, not a label: put the manuscript before --only "
                f"({_prog} check PAPER --only LABEL)"
            )
        return (
            f"unknown label(s): {', '.join(unknown)}; labels look like '(23)', 'Table I', '(12)' "
            f"or a claim's id such as 'Table I R_y left': list them with {_prog} --list"
        )
    return None


def list_claims(manuscript: Manuscript) -> str:
    """Every claim, one line each, as a compiler names places: ``file:line:col: LABEL [ID]: TITLE`` at its first
    printed form (the others it reads, and the forms not found, follow in parentheses); nothing is proved.

    >>> print(list_claims(shipped()).splitlines()[0])  # doctest: +ELLIPSIS
    derivations/paper/transcription.md:7:3: (1): A 4D rotation in its two invariant planes
    """
    name = _shown_path(manuscript.name) if manuscript.name and manuscript.name != "<text>" else "<manuscript>"
    lines = []
    for c in registry():
        places, missing = [], []
        for k in c.printed_keys:
            try:
                places.append((k, _shown_path(manuscript.resolve(k).where())))
            except UnreadError:
                missing.append(k)
        head = places[0][1] if places else name
        who = c.label if c.id == c.label else f"{c.label} [{c.id}]"
        file = head.rsplit(":", 2)[0]
        more = [f"also {k} at {w.removeprefix(file + ':')}" for k, w in places[1:]]
        more += [f"{k} not found" for k in missing]
        if not c.printed_keys:
            more.append("no printed form")
        lines.append(f"{head}: {who}: {c.title}" + (f" ({'; '.join(more)})" if more else "") + "\n")
    return "".join(lines)


def _shown_path(where: str) -> str:
    """A ``file:line:col`` with the file relative to the current folder when it lies inside it."""
    try:
        return Path(where).relative_to(Path.cwd()).as_posix()
    except ValueError:
        return where


def _main_check(argv: Sequence[str]) -> int:
    """``derivations check [PAPER]``: the diagnostics of a manuscript on stdout, exit 1 when there is any."""
    try:
        args = _check_parser(_prog).parse_args(list(argv))
    except _UsageError as exc:
        return _error(str(exc))
    why = _unknown_labels(args.only)
    if why:
        return _error(why)
    paper = _read_paper(args.paper)
    if isinstance(paper, str):
        return _error(paper)
    manuscript = paper[0]
    if args.list:
        sys.stdout.write(list_claims(manuscript))
        return EXIT_OK
    records = verify_all(args.only, paper=manuscript, timeout=args.claim_seconds, cache=_cache(args))
    sys.stdout.write(diagnostics.render(records, args.format, manuscript))
    sys.stdout.flush()
    return EXIT_FAILED if diagnostics.findings(records, manuscript) else EXIT_OK


def _cache(args: argparse.Namespace) -> ProofCache | bool:
    """The proof cache of a run (False with --no-cache or when $DERIVATIONS_NO_CACHE is set); what it refuses
    is said on stderr, after the program's name."""
    if args.no_cache or os.environ.get("DERIVATIONS_NO_CACHE"):
        return False
    return ProofCache(warn=lambda msg: print(f"{_prog}: {msg}", file=sys.stderr, flush=True))


def _main(argv: Sequence[str] | None, prog: str | None = None) -> int:
    try:
        args = _parser(prog).parse_args(list(argv) if argv is not None else None)
    except _UsageError as exc:
        return _error(str(exc))
    out = Path(args.out)
    why = _unknown_labels(args.only)
    if why:
        return _error(why)
    if args.list:
        paper = _read_paper(args.paper)
        if isinstance(paper, str):
            return _error(paper)
        sys.stdout.write(list_claims(paper[0]))
        return EXIT_OK
    if args.check and args.only:
        return _error("--check compares every table with DIR, --only builds none: use one or the other")
    if args.check:
        if not out.is_dir():
            what = "is not a folder" if out.exists() else "does not exist"
            return _error(f"--check: {out} {what}: nothing to compare with (build it first: --out {out})")
        paper = _read_paper(args.paper)
        if isinstance(paper, str):
            return _error(paper)
        return _run(args, out, *paper)
    problem = out_problem(out)
    if problem:
        return _error(f"cannot write to {out}: {problem}")
    paper = _read_paper(args.paper)
    if isinstance(paper, str):
        return _error(paper)
    try:
        with output_lock(out):
            return _run(args, out, *paper)
    except BuildBusyError as exc:
        return _error(exc.strerror or str(exc))
    except OSError as exc:  # the lock or the parent folder could not be created
        return _error(f"cannot write to {out}: {exc}")


def _read_paper(paper: str | None) -> tuple[Manuscript, str | None] | str:
    """The manuscript --paper names (or the shipped one) and its text as written, or why it cannot be read."""
    if not paper:
        return shipped(), None
    try:
        manuscript = read_manuscript(Path(paper))
    except (OSError, ValueError) as exc:
        return f"cannot read the manuscript --paper {paper}: {exc}"
    original = read_as_written(manuscript)
    if original is None:
        return f"cannot read the manuscript --paper {paper}: it changed while it was being read"
    return manuscript, original


def _run(args: argparse.Namespace, out: Path, manuscript: Manuscript, original: str | None) -> int:
    def say(msg: str) -> None:  # per-claim lines: stdout, not with --quiet
        if not args.quiet:
            print(msg, flush=True)

    def tell(msg: str) -> None:  # the summary and notices: stdout, or stderr with --quiet
        print(msg, file=sys.stderr if args.quiet else sys.stdout, flush=True)

    def notice(msg: str) -> None:  # what the user must know even with --quiet
        print(f"{_prog}: {msg}", file=sys.stderr, flush=True)

    cache = _cache(args)
    hits = cache.hits if isinstance(cache, ProofCache) else set()

    def progress(rec: Record) -> None:
        how = "  (proof cache)" if rec.id in hits else ""
        say(f"{rec.label:>22}  {rec.status:<10} {rec.seconds * 1000:8.1f} ms  {rec.id}{how}")

    start = time.perf_counter()
    records = verify_all(args.only, progress=progress, paper=manuscript, timeout=args.claim_seconds, cache=cache)
    total = time.perf_counter() - start
    counts = summary(records)["counts"]
    reused = f" ({len(hits)} from the proof cache)" if hits else ""
    tell(f"\n{len(records)} claims in {total:.2f} s: " + ", ".join(f"{counts[k]} {k}" for k in STATUSES) + reused)
    detail = not args.quiet or bool(args.only) or args.fail_on_errata  # errata in detail; unread always
    for f in diagnostics.findings(records, manuscript):  # as file:line:col: message
        if f.status == "unread" or (f.status == "erratum" and detail):
            print(f"{f.where()}: {f.message}", file=sys.stderr)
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
    if args.only:
        tell("(--only: proofs run; tables need every claim, so nothing is written)")
        return EXIT_FAILED if failed else errata_exit
    stored = cache if isinstance(cache, ProofCache) else None
    files = render(records, total_seconds=total, manuscript=manuscript, original=original, cache=stored)
    if isinstance(cache, ProofCache):
        cache.refresh(records)  # what was typeset is reused with the records
    if args.check:
        differ = check_outputs(files, out)
        for name in differ:
            print(f"differs: {out / name}", file=sys.stderr)
        if differ:
            print(
                f"--check: {len(differ)} file(s) differ from {out}; regenerate with {_prog} --out {out} --no-pdf",
                file=sys.stderr,
            )
            return EXIT_FAILED
        checked = [n for n in files if n != "report.json" and not n.startswith(PROOFS_DIR + "/")]
        tell(f"--check: all {len(checked)} files in {out} (all but report.json and proofs/) are up to date")
        return EXIT_FAILED if failed else errata_exit
    if failed:
        print("claims failed: outputs left as they were", file=sys.stderr)
        return EXIT_FAILED
    had_pdf = (out / PDF).is_file()
    try:
        wrote_pdf = write_outputs(files, out, pdf=not args.no_pdf, say=notice)
    except (RuntimeError, OSError, subprocess.TimeoutExpired) as exc:
        print(f"{_prog}: {exc}\noutputs in {out} left as they were", file=sys.stderr)
        return EXIT_FAILED
    if had_pdf and not wrote_pdf:
        why = "--no-pdf" if args.no_pdf else "no PDF compiled"
        notice(f"removed the earlier {out / PDF} ({why}): it no longer matched the .tex files")
    tell(
        f"wrote {len(files)} files"
        + (f" and {PDF}" if wrote_pdf else "")
        + f" to {out}/ in {time.perf_counter() - start:.2f} s"
    )
    return errata_exit


if __name__ == "__main__":  # python -m derivations.cli
    sys.exit(main(prog="python -m derivations.cli"))
