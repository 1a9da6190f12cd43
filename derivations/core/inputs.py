"""Argument checks shared by the public functions: no string reaches ``sympify``.

``sympy.sympify("...")`` evaluates its argument as Python code, so a string passed
where a number or an expression is expected is refused, naming the function.

>>> refuse_strings("rotation_x", "phi")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
TypeError: rotation_x: got the string 'phi'; pass a number or a sympy expression such as sp.Symbol('phi') ...
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "refuse_strings",
    "refuse_nested_strings",
    "as_expression",
    "warn_if_costly",
    "SymbolicCostWarning",
    "COSTLY_NODES",
]


def refuse_strings(func: str, *values: object) -> None:
    """TypeError if any value, or any item of a tuple or list value, is a str or bytes."""
    for v in values:
        items = v if isinstance(v, (tuple, list)) else (v,)
        for x in items:
            if isinstance(x, (str, bytes)):
                shown = x.decode(errors="replace") if isinstance(x, bytes) else x
                raise TypeError(
                    f"{func}: got the string {x!r}; pass a number or a sympy expression such as "
                    f"sp.Symbol({shown[:20]!r}) (a string would be evaluated as Python code by sympify)"
                )


def refuse_nested_strings(func: str, arg: str, value: object, depth: int = 0) -> None:
    """TypeError if ``value`` is, or holds at any depth of lists and tuples, a str or bytes.

    For inputs that a sympy constructor reads item by item (``sympy.Matrix`` sympifies strings it is given).

    >>> refuse_nested_strings("from_matrix", "m", [[1, 2], [3, b"x"]])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    TypeError: from_matrix: m holds the string b'x'; ...
    """
    if isinstance(value, (str, bytes)):
        raise TypeError(
            f"{func}: {arg} holds the string {value!r}; pass numbers or sympy expressions (a string would be "
            "evaluated as Python code by sympify)"
        )
    if isinstance(value, (list, tuple)) and depth < 64:
        for item in value:
            refuse_nested_strings(func, arg, item, depth + 1)


def as_expression(func: str, arg: str, value: object, *, finite: bool = False) -> Any:
    """``value`` as a sympy expression by ``sympify(strict=True)``, which never evaluates text.

    TypeError naming ``func`` and ``arg`` for a str or bytes (which ``sympify`` would run as Python code), for
    None, a list or anything else that is no number or scalar sympy expression (booleans included);
    ``finite=True`` also refuses NaN and infinities (ValueError).

    >>> as_expression("Dual", "real", 0.5)
    0.500000000000000
    >>> as_expression("Dual", "real", "__import__('os')")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    TypeError: Dual: real is the string "__import__('os')"; pass a number or a sympy expression ...
    >>> as_expression("Dual", "real", float("nan"), finite=True)
    Traceback (most recent call last):
    ...
    ValueError: Dual: real is nan; NaN and infinities are no numbers here
    """
    import sympy as sp
    from sympy.core.sympify import SympifyError

    if isinstance(value, (str, bytes)):
        shown = value.decode(errors="replace") if isinstance(value, bytes) else value
        raise TypeError(
            f"{func}: {arg} is the string {value!r}; pass a number or a sympy expression such as "
            f"sp.Symbol({shown[:20]!r}) (a string would be evaluated as Python code by sympify)"
        )
    if isinstance(value, bool):
        raise TypeError(f"{func}: {arg} must be a number or a sympy expression, got the bool {value!r}")
    try:
        expr = sp.sympify(value, strict=True)
    except SympifyError:
        raise TypeError(
            f"{func}: {arg} must be a number or a sympy expression, got {type(value).__name__} {value!r:.60}"
        ) from None
    if not isinstance(expr, sp.Expr) or isinstance(expr, sp.MatrixBase):
        raise TypeError(f"{func}: {arg} must be a scalar expression, got {type(expr).__name__} {expr!r:.60}")
    if finite and expr.has(sp.nan, sp.oo, -sp.oo, sp.zoo):
        raise ValueError(f"{func}: {arg} is {expr}; NaN and infinities are no numbers here")
    return expr


class SymbolicCostWarning(UserWarning):
    """An exact computation on a large symbolic input is about to start: it may take minutes (Ctrl-C stops it)."""


#: Symbolic inputs with more expression nodes than this get a SymbolicCostWarning before the exact work starts
#: (measured here: F of a chain R_x(t1) R_y(t2) T(x, y, z) R_z(t3), 6035 nodes, is factored in about 9 s).
COSTLY_NODES = 2000


def warn_if_costly(func: str, m: object, advice: str = "") -> None:
    """Warn (SymbolicCostWarning) before an exact computation on a matrix of more than COSTLY_NODES nodes."""
    import warnings

    import sympy as sp

    if not isinstance(m, sp.MatrixBase):
        return
    nodes = sum(1 for e in m for _ in sp.preorder_traversal(e))
    if nodes > COSTLY_NODES:
        names = ", ".join(sorted(str(s) for s in m.free_symbols))
        warnings.warn(
            f"{func}: exact computation on a symbolic matrix of {nodes} expression nodes in {names}: it may take "
            f"minutes (Ctrl-C interrupts it){'; ' + advice if advice else ''}",
            SymbolicCostWarning,
            stacklevel=3,
        )
