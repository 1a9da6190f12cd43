"""Displays that fit the page: an object's LaTeX cut into lines no wider than :data:`LINE_WIDTH`.

A matrix is set whole when it fits, else by its isoclinic coefficients, else entry by entry with long sums
broken between terms, and beyond :data:`MATRIX_BUDGET` abridged, the rest said in words.

>>> display_rows(sp.Matrix([[1, 0], [0, 1]]))
[('', ['\\\\begin{pmatrix}1 & 0\\\\\\\\0 & 1\\\\end{pmatrix}'])]
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

import sympy as sp

from derivations.core.algebra import A_ as _A
from derivations.core.algebra import B_ as _B
from derivations.core.algebra import I4 as _I4
from derivations.core.algebra import coefficients_in_basis
from derivations.core.units import unit

from .objects import _tex, derived_latex, matrix_latex
from .prose import ascii_math

#: the widest line of a display, in characters of typeset mathematics (about 17 cm at 10 pt)
LINE_WIDTH = 80
HIGHLIGHT = r"\differs"  # \colorbox around an entry that differs from the printed one (defined in document())


def _width(tex: str) -> int:
    r"""A rough printed width of LaTeX math: commands count as one glyph, \frac as its wider part."""
    env = re.compile(
        r"\\begin\{([a-z]*matrix|array|aligned|cases)\}(?:\{[^{}]*\})?((?:(?!\\begin\{).)*?)\\end\{\1\}", re.S
    )
    while m := env.search(tex):  # a matrix is as wide as its widest cells, column by column
        rows = [[_width(c) for c in row.split("&")] for row in re.split(r"\\\\(?:\[[^]]*\])?", m.group(2))]
        cols = [max((r[k] for r in rows if k < len(r)), default=0) + 2 for k in range(max(map(len, rows)))]
        tex = tex[: m.start()] + "x" * sum(cols) + tex[m.end() :]
    s = re.sub(r"\\(left|right|big|Big|bigg|Bigg)[lr]?(?![A-Za-z])", "", tex)
    s = re.sub(r"\\(mathbf|operatorname|displaystyle|mathrm|text)(?![A-Za-z])", "", s)
    while True:
        m = re.search(r"\\frac\{", s)
        if not m:
            break
        num, k = _group_at(s, m.end() - 1)
        den, k2 = _group_at(s, k)
        s = s[: m.start()] + ("x" * max(_width(num), _width(den))) + s[k2:]
    s = re.sub(r"[_^]\{([^{}]*)\}", lambda m: "x" * ((len(m.group(1)) + 1) // 2), s)
    s = re.sub(r"\\(sin|cos|tan|log|exp|det|arctan|arccos|operatorname\{\w+\})", lambda m: "xxxx", s)
    s = re.sub(r"\\[A-Za-z]+", "x", s)
    s = re.sub(r"\s*[-+=]\s*", "xx", s)  # binary operators and relations carry space on both sides
    return len(s.replace("{", "").replace("}", "").replace(" ", "").replace("&", ""))


def _group_at(s: str, k: int) -> tuple[str, int]:
    """The braced group starting at s[k] == '{': (its content, the index after it)."""
    depth = 0
    for j in range(k, len(s)):
        depth += {"{": 1, "}": -1}.get(s[j], 0)
        if depth == 0:
            return s[k + 1 : j], j + 1
    return s[k + 1 :], len(s)


_PIECES_CACHE: dict[tuple[Any, int], list[str]] = {}


def _pieces(e: Any, width: int) -> list[str]:
    """LaTeX of a scalar in pieces that may be set on separate lines (sums split between terms); cached,
    as printed and derived forms share their long entries."""
    try:
        hit = _PIECES_CACHE.get((e, width))
    except TypeError:  # unhashable: not cached
        return _pieces_of(e, width)
    if hit is None:
        if len(_PIECES_CACHE) > 50_000:
            _PIECES_CACHE.clear()
        hit = _PIECES_CACHE[(e, width)] = _pieces_of(e, width)
    return list(hit)


def _pieces_of(e: Any, width: int) -> list[str]:
    tex = _tex(e)
    if _width(tex) <= width or not isinstance(e, sp.Basic):
        return [tex]
    if e.is_Add:
        out: list[str] = []
        for k, term in enumerate(e.as_ordered_terms()):
            neg = term.could_extract_minus_sign()
            sub = _pieces(-term if neg else term, width - 4)
            sign = "-" if neg else ("+" if k else "")
            out.append(f"{sign} {sub[0]}".strip())
            out.extend(sub[1:])
        return out
    num, den = sp.fraction(sp.together(e)) if not e.is_Add else (e, sp.Integer(1))
    if den != 1 and _width(_tex(den)) < width // 2:
        inner = _pieces(sp.expand(num) if not num.is_Add else num, width - 8)
        if len(inner) > 1:
            return [rf"\frac{{1}}{{{_tex(den)}}} \Bigl( {inner[0]}"] + inner[1:-1] + [inner[-1] + r" \Bigr)"]
    if e.is_Mul:
        coeff, rest = e.as_coeff_Mul()
        out = [_tex(coeff) if coeff not in (1, -1) else ("-" if coeff == -1 else "")]
        for f in sp.Mul.make_args(rest):
            base = f.base if f.is_Pow and f.exp.is_Integer and f.exp > 0 else f
            exp = f"^{{{f.exp}}}" if base is not f else ""
            if base.is_Add:
                inner = _pieces(base, width - 8)
                inner[0] = r"\Bigl(" + inner[0]
                inner[-1] += r"\Bigr)" + exp
                out.extend(inner)
            else:
                out.append(_tex(f))
        return [p for p in out if p] or [tex]
    return [tex]


def _lines(pieces: Sequence[str], width: int) -> list[str]:
    """Pack pieces greedily into lines no wider than width (a piece wider than that gets its own line)."""
    lines: list[str] = []
    for p in pieces:
        if lines and _width(lines[-1]) + _width(p) + 1 <= width:
            lines[-1] += " " + p
        else:
            lines.append(p)
    return lines


def _mark(tex: str, on: bool) -> str:
    return f"{HIGHLIGHT}{{{tex}}}" if on else tex


def _matrix_rows(m: sp.MatrixBase, marks: set[tuple[int, int]]) -> str:
    rows = [" & ".join(_mark(_tex(m[i, j]), (i, j) in marks) for j in range(m.cols)) for i in range(m.rows)]
    return r"\begin{pmatrix}" + r" \\ ".join(rows) + r"\end{pmatrix}"


def _matrix_fits(m: sp.MatrixBase, width: int) -> bool:
    cols = [max(_width(_tex(m[i, j])) for i in range(m.rows)) + 2 for j in range(m.cols)]
    return sum(cols) <= width


def display_rows(obj: Any, marks: Any = None, width: int = LINE_WIDTH) -> list[tuple[str | None, list[str]]]:
    """An object as rows (left label, lines) of an ``align*``: a matrix whole when it fits the line, else an
    isoclinic one by its four coefficients, else entry by entry (zeros left out) with long entries broken between
    terms, and beyond :data:`MATRIX_BUDGET` abridged (:func:`_abridged`); tuples and dicts by member.  A row whose
    label is None is a sentence set between displays.

    ``marks``: what differs from the printed form, of the object's shape (a set of (i, j) for a matrix,
    a list for a list, True for a scalar); those entries are highlighted.
    """
    members = _members(obj, marks)
    if members and all(isinstance(v, sp.MatrixBase) and _matrix_fits(v, width // 2) for _, v, _ in members):
        cells = [
            (f"{name}\\colon\\ " if name else "") + _matrix_rows(v, mk if isinstance(mk, set) else set())
            for name, v, mk in members
        ]
        return [("", [r"\quad ".join(c)]) for c in _chunks(cells, width)]
    if isinstance(obj, dict):
        out: list[tuple[str | None, list[str]]] = []
        for k, v in obj.items():
            name = ascii_math(k) if isinstance(k, str) else derived_latex(k)
            sub = display_rows(v, marks.get(k) if isinstance(marks, dict) else None, width - 10)
            out.extend((lab if lab is None else rf"{name},\ {lab}" if lab else name, ls) for lab, ls in sub)
        return out
    if isinstance(obj, (list, tuple)) and any(isinstance(x, (sp.MatrixBase, list, tuple, dict)) for x in obj):
        out = []
        for k, v in enumerate(obj):
            sub = display_rows(v, marks[k] if isinstance(marks, list) and k < len(marks) else None, width - 10)
            out.extend((lab if lab is None else f"[{k + 1}]" + (rf"\ {lab}" if lab else ""), ls) for lab, ls in sub)
        return out
    if isinstance(obj, (list, tuple)):
        items = [
            _mark(_tex(sp.sympify(x, strict=True)), isinstance(marks, list) and k < len(marks) and bool(marks[k]))
            for k, x in enumerate(obj)
        ]
        whole = r"\left(" + ", ".join(items) + r"\right)"
        if _width(whole) <= width:
            return [("", [whole])]
        out = []
        for k, x in enumerate(obj):
            on = isinstance(marks, list) and k < len(marks) and bool(marks[k])
            ls = _lines(_pieces(sp.sympify(x, strict=True), width - 12), width - 12)
            out.append((_mark(f"[{k + 1}]", on), ls))
        return out
    if isinstance(obj, sp.MatrixBase):
        mk = marks if isinstance(marks, set) else set()
        if _matrix_fits(obj, width):
            return [("", [_matrix_rows(obj, mk) if mk else matrix_latex(obj, factor_out=True)])]
        iso = _isoclinic(obj, mk, width)
        if iso is not None:
            return iso
        out = []
        skipped = 0
        for i in range(obj.rows):
            row = [_mark(_tex(obj[i, j]), (i, j) in mk) for j in range(obj.cols)]
            whole = r"\left(" + r",\ \ ".join(row) + r"\right)"
            if _width(whole) <= width - 14:
                out.append((rf"\text{{row {i + 1}}}", [whole]))
                continue
            for j in range(obj.cols):
                if obj[i, j] == 0 and (i, j) not in mk:
                    skipped += 1
                    continue
                ls = _lines(_pieces(obj[i, j], width - 12), width - 12)
                out.append((_mark(f"({i + 1},{j + 1})", (i, j) in mk), ls))
        if all(len(ls) == 1 and _width(ls[0]) <= width // 2 - 12 for _, ls in out):  # two entries a line
            out = [
                (a[0], a[1] if b is None else [f"{a[1][0]} &\\qquad {b[0]}\\colon\\ & {b[1][0]}"])
                for a, b in zip(out[::2], out[1::2] + [None] * (len(out) % 2))
            ]
        zeros = skipped
        if zeros:
            out.append(("", [rf"\text{{the other {zeros} entries of the ${obj.rows}\times{obj.cols}$ matrix are }} 0"]))
        if sum(len(x) for _, ls in out for x in ls) > MATRIX_BUDGET:
            return _abridged(obj, mk, width)
        return out
    if isinstance(obj, sp.Basic):
        ls = _lines(_pieces(obj, width), width)
        if marks is True:
            ls = [_mark(x, True) for x in ls]
        return [("", ls)]
    return [("", [derived_latex(obj)])]


#: the most LaTeX (characters) one matrix may take when listed entry by entry; a longer one is abridged
MATRIX_BUDGET = 2400


def _entry_rows(
    m: sp.MatrixBase, mk: set[tuple[int, int]], width: int, cells: Sequence[tuple[int, int]]
) -> list[tuple[str | None, list[str]]]:
    return [
        (_mark(f"({i + 1},{j + 1})", (i, j) in mk), _lines(_pieces(m[i, j], width - 12), width - 12)) for i, j in cells
    ]


def _size(rows: Sequence[tuple[Any, list[str]]]) -> int:
    return sum(len(x) for _, ls in rows for x in ls)


def _isoclinic(m: sp.MatrixBase, mk: set[tuple[int, int]], width: int) -> list[tuple[str | None, list[str]]] | None:
    """A left- or right-isoclinic 4x4 matrix by its four coefficients, as (7), (8) write it; None for another."""
    if m.shape != (4, 4) or mk or all(e.is_number for e in m):
        return None
    for letter, basis, side in (("A", _A, "left"), ("B", _B, "right")):
        q = coefficients_in_basis(m, (_I4, *basis))
        if q is None:
            continue
        units_tex = [_tex(unit("I" if k == 0 else f"{letter}{k}")) for k in range(4)]
        rows: list[tuple[str | None, list[str]]] = [
            (u, _lines(_pieces(c, width - 12), width - 12)) for u, c in zip(units_tex, q)
        ]
        what = f"The {side}-isoclinic matrix with these coefficients of ${', '.join(units_tex)}$:"
        return [(None, [what]), *rows]
    return None


def _abridged(m: sp.MatrixBase, mk: set[tuple[int, int]], width: int) -> list[tuple[str | None, list[str]]]:
    """A matrix too long to list in full, in the structure it has: a dual matrix as its real and dual parts
    (each entry by entry) when those fit the budget; else, for an erratum, the entries that differ, and for a
    claim that holds, its first entries, with the rest said in words (a row labelled None is prose)."""
    cells = [(i, j) for i in range(m.rows) for j in range(m.cols) if m[i, j] != 0 or (i, j) in mk]
    rows: list[tuple[str | None, list[str]]] = []
    eps = next((s for s in sorted(m.free_symbols, key=str) if s.name == "varepsilon"), None)
    if eps is not None and not mk:
        parts = [m.applyfunc(lambda e, k=k: sp.expand(e).coeff(eps, k)) for k in (0, 1)]
        if sp.expand(parts[0] + eps * parts[1] - m) == sp.zeros(*m.shape):
            rows = []
            for name, part in zip((r"\text{real part}", r"\text{dual part}"), parts):
                if _matrix_fits(part, width - 16):
                    rows.append((name, [matrix_latex(part, factor_out=True)]))
                    continue
                nz = [(i, j) for i in range(m.rows) for j in range(m.cols) if part[i, j] != 0]
                rows.extend((rf"{name},\ {lab}", ls) for lab, ls in _entry_rows(part, set(), width - 10, nz))
            if _size(rows) <= MATRIX_BUDGET:
                return [(None, [r"The matrix as real part $+\ \varepsilon\,\cdot$ dual part:"]), *rows]
    shown: list[tuple[int, int]] = []
    rows = []
    for ij in sorted(cells, key=lambda ij: (ij not in mk, ij)):
        if mk and ij not in mk:
            break
        row = _entry_rows(m, mk, width, [ij])
        if _size(rows) + _size(row) > MATRIX_BUDGET and (shown or not mk):
            break
        rows.extend(row)
        shown.append(ij)
    rest = [ij for ij in cells if ij not in shown]
    zeros = m.rows * m.cols - len(cells)
    if not rest:
        return rows
    words = f"Of this ${m.rows}\\times{m.cols}$ matrix, " + (f"{zeros} entries are $0$ and " if zeros else "")
    words += f"the {len(rest)} entries not shown " if shown else f"the {len(rest)} nonzero entries "
    if mk:
        words += "are the same in the printed and the derived form"
    else:
        words += _describe([m[ij] for ij in rest])
    return [*rows, (None, [words + " (report.json holds every entry)."])]


def _describe(exprs: Sequence[Any]) -> str:
    """A few words on a list of long expressions: what they are, in which symbols, how many terms."""
    symbols = sorted(set().union(*(e.free_symbols for e in exprs)), key=str)
    groups: dict[str, list[Any]] = {}
    for s in symbols:
        groups.setdefault(s.name.split("_")[0] if "_" in s.name else s.name, []).append(s)
    names = ", ".join(
        f"${_tex(g[0])}, \\dots, {_tex(g[-1])}$" if len(g) > 2 else ", ".join(f"${_tex(x)}$" for x in g)
        for g in groups.values()
    )
    terms = [len(sp.Add.make_args(sp.expand(e))) for e in exprs]
    count = f"{min(terms)}" if min(terms) == max(terms) else f"{min(terms)} to {max(terms)}"
    try:
        degrees = {sp.Poly(e, *symbols).total_degree() for e in exprs}
    except (sp.PolynomialError, sp.GeneratorsNeeded):
        degrees = set()
    what = (
        f"are polynomials of degree {max(degrees)}"
        if degrees and len(degrees) == 1
        else f"are polynomials of degree up to {max(degrees)}"
        if degrees
        else "are expressions"
    )
    return f"{what} in {names}, of {count} terms each when expanded"


def _members(obj: Any, marks: Any) -> list[tuple[str, Any, Any]] | None:
    """(name, value, marks) of the members of a dict or of a list of matrices, else None."""
    if isinstance(obj, dict):
        mk = marks if isinstance(marks, dict) else {}
        return [(ascii_math(k) if isinstance(k, str) else derived_latex(k), v, mk.get(k)) for k, v in obj.items()]
    if isinstance(obj, (list, tuple)) and obj and all(isinstance(v, sp.MatrixBase) for v in obj):
        per = marks if isinstance(marks, list) else [None] * len(obj)
        return [(f"[{k + 1}]", v, per[k]) for k, v in enumerate(obj)]
    return None


def _chunks(cells: list[str], width: int) -> list[list[str]]:
    """Cells side by side, as many on a line as fit."""
    lines: list[list[str]] = []
    for c in cells:
        if lines and sum(_width(x) + 4 for x in lines[-1]) + _width(c) <= width:
            lines[-1].append(c)
        else:
            lines.append([c])
    return lines


def display(obj: Any, marks: Any = None) -> str:
    """A displayed object (see :func:`display_rows`) as an ``align*`` environment that fits the line."""
    rows = display_rows(obj, marks)
    out, body = "", []
    for label, ls in [*rows, (None, [])]:
        if label is not None:
            lab = rf"{label}\colon\ " if label else ""
            body.append(f"{lab}&{ls[0]}" + "".join(rf" \\ &\quad {x}" for x in ls[1:]))
            continue
        if body:
            out += "\\begin{align*}\n" + " \\\\\n".join(body) + "\n\\end{align*}\n"
            body = []
        out += "".join(f"{x}\n" for x in ls)
    return out
