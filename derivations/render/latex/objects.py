"""LaTeX of derived objects: sympy expressions and matrices, units, quaternions (no re-derivation here).

Everything typeset comes from the ``derived`` objects of the claim records
(:mod:`derivations.claims`); the only computation is presentation: naming a
matrix by its unit (``-A_3``), reading a left/right-isoclinic matrix as its
quaternion, factoring out a common scalar.

>>> from derivations.core.units import unit
>>> derived_latex(2 * unit("A1"))
'2 \\\\mathbf{A}_1'
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import sympy as sp

from derivations.core.algebra import left_coefficients, right_coefficients
from derivations.core.units import signed_unit, unit
from derivations.render.memo import memoized

if TYPE_CHECKING:
    from derivations.claims import Record

_LATEX_SETTINGS = {"mat_delim": "", "mat_str": "pmatrix"}


_TEX_CACHE: dict[Any, str] = {}


def _tex(e: Any) -> str:
    """sympy's LaTeX with the paper's matrix delimiters (cached: long displays print their parts again)."""
    try:
        key = (type(e), e)
        hit = _TEX_CACHE.get(key)
    except TypeError:  # a mutable matrix
        return sp.latex(e, **_LATEX_SETTINGS)
    if hit is None:
        if len(_TEX_CACHE) > 50_000:
            _TEX_CACHE.clear()
        hit = _TEX_CACHE[key] = sp.latex(e, **_LATEX_SETTINGS)
    return hit


def record_latex(rec: Record) -> str:
    """LaTeX of a record's derived object, typeset once per record (``verify_all`` alone does not pay for it).

    >>> from derivations.claims import verify
    >>> record_latex(verify("(14)")[0]).startswith("\\\\left(\\\\begin{pmatrix}1 & 0")
    True
    """
    if rec._derived_latex is None:
        rec._derived_latex = memoized(rec, "record_latex", __name__, lambda: _record_latex(rec))
    return rec._derived_latex


def _record_latex(rec: Record) -> str:
    try:
        return derived_latex(rec.derived) if rec.derived is not None else ""
    except Exception as exc:  # pragma: no cover - printing must not hide a result
        return f"\\text{{unprintable: {type(exc).__name__}}}"


def derived_latex(obj: Any) -> str:
    """LaTeX for a derived object: sympy expression or matrix, or a tuple/list/dict of them."""
    if isinstance(obj, dict):
        return r",\quad ".join(
            f"{k if isinstance(k, str) else derived_latex(k)} = {derived_latex(v)}" for k, v in obj.items()
        )
    if isinstance(obj, (tuple, list)):
        return r"\left(" + ", ".join(derived_latex(x) for x in obj) + r"\right)"
    if isinstance(obj, str):
        return obj
    if isinstance(obj, (bool, int, float)):
        return _tex(sp.sympify(obj, strict=True))
    if isinstance(obj, sp.Basic):
        return _tex(obj)
    if isinstance(obj, sp.MatrixBase):
        return _tex(obj)
    if hasattr(obj, "expr"):  # a Dual
        return _tex(obj.expr)
    return escape(str(obj))


def escape(text: str) -> str:
    """Escape plain text for LaTeX."""
    rep = {
        "\\": r"\textbackslash{}",
        "&": r"\&",
        "%": r"\%",
        "$": r"\$",
        "#": r"\#",
        "_": r"\_",
        "{": r"\{",
        "}": r"\}",
        "~": r"\textasciitilde{}",
        "^": r"\textasciicircum{}",
    }
    return "".join(rep.get(ch, ch) for ch in text)


def unit_latex(m: sp.MatrixBase) -> str | None:
    """The unit (or minus a unit) a matrix equals, as the paper prints it; None if there is none.

    >>> from derivations.core.algebra import A_
    >>> unit_latex(-A_[3]), unit_latex(sp.zeros(4, 4)), unit_latex(sp.ones(4, 4))
    ('-\\\\mathbf{A}_3', '\\\\mathbf{0}', None)
    """
    found = signed_unit(m)
    if found is None:
        return None
    sign, u = found
    return ("-" if sign < 0 else "") + _tex(u)


def unit_name(m: sp.MatrixBase) -> str:
    """The signed unit a matrix equals, as the paper prints it (``-\\mathbf{A}_3``), else the matrix in full."""
    return unit_latex(m) or matrix_latex(m)


def quaternion_latex(q: Sequence[Any] | sp.MatrixBase, letter: str = "A") -> str:
    """q0 I + q1 X1 + q2 X2 + q3 X3 with a common factor pulled out front (X = A or B), as in Tables I, II.

    ``q`` is the four coefficients, or a matrix of the span of I, A_i (letter "A") or I, B_i (letter "B").

    >>> quaternion_latex((0, 1, 0, -2), "B")
    '\\\\mathbf{B}_1 - 2 \\\\mathbf{B}_3'
    >>> quaternion_latex(sp.eye(4) * sp.sqrt(2))
    '\\\\sqrt{2} \\\\left(\\\\mathbf{I}\\\\right)'
    """
    if letter not in ("A", "B"):
        raise ValueError(f"letter must be 'A' (left-isoclinic) or 'B' (right-isoclinic), got {letter!r}")
    if isinstance(q, sp.MatrixBase):
        q = left_coefficients(q) if letter == "A" else right_coefficients(q)
    cs = [sp.sympify(c, strict=True) for c in q]
    nonzero = [c for c in cs if c != 0]
    lead = nonzero[0] if nonzero else sp.Integer(1)
    factor = sp.Integer(1)
    if lead.is_Pow or (lead.is_Mul and any(a.is_Pow and a.exp.is_Rational and not a.exp.is_integer for a in lead.args)):
        factor = lead
    terms = []
    for k, c in enumerate(cs):
        if c == 0:
            continue
        r = sp.cancel(c / factor)
        unit_tex = _tex(unit("I" if k == 0 else f"{letter}{k}"))
        if r == 1:
            body = f"+ {unit_tex}"
        elif r == -1:
            body = f"- {unit_tex}"
        else:
            tex = _tex(r)
            neg = tex.startswith("-")
            if r.is_Add:
                tex = rf"\left({tex}\right)"
                neg = False
            body = ("- " + tex[1:].strip() if neg else "+ " + tex) + " " + unit_tex
        terms.append(body)
    s = " ".join(terms).strip()
    s = s[2:] if s.startswith("+ ") else "-" + s[2:] if s.startswith("- ") else s
    if not s:
        return "0"
    if factor != 1:
        return f"{_tex(factor)} \\left({s}\\right)"
    return s


def matrix_latex(m: sp.MatrixBase, factor_out: bool = False) -> str:
    """A matrix in parentheses; with factor_out, a common scalar factor printed in front (Table I)."""
    m = sp.ImmutableMatrix(m)
    if factor_out:
        lead = next((e for e in m if e != 0), sp.Integer(1))
        if lead != 1 and all(sp.cancel(e / lead).is_polynomial() for e in m):
            inner = m.applyfunc(lambda e: sp.cancel(e / lead))
            return f"{_tex(lead)} {_tex(inner)}"
    return _tex(m)
