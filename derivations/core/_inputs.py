"""Argument checks shared by the public functions: no string reaches ``sympify``.

``sympy.sympify("...")`` evaluates its argument as Python code, so a string passed
where a number or an expression is expected is refused, naming the function.

>>> refuse_strings("rotation_x", "phi")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
TypeError: rotation_x: got the string 'phi'; pass a number or a sympy expression such as sp.Symbol('phi') ...
"""

from __future__ import annotations

__all__ = ["refuse_strings", "warn_if_costly", "SymbolicCostWarning", "COSTLY_NODES"]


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
