"""The printed forms are the paper's own text, and a wrong transcription is caught.

The paper text is not part of the project: these tests read it from
``$DERIVATIONS_PAPER`` or ``../shared/paper/`` and skip, saying why, without it.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from derivations import printed
from derivations.claims import registry, run_claim

ROOT = Path(__file__).resolve().parents[1]


def _paper_text() -> str | None:
    candidates = []
    if os.environ.get("DERIVATIONS_PAPER"):
        candidates.append(Path(os.environ["DERIVATIONS_PAPER"]))
    candidates.append(ROOT.parent / "shared" / "paper" / "000_a42d5af4fc59ebc4.txt")
    for c in candidates:
        if c.is_file():
            return c.read_text(encoding="utf-8")
    return None


PAPER = _paper_text()
needs_paper = pytest.mark.skipif(
    PAPER is None, reason="paper text not found (set DERIVATIONS_PAPER or provide ../shared/paper/)"
)


def _all_strings():
    for key, s in printed.DISPLAYS.items():
        yield f"DISPLAYS:{key}", s
    for key, rows in printed.TABLES.items():
        for k, row in enumerate(rows):
            yield f"TABLES:{key}:row{k}", "\t".join(row)
    for key, s in printed.TABLE_ROWS.items():
        yield f"TABLE_ROWS:{key}", s
    for key, s in printed.INLINE.items():
        yield f"INLINE:{key}", s


STRINGS = list(_all_strings())


@needs_paper
@pytest.mark.parametrize("key,text", STRINGS, ids=[k for k, _ in STRINGS])
def test_transcription_is_verbatim(key, text):
    assert text in PAPER, f"{key} does not occur verbatim in the paper text"


def test_every_printed_key_of_a_claim_exists():
    for c in registry():
        if c.printed_key:
            where, _, name = c.printed_key.partition(":")
            assert name in getattr(printed, where), c.printed_key


def _rerun(claim_id: str):
    (c,) = [c for c in registry() if c.id == claim_id]
    return run_claim(c)


def test_a_flipped_sign_in_a_printed_display_is_caught(monkeypatch):
    assert _rerun("(9)").status == "verified"
    monkeypatch.setitem(printed.DISPLAYS, "(9)", printed.DISPLAYS["(9)"].replace(r"= -\mathbf{I}", r"= \mathbf{I}"))
    assert _rerun("(9)").status == "erratum"


def test_a_flipped_table_entry_is_caught(monkeypatch):
    rows = [list(r) for r in printed.TABLES["(12)"]]
    rows[2][3] = r"$-\mathbf{A}_3$"  # A1 A2 = A3 printed as -A3
    monkeypatch.setitem(printed.TABLES, "(12)", tuple(tuple(r) for r in rows))
    rec = _rerun("(12)")
    assert rec.status == "erratum" and "differs" in rec.note


def test_a_corrected_erratum_would_verify(monkeypatch):
    fixed = printed.DISPLAYS["(29)"].replace(r"1 - p_1^2 - p_2^2 & 0", r"1 - 2p_1^2 - 2p_2^2 & 0")
    assert fixed != printed.DISPLAYS["(29)"]
    monkeypatch.setitem(printed.DISPLAYS, "(29)", fixed)
    assert _rerun("(29)").status == "verified"
