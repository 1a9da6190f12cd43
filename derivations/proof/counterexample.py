"""Exact counterexamples for errata: a rational point where the printed form and the derived one differ.

An erratum is a finding, so it carries the evidence a reader can check by hand: values for the symbols
of the differing entry (rational where possible, satisfying the constraints the comparison used, such
as the unit norms (4), (5) or c^2 + s^2 = 1), and the printed and derived values there.  A comparison
that failed to prove equality but has no such point is undecided, not an erratum.

>>> import sympy as sp
>>> from derivations.claims import compare
>>> t = sp.Symbol("t", real=True)
>>> cex = find_counterexample(compare(-2 * t / (t**2 + 1), 2 * t / (t**2 + 1), "cancel"))
>>> cex["point"], cex["printed"], cex["derived"]
({'t': '3/4'}, '-24/25', '24/25')
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import sympy as sp

from derivations.core.dual import eps, split_dual

from . import _entries

__all__ = ["find_counterexample", "rational_point"]

# values whose t**2 + 1 is a rational square, so square roots such as sqrt(t**2 + 1) stay rational
_FREE_VALUES = tuple(sp.Rational(p, q) for p, q in ((3, 4), (5, 12), (8, 15), (7, 24), (20, 21), (9, 40), (12, 35)))
# rational points on the unit spheres S^1, S^2, S^3 (all coordinates distinct and nonzero)
_SPHERE_POINTS = {
    2: ((3, 4, 5), (5, 12, 13)),
    3: ((2, 3, 6, 7), (1, 4, 8, 9)),
    4: ((1, 2, 4, 10, 11), (2, 4, 7, 10, 13)),
}


def _unit_norm_vars(c: sp.Expr) -> list[sp.Symbol] | None:
    """The variables of a constraint sum(v**2) - 1 = 0, or None if it is not one."""
    c = sp.expand(c)
    vs = sorted(c.free_symbols, key=str)
    if len(vs) in _SPHERE_POINTS and sp.expand(c - (sum(v**2 for v in vs) - 1)) == 0:
        return vs
    return None


def _monic_square(c: sp.Expr) -> tuple[sp.Symbol, sp.Expr] | None:
    """(v, g) with c = v**2 + g, g free of v, or None."""
    c = sp.expand(c)
    for v in sorted(c.free_symbols, key=str):
        g = sp.expand(c - v**2)
        if v not in g.free_symbols:
            return v, g
    return None


def rational_point(symbols: Sequence[sp.Symbol], constraints: Sequence[sp.Expr] = (), shift: int = 0) -> dict:
    """Values for ``symbols`` (and the constraints' variables) that satisfy every constraint exactly.

    >>> a, b = sp.symbols("a b")
    >>> rational_point([a, b], [a**2 + b**2 - 1])
    {a: 3/5, b: 4/5}
    """
    point: dict[sp.Symbol, sp.Expr] = {}
    spheres: dict[int, int] = {}
    later: list[tuple[sp.Symbol, sp.Expr]] = []
    for c in constraints:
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
        value = -g.xreplace(point)
        point[v] = sp.sqrt(sp.nsimplify(value)) if value.is_number else sp.sqrt(value)
    for c in constraints:
        if sp.cancel(sp.sympify(c, strict=True).xreplace(point)) != 0:
            raise ValueError(f"the point {point} does not satisfy {c} = 0")
    return point


def _prepare(e: Any, options: dict[str, Any]) -> sp.Expr:
    e = sp.sympify(e, strict=True)
    for phi, t in (options.get("angles") or {}).items():
        e = e.subs({sp.cos(phi): (1 - t**2) / (1 + t**2), sp.sin(phi): 2 * t / (1 + t**2)})
    return e


def _trig_atoms(e: sp.Expr) -> dict[sp.Expr, sp.Symbol]:
    """sin/cos of plain symbols left after expand_trig, each angle given a half-angle tangent symbol."""
    angles = sorted({a.args[0] for a in e.atoms(sp.sin, sp.cos)}, key=str)
    return {a: sp.Symbol(f"tan_half_{a}", real=True) for a in angles if isinstance(a, sp.Symbol)}


def _value(e: sp.Expr, point: dict) -> sp.Expr:
    return sp.radsimp(sp.cancel(sp.sympify(e, strict=True).xreplace(point)))


def _differs(a: sp.Expr, b: sp.Expr) -> tuple[bool | None, str]:
    d = sp.radsimp(sp.cancel(sp.expand(a - b)))
    if d.is_Rational:
        return d != 0, "exactly"
    z = d.is_zero
    if z is not None:
        return not z, "exactly"
    v = sp.N(d, 50)
    if v.is_number and abs(v) > sp.Float("1e-30"):
        return True, "by evaluation to 50 digits"
    return None, ""


def _shown(values: list[tuple[sp.Expr, sp.Expr]], small: sp.Symbol | None) -> str:
    """A value a + eps b; with a small symbol h, the first-order value v0 + h v1 (as 'to first order')."""
    duals = [a + eps * b for a, b in values]
    if len(duals) == 1:
        return str(duals[0])
    return f"{sp.expand(duals[0] + small * duals[1])} (to first order in {small})"


def _value_of(values: list[tuple[sp.Expr, sp.Expr]], small: sp.Symbol | None) -> sp.Expr:
    """The value :func:`_shown` writes, as a sympy object."""
    duals = [a + eps * b for a, b in values]
    return duals[0] if len(duals) == 1 else sp.expand(duals[0] + small * duals[1])


def find_counterexample(cmp: Any, tries: int = 4) -> dict[str, Any] | None:
    """An exact point where the printed and derived sides of a failed comparison differ, or None.

    ``cmp`` is a :class:`~derivations.claims.Comparison`.  The entry is the one the proof reported; its
    symbols get rational values satisfying the comparison's constraints (sin and cos of an angle are
    taken at a rational half-angle tangent; the dual unit is kept: values are a + eps b).
    """
    options = dict(cmp.options)
    constraints = [sp.sympify(c, strict=True) for c in options.get("constraints", ())]
    printed_entries, derived_entries = _entries(cmp.printed), _entries(cmp.derived)
    order = [k for k, (w, _) in enumerate(printed_entries) if w == cmp.where] or list(range(len(printed_entries)))
    order += [k for k in range(len(printed_entries)) if k not in order]
    for k in order[:8]:
        where = printed_entries[k][0]
        pe, de = _prepare(printed_entries[k][1], options), _prepare(derived_entries[k][1], options)
        small = options.get("small")
        if cmp.method == "series" and small is not None:
            pe = [pe.subs(small, 0), sp.diff(pe, small).subs(small, 0)]
            de = [de.subs(small, 0), sp.diff(de, small).subs(small, 0)]
        else:
            pe, de = [pe], [de]
        pe, de = [sp.expand_trig(x) for x in pe], [sp.expand_trig(x) for x in de]
        trig = {}
        for x in pe + de:
            trig.update(_trig_atoms(x))
        subs_trig = {}
        for a, u in trig.items():
            subs_trig[sp.cos(a)] = (1 - u**2) / (1 + u**2)
            subs_trig[sp.sin(a)] = 2 * u / (1 + u**2)
        pe = [x.subs(subs_trig) for x in pe]
        de = [x.subs(subs_trig) for x in de]
        symbols = set().union(*(x.free_symbols for x in pe + de)) - {eps}
        for shift in range(tries):
            try:
                point = rational_point(sorted(symbols, key=str), constraints, shift)
            except ValueError:
                return None
            pv = [split_dual(_value(x, point)) for x in pe]
            dv = [split_dual(_value(x, point)) for x in de]
            for (pa, pb), (da, db) in zip(pv, dv):
                for x, y in ((pa, da), (pb, db)):
                    differs, how = _differs(x, y)
                    if differs:
                        shown = {str(s): str(v) for s, v in sorted(point.items(), key=lambda kv: str(kv[0]))}
                        for a, u in trig.items():
                            if u in point:
                                shown[str(a)] = f"2*atan({point[u]})"
                                shown.pop(str(u), None)
                        objects = {s: v for s, v in point.items() if s not in trig.values()}
                        objects.update({a: 2 * sp.atan(point[u]) for a, u in trig.items() if u in point})
                        return {
                            "where": list(where) if where is not None else None,
                            "point": shown,
                            "printed": _shown(pv, small),
                            "derived": _shown(dv, small),
                            "constraints": [f"{c} = 0" for c in constraints],
                            "decided": how,
                            # the same, as sympy objects, for typesetting (not written to report.json)
                            "values": {
                                "point": dict(sorted(objects.items(), key=lambda kv: str(kv[0]))),
                                "printed": _value_of(pv, small),
                                "derived": _value_of(dv, small),
                                "order": f"to first order in {small}" if len(pv) > 1 else "",
                                "constraints": list(constraints),
                            },
                        }
    return None
