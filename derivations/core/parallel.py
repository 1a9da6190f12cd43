"""One way to share work between forked worker processes: results in order, Ctrl-C, SIGTERM and errors stop
every worker at once, a worker that dies (``kill -9``, the out-of-memory killer, ``os._exit``) ends the map
with :class:`WorkerDiedError` within moments, and an optional time limit per item.  Used by the claims' runner and
by the build's renderers.

>>> list(fork_map(abs, [-1, 2, -3], jobs=1))
[1, 2, 3]
>>> list(fork_map(abs, [-1, 2, -3], jobs=2))
[1, 2, 3]

An item that runs longer than ``timeout`` seconds is stopped and yields a :class:`TimedOut` in its place:

>>> import time
>>> [r if isinstance(r, int) else str(r) for r in fork_map(lambda s: time.sleep(s) or s, [0, 60], jobs=2, timeout=0.5)]
[0, 'item 1 (60) stopped after its time limit of 0.5 s']

How the workers are made: each one is forked from the calling process (so ``fn`` and the items need not be
picklable: the worker has them already) and is sent only the index of its next item; results come back
pickled over a socket pair, one item at a time.  The parent watches every worker's socket and, on Linux,
a pidfd of the worker process, so the death of a worker is seen at once, whatever it held.  Workers ignore
SIGINT (the parent, which Ctrl-C reaches too, kills them) and die with the parent (``PR_SET_PDEATHSIG``).
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import pickle
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, Pipe, wait
from typing import Any, TypeVar, overload

__all__ = ["TimedOut", "WorkerDiedError", "default_jobs", "fork_map"]

T = TypeVar("T")
R = TypeVar("R")

#: the sockets that lead from this process to its parent's map, closed in every worker forked from here
_UPLINKS: list[Connection] = []


@dataclass(frozen=True)
class TimedOut:
    """What :func:`fork_map` yields in place of the result of an item stopped at its time limit.

    ``index`` is the item's place in ``items``, ``item`` the item itself, ``seconds`` the time limit.

    >>> str(TimedOut(3, "(23)", 2.5))
    "item 3 ('(23)') stopped after its time limit of 2.5 s"
    """

    index: int
    item: Any
    seconds: float

    def __str__(self) -> str:
        return f"item {self.index} ({_short(self.item)}) stopped after its time limit of {self.seconds:g} s"


class WorkerDiedError(RuntimeError):
    """A worker process ended while it held an item (killed by a signal, ``os._exit``, a crash in C code)."""


class _RemoteError(Exception):
    """The traceback of an exception raised in a worker, attached as the exception's cause."""

    def __str__(self) -> str:
        return str(self.args[0])


def default_jobs(n_items: int, jobs: int | None = None, *, at_least: int = 20) -> int:
    """Worker processes: ``jobs`` when given (at least 1), else $DERIVATIONS_JOBS, else up to 2 on Linux (fork),
    1 for fewer than ``at_least`` items.

    >>> default_jobs(100, 0), default_jobs(100, 3)
    (1, 3)
    """
    if jobs is not None:
        return max(1, int(jobs))
    env = os.environ.get("DERIVATIONS_JOBS")
    if env:
        try:
            jobs = int(env)
        except ValueError:
            raise ValueError(f"DERIVATIONS_JOBS must be an integer, got {env!r}") from None
        return max(1, jobs)
    if sys.platform != "linux" or n_items < at_least:
        return 1
    return max(1, min(2, os.cpu_count() or 1))


@overload
def fork_map(fn: Callable[[T], R], items: Sequence[T], *, jobs: int, timeout: None = None) -> Iterator[R]: ...


@overload
def fork_map(fn: Callable[[T], R], items: Sequence[T], *, jobs: int, timeout: float) -> Iterator[R | TimedOut]: ...


def fork_map(
    fn: Callable[[T], R], items: Sequence[T], *, jobs: int, timeout: float | None = None
) -> Iterator[R | TimedOut]:
    """fn over items, in order, in ``jobs`` forked workers (in this process when jobs == 1 or for one item).

    ``fn`` and the items need not be picklable (the workers inherit them); the results are pickled.  An
    exception raised by ``fn`` is raised here, in the place of its item, with the worker's traceback as its
    cause.  A worker that dies while it holds an item raises :class:`WorkerDiedError` at once, naming the item and
    the signal or exit status.  On any exception, Ctrl-C, SIGTERM (when a handler raises) or when the iterator
    is closed early, every worker is killed before this returns.

    ``timeout`` (seconds, optional) limits each item: an item still running after that long is stopped (its
    worker killed and replaced; with jobs == 1, by SIGALRM in this process, which must then be the main
    thread's, else one worker is forked for it) and yields ``TimedOut(index, item, timeout)`` in its place.
    In this process the alarm interrupts Python code only (a long call into C ends first).
    """
    if timeout is not None and not timeout > 0:
        raise ValueError(f"timeout must be a positive number of seconds, got {timeout!r}")
    if jobs > 1 and len(items) > 1 and hasattr(os, "fork"):
        return _forked(fn, items, jobs, timeout)
    if timeout is None:
        return (fn(x) for x in items)
    if threading.current_thread() is threading.main_thread() and hasattr(signal, "setitimer"):
        return (_alarmed(fn, k, x, timeout) for k, x in enumerate(items))
    if not hasattr(os, "fork"):
        raise ValueError("fork_map(timeout=...) outside the main thread needs os.fork, missing on this platform")
    return _forked(fn, items, 1, timeout)


# ----------------------------------------------------------------------------- in this process, with an alarm


class _Alarm(BaseException):
    """SIGALRM at an item's time limit (a BaseException: ``except Exception`` in fn does not swallow it)."""


def _alarmed(fn: Callable[[T], R], index: int, item: T, seconds: float) -> R | TimedOut:
    """fn(item), stopped by SIGALRM after ``seconds``; an alarm already set (an outer limit) is kept."""
    token = object()
    start = time.monotonic()
    outer_handler = signal.getsignal(signal.SIGALRM)
    outer_delay, _ = signal.setitimer(signal.ITIMER_REAL, 0)

    outer = outer_handler if outer_delay and outer_delay < seconds and callable(outer_handler) else None
    outer_rang = []

    def ring(signum: int, frame: Any) -> None:
        if outer is None or time.monotonic() - start >= seconds - 1e-3:
            raise _Alarm(token)
        outer_rang.append(True)
        outer(signum, frame)  # the outer limit came first

    signal.signal(signal.SIGALRM, ring)
    try:
        try:
            signal.setitimer(signal.ITIMER_REAL, min(seconds, outer_delay) if outer_delay else seconds)
            return fn(item)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    except _Alarm as exc:
        if exc.args[0] is not token:
            raise
        return TimedOut(index, item, seconds)
    finally:
        signal.signal(signal.SIGALRM, outer_handler)
        if outer_delay and not outer_rang:
            signal.setitimer(signal.ITIMER_REAL, max(outer_delay - (time.monotonic() - start), 1e-6))


# ----------------------------------------------------------------------------- forked workers


def _short(item: Any, limit: int = 60) -> str:
    text = repr(item)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _exit_status(status: int | None) -> str:
    if status is None:
        return "it ended (its exit status is unknown)"
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        hint = " (as the out-of-memory killer or kill -9 does)" if sig == signal.SIGKILL else ""
        return f"it was killed by {name}{hint}"
    if os.WIFEXITED(status):
        return f"it exited with status {os.WEXITSTATUS(status)} (os._exit, or a crash in C code)"
    return f"it ended (wait status {status})"


_PRCTL: list[Any] = []  # libc's prctl, looked up once in the parent (never in a freshly forked worker)


def _prctl() -> Any:
    if not _PRCTL:
        fn = None
        if sys.platform == "linux":
            with contextlib.suppress(OSError, AttributeError):
                fn = ctypes.CDLL(None, use_errno=True).prctl
        _PRCTL.append(fn)
    return _PRCTL[0]


def _die_with_parent(parent: int, prctl: Any) -> None:
    """Linux: SIGKILL this worker when the process that forked it ends (nothing elsewhere)."""
    if prctl is None:
        return
    prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    if os.getppid() != parent:  # the parent ended before prctl took effect
        os._exit(1)


def _flush() -> None:
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()


def _serve(fn: Callable[[Any], Any], items: Sequence[Any], conn: Connection) -> None:
    """A worker's loop: receive an index, send back ``(index, True, result)`` or ``(index, False, (exc, tb))``."""
    from multiprocessing.reduction import ForkingPickler

    while True:
        try:
            index = pickle.loads(conn.recv_bytes())
        except (EOFError, OSError):
            return
        try:
            reply: tuple[int, bool, Any] = (index, True, fn(items[index]))
        except BaseException as exc:  # noqa: BLE001 - every exception goes back to the parent
            reply = (index, False, (exc, traceback.format_exc()))
        _flush()  # what fn printed is out before the worker can be killed
        try:
            payload = bytes(ForkingPickler.dumps(reply))
            if not reply[1]:
                pickle.loads(payload)  # an exception that cannot be rebuilt is sent as text
        except Exception as exc:  # noqa: BLE001
            what = "result" if reply[1] else f"exception ({type(reply[2][0]).__name__}: {reply[2][0]})"
            problem = RuntimeError(f"the {what} of item {index} cannot be sent from the worker: {exc}")
            tb = reply[2][1] if not reply[1] else ""
            payload = bytes(ForkingPickler.dumps((index, False, (problem, tb))))
        try:
            conn.send_bytes(payload)
        except OSError:
            return


_HELD = {signal.SIGINT, signal.SIGTERM}


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """SIGINT and SIGTERM held back (delivered at the end) in the main thread: a fork is recorded, a cleanup
    finished, before the exception they raise."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "pthread_sigmask"):
        yield
        return
    before = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)


#: the parent's handles on every live worker of this process, closed in each worker forked from here
_LIVE: dict[int, _Worker] = {}


class _Worker:
    """One forked worker: its pid, the parent's end of its socket pair, a pidfd, the item it holds."""

    def __init__(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> None:
        here, there = Pipe(duplex=True)
        prctl = _prctl()
        _flush()  # no buffered output is written twice
        parent = os.getpid()
        with _signals_held():
            before = signal.pthread_sigmask(signal.SIG_BLOCK, []) if hasattr(signal, "pthread_sigmask") else None
            pid = os.fork()
            if pid == 0:  # the worker: never returns into the caller's frames
                code = 0
                try:
                    signal.signal(signal.SIGINT, signal.SIG_IGN)
                    signal.signal(signal.SIGTERM, signal.SIG_DFL)
                    if before is not None:
                        signal.pthread_sigmask(signal.SIG_SETMASK, before - _HELD)
                    _die_with_parent(parent, prctl)
                    here.close()
                    for w in list(_LIVE.values()):
                        w.close_handles()
                    _LIVE.clear()
                    for up in _UPLINKS:
                        up.close()
                    _UPLINKS[:] = [there]
                    _serve(fn, items, there)
                except BaseException:  # noqa: BLE001
                    code = 1
                finally:
                    _flush()
                    os._exit(code)
            there.close()
            self.items = items
            self.pid = pid
            self.conn = here
            self.status: int | None = None
            self.index: int | None = None
            self.deadline = 0.0
            self.pidfd: int | None = None
            if hasattr(os, "pidfd_open"):
                with contextlib.suppress(OSError):
                    self.pidfd = os.pidfd_open(pid)
            _LIVE[id(self)] = self

    def give(self, index: int, timeout: float | None) -> None:
        self.index = index
        self.deadline = time.monotonic() + timeout if timeout is not None else float("inf")
        self.conn.send_bytes(pickle.dumps(index))

    def handles(self) -> list[Any]:
        return [self.conn] + ([self.pidfd] if self.pidfd is not None else [])

    def close_handles(self) -> None:
        with contextlib.suppress(OSError):
            self.conn.close()
        if self.pidfd is not None:
            with contextlib.suppress(OSError):
                os.close(self.pidfd)
            self.pidfd = None

    def reap(self, *, within: float = 0.0) -> bool:
        """Collect the exit status, waiting up to ``within`` seconds; whether the process has ended."""
        end = time.monotonic() + within
        while self.status is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:  # reaped elsewhere
                self.status = -1
                break
            if pid != 0:
                self.status = status
                break
            left = end - time.monotonic()
            if left <= 0:
                return False
            if self.pidfd is not None:
                wait([self.pidfd], timeout=left)
            else:
                time.sleep(min(left, 0.01))
        return True

    def kill(self) -> None:
        if self.status is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGKILL)

    def retire(self) -> None:
        """Kill, close and reap (a few seconds at most: a process stuck in the kernel is left to init)."""
        self.kill()
        self.close_handles()
        self.reap(within=5.0)
        _LIVE.pop(id(self), None)

    def died(self) -> WorkerDiedError:
        if not self.reap(within=2.0):  # its socket ended, yet it runs: stop it
            self.kill()
            self.reap(within=5.0)
        status = None if self.status in (None, -1) else self.status
        held = "" if self.index is None else f" ({_short(self.items[self.index])})"
        return WorkerDiedError(
            f"worker process {self.pid} died while computing item {self.index}{held}: {_exit_status(status)}"
        )


def _receive(w: _Worker) -> tuple[int, bool, Any] | None:
    """The reply w sent, or None when its socket reached its end (the worker died)."""
    try:
        data = w.conn.recv_bytes()
    except (EOFError, OSError):
        return None
    try:
        reply: tuple[int, bool, Any] = pickle.loads(data)
    except Exception as exc:  # noqa: BLE001
        raise RuntimeError(f"the reply of worker process {w.pid} (item {w.index}) cannot be read: {exc}") from exc
    return reply


def _raise_remote(index: int, payload: tuple[BaseException, str]) -> None:
    exc, tb = payload
    if tb:
        exc.__cause__ = _RemoteError(f"\n\nin the worker, for item {index}:\n{tb}")
    raise exc


def _forked(fn: Callable[[T], R], items: Sequence[T], jobs: int, timeout: float | None) -> Iterator[R | TimedOut]:
    n = len(items)
    workers: list[_Worker] = []
    done: dict[int, tuple[bool, Any]] = {}
    given = 0  # items handed out so far (in order)
    yielded = 0
    try:
        for _ in range(min(jobs, n)):
            workers.append(_Worker(fn, items))
        while yielded < n:
            for w in workers:
                if w.index is None and given < n:
                    try:
                        w.give(given, timeout)
                    except OSError:
                        w.index = given
                        raise w.died() from None
                    given += 1
            while yielded in done:
                ok, value = done.pop(yielded)
                if not ok:
                    _raise_remote(yielded, value)
                yielded += 1
                yield value
            if yielded >= n:
                break
            deadline = min((w.deadline for w in workers if w.index is not None), default=float("inf"))
            until = None if deadline == float("inf") else max(deadline - time.monotonic(), 0.0)
            ready = set(wait([h for w in workers for h in w.handles()], timeout=until))
            for k, w in enumerate(workers):
                if w.conn in ready:
                    reply = _receive(w)
                    if reply is not None:
                        index, ok, value = reply
                        done[index] = (ok, value)
                        w.index = None
                        continue
                elif w.pidfd is None or w.pidfd not in ready or w.conn.poll(0):
                    continue
                if w.index is not None:  # its socket ended or its process did, with an item
                    raise w.died()
                w.retire()  # an idle worker died: replace it
                workers[k] = _Worker(fn, items)
            now = time.monotonic()
            for k, w in enumerate(workers):
                if w.index is not None and now >= w.deadline and not w.conn.poll(0):
                    assert timeout is not None
                    done[w.index] = (True, TimedOut(w.index, items[w.index], timeout))
                    w.retire()
                    workers[k] = _Worker(fn, items)
    finally:
        with _signals_held():  # a second Ctrl-C or SIGTERM does not cut the cleanup short
            for w in workers:  # first every kill, then the waits: all stop at once
                w.kill()
            for w in workers:
                w.retire()
