r"""Reading one printed formula into sympy: the grammar of :mod:`derivations.paper.tex`, evaluated by
:mod:`derivations.core.terms`.

No text is ever handed to ``parse_expr``, ``sympify`` or ``eval``: the formula is tokenized and parsed by the
reader's own grammar, and the terms it makes are evaluated.  Anything outside the grammar raises ValueError.

Units stay symbolic (noncommutative :class:`~derivations.core.units.Unit` symbols) in :func:`read`, so the
printed order of a product is kept, until :func:`evaluate_units` replaces them by the matrices of
:mod:`derivations.core.algebra`.

>>> read(r"\mathbf{A}_2 \mathbf{A}_1")
A2*A1
>>> evaluate_units(read(r"\mathbf{A}_1 \mathbf{A}_2")) == evaluate_units(read(r"\mathbf{A}_3"))
True
>>> read(r"0.5 + 2\varepsilon")
2*varepsilon + 1/2
>>> read("__import__('os')")
Traceback (most recent call last):
...
derivations.paper.lexer.TexError: column 1: unexpected '_'
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from derivations.core.dual import dual_product, truncate
from derivations.core.evaluate import Env, evaluate
from derivations.core.terms import SYMBOLS, real_symbol
from derivations.core.units import Unit, units

from .tex import TexError, parse, parse_expression

__all__ = ["real_symbol", "PLACEHOLDERS", "read", "evaluate_units", "UNITS", "SYMBOLS", "TexError"]

#: The bold units of the paper with a constant matrix (I, 0, A_i, B_i, D_i, E_i), by symbol name.
UNITS: dict[str, Unit] = {u.name: u for u in units()}

#: The bold names of the matrix-valued quantities Q_0..Q_3 of (18) and K_1..K_4 of (23).
PLACEHOLDERS: dict[str, Unit] = {n: Unit(n) for n in ("Q0", "Q1", "Q2", "Q3", "K1", "K2", "K3", "K4")}


def read(latex: str) -> Any:
    r"""Read one printed expression (no relation): a scalar, a unit expression (units as symbols) or a Matrix.

    >>> read(r"\frac{1}{\sqrt{t^2 + 1}} \begin{pmatrix} 1 & -t \\ t & 1 \end{pmatrix}")[0, 1]
    -t/sqrt(t**2 + 1)
    >>> read(r"\unknown{x}")
    Traceback (most recent call last):
    ...
    derivations.paper.lexer.TexError: column 1: \unknown is not a command of the paper's notation
    """
    if not isinstance(latex, str):
        raise TypeError(f"read takes the formula's text, got {type(latex).__name__}")
    return evaluate(parse_expression(latex), Env(units=False))


def evaluate_units(expr: Any, extra: dict[str, Any] | None = None, dual: bool = False) -> Any:
    """Replace the noncommutative units by their matrices, keeping the printed order of products.

    >>> evaluate_units(read(r"\\mathbf{A}_1^2")) == -evaluate_units(read(r"\\mathbf{I}"))
    True
    """
    table: dict[sp.Symbol, Any] = {u: u.matrix for u in UNITS.values()}
    for name, value in (extra or {}).items():
        table[PLACEHOLDERS[name]] = value

    def ev(e: Any) -> Any:
        if isinstance(e, sp.MatrixBase):
            return sp.ImmutableMatrix(e.applyfunc(ev)) if any(x.free_symbols & set(table) for x in e) else e
        if e in table:
            return table[e]
        if not isinstance(e, sp.Basic) or not (e.free_symbols & set(table)):
            return e
        if isinstance(e, sp.Add):
            out = None
            for a in e.args:
                v = ev(a)
                out = v if out is None else out + v
            return out
        if isinstance(e, sp.Mul):
            out = sp.Integer(1)
            for a in e.args:  # nc args keep their printed order
                v = ev(a)
                if dual and isinstance(out, sp.MatrixBase) and isinstance(v, sp.MatrixBase):
                    out = dual_product(out, v)
                else:
                    out = truncate(out * v) if dual else out * v
            return out
        if isinstance(e, sp.Pow):
            base = ev(e.base)
            if isinstance(base, sp.MatrixBase):
                if not e.exp.is_Integer:
                    raise ValueError(f"cannot raise a matrix to the power {e.exp} in {e}")
                return base ** int(e.exp)
            return base**e.exp
        raise ValueError(f"cannot evaluate units in {e}")

    v = ev(expr)
    if isinstance(v, sp.MatrixBase):
        return sp.ImmutableMatrix(v.applyfunc(sp.expand))
    return v


__all__ += ["parse", "parse_expression"]
