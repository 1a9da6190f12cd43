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
from sympy.polys.rings import PolyElement, PolyRing

from .dual import eps, split_dual
from .inputs import refuse_strings
from .polys import expression_kind, poly_ring

__all__ = ["is_provably_zero"]


def ring_element(e: sp.Expr, gens: Sequence[sp.Symbol]) -> PolyElement | None:
    """e as an element of QQ[gens] (gens including e's symbols; sums and products multiplied out in the ring,
    not by ``expand``), or None if it is not a polynomial over QQ (a float is not read as a rational)."""
    p = _parsed(e)
    return None if p is None else p.set_ring(poly_ring(tuple(gens)))


@lru_cache(maxsize=4096)
def _parsed(e: sp.Expr) -> PolyElement | None:
    # cached: a proof's decision and its certificate's check read the same entries
    if not e.is_commutative or expression_kind(e) != "polynomial":
        return None
    return poly_ring(tuple(symbols_in_order(e))).from_expr(e)


def symbols_in_order(e: sp.Expr, first: Sequence[sp.Symbol] = ()) -> list[sp.Symbol]:
    return list(first) + sorted(e.free_symbols - set(first), key=str)


@lru_cache(maxsize=1024)
def _monic_square_variable(c: sp.Expr) -> sp.Symbol | None:
    """A variable v with c = v**2 + (terms free of v), if there is one.

    >>> x, y = sp.symbols("x y")
    >>> _monic_square_variable(x**2 + y - 1), _monic_square_variable(x**2 + x), _monic_square_variable(x**3 - 1)
    (x, None, None)
    >>> _monic_square_variable(2 * x**2 + y**2 - 1)
    y
    """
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
    p = ring_element(e, gens)
    if p is None:
        return None
    if leads is None:
        return p, None
    divisors = [ring_element(c, gens) for c in cons]
    if any(d is None for d in divisors):
        return p, None
    return p, [d for d in divisors if d is not None]


def zero_poly_or_none(e: sp.Expr, constraints: Sequence[sp.Expr] = ()) -> bool | None:
    """Fast exact zero test for polynomial residuals (modulo constraints that are monic squares in disjoint
    variables); None when e is not a polynomial over QQ, or the constraints are not of that kind."""
    if not constraints:
        p = ring_element(e, symbols_in_order(e))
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


@lru_cache(maxsize=4096)
def _fraction(e: sp.Expr, ring: PolyRing) -> tuple[PolyElement, PolyElement]:
    """(N, D) in ``ring`` with e = N / D, D != 0, for a rational function e (:func:`expression_kind`) in the ring's
    symbols: numerators and denominators multiplied out without gcds (a zero test needs N alone).
    ZeroDivisionError when e divides by 0."""
    gen = dict(zip(ring.symbols, ring.gens))
    memo: dict[sp.Basic, tuple[PolyElement, PolyElement]] = {}

    def go(x: sp.Basic) -> tuple[PolyElement, PolyElement]:
        hit = memo.get(x)
        if hit is not None:
            return hit
        if x.is_Symbol:
            out = (gen[x], ring.one)
        elif x.is_Rational:
            out = (ring.ground_new(ring.domain.from_sympy(x)), ring.one)
        elif x.is_Add:
            n, d = go(x.args[0])
            for a in x.args[1:]:
                na, da = go(a)
                n, d = (n + na, d) if da == d else (n * da + na * d, d * da)
        elif x.is_Mul:
            n, d = ring.one, ring.one
            for a in x.args:
                na, da = go(a)
                n, d = n * na, d * da
        else:  # an integer power (checked by expression_kind)
            n, d = go(x.base)
            k = int(x.exp)
            if k < 0:
                if not n:
                    raise ZeroDivisionError(f"{x} divides by 0")
                n, d, k = d, n, -k
            out = (n**k, d**k)
            memo[x] = out
            return out
        out = (n, d) if x.is_Add or x.is_Mul else out
        memo[x] = out
        return out

    return go(e)


def _square_roots_abstracted(e: sp.Expr) -> tuple[sp.Expr, list[tuple[sp.Symbol, sp.Expr]]] | None:
    """e with each B**(k/2) written s**k, s a new symbol standing for sqrt(B), and the pairs (s, B); None
    unless each B is a polynomial over QQ and the rest of e a rational function."""
    roots = [x for x in e.atoms(sp.Pow) if x.exp.is_Rational and x.exp.q == 2]
    bases = sorted({x.base for x in roots}, key=sp.default_sort_key)
    if any(expression_kind(b) != "polynomial" for b in bases):
        return None
    pairs = [(sp.Dummy(f"s{k}"), b) for k, b in enumerate(bases)]
    sym = {b: s_ for s_, b in pairs}
    out = e.xreplace({x: sym[x.base] ** int(2 * x.exp) for x in roots})
    return (out, pairs) if expression_kind(out) is not None else None


@lru_cache(maxsize=4096)
def zero_rational(e: sp.Expr) -> bool:
    """True if e is 0 as a rational function over QQ in its symbols and square roots of polynomials (each
    sqrt(B) a symbol s, the numerator reduced by s**2 = B: sound, s**2 - B vanishes at s = sqrt(B)); False
    when it is not 0, or not such a function (the caller then decides by ``cancel``)."""
    if not e.is_commutative:
        return False
    pairs: list[tuple[sp.Symbol, sp.Expr]] = []
    if expression_kind(e) is None:
        abstracted = _square_roots_abstracted(e)
        if abstracted is None:
            return False
        e, pairs = abstracted
    roots = [s_ for s_, _ in pairs]
    others = e.free_symbols.union(*(b.free_symbols for _, b in pairs)) - set(roots)
    ring = poly_ring((*roots, *sorted(others, key=str)))
    try:
        num, _den = _fraction(e, ring)
    except ZeroDivisionError:
        return False
    if not num:
        return True
    if not pairs:
        return False
    # the roots first in the lex order: the leading monomials s_k**2 are coprime, so a Groebner basis
    facts = [ring.from_expr(s_**2 - b) for s_, b in pairs]
    return not num.rem(facts)


def zero_cancel(e: sp.Expr) -> bool:
    fast = zero_poly_or_none(e)
    if fast is not None:
        return fast
    if zero_rational(e):
        return True
    return sp.cancel(sp.expand(e)) == 0


def dual_parts(e: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """(a, b) with e = a + eps b; ValueError on eps**2 terms (via the polynomial form when possible)."""
    p = ring_element(e, symbols_in_order(e, (eps,)))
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


def zero_dual(e: sp.Expr, constraints: Sequence[sp.Expr]) -> bool | None:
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


def zero_reduce(e: sp.Expr, constraints: Sequence[sp.Expr]) -> bool:
    """e = 0 modulo the ideal of ``constraints`` (each = 0): the fast ring test, else successive division or a
    Groebner basis over the symbols of e's numerator and of the constraints."""
    fast = zero_poly_or_none(e, constraints)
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
    all_gens = sorted(set().union(*(c.free_symbols for c in cons)) | num.free_symbols, key=str)
    g = sp.groebner(cons, *all_gens, order="grevlex")
    _, rem = g.reduce(num)
    return sp.expand(rem) == 0


def sin_cos_reduce(e: sp.Expr) -> sp.Expr:
    e = sp.expand(sp.expand_trig(e))
    args = {a.args[0] for a in e.atoms(sp.sin)} | {a.args[0] for a in e.atoms(sp.cos)}
    for a in sorted(args, key=str):
        e = sp.expand(e.subs(sp.sin(a) ** 2, 1 - sp.cos(a) ** 2))
    return e


def half_angle_substitute(e: sp.Expr, angles: dict[sp.Symbol, sp.Symbol]) -> sp.Expr:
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
    e = sp.sympify(e, strict=True)
    if e.has(sp.sin, sp.cos):
        e = sin_cos_reduce(e)
    c = sp.cancel(sp.expand(e))
    if c == 0:
        return True
    if constraints and zero_reduce(c, constraints):
        return True
    if c.is_number:
        if c.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            return False  # not a number, or infinite: certainly not 0
        return c.is_zero  # True, False, or None when even evaluation cannot tell (never read as "nonzero")
    nz = c.is_zero
    if nz is False:
        return False
    return None
