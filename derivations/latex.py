"""LaTeX of derived objects, tables and documents, from records (no re-derivation here).

>>> import sympy as sp
>>> from derivations.transcription import UNITS
>>> derived_latex(2 * UNITS["A1"])
'2 \\\\mathbf{A}_{1}'
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from .transcription import UNITS

__all__ = ["derived_latex", "unit_symbols_for_latex"]


def unit_symbols_for_latex() -> dict[sp.Symbol, sp.Symbol]:
    """Map each unit placeholder (A1, I, ...) to a symbol that prints as the paper's bold unit."""
    out = {}
    for name, sym in UNITS.items():
        if name == "Zero":
            tex = r"\mathbf{0}"
        elif name == "I":
            tex = r"\mathbf{I}"
        else:
            tex = rf"\mathbf{{{name[0]}}}_{{{name[1:]}}}"
        out[sym] = sp.Symbol(tex, commutative=False)
    return out


def derived_latex(obj: Any) -> str:
    """LaTeX for a derived object: sympy expression or matrix, or a tuple/list/dict of them."""
    if isinstance(obj, dict):
        return r",\quad ".join(
            f"{derived_latex(k) if not isinstance(k, str) else k} = {derived_latex(v)}" for k, v in obj.items()
        )
    if isinstance(obj, (tuple, list)):
        return r"\left(" + ", ".join(derived_latex(x) for x in obj) + r"\right)"
    if isinstance(obj, str):
        return obj
    if isinstance(obj, sp.Basic) or isinstance(obj, sp.MatrixBase):
        e = obj.xreplace(unit_symbols_for_latex()) if isinstance(obj, sp.Basic) else obj
        return sp.latex(e, mat_delim="", mat_str="pmatrix")
    return sp.latex(sp.sympify(obj))
