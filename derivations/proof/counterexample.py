"""Exact counterexamples: a point of the claim's hypotheses where the printed form and the derived one differ.

An erratum is a finding, so it carries evidence a reader can check by hand.  The point is a point of the
claim's *variety*, never off it:

* every unit-norm constraint (4), (5), |n| = 1, ... holds at it exactly: the coordinates are a rational point of
  the sphere (from a Pythagorean tuple such as (2, 3, 6)/7);
* every angle gets a value whose sines and cosines are rational: a = 2 m atan(u) with u rational and m the least
  multiple that makes every angle printed with it (a, a/2, 2a) an integer multiple of 2 atan(u); a half-angle
  tangent t = tan(phi/2) of Table I is such a u, and a symbol standing for cos(theta/2) gets the value of
  cos(theta/2) at the chosen theta;
* every other constraint v**2 + g = 0 is solved for v.

The point is then *checked* before it is reported: the constraints vanish there exactly, and printed and derived
values differ exactly (as rationals, or as algebraic numbers by their minimal polynomial); a first-order claim
(``small``) compares the value and the first derivative at small = 0.  "printed" is the value of the printed
side, "derived" of the derived one.

>>> t = sp.Symbol("t", real=True)
>>> cex = refute([(-2 * t / (t**2 + 1), 2 * t / (t**2 + 1))], [None], Hypotheses())
>>> cex["point"], cex["printed"], cex["derived"]
({'t': '3/4'}, '-24/25', '24/25')
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from derivations.core.dual import eps, split_dual

__all__ = ["Hypotheses", "refute", "find_counterexample", "rational_point", "exactly_nonzero"]

#: Values whose t**2 + 1 is a rational square, so square roots such as sqrt(t**2 + 1) stay rational.
_FREE_VALUES = tuple(sp.Rational(p, q) for p, q in ((3, 4), (5, 12), (8, 15), (7, 24), (20, 21), (9, 40), (12, 35)))
#: Rational points on the unit spheres S^1, S^2, S^3 (all coordinates distinct and nonzero): (coordinates, norm).
_SPHERE_POINTS = {
    2: ((3, 4, 5), (5, 12, 13), (8, 15, 17)),
    3: ((2, 3, 6, 7), (1, 4, 8, 9), (2, 6, 9, 11)),
    4: ((1, 2, 4, 10, 11), (2, 4, 7, 10, 13), (2, 3, 4, 14, 15)),
}


@dataclass(frozen=True)
class Hypotheses:
    """What a claim assumes, once for all its comparisons.

    ``constraints``: polynomials that vanish (the unit norms (4), (5), |n|^2 - 1, c^2 + s^2 - 1);
    ``angles``: (phi, t) with t = tan(phi/2), the half-angle substitution of Table I;
    ``trig``: (symbol, expression) for a symbol that stands for a sine or cosine (c for cos(theta/2));
    ``small``: the small parameter of a first-order statement (h = d/delta as delta -> oo).
    """

    constraints: tuple[sp.Expr, ...] = ()
    angles: tuple[tuple[sp.Symbol, sp.Symbol], ...] = ()
    trig: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()
    small: sp.Symbol | None = None

    def merged(self, other: Hypotheses) -> Hypotheses:
        """Both sets of hypotheses (each item once, in order)."""

        def union(a: Iterable[Any], b: Iterable[Any]) -> tuple[Any, ...]:
            return tuple(dict.fromkeys([*a, *b]))

        return Hypotheses(
            union(self.constraints, other.constraints),
            union(self.angles, other.angles),
            union(self.trig, other.trig),
            self.small if self.small is not None else other.small,
        )


# --- exact values -----------------------------------------------------------------------------------------


def exactly_nonzero(x: sp.Expr) -> bool | None:
    """True if the number x is provably not 0, False if provably 0, None if not decided exactly.

    >>> exactly_nonzero(sp.sqrt(2 + sp.sqrt(3)) / 2 - (sp.sqrt(6) + sp.sqrt(2)) / 4)
    False
    >>> exactly_nonzero(sp.sqrt(2) - sp.Rational(7, 5))
    True
    >>> exactly_nonzero(sp.log(6) - sp.log(2) - sp.log(3))
    False
    >>> exactly_nonzero(sp.sqrt(5 + 2 * sp.sqrt(6)) - sp.sqrt(2) - sp.sqrt(3))
    False
    """
    x = sp.nsimplify(x) if x.has(sp.Float) else x
    if x.is_Rational:
        return x != 0
    if x.free_symbols or x.has(sp.zoo, sp.nan, sp.oo):
        return None
    if x.has(sp.log) and all(a.args[0].is_positive for a in x.atoms(sp.log)):
        x = sp.logcombine(x, force=True)  # log 6 - log 2 - log 3 = log 1 (positive arguments: the rule holds)
    r = sp.radsimp(sp.cancel(x))
    if r.is_Rational:
        return r != 0
    if r.is_algebraic or not r.has(sp.exp, sp.log, sp.sin, sp.cos, sp.pi):
        try:
            y = sp.Dummy("y")
            return sp.minimal_polynomial(r, y) != y
        except (NotImplementedError, ValueError, sp.polys.polyerrors.PolynomialError):
            return None
    return None


def _angle_multiples(exprs: Sequence[sp.Expr], extra: Iterable[sp.Expr]) -> dict[sp.Symbol, set[sp.Rational]]:
    """For each symbol that appears inside sin or cos, the rational multiples q with which it appears."""
    out: dict[sp.Symbol, set[sp.Rational]] = {}
    atoms = [a for e in exprs for a in e.atoms(sp.sin, sp.cos, sp.tan)] + list(extra)
    for a in atoms:
        arg = sp.expand(a.args[0])
        for term in sp.Add.make_args(arg):
            c, rest = term.as_coeff_Mul()
            if rest.is_Symbol and c.is_Rational:
                out.setdefault(rest, set()).add(c)
    return out


def _trig_of(u: sp.Rational, n: int) -> tuple[sp.Rational, sp.Rational]:
    """(cos, sin) of 2 n atan(u), exactly: the powers of (1 - u^2 + 2 i u) / (1 + u^2)."""
    z = (1 - u**2 + 2 * sp.I * u) / (1 + u**2)
    w = sp.expand(z ** abs(n)) if n else sp.Integer(1)
    re, im = sp.re(w), sp.im(w)
    return sp.Rational(re), sp.Rational(im if n >= 0 else -im)


def _unit_norm_vars(c: sp.Expr) -> list[sp.Symbol] | None:
    c = sp.expand(c)
    vs = sorted(c.free_symbols, key=str)
    if len(vs) in _SPHERE_POINTS and sp.expand(c - (sum(v**2 for v in vs) - 1)) == 0:
        return vs
    return None


def _monic_square(c: sp.Expr) -> tuple[sp.Symbol, sp.Expr] | None:
    c = sp.expand(c)
    for v in sorted(c.free_symbols, key=str):
        g = sp.expand(c - v**2)
        if v not in g.free_symbols:
            return v, g
    return None


def rational_point(
    symbols: Sequence[sp.Symbol], constraints: Sequence[sp.Expr] = (), shift: int = 0, fixed: dict | None = None
) -> dict[sp.Symbol, sp.Expr]:
    """Values for ``symbols`` (and the constraints' variables) that satisfy every constraint exactly.

    >>> a, b = sp.symbols("a b")
    >>> rational_point([a, b], [a**2 + b**2 - 1])
    {a: 3/5, b: 4/5}
    """
    point: dict[sp.Symbol, sp.Expr] = dict(fixed or {})
    spheres: dict[int, int] = {}
    later: list[tuple[sp.Symbol, sp.Expr]] = []
    for c in constraints:
        c = sp.expand(sp.sympify(c, strict=True).xreplace(point))
        if c == 0:
            continue
        vs = _unit_norm_vars(c)
        if vs is not None and not any(v in point for v in vs):
            k = len(vs)
            table = _SPHERE_POINTS[k]
            row = table[(spheres.get(k, 0) + shift) % len(table)]
            spheres[k] = spheres.get(k, 0) + 1
            for v, num in zip(vs, row[:-1]):
                point[v] = sp.Rational(num, row[-1])
            continue
        ms = _monic_square(c)
        if ms is None:
            raise ValueError(f"no rational point method for the constraint {c} = 0")
        later.append(ms)
    free = [s for s in sorted(set(symbols) | {v for _, g in later for v in g.free_symbols}, key=str) if s not in point]
    solved = {v for v, _ in later}
    k = shift
    for s in free:
        if s in solved:
            continue
        point[s] = _FREE_VALUES[k % len(_FREE_VALUES)]
        k += 1
    for v, g in later:
        value = sp.expand(-g.xreplace(point))
        if value.is_negative:
            raise ValueError(f"the constraint {v}**2 + {g} = 0 has no real solution at this point")
        point[v] = sp.sqrt(value)
    for c in constraints:
        if sp.cancel(sp.sympify(c, strict=True).xreplace(point)) != 0:
            raise ValueError(f"the point {point} does not satisfy {c} = 0")
    return point


# --- the search ---------------------------------------------------------------------------------------------


@dataclass
class _Point:
    values: dict[sp.Symbol, sp.Expr]
    trig: dict[sp.Expr, sp.Expr] = field(default_factory=dict)  # sin(q a), cos(q a) -> exact value
    shown: dict[str, str] = field(default_factory=dict)  # what the reader is told


def _points(entries: Sequence[sp.Expr], h: Hypotheses, shift: int) -> _Point:
    """The point number ``shift`` of the hypotheses' variety for these entries."""
    trig_exprs = [e for _, e in h.trig]
    entries = [_dual_trig(e) for e in entries]
    multiples = _angle_multiples(entries, [x for e in trig_exprs for x in e.atoms(sp.sin, sp.cos, sp.tan)])
    for phi, _t in h.angles:
        multiples.setdefault(phi, set()).add(sp.Integer(1))
    fixed: dict[sp.Symbol, sp.Expr] = {}
    trig: dict[sp.Expr, sp.Expr] = {}
    shown: dict[str, str] = {}
    tangent = dict(h.angles)
    for k, (a, qs) in enumerate(sorted(multiples.items(), key=lambda kv: str(kv[0]))):
        m = 1
        for q in qs:
            m = m * q.q // math.gcd(m, q.q)
        t = tangent.get(a)
        u = _FREE_VALUES[(k + shift) % len(_FREE_VALUES)]
        if t is not None:  # t = tan(a/2): a = 2 atan(t), so m must be 1 for a, and 2 atan(t) is the angle
            m = 1
            fixed[t] = u
        # a = 2 m atan(u): each q a = 2 (q m) atan(u), q m an integer
        for q in qs:
            n = int(q * m)
            c, s = _trig_of(u, n)
            trig[sp.cos(q * a)] = c
            trig[sp.sin(q * a)] = s
            trig[sp.tan(q * a)] = s / c if c != 0 else sp.zoo
        shown[str(a)] = f"{2 * m}*atan({u})"
    for sym, expr in h.trig:
        fixed[sym] = expr.xreplace(trig)
    syms = set().union(*(e.free_symbols for e in entries)) - {eps} - set(multiples)
    syms |= set().union(*(sp.sympify(c, strict=True).free_symbols for c in h.constraints)) - set(multiples)
    if h.small is not None:
        syms.discard(h.small)
    point = rational_point(sorted(syms, key=str), h.constraints, shift, fixed)
    for s, v in sorted(point.items(), key=lambda kv: str(kv[0])):
        shown.setdefault(str(s), str(v))
    return _Point(point, trig, dict(sorted(shown.items())))


def _dual_trig(e: sp.Expr) -> sp.Expr:
    """sin and cos of a dual argument a + eps b by the rule f(a + eps b) = f(a) + eps b f'(a) (after (41))."""
    swap = {}
    for atom in e.atoms(sp.sin, sp.cos):
        if eps in atom.args[0].free_symbols:
            a, b = split_dual(sp.expand(atom.args[0]))
            swap[atom] = (
                sp.sin(a) + eps * b * sp.cos(a) if isinstance(atom, sp.sin) else sp.cos(a) - eps * b * sp.sin(a)
            )
    return e.xreplace(swap) if swap else e


def _at(e: sp.Expr, pt: _Point) -> sp.Expr:
    """e at the point, exactly (trigonometric atoms by their exact values first)."""
    v = _dual_trig(sp.sympify(e, strict=True)).xreplace(pt.trig)
    v = sp.expand_trig(v).xreplace(pt.trig) if v.has(sp.sin, sp.cos, sp.tan) else v
    v = v.xreplace(pt.values)
    return sp.radsimp(sp.cancel(sp.expand(v)))


def _parts(e: sp.Expr, small: sp.Symbol | None) -> list[sp.Expr]:
    """The values compared: e itself, or with a small parameter its value and first derivative at 0."""
    if small is None:
        return [e]
    return [e.subs(small, 0), sp.diff(e, small).subs(small, 0)]


def refute(
    pairs: Sequence[tuple[sp.Expr, sp.Expr]],
    wheres: Sequence[Any],
    h: Hypotheses,
    *,
    first: Any = None,
    tries: int = 5,
    entries: int = 12,
) -> dict[str, Any] | None:
    """A checked point where a printed entry differs from its derived one, or None if none is found.

    ``pairs`` are (printed, derived) entries with their ``wheres``; ``first`` the entry to try first (the one
    the proof reported).  The result says where, at which point, the printed and derived values there (strings
    for report.json, sympy objects under ``"values"``), the hypotheses it satisfies, and how it was decided.
    """
    order = [k for k, w in enumerate(wheres) if w == first] + [k for k, w in enumerate(wheres) if w != first]
    for k in order[:entries]:
        pe, de = (sp.sympify(x, strict=True) for x in pairs[k])
        if sp.expand(pe - de) == 0:
            continue
        for shift in range(tries):
            try:
                pt = _points([pe, de], h, shift)
            except ValueError:
                return None
            try:
                pv = [split_dual(_at(x, pt)) for x in _parts(pe, h.small)]
                dv = [split_dual(_at(x, pt)) for x in _parts(de, h.small)]
            except (ValueError, ZeroDivisionError, TypeError):
                continue
            if any(x.has(sp.zoo, sp.nan, sp.oo) for pair in pv + dv for x in pair):
                continue  # the point is a pole of an entry: not a point of the claim
            # the checks: the hypotheses hold exactly, the values differ exactly
            if any(sp.cancel(sp.sympify(c, strict=True).xreplace(pt.values)) != 0 for c in h.constraints):
                continue
            differs = [exactly_nonzero(a - b) for p_, d_ in zip(pv, dv) for a, b in zip(p_, d_)]
            if True not in differs:
                continue
            return _report(wheres[k], pt, pv, dv, h)
    return None


def _report(where: Any, pt: _Point, pv: list, dv: list, h: Hypotheses) -> dict[str, Any]:
    def value(parts: list[tuple[sp.Expr, sp.Expr]]) -> sp.Expr:
        duals = [a + eps * b for a, b in parts]
        return duals[0] if len(duals) == 1 else sp.expand(duals[0] + h.small * duals[1])  # type: ignore[operator]

    order = f"to first order in {h.small}" if h.small is not None else ""
    printed, derived = value(pv), value(dv)
    objects: dict[sp.Expr, sp.Expr] = {}
    for name, text in pt.shown.items():
        sym = next((s for s in pt.values if str(s) == name), None)
        if sym is not None:
            objects[sym] = pt.values[sym]
        else:
            m, u = text.split("*atan(")
            objects[sp.Symbol(name, real=True)] = sp.Integer(int(m)) * sp.atan(sp.Rational(u.rstrip(")")))
    return {
        "where": list(where) if isinstance(where, tuple) else where,
        "point": dict(pt.shown),
        "printed": str(printed) + (f" ({order})" if order else ""),
        "derived": str(derived) + (f" ({order})" if order else ""),
        "constraints": [f"{c} = 0" for c in h.constraints],
        "decided": "exactly",
        "values": {
            "point": objects,
            "printed": printed,
            "derived": derived,
            "order": order,
            "constraints": list(h.constraints),
        },
    }


def entries_of(x: object) -> list[tuple[tuple[int, int] | None, sp.Expr]]:
    """The entries of a matrix, a scalar, or a (nested) list of them, each with its place (row, column) or
    its indices in the lists."""
    if isinstance(x, sp.MatrixBase):
        return [((i, j), x[i, j]) for i in range(x.shape[0]) for j in range(x.shape[1])]
    if isinstance(x, (tuple, list)):
        out: list[tuple[tuple[int, int] | None, sp.Expr]] = []
        for k, v in enumerate(x):
            if isinstance(v, (sp.MatrixBase, tuple, list)):
                out.extend(((k, *(w or ())), e) for w, e in entries_of(v))  # type: ignore[misc]
            else:
                out.append(((k,), sp.sympify(v, strict=True)))  # type: ignore[arg-type]
        return out
    return [(None, sp.sympify(x, strict=True))]


def find_counterexample(cmp: Any) -> dict[str, Any] | None:
    """The counterexample of a failed comparison (:class:`~derivations.claims.Comparison`), or None."""
    if cmp.proof.counterexample is not None:
        return cmp.proof.counterexample
    options = dict(cmp.options)
    h = Hypotheses(
        tuple(sp.sympify(c, strict=True) for c in options.get("constraints", ())),
        tuple((options.get("angles") or {}).items()),
        tuple((options.get("trig") or {}).items()),
        options.get("small"),
    )
    pe, de = entries_of(cmp.printed), entries_of(cmp.derived)
    return refute([(a, b) for (_, a), (_, b) in zip(pe, de)], [w for w, _ in pe], h, first=cmp.where)
