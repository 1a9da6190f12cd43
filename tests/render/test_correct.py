"""The corrected manuscript and an author's command line: --paper, --fail-on-errata, paper_corrected.*."""

from __future__ import annotations

from pathlib import Path

import pytest

from derivations.claims import verify_all
from derivations.cli import main
from derivations.paper import read_manuscript, shipped, to_latex
from derivations.render.correct import corrected_manuscript
from derivations.render.outputs import render

GOLDEN = Path(__file__).resolve().parents[1] / "golden"


def _planted(key: str, old: str, new: str) -> str:
    m = shipped()
    item = m.resolve(key)
    assert old in item.text
    return m.source[: item.span[0]] + item.text.replace(old, new, 1) + m.source[item.span[1] :]


def test_corrected_manuscript_and_diff_match_their_goldens(records):
    files = render(list(records.values()), total_seconds=0.0)
    for name in ("paper_corrected.md", "paper_corrected.diff"):
        assert files[name] == (GOLDEN / name).read_bytes(), f"{name} differs from its golden"
    diff = files["paper_corrected.diff"].decode()
    assert diff.startswith("--- a/paper.md\n+++ b/paper.md\n") and "not corrected" not in diff


def test_every_erratum_display_is_rewritten(records):
    text, uncorrected = corrected_manuscript(shipped(), list(records.values()))
    assert uncorrected == []
    fixed = read_manuscript(text)
    for rec in records.values():
        key = rec.printed_keys[0] if rec.printed_keys else None
        if rec.status == "erratum":
            assert fixed.resolve(key).text != shipped().resolve(key).text, rec.id
    assert fixed.resolve("det (50)").text == r"$\det(\widetilde{\widetilde{\mathbf{M}}}) = 1 + \frac{74}{\delta^{2}}$"
    assert fixed.resolve("(64)").text == r"r_{j-1} = \frac{w_{i,j}}{4 l_{i-1}}. \quad (64)"


@pytest.mark.slow
def test_the_corrected_manuscript_is_a_fixed_point(records):
    text, _ = corrected_manuscript(shipped(), list(records.values()))
    again = {r.id: r.status for r in verify_all(paper=text)}
    assert "erratum" not in again.values()
    for cid, rec in records.items():
        want = "verified" if rec.status == "erratum" else rec.status
        assert again[cid] == want, cid


def test_fail_on_errata_names_the_planted_claim(tmp_path, capsys):
    paper = tmp_path / "revision.md"
    paper.write_text(_planted("(9)", r"= -\mathbf{I}, \quad", r"= \mathbf{I}, \quad"), encoding="utf-8")
    rc = main(["--paper", str(paper), "--only", "(9)", "(10)", "--quiet", "--fail-on-errata"])
    err = capsys.readouterr().err
    assert rc == 1
    assert "--fail-on-errata: 1 claim(s) not verified: erratum (9)" in err


def test_without_fail_on_errata_an_erratum_is_a_finding_not_a_failure(tmp_path):
    paper = tmp_path / "revision.md"
    paper.write_text(_planted("(9)", r"= -\mathbf{I}, \quad", r"= \mathbf{I}, \quad"), encoding="utf-8")
    assert main(["--paper", str(paper), "--only", "(9)", "--quiet"]) == 0


def test_a_removed_display_is_unread_and_fails_the_author_build(tmp_path, capsys):
    m = shipped()
    item = m.resolve("(38)")
    paper = tmp_path / "revision.md"
    paper.write_text(m.source[: item.span[0] - 2] + m.source[item.span[1] + 2 :], encoding="utf-8")
    assert main(["--paper", str(paper), "--only", "(38)", "--quiet", "--fail-on-errata"]) == 1
    err = capsys.readouterr().err
    line = next(ln for ln in err.splitlines() if "unread (38)" in ln)  # file:line:col: unread (38): ...
    assert line.startswith(f"{paper}:") and "looked for display (38) after (37)" in line
    assert "(38) not found in the manuscript" in line


def test_a_missing_manuscript_is_a_usage_error(tmp_path, capsys):
    assert main(["--paper", str(tmp_path / "nope.md"), "--only", "(9)", "--quiet"]) == 2
    assert "cannot read the manuscript" in capsys.readouterr().err


def test_a_binary_manuscript_is_a_usage_error(tmp_path, capsys):
    bad = tmp_path / "paper.md"
    bad.write_bytes(b"\xff\xfe\x00garbage")
    assert main(["--paper", str(bad), "--only", "(9)", "--quiet"]) == 2
    assert "not UTF-8" in capsys.readouterr().err


@pytest.mark.slow
def test_a_latex_manuscript_gets_a_latex_correction(tmp_path):
    tex = tmp_path / "paper.tex"
    tex.write_text(to_latex(shipped()), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["--paper", str(tex), "--out", str(out), "--no-pdf", "--quiet"]) == 0
    corrected = (out / "paper_corrected.tex").read_text(encoding="utf-8")
    assert r"\tag{29}" in corrected and r"- 2 p_{1}^{2} - 2 p_{2}^{2} + 1" in corrected
    assert (out / "paper_corrected.diff").read_text(encoding="utf-8").startswith("--- a/paper.tex")
    again = {r.status for r in verify_all(paper=out / "paper_corrected.tex")}
    assert "erratum" not in again and "unread" not in again


def test_a_planted_error_in_a_verified_display_is_corrected():
    planted = read_manuscript(_planted("(26)", r"0 & t & 1 & 0", r"0 & -t & 1 & 0"))
    recs = verify_all("(26)", paper=planted)
    assert [r.status for r in recs] == ["erratum"]
    text, uncorrected = corrected_manuscript(planted, recs)
    assert uncorrected == []
    assert r"0 & \frac{t}{\sqrt{t^{2} + 1}} \cdot" not in text  # the cell is derived / the printed factor
    assert [r.status for r in verify_all("(26)", paper=text)] == ["verified"]


def test_the_text_as_written_is_read_only_while_it_matches(tmp_path):
    from derivations.render.correct import read_as_written

    paper = tmp_path / "p.md"
    paper.write_bytes(b"$$x = y \\quad (4)$$\r\n")
    m = read_manuscript(paper)
    assert m.source == "$$x = y \\quad (4)$$\n" and read_as_written(m) == "$$x = y \\quad (4)$$\r\n"
    paper.write_bytes(b"$$x = z \\quad (4)$$\r\n")  # changed since it was read
    assert read_as_written(m) is None
    with pytest.raises(ValueError, match="not the manuscript's source"):
        corrected_manuscript(m, [], original="something else")


def test_a_manuscript_given_as_text_keeps_its_own_line_endings():
    """The reader's source is the text itself: corrections are made there, nothing is mapped."""
    m = read_manuscript("a\nb\n")
    assert corrected_manuscript(m, [], original=None) == ("a\nb\n", [])
