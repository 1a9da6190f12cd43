"""The claim contract cannot hide a failure: checks versus comparisons, refused comparisons, three-valued
decisions, counterexamples."""

from __future__ import annotations

import pytest
import sympy as sp
from pytest import raises

from derivations import cayley_factor, left_isoclinic, right_isoclinic
from derivations.claims import Claim, Comparison, Outcome, all_of, compare, run_claim, up_to_sign
from derivations.proof import Proof, is_provably_zero, prove_equal

x = sp.Symbol("x", real=True)
GOOD = prove_equal(x + x, 2 * x, "expand")
BAD = prove_equal(x, x + 1, "expand")


def _claim(check, *, printed=("(9)",), kind="identity") -> Claim:
    # the display is auxiliary: these claims test the contract's other rules, not that a claim reads all of
    # its display (tests/claims/test_no_false_verdict.py)
    return Claim(
        "test",
        "(9)",
        "II",
        "a test claim",
        tuple(printed),
        check,
        kind,
        "verified",
        "" if printed else "x",
        auxiliary=tuple(printed),
    )


def test_a_failing_check_among_several_fails_the_claim():
    # the old (39) exchange reported verified when its second of three sub-proofs failed
    rec = run_claim(_claim(lambda p: Outcome(0, checks=[all_of(GOOD, BAD, GOOD)]), printed=()))
    assert rec.status == "failed"
    assert all_of(GOOD, BAD, GOOD).detail == "part 2 of 3 does not hold"


def test_a_failing_derived_versus_derived_check_is_failed_not_an_erratum():
    rec = run_claim(_claim(lambda p: Outcome(0, checks=[BAD], against_print=[compare(x, x, "expand")])))
    assert rec.status == "failed"


def test_a_comparison_is_refused_without_a_printed_form():
    rec = run_claim(_claim(lambda p: Outcome(0, against_print=[compare(x, x, "expand")]), printed=()))
    assert rec.status == "failed" and "comparison refused" in rec.residual


def test_reading_a_printed_form_without_comparing_it_is_failed():
    rec = run_claim(_claim(lambda p: Outcome(p.read(0))))
    assert rec.status == "failed" and "compares nothing" in rec.residual


def test_a_definition_may_read_without_comparing():
    assert run_claim(_claim(lambda p: Outcome(p.read(0)), kind="definition")).status == "definition"


def test_an_erratum_needs_a_counterexample():
    rec = run_claim(_claim(lambda p: Outcome(0, against_print=[compare(x, x + 1, "expand")])))
    assert rec.status == "erratum"
    assert rec.counterexample["printed"] != rec.counterexample["derived"]


def test_an_undecided_comparison_is_neither_verified_nor_erratum():
    z = sp.sin(x) ** 2 + sp.cos(x) ** 2  # one, but "cancel" does not prove it, and no point refutes it
    rec = run_claim(_claim(lambda p: Outcome(0, against_print=[compare(z, 1, "cancel")])))
    assert rec.status == "failed" and "undecided" in rec.residual


def test_outcome_refuses_what_is_not_a_comparison():
    with raises(TypeError, match="against_print takes comparisons"):
        Outcome(0, against_print=[GOOD])


def test_up_to_sign_reports_the_sign():
    assert up_to_sign([x, 1], [x, 1], "expand")[1] == 1
    proof, sign = up_to_sign([x, 1], [-x, -1], "expand")
    assert proof.holds and sign == -1
    assert not up_to_sign([x, 1], [x, 2], "expand")[0].holds


def test_is_provably_zero_is_three_valued():
    z = sp.log(6) - sp.log(2) - sp.log(3)
    assert is_provably_zero(z) is None
    assert is_provably_zero(z**2 / (z**2 + 1)) is None
    assert is_provably_zero(sp.Integer(2)) is False


def test_cayley_factor_never_divides_by_an_undecidable_zero():
    # l_0 = z / |.| is zero but undecidable: the pivot row must not be row 1 (0/0 garbage before)
    z = sp.log(6) - sp.log(2) - sp.log(3)
    n = sp.sqrt(z**2 + 1)
    s = left_isoclinic((z / n, 1 / n, 0, 0)) * right_isoclinic((1, 0, 0, 0))
    lq, rq = cayley_factor(s)
    assert not any(e.has(sp.zoo, sp.nan, sp.oo) for e in (*lq, *rq))
    assert sp.expand(lq[1] ** 2 * (z**2 + 1)) == 1 and rq == (1, 0, 0, 0)  # l_1 = 1/|.|, the positive root
    assert sp.expand(lq[0] - z * lq[1]) == 0


def test_comparison_keeps_both_sides():
    c = compare(x, x + 1, "expand")
    assert isinstance(c, Comparison) and isinstance(c.proof, Proof)
    assert (c.printed, c.derived) == (x, x + 1)


def test_a_claim_is_labelled_by_its_id_and_reads_the_form_of_its_label_unless_told():
    from derivations.claims import claim
    from derivations.claims.registry import _REGISTRY

    def check(p):  # never run
        raise AssertionError

    try:
        claim("(99) test", section="II", title="t")(check)
        claim("(98) test", label="(98)", section="II", title="t")(check)
        claim("(97) test", section="II", title="t", printed=None, no_print="a test")(check)
        plain, labelled, none = (_REGISTRY[k] for k in ("(99) test", "(98) test", "(97) test"))
        assert (plain.label, plain.printed_keys) == ("(99) test", ("(99) test",))
        assert (labelled.label, labelled.printed_keys) == ("(98)", ("(98)",))
        assert none.printed_keys == () and none.printed_key is None
        with pytest.raises(ValueError, match="has no printed form"):
            claim("(96) test", section="II", title="t", printed=None)(check)
    finally:
        for k in ("(99) test", "(98) test", "(97) test", "(96) test"):
            _REGISTRY.pop(k, None)
