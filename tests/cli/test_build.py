"""The LaTeX build: goldens byte for byte, the command line, atomic writes, determinism, compilation."""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import sympy

from derivations import cli as build
from derivations.claims import Record
from derivations.cli import main
from derivations.render import outputs
from derivations.render.latex import FRAGMENT_ORDER
from derivations.render.outputs import render
from derivations.render.report import REPORT_FIELDS

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"
REGENERATE = (
    "python build_paper_tables.py --out tests/golden --no-pdf && rm -r tests/golden/report.json tests/golden/proofs"
)


@pytest.fixture(scope="module")
def files(records):
    return render(list(records.values()), total_seconds=0.0)


def test_every_fragment_matches_its_golden(files):
    names = [n for n in files if n.endswith(".tex")]
    assert set(names) == set(FRAGMENT_ORDER) | {"paper_tables.tex"}
    for name in names:
        golden = GOLDEN / name
        assert golden.is_file(), f"missing golden {name}; regenerate with: {REGENERATE}"
        assert files[name] == golden.read_bytes(), f"{name} differs from its golden; regenerate with: {REGENERATE}"


def test_report_has_the_promised_shape(files, records):
    import json

    report = json.loads(files["report.json"])
    assert set(report) == {"paper", "manuscript", "generated_by", "versions", "source_commit", "claims", "summary"}
    assert set(report["versions"]) == {"python", "sympy", "derivations"}
    assert report["versions"]["sympy"] == sympy.__version__
    assert re.fullmatch(r"[0-9a-f]{40}|unknown", report["source_commit"])
    assert len(report["claims"]) == len(records)
    for c in report["claims"]:
        assert set(REPORT_FIELDS) <= set(c)
        assert c["status"] in ("verified", "erratum", "definition", "failed")
        assert (c["printed_latex"] is None) == bool(c["no_printed_form"]), c["id"]
        assert c["derived_srepr"] is not None, c["id"]
    s = report["summary"]
    assert s["failed"] == 0 and s["verified"] + s["erratum"] + s["definition"] == len(records)


def test_report_srepr_rebuilds_the_sympy_objects(files, records):
    """report.json's srepr fields evaluate (in sympy's namespace) to the very printed and derived objects."""
    import json

    by_id = {c["id"]: c for c in json.loads(files["report.json"])["claims"]}
    from derivations.core.dual import DualUnit
    from derivations.core.units import Unit

    namespace = {**vars(sympy), "DualUnit": DualUnit, "Unit": Unit}  # eps and the bold units are Symbol subclasses
    checked = 0
    for rec in records.values():
        for side in ("printed", "derived"):
            obj, text = getattr(rec, side), by_id[rec.id][f"{side}_srepr"]
            if obj is None:
                assert text is None
            elif isinstance(obj, (sympy.Basic, sympy.MatrixBase)):
                assert eval(text, namespace) == obj, (rec.id, side)  # noqa: S307 - sympy's own srepr
                checked += 1
    assert checked > 100


def test_tex_holds_no_times(files):
    for name, data in files.items():
        if name.endswith(".tex"):
            assert b" ms" not in data and b"seconds" not in data


def test_unknown_label_exits_2(capsys):
    assert main(["--only", "(99)", "--quiet"]) == 2
    assert "unknown label(s): (99)" in capsys.readouterr().err


def test_bad_option_exits_2(capsys):
    assert main(["--frobnicate"]) == 2
    assert "unrecognized arguments: --frobnicate" in capsys.readouterr().err


def test_unwritable_out_exits_2(tmp_path, capsys):
    target = tmp_path / "afile"
    target.write_text("x")
    assert main(["--out", str(target), "--quiet"]) == 2
    assert "is not a folder" in capsys.readouterr().err
    if os.geteuid() != 0:  # root can write anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        assert main(["--out", str(ro / "out"), "--quiet"]) == 2


def _fake_records(records, fail: bool):
    out = []
    for r in records.values():
        copy = Record(**{**r.__dict__})
        out.append(copy)
    if fail:
        out[0].status = "failed"
        out[0].residual = "seeded failure"
    return out


def test_a_failed_claim_exits_1_and_leaves_outputs(tmp_path, records, monkeypatch, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "table_I.tex").write_text("previous")
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _fake_records(records, fail=True))
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 1
    assert (out / "table_I.tex").read_text() == "previous"
    assert sorted(p.name for p in out.iterdir()) == ["table_I.tex"]
    assert "FAILED" in capsys.readouterr().err


@pytest.mark.slow
def test_a_latex_error_leaves_outputs(tmp_path, records, monkeypatch):
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not on PATH: cannot provoke a LaTeX error")
    out = tmp_path / "out"
    out.mkdir()
    (out / "table_I.tex").write_text("previous")
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _fake_records(records, fail=False))
    real = outputs.fragment
    monkeypatch.setattr(
        outputs, "fragment", lambda recs, name: "\\undefinedcommand\n" if name == "errata.tex" else real(recs, name)
    )
    assert main(["--out", str(out), "--quiet"]) == 1
    assert (out / "table_I.tex").read_text() == "previous"


def test_successful_write_and_check(tmp_path, records, monkeypatch, capsys):
    out = tmp_path / "out"
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: _fake_records(records, fail=False))
    assert main(["--out", str(out), "--quiet", "--no-pdf"]) == 0
    assert (out / "report.json").is_file() and (out / "paper_tables.tex").is_file()
    assert main(["--out", str(out), "--quiet", "--check"]) == 0
    (out / "table_II.tex").write_text("tampered")
    assert main(["--out", str(out), "--quiet", "--check"]) == 1
    assert "differs: " in capsys.readouterr().err


#: One fresh proof run: the digest of every .tex and proofs/ file, and of report.json without its times.
_DIGESTS = (
    "import hashlib, json; from derivations.claims import verify_all; from derivations.render.outputs import render;"
    "f = render(verify_all(), total_seconds=0.0);"
    "print(hashlib.sha256(b''.join(f[k] for k in sorted(f)"
    " if k.endswith('.tex') or k.startswith('proofs/'))).hexdigest());"
    "r = json.loads(f['report.json']); [c.pop('seconds') for c in r['claims']]; r['summary'].pop('total_seconds');"
    "print(hashlib.sha256(json.dumps(r, sort_keys=True).encode()).hexdigest())"
)


def _digests_here(files) -> list[str]:
    import json

    tex = hashlib.sha256(
        b"".join(files[k] for k in sorted(files) if k.endswith(".tex") or k.startswith("proofs/"))
    ).hexdigest()
    report = json.loads(files["report.json"])
    for c in report["claims"]:
        c.pop("seconds")
    report["summary"].pop("total_seconds")
    return [tex, hashlib.sha256(json.dumps(report, sort_keys=True).encode()).hexdigest()]


def _digests_in_a_fresh_run(seed: str) -> list[str]:
    env = {**os.environ, "PYTHONHASHSEED": seed}
    proc = subprocess.run(
        [sys.executable, "-c", _DIGESTS], capture_output=True, text=True, env=env, cwd=ROOT, timeout=600
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.split()


@pytest.mark.slow
def test_outputs_are_identical_across_hash_seeds_and_runs(files):
    """The .tex and proofs/ files byte for byte, and report.json but for its times, in this run and two fresh runs."""
    here = _digests_here(files)
    assert _digests_in_a_fresh_run("1") == here
    assert _digests_in_a_fresh_run("12345") == here


@pytest.mark.slow
def test_paper_tables_compiles(tmp_path):
    exe = shutil.which("pdflatex")
    if exe is None:
        pytest.skip("pdflatex not on PATH (CI installs texlive-latex-base and texlive-latex-recommended)")
    for f in GOLDEN.glob("*.tex"):
        shutil.copy(f, tmp_path / f.name)
    proc = subprocess.run(
        [exe, "-interaction=nonstopmode", "-halt-on-error", "paper_tables.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert (tmp_path / "paper_tables.pdf").stat().st_size > 10_000


@pytest.mark.parametrize("module", ["derivations", "derivations.cli"])
def test_the_build_runs_as_a_module(module: str) -> None:
    """python -m derivations, and python -m derivations.cli."""
    done = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    prog = "python -m derivations" if module == "derivations" else "python -m derivations.cli"
    assert done.stdout.startswith(f"usage: {prog} [build] [options]")  # the program that runs, by its name
    assert not done.stderr
