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
from functools import lru_cache

import sympy as sp
from sympy.polys.orderings import lex
from sympy.polys.rings import PolyElement, PolyRing

from ._inputs import refuse_strings
from .dual import eps, split_dual

__all__ = ["is_provably_zero"]


@lru_cache(maxsize=256)
def _ring(gens: tuple[sp.Symbol, ...]) -> PolyRing:
    """QQ[gens], lex order, gens in the order given: sparse polynomials, arithmetic without expression trees."""
    return PolyRing(gens or (sp.Dummy("x"),), sp.QQ, lex)


def _ring_element(e: sp.Expr, gens: Sequence[sp.Symbol]) -> PolyElement | None:
    """e as an element of QQ[gens] (sums and products multiplied out in the ring, not by ``expand``), or None
    if it is not a polynomial over QQ in them (a float would be read as a rational: refused)."""
    if not e.is_commutative or e.has(sp.Float):
        return None
    try:
        return _ring(tuple(gens)).from_expr(e)
    except (ValueError, sp.polys.polyerrors.CoercionFailed):
        return None


def _symbols(e: sp.Expr, first: Sequence[sp.Symbol] = ()) -> list[sp.Symbol]:
    return list(first) + sorted(e.free_symbols - set(first), key=str)


@lru_cache(maxsize=1024)
def _monic_square_variable(c: sp.Expr) -> sp.Symbol | None:
    """A variable v with c = v**2 + (terms free of v), if there is one."""
    for v in sorted(c.free_symbols, key=str):
        p = sp.Poly(c, v)
        if p.degree() == 2 and p.coeff_monomial(v**2) == 1 and p.coeff_monomial(v) == 0:
            return v
    return None


@lru_cache(maxsize=256)
def _disjoint_leads(cons: tuple[sp.Expr, ...]) -> tuple[sp.Symbol, ...] | None:
    """The variables v_i with cons[i] = v_i**2 + (terms free of every v_j), or None if the constraints are not
    monic squares in disjoint variables.  Then, in the lex order with the v_i first, the leading monomials
    v_i**2 are coprime, so the constraints are a Groebner basis and division by them decides membership."""
    leads = [_monic_square_variable(c) for c in cons]
    if not all(v is not None for v in leads) or any(
        leads[i] in cons[j].free_symbols for i in range(len(cons)) for j in range(len(cons)) if i != j
    ):
        return None
    return tuple(v for v in leads if v is not None)


def _reduction_ring(
    e: sp.Expr, constraints: Sequence[sp.Expr], first: Sequence[sp.Symbol] = ()
) -> tuple[PolyElement, list[PolyElement] | None] | None:
    """(e, the constraints) in one ring QQ[first, leads, rest] (lex), the constraints None unless they are monic
    squares in disjoint variables (or not polynomials over QQ); None if e is not a polynomial over QQ."""
    cons = tuple(sp.expand(c) for c in constraints)
    leads = _disjoint_leads(cons) if cons else ()
    head = list(first) + [v for v in (leads or ()) if v not in first]
    rest = (e.free_symbols | set().union(*(c.free_symbols for c in cons))) - set(head)
    gens = head + sorted(rest, key=str)
    p = _ring_element(e, gens)
    if p is None:
        return None
    if leads is None:
        return p, None
    divisors = [_ring_element(c, gens) for c in cons]
    if any(d is None for d in divisors):
        return p, None
    return p, [d for d in divisors if d is not None]


def _zero_poly_or_none(e: sp.Expr, constraints: Sequence[sp.Expr] = ()) -> bool | None:
    """Fast exact zero test for polynomial residuals (modulo constraints that are monic squares in disjoint
    variables); None when e is not a polynomial over QQ, or the constraints are not of that kind."""
    if not constraints:
        p = _ring_element(e, _symbols(e))
        return None if p is None else not p
    both = _reduction_ring(e, constraints)
    if both is None:
        return None
    p, divisors = both
    if not p:
        return True
    if divisors is None:
        return None
    return not p.rem(divisors)


def _zero_rational(e: sp.Expr) -> bool:
    """True if e, a rational function over QQ in its symbols, is 0 (sparse fraction-field arithmetic);
    False when it is not 0 or not such a rational function."""
    if not e.is_commutative or e.has(sp.Float):
        return False
    gens = tuple(_symbols(e))
    if not gens:
        return False
    try:
        return not sp.polys.fields.field(gens, sp.QQ, lex)[0].from_expr(e)
    except (ValueError, sp.polys.polyerrors.PolynomialError, sp.polys.polyerrors.CoercionFailed, ZeroDivisionError):
        return False


def _zero_cancel(e: sp.Expr) -> bool:
    fast = _zero_poly_or_none(e)
    if fast is not None:
        return fast
    if _zero_rational(e):
        return True
    return sp.cancel(sp.expand(e)) == 0


def _dual_parts(e: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """(a, b) with e = a + eps b; ValueError on eps**2 terms (via the polynomial form when possible)."""
    p = _ring_element(e, _symbols(e, (eps,)))
    if p is None:
        return split_dual(sp.expand(e))
    a, b = _split_eps(p)
    return a.as_expr(), b.as_expr()


def _split_eps(p: PolyElement) -> tuple[PolyElement, PolyElement]:
    """(a, b) with p = a + eps b, eps the first generator of p's ring; ValueError on an eps**2 term."""
    if p.degree(0) > 1:
        split_dual(p.as_expr())  # raises, naming the eps**2 term
    ring = p.ring
    a = ring({m: c for m, c in p.items() if m[0] == 0})
    b = ring({(0, *m[1:]): c for m, c in p.items() if m[0] == 1})
    return a, b


def _zero_dual(e: sp.Expr, constraints: Sequence[sp.Expr]) -> bool | None:
    """Both parts of e = a + eps b are 0 (modulo constraints that are monic squares in disjoint variables), by
    sparse polynomials; None when e is not a polynomial over QQ or the constraints are not of that kind."""
    both = _reduction_ring(e, constraints, first=(eps,))
    if both is None:
        return None
    p, divisors = both
    a, b = _split_eps(p)
    if not a and not b:
        return True
    if not constraints:
        return False
    if divisors is None:
        return None
    return not a.rem(divisors) and not b.rem(divisors)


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
    leads = _disjoint_leads(tuple(cons))
    if leads is not None:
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
