"""The exact zero test the core needs to decide its own input: is an expression provably 0?

The core refuses what it cannot decide (orthogonality of a symbolic matrix, a last row, the appendix's
pivot l_{i-1} != 0), so it needs a decision procedure below the proof layer: :func:`is_provably_zero`,
and the polynomial reductions that :func:`derivations.proof.prove_equal` builds its methods on
(division by monic squares in disjoint variables, a Groebner basis otherwise, the half-angle
substitution of Table I, sin**2 + cos**2 = 1).

>>> import sympy as sp
>>> a = sp.Symbol("a")
>>> is_provably_zero(sp.sin(a) ** 2 + sp.cos(a) ** 2 - 1), is_provably_zero(a)
(True, None)
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from ._inputs import refuse_strings
from .dual import eps, split_dual

__all__ = ["is_provably_zero"]


def _polynomial(e: sp.Expr, first: Sequence[sp.Symbol] = ()) -> sp.Poly | None:
    """e as a polynomial over QQ in its symbols (``first`` leading), or None if it is not one."""
    gens = list(first) + sorted(e.free_symbols - set(first), key=str)
    if not gens:
        gens = [sp.Dummy("x")]
    try:
        p = sp.Poly(e, *gens)
    except sp.PolynomialError:
        return None
    if not (p.domain.is_QQ or p.domain.is_ZZ):
        return None
    return p


def _poly_reduce(p: sp.Poly, constraints: Sequence[sp.Expr]) -> sp.Poly | None:
    """Remainder of p modulo constraints that are monic squares in disjoint variables; None if not that case."""
    cons = [sp.expand(c) for c in constraints]
    leads = [_monic_square_variable(c) for c in cons]
    if not all(v is not None for v in leads) or any(
        leads[i] in cons[j].free_symbols for i in range(len(cons)) for j in range(len(cons)) if i != j
    ):
        return None
    gens = list(dict.fromkeys(list(p.gens) + sorted(set().union(*(c.free_symbols for c in cons)), key=str)))
    for c, v in zip(cons, leads):
        order = [v] + [g for g in gens if g != v]
        # lex order with v first: the leading monomial of c is v**2, so division leaves v-degree < 2
        p = sp.Poly(p.as_expr(), *order) if set(p.gens) != set(order) else p.reorder(*order)
        p = p.rem(sp.Poly(c, *order))
        if p.is_zero:
            return p
    return p


def _zero_poly_or_none(e: sp.Expr, constraints: Sequence[sp.Expr] = ()) -> bool | None:
    """Fast exact zero test for polynomial residuals; None when e is not a polynomial over QQ."""
    p = _polynomial(e)
    if p is None:
        return None
    if p.is_zero:
        return True
    if not constraints:
        return False
    red = _poly_reduce(p, constraints)
    if red is None:
        return None
    return red.is_zero


def _zero_cancel(e: sp.Expr) -> bool:
    fast = _zero_poly_or_none(e)
    if fast is not None:
        return fast
    return sp.cancel(sp.expand(e)) == 0


def _dual_parts(e: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """(a, b) with e = a + eps b; ValueError on eps**2 terms (via the polynomial form when possible)."""
    p = _polynomial(e, first=(eps,))
    if p is None:
        return split_dual(sp.expand(e))
    if p.degree(eps) > 1:
        return split_dual(p.as_expr())  # raises, naming the eps**2 term
    d = p.as_dict()
    rest = p.gens[1:]
    if not rest:
        return (sp.sympify(d.get((0,), 0)), sp.sympify(d.get((1,), 0)))
    a = sp.Poly.from_dict({m[1:]: c for m, c in d.items() if m[0] == 0} or {(0,) * len(rest): 0}, *rest)
    b = sp.Poly.from_dict({m[1:]: c for m, c in d.items() if m[0] == 1} or {(0,) * len(rest): 0}, *rest)
    return a.as_expr(), b.as_expr()


def _monic_square_variable(c: sp.Expr) -> sp.Symbol | None:
    """A variable v with c = v**2 + (terms free of v), if there is one."""
    for v in sorted(c.free_symbols, key=str):
        p = sp.Poly(c, v)
        if p.degree() == 2 and p.coeff_monomial(v**2) == 1 and p.coeff_monomial(v) == 0:
            return v
    return None


def _zero_reduce(e: sp.Expr, constraints: Sequence[sp.Expr], gens: Sequence[sp.Symbol]) -> bool:
    fast = _zero_poly_or_none(e, constraints)
    if fast is not None:
        return fast
    num, _den = sp.fraction(sp.together(sp.expand(e)))
    num = sp.expand(num)
    if num == 0:
        return True
    if not constraints:
        return False
    cons = [sp.expand(c) for c in constraints]
    leads = [_monic_square_variable(c) for c in cons]
    disjoint = all(v is not None for v in leads) and all(
        leads[i] not in cons[j].free_symbols for i in range(len(cons)) for j in range(len(cons)) if i != j
    )
    if disjoint:
        # each constraint is monic in its own v**2 and no other constraint mentions v: the leading
        # monomials are coprime, so the constraints are a Groebner basis and successive division decides.
        for c, v in zip(cons, leads):
            num = sp.expand(sp.rem(num, c, v))
            if num == 0:
                return True
        return False
    all_gens = sorted(set(gens) | set().union(*(c.free_symbols for c in cons)) | num.free_symbols, key=str)
    g = sp.groebner(cons, *all_gens, order="grevlex")
    _, rem = g.reduce(num)
    return sp.expand(rem) == 0


def _sin_cos_reduce(e: sp.Expr) -> sp.Expr:
    e = sp.expand(sp.expand_trig(e))
    args = {a.args[0] for a in e.atoms(sp.sin)} | {a.args[0] for a in e.atoms(sp.cos)}
    for a in sorted(args, key=str):
        e = sp.expand(e.subs(sp.sin(a) ** 2, 1 - sp.cos(a) ** 2))
    return e


def _half_angle(e: sp.Expr, angles: dict[sp.Symbol, sp.Symbol]) -> sp.Expr:
    for phi, t in angles.items():
        e = e.subs({sp.cos(phi): (1 - t**2) / (1 + t**2), sp.sin(phi): 2 * t / (1 + t**2)})
    return e


def is_provably_zero(e: sp.Expr, constraints: Sequence[sp.Expr] = ()) -> bool | None:
    """True if e is provably 0, False if provably nonzero, None if undecided.

    Used by the input checks of the core (orthogonality, last rows), which must
    refuse what they cannot decide rather than guess.

    >>> is_provably_zero(sp.sin(sp.Symbol("a"))**2 + sp.cos(sp.Symbol("a"))**2 - 1)
    True
    >>> is_provably_zero(sp.Integer(2)), is_provably_zero(sp.Symbol("a"))
    (False, None)
    """
    refuse_strings("is_provably_zero", e)
    e = sp.sympify(e)
    if e.has(sp.sin, sp.cos):
        e = _sin_cos_reduce(e)
    c = sp.cancel(sp.expand(e))
    if c == 0:
        return True
    if constraints and _zero_reduce(c, constraints, sorted(c.free_symbols, key=str)):
        return True
    if c.is_number:
        if c.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            return False  # not a number, or infinite: certainly not 0
        return c.is_zero  # True, False, or None when even evaluation cannot tell (never read as "nonzero")
    nz = c.is_zero
    if nz is False:
        return False
    return None
