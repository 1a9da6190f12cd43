"""A manuscript with no erratum builds, PDF included: errata.tex then says there is none.

An empty ``description`` environment is a LaTeX error ("Something's wrong--perhaps a missing \\item"), which
stopped pdflatex on the toolkit's own corrected manuscript (tests/golden/paper_corrected.md), so a corrected
revision got no PDF.
"""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import pytest

from derivations.cli import main
from derivations.render.latex import fragment

GOLDEN = Path(__file__).resolve().parents[1] / "golden"


def test_errata_tex_without_errata_is_no_empty_list(records) -> None:
    none = [replace(r, status="verified") if r.status == "erratum" else r for r in records.values()]
    tex = fragment(none, "errata.tex")
    assert "\\begin{description}" not in tex and "\\item" not in tex
    assert "\\section*{Errata}\nNone: every printed form that was compared is as derived." in tex
    some = fragment(list(records.values()), "errata.tex")  # the shipped transcription: its 13 errata, listed
    assert some.count("\\item[") == sum(r.status == "erratum" for r in records.values()) == 13


def test_errata_tex_counts_what_was_not_read(records) -> None:
    recs = [replace(r, status="verified") if r.status == "erratum" else r for r in records.values()]
    recs[0] = replace(recs[0], status="unread")
    assert "1 claim was not read or not decided (see their entries)." in fragment(recs, "errata.tex")


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_the_corrected_manuscript_builds_with_its_pdf(tmp_path, capsys) -> None:
    out = tmp_path / "out"
    assert main(["--paper", str(GOLDEN / "paper_corrected.md"), "--out", str(out), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "0 erratum" in err and "pdflatex failed" not in err
    assert (out / "paper_tables.pdf").read_bytes().startswith(b"%PDF")
    assert "None: every printed form that was compared is as derived." in (out / "errata.tex").read_text()
    assert (out / "paper_corrected.diff").read_bytes() == b""  # nothing to correct
