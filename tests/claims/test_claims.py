"""One test per claim of the paper, named by its label; plus coverage of every numbered equation.

Each claim declares the status it must reach (verified, erratum or definition);
the status is decided by the proof.  A sign flipped in the core, the printed
data or a table changes a status, and the test named after that equation fails.
"""

from __future__ import annotations

import re

import pytest

from derivations.claims import STATUSES, labels, registry, select, summary, verify
from derivations.render.latex import record_latex
from derivations.render.report import REPORT_FIELDS, record_json

CLAIMS = registry()


@pytest.mark.parametrize("claim", CLAIMS, ids=[f"{c.label} | {c.id}" for c in CLAIMS])
def test_claim(claim, records):
    rec = records[claim.id]
    assert rec.status != "failed", f"{claim.label} ({claim.id}) failed: {rec.residual or rec.note}"
    assert rec.status == claim.expect, (
        f"{claim.label} ({claim.id}): expected {claim.expect}, got {rec.status}; {rec.residual or rec.note}"
    )
    if rec.status == "erratum":
        assert rec.correction, "an erratum states its correction"
        assert rec.printed_latex, "an erratum keeps the printed form beside the derived one"
        assert record_latex(rec)


def test_every_numbered_equation_and_table_is_claimed():
    have = set(labels())
    numbered = {f"({k})" for k in range(1, 66)}
    missing = sorted(numbered - have, key=lambda s: int(s.strip("()")))
    assert not missing, f"equations without a claim: {missing}"
    for required in ("Table I", "Table II", "(12)", "(13)", "(17)", "E-basis table"):
        assert required in have


def test_table_rows_and_columns_are_each_a_claim():
    ids = {c.id for c in CLAIMS}
    for axis in "xyz":
        for col in ("transformation", "left", "right", "double quaternion"):
            assert f"Table I R_{axis} {col}" in ids
            assert f"Table II T_{axis} {col}" in ids


def test_no_claim_failed(records):
    counts = summary(records.values())["counts"]
    assert counts["failed"] == 0
    assert set(counts) == set(STATUSES)


def test_expected_errata_are_the_known_findings():
    errata = {c.id for c in CLAIMS if c.expect == "erratum"}
    assert errata == {
        "D_i",
        "(19)",
        "(20)",
        "(21)",
        "(22)",
        "Table I R_y transformation",
        "(29)",
        "SVD of T_x",
        "det (50)",
        "screw moment",
        "(61)",
        "(64)",
        "(65)",
    }


def test_records_carry_what_the_report_needs(records):
    for rec in records.values():
        assert re.fullmatch(r"\(\d+\)|Table I|Table II|.+", rec.label)
        assert rec.section in ("II", "III", "IV", "V", "VI", "VII", "Appendix", "Beyond")
        assert rec.method and rec.method != "error"
        assert rec.seconds >= 0
        assert set(record_json(rec)) >= set(REPORT_FIELDS)


def test_unknown_label_is_refused_with_the_label_named():
    with pytest.raises(ValueError, match=r"unknown label\(s\): \(99\)"):
        select(["(99)"])


def test_verify_by_label_returns_every_claim_of_that_label():
    recs = verify("Table I")
    assert len(recs) == 12 and {r.label for r in recs} == {"Table I"}


def test_erratum_details_are_what_the_derivation_found(records):
    """The errata are pinned in their detail, not only in their status."""
    assert "11 of 16 printed entries match" in records["(61)"].note
    assert records["(61)"].correction.count("= -w(") == 4
    assert "(2, 2, 2)" in records["(29)"].residual  # the (3,3) entry of the last member
    assert "(1, 0, 2)" in records["Table I R_y transformation"].residual  # member 2, the (1,3) entry
    assert "(0, 3)" in records["SVD of T_x"].residual  # U Sigma V^T misses d/delta at (1,4)
    assert "79/delta**2" in records["det (50)"].residual  # 1 + 74/delta^2 versus 1 - 5/delta^2
    assert "(1, 0, 0)" in records["D_i"].residual  # D1 agrees; D2 differs from its first entry on
