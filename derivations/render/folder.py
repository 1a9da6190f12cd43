"""The output folder, written whole or not at all: the lock on it for the whole build
(:func:`output_lock`), every output built in a sibling folder with the PDF and swapped in by renames
(:func:`write_outputs`; files of the folder the build does not write are kept, files whose bytes are unchanged
keep their modification time), the check of an existing folder against the outputs (:func:`check_outputs`) and
why a folder cannot receive them (:func:`out_problem`).

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp()) / "build"
>>> with output_lock(out):
...     write_outputs({"a.tex": b"x"}, out, pdf=False, say=print)
False
>>> sorted(p.name for p in out.iterdir()), check_outputs({"a.tex": b"x"}, out)
(['a.tex'], [])
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import shutil
import signal
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

from .coq import PROOFS_DIR
from .latex import compile_pdf, failed_log_path

__all__ = ["PDF", "BuildBusyError", "output_lock", "write_outputs", "check_outputs", "out_problem"]

PDF = "paper_tables.pdf"


class BuildBusyError(OSError):
    """Another build holds the lock of the output folder."""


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
    """Hold SIGINT and SIGTERM back (delivered on exit) so that a pair of renames is not cut in two.

    The Python handlers are replaced for the while by one that notes the signal: Python runs a handler in the
    main thread whichever thread the kernel gave the signal to (a mask of the main thread alone would let one
    through another thread), and the first signal noted is raised again once the renames are done."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted: list[int] = []

    def note(signum: int, frame: object) -> None:
        noted.append(signum)

    before = {s: signal.signal(s, note) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)
        if noted:
            signal.raise_signal(noted[0])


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


def check_outputs(files: dict[str, bytes], out: Path) -> list[str]:
    """The files whose bytes out does not hold (report.json and proofs/ aside: the times, and coqc checks
    proofs/)."""
    differ = []
    for name, data in files.items():
        if name == "report.json" or name.startswith(PROOFS_DIR + "/"):
            continue  # report.json carries the times; proofs/ is checked by coqc in tests/render/test_coq.py
        target = out / name
        if not target.is_file() or target.read_bytes() != data:
            differ.append(name)
    return differ


def out_problem(out: Path) -> str | None:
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
