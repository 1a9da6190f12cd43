"""The manuscript is the input: every claim reads its printed form from the manuscript it is given.

The shipped transcription is checked against itself always, and against the extracted paper when it is found
(``$DERIVATIONS_PAPER`` or ``../shared/paper/``); a LaTeX manuscript written from it checks the same; a
missing display makes its claim ``unread``; one changed character in any compared display changes its claim's
verdict (its status; for an erratum, its counterexample).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from derivations.claims import registry, run_claim, summary, verify_all
from derivations.paper import (
    LOCATORS,
    SENTENCES,
    SHIPPED,
    UnreadError,
    one_character_changes,
    prose_words,
    read_manuscript,
    shipped,
    to_latex,
)

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = registry()


def _paper_path() -> Path | None:
    candidates = []
    if os.environ.get("DERIVATIONS_PAPER"):
        candidates.append(Path(os.environ["DERIVATIONS_PAPER"]))
    candidates.append(ROOT.parent / "shared" / "paper" / "000_a42d5af4fc59ebc4.txt")
    return next((c for c in candidates if c.is_file()), None)


PAPER = _paper_path()
needs_paper = pytest.mark.skipif(
    PAPER is None,
    reason="the extracted paper is not here (set DERIVATIONS_PAPER or provide ../shared/paper/): "
    "the shipped transcription is still checked against itself",
)
KEYS = sorted({k for c in CLAIMS for k in c.printed_keys})


def test_shipped_transcription_resolves_every_printed_key():
    m = shipped()
    assert m.format == "markdown"
    for key in KEYS:
        item = m.resolve(key)
        assert item.text.strip(), key
        assert m.source[item.span[0] : item.span[1]] == item.text or item.kind == "table", key


def test_every_locator_is_used_and_every_named_key_has_one():
    named = {k for k in KEYS if not re.fullmatch(r"\(\d+\)", k) and not k.startswith("sentence: ")}
    assert set(LOCATORS) == named
    assert {k for k in KEYS if k.startswith("sentence: ")} == set(SENTENCES)


@needs_paper
def test_shipped_transcription_is_verbatim():
    paper = PAPER.read_text(encoding="utf-8")
    for item in shipped().items:
        for line in item.text.split("\n"):
            assert line in paper, f"line {item.line} of the shipped transcription is not in the paper: {line[:80]!r}"


@needs_paper
def test_full_paper_resolves_as_the_shipped_transcription():
    full = read_manuscript(PAPER)
    for key in KEYS:
        a, b = shipped().resolve(key), full.resolve(key)
        if a.kind == "sentence":  # the transcription keeps the sentence, the paper its paragraph
            assert prose_words(a.text) in prose_words(b.text), key
        else:
            assert (a.text, a.cells, a.number) == (b.text, b.cells, b.number), key


def test_latex_manuscript_resolves_as_the_shipped_transcription():
    """The LaTeX written from the transcription reads back to the same displays and table cells."""
    latex = read_manuscript(to_latex(shipped()), format="latex")
    for key in KEYS:
        a, b = shipped().resolve(key), latex.resolve(key)

        def cells(it):  # the markdown writes a cell's formula in $...$, the LaTeX table does not
            return tuple(tuple(c.strip("$") for c in row) for row in it.cells)

        assert (a.kind, cells(a)) == (b.kind, cells(b)), key
        if a.kind != "table":  # the same formula but for the markdown's number tag and line breaks
            assert a.formula.split() == b.formula.split(), key


def test_latex_manuscript_numbers_what_the_transcription_numbers():
    """Numbered displays are written as equation with their tag, the others as equation*, so reading the LaTeX
    back numbers exactly the same displays (no counter number given to an unnumbered one)."""
    latex = read_manuscript(to_latex(shipped()), format="latex")
    assert [it.number for it in latex.items if it.kind != "inline"] == [
        it.number for it in shipped().items if it.kind != "inline"
    ]


def test_an_empty_latex_display_is_read_as_an_empty_item():
    m = read_manuscript("\\begin{equation}\\end{equation}\n\\begin{equation} a = 1 \\end{equation}\n", format="latex")
    assert [(it.number, it.formula.strip()) for it in m.items] == [("(1)", ""), ("(2)", "a = 1")]


def test_a_missing_named_form_is_unread():
    """A form found by its locator (here the displays of D_1, D_2, D_3 after (15)) that is not there."""
    m = shipped()
    item = m.resolve("D matrices")
    cut = read_manuscript(_without(m.source, item.span[0] - 2, item.span[1] + 2))
    with pytest.raises(UnreadError, match=r"D matrices not found in the manuscript: no display states what"):
        cut.resolve("D matrices")


def test_a_locator_without_after_searches_from_the_first_item(monkeypatch):
    from derivations.paper import Locator

    monkeypatch.setitem(LOCATORS, "first display", Locator("display", None, r"a=1"))
    m = read_manuscript("$$a = 1$$\n\n$$b = 2$$\n")
    assert m._resolve_here("first display").text == "a = 1"


@pytest.mark.parametrize("fmt", ["markdown", "latex"])
def test_every_item_points_at_its_own_text(fmt):
    """What the corrected manuscript and the messages rely on: an item's span holds its text, each table cell's
    span holds that cell, and ``line`` is the source line on which the item starts."""
    m = shipped() if fmt == "markdown" else read_manuscript(to_latex(shipped()), format="latex")
    lines = m.source.split("\n")
    for it in m.items:
        a, b = it.span
        assert 0 <= a < b <= len(m.source), it
        held = m.source[a:b]
        if fmt == "markdown":  # a display without its $$, a table's lines as they stand
            assert held == it.text, (it.number, it.line)
        first = held.lstrip().split("\n")[0][:30]
        blank_lines = held[: len(held) - len(held.lstrip())].count("\n")
        assert first and first in lines[it.line - 1 + blank_lines], (it.number, it.line, first)
        for row, row_spans in zip(it.cells, it.cell_spans, strict=True):
            for cell, (ca, cb) in zip(row, row_spans, strict=True):
                assert m.source[ca:cb] == cell, (it.number, cell)


def _statuses(records) -> dict[str, str]:
    return {r.id: r.status for r in records}


@pytest.mark.slow
@needs_paper
def test_full_paper_checks_exactly_as_shipped(records):
    assert _statuses(verify_all(paper=PAPER)) == {k: r.status for k, r in records.items()}


@pytest.mark.slow
def test_latex_manuscript_checks_exactly_as_shipped(records, tmp_path):
    tex = tmp_path / "paper.tex"
    tex.write_text(to_latex(shipped()), encoding="utf-8")
    m = read_manuscript(tex)
    assert m.format == "latex"
    for key in KEYS:
        m.resolve(key)
    assert _statuses(verify_all(paper=tex)) == {k: r.status for k, r in records.items()}


def test_latex_numbering_by_tag_and_by_counter():
    src = r"""
    \begin{equation} a = 1 \end{equation}
    \begin{equation*} b = 2 \end{equation*}
    \begin{align} c = 3 \tag{7} \end{align}
    \[ e = 5 \]
    \begin{equation} f = 6 \end{equation}
    % \begin{equation} commented = 0 \end{equation}
    """
    m = read_manuscript(src, format="latex")
    assert [(it.number, it.formula.strip()) for it in m.items if it.kind == "display"] == [
        ("(1)", "a = 1"),
        (None, "b = 2"),
        ("(7)", "c = 3"),
        (None, "e = 5"),
        ("(2)", "f = 6"),
    ]


def _without(text: str, start: int, end: int) -> str:
    return text[:start] + text[end:]


def _with_display(key: str, old: str, new: str):
    """The shipped manuscript with ``old`` replaced by ``new`` in the display ``key``."""
    m = shipped()
    item = m.resolve(key)
    assert old in item.text, (key, old)
    return read_manuscript(m.source[: item.span[0]] + item.text.replace(old, new, 1) + m.source[item.span[1] :])


def _claim(cid: str):
    (c,) = [c for c in CLAIMS if c.id == cid]
    return c


def test_a_missing_display_makes_its_claims_unread():
    m = shipped()
    item = m.resolve("(38)")
    cut = read_manuscript(_without(m.source, item.span[0] - 2, item.span[1] + 2))
    (c,) = [c for c in CLAIMS if c.id == "(38)"]
    rec = run_claim(c, cut)
    assert rec.status == "unread"
    assert "(38) not found" in rec.residual
    assert summary([rec])["counts"]["unread"] == 1


def test_an_unreadable_display_is_unread_not_failed():
    rec = run_claim(_claim("(9)"), _with_display("(9)", r"-\mathbf{I}", r"-\unknown{I}"))
    assert rec.status == "unread" and "\\unknown is not a command" in rec.residual


COMPARED = [c for c in CLAIMS if c.printed_keys]


def _verdict(rec) -> tuple:
    """What a one-character change must alter: the status; for an erratum (which stays one when its display is
    changed again) the counterexample or the residual."""
    if rec.status == "erratum":
        return rec.status, str(rec.counterexample), rec.residual
    return (rec.status,)


@pytest.mark.slow
@pytest.mark.parametrize("claim", COMPARED, ids=[c.id for c in COMPARED])
def test_a_one_character_change_in_its_display_changes_the_verdict(claim, records):
    base = records[claim.id]
    m = shipped()
    key = claim.printed_keys[0]
    if key.startswith("sentence: "):  # a sentence is found, not compared: a changed word loses it
        item = m.resolve(key)
        assert SENTENCES[key] in prose_words(item.text)
        word = SENTENCES[key].split()[-1]
        spots = [item.span[0] + k.start() for k in re.finditer(re.escape(word), item.text)]
        assert spots and any(
            run_claim(claim, read_manuscript(m.source[:at] + "x" + m.source[at + 1 :])).status == "unread"
            for at in spots
        )
        return
    assert base.comparisons > 0, f"{claim.id} reads {claim.printed_keys} but compares nothing with them"
    item = m.resolve(claim.printed_keys[0])
    start, end = item.span
    tried = 0
    text = m.source[start:end]
    for pos, new in one_character_changes(text):
        tried += 1
        if tried > 60:
            break
        copy = read_manuscript(m.source[: start + pos] + new + m.source[start + pos + 1 :])
        if _verdict(run_claim(claim, copy)) != _verdict(base):
            return
    pytest.fail(f"{claim.id}: none of {tried} one-character changes of {claim.printed_keys[0]} changed its verdict")


@pytest.mark.slow
def test_a_planted_sign_error_flags_exactly_that_claim(records):
    m = shipped()
    item = m.resolve("(25)")
    planted = item.text.replace(r"0 & t & 1 & 0", r"0 & -t & 1 & 0", 1)
    assert planted != item.text
    copy = m.source[: item.span[0]] + planted + m.source[item.span[1] :]
    changed = {r.id for r in verify_all(paper=copy) if r.status != records[r.id].status}
    assert changed == {"(25)"}


def test_a_corrected_erratum_verifies():
    c = _claim("(29)")
    assert run_claim(c).status == "erratum"
    fixed = _with_display("(29)", r"1 - p_1^2 - p_2^2 & 0", r"1 - 2p_1^2 - 2p_2^2 & 0")
    assert run_claim(c, fixed).status == "verified"


def test_every_erratum_carries_an_exact_counterexample(records):
    for rec in records.values():
        if rec.status == "erratum":
            cex = rec.counterexample
            assert cex and cex["printed"] != cex["derived"], rec.id
            assert cex["decided"] == "exactly", rec.id


def test_table_i_ry_counterexample_is_checkable_by_hand(records):
    cex = records["Table I R_y transformation"].counterexample
    assert cex["point"] == {"phi": "2*atan(3/4)", "t": "3/4"}
    assert (cex["printed"], cex["derived"]) == ("-24/25", "24/25")  # -2t/(t^2+1) and 2t/(t^2+1) at t = 3/4


def test_screw_moment_counterexample_is_checkable_by_hand(records):
    """The moment printed after (59), (-(6 sqrt 3 - 1)/6, -1/6, (14 sqrt 3 - 1)/6), is wrong in every entry, so a
    second misprint keeps the status: the counterexample names the first entry, as printed and as derived.

    By hand: the screw axis of (46) passes through c = (7/3, -10/3, 1) with direction n = (1, 1, 1)/sqrt 3
    (M c = c + d n), so its moment is c x n = (-10/3 - 1, 1 - 7/3, 7/3 + 10/3)/sqrt 3, first entry
    -13/(3 sqrt 3) = -13 sqrt(3)/9.
    """
    cex = records["screw moment"].counterexample
    assert cex["where"] == [0]
    assert (cex["printed"], cex["derived"]) == ("1/6 - sqrt(3)", "-13*sqrt(3)/9")


@pytest.mark.parametrize(
    "key, where, printed, derived",
    [("(19)", [0, 0], "1", "0"), ("(20)", [1, 1], "1", "0"), ("(21)", [1, 1], "0", "1"), ("(22)", [0, 0], "0", "1")],
)
def test_e_basis_counterexamples_are_checkable_by_hand(records, key, where, printed, derived):
    """(19)-(22) print the right combination of I, D_1, D_2, D_3 but the matrix of E_{5-k} for E_k: derived,
    E_1..E_4 project onto coordinates 4, 3, 2, 1, printed onto 1, 2, 3, 4.  The combination agrees, so the
    counterexample is the matrix's first differing entry (a misprint in the combination would come first)."""
    cex = records[key].counterexample
    assert (cex["where"], cex["printed"], cex["derived"]) == (where, printed, derived)


@pytest.mark.parametrize(
    "key, point",
    [
        (
            "(64)",
            {"r_0": "3/4"},
        ),
        ("(65)", {"l_0": "3/4"}),
    ],
)
def test_ratio_counterexamples_are_checkable_by_hand(records, key, point):
    """(64) and (65) print r_{j-1} = w_{i,j} / l_{i-1} and l_{k-1} = w_{k,j} / r_{j-1}; with w = 4 l r (the
    normalization of (62)) each ratio is 4 times the coefficient, so at the value 3/4 the print gives 3."""
    cex = records[key].counterexample
    assert (cex["point"], cex["printed"], cex["derived"]) == (point, "3", "3/4")


def test_the_product_written_in_46_is_read():
    """(46) prints M both as a product of the motions of Table I and as a matrix; each is compared with M."""
    rec = run_claim(_claim("(46)"), _with_display("(46)", r"\mathbf{T}_{\mathbf{x}}(4)", r"\mathbf{T}_{\mathbf{x}}(5)"))
    assert rec.status == "erratum"
    assert (rec.counterexample["where"], rec.counterexample["printed"], rec.counterexample["derived"]) == (
        [1, 0, 3],  # the first comparison, its second member (the product), entry (1, 4): the x of the translation
        "5",
        "4",
    )
    assert rec.fixes == []  # a wrong factor is not corrected cell by cell
    rec = run_claim(_claim("(46)"), _with_display("(46)", r"\mathbf{R}_{\mathbf{y}}", r"\mathbf{R}_{\mathbf{w}}"))
    assert rec.status == "unread" and "names R_w, which is not defined" in rec.residual


def test_the_arrow_labels_of_33_are_read():
    """The arrow of (33) says F maps M to F(M) and F^{-1} maps it back; another label is an erratum or unread."""
    rec = run_claim(_claim("(33)"), _with_display("(33)", r"\mathcal{F}^{-1}", r"\mathcal{F}^{1}"))
    assert rec.status == "erratum" and rec.counterexample["where"][0] == 1  # the comparison along the arrow
    rec = run_claim(_claim("(33)"), _with_display("(33)", r"\mathcal{F}^{-1}", r"\mathcal{G}"))
    assert rec.status == "unread" and "only F and F^{-1} are defined" in rec.residual
    swapped = _with_display("(33)", r"[\mathcal{F}^{-1}]{\mathcal{F}}", r"[\mathcal{F}]{\mathcal{F}^{-1}}")
    rec = run_claim(_claim("(33)"), swapped)
    assert rec.status == "unread" and "does not apply" in rec.residual


def test_shipped_file_is_the_one_read():
    assert shipped().name == str(SHIPPED)


def test_a_path_is_told_from_a_text_by_one_rule(tmp_path: Path) -> None:
    """read_manuscript and verify_all(paper=...) read a one-line str naming a file as that file, whatever its
    suffix, and any other str as the manuscript's text."""
    from derivations.claims import manuscript_of

    draft = tmp_path / "draft"  # no suffix
    draft.write_text("$$x = 1 \\quad (1)$$\n", encoding="utf-8")
    for m in (read_manuscript(str(draft)), manuscript_of(str(draft))):
        assert m.name == str(draft) and m.display("(1)") is not None
    text = manuscript_of("$$x = 1 \\quad (1)$$")
    assert text.name == "<text>" and text.display("(1)") is not None
