"""A failed or interrupted build loses nothing, and a long run stops on a signal.

A failed claim, a write error, a LaTeX error or a failure while the outputs are swapped in leaves every output
as it was; SIGINT, SIGTERM and SIGKILL (real processes) stop the proofs, pdflatex and the swap cleanly, and the
next build repairs what a SIGKILL left.  Each is a row of the last table of ``docs/bad_input.md``.
"""

from __future__ import annotations

import os
import re
import shutil
import sys
from pathlib import Path

import pytest

from derivations import cli as build
from derivations.claims import STATUSES, Record, summary
from derivations.cli import main
from derivations.render import outputs

# ----------------------------------------------------------------------------- a failed build loses nothing


def _copies(records, *, fail: bool) -> list[Record]:
    out = [Record(**{**r.__dict__}) for r in records.values()]
    if fail:
        out[-1].status = "failed"
        out[-1].residual = "seeded failure"
    return out


@pytest.fixture
def previous(tmp_path):
    """An output folder holding a previous build (three files) and a snapshot of it."""
    out = tmp_path / "out"
    out.mkdir()
    for name in ("table_I.tex", "report.json", "paper_tables.pdf"):
        (out / name).write_bytes(f"previous {name}".encode())
    return out, {p.name: p.read_bytes() for p in out.iterdir()}


def _unchanged(out: Path, snapshot: dict[str, bytes]) -> None:
    assert {p.name: p.read_bytes() for p in out.iterdir()} == snapshot
    _no_leftovers(out)


def _no_leftovers(out: Path) -> None:
    left = [p.name for p in out.parent.iterdir() if p.name.startswith(".build-")]
    assert not left, f"temporary files left behind: {left}"


def test_a_failed_claim_leaves_every_output_as_it_was(previous, records, monkeypatch, capsys) -> None:
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=True))
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 1
    err = capsys.readouterr().err
    assert "FAILED" in err and "seeded failure" in err and "claims failed: outputs left as they were" in err
    _unchanged(out, snapshot)


def test_a_write_error_leaves_every_output_as_it_was(previous, records, monkeypatch, capsys) -> None:
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    real, calls = Path.write_bytes, []

    def flaky(self: Path, data: bytes) -> int:
        calls.append(self.name)
        if len(calls) == 5:
            raise OSError(28, "No space left on device")
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", flaky)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 1
    err = capsys.readouterr().err
    assert "No space left on device" in err and f"outputs in {out} left as they were" in err
    _unchanged(out, snapshot)


@pytest.mark.slow
def test_a_latex_error_leaves_every_output_as_it_was(previous, records, monkeypatch, capsys) -> None:
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not on PATH: cannot provoke a LaTeX error")
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    real = outputs.fragment
    monkeypatch.setattr(
        outputs, "fragment", lambda recs, name: "\\undefinedcommand\n" if name == "errata.tex" else real(recs, name)
    )
    assert main(["--out", str(out), "--quiet"]) == 1
    assert "pdflatex failed on paper_tables.tex" in capsys.readouterr().err
    _unchanged(out, snapshot)


def _fail_on_swap_in(monkeypatch, exc: BaseException) -> None:
    """os.replace raises exc when it would move the finished .build-out.new folder into place."""
    real = os.replace

    def flaky(src, dst):  # noqa: ANN001
        if Path(src).name == ".build-out.new":
            raise exc
        return real(src, dst)

    monkeypatch.setattr(build.os, "replace", flaky)


@pytest.mark.parametrize(
    "exc,status", [(OSError(5, "Input/output error"), 1), (KeyboardInterrupt(), 130)], ids=["EIO", "SIGINT"]
)
def test_a_failure_while_swapping_the_outputs_in_leaves_them_as_they_were(
    previous, records, monkeypatch, capsys, exc, status
) -> None:
    out, snapshot = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    _fail_on_swap_in(monkeypatch, exc)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == status
    assert "left as they were" in capsys.readouterr().err
    _unchanged(out, snapshot)


def test_sigterm_during_the_swap_waits_for_it_to_complete(previous, records, monkeypatch, capsys) -> None:
    """SIGTERM arriving between the two renames is held back: DIR is wholly the new build, nothing left over."""
    import signal

    out, _ = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    real = os.replace

    def signalled(src, dst):  # noqa: ANN001
        if Path(dst).name == ".build-out.old":
            os.kill(os.getpid(), signal.SIGTERM)
        return real(src, dst)

    monkeypatch.setattr(build.os, "replace", signalled)
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 143
    assert "terminated (SIGTERM)" in capsys.readouterr().err
    assert (out / "table_I.tex").read_bytes() != b"previous table_I.tex"
    assert (out / "paper_tables.tex").is_file() and not (out / "paper_tables.pdf").exists()
    _no_leftovers(out)


def test_files_the_build_does_not_write_are_kept(previous, records, monkeypatch) -> None:
    out, _ = previous
    (out / "notebooks").mkdir()
    (out / "notebooks" / "index.html").write_text("kept")
    (out / "notes.txt").write_text("kept too")
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    assert (out / "notebooks" / "index.html").read_text() == "kept" and (out / "notes.txt").read_text() == "kept too"
    _no_leftovers(out)


@pytest.mark.parametrize(
    "fail", [None, OSError(5, "Input/output error"), KeyboardInterrupt()], ids=["ok", "EIO", "SIGINT"]
)
def test_out_a_mount_point_is_written_entry_by_entry(previous, records, monkeypatch, fail) -> None:
    """A mount point (a docker volume) cannot be renamed: its entries are swapped one by one, restored on failure."""
    out, snapshot = previous
    (out / "notes.txt").write_text("kept")
    snapshot["notes.txt"] = b"kept"
    monkeypatch.setattr(os.path, "ismount", lambda p: os.path.realpath(p) == os.path.realpath(out))
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    if fail is not None:
        real, calls = os.replace, []

        def flaky(src, dst):  # noqa: ANN001
            calls.append(dst)
            if len(calls) == 7:
                raise fail
            return real(src, dst)

        monkeypatch.setattr(build.os, "replace", flaky)
    status = main(["--out", str(out), "--quiet", "--no-pdf"])
    if fail is None:
        assert status == 0 and (out / "notes.txt").read_text() == "kept" and not (out / "paper_tables.pdf").exists()
        assert (out / "table_II.tex").is_file() and not [p for p in out.iterdir() if p.name.startswith(".build-")]
        _no_leftovers(out)
    else:
        assert status == (1 if isinstance(fail, OSError) else 130)
        _unchanged(out, snapshot)
        assert not [p for p in out.iterdir() if p.name.startswith(".build-")]


@pytest.mark.parametrize("how", ["--no-pdf", "no-pdflatex"])
def test_no_stale_pdf_survives_a_build(previous, records, monkeypatch, capsys, tmp_path, how) -> None:
    """Without a new PDF the earlier one is removed, and --quiet still says so (and gives the summary)."""
    out, _ = previous
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    argv = ["--out", str(out), "--quiet"]
    if how == "--no-pdf":
        argv.append("--no-pdf")
    else:
        (tmp_path / "empty-bin").mkdir()
        monkeypatch.setenv("PATH", str(tmp_path / "empty-bin"))
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert not (out / "paper_tables.pdf").exists()
    assert f"removed the earlier {out / 'paper_tables.pdf'}" in captured.err
    counts = summary(records.values())["counts"]
    line = ", ".join(f"{counts[k]} {k}" for k in STATUSES)
    assert re.search(rf"{len(records)} claims in [\d.]+ s: {line}", captured.err)
    if how == "no-pdflatex":
        assert "pdflatex not found: paper_tables.pdf not written" in captured.err
    assert captured.out == ""
    _no_leftovers(out)


def test_out_through_a_symlink_to_another_file_system(records, monkeypatch, tmp_path) -> None:
    shm = Path("/dev/shm")
    if not shm.is_dir() or os.stat(shm).st_dev == os.stat(tmp_path).st_dev:
        pytest.skip("no tmpfs at /dev/shm on another device than the test folder")
    import tempfile

    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    with tempfile.TemporaryDirectory(dir=shm) as elsewhere:
        target = Path(elsewhere) / "out"
        target.mkdir()
        (target / "paper_tables.pdf").write_text("old")
        link = tmp_path / "out"
        link.symlink_to(target)
        assert main(["--out", str(link), "--quiet", "--no-pdf"]) == 0
        assert link.is_symlink() and (target / "table_I.tex").is_file() and not (target / "paper_tables.pdf").exists()
        _no_leftovers(target)
        assert main(["--out", str(Path(elsewhere) / "fresh" / "out"), "--quiet", "--no-pdf"]) == 0
        assert (Path(elsewhere) / "fresh" / "out" / "report.json").is_file()


# ----------------------------------------------------------------------------- signals (real processes)


ROOT = Path(__file__).resolve().parents[2]


#: Runs build.main with verify_all replaced by records unpickled from argv[1]: the faults below hit the writing.
_DRIVER = (
    "import pickle, sys; from derivations import cli as build; recs = pickle.load(open(sys.argv[1], 'rb'));"
    "build.verify_all = lambda *a, **k: recs; sys.exit(build.main(sys.argv[2:]))"
)


def _start(argv: list[str], **env: str):  # noqa: ANN202 - a Popen
    import subprocess

    return subprocess.Popen(
        [sys.executable, *argv],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group: the workers and pdflatex can be counted and killed
        env={**os.environ, **env},
    )


def _group_gone(pgid: int, within: float = 2.0) -> bool:
    import time

    end = time.monotonic() + within
    while time.monotonic() < end:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def _stop(proc) -> tuple[int, float, str]:  # noqa: ANN001
    """Wait for proc to exit: (status, seconds waited, stderr)."""
    import time

    start = time.monotonic()
    try:
        _, err = proc.communicate(timeout=10)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, 9)
    return proc.returncode, time.monotonic() - start, err


@pytest.mark.slow
@pytest.mark.parametrize("signame,to_group", [("SIGINT", True), ("SIGINT", False), ("SIGTERM", False)])
def test_an_interrupt_during_the_proofs_stops_everything(previous, signame, to_group) -> None:
    """A real build with its 2 worker processes, interrupted after 5 claims: exit 130/143 at once, nothing left."""
    import signal

    out, snapshot = previous
    proc = _start(["build_paper_tables.py", "--out", str(out), "--no-pdf"], DERIVATIONS_JOBS="2")
    for _ in range(5):
        assert proc.stdout.readline(), proc.stderr.read()
    (os.killpg if to_group else os.kill)(proc.pid, getattr(signal, signame))
    status, seconds, err = _stop(proc)
    assert status == (130 if signame == "SIGINT" else 143) and seconds < 2.0, (status, seconds, err)
    assert "earlier outputs left as they were" in err
    assert _group_gone(proc.pid), "worker processes outlived the build"
    _unchanged(out, snapshot)


@pytest.mark.slow
def test_a_slow_symbolic_factorization_stops_on_ctrl_c() -> None:
    import signal
    import time

    code = (
        "import sympy as sp, sys; from derivations import cayley_factor; from derivations.core.motions import *;"
        "a, b, c, x, y, z = sp.symbols('a b c x y z', real=True); t = sp.symbols('t1:4', real=True);"
        "M = half_angle(rotation_x(a), a, t[0]) * half_angle(rotation_y(b), b, t[1]) * translation((x, y, z))"
        " * half_angle(rotation_z(c), c, t[2]); X = rotation4d_from_homogeneous(M);"
        "print('started', flush=True); cayley_factor(X)"
    )
    proc = _start(["-c", code])
    assert proc.stdout.readline().strip() == "started", proc.communicate()
    time.sleep(1.0)
    os.kill(proc.pid, signal.SIGINT)
    status, seconds, err = _stop(proc)
    assert status != 0 and "KeyboardInterrupt" in err and seconds < 2.0, (status, seconds, err[-500:])


def _fake_pdflatex(folder: Path) -> tuple[Path, Path]:
    """A pdflatex that writes half a PDF, says so in a marker file, and hangs."""
    bin_dir, marker = folder / "bin", folder / "pdflatex-started"
    bin_dir.mkdir()
    exe = bin_dir / "pdflatex"
    exe.write_text(f"#!/bin/sh\nprintf '%%PDF-1.5 trunc' > paper_tables.pdf\ntouch {marker}\nexec sleep 60\n")
    exe.chmod(0o755)
    return bin_dir, marker


def _run_until_pdflatex(previous, records, tmp_path):  # noqa: ANN001, ANN202
    import pickle
    import time

    out, _ = previous
    pickled = tmp_path / "records.pickle"
    pickled.write_bytes(pickle.dumps(list(records.values())))
    bin_dir, marker = _fake_pdflatex(tmp_path)
    proc = _start(
        ["-c", _DRIVER, str(pickled), "--out", str(out), "--quiet"],
        PATH=f"{bin_dir}:{os.environ['PATH']}",
        TMPDIR=str(tmp_path),  # the killed run's sandbox stays out of /tmp
    )
    end = time.monotonic() + 60
    while not marker.exists():
        assert proc.poll() is None and time.monotonic() < end, proc.communicate()
        time.sleep(0.05)
    return proc


@pytest.mark.slow
def test_sigterm_during_pdflatex_leaves_no_partial_pdf(previous, records, tmp_path) -> None:
    import signal

    out, snapshot = previous
    proc = _run_until_pdflatex(previous, records, tmp_path)
    os.kill(proc.pid, signal.SIGTERM)
    status, seconds, err = _stop(proc)
    assert status == 143 and seconds < 2.0, (status, seconds, err)
    assert _group_gone(proc.pid), "pdflatex outlived the build"
    _unchanged(out, snapshot)


@pytest.mark.slow
def test_sigkill_during_pdflatex_is_repaired_by_the_next_build(previous, records, tmp_path, monkeypatch) -> None:
    import signal

    out, snapshot = previous
    proc = _run_until_pdflatex(previous, records, tmp_path)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate()
    assert {p.name: p.read_bytes() for p in out.iterdir()} == snapshot  # DIR untouched, no partial PDF in it
    left = sorted(p.name for p in out.parent.iterdir() if p.name.startswith(".build-"))
    assert left == [".build-out.lock", ".build-out.new"]
    assert not (out.parent / ".build-out.new" / "paper_tables.pdf").exists()  # pdflatex writes in its sandbox
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _copies(records, fail=False))
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    _no_leftovers(out)
