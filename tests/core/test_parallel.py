"""fork_map with real processes: results in order, a dead worker ends the map at once, time limits, signals.

Every test that could hang runs its map in a fresh Python process and waits for it with a generous hang guard
(``communicate(timeout=...)``); no test measures time.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest
import sympy as sp

from derivations.core.parallel import TimedOut, WorkerDiedError, fork_map

ROOT = Path(__file__).resolve().parents[2]
HANG_GUARD = 120  # seconds: only a hang comes near it

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="fork_map's workers are forked")


def _alive(pid: int) -> bool:
    """Whether pid is a live process (a zombie counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def _python(code: str, tmp_path: Path, *, buffered: bool = False) -> subprocess.Popen:
    """Run code in a fresh Python (its own session); ``buffered``: stdout block-buffered, as into a pipe."""
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(code))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if buffered:
        env.pop("PYTHONUNBUFFERED", None)
    return subprocess.Popen(
        [sys.executable, str(script)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
    )


def _finish(proc: subprocess.Popen) -> tuple[int, str, str]:
    try:
        out, err = proc.communicate(timeout=HANG_GUARD)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    return proc.returncode, out, err


def _wait_for(path: Path, proc: subprocess.Popen, count: int = 1) -> list[int]:
    """The pids written (one a line) to path once it holds count of them; fails if proc ends first."""
    end = time.monotonic() + HANG_GUARD
    while True:
        pids = [int(x) for x in path.read_text().split()] if path.exists() else []
        if len(pids) >= count:
            return pids
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < end, "the workers never started"
        time.sleep(0.02)


# ----------------------------------------------------------------------------- what fork_map keeps


@pytest.mark.parametrize("jobs", [1, 2, 5])
def test_results_in_order_and_the_same_for_any_jobs(jobs) -> None:
    x = sp.Symbol("x")

    def expand(k: int) -> sp.Expr:
        return sp.expand((x + k) ** 7 - k)

    want = [sp.srepr(expand(k)) for k in range(25)]
    assert [sp.srepr(e) for e in fork_map(expand, range(25), jobs=jobs)] == want


def test_fn_and_items_need_not_be_picklable() -> None:
    lock = threading.Lock()  # not picklable: the workers inherit it with the closure
    items = [(lock, k) for k in range(6)]
    assert list(fork_map(lambda it: it[1] * 10 if it[0] is lock else None, items, jobs=3)) == [0, 10, 20, 30, 40, 50]


def test_an_exception_is_raised_in_its_place_with_the_workers_traceback() -> None:
    def fn(k: int) -> int:
        if k == 3:
            raise ValueError(f"bad item {k}")
        return k

    got = []
    with pytest.raises(ValueError, match="bad item 3") as info:
        for r in fork_map(fn, range(8), jobs=3):
            got.append(r)
    assert got == [0, 1, 2]
    assert "in the worker, for item 3" in str(info.value.__cause__)
    assert 'raise ValueError(f"bad item {k}")' in str(info.value.__cause__)


def test_a_result_that_cannot_be_sent_is_a_clear_error() -> None:
    with pytest.raises(RuntimeError, match="the result of item 0 cannot be sent from the worker"):
        list(fork_map(lambda k: lambda: k, range(3), jobs=2))


def test_an_exception_that_cannot_be_rebuilt_is_sent_as_text() -> None:
    class OddError(Exception):
        def __init__(self, a: int, b: int) -> None:  # unpickling calls OddError(msg): a TypeError
            super().__init__(f"{a}/{b}")

    def fn(k: int) -> int:
        raise OddError(k, 2)

    with pytest.raises(RuntimeError, match=r"exception \(OddError: 0/2\) of item 0 cannot be sent"):
        list(fork_map(fn, range(3), jobs=2))


def test_closing_the_iterator_early_kills_every_worker(tmp_path) -> None:
    def fn(k: int) -> int:
        with open(tmp_path / "pids", "a") as f:
            f.write(f"{os.getpid()}\n")
        if k > 0:
            time.sleep(HANG_GUARD)
        return k

    it = fork_map(fn, range(10), jobs=3)
    assert next(it) == 0
    pids = set(int(x) for x in (tmp_path / "pids").read_text().split())
    it.close()
    assert pids and not [p for p in pids if _alive(p)]


def test_an_exception_in_the_caller_kills_every_worker(tmp_path) -> None:
    def fn(k: int) -> int:
        with open(tmp_path / "pids", "a") as f:
            f.write(f"{os.getpid()}\n")
        if k > 0:
            time.sleep(HANG_GUARD)
        return k

    with pytest.raises(KeyboardInterrupt):
        for _ in fork_map(fn, range(10), jobs=3):
            raise KeyboardInterrupt  # what Ctrl-C raises in the caller
    pids = set(int(x) for x in (tmp_path / "pids").read_text().split())
    assert pids and not [p for p in pids if _alive(p)]


def test_a_bad_timeout_is_refused() -> None:
    for bad in (0, -1, float("nan")):
        with pytest.raises(ValueError, match="timeout must be a positive number of seconds"):
            fork_map(abs, [1, 2], jobs=2, timeout=bad)


# ----------------------------------------------------------------------------- a worker that dies


def test_os_exit_in_a_worker_ends_the_map_naming_the_item(tmp_path) -> None:
    proc = _python(
        """
        import os
        from derivations.core.parallel import fork_map, WorkerDiedError
        try:
            list(fork_map(lambda k: os._exit(7) if k == 4 else k, list(range(9)), jobs=2))
        except WorkerDiedError as exc:
            print(exc)
        """,
        tmp_path,
    )
    status, out, err = _finish(proc)
    assert status == 0, err
    assert "died while computing item 4 (4): it exited with status 7" in out


def test_kill_9_of_a_worker_ends_the_map_and_stops_the_others(tmp_path) -> None:
    """The test kills a busy worker with SIGKILL (as the out-of-memory killer does): the map raises at once."""
    pids = tmp_path / "pids"
    proc = _python(
        f"""
        import os, time
        from derivations.core.parallel import fork_map, WorkerDiedError
        def fn(k):
            with open({str(pids)!r}, "a") as f:
                f.write(f"{{os.getpid()}}\\n")
            time.sleep({HANG_GUARD * 2})
        try:
            list(fork_map(fn, ["a", "b", "c"], jobs=2))
        except WorkerDiedError as exc:
            print(exc)
        """,
        tmp_path,
    )
    first, second = _wait_for(pids, proc, 2)[:2]
    os.kill(first, signal.SIGKILL)
    status, out, err = _finish(proc)
    assert status == 0, err
    assert f"worker process {first} died while computing item" in out
    assert "killed by SIGKILL (as the out-of-memory killer or kill -9 does)" in out
    assert not _alive(second), "the other worker outlived the map"


def test_a_dead_worker_in_a_real_build_is_an_error_not_a_hang(tmp_path) -> None:
    """A claim whose worker dies (os._exit) ends the build with exit 1 and the worker named; nothing written."""
    out = tmp_path / "out"
    proc = _python(
        f"""
        import os, sys
        import derivations.claims as claims
        import derivations.claims.runner as runner
        from derivations import cli
        real, target = claims.run_claim, claims.select(None)[3].id
        print(target, flush=True)
        def run_claim(claim, m):
            if claim.id == target:
                os._exit(9)
            return real(claim, m)
        runner.run_claim = run_claim  # verify_all runs the runner's
        sys.exit(cli.main(["--out", {str(out)!r}, "--quiet", "--no-pdf"]))
        """,
        tmp_path,
    )
    status, printed, err = _finish(proc)
    target = printed.split()[0]
    assert status == 1, err
    assert f"died while computing item 3 ({target!r}): it exited with status 9" in err
    assert "earlier outputs left as they were" in err
    assert not out.exists()


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_the_first_signal_stops_a_build_whose_workers_hang(tmp_path, signame) -> None:
    """A build whose two workers are stuck in a claim: one SIGTERM (or SIGINT, Ctrl-C) ends it, workers too."""
    pids = tmp_path / "pids"
    proc = _python(
        f"""
        import os, sys, time
        import derivations.claims as claims
        import derivations.claims.runner as runner
        from derivations import cli
        def run_claim(claim, m):
            with open({str(pids)!r}, "a") as f:
                f.write(f"{{os.getpid()}}\\n")
            time.sleep({HANG_GUARD * 2})
        runner.run_claim = run_claim  # verify_all runs the runner's
        sys.exit(cli.main(["--out", {str(tmp_path / "out")!r}, "--quiet", "--no-pdf"]))
        """,
        tmp_path,
    )
    workers = _wait_for(pids, proc, 2)
    os.kill(proc.pid, getattr(signal, signame))
    status, _, err = _finish(proc)
    assert status == (143 if signame == "SIGTERM" else 130), err
    assert "earlier outputs left as they were" in err
    assert not [p for p in workers if _alive(p)], "workers outlived the build"


def test_an_idle_worker_that_dies_is_replaced(tmp_path) -> None:
    """A worker killed between items (no item held) is replaced: the map completes."""
    gate = tmp_path / "gate"

    def fn(k: int) -> tuple[int, int]:
        if k == 1:  # item 1 waits until the test has killed the worker of item 0
            end = time.monotonic() + HANG_GUARD
            while not gate.exists() and time.monotonic() < end:
                time.sleep(0.01)
        return k, os.getpid()

    it = fork_map(fn, [0, 1], jobs=3)
    k, pid = next(it)  # the third worker holds nothing; item 0's worker is idle now
    os.kill(pid, signal.SIGKILL)
    while _alive(pid):
        time.sleep(0.01)
    gate.touch()
    assert k == 0 and next(it)[0] == 1 and list(it) == []


# ----------------------------------------------------------------------------- the time limit


def _nap(seconds: float) -> float:
    time.sleep(seconds)
    return seconds


@pytest.mark.parametrize("jobs", [1, 3])
def test_an_item_over_its_time_limit_yields_timed_out(jobs) -> None:
    got = list(fork_map(_nap, [0, HANG_GUARD, 0.01, HANG_GUARD, 0], jobs=jobs, timeout=0.5))
    assert got[0::2] == [0, 0.01, 0]
    assert got[1] == TimedOut(1, HANG_GUARD, 0.5) and got[3] == TimedOut(3, HANG_GUARD, 0.5)
    assert str(got[1]) == f"item 1 ({HANG_GUARD}) stopped after its time limit of 0.5 s"


def test_a_busy_loop_in_this_process_is_stopped_by_the_alarm() -> None:
    def spin(k: int) -> int:
        while True:
            k += 1

    before = signal.getsignal(signal.SIGALRM)
    assert list(fork_map(spin, [1], jobs=1, timeout=0.2)) == [TimedOut(0, 1, 0.2)]
    assert signal.getsignal(signal.SIGALRM) is before
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_the_alarm_is_not_swallowed_by_except_exception() -> None:
    def stubborn(k: int) -> str:
        try:
            time.sleep(HANG_GUARD)
        except Exception:  # noqa: BLE001 - what a careless fn does
            return "swallowed"
        return "slept"

    assert list(fork_map(stubborn, [0], jobs=1, timeout=0.2)) == [TimedOut(0, 0, 0.2)]


def test_an_outer_alarm_is_kept_and_the_previous_handler_restored() -> None:
    rang = []
    previous = signal.signal(signal.SIGALRM, lambda s, f: rang.append(s))
    try:
        signal.setitimer(signal.ITIMER_REAL, 30)
        assert list(fork_map(_nap, [0.01, 5], jobs=1, timeout=0.2)) == [0.01, TimedOut(1, 5, 0.2)]
        left, _ = signal.getitimer(signal.ITIMER_REAL)
        assert 0 < left <= 30 and rang == []
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_nested_limits_in_this_process() -> None:
    """An inner limit longer than the outer one: the outer one ends the outer item."""

    def outer(k: int) -> object:
        return list(fork_map(_nap, [HANG_GUARD], jobs=1, timeout=HANG_GUARD / 2))

    assert list(fork_map(outer, [0], jobs=1, timeout=0.3)) == [TimedOut(0, 0, 0.3)]
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_outside_the_main_thread_a_limit_forks_one_worker() -> None:
    got: list[object] = []
    t = threading.Thread(target=lambda: got.extend(fork_map(_nap, [0, HANG_GUARD], jobs=1, timeout=0.3)))
    t.start()
    t.join(HANG_GUARD)
    assert got == [0, TimedOut(1, HANG_GUARD, 0.3)]


def test_a_timed_out_worker_is_replaced_and_the_rest_computed(tmp_path) -> None:
    pids = tmp_path / "pids"

    def fn(k: int) -> int:
        with open(pids, "a") as f:
            f.write(f"{os.getpid()}\n")
        if k == 0:
            time.sleep(HANG_GUARD)
        return k

    got = list(fork_map(fn, range(6), jobs=2, timeout=1.0))
    assert got == [TimedOut(0, 0, 1.0), 1, 2, 3, 4, 5]
    first = int(pids.read_text().split()[0])
    assert not _alive(first), "the timed-out worker was not killed"


def test_the_result_types_of_the_api() -> None:
    """TimedOut and WorkerDiedError are what the module exports for the caller to recognize."""
    import derivations.core.parallel as par

    assert {"TimedOut", "WorkerDiedError", "fork_map", "default_jobs"} <= set(par.__all__)
    assert issubclass(WorkerDiedError, RuntimeError)


def test_what_the_workers_print_is_not_lost(tmp_path) -> None:
    """Workers killed at the end of the map have flushed what their items printed (stdout a pipe: buffered)."""
    proc = _python(
        """
        from derivations.core.parallel import fork_map
        def fn(k):
            print(f"item {k} printed")
            return k
        assert list(fork_map(fn, list(range(8)), jobs=3)) == list(range(8))
        """,
        tmp_path,
        buffered=True,
    )
    status, out, err = _finish(proc)
    assert status == 0, err
    assert sorted(re.findall(r"item \d printed", out)) == sorted(f"item {k} printed" for k in range(8))


def test_a_map_inside_a_worker() -> None:
    def inner(k: int) -> list[int]:
        return list(fork_map(lambda j: 10 * k + j, range(4), jobs=2))

    assert list(fork_map(inner, range(3), jobs=2)) == [[10 * k + j for j in range(4)] for k in range(3)]
