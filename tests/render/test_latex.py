"""What readers see in the PDF: prose with real mathematics, displays that fit the page, errata marked, and a
reproducible PDF whose failures keep their log."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest
import sympy as sp

from derivations import cli as build
from derivations.claims import Record
from derivations.cli import main
from derivations.render import outputs
from derivations.render.latex import (
    LINE_WIDTH,
    compile_pdf,
    differing,
    display,
    fragments,
    text_tex,
)
from derivations.render.latex.blocks import _counterexample
from derivations.render.latex.layout import _width
from derivations.render.outputs import render

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"


@pytest.fixture(scope="module")
def frags(records):
    return fragments(list(records.values()))


# ----------------------------------------------------------------------------- prose and mathematics


@pytest.mark.parametrize(
    ("text", "math"),
    [
        ("(1) = R^L R^R", r"$(1) = \mathbf{R}^{L} \mathbf{R}^{R}$"),
        ("alpha_1 = alpha_2 is left", r"$\alpha_{1} = \alpha_{2}$ is left"),
        ("entry 1 - 2p_1^2 - 2p_2^2", r"entry $1 - 2p_{1}^{2} - 2p_{2}^{2}$"),
        ("(-13, -4, 17)/(3 sqrt(3))", r"$(-13, -4, 17)/(3 \sqrt{3})$"),
        ("r_{j-1} = w_ij / l_{i-1}", r"$r_{j-1} = w_{ij} / l_{i-1}$"),
        ("(I t; 0 1) <-> (I eps t; 1)", r"$(\mathbf{I} t; 0 1) \leftrightarrow (\mathbf{I} \varepsilon t; 1)$"),
        ("The map F: (R t) -> (R eps t)", r"The map $F$: $(\mathbf{R} t) \to (\mathbf{R} \varepsilon t)$"),
        ("modulo |n| = 1 and", r"modulo $\lvert n\rvert = 1$ and"),
        ("theta_hat = theta + eps d", r"$\hat{\theta} = \theta + \varepsilon d$"),
    ],
)
def test_plain_text_mathematics_is_typeset_as_math(text: str, math: str) -> None:
    assert text_tex(text) == math


def test_prose_stays_prose_and_is_escaped() -> None:
    assert text_tex("A 4D rotation in its two invariant planes") == "A 4D rotation in its two invariant planes"
    assert text_tex("Table I, the core's matrix: 50% & more") == r"Table I, the core's matrix: 50\% \& more"
    assert text_tex('F. Thomas, "Approaching"') == "F. Thomas, ``Approaching''"


def test_dollar_markup_is_math_and_the_rest_prose() -> None:
    assert text_tex(r"the $\mathbf{R}^L$ factor_1 & co") == r"the $\mathbf{R}^L$ factor\_1 \& co"


def test_no_title_note_or_correction_leaves_escaped_ascii_math(frags) -> None:
    for name, tex in frags.items():
        for bad in (r"\textasciicircum", "sqrt(", "alpha\\_", "->", "<->", "R^L R^R"):
            assert bad not in tex, (name, bad)


# ----------------------------------------------------------------------------- displays


def test_no_claim_is_shrunk_or_left_out(frags, records) -> None:
    body = "".join(frags.values())
    assert r"\resizebox" not in "".join(v for k, v in frags.items() if not k.startswith("table_"))
    assert "see report.json" not in body
    for rec in records.values():
        if rec.note and not rec.id.startswith(("Table", "K")):
            assert text_tex(rec.note) in body, rec.id


def test_every_display_line_fits_the_page(frags) -> None:
    """Each line of each claim's display is within the line width (as estimated; the PDF test measures)."""
    for name, tex in frags.items():
        if not name.startswith(("eq_", "errata")):
            continue
        for block in re.findall(r"\\begin\{align\*\}(.*?)\\end\{align\*\}", tex, re.S):
            for line in block.split(r"\\" + "\n"):
                for part in line.split(r" \\ &\quad "):
                    assert _width(part) <= LINE_WIDTH + 16, (name, part[:120])


def test_a_long_matrix_is_listed_entry_by_entry_with_its_sums_broken() -> None:
    a, b = sp.symbols("a b")
    m = sp.Matrix(4, 4, lambda i, j: sp.expand((a + b + i + j + 1) ** 5) if i == j else 0)
    tex = display(m)
    assert r"(1,1)\colon" in tex and r"(4,4)\colon" in tex and "the other 12 entries" in tex
    short = display(sp.Matrix([[a, 0], [0, b]]))
    assert short == "\\begin{align*}\n&\\begin{pmatrix}a & 0\\\\0 & b\\end{pmatrix}\n\\end{align*}\n"
    assert tex.count(r"\\ &\quad") >= 4  # each long diagonal entry is set over several lines


def test_differing_is_exact_and_entrywise() -> None:
    t = sp.Symbol("t")
    assert differing(sp.Matrix([[1, 2 * t / (t**2 + 1)]]), sp.Matrix([[1, -2 * t / (1 + t**2)]])) == {(0, 1)}
    assert differing(sp.Matrix([[sp.sqrt(2) / 2]]), sp.Matrix([[1 / sp.sqrt(2)]])) == set()
    assert differing([1, (t + 1) ** 2], [1, t**2 + 2 * t + 1]) == [False, False]
    assert differing(sp.Matrix([[1, 2]]), sp.Matrix([[1], [2]])) is None


def test_errata_highlight_the_entries_that_differ(frags, records) -> None:
    errata = frags["errata.tex"]
    assert "Printed" in errata and "Paper:" not in "".join(frags.values())
    items = errata.split(r"\item[")[1:]
    shown = [r for r in records.values() if r.status == "erratum"]
    assert len(items) == len(shown)
    for rec, item in zip(shown, items):
        marks = differing(rec.printed, rec.derived) if rec.printed is not None else None
        if marks is not None:
            assert r"\differs{" in item, rec.id
    r_y = frags["table_I.tex"]
    assert "Erratum cells" in r_y and r"\mathbf{R}_{y}" in r_y and r"\differs{" in r_y
    assert "No cell is an erratum" in frags["table_II.tex"]


def test_each_erratum_shows_its_counterexample(frags, records) -> None:
    errata = frags["errata.tex"]
    for rec in records.values():
        if rec.status == "erratum" and rec.counterexample:
            assert errata.count(r"\emph{Counterexample}") >= 1
    det = next(r for r in records.values() if r.id == "det (50)")
    assert det.counterexample["point"] == {"delta": "3/4"}
    assert (
        r"\emph{Counterexample} at component 2 with $\delta = \frac{3}{4}$: "
        r"printed $- \frac{71}{9}$, derived $\frac{1193}{9}$" in errata
    )
    copy = Record(**{**det.__dict__})
    copy.counterexample = None
    assert _counterexample(copy) == ""


def _prose_of(tex: str) -> str:
    """The text of a fragment outside mathematics and comments."""
    tex = "\n".join(line for line in tex.splitlines() if not line.startswith("%"))
    tex = re.sub(r"\\begin\{(align\*|equation\*)\}.*?\\end\{\1\}", " ", tex, flags=re.S)
    tex = re.sub(r"\\\[.*?\\\]", " ", tex, flags=re.S)
    return re.sub(r"(?<!\\)\$.*?(?<!\\)\$", " ", tex, flags=re.S)


def test_no_internal_repr_in_any_fragment(frags) -> None:
    """No Python or sympy text reaches the reader: no None, no **, no sqrt(, no * or +- in prose, no escaped
    identifiers (l\\_\\{i-1\\}), no "differs at", and every place is numbered from 1."""
    for name, tex in frags.items():
        body = "\n".join(line for line in tex.splitlines() if not line.startswith("%"))
        for bad in ("None", "**", "sqrt(", "differs at", "\\textasciicircum"):
            assert bad not in body, (name, bad)
        prose = _prose_of(tex).replace("\\begin{align*}", "").replace("\\end{align*}", "")
        prose = re.sub(r"\\(sub)*section\*", "", prose)
        for bad in (r"\*", r"\+-", r"-\+", r"\\_", r"\\\{"):
            m = re.search(bad, prose)
            assert m is None, (name, prose[max(0, m.start() - 60) : m.end() + 40])
        for m in re.finditer(r"\b(?:entry|member|component|row|column|at) \$?\(([\d, ]+)\)", body):
            assert "0" not in re.split(r"[, ]+", m.group(1)), (name, m.group(0))
        assert not re.search(r"\((?:0,\d+|\d+,0)\)\\colon|\[0\]\\colon|\\text\{row 0\}", body), name


def test_every_heading_is_kept_with_what_follows(frags) -> None:
    for name, tex in frags.items():
        for m in re.finditer(r"\\(?:sub)?section\*", tex):
            assert tex[: m.start()].endswith("\\needlines{10}"), name
        if name.startswith("eq_"):  # no break allowed between a group's heading and its first claim
            assert "\\penalty-100" not in tex.split("\\begin{description}")[1][:200], name


def test_no_display_is_longer_than_a_page_would_hold(frags) -> None:
    """The rule for long derived forms: no display of a claim exceeds the bound; what is not shown is said."""
    for name, tex in frags.items():
        for block in re.findall(r"\\begin\{align\*\}(.*?)\\end\{align\*\}", tex, re.S):
            assert len(block) <= 4000, (name, block[:200])
    assert "polynomials of degree 4" in frags["eq_14-16.tex"]  # (15): its first entry, the others in words
    assert "left-isoclinic matrix with these coefficients" in frags["eq_35-40.tex"]  # (38)


def test_an_abridged_matrix_shows_what_differs_or_its_structure() -> None:
    a, b = sp.symbols("a b")
    big = sp.Matrix(4, 4, lambda i, j: sp.expand((a + b + i + j + 1) ** 7))
    tex = display(big)
    assert r"(1,1)\colon" in tex and "are polynomials of degree 7 in $a$, $b$" in tex and len(tex) < 4000
    wrong = big.copy()
    wrong[2, 3] += 1
    marked = display(wrong, {(2, 3)})
    assert r"\differs{(3,4)}" in marked and r"(1,1)\colon" not in marked
    assert "the 15 entries not shown are the same in the printed and the derived form" in marked
    from derivations.core.algebra import left_isoclinic

    iso = display(left_isoclinic([sp.expand((a + b + k) ** 8) for k in range(4)]))
    assert "left-isoclinic matrix with these coefficients" in iso and r"\mathbf{A}_3\colon" in iso


def test_floats_are_shown_at_the_printed_precision_with_the_exact_value_beside(frags) -> None:
    eq = frags["eq_46-52.tex"]
    assert r"\text{Derived, to 4 decimals: } \left(0.5204, 0.5152, 0.4996, 0.4632\right)" in eq
    assert r"\text{Printed: } \left(0.4804, 0.4852, 0.4996, 0.5332\right)" in eq
    assert "0.52044452153904" not in eq  # not the float's 17 digits: the exact value of the same steps
    assert r"\text{Derived exactly: } \left(\frac{\sqrt{43338}}{400}, \frac{99 \sqrt{43338}}{40000}" in eq


def test_the_61_erratum_marks_its_unmatched_entries(frags) -> None:
    item = frags["errata.tex"].split(r"\item[{(61)}]")[1].split(r"\item[")[0]
    printed, derived = item.split(r"\emph{Derived:}")
    assert printed.count(r"\differs{") == 5 and derived.count(r"\differs{") == 5
    for other in frags["errata.tex"].split(r"\item[")[1:]:  # every erratum marks what differs
        assert r"\differs{" in other, other[:80]


def test_findings_are_in_one_based_words() -> None:
    from derivations.render.latex import finding_tex

    assert finding_tex("differs at (1, 0, 0): 2") == "differs at member 2, entry $(1,1)$: $2$"
    assert finding_tex("differs at None: 10") == "differs: $10$"
    assert "None" not in finding_tex("printed and derived were not proved equal at None, and no point")


# ----------------------------------------------------------------------------- the PDF


def _pdflatex_or_skip() -> None:
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not on PATH (CI installs texlive-latex-base and texlive-latex-recommended)")


def _golden_copy(folder: Path) -> Path:
    folder.mkdir()
    for f in GOLDEN.glob("*.tex"):
        shutil.copy(f, folder / f.name)
    return folder


def test_two_builds_give_the_same_pdf_bytes(tmp_path, monkeypatch) -> None:
    _pdflatex_or_skip()
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    first, second = _golden_copy(tmp_path / "a"), _golden_copy(tmp_path / "b")
    assert compile_pdf(first) is None
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")  # a different clock changes nothing either
    assert compile_pdf(second) is None
    a, b = (first / "paper_tables.pdf").read_bytes(), (second / "paper_tables.pdf").read_bytes()
    assert a == b
    assert b"/CreationDate" not in a and b"/ID" not in a
    assert sorted(p.name for p in first.iterdir() if not p.name.endswith(".tex")) == ["paper_tables.pdf"]


def test_the_pdf_has_no_overfull_lines(tmp_path) -> None:
    """Every display fits the page: pdflatex reports no box more than 10 pt too wide."""
    _pdflatex_or_skip()
    folder = _golden_copy(tmp_path / "c")
    proc = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "paper_tables.tex"],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout[-2000:]
    log = (folder / "paper_tables.log").read_text(errors="replace")
    wide = [float(x) for x in re.findall(r"Overfull \\hbox \(([\d.]+)pt too wide\)", log)]
    assert all(w < 10 for w in wide), wide


def test_a_latex_error_keeps_the_log_and_prints_the_error(tmp_path, records, monkeypatch, capsys) -> None:
    _pdflatex_or_skip()
    out = tmp_path / "out"
    monkeypatch.setattr(build, "verify_all", lambda *a, **k: [Record(**{**r.__dict__}) for r in records.values()])
    real = outputs.fragment
    monkeypatch.setattr(
        outputs, "fragment", lambda recs, name: "\\undefinedcommand\n" if name == "errata.tex" else real(recs, name)
    )
    assert main(["--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "! Undefined control sequence." in err and "l.1 \\undefinedcommand" in err
    kept = tmp_path / "out-pdflatex.log"  # beside the output folder, which is left as it was
    assert "Undefined control sequence" in kept.read_text()
    assert f"kept in {kept}" in err
    assert not out.exists() or not any(out.iterdir())


def test_render_is_deterministic(records) -> None:
    a = render(list(records.values()), total_seconds=0.0)
    b = render(list(records.values()), total_seconds=0.0)
    assert {k: v for k, v in a.items() if k.endswith(".tex")} == {k: v for k, v in b.items() if k.endswith(".tex")}


def test_every_claim_is_typeset_in_exactly_one_place(records):
    """Each claim's block (or table cell) is marked once in the whole document, in the fragment placements() names;
    errata.tex repeats the errata as a list and is not a place."""
    import collections
    import re as _re

    from derivations.render.latex import fragments, placements

    recs = list(records.values())
    frs = fragments(recs)
    where = placements(recs)
    seen: collections.Counter[str] = collections.Counter()
    found: dict[str, str] = {}
    for name, text in frs.items():
        if name == "errata.tex":
            continue
        for m in _re.finditer(r"^% claim: (.+)$", text, _re.M):
            seen[m.group(1)] += 1
            found[m.group(1)] = name
    assert set(seen) == set(records), sorted(set(records) - set(seen))
    assert all(n == 1 for n in seen.values()), [k for k, n in seen.items() if n != 1]
    assert found == where
