"""derivations.core.dual: the dual numbers' operators, equality and functions."""

from __future__ import annotations

import sympy as sp

from derivations.core.dual import Dual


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


def test_dual_atan2_is_the_first_order_taylor_expansion():
    """Kills dual/datan2/sign: the eps part of atan2(y0 + eps y1, x0 + eps x1) is its derivative at eps = 0."""
    from derivations.core.dual import datan2

    e = sp.Symbol("e")
    for (y0, y1), (x0, x1) in (((1, 2), (1, 3)), ((3, -1), (-2, 5)), ((-1, 4), (0, 1))):
        want = sp.diff(sp.atan2(y0 + e * y1, x0 + e * x1), e).subs(e, 0)
        got = datan2(Dual(y0, y1), Dual(x0, x1))
        assert got.real == sp.atan2(y0, x0)
        assert sp.cancel(got.dual - want) == 0, (got, want)
