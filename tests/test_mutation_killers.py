"""Tests written to kill the mutants of tools/mutate.py that the rest of the suite let survive.

Each test names the mutant(s) it kills (``tools/mutate.py --only <id>`` re-runs them).  See docs/mutation.md.
"""

from __future__ import annotations

import pytest
import sympy as sp

from derivations import cayley_factor, left_isoclinic
from derivations.dual import Dual


def test_reflected_dual_operators():
    """Kills dual/rsub (y - x computed as x - y): the reflected operators with a plain number on the left."""
    a, b = sp.symbols("a b", nonzero=True)
    assert 1 - Dual(a, b) == Dual(1 - a, -b)
    assert 2 + Dual(a, b) == Dual(2 + a, b)
    assert 3 * Dual(a, b) == Dual(3 * a, 3 * b)
    assert 3 / Dual(2, 1) == Dual(sp.Rational(3, 2), sp.Rational(-3, 4))


def test_dual_equality_looks_at_both_parts():
    """Kills dual/eq/ignores-dual: two duals with the same real part and different dual parts differ."""
    assert Dual(1, 2) != Dual(1, 3)
    assert Dual(1, 2) != 1
    assert Dual(1, 0) == 1 and Dual(sp.Rational(1, 2), 0) == sp.Rational(1, 2)


def test_exact_pivot_row_must_be_provably_nonzero():
    """Kills cayley/exact/pivot-first-row: a row whose l_{i-1} is not provably nonzero is never the pivot.

    For R^L(q) with q = ((1 - t^2), 2t, 0, 0) / (1 + t^2), l_0 vanishes at t = 1 and l_1 at t = 0, so no
    row can be chosen without a case split; the factorization refuses rather than divide by a possible zero.
    """
    t = sp.Symbol("t", real=True)
    q = [(1 - t**2) / (1 + t**2), 2 * t / (1 + t**2), 0, 0]
    with pytest.raises(ValueError, match=r"no row with l_\{i-1\} provably nonzero"):
        cayley_factor(left_isoclinic(q))
    l, r = cayley_factor(left_isoclinic(q).subs(t, sp.Rational(1, 3)))  # any value decides it
    assert l == (sp.Rational(4, 5), sp.Rational(3, 5), 0, 0) and r == (1, 0, 0, 0)


def test_dual_atan2_is_the_first_order_taylor_expansion():
    """Kills dual/datan2/sign: the eps part of atan2(y0 + eps y1, x0 + eps x1) is its derivative at eps = 0."""
    from derivations.dual import datan2

    e = sp.Symbol("e")
    for (y0, y1), (x0, x1) in (((1, 2), (1, 3)), ((3, -1), (-2, 5)), ((-1, 4), (0, 1))):
        want = sp.diff(sp.atan2(y0 + e * y1, x0 + e * x1), e).subs(e, 0)
        got = datan2(Dual(y0, y1), Dual(x0, x1))
        assert got.real == sp.atan2(y0, x0)
        assert sp.cancel(got.dual - want) == 0, (got, want)
