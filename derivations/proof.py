"""The one place that decides, exactly, whether lhs == rhs, and says how.

Every claim of the paper goes through :func:`prove_equal`.  Methods (the
``method`` string recorded with each claim):

``expand``
    polynomial identity: expand(lhs - rhs) is 0.
``cancel``
    rational functions (square roots allowed as atoms): cancel(lhs - rhs) is 0.
``reduce``
    the numerator of together(lhs - rhs) reduces to 0 modulo the Groebner basis
    of the given polynomial constraints (unit norms (4), (5), c**2 + s**2 = 1).
``half-angle``
    cos(phi), sin(phi) replaced by (1 - t**2)/(1 + t**2), 2t/(1 + t**2), t = tan(phi/2)
    (Table I), then ``cancel``.
``trig-expand``
    expand_trig of sums of angles, then reduction by sin**2 + cos**2 = 1.
``dual``
    both sides read as a + eps b (eps**2 = 0), each part by ``cancel``.
``series``
    exact first-order expansion in a small symbol h (h = d/delta of Section V):
    the residual and its h-derivative vanish at h = 0.
``decimal``
    floats only where the paper computes with floats: each derived number,
    rounded to the printed number of decimals, equals the printed decimal.

No method calls ``simplify``: its result is slow and its shape unstable.

>>> x = sp.Symbol("x")
>>> prove_equal((x + 1) ** 2, x**2 + 2 * x + 1, "expand").holds
True
>>> prove_equal(x, x + 1, "expand").holds
False
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import sympy as sp

from ._inputs import refuse_strings
from .certificate import Certificate, UncertifiableError, certify
from .dual import eps, split_dual  # noqa: F401 - eps is used by the doctests

__all__ = ["Proof", "prove_equal", "METHODS", "is_provably_zero", "residual_entries"]

METHODS = ("expand", "cancel", "reduce", "half-angle", "trig-expand", "dual", "series", "decimal")


@dataclass(frozen=True)
class Proof:
    """The outcome of one exact comparison.

    ``holds`` is the verdict, ``method`` how it was reached, ``residual`` the
    first entry of lhs - rhs that did not reduce to zero (None when it holds).
    A proof that holds carries its ``certificate`` (checked by expansion) or,
    in ``uncertified``, why it has none.
    """

    holds: bool
    method: str
    residual: sp.Expr | None = None
    where: tuple[int, ...] | None = None
    detail: str = field(default="")
    #: for a proof that holds: its certificate (:mod:`derivations.certificate`), or None and why not
    certificate: Certificate | None = field(default=None, compare=False, repr=False)
    uncertified: str = field(default="", compare=False, repr=False)
    #: a proof made of several (each with its own certificate), as claims.all_of makes
    parts: tuple[Proof, ...] = field(default=(), compare=False, repr=False)

    def __bool__(self) -> bool:
        return self.holds


def _entries(x: object) -> list[tuple[tuple[int, int] | None, sp.Expr]]:
    if isinstance(x, sp.MatrixBase):
        return [((i, j), x[i, j]) for i in range(x.shape[0]) for j in range(x.shape[1])]
    if isinstance(x, (tuple, list)):
        out: list[tuple[tuple[int, int] | None, sp.Expr]] = []
        for k, v in enumerate(x):
            if isinstance(v, (sp.MatrixBase, tuple, list)):
                out.extend(((k, *(w or ())), e) for w, e in _entries(v))  # type: ignore[misc]
            else:
                out.append(((k,), sp.sympify(v)))  # type: ignore[arg-type]
        return out
    return [(None, sp.sympify(x))]


def residual_entries(lhs: object, rhs: object) -> list[tuple[tuple[int, int] | None, sp.Expr]]:
    """Entry-wise lhs - rhs; ValueError when the shapes differ."""
    a, b = _entries(lhs), _entries(rhs)
    if len(a) != len(b) or [w for w, _ in a] != [w for w, _ in b]:
        raise ValueError(f"cannot compare objects of different shapes: {_shape(lhs)} vs {_shape(rhs)}")
    return [(pa, ea - eb) for (pa, ea), (_, eb) in zip(a, b)]


def _shape(x: object) -> object:
    if isinstance(x, sp.MatrixBase):
        return x.shape
    if isinstance(x, (tuple, list)):
        return (len(x),)
    return "scalar"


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


def prove_equal(
    lhs: object,
    rhs: object,
    method: str,
    *,
    constraints: Iterable[sp.Expr] = (),
    angles: dict[sp.Symbol, sp.Symbol] | None = None,
    small: sp.Symbol | None = None,
    decimals: int | None = None,
) -> Proof:
    """Decide lhs == rhs (scalars, tuples or matrices) exactly by ``method``.

    >>> t, phi = sp.symbols("t phi")
    >>> prove_equal(sp.cos(phi), (1 - t**2) / (1 + t**2), "half-angle", angles={phi: t}).holds
    True
    >>> l0, l1 = sp.symbols("l0 l1")
    >>> prove_equal(l0**2, 1 - l1**2, "reduce", constraints=[l0**2 + l1**2 - 1]).holds
    True
    >>> prove_equal(1 + 2 * eps, 1 + 3 * eps, "dual").residual
    -varepsilon
    """
    refuse_strings("prove_equal", lhs, rhs)
    if method not in METHODS:
        raise ValueError(f"unknown proof method {method!r}; expected one of {', '.join(METHODS)}")
    cons = tuple(sp.sympify(c) for c in constraints)
    if method == "decimal":
        if decimals is None:
            raise ValueError("method 'decimal' needs decimals=")
        return _prove_decimal(lhs, rhs, decimals)
    for where, e in residual_entries(lhs, rhs):
        if method == "expand":
            fast = _zero_poly_or_none(e)
            ok = fast if fast is not None else sp.expand(e) == 0
        elif method == "cancel":
            ok = _zero_cancel(e)
        elif method == "reduce":
            ok = _zero_reduce(e, cons, sorted(e.free_symbols, key=str))
        elif method == "half-angle":
            if not angles:
                raise ValueError("method 'half-angle' needs angles={phi: t}")
            ok = _zero_cancel(_half_angle(e, angles))
        elif method == "trig-expand":
            red = _sin_cos_reduce(e)
            ok = _zero_cancel(red) or (bool(cons) and _zero_reduce(red, cons, sorted(red.free_symbols, key=str)))
        elif method == "dual":
            a, b = _dual_parts(e)
            if cons:
                ok = _zero_reduce(a, cons, []) and _zero_reduce(b, cons, [])
            else:
                ok = _zero_cancel(a) and _zero_cancel(b)
        else:  # series
            if small is None:
                raise ValueError("method 'series' needs small=<symbol>")
            e0 = e.subs(small, 0)
            e1 = sp.diff(e, small).subs(small, 0)
            ok = _zero_cancel(e0) and _zero_cancel(e1)
        if not ok:
            shown = sp.cancel(sp.expand(e)) if method != "dual" else sp.expand(e)
            return Proof(False, method, residual=shown, where=where)
    return _certified(lhs, rhs, method, cons, angles, small)


def _certified(
    lhs: object,
    rhs: object,
    method: str,
    cons: Sequence[sp.Expr],
    angles: dict[sp.Symbol, sp.Symbol] | None,
    small: sp.Symbol | None,
) -> Proof:
    """The proof that holds, with its certificate (or the reason it has none)."""
    la, ra = _entries(lhs), _entries(rhs)
    pairs = [(a, b) for (_, a), (_, b) in zip(la, ra)]
    if method == "dual":
        small = eps
    try:
        cert = certify(method, pairs, constraints=cons, angles=angles, small=small, wheres=[w for w, _ in la])
    except UncertifiableError as exc:
        return Proof(True, method, uncertified=str(exc))
    return Proof(True, method, certificate=cert)


def _prove_decimal(lhs: object, rhs: object, decimals: int) -> Proof:
    residual_entries(lhs, rhs)  # the shape check
    la, ra = _entries(lhs), _entries(rhs)
    for (where, a), (_, b) in zip(la, ra):
        a_r = round(float(a), decimals)
        b_r = round(float(b), decimals)
        if abs(a_r - b_r) > 0.5 * 10.0 ** (-decimals):
            return Proof(
                False,
                "decimal",
                residual=sp.Float(a_r - b_r),
                where=where,
                detail=f"derived {float(a):.{decimals + 2}f} rounds to {a_r}, printed {b_r}",
            )
    return Proof(
        True,
        "decimal",
        detail=f"every entry agrees to {decimals} decimals",
        uncertified="decimal: computed with floats",
    )
