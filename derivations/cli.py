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
import contextlib
import errno
import fcntl
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, NoReturn

from .claims import CLAIM_SECONDS, STATUSES, Record, labels, registry, select, summary, verify_all
from .claims.cache import ProofCache
from .claims.cache import default_dir as default_cache_dir
from .core.parallel import WorkerDiedError, default_jobs, fork_map
from .paper import Manuscript, UnreadError, read_manuscript, shipped
from .render import diagnostics
from .render.coq import PROOFS_DIR, section_file
from .render.coq import library as coq_library
from .render.coq import project as coq_project
from .render.coq import section_source as coq_section
from .render.coq import sections_of as coq_sections
from .render.correct import corrected_manuscript, diff_name, read_as_written, unified_diff
from .render.latex import FRAGMENT_ORDER, compile_pdf, document, failed_log_path, fragment
from .render.report import report_json

__all__ = ["main", "render", "PAPER", "write_outputs", "BuildBusyError", "list_claims"]

PAPER = 'F. Thomas, "Approaching Dual Quaternions From Matrix Algebra", IEEE Transactions on Robotics'
EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
EXIT_SIGINT, EXIT_SIGTERM = 128 + signal.SIGINT, 128 + signal.SIGTERM
PDF = "paper_tables.pdf"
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


class BuildBusyError(OSError):
    """Another build holds the lock of the output folder."""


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


def render(
    records: Sequence[Record],
    *,
    total_seconds: float,
    manuscript: Manuscript | None = None,
    jobs: int | None = None,
    original: str | None = None,
    cache: ProofCache | None = None,
) -> dict[str, bytes]:
    """Every output file (name -> bytes) except the PDF: LaTeX, report.json, the Coq files and the corrected
    manuscript.  The files are independent, so ``jobs`` forked workers share them (default as for the
    claims); the bytes are the same for any ``jobs``.

    ``original`` is the manuscript's text as its file holds it (default: read again from the file when it
    still matches, see :func:`~derivations.render.correct.read_as_written`): the corrected manuscript keeps
    its line endings, and ``paper_corrected.diff`` (naming the input file) applies to it with ``patch -p1``.

    With ``cache`` (the proof cache the records came from or went to), a section's Coq file made from the same
    records by the same code is taken from it, and what the renderers typeset is kept in the records' memos.
    """
    m = manuscript if manuscript is not None else shipped()
    if original is None:
        original = read_as_written(m) if m.name != "<text>" else None
    if original is None:
        original = m.source
    sections = {section_file(s): s for s in coq_sections(records)}  # proofs/section_II.v -> "II"
    names = ["report.json", *sections, *FRAGMENT_ORDER]

    stored = {name: _section_key(cache, records, name, section) for name, section in sections.items()}
    kept = {name: cache.get_bytes(key) for name, key in stored.items() if cache is not None and key is not None}

    def output(name: str) -> bytes:
        if name == "report.json":
            return report_json(records, manuscript=m, total_seconds=total_seconds, paper=PAPER)
        if name.startswith(PROOFS_DIR + "/"):
            return kept.get(name) or coq_section(records, sections[name])
        return fragment(records, name).encode("utf-8")

    def one(name: str) -> tuple[bytes, dict[int, dict[str, Any]]]:
        """The file, and what its renderer typeset into the records' memos (sent back from a worker)."""
        memos = [getattr(r, "memo", None) for r in records]
        before = [set(memo or ()) for memo in memos]
        data = output(name)
        added = {k: {e: memo[e] for e in set(memo) - before[k]} for k, memo in enumerate(memos) if memo}
        return data, {k: v for k, v in added.items() if v}

    built = {}
    for name, (data, added) in zip(names, fork_map(one, names, jobs=default_jobs(len(records), jobs))):
        built[name] = data
        for k, entries in added.items():
            records[k].memo.update(entries)  # type: ignore[attr-defined]
    for name, key in stored.items():
        if cache is not None and key is not None and kept.get(name) is None:
            cache.put_bytes(key, built[name])
    files = {name: built[name] for name in FRAGMENT_ORDER}
    files["paper_tables.tex"] = document(PAPER).encode("utf-8")
    corrected, uncorrected = corrected_manuscript(m, records, original=original)
    ext = ".tex" if m.format == "latex" else ".md"
    files[f"paper_corrected{ext}"] = corrected.encode("utf-8")
    header = "".join(f"# not corrected: {u}\n" for u in uncorrected)
    name = f"paper{ext}" if m is shipped() else diff_name(m, f"paper{ext}")  # the transcription: a fixed name
    files["paper_corrected.diff"] = (header + unified_diff(original, corrected, name)).encode("utf-8")
    files["report.json"] = built["report.json"]
    files.update({name: built[name] for name in sections})  # proofs/: derivations.render.coq
    files.update(coq_library(records))
    files.update(coq_project(list(sections.values())))
    return files


def _section_key(cache: ProofCache | None, records: Sequence[Record], name: str, section: str) -> str | None:
    """The key of a section's Coq file in the proof cache: its name, the exporter's code and the keys and
    fingerprints of the section's records (None unless the cache holds every one of them)."""
    if cache is None:
        return None
    from .claims.cache import code_hash
    from .render.memo import fingerprint

    parts = [name, code_hash("derivations.render.coq")]
    for r in records:
        if r.section == section:
            key = cache.key_of(r.id)
            if key is None:
                return None
            parts += [key, fingerprint(r)]
    return hashlib.sha256("\0".join(parts).encode("utf-8")).hexdigest()


def _sibling(out: Path, what: str) -> Path:
    """``.build-NAME.<what>`` beside out: the lock, the folder being built (new), the previous outputs (old).

    When out is a mount point (a docker volume, a tmpfs) it cannot be renamed: the lock and the folders being
    built and swapped out are then inside it (``out/.build-lock``, ``out/.build-new``, ``out/.build-old``),
    still on its file system, and the folder holding the mount point need not be writable.
    """
    if _in_place(out):
        return out / f".build-{what}"
    return out.parent / f".build-{out.name}.{what}"


def _in_place(out: Path) -> bool:
    return out.is_dir() and os.path.ismount(out)


def _real(out: Path) -> Path:
    """out with its symlinks resolved (the folder actually written; its parent is on the same file system)."""
    return Path(os.path.realpath(out))


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back (delivered on exit) so that a pair of renames is not cut in two."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    before = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)


@contextlib.contextmanager
def output_lock(out: Path) -> Iterator[None]:
    """Hold ``.build-NAME.lock`` beside out for the whole build; BuildBusyError when another build holds it.

    On entry, leftovers of a build killed by SIGKILL are repaired: a previous output folder parked as
    ``.build-NAME.old`` is put back when out is missing (else removed), a ``.build-NAME.new`` is removed.
    """
    real = _real(out)
    lock = _sibling(real, "lock")
    real.parent.mkdir(parents=True, exist_ok=True)
    while True:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise BuildBusyError(
                errno.EBUSY, f"another build (pid {holder}) is writing to {out}; wait for it or choose another --out"
            ) from None
        try:
            same = os.fstat(fd).st_ino == os.stat(lock).st_ino  # not unlinked by a build that just finished
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        old, new = _sibling(real, "old"), _sibling(real, "new")
        if old.is_dir() and _in_place(real):  # put back what a killed swap had moved aside
            for item in old.iterdir():
                if not os.path.lexists(real / item.name):
                    os.replace(item, real / item.name)
            shutil.rmtree(old, ignore_errors=True)
        elif old.exists():
            if real.exists():
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.rename(old, real)
        shutil.rmtree(new, ignore_errors=True)
        yield
    finally:
        lock.unlink(missing_ok=True)
        os.close(fd)


def _carry_over(out: Path, new: Path, written: set[str], *, top_level: bool = True) -> None:
    """Link into new every file of out that this build does not write (e.g. build/notebooks/, or a user's
    ``proofs/mine.v``): ``written`` holds the paths the build writes (``proofs/section_II.v``), and in the
    folders they lie in only those paths are replaced.  ``top_level=False`` leaves out's own entries alone
    (a mount point keeps them in place) and carries over only what lies inside the folders the build writes.
    """
    folders = {Path(name).parent.as_posix() for name in written} - {"."}
    folders |= {Path(f).parents[k].as_posix() for f in list(folders) for k in range(len(Path(f).parents) - 1)}

    def walk(src: Path, dst: Path, prefix: str) -> None:
        for item in sorted(src.iterdir()):
            rel = prefix + item.name
            if rel in written:
                continue  # the build writes it anew
            target = dst / item.name
            if rel in folders:
                if item.is_dir() and not item.is_symlink():
                    if target.is_dir() and not target.is_symlink():
                        shutil.copymode(item, target)
                    walk(item, target, rel + "/")
                continue  # a file or symlink where the build writes a folder: replaced by it
            if not prefix and not top_level:
                continue
            if os.path.lexists(target):
                continue
            if item.is_dir() and not item.is_symlink():
                shutil.copytree(item, target, symlinks=True, copy_function=_link_or_copy)
            else:
                _link_or_copy(item, target)

    walk(out, new, "")


def _link_or_copy(src: os.PathLike[str] | str, dst: os.PathLike[str] | str) -> None:
    if os.path.islink(src):
        os.symlink(os.readlink(src), dst)
        return
    try:
        os.link(src, dst)
    except OSError:
        shutil.copy2(src, dst)


def _swap(new: Path, out: Path) -> None:
    """Put new in out's place by renaming (out parked as .build-NAME.old, then removed); restore on failure."""
    old = _sibling(out, "old")
    try:
        with _signals_held():  # a signal that arrives here is raised when both renames are done
            had = out.exists()
            if had:
                os.replace(out, old)
            try:
                os.replace(new, out)
            except BaseException:
                if had:
                    os.replace(old, out)
                raise
    finally:
        if out.exists():
            shutil.rmtree(old, ignore_errors=True)


def _swap_entries(new: Path, out: Path, ours: set[str]) -> None:
    """For a mount point: replace out's entries named in ours by new's, one rename each; restore on failure."""
    old = _sibling(out, "old")
    shutil.rmtree(old, ignore_errors=True)
    old.mkdir()
    moved: list[str] = []
    placed: list[str] = []
    try:
        with _signals_held():
            try:
                for name in sorted(ours | {p.name for p in new.iterdir()}):
                    if os.path.lexists(out / name):
                        os.replace(out / name, old / name)
                        moved.append(name)
                    if os.path.lexists(new / name):
                        os.replace(new / name, out / name)
                        placed.append(name)
            except BaseException:
                for name in placed:
                    if (out / name).is_dir():
                        shutil.rmtree(out / name)
                    else:
                        (out / name).unlink()
                for name in moved:
                    os.replace(old / name, out / name)
                raise
    finally:
        shutil.rmtree(old, ignore_errors=True)


def write_outputs(files: dict[str, bytes], out: Path, *, pdf: bool, say: Callable[[str], None]) -> bool:
    """Build every output in ``.build-NAME.new`` beside out, compile the PDF there, then swap it in.

    Files of out that the build does not write are kept (hard links), in the folders it writes into too
    (``proofs/``); the old ``paper_tables.pdf`` is not.  A file whose bytes are those out holds already is the
    old file, linked (its modification time kept: ``make`` in ``proofs/`` re-checks only the files that changed).
    Returns whether a PDF was written.  On any exception (KeyboardInterrupt included) out is as it was.
    Call it holding :func:`output_lock`.
    """
    real = _real(out)
    new = _sibling(real, "new")
    shutil.rmtree(new, ignore_errors=True)
    try:
        new.mkdir()
        if real.is_dir():
            shutil.copymode(real, new)
        for name, data in files.items():
            (new / name).parent.mkdir(parents=True, exist_ok=True)
            if not _same_file(real / name, data, new / name):
                (new / name).write_bytes(data)
        wrote_pdf = False
        if pdf:
            msg = compile_pdf(new, keep_log=failed_log_path(out))
            if msg:
                say(msg)
            wrote_pdf = (new / PDF).is_file()
        written = set(files) | {PDF}  # an earlier PDF is never kept
        if _in_place(real):
            _carry_over(real, new, written, top_level=False)
            _swap_entries(new, real, {Path(name).parts[0] for name in written})
        else:
            if real.is_dir():
                _carry_over(real, new, written)
            _swap(new, real)
        return wrote_pdf
    finally:
        shutil.rmtree(new, ignore_errors=True)


def _same_file(old: Path, data: bytes, target: Path) -> bool:
    """Put ``old`` at ``target`` (a hard link, else a copy with its times) when it is a regular file holding
    exactly ``data``; whether it did."""
    try:
        if old.is_symlink() or not old.is_file() or old.stat().st_size != len(data) or old.read_bytes() != data:
            return False
        _link_or_copy(old, target)
    except OSError:
        return False
    return True


def _check(files: dict[str, bytes], out: Path) -> list[str]:
    differ = []
    for name, data in files.items():
        if name == "report.json" or name.startswith(PROOFS_DIR + "/"):
            continue  # report.json carries the times; proofs/ is checked by coqc in tests/test_coq.py
        target = out / name
        if not target.is_file() or target.read_bytes() != data:
            differ.append(name)
    return differ


def _out_problem(out: Path) -> str | None:
    """Why out cannot receive the outputs (checked before any proof runs), or None."""
    try:
        st = os.stat(out)
    except OSError as exc:
        if exc.errno == errno.ENAMETOOLONG:
            return "the path is too long for the file system"
        if exc.errno == errno.ELOOP:
            return "a symlink loop"
        if exc.errno == errno.ENOTDIR:
            parent = next((p for p in out.parents if p.exists()), Path("."))
            return f"{parent} is not a folder"
        if exc.errno != errno.ENOENT:
            return exc.strerror or str(exc)
        if out.is_symlink():
            return f"a dangling symlink (to {os.readlink(out)})"
        st = None
    if st is not None and not os.path.isdir(out):
        return "exists and is not a folder"
    real = _real(out)
    places = [real] if st is not None else []  # written into (a mount point) or emptied after the swap
    if st is None or not _in_place(real):  # the lock, the new folder and the swap sit beside out
        places.append(next((p for p in real.parents if p.exists()), Path("/")))
    for probe in places:
        if not probe.is_dir():
            return f"{probe} is not a folder"
        tried = probe / f".build-probe-{os.getpid()}"
        try:  # the file system decides (root passes os.access on an immutable folder, /proc, ...)
            tried.mkdir()
            tried.rmdir()
        except OSError as exc:
            if not os.access(probe, os.W_OK | os.X_OK):
                why = "" if exc.errno == errno.EACCES else f" ({exc.strerror or exc})"
                return f"{probe} is not writable{why}"
            return f"cannot create a folder in {probe}: {exc.strerror or exc}"
        if not os.access(probe, os.W_OK | os.X_OK):
            return f"{probe} is not writable"
    return None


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
    problem = _out_problem(out)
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
        differ = _check(files, out)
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


__all__ += ["FRAGMENT_ORDER", "labels", "output_lock"]


if __name__ == "__main__":  # python -m derivations.cli
    sys.exit(main(prog="python -m derivations.cli"))
