"""derivations.core.decide: the exact zero tests (the fast ones in sparse rings, cancel, the reductions)."""

from __future__ import annotations

import pytest
import sympy as sp

from derivations.core.decide import is_provably_zero
from derivations.core.dual import eps
from derivations.proof import prove_equal


def test_zero_test_modulo_constraints_that_share_a_variable():
    """Kills decide/zero_reduce/cond#4 (the Groebner route and the successive division exchanged).

    x^2 + y^2 = 1 and x^2 = y^2 both lead with x^2, so dividing by one after the other cannot see that
    2y^2 - 1 = (x^2 + y^2 - 1) - (x^2 - y^2) lies in their ideal; the Groebner basis does.  A rational
    residual (not a polynomial) takes this route rather than the polynomial fast path.
    """
    x, y = sp.symbols("x y")
    cons = [x**2 + y**2 - 1, x**2 - y**2]
    assert is_provably_zero((2 * y**2 - 1) / (1 + x**2), cons) is True
    assert is_provably_zero((2 * y**2 - 3) / (1 + x**2), cons) is not True


def test_dual_proof_of_parts_that_are_not_polynomials():
    """Kills decide/dual_parts/cmp#1: eps parts with sin(a) are split without the polynomial form."""
    a, b = sp.symbols("a b", real=True)
    assert prove_equal(sp.sin(a) * (1 + eps * b), sp.sin(a) + eps * b * sp.sin(a), "dual").holds
    wrong = prove_equal(sp.sin(a) + eps * b * sp.cos(a), sp.sin(a) - eps * b * sp.cos(a), "dual")
    assert not wrong.holds
    assert sp.expand(wrong.residual - 2 * eps * b * sp.cos(a)) == 0


# They decide polynomial and rational residuals (and square roots of polynomials) in sparse rings and hand
# anything else to cancel / Groebner.  A wrong fast answer is unsound; a fast test that gives up where it
# should decide is only slower, so those are pinned on the helpers themselves.
def test_fast_zero_tests_never_call_a_nonzero_sum_of_fractions_zero():
    """Kills decide/_fraction.go/binop#1: two fractions over the same denominator are added, not subtracted
    (the numerators are equal polynomials in other forms, so a difference would vanish)."""
    x, y, z = sp.symbols("x y z")
    assert not prove_equal(x * (z + 1) / (y + 1) + (x * z + x) / (y + 1), 0, "cancel").holds
    assert prove_equal(x * (z + 1) / (y + 1) + (x * z + x) / (y + 1), 2 * x * (z + 1) / (y + 1), "cancel").holds


def test_fast_zero_tests_read_only_square_roots_as_roots():
    """Kills decide/_square_roots_abstracted/bool#1 and binop#1: a cube root is no square root, and
    x**(3/2) is sqrt(x)**3, not 3 sqrt(x)."""
    x = sp.Symbol("x", positive=True)
    assert not prove_equal(sp.cbrt(x), 1, "cancel").holds
    assert not prove_equal(x ** sp.Rational(3, 2), 3 * sp.sqrt(x), "cancel").holds
    assert prove_equal((sp.sqrt(x) + 1) * (sp.sqrt(x) - 1), x - 1, "cancel").holds


def test_a_residual_that_needs_cancel_is_decided_by_cancel():
    """Kills decide/zero_cancel/return#3: what no fast test reads (a sine) is decided by cancel."""
    x = sp.Symbol("x")
    assert prove_equal(sp.sin(x) * (1 + x), sp.sin(x) + x * sp.sin(x), "cancel").holds


def test_reduce_modulo_a_constraint_that_is_no_monic_square():
    """Kills decide/_disjoint_leads/not#1: 2 x**2 - 1 is not monic, so it is no 'monic square in its own
    variable' and the division shortcut must not be taken with an empty divisor list."""
    x = sp.Symbol("x")
    assert prove_equal(4 * x**2, 2, "reduce", constraints=[2 * x**2 - 1]).holds


def test_reduce_modulo_monic_squares_whose_variables_sort_late():
    """Kills decide/_reduction_ring/cmp#1: the lead variables z, w of z**2 + a b - 1 and w**2 + a - 1 must come
    first in the lex order; with a, b first the leading monomials a b and a share a, the constraints are no
    Groebner basis, and b c_1 - c_0 = b w**2 - b - z**2 + 1 would not reduce to 0."""
    a, b, w, z = sp.symbols("a b w z")
    cons = [z**2 + a * b - 1, w**2 + a - 1]
    assert prove_equal(b * w**2 - b - z**2 + 1, 0, "reduce", constraints=cons).holds


def test_the_polynomial_fast_test_decides_a_zero_polynomial_whatever_the_constraints():
    """Kills decide/_reduction_ring/return#1 (a zero polynomial with non-monic constraints handed over)."""
    from derivations.core.decide import zero_poly_or_none

    x, y = sp.symbols("x y")
    assert zero_poly_or_none(x * (y + 1) - x * y - x, [2 * x**2 - 1]) is True
    assert zero_poly_or_none(x * (y + 1) - x * y, [2 * x**2 - 1]) is None  # nonzero: for the Groebner route


def test_the_rational_fast_test_decides_what_it_reads():
    """Kills decide/expression_kind/cond#3, decide/_fraction.go/cond#8 and decide/zero_rational/return#6: rational
    functions and square roots of polynomials are decided in the ring, without handing over to cancel."""
    from derivations.core.decide import expression_kind, zero_rational

    x, y = sp.symbols("x y")
    assert (expression_kind(x + y), expression_kind(1 / x + y), expression_kind(sp.sqrt(x))) == (
        "polynomial",
        "rational",
        None,
    )
    assert zero_rational(x / (x * y + x) - 1 / (y + 1)) is True
    assert zero_rational((sp.sqrt(2) + 1) * (sp.sqrt(2) - 1) - 1) is True
    assert zero_rational(1 / (x + 1)) is False


def test_an_eps_squared_term_is_refused_by_the_polynomial_dual_test():
    """Kills decide/_split_eps/cond#1: an eps**2 term in a polynomial residual is refused, never dropped."""
    x, y = sp.symbols("x y")
    with pytest.raises(ValueError, match=r"eps\*\*2 term in varepsilon\*\*2\*y"):
        prove_equal(x + eps**2 * y, x, "dual")
    assert prove_equal(x + eps * y, x + y * eps, "dual").holds
