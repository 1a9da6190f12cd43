"""Sparse polynomials over QQ: the ring the zero tests and the dual products compute in, and which
expressions are polynomials or rational functions in their symbols.

>>> import sympy as sp
>>> x, y = sp.symbols("x y")
>>> R = poly_ring((x, y))
>>> R.from_expr((x + y) ** 2 - x**2)
2*x*y + y**2
>>> expression_kind(x / y), expression_kind(sp.sqrt(x))
('rational', None)
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp
from sympy.polys.orderings import lex
from sympy.polys.rings import PolyRing

__all__ = ["poly_ring", "expression_kind"]


@lru_cache(maxsize=256)
def poly_ring(gens: tuple[sp.Symbol, ...]) -> PolyRing:
    """QQ[gens], lex order, gens in the order given: sparse polynomials, arithmetic without expression trees."""
    return PolyRing(gens or (sp.Dummy("x"),), sp.QQ, lex)


def expression_kind(e: sp.Expr) -> str | None:
    """``"polynomial"`` if e is built from symbols and rationals by +, * and powers with exponents >= 0,
    ``"rational"`` if negative integer exponents occur too, None otherwise (floats, roots, functions)."""
    seen: set[sp.Basic] = set()
    todo = [e]
    kind = "polynomial"
    while todo:
        x = todo.pop()
        if x.is_Symbol or x.is_Rational or x in seen:
            continue
        seen.add(x)
        if x.is_Add or x.is_Mul:
            todo.extend(x.args)
        elif x.is_Pow and x.exp.is_Integer:
            if x.exp < 0:
                kind = "rational"
            todo.append(x.base)
        else:
            return None
    return kind
